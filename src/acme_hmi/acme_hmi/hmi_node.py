"""`acme-hmi`: the operator panel of ACME, a web application served beside the graph.

(The same program is ``ros2 run acme_hmi hmi`` on a ROS install.) It runs one client node
(``<namespace>/hmi``) and a web server; open the printed URL in a browser (the Pi's kiosk
browser, a tablet, a PC). Bound to localhost unless ``--host`` says otherwise. Every start draws a
fresh access token, required from every client (localhost too): the printed URL carries it (and
``url_file`` of config/hmi.yaml gets it, for the kiosk). HTTPS with ``tls_certificate`` and
``tls_key``. ``acme-hmi --set-pin`` sets the engineer PIN (no PIN ships; the engineer screens stay
locked until one is set). Settings: config/hmi.yaml (shown as read-only parameters of the node).
"""
import getpass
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
HMI_EXIT_CODES = {EXIT_OK: 'stopped by Ctrl-C or SIGTERM (or --set-pin: PIN stored)',
                  EXIT_INPUT: 'bad arguments or settings (named), or a PIN refused',
                  EXIT_PORT: 'the address or port could not be opened'}
_START = ' Read at start-up: read-only.'
#: The panel's settings (config/hmi.yaml's ``hmi:`` section): shown as read-only parameters of its
#: node.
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
    ParameterSpec('pin_file', '~/.config/acme/hmi-pin.json', "The engineer PIN's salted hash (acme-hmi --set-pin)."
                  + _START, read_only=True),
    ParameterSpec('pin_max_tries', 5, 'Wrong PINs before the lockout.' + _START, Bounds(1, 100), read_only=True),
    ParameterSpec('pin_throttle_s', 1.0, 'Wait after the first wrong PIN (doubling with each), s.' + _START,
                  Bounds(0.0, 60.0), read_only=True),
    ParameterSpec('pin_lockout_s', 300.0, 'Every engineer login locked this long after pin_max_tries, s.' + _START,
                  Bounds(1.0, 86400.0), read_only=True),
    ParameterSpec('engineer_idle_s', 300.0, 'The engineer role expires after this long without a command, s.'
                  + _START, Bounds(1.0, 86400.0), read_only=True),
    ParameterSpec('takeover_timeout_s', 15.0, 'Control passes to a requester when the holder does not answer, s.'
                  + _START, Bounds(1.0, 600.0), read_only=True),
    ParameterSpec('url_file', '~/.local/state/acme/hmi-{port}.url', "This start's URL (with its token) for the kiosk; "
                  "'' = none." + _START, read_only=True),
    ParameterSpec('server_names', '', 'Extra host names the panel is reached by (comma-separated).' + _START,
                  read_only=True),
    ParameterSpec('tls_certificate', '', 'HTTPS certificate (PEM); with tls_key.' + _START, read_only=True),
    ParameterSpec('tls_key', '', 'HTTPS private key (PEM); with tls_certificate.' + _START, read_only=True),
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
            # An empty YAML value of a text setting (`tls_key:`) is the empty text, not 'None'.
            values[key] = '' if value is None and isinstance(_DEFAULTS[key], str) else type(_DEFAULTS[key])(value)
        except (TypeError, ValueError):
            raise ValueError(f'{path}: hmi.{key}: expected {type(_DEFAULTS[key]).__name__}, got {value!r}') from None
    for spec in PANEL_SETTINGS:
        try:
            spec.check(values[spec.name])
        except ValueError as error:
            raise ValueError(f'{path}: hmi.{error}') from None
    if bool(values['tls_certificate']) != bool(values['tls_key']):
        raise ValueError(f'{path}: hmi.tls_certificate and hmi.tls_key: expected both (HTTPS) or neither')
    return values


def _parse_args(argv):
    from acme_common.cli import program_parser
    parser = program_parser('acme-hmi', 'acme_hmi', __doc__.split('\n\n')[0], HMI_EXIT_CODES,
                            epilog=__doc__.split('\n\n')[1])
    parser.add_argument('--namespace', default='/acme', help='the ACME graph namespace (default /acme)')
    parser.add_argument('--host', help='address to listen on (default 127.0.0.1; 0.0.0.0 = every interface)')
    parser.add_argument('--port', type=int, help='TCP port (default 8080, 0 = any free port)')
    parser.add_argument('--config', type=Path, help='panel settings (default config/hmi.yaml)')
    parser.add_argument('--set-pin', action='store_true',
                        help='set the engineer PIN (asked twice on a terminal, else one line of stdin) and exit')
    parser.add_argument('--pin-file', type=Path, help='the PIN hash file (default: pin_file of the settings)')
    parser.add_argument('--programs-dir', type=Path, help='drilling programs folder (default: from the settings)')
    parser.add_argument('--report-dir', type=Path, help='run reports folder (default: from the settings)')
    args, _ = parser.parse_known_args(argv)   # --ros-args ... are the node's
    return args


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-hmi``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    try:
        settings = load_panel_settings(args.config)
    except (OSError, ValueError) as error:
        print(f'acme-hmi: {error}', file=sys.stderr)
        return EXIT_INPUT
    from .pin import PinFile
    pin_file = PinFile(args.pin_file or settings['pin_file'])
    if args.set_pin:
        return _set_pin(pin_file)
    host = args.host or settings['host']
    for key in ('tls_certificate', 'tls_key'):
        if settings[key] and not os.access(os.path.expanduser(settings[key]), os.R_OK):
            print(f'acme-hmi: hmi.{key}: cannot read {settings[key]}', file=sys.stderr)
            return EXIT_INPUT
    try:
        listener = socket.create_server((host, settings['port'] if args.port is None else args.port),
                                        family=socket.AF_INET6 if ':' in host else socket.AF_INET)
    except OSError as error:
        print(f'acme-hmi: cannot listen on {host}:{args.port or settings["port"]}: {error.strerror}', file=sys.stderr)
        return EXIT_PORT
    if not pin_file.is_set():
        print(f'acme-hmi: no engineer PIN set ({pin_file.path}): the engineer screens stay locked until '
              f'acme-hmi --set-pin', file=sys.stderr, flush=True)
    return _serve(args, settings, listener, host, secrets.token_urlsafe(24), pin_file)


def _set_pin(pin_file):
    """``--set-pin``: ask the PIN (twice on a terminal; one line of stdin otherwise) and store its hash."""
    from .pin import PinError
    if sys.stdin is not None and sys.stdin.isatty():
        pin = getpass.getpass('new engineer PIN: ')
        if getpass.getpass('again: ') != pin:
            print('acme-hmi: the two PINs differ; nothing stored', file=sys.stderr)
            return EXIT_INPUT
    else:
        pin = (sys.stdin.readline() if sys.stdin is not None else '').rstrip('\r\n')
    try:
        pin_file.store(pin)
    except (PinError, OSError) as error:
        print(f'acme-hmi: --set-pin: {error}', file=sys.stderr)
        return EXIT_INPUT
    print(f'acme-hmi: engineer PIN stored as a salted scrypt hash in {pin_file.path}')
    return EXIT_OK


def _write_url_file(path, url):
    """The URL with this start's token, for the kiosk browser: mode 0600, replaced atomically."""
    path = Path(os.path.expanduser(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f'.{path.name}.part')
    fd = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, 'w') as out:
        out.write(url + '\n')
    temporary.replace(path)
    return path


def _serve(args, settings, listener, host, token, pin_file):
    import rclpy
    import uvicorn
    from rclpy.signals import SignalHandlerOptions

    from acme_common.parameters import declare
    from acme_sequencer.settings import configured_settings
    from acme_sequencer.validation import MachineLimits

    from .access import CommandLog, ControlDesk
    from .graph_link import GraphLink
    from .origins import ServedAddresses
    from .pin import PinThrottle
    from .programs import ProgramFolder
    from .server import PanelConfig, create_app

    report_dir = args.report_dir or Path(settings['report_dir'])
    programs = ProgramFolder(args.programs_dir or settings['programs_dir'], settings['upload_dir'],
                             settings['upload_max_bytes'])
    limits = MachineLimits.from_config()
    port = listener.getsockname()[1]
    tls = bool(settings['tls_certificate'])
    served = ServedAddresses(host, port, tls, settings['server_names'].split(','))
    desk = ControlDesk(pin_file, PinThrottle(settings['pin_max_tries'], settings['pin_throttle_s'],
                                             settings['pin_lockout_s']),
                       settings['engineer_idle_s'], settings['takeover_timeout_s'])
    rclpy.init(args=None, signal_handler_options=SignalHandlerOptions.NO)
    link = GraphLink(args.namespace, limits.joints, report_dir, settings['stale_after_s'])
    shown_settings = {**settings, 'host': host, 'port': port}
    declare(link.node, [replace(spec, default=shown_settings[spec.name]) for spec in PANEL_SETTINGS])
    url_file = None
    try:
        config = PanelConfig(settings['push_rate_hz'], settings['jog_deadman_s'], settings['jog_speed_scale'])
        app = create_app(link, desk, CommandLog(settings['command_log']), programs, configured_settings(), limits, config,
                         token, served)
        shown = socket.gethostname() if served.wildcard else host
        url = f'{served.url(shown)}?token={token}'
        if settings['url_file']:
            url_file = _write_url_file(settings['url_file'].replace('{port}', str(port)), url)
        print(f'acme-hmi: panel of {link.namespace} at {url}', flush=True)
        tls_files = {'ssl_certfile': os.path.expanduser(settings['tls_certificate']),
                     'ssl_keyfile': os.path.expanduser(settings['tls_key'])} if tls else {}
        server = uvicorn.Server(uvicorn.Config(app, log_level='warning', ws='websockets-sansio', lifespan='off',
                                               **tls_files))
        try:
            server.run(sockets=[listener])
        except KeyboardInterrupt:       # uvicorn shuts down gracefully, then raises the signal again
            pass
        return EXIT_OK
    finally:
        if url_file is not None:
            url_file.unlink(missing_ok=True)     # this start's token dies with it
        link.close()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
