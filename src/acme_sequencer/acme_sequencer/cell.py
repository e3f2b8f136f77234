"""`acme-cell`: the whole ACME graph in simulation, launch-free, drilling the shipped sample grid.

Starts three processes in the namespace (default ``/acme``), each with ``/clock:=<ns>/clock``:
the bridge (sim backend, autostart, ``sim.real_time_factor`` = ``--speed``), the kinematics node and
the sequencer; then plays the cell in this process: a simulated cobot/PLC that answers the
``cell_handshake`` (confirms placement on READY_FOR_PLACEMENT, releases after DONE) while the drill
client sends the job and shows its progress. Prints the per-hole table and the cycle-time summary,
writes the run report, stops the graph (Ctrl-C cancels the job safely first).

Curved panels: ``acme-cell --panel cylinder`` (a fuselage barrel) or ``--panel saddle`` (doubly
curved) gives the sim that surface and drills the matching CAD sample (points and normals);
``--kinematic-model gimbal`` switches every node to the gimbal model, which follows the saddle's
normals that Table 4-1's chain cannot (those holes are skipped, and the report says why).

Two graphs side by side: ``acme-cell --namespace /acme2`` (same domain, separate names and clocks) or
``--domain 7`` (another ROS domain). This is what ``make demo`` runs.
"""
import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import acme_kinematics as ak

__all__ = ['main', 'GraphProcesses', 'CellSimulator']


def _config(name):
    from acme_msgs_py.config_files import find_config
    try:
        return str(find_config(name))
    except FileNotFoundError:
        return None


class GraphProcesses:
    """The bridge, kinematics and sequencer nodes of one ACME graph, each in its own process.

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
    """

    def __init__(self, namespace='/acme', speed=1.0, journal_dir=None, extra_sequencer_params=None,
                 extra_bridge_params=None, env=None, log_dir=None, kinematic_model=None):
        self.namespace = '/' + namespace.strip('/')
        self.speed = speed
        self.journal_dir = journal_dir
        self.extra_sequencer_params = dict(extra_sequencer_params or {})
        self.extra_bridge_params = dict(extra_bridge_params or {})
        self.env = dict(os.environ if env is None else env)
        self.log_dir = log_dir
        # One switch for the whole graph; None keeps config/kinematics.yaml's.
        self.common_params = {ak.MODEL_PARAMETER: kinematic_model} if kinematic_model else {}
        self.processes = {}

    def start(self):
        """Start every node (the sequencer may be restarted alone with :meth:`start_sequencer`)."""
        # kinematics.yaml's /** section (kinematic_model) reaches every node that computes kinematics.
        self._spawn('bridge', 'acme_hw_bridge.bridge_node', ('bridge.yaml', 'kinematics.yaml'),
                    {'autostart': 'true', 'sim.real_time_factor': repr(float(self.speed)), **self.extra_bridge_params})
        self._spawn('kinematics', 'acme_kinematics.kinematics_node', ('kinematics.yaml',), {})
        self.start_sequencer()
        return self

    def start_sequencer(self):
        """(Re)start the sequencer process."""
        params = dict(self.extra_sequencer_params)
        if self.journal_dir:
            params['journal_dir'] = self.journal_dir
        self._spawn('sequencer', 'acme_sequencer.sequencer_node', ('sequencer.yaml', 'kinematics.yaml'), params)

    def kill(self, name):
        """SIGKILL one node (a crash), and reap it."""
        process = self.processes.pop(name)
        process.kill()
        process.wait()

    def stop(self, timeout_s=5.0):
        """SIGINT every node (they shut down safely), then SIGKILL what is left."""
        for process in self.processes.values():
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + timeout_s
        for process in self.processes.values():
            try:
                process.wait(max(deadline - time.monotonic(), 0.1))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        self.processes.clear()

    def _spawn(self, name, module, config_names, params):
        args = [sys.executable, '-m', module, '--ros-args', '-r', f'__ns:={self.namespace}',
                '-r', f'/clock:={self.namespace}/clock']
        for config in filter(None, map(_config, config_names)):
            args += ['--params-file', config]
        for key, value in {**self.common_params, **params}.items():
            args += ['-p', f'{key}:={value}']
        if name != 'bridge':
            args += ['-p', 'use_sim_time:=true']
        output = None
        if self.log_dir:
            output = open(Path(self.log_dir) / f'{name}.log', 'ab')
        self.processes[name] = subprocess.Popen(args, env=self.env, stdout=output, stderr=subprocess.STDOUT
                                                if output else None, start_new_session=True)


class CellSimulator:
    """A stand-in for the cobot program / cell PLC: answers the sequencer's cell_handshake.

    READY_FOR_PLACEMENT -> (the cobot places ACME) -> confirm_placement; DONE -> (the cobot grips)
    release (vacuum off), at once with ``release=True``, else when :meth:`release_vacuum` is called.
    """

    def __init__(self, client, release=True, log=print):
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

        from acme_msgs_py.msg import CellHandshake

        self._client = client
        self._release = release
        self._log = log
        self._names = {v: k for k, v in vars(CellHandshake).items() if k.isupper() and isinstance(v, int)}
        self.states = []
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        client.node.create_subscription(CellHandshake, 'cell_handshake', self._on_handshake, latched)

    def _on_handshake(self, msg):
        from acme_msgs_py.msg import CellHandshake

        name = self._names.get(msg.state, str(msg.state))
        self.states.append(name)
        self._log(f'[cell] handshake {name}{": " + msg.detail if msg.detail else ""}')
        if msg.state == CellHandshake.READY_FOR_PLACEMENT:
            threading.Thread(target=self._confirm, daemon=True).start()
        elif msg.state == CellHandshake.DONE and self._release:
            threading.Thread(target=self.release_vacuum, daemon=True).start()

    def _confirm(self):
        ok, message = self._client.confirm_placement()
        self._log(f'[cell] cobot placed ACME; confirm_placement: {message}')

    def release_vacuum(self):
        """Ask the sequencer to release the vacuum (the cobot holds ACME)."""
        ok, message = self._client.release()
        self._log(f'[cell] release: {message}')


def _parse_args(argv):
    parser = argparse.ArgumentParser(prog='acme-cell', description=__doc__.split('\n\n')[0])
    parser.add_argument('--namespace', default='/acme', help='graph namespace (default /acme)')
    parser.add_argument('--domain', type=int, help='ROS_DOMAIN_ID for the whole graph (default: inherited)')
    parser.add_argument('--speed', type=float, default=7.0, help='sim real-time factor (default 7: about a minute)')
    parser.add_argument('--poses', type=Path, help='poses file (default: the shipped 5 x 10 sample grid)')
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
    parser.add_argument('--no-progress', action='store_true')
    return parser.parse_args(argv)


#: --panel: the CAD program, its placement and the sim's panel (the surface the program was made on).
CURVED_PANELS = {
    'cylinder': ('barrel_panel.csv', 'barrel_placement.yaml',
                 {'sim.panel_shape': 'cylinder', 'sim.panel_radius_m': 1.0, 'sim.panel_yaw_rad': math.pi / 2}),
    'saddle': ('saddle_panel.csv', 'saddle_placement.yaml',
               {'sim.panel_shape': 'saddle', 'sim.panel_radius_m': 0.5, 'sim.panel_second_radius_m': 0.5}),
}


def _sample(name):
    here = Path(__file__).resolve()
    for candidate in (Path('samples') / name, here.parents[3] / 'samples' / name,
                      Path(sys.prefix) / 'share' / 'acme_sequencer' / 'samples' / name):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'samples/{name} not found; pass --poses')


def main(argv=None):
    """Entry point of ``acme-cell``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    if args.domain is not None:
        os.environ['ROS_DOMAIN_ID'] = str(args.domain)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from .drill_cli import DrillClient, default_job_id, finish_run, run_with_progress
    from .poses import PosesFileError, load_poses

    from .cad import load_cad_holes, load_placement
    from .validation import JobRequest, MachineLimits

    configured = MachineLimits.from_config()
    geometry = ak.Geometry(model=args.kinematic_model) if args.kinematic_model else configured.geometry
    bridge_params, request = {}, JobRequest()
    try:
        if args.panel == 'plane':
            poses_path = args.poses or _sample('grid_5x10.txt')
            holes = load_poses(poses_path)[:args.holes]
        else:
            program, placement, bridge_params = CURVED_PANELS[args.panel]
            poses_path = args.poses or _sample(program)
            holes = load_cad_holes(poses_path, load_placement(_sample(placement)), geometry, configured.joints)
            holes = holes[:args.holes]
            request = JobRequest(skip_unreachable=True)   # the report names what this model cannot reach
    except (PosesFileError, FileNotFoundError) as error:
        print(f'acme-cell: {error}', file=sys.stderr)
        return 2
    journal_dir = args.journal_dir or tempfile.mkdtemp(prefix='acme-journal-')
    log_dir = args.log_dir or tempfile.mkdtemp(prefix='acme-cell-logs-')
    graph = GraphProcesses(args.namespace, args.speed, journal_dir, extra_bridge_params=bridge_params,
                           log_dir=log_dir, kinematic_model=args.kinematic_model)
    print(f'acme-cell: starting bridge (sim x{args.speed:g}), kinematics and sequencer in {graph.namespace} '
          f'(ROS_DOMAIN_ID={os.environ.get("ROS_DOMAIN_ID", "0")}); node logs in {log_dir}')
    graph.start()
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    client = DrillClient(graph.namespace, node_name='cell', geometry=geometry)
    try:
        from tqdm import tqdm
        cell = CellSimulator(client, release=False, log=tqdm.write)
        if not client.wait_for_sequencer(30.0):
            print(f'acme-cell: the sequencer did not come up; see {log_dir}', file=sys.stderr)
            return 3
        print(f'acme-cell: drilling {len(holes)} holes of {poses_path} on a {args.panel} panel, kinematic model '
              f'{geometry.model}')
        started = time.monotonic()
        run = run_with_progress(client, holes, default_job_id(poses_path), prompt_operator=False,
                                progress=not args.no_progress, request=request)
        if run is None:
            return 130
        code = finish_run(client, run, args.report_dir)
        if run.status == 'succeeded':
            cell.release_vacuum()   # the cobot holds ACME again: vacuum off, it may lift it
        print(f'acme-cell: {time.monotonic() - started:.1f} s wall at sim x{args.speed:g}')
        return code
    finally:
        client.close()
        rclpy.try_shutdown()
        graph.stop()


if __name__ == '__main__':
    sys.exit(main())
