"""`acme-cell`: the whole ACME graph in simulation, launch-free, drilling the shipped sample grid.

Starts five nodes in the namespace (default ``/acme``), each in its own process with
``/clock:=<ns>/clock``: the bridge (sim backend, autostart, ``sim.real_time_factor`` = ``--speed``),
the kinematics node, the state publisher (/tf, /tf_static, robot_description), the AVC node (sim
mode, engaged while the drill runs: each hole's vibration RMS and AVC state are in the run report)
and the sequencer, and before them the recorder (``acme-record --per-job``: one rosbag2/MCAP
recording per job in ``<report dir>/recordings``; ``--no-record`` turns it off). Then it plays the
cell in this process: a simulated cobot/PLC that answers the ``cell_handshake`` (confirms placement
on READY_FOR_PLACEMENT, releases after DONE) while the drill client sends the job and shows its
progress. Prints the per-hole table and the cycle-time summary, writes the run report, stops the
graph (Ctrl-C cancels the job safely first).

Curved panels: ``acme-cell --panel cylinder`` (a fuselage barrel) or ``--panel saddle`` (doubly
curved) gives the sim that surface and drills the matching CAD sample (points and normals);
``--kinematic-model gimbal`` switches every node to the gimbal model, which follows the saddle's
normals that Table 4-1's chain cannot (those holes are skipped, and the report says why). A CAD hole
list of your own: ``acme-cell --poses holes.csv --placement part.yaml`` (the files ``acme-drill``
takes) builds the sim's panel from its points and normals (a ``grid`` panel through every point,
tangent to its normal) and drills it, so a program can be tried before the real panel.

Two graphs side by side: ``acme-cell --namespace /acme2`` (same domain, separate names and clocks) or
``--domain 7`` (another ROS domain). This is what ``make demo`` runs.

It supervises its children: SIGINT or SIGTERM stops them all (the sequencer first, the bridge last, so
that the bridge's own safe stop, drill off and Z retracted, is the last word); a child that dies stops
the others and ends ``acme-cell`` with status 4, naming the child and its log. When ``acme-cell``
itself is killed (SIGKILL, the OOM killer, a crash) the kernel sends each child SIGTERM (a
parent-death signal set before it runs), so no node outlives it.

``acme-cell --hmi`` starts the graph and the operator panel (``acme-hmi``, package acme_hmi) and prints
the panel's URL (with its access token); the jobs then come from the panel (placement confirmed and the
vacuum released there) until Ctrl-C, the simulated cobot gripping and letting go on the handshake.
"""
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import acme_kinematics as ak
from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser
from acme_common.processes import start_child

__all__ = ['main', 'GraphProcesses', 'CellSimulator', 'NodeDiedError', 'CELL_EXIT_CODES', 'wait_for_recorder']

EXIT_NODE_DIED, EXIT_INTERRUPTED, EXIT_TERMINATED = 4, 130, 143
CELL_EXIT_CODES = {
    0: 'every hole drilled',
    1: 'a hole failed or the job stopped',
    2: 'bad input (poses or placement file)',
    3: 'the sequencer, the avc node or the recorder did not come up, or the goal was rejected',
    EXIT_NODE_DIED: 'a node of the graph died (named, with its log); the others were stopped',
    EXIT_INTERRUPTED: 'interrupted (Ctrl-C): the job was cancelled safely, the graph stopped',
    EXIT_TERMINATED: 'terminated (SIGTERM): the graph stopped, the bridge ending with the drill off and Z retracted',
    EXIT_BROKEN_PIPE: 'the reader of the output closed the pipe',
}
#: What ``acme-cell`` starts, in start order (it stops them in the reverse order).
GRAPH_NODES = (
    # kinematics.yaml's /** section (kinematic_model) reaches every node that computes kinematics,
    # description.yaml's (frame_prefix) every node that names a frame.
    ('bridge', 'acme_hw_bridge.bridge_node', ('bridge.yaml', 'kinematics.yaml', 'description.yaml')),
    ('kinematics', 'acme_kinematics.kinematics_node', ('kinematics.yaml',)),
    ('state_publisher', 'acme_description.state_publisher', ('description.yaml', 'kinematics.yaml')),
    ('avc', 'acme_avc.avc_node', ('avc.yaml', 'description.yaml')),
    ('sequencer', 'acme_sequencer.sequencer_node', ('sequencer.yaml', 'kinematics.yaml')),
)
#: The recorder (``acme-record --per-job``): one rosbag2/MCAP recording per job, started first and
#: stopped last, so that it holds the whole job and the bridge's final safe stop.
RECORDER = ('recorder', 'acme_recorder.record_cli')


class NodeDiedError(RuntimeError):
    """A node of the graph exited while the graph was meant to run."""

    def __init__(self, name, returncode, log_path=None):
        where = f'; its log: {log_path}' if log_path else ''
        super().__init__(f'the {name} exited with status {returncode}{where}')
        self.name = name
        self.returncode = returncode


class _Terminated(Exception):
    """SIGTERM reached acme-cell."""


def _config(name):
    from acme_common.config_files import find_config
    try:
        return str(find_config(name))
    except FileNotFoundError:
        return None


class GraphProcesses:
    """The bridge, kinematics, state publisher, AVC and sequencer nodes of one ACME graph (and its
    recorder), each in its own process, each ending with this process however it ends (SIGTERM from
    the kernel when it dies: :mod:`acme_common.processes`).

    Parameters
    ----------
    namespace : str
    speed : float
        Sim real-time factor of the bridge.
    journal_dir : str
        The sequencer's journal directory.
    extra_sequencer_params, extra_bridge_params : dict
        ``-p name:=value`` additions.
    env : dict, optional
        Environment of the children (e.g. ROS_DOMAIN_ID).
    log_dir : str, optional
        Where the nodes' output goes (default: inherited stdout/stderr).
    record_dir : str, optional
        Where the recorder writes one recording per job (None: no recorder).
    avc : bool
        Whether the AVC node runs (False: a machine without the damper; about 6 s of CPU less at start).
    """

    def __init__(self, namespace='/acme', speed=1.0, journal_dir=None, extra_sequencer_params=None,
                 extra_bridge_params=None, env=None, log_dir=None, kinematic_model=None, record_dir=None, avc=True):
        self.namespace = '/' + namespace.strip('/')
        self.speed = speed
        self.journal_dir = journal_dir
        self.extra_sequencer_params = dict(extra_sequencer_params or {})
        self.extra_bridge_params = dict(extra_bridge_params or {})
        self.env = dict(os.environ if env is None else env)
        self.log_dir = log_dir
        if log_dir:
            Path(log_dir).mkdir(parents=True, exist_ok=True)
        self.record_dir = record_dir
        self.avc = avc
        # One switch for the whole graph; None keeps config/kinematics.yaml's.
        self.common_params = {ak.MODEL_PARAMETER: kinematic_model} if kinematic_model else {}
        self.processes = {}
        self._lock = threading.Lock()
        self._watch_stop = threading.Event()

    def start(self):
        """Start the recorder, then every node (the sequencer may be restarted alone with :meth:`start_sequencer`)."""
        if self.record_dir:
            self._start(RECORDER[0], [sys.executable, '-m', RECORDER[1], '--per-job', '-o', str(self.record_dir),
                                      '--namespace', self.namespace, '--use-sim-time']
                        + (['--journal-dir', str(self.journal_dir)] if self.journal_dir else []))
        params = {'bridge': {'autostart': 'true', 'sim.real_time_factor': repr(float(self.speed)),
                             **self.extra_bridge_params},
                  # Engaged while the drill runs. The damper's structure steps at real time: at the bridge's
                  # speed-up (35 000 steps a second at x7) its loop thread would hold the interpreter and starve
                  # the node's telemetry and its tool_state subscription.
                  'avc': {'mode': 'sim', 'sim_real_time_factor': '1.0', 'engage_on_drill': 'true'}}
        for name, module, config_names in GRAPH_NODES:
            if name == 'sequencer':
                self.start_sequencer()
            elif name != 'avc' or self.avc:
                self._spawn(name, module, config_names, params.get(name, {}))
        return self

    def start_sequencer(self):
        """(Re)start the sequencer process."""
        params = dict(self.extra_sequencer_params)
        if self.journal_dir:
            params['journal_dir'] = self.journal_dir
        self._spawn(*GRAPH_NODES[-1], params)   # the sequencer: last in GRAPH_NODES

    def start_panel(self, *panel_args, timeout_s=60.0):
        """Start the operator panel of this graph (``acme-hmi`` with ``panel_args``); returns the URL it prints."""
        log_path = self.log_path('hmi') or Path(tempfile.mkdtemp(prefix='acme-hmi-')) / 'hmi.log'
        start = log_path.stat().st_size if log_path.exists() else 0
        with open(log_path, 'ab') as output:
            process = start_child(
                [sys.executable, '-m', 'acme_hmi.hmi_node', '--namespace', self.namespace, *panel_args], env=self.env,
                stdout=output, stderr=subprocess.STDOUT, start_new_session=True)
        with self._lock:
            self.processes['hmi'] = process
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and process.poll() is None:
            match = re.search(r' at (https?://\S+)', log_path.read_text(errors='replace')[start:])
            if match:
                return match[1]
            time.sleep(0.1)
        raise RuntimeError(f'the operator panel did not start; see {log_path}')

    def kill(self, name):
        """SIGKILL one node (a crash), and reap it."""
        with self._lock:
            process = self.processes.pop(name)
        process.kill()
        process.wait()

    def log_path(self, name):
        """Where the node's output goes, or None when it is inherited."""
        return Path(self.log_dir) / f'{name}.log' if self.log_dir else None

    def watch(self, on_death, period_s=0.2):
        """Call ``on_death(NodeDiedError)`` from a thread, once, when a running node exits unasked.

        :meth:`kill` and :meth:`stop` are asked-for exits. Returns the watching thread.
        """
        def watch():
            while not self._watch_stop.wait(period_s):
                with self._lock:
                    dead = [(n, p.returncode) for n, p in self.processes.items() if p.poll() is not None]
                if dead:
                    name, returncode = dead[0]
                    on_death(NodeDiedError(name, returncode, self.log_path(name)))
                    return
        self._watch_stop.clear()
        thread = threading.Thread(target=watch, name='graph-watch', daemon=True)
        thread.start()
        return thread

    def stop(self, timeout_s=5.0):
        """Stop watching; SIGINT every node in the reverse start order (each shuts down safely), SIGKILL what is left.

        The sequencer goes first and the bridge last, so that the bridge's safe stop is the last command
        the machine gets.
        """
        self._watch_stop.set()
        with self._lock:
            processes = list(self.processes.items())[::-1]
            self.processes.clear()
        for _, process in processes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
                try:
                    process.wait(timeout_s)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()

    def _spawn(self, name, module, config_names, params):
        args = [sys.executable, '-m', module, '--ros-args', '-r', f'__ns:={self.namespace}',
                '-r', f'/clock:={self.namespace}/clock']
        for config in filter(None, map(_config, config_names)):
            args += ['--params-file', config]
        for key, value in {**self.common_params, **params}.items():
            args += ['-p', f'{key}:={value}']
        if name != 'bridge':
            args += ['-p', 'use_sim_time:=true']
        self._start(name, args)

    def _start(self, name, args):
        log_path = self.log_path(name)
        output = open(log_path, 'ab') if log_path else None
        # A session of its own: a Ctrl-C at the terminal reaches acme-cell only, which stops the nodes in order.
        process = start_child(args, env=self.env, stdout=output, stderr=subprocess.STDOUT if output else None,
                              start_new_session=True)
        if output:
            output.close()
        with self._lock:
            self.processes[name] = process


class CellSimulator:
    """A stand-in for the cobot program / cell PLC: answers the sequencer's cell_handshake.

    READY_FOR_PLACEMENT -> (the cobot places ACME) -> confirm_placement (unless ``confirm=False``: the
    operator's panel confirms); ATTACHED -> the gripper opens; DONE or FAULT -> the cobot grips ACME
    again, then release (vacuum off), at once with ``release=True``, else when :meth:`release_vacuum`
    is called. The gripper's state goes out on ``cobot_grip`` (the sequencer releases only when closed).
    """

    def __init__(self, client, release=True, log=print, confirm=True):
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

        from acme_msgs.msg import CellHandshake

        from .cobot_grip import GripPublisher

        self._client = client
        self._release = release
        self._confirm_placement = confirm
        self._log = log
        self.grip = GripPublisher(client.node, 'simulated cobot')
        self.grip.publish(True)          # the cobot holds ACME until it is attached to the panel
        self._names = {v: k for k, v in vars(CellHandshake).items() if k.isupper() and isinstance(v, int)}
        self.states = []
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        client.node.create_subscription(CellHandshake, 'cell_handshake', self._on_handshake, latched)

    def _on_handshake(self, msg):
        from acme_msgs.msg import CellHandshake

        name = self._names.get(msg.state, str(msg.state))
        self.states.append(name)
        self._log(f'[cell] handshake {name}{": " + msg.detail if msg.detail else ""}')
        if msg.state == CellHandshake.READY_FOR_PLACEMENT and self._confirm_placement:
            threading.Thread(target=self._confirm, daemon=True).start()
        elif msg.state == CellHandshake.ATTACHED:
            self.grip.publish(False)     # the cobot lets go (compliant): ACME holds by vacuum
        elif msg.state in (CellHandshake.DONE, CellHandshake.FAULT):
            self.grip.publish(True)
            if msg.state == CellHandshake.DONE and self._release:
                threading.Thread(target=self.release_vacuum, daemon=True).start()

    def _confirm(self):
        ok, message = self._client.confirm_placement()
        self._log(f'[cell] cobot placed ACME; confirm_placement: {message}')

    def release_vacuum(self):
        """Ask the sequencer to release the vacuum (the cobot holds ACME)."""
        ok, message = self._client.release()
        self._log(f'[cell] release: {message}')


def _parse_args(argv):
    starts = '\n'.join(f'  {name:<15} python -m {module} '
                       + ' '.join(f'--params-file config/{config}' for config in config_names)
                       for name, module, config_names in GRAPH_NODES)
    parser = program_parser('acme-cell', 'acme_sequencer', __doc__.split('\n\n')[0], CELL_EXIT_CODES,
                            epilog='starts, each in its own process, in the graph namespace (use_sim_time, '
                                   '/clock remapped into it):\n' + starts + f'\n  {RECORDER[0]:<15} python -m '
                                   f'{RECORDER[1]} --per-job (unless --no-record)\nand plays the cobot/PLC '
                                   '(cell_handshake) and the drill client in this process.')
    parser.add_argument('--namespace', default='/acme', help='graph namespace (default /acme)')
    parser.add_argument('--domain', type=int, help='ROS_DOMAIN_ID for the whole graph (default: inherited)')
    parser.add_argument('--speed', type=float, default=7.0, help='sim real-time factor (default 7: about a minute)')
    parser.add_argument('--poses', type=Path, help='poses file (default: the shipped 5 x 10 sample grid); with '
                        '--placement a CAD hole list (CSV of points and normals in the part frame)')
    parser.add_argument('--placement', type=Path, help="the CAD part's placement on ACME (YAML, as acme-drill "
                        "--placement): the sim's panel is then built from the hole list's points and normals, the "
                        'holes a model cannot reach are skipped')
    parser.add_argument('--panel', choices=sorted(CURVED_PANELS) + ['plane'], default='plane',
                        help='the sim\'s panel: plane (the 5 x 10 grid), cylinder (a fuselage barrel of 1 m radius, '
                             'samples/barrel_panel.csv) or saddle (doubly curved, samples/saddle_panel.csv), the '
                             'curved ones drilled from CAD points and normals; holes a model cannot reach are skipped')
    parser.add_argument('--kinematic-model', choices=ak.KINEMATIC_MODELS,
                        help='kinematic model of every node (default: config/kinematics.yaml kinematic_model)')
    parser.add_argument('--holes', type=int, help='drill only the first N holes of the file')
    parser.add_argument('--journal-dir', help='journal directory (default: a fresh temporary one)')
    parser.add_argument('--report-dir', type=Path, default=Path('runs'), help='run report directory (default runs/)')
    parser.add_argument('--log-dir', help='node output to files here (default: a temporary directory)')
    parser.add_argument('--no-avc', action='store_true', help='no AVC node (a machine without the damper)')
    parser.add_argument('--no-record', action='store_true', help='no job recordings (default: one rosbag2/MCAP '
                        'recording per job in <report dir>/recordings, acme-record --per-job)')
    parser.add_argument('--no-progress', action='store_true')
    parser.add_argument('--hmi', action='store_true', help='start the operator panel and print its URL; jobs come '
                        'from the panel until Ctrl-C (no automatic job)')
    return parser.parse_args(argv)


#: --panel: the CAD program, its placement and the sim's panel (the surface the program was made on).
CURVED_PANELS = {
    'cylinder': ('barrel_panel.csv', 'barrel_placement.yaml',
                 {'sim.panel_shape': 'cylinder', 'sim.panel_radius_m': 1.0, 'sim.panel_yaw_rad': math.pi / 2}),
    'saddle': ('saddle_panel.csv', 'saddle_placement.yaml',
               {'sim.panel_shape': 'saddle', 'sim.panel_radius_m': 0.5, 'sim.panel_second_radius_m': 0.5}),
}


def sample_path(name):
    here = Path(__file__).resolve()
    for candidate in (Path('samples') / name, here.parents[3] / 'samples' / name,
                      Path(sys.prefix) / 'share' / 'acme_sequencer' / 'samples' / name):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'samples/{name} not found; pass --poses')


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-cell``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    if args.domain is not None:
        os.environ['ROS_DOMAIN_ID'] = str(args.domain)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

    from .poses import PosesFileError, load_poses

    from .cad import load_cad_holes, load_placement
    from .validation import JobRequest, MachineLimits

    configured = MachineLimits.from_config()
    geometry = ak.Geometry(model=args.kinematic_model) if args.kinematic_model else configured.geometry
    bridge_params, request = {}, JobRequest()
    log_dir = args.log_dir or tempfile.mkdtemp(prefix='acme-cell-logs-')
    Path(log_dir).mkdir(parents=True, exist_ok=True)
    try:
        if args.placement is not None:
            if args.poses is None or args.panel != 'plane':
                print('acme-cell: --placement needs --poses (the CAD hole list) and no --panel', file=sys.stderr)
                return 2
            poses_path = args.poses
            holes = load_cad_holes(poses_path, load_placement(args.placement), geometry, configured.joints)
            bridge_params = _cad_panel(holes, Path(log_dir) / 'cad_panel.csv', geometry)
            holes = holes[:args.holes]
            request = JobRequest(skip_unreachable=True)   # the report names what this model cannot reach
        elif args.panel == 'plane':
            poses_path = args.poses or sample_path('grid_5x10.txt')
            holes = load_poses(poses_path)[:args.holes]
        else:
            program, placement, bridge_params = CURVED_PANELS[args.panel]
            poses_path = args.poses or sample_path(program)
            holes = load_cad_holes(poses_path, load_placement(sample_path(placement)), geometry, configured.joints)
            holes = holes[:args.holes]
            request = JobRequest(skip_unreachable=True)   # the report names what this model cannot reach
    except (PosesFileError, FileNotFoundError) as error:
        print(f'acme-cell: {error}', file=sys.stderr)
        return 2
    journal_dir = args.journal_dir or tempfile.mkdtemp(prefix='acme-journal-')
    record_dir = None if args.no_record else args.report_dir / 'recordings'
    graph = GraphProcesses(args.namespace, args.speed, journal_dir, extra_bridge_params=bridge_params,
                           log_dir=log_dir, kinematic_model=args.kinematic_model, record_dir=record_dir,
                           avc=not args.no_avc)
    died = []

    def on_node_death(error):
        died.append(error)
        os.kill(os.getpid(), signal.SIGUSR1)   # wakes the main thread wherever it waits

    def raise_in_main(signum, frame):
        raise died[0] if signum == signal.SIGUSR1 else _Terminated()

    signal.signal(signal.SIGUSR1, raise_in_main)
    signal.signal(signal.SIGTERM, raise_in_main)
    try:
        domain = os.environ.get('ROS_DOMAIN_ID', '0')
        print(f'acme-cell: starting bridge (sim x{args.speed:g}), kinematics, state publisher, '
              f'{"" if graph.avc else "no "}avc (sim) and sequencer in {graph.namespace} (ROS_DOMAIN_ID={domain}); '
              f'node logs in {log_dir}; ' + (f'one recording per job in {record_dir}' if record_dir else 'no recording'),
              flush=True)
        graph.start()
        graph.watch(on_node_death)
        if args.hmi:
            return _serve_panel(graph, args.report_dir)
        return _drill(args, graph, holes, poses_path, log_dir, geometry, request)
    except NodeDiedError as error:
        print(f'acme-cell: {error}; stopping the other nodes', file=sys.stderr)
        return EXIT_NODE_DIED
    except _Terminated:
        print('acme-cell: SIGTERM: stopping the graph (the bridge ends with the drill off and Z retracted)',
              file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        print('acme-cell: interrupted: stopping the graph (the bridge ends with the drill off and Z retracted)',
              file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)   # a second SIGTERM must not cut the orderly stop short
        graph.stop()


def _drill(args, graph, holes, poses_path, log_dir, geometry, request):
    """Play the cell and drill the job on a started graph; returns the exit status."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from .drill_cli import finish_run, run_with_progress
    from .drill_client import DrillClient
    from .job_naming import job_id_for, program_name

    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    client = DrillClient(graph.namespace, node_name='cell', geometry=geometry)
    try:
        from tqdm import tqdm
        cell = CellSimulator(client, release=False, log=tqdm.write)
        if not client.wait_for_sequencer(30.0):
            print(f'acme-cell: the sequencer did not come up; see {log_dir}', file=sys.stderr)
            return 3
        if graph.avc and not _wait_for_avc(graph.namespace, 120.0):
            print(f'acme-cell: the avc node did not come up; see {log_dir}', file=sys.stderr)
            return 3
        if graph.record_dir and not wait_for_recorder(client.node, graph.namespace, 30.0):
            print(f'acme-cell: the recorder did not come up; see {log_dir}', file=sys.stderr)
            return 3
        panel = 'a panel from its points and normals' if args.placement else f'a {args.panel} panel'
        print(f'acme-cell: drilling {len(holes)} holes of {poses_path} on {panel}, kinematic model '
              f'{geometry.model}', flush=True)
        started = time.monotonic()
        run = run_with_progress(client, holes, job_id_for(program_name(poses_path)), prompt_operator=False,
                                progress=not args.no_progress, program=program_name(poses_path),
                                request=request)
        if run is None:
            return EXIT_INTERRUPTED
        code = finish_run(client, run, args.report_dir)
        if run.status == 'succeeded':
            cell.release_vacuum()   # the cobot holds ACME again: vacuum off, it may lift it
        print(f'acme-cell: {time.monotonic() - started:.1f} s wall at sim x{args.speed:g}')
        return code
    finally:
        client.close()
        rclpy.try_shutdown()


def _wait_for_avc(namespace, timeout_s):
    """True once the AVC node publishes its telemetry (its loop built: seconds of start on a busy machine).

    A node of its own, spun here: a subscription destroyed while another thread's executor waits on
    it kills that executor (rclpy InvalidHandle).
    """
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from acme_msgs.msg import AvcTelemetry

    node = rclpy.create_node('cell_avc_wait', namespace=namespace)
    heard = threading.Event()
    node.create_subscription(AvcTelemetry, 'avc/telemetry', lambda _: heard.set(), 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        deadline = time.monotonic() + timeout_s
        while not heard.is_set() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        return heard.is_set()
    finally:
        executor.shutdown()
        node.destroy_node()


def wait_for_recorder(node, namespace, timeout_s):
    """True once the recorder hears the sequencer's action status (so a job's recording opens with the job)."""
    status = f'{namespace}/drill_sequence/_action/status'
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if any(i.node_name == RECORDER[0] and i.node_namespace == namespace
               for i in node.get_subscriptions_info_by_topic(status)):
            return True
        time.sleep(0.1)
    return False


def _cad_panel(holes, grid_path, geometry):
    """The sim bridge's panel through the CAD holes' points, tangent to their normals (a ``grid`` panel)."""
    from acme_hw_bridge.sim.config import SimConfig
    from acme_hw_bridge.sim.panel import write_point_normal_grid

    # The panel frame is {0} itself; its height origin where the plant puts the apex (nose contact at d1).
    contact_d1_m = SimConfig().panel_contact_d1_m
    write_point_normal_grid(grid_path, [h.position_m for h in holes], [h.normal for h in holes], (0.0, 0.0),
                            contact_d1_m + float(geometry.tcp_offset_m[2]),
                            comment='the CAD hole list of acme-cell --placement, in the sim panel frame')
    return {'sim.panel_shape': 'grid', 'sim.panel_grid_file': str(grid_path), 'sim.panel_apex_xy_m': '[0.0, 0.0]',
            'sim.panel_yaw_rad': 0.0, 'sim.panel_contact_d1_m': contact_d1_m}


def _serve_panel(graph, report_dir):
    """``--hmi``: the graph, its operator panel and the simulated cobot (it grips and lets go, the
    panel confirms placement and releases) until Ctrl-C (or a node's death)."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from .drill_cli import DrillClient

    try:
        url = graph.start_panel('--report-dir', str(report_dir))
    except RuntimeError as error:
        print(f'acme-cell: {error}', file=sys.stderr)
        return 3
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    client = DrillClient(graph.namespace, node_name='cell')
    try:
        CellSimulator(client, release=False, confirm=False)
        print(f'acme-cell: operator panel at {url} (run jobs from it; Ctrl-C stops the cell)', flush=True)
        while True:
            time.sleep(1.0)
    finally:
        client.close()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
