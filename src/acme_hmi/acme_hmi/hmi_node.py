"""`acme-hmi`: the operator panel of ACME, a web application served beside the graph.

(The same program is ``ros2 run acme_hmi hmi`` on a ROS install.) It runs one client node
(``<namespace>/hmi``) and a web server; open the printed URL in a browser (the Pi's kiosk
browser, a tablet, a PC). Bound to localhost unless ``--host`` says otherwise. Every start draws a
fresh access token, required from every client (localhost too): the printed URL carries it (and
``url_file`` of config/hmi.yaml gets it, for the kiosk). HTTPS with ``tls_certificate`` and
``tls_key``. ``acme-hmi --set-pin`` sets the engineer PIN (no PIN ships; the engineer screens stay
locked until one is set). Settings: config/hmi.yaml.
"""
import getpass
import os
import secrets
import socket
import sys
from pathlib import Path

from acme_common.cli import exits_quietly_on_closed_pipe

__all__ = ['main', 'load_panel_settings', 'HMI_EXIT_CODES']

EXIT_OK, EXIT_INPUT, EXIT_PORT = 0, 2, 3
HMI_EXIT_CODES = {EXIT_OK: 'stopped by Ctrl-C or SIGTERM (or --set-pin: PIN stored)',
                  EXIT_INPUT: 'bad arguments or settings (named), or a PIN refused',
                  EXIT_PORT: 'the address or port could not be opened'}
_DEFAULTS = {'host': '127.0.0.1', 'port': 8080, 'programs_dir': 'samples', 'upload_dir': 'runs/uploads',
             'upload_max_bytes': 1 << 20, 'report_dir': 'runs', 'command_log': 'runs/hmi-commands.jsonl',
             'pin_file': '~/.config/acme/hmi-pin.json', 'pin_max_tries': 5, 'pin_throttle_s': 1.0,
             'pin_lockout_s': 300.0, 'engineer_idle_s': 300.0, 'takeover_timeout_s': 15.0,
             'url_file': '~/.local/state/acme/hmi-{port}.url', 'server_names': '', 'tls_certificate': '', 'tls_key': '',
             'push_rate_hz': 15.0, 'stale_after_s': 1.0, 'jog_deadman_s': 0.5, 'jog_speed_scale': 0.25}
_POSITIVE = ('push_rate_hz', 'stale_after_s', 'jog_deadman_s', 'upload_max_bytes', 'pin_max_tries', 'pin_lockout_s',
             'engineer_idle_s', 'takeover_timeout_s')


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
    for key in _POSITIVE:
        if not values[key] > 0:
            raise ValueError(f'{path}: hmi.{key}: expected > 0, got {values[key]}')
    if values['pin_throttle_s'] < 0:
        raise ValueError(f'{path}: hmi.pin_throttle_s: expected >= 0, got {values["pin_throttle_s"]}')
    if bool(values['tls_certificate']) != bool(values['tls_key']):
        raise ValueError(f'{path}: hmi.tls_certificate and hmi.tls_key: expected both (HTTPS) or neither')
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

    from acme_sequencer.drill_cli import _settings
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
    url_file = None
    try:
        config = PanelConfig(settings['push_rate_hz'], settings['jog_deadman_s'], settings['jog_speed_scale'])
        app = create_app(link, desk, CommandLog(settings['command_log']), programs, _settings(None), limits, config,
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
