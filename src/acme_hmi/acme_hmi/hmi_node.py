"""`acme-hmi`: the operator panel of ACME, a web application served beside the graph.

(The same program is ``ros2 run acme_hmi hmi`` on a ROS install.) It runs one client node
(``<namespace>/hmi``) and a web server; open the printed URL in a browser (the Pi's kiosk
browser, a tablet, a PC). Bound to localhost unless ``--host`` says otherwise; on any other
address the panel requires an access token (``--token``, ``$ACME_HMI_TOKEN``, or a random one
printed in the URL). Settings: config/hmi.yaml.
"""
import ipaddress
import os
import secrets
import socket
import sys
from pathlib import Path

from acme_common.cli import exits_quietly_on_closed_pipe

__all__ = ['main', 'load_panel_settings', 'HMI_EXIT_CODES']

EXIT_OK, EXIT_INPUT, EXIT_PORT = 0, 2, 3
HMI_EXIT_CODES = {EXIT_OK: 'stopped by Ctrl-C or SIGTERM', EXIT_INPUT: 'bad arguments or settings (named)',
                  EXIT_PORT: 'the address or port could not be opened'}
_DEFAULTS = {'host': '127.0.0.1', 'port': 8080, 'programs_dir': 'samples', 'upload_dir': 'runs/uploads',
             'upload_max_bytes': 1 << 20, 'report_dir': 'runs', 'command_log': 'runs/hmi-commands.jsonl',
             'engineer_pin': '2468', 'push_rate_hz': 15.0, 'stale_after_s': 1.0, 'jog_deadman_s': 0.5,
             'jog_speed_scale': 0.25}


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
    for key in ('push_rate_hz', 'stale_after_s', 'jog_deadman_s', 'upload_max_bytes'):
        if not values[key] > 0:
            raise ValueError(f'{path}: hmi.{key}: expected > 0, got {values[key]}')
    if not 0 < values['jog_speed_scale'] <= 1:
        raise ValueError(f'{path}: hmi.jog_speed_scale: expected (0, 1], got {values["jog_speed_scale"]}')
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
