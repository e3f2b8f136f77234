"""`acme-cell`: the whole ACME graph in simulation, launch-free, drilling the shipped sample grid.

Starts three processes in the namespace (default ``/acme``), each with ``/clock:=<ns>/clock``:
the bridge (sim backend, autostart, ``sim.real_time_factor`` = ``--speed``), the kinematics node and
the sequencer; then plays the cell in this process: a simulated cobot/PLC that answers the
``cell_handshake`` (confirms placement on READY_FOR_PLACEMENT, releases after DONE) while the drill
client sends the job and shows its progress. Prints the per-hole table and the cycle-time summary,
writes the run report, stops the graph (Ctrl-C cancels the job safely first).

Two graphs side by side: ``acme-cell --namespace /acme2`` (same domain, separate names and clocks) or
``--domain 7`` (another ROS domain). This is what ``make demo`` runs.

``acme-cell --hmi`` starts the graph and the operator panel (``acme-hmi``, package acme_hmi) and prints
the panel's URL; the jobs then come from the panel (placement confirmed there) until Ctrl-C.
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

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
                 extra_bridge_params=None, env=None, log_dir=None):
        self.namespace = '/' + namespace.strip('/')
        self.speed = speed
        self.journal_dir = journal_dir
        self.extra_sequencer_params = dict(extra_sequencer_params or {})
        self.extra_bridge_params = dict(extra_bridge_params or {})
        self.env = dict(os.environ if env is None else env)
        self.log_dir = log_dir
        self.processes = {}

    def start(self):
        """Start every node (the sequencer may be restarted alone with :meth:`start_sequencer`)."""
        self._spawn('bridge', 'acme_hw_bridge.bridge_node', 'bridge.yaml',
                    {'autostart': 'true', 'sim.real_time_factor': repr(float(self.speed)), **self.extra_bridge_params})
        self._spawn('kinematics', 'acme_kinematics.kinematics_node', 'kinematics.yaml', {})
        self.start_sequencer()
        return self

    def start_sequencer(self):
        """(Re)start the sequencer process."""
        params = dict(self.extra_sequencer_params)
        if self.journal_dir:
            params['journal_dir'] = self.journal_dir
        self._spawn('sequencer', 'acme_sequencer.sequencer_node', 'sequencer.yaml', params)

    def start_panel(self, *panel_args, timeout_s=60.0):
        """Start the operator panel of this graph (``acme-hmi`` with ``panel_args``); returns the URL it prints."""
        log_path = Path(self.log_dir or tempfile.mkdtemp(prefix='acme-hmi-')) / 'hmi.log'
        start = log_path.stat().st_size if log_path.exists() else 0
        with open(log_path, 'ab') as output:
            self.processes['hmi'] = subprocess.Popen(
                [sys.executable, '-m', 'acme_hmi.hmi_node', '--namespace', self.namespace, *panel_args], env=self.env,
                stdout=output, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and self.processes['hmi'].poll() is None:
            match = re.search(r' at (http://\S+)', log_path.read_text(errors='replace')[start:])
            if match:
                return match[1]
            time.sleep(0.1)
        raise RuntimeError(f'the operator panel did not start; see {log_path}')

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

    def _spawn(self, name, module, config_name, params):
        args = [sys.executable, '-m', module, '--ros-args', '-r', f'__ns:={self.namespace}',
                '-r', f'/clock:={self.namespace}/clock']
        config = _config(config_name)
        if config:
            args += ['--params-file', config]
        for key, value in params.items():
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
    parser.add_argument('--holes', type=int, help='drill only the first N holes of the file')
    parser.add_argument('--journal-dir', help='journal directory (default: a fresh temporary one)')
    parser.add_argument('--report-dir', type=Path, default=Path('runs'), help='run report directory (default runs/)')
    parser.add_argument('--log-dir', help='node output to files here (default: a temporary directory)')
    parser.add_argument('--no-progress', action='store_true')
    parser.add_argument('--hmi', action='store_true', help='start the operator panel and print its URL; jobs come '
                        'from the panel until Ctrl-C (no automatic job)')
    return parser.parse_args(argv)


def _sample_poses():
    here = Path(__file__).resolve()
    for candidate in (Path('samples/grid_5x10.txt'), here.parents[3] / 'samples' / 'grid_5x10.txt',
                      Path(sys.prefix) / 'share' / 'acme_sequencer' / 'samples' / 'grid_5x10.txt'):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError('samples/grid_5x10.txt not found; pass --poses')


def main(argv=None):
    """Entry point of ``acme-cell``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    if args.domain is not None:
        os.environ['ROS_DOMAIN_ID'] = str(args.domain)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from .drill_cli import DrillClient, finish_run, job_id_for, program_name, run_with_progress
    from .poses import PosesFileError, load_poses

    try:
        poses_path = args.poses or _sample_poses()
        holes = load_poses(poses_path)[:args.holes]
    except (PosesFileError, FileNotFoundError) as error:
        print(f'acme-cell: {error}', file=sys.stderr)
        return 2
    journal_dir = args.journal_dir or tempfile.mkdtemp(prefix='acme-journal-')
    log_dir = args.log_dir or tempfile.mkdtemp(prefix='acme-cell-logs-')
    graph = GraphProcesses(args.namespace, args.speed, journal_dir, log_dir=log_dir)
    print(f'acme-cell: starting bridge (sim x{args.speed:g}), kinematics and sequencer in {graph.namespace} '
          f'(ROS_DOMAIN_ID={os.environ.get("ROS_DOMAIN_ID", "0")}); node logs in {log_dir}')
    graph.start()
    if args.hmi:
        return _serve_panel(graph, args.report_dir)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    client = DrillClient(graph.namespace, node_name='cell')
    try:
        from tqdm import tqdm
        cell = CellSimulator(client, release=False, log=tqdm.write)
        if not client.wait_for_sequencer(30.0):
            print(f'acme-cell: the sequencer did not come up; see {log_dir}', file=sys.stderr)
            return 3
        print(f'acme-cell: drilling {len(holes)} holes of {poses_path}')
        started = time.monotonic()
        run = run_with_progress(client, holes, job_id_for(program_name(poses_path)), prompt_operator=False,
                                progress=not args.no_progress, program=program_name(poses_path))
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


def _serve_panel(graph, report_dir):
    """``--hmi``: the graph and its operator panel until Ctrl-C."""
    try:
        url = graph.start_panel('--report-dir', str(report_dir))
        print(f'acme-cell: operator panel at {url} (run jobs from it; Ctrl-C stops the cell)', flush=True)
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        return 0
    except RuntimeError as error:
        print(f'acme-cell: {error}', file=sys.stderr)
        return 3
    finally:
        graph.stop()


if __name__ == '__main__':
    sys.exit(main())
