"""`acme-ur-cell`: ACME on a Universal Robots cobot drilling two panels, launch-free, in simulation.

Starts the ACME graph (sim bridge, kinematics, state publisher, avc, sequencer and the recorder, as
``acme-cell``: one recording per panel's job in ``runs/recordings`` unless ``--no-record``) and a
mock UR (``acme-ur-mock``: ur_robot_driver's dashboard and I/O interfaces), then runs the cell
program below against them, through the same interfaces a real UR driver offers. Every process it
starts ends with it, however it ends (a parent-death signal, :mod:`acme_common.processes`).

    for each panel:
        UR   load_program place_acme.urp, play, wait until robot_program_running is false
        ACME drill_holes(panel)  -> READY_FOR_PLACEMENT -> confirm_placement
        ACME ATTACHED            -> UR set_io(tool out 0 off: gripper open), compliant.urp
        ACME drills the panel    -> DONE (or FAULT: drill off, Z retracted, vacuum on)
        UR   grip_acme.urp, set_io(tool out 0 on: gripper closed), seen in io_states -> ACME cobot_grip closed
        ACME release             -> RELEASED (vacuum off; refused while cobot_grip is open)
        UR   lift_acme.urp; next panel (after a fault: the cell stops, the panel is reported)

``--fault-on-second`` injects a suction seal loss on the second panel while it drills: ACME makes
itself safe, the cell takes ACME back and stops.
"""
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

from acme_common.cli import exits_quietly_on_closed_pipe, program_parser

__all__ = ['main', 'UrClient', 'run_cell']
EXIT_CODES = {0: 'both panels drilled', 1: 'a panel failed (fault or hole)', 2: 'bad input',
              3: 'the graph (its recorder included) or the UR did not come up'}

GRIPPER_PIN = 16            # ur_msgs/SetIO PIN_TOOL_DOUT0


class UrClient:
    """The cell program's side of ur_robot_driver: dashboard programs and the I/O controller."""

    def __init__(self, node, namespace='/'):
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import Bool
        from std_srvs.srv import Trigger
        from ur_dashboard_msgs.srv import Load
        from ur_msgs.msg import IOStates
        from ur_msgs.srv import SetIO

        from acme_sequencer.cobot_grip import GripPublisher

        base = '/' + namespace.strip('/')
        base = '' if base == '/' else base
        self._node = node
        self._play = node.create_client(Trigger, f'{base}/dashboard_client/play')
        self._stop = node.create_client(Trigger, f'{base}/dashboard_client/stop')
        self._load = node.create_client(Load, f'{base}/dashboard_client/load_program')
        self._set_io = node.create_client(SetIO, f'{base}/io_and_status_controller/set_io')
        self._types = {'Trigger': Trigger, 'Load': Load, 'SetIO': SetIO}
        self._running = threading.Condition()
        self.program_running = None
        self._program_started = False
        # A short program's true and false may both come before run_program looks (compliant.urp: 0.05 s at
        # x10): depth 10 keeps the true, the callback keeps that it came. With depth 1 a busy machine kept only
        # the false, and the program looked never started.
        latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
        node.create_subscription(Bool, f'{base}/io_and_status_controller/robot_program_running', self._on_running,
                                 latched)
        # The gripper as the robot's tool I/O reports it goes to ACME's cobot_grip (release needs it closed).
        self.grip = GripPublisher(node, f'UR tool digital output {GRIPPER_PIN - 16}')
        node.create_subscription(IOStates, f'{base}/io_and_status_controller/io_states', self._on_io, 10)

    def _on_io(self, msg):
        closed = next((d.state for d in msg.digital_out_states if d.pin == GRIPPER_PIN), None)
        if closed is not None:
            with self._running:
                self.grip.publish(bool(closed))
                self._running.notify_all()

    def _on_running(self, msg):
        with self._running:
            self.program_running = msg.data
            self._program_started = self._program_started or msg.data   # kept: its end may follow before we look
            self._running.notify_all()

    def wait_until_ready(self, timeout_s=20.0):
        deadline = time.monotonic() + timeout_s
        return all(c.wait_for_service(timeout_sec=max(deadline - time.monotonic(), 0.1))
                   for c in (self._play, self._stop, self._load, self._set_io))

    def _call(self, client, request, timeout_s=20.0):
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _: done.set())
        if not done.wait(timeout_s):
            raise RuntimeError(f'no answer from {client.srv_name}')
        return future.result()

    def run_program(self, name, timeout_s=120.0):
        """load_program + play, then wait until the program has ended; RuntimeError with the UR's answer."""
        answer = self._call(self._load, self._types['Load'].Request(filename=name))
        if not answer.success:
            raise RuntimeError(f'load_program {name}: {answer.answer}')
        with self._running:
            self.program_running = None          # the next latched value is this program's
            self._program_started = False
        answer = self._call(self._play, self._types['Trigger'].Request())
        if not answer.success:
            raise RuntimeError(f'play {name}: {answer.message}')
        deadline = time.monotonic() + timeout_s
        with self._running:
            while True:
                if self._program_started and self.program_running is False:
                    return
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise RuntimeError(f'{name} did not finish within {timeout_s:g} s')
                self._running.wait(min(remaining, 0.1))

    def set_gripper(self, closed, timeout_s=10.0):
        """Set the gripper's tool output and wait until the robot's io_states report it."""
        request = self._types['SetIO'].Request(fun=1, pin=GRIPPER_PIN, state=1.0 if closed else 0.0)
        if not self._call(self._set_io, request).success:
            raise RuntimeError('set_io refused')
        with self._running:
            if not self._running.wait_for(lambda: self.grip.closed is closed, timeout_s):
                raise RuntimeError(f'the gripper output did not read {"closed" if closed else "open"} '
                                   f'within {timeout_s:g} s')


def _wait_handshake(acme, states, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        handshake = acme.get_handshake()
        if handshake is not None and handshake.state in states:
            return handshake
        if acme.is_task_complete():
            return acme.get_handshake()
        time.sleep(0.02)
    return None


def run_cell(acme, ur, panels, job_prefix, inject_fault=None, log=print):
    """Drill ``panels`` (lists of HolePose) with the UR placing and lifting ACME.

    ``inject_fault(panel_index, feedback)`` may inject a fault (called on every feedback).
    Returns the list of (panel index, TaskResult, DrillSequence.Result).
    """
    from acme_msgs.msg import CellHandshake
    from acme_sequencer.commander import TaskResult

    outcomes = []
    for index, holes in enumerate(panels):
        log(f'[cell] panel {index + 1}: UR places ACME (place_acme.urp)')
        ur.run_program('place_acme.urp')
        callback = (lambda f, i=index: inject_fault(i, f)) if inject_fault else None
        if not acme.drill_holes(holes, f'{job_prefix}-panel{index + 1}', feedback_callback=callback):
            raise RuntimeError('the sequencer refused the job')
        if _wait_handshake(acme, {CellHandshake.READY_FOR_PLACEMENT}, 60.0) is None:
            raise RuntimeError('ACME never asked for placement')
        ok, message = acme.confirm_placement()
        log(f'[cell] ACME placed: confirm_placement: {message}')
        attached = _wait_handshake(acme, {CellHandshake.ATTACHED, CellHandshake.DRILLING}, 60.0)
        if attached is not None and attached.state in (CellHandshake.ATTACHED, CellHandshake.DRILLING):
            ur.set_gripper(closed=False)
            ur.run_program('compliant.urp')
            log('[cell] ACME attached: UR gripper open, compliant')
        result = acme.wait_until_complete()
        job = acme.get_job_result()
        outcomes.append((index, result, job))
        log(f'[cell] panel {index + 1}: {result.name}: {job.message if job else ""}')
        ur.run_program('grip_acme.urp')
        ur.set_gripper(closed=True)
        ok, message = acme.release()
        log(f'[cell] UR holds ACME; release: {message}')
        ur.run_program('lift_acme.urp')
        log(f'[cell] panel {index + 1}: UR lifted ACME')
        if result is not TaskResult.SUCCEEDED:
            log(f'[cell] stopping: panel {index + 1} not complete; ACME is safe (drill off, Z retracted) and lifted')
            break
    return outcomes


def _parse_args(argv):
    summary, _, epilog = __doc__.partition('\n\n')
    parser = program_parser('acme-ur-cell', 'acme_ur', summary, EXIT_CODES, epilog)
    parser.add_argument('--namespace', default='/acme', help='ACME graph namespace (default /acme)')
    parser.add_argument('--speed', type=float, default=7.0, help='sim real-time factor (default 7)')
    parser.add_argument('--poses', type=Path, help='poses file (default: the shipped 5 x 10 grid)')
    parser.add_argument('--holes', type=int, default=3, help='holes per panel (default 3)')
    parser.add_argument('--drill-time', type=float, default=0.0, metavar='S', help='drill time per hole, s')
    parser.add_argument('--fault-on-second', action='store_true', help='seal loss on the second panel mid-hole')
    parser.add_argument('--journal-dir', help='journal directory (default: a fresh temporary one)')
    parser.add_argument('--log-dir', help='node output (default: a temporary directory)')
    parser.add_argument('--record-dir', type=Path, default=Path('runs/recordings'),
                        help='one rosbag2/MCAP recording per job here (default runs/recordings)')
    parser.add_argument('--no-record', action='store_true', help='no job recordings')
    return parser.parse_args(argv)


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-ur-cell``."""
    args = _parse_args(sys.argv[1:] if argv is None else argv)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import subprocess

    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from acme_common.processes import start_child
    from acme_sequencer.cell import GraphProcesses, sample_path, wait_for_recorder
    from acme_sequencer.commander import AcmeCommander, TaskResult
    from acme_sequencer.poses import PosesFileError, load_poses

    try:
        holes = load_poses(args.poses or sample_path('grid_5x10.txt'))
    except (PosesFileError, FileNotFoundError) as error:
        print(f'acme-ur-cell: {error}', file=sys.stderr)
        return 2
    if args.holes < 1 or 2 * args.holes > len(holes):
        print(f'acme-ur-cell: --holes must be 1..{len(holes) // 2}', file=sys.stderr)
        return 2
    panels = [holes[:args.holes], holes[args.holes:2 * args.holes]]
    log_dir = args.log_dir or tempfile.mkdtemp(prefix='acme-ur-cell-logs-')
    graph = GraphProcesses(args.namespace, args.speed, args.journal_dir or tempfile.mkdtemp(prefix='acme-journal-'),
                           extra_sequencer_params={'drill_time_s': args.drill_time} if args.drill_time else None,
                           log_dir=log_dir, record_dir=None if args.no_record else args.record_dir).start()
    ur_process = start_child([sys.executable, '-m', 'acme_ur.ur_mock', '--speed', repr(args.speed)],
                             stdout=open(Path(log_dir) / 'ur_mock.log', 'ab'), stderr=subprocess.STDOUT)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    acme = AcmeCommander(graph.namespace, node_name='ur_cell')
    ur = UrClient(acme.node)
    fault_sent = threading.Event()

    def inject(panel, feedback):
        if args.fault_on_second and panel == 1 and feedback.phase == 'drilling' and not fault_sent.is_set():
            fault_sent.set()
            threading.Thread(target=_inject_seal_loss, args=(acme.node,), daemon=True).start()
    try:
        if not (acme.wait_until_active(30.0) and ur.wait_until_ready(30.0)
                and (graph.record_dir is None or wait_for_recorder(acme.node, graph.namespace, 30.0))):
            print(f'acme-ur-cell: the graph or the UR did not come up; see {log_dir}', file=sys.stderr)
            return 3
        print(f'acme-ur-cell: two panels of {args.holes} holes, sim x{args.speed:g}; node logs in {log_dir}')
        outcomes = run_cell(acme, ur, panels, f'ur-cell-{int(time.time())}', inject)
        done = [o for o in outcomes if o[1] is TaskResult.SUCCEEDED]
        print(f'acme-ur-cell: {len(done)} of {len(panels)} panels drilled')
        return 0 if len(done) == len(panels) else 1
    except RuntimeError as error:
        print(f'acme-ur-cell: {error}', file=sys.stderr)
        return 1
    finally:
        acme.destroy()
        rclpy.try_shutdown()
        ur_process.terminate()
        ur_process.wait(5)
        graph.stop()


def _inject_seal_loss(node):
    """The fault of the second panel: suction cup 2 loses its seal (the sim bridge's inject_fault)."""
    from acme_msgs.srv import InjectFault
    client = node.create_client(InjectFault, 'inject_fault')
    if client.wait_for_service(timeout_sec=5.0):
        client.call_async(InjectFault.Request(fault='seal_loss', target='cup_2'))
        print('[cell] fault injected: seal loss on cup_2')


if __name__ == '__main__':
    sys.exit(main())
