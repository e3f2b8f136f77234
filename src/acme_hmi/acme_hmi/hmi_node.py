"""`acme-hmi`: the operator panel of ACME, a web application served beside the graph.

(The same program is ``ros2 run acme_hmi hmi`` on a ROS install.) It runs one client node
(``<namespace>/hmi``) and a web server; open the printed URL in a browser (the Pi's kiosk
browser, a tablet, a PC). Bound to localhost unless ``--host`` says otherwise; on any other
address the panel requires an access token (``--token``, ``$ACME_HMI_TOKEN``, or a random one
printed in the URL). Settings: config/hmi.yaml (shown as read-only parameters of the node, all
but the engineer PIN).
"""
import ipaddress
import os
import secrets
import socket
import sys
from dataclasses import replace
from pathlib import Path

from acme_common.cli import exits_quietly_on_closed_pipe
from acme_common.settings import Bounds, ParameterSpec

__all__ = ['main', 'load_panel_settings', 'HMI_EXIT_CODES']

EXIT_OK, EXIT_INPUT, EXIT_PORT = 0, 2, 3
HMI_EXIT_CODES = {EXIT_OK: 'stopped by Ctrl-C or SIGTERM', EXIT_INPUT: 'bad arguments or settings (named)',
                  EXIT_PORT: 'the address or port could not be opened'}
_START = ' Read at start-up: read-only.'
#: The panel's settings (config/hmi.yaml's ``hmi:`` section): shown as read-only parameters of its
#: node, all but ``engineer_pin``, which the graph must not read.
PANEL_SETTINGS = (
    ParameterSpec('host', '127.0.0.1', 'Address the panel listens on (0.0.0.0: the cell network, with an access '
                  'token).' + _START, read_only=True),
    ParameterSpec('port', 8080, 'TCP port of the panel (0: any free port).' + _START, Bounds(0, 65535), read_only=True),
    ParameterSpec('programs_dir', 'samples', 'Drilling programs the Job screen lists (*.txt, *.csv).' + _START,
                  read_only=True),
    ParameterSpec('upload_dir', 'runs/uploads', 'Where uploads are stored (sanitised names, text only).' + _START,
                  read_only=True),
    ParameterSpec('upload_max_bytes', 1 << 20, 'Largest upload, bytes.' + _START, Bounds(1, 1 << 30), read_only=True),
    ParameterSpec('report_dir', 'runs', 'Run reports the History screen lists.' + _START, read_only=True),
    ParameterSpec('command_log', 'runs/hmi-commands.jsonl', 'Every command with who and when.' + _START,
                  read_only=True),
    ParameterSpec('engineer_pin', '2468', 'PIN of jog and job settings (or $ACME_HMI_ENGINEER_PIN).', read_only=True),
    ParameterSpec('push_rate_hz', 15.0, 'Machine state pushed to each page, Hz.' + _START, Bounds(0.1, 100.0),
                  read_only=True),
    ParameterSpec('stale_after_s', 1.0, 'A topic silent this long shows stale, s.' + _START, Bounds(0.05, 10.0),
                  read_only=True),
    ParameterSpec('jog_deadman_s', 0.5, 'A held jog key unheard of this long stops the axis, s.' + _START,
                  Bounds(0.05, 1.0, 'a released jog key stops the axis within 1 s, as a silent drill requester'),
                  read_only=True),
    ParameterSpec('jog_speed_scale', 0.25, "Default jog speed, fraction of each axis' maximum." + _START,
                  Bounds(0.01, 1.0, 'at most the maximum speed the bridge enforces'), read_only=True),
)
_DEFAULTS = {spec.name: spec.default for spec in PANEL_SETTINGS}


def load_panel_settings(path=None):
    """config/hmi.yaml's ``hmi:`` section over the defaults; ValueError names an unknown or bad key."""
    import yaml

    from acme_common.config_files import find_config
    values = dict(_DEFAULTS)
    try:
        path = Path(path) if path else find_config('hmi.yaml')
    except FileNotFoundError:
        return values
    section = (yaml.safe_load(path.read_text()) or {}).get('hmi') or {}
    for key, value in section.items():
        if key not in _DEFAULTS:
            raise ValueError(f'{path}: hmi.{key}: unknown setting (known: {", ".join(_DEFAULTS)})')
        try:
            values[key] = type(_DEFAULTS[key])(value)
        except (TypeError, ValueError):
            raise ValueError(f'{path}: hmi.{key}: expected {type(_DEFAULTS[key]).__name__}, got {value!r}') from None
    for spec in PANEL_SETTINGS:
        try:
            spec.check(values[spec.name])
        except ValueError as error:
            raise ValueError(f'{path}: hmi.{error}') from None
    return values


def _parse_args(argv):
    from acme_common.cli import program_parser
    parser = program_parser('acme-hmi', 'acme_hmi', __doc__.split('\n\n')[0], HMI_EXIT_CODES,
                            epilog=__doc__.split('\n\n')[1])
    parser.add_argument('--namespace', default='/acme', help='the ACME graph namespace (default /acme)')
    parser.add_argument('--host', help='address to listen on (default 127.0.0.1; 0.0.0.0 = every interface)')
    parser.add_argument('--port', type=int, help='TCP port (default 8080, 0 = any free port)')
    parser.add_argument('--token', help='access token (default $ACME_HMI_TOKEN; random when not on localhost)')
    parser.add_argument('--config', type=Path, help='panel settings (default config/hmi.yaml)')
    parser.add_argument('--programs-dir', type=Path, help='drilling programs folder (default: from the settings)')
    parser.add_argument('--report-dir', type=Path, help='run reports folder (default: from the settings)')
    args, _ = parser.parse_known_args(argv)   # --ros-args ... are the node's
    return args


def _is_loopback(host):
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == 'localhost'


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-hmi``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    try:
        settings = load_panel_settings(args.config)
    except (OSError, ValueError) as error:
        print(f'acme-hmi: {error}', file=sys.stderr)
        return EXIT_INPUT
    host = args.host or settings['host']
    token = args.token or os.environ.get('ACME_HMI_TOKEN', '')
    if not token and not _is_loopback(host):
        token = secrets.token_urlsafe(16)
    try:
        listener = socket.create_server((host, settings['port'] if args.port is None else args.port))
    except OSError as error:
        print(f'acme-hmi: cannot listen on {host}:{args.port or settings["port"]}: {error.strerror}', file=sys.stderr)
        return EXIT_PORT
    port = listener.getsockname()[1]
    pin = os.environ.get('ACME_HMI_ENGINEER_PIN', settings['engineer_pin'])
    return _serve(args, settings, listener, host, port, token, pin)


def _serve(args, settings, listener, host, port, token, pin):
    import rclpy
    import uvicorn
    from rclpy.signals import SignalHandlerOptions

    from acme_common.parameters import declare
    from acme_sequencer.settings import configured_settings
    from acme_sequencer.validation import MachineLimits

    from .access import CommandLog, ControlDesk
    from .graph_link import GraphLink
    from .programs import ProgramFolder
    from .server import PanelConfig, create_app

    report_dir = args.report_dir or Path(settings['report_dir'])
    programs = ProgramFolder(args.programs_dir or settings['programs_dir'], settings['upload_dir'],
                             settings['upload_max_bytes'])
    limits = MachineLimits.from_config()
    rclpy.init(args=None, signal_handler_options=SignalHandlerOptions.NO)
    link = GraphLink(args.namespace, limits.joints, report_dir, settings['stale_after_s'])
    shown_settings = {**settings, 'host': host, 'port': port}
    declare(link.node, [replace(spec, default=shown_settings[spec.name]) for spec in PANEL_SETTINGS
                        if spec.name != 'engineer_pin'])
    try:
        config = PanelConfig(settings['push_rate_hz'], settings['jog_deadman_s'], token, settings['jog_speed_scale'])
        app = create_app(link, ControlDesk(pin), CommandLog(settings['command_log']), programs, configured_settings(),
                         limits, config)
        shown = host if _is_loopback(host) or host not in ('0.0.0.0', '::') else socket.gethostname()
        url = f'http://{shown}:{port}/' + (f'?token={token}' if token else '')
        print(f'acme-hmi: panel of {link.namespace} at {url}', flush=True)
        server = uvicorn.Server(uvicorn.Config(app, log_level='warning', ws='websockets-sansio', lifespan='off'))
        try:
            server.run(sockets=[listener])
        except KeyboardInterrupt:       # uvicorn shuts down gracefully, then raises the signal again
            pass
        return EXIT_OK
    finally:
        link.close()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
