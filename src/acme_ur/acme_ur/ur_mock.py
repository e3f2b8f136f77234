"""`acme-ur-mock`: a stand-in for a Universal Robots cobot behind ``ur_robot_driver``, with the driver's
interface names and types, so that a cell program written against the mock runs against the real driver.

Nodes (in the UR's namespace, default ``/``, as the driver's launch file names them):

- ``dashboard_client``: services ``~/play``, ``~/stop``, ``~/pause``, ``~/power_on``, ``~/power_off``,
  ``~/brake_release`` (std_srvs/Trigger), ``~/load_program`` (ur_dashboard_msgs/Load),
  ``~/get_loaded_program`` (GetLoadedProgram), ``~/program_state`` (GetProgramState),
  ``~/program_running`` (IsProgramRunning), ``~/get_robot_mode`` (GetRobotMode);
- ``io_and_status_controller``: ``~/set_io`` (ur_msgs/SetIO), ``~/io_states`` (ur_msgs/IOStates,
  10 Hz), ``~/robot_program_running`` (std_msgs/Bool, latched), ``~/robot_mode`` (RobotMode, latched),
  ``~/resend_robot_program`` and ``~/hand_back_control`` (Trigger).

The robot itself is :class:`UrRobot`: programs are ``<name>.urp`` files of a known duration
(parameter ``programs``: ``["place_acme.urp:2.0", ...]`` in seconds, divided by ``speed``); ``play``
runs the loaded one, which ends by itself (``robot_program_running`` goes false) or is stopped.
Like the real dashboard server, ``play`` without power or with no program loaded fails with an answer
saying why; ``load_program`` of an unknown file fails.
"""
from dataclasses import dataclass, field
import sys
import threading
import time

from acme_common.cli import exits_quietly_on_closed_pipe, program_parser

__all__ = ['UrRobot', 'UrMock', 'DEFAULT_PROGRAMS', 'main']

#: The cell example's programs and their durations at speed 1 (s).
DEFAULT_PROGRAMS = ('place_acme.urp:3.0', 'compliant.urp:0.5', 'grip_acme.urp:0.5', 'lift_acme.urp:2.0')
DIGITAL_PINS = 18          # standard 0-7, configurable 8-15, tool 16-17 (ur_msgs/SetIO)


@dataclass
class UrRobot:
    """The mock robot's state (no ROS): power, loaded program, the running one, digital outputs."""

    programs: dict
    robot_mode: int = 7                      # RUNNING (powered, brakes released)
    loaded: str = ''
    running: str = ''
    ends_at: float = 0.0
    digital_out: list = field(default_factory=lambda: [False] * DIGITAL_PINS)
    history: list = field(default_factory=list)     # (time, event) for tests and logs

    @classmethod
    def from_specs(cls, specs, speed=1.0):
        """``["name.urp:seconds", ...]`` (durations divided by ``speed``); ValueError names a bad entry."""
        if not speed > 0:
            raise ValueError(f'speed > 0 expected, got {speed}')
        programs = {}
        for spec in specs:
            name, _, seconds = str(spec).rpartition(':')
            try:
                programs[name] = float(seconds) / speed
            except ValueError:
                raise ValueError(f'programs: "<name>.urp:<seconds>" expected, got {spec!r}') from None
            if not name.endswith('.urp') or not programs[name] >= 0:
                raise ValueError(f'programs: "<name>.urp:<seconds>" expected, got {spec!r}')
        return cls(programs)

    def update(self, now):
        """End the running program when its time is up."""
        if self.running and now >= self.ends_at:
            self.history.append((now, f'finished {self.running}'))
            self.running = ''

    def load(self, name, now):
        if name not in self.programs:
            return False, f'File {name} not found'
        if self.running:
            return False, f'Cannot load {name}: {self.running} is running'
        self.loaded = name
        self.history.append((now, f'loaded {name}'))
        return True, f'Loading program: {name}'

    def play(self, now):
        if self.robot_mode != 7:
            return False, 'Failed to execute: play (robot is not running: power on and release the brakes)'
        if not self.loaded:
            return False, 'Failed to execute: play (no program loaded)'
        self.running, self.ends_at = self.loaded, now + self.programs[self.loaded]
        self.history.append((now, f'play {self.loaded}'))
        return True, 'Starting program'

    def stop(self, now):
        if self.running:
            self.history.append((now, f'stopped {self.running}'))
        self.running = ''
        return True, 'Stopped'

    def set_digital_out(self, pin, state, now):
        if not 0 <= pin < DIGITAL_PINS:
            return False
        self.digital_out[pin] = bool(state)
        self.history.append((now, f'digital_out {pin} {"on" if state else "off"}'))
        return True


class UrMock:
    """The two driver nodes around one :class:`UrRobot` (build inside an initialised rclpy context)."""

    def __init__(self, robot, namespace='/', context=None):
        from rclpy.node import Node
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import Bool
        from std_srvs.srv import Trigger
        from ur_dashboard_msgs.msg import RobotMode
        from ur_dashboard_msgs.srv import GetLoadedProgram, GetProgramState, GetRobotMode, IsProgramRunning, Load
        from ur_msgs.msg import IOStates
        from ur_msgs.srv import SetIO

        self.robot = robot
        self._lock = threading.Lock()
        self._types = {'Bool': Bool, 'IOStates': IOStates, 'RobotMode': RobotMode}
        self.dashboard = Node('dashboard_client', namespace=namespace, context=context)
        self.io = Node('io_and_status_controller', namespace=namespace, context=context)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
        self._running_pub = self.io.create_publisher(Bool, '~/robot_program_running', latched)
        self._mode_pub = self.io.create_publisher(RobotMode, '~/robot_mode', latched)
        self._io_pub = self.io.create_publisher(IOStates, '~/io_states', 10)
        d = self.dashboard
        for name, action in (('play', robot.play), ('stop', robot.stop), ('pause', robot.stop)):
            d.create_service(Trigger, f'~/{name}', self._trigger(action))
        for name, mode in (('power_on', 5), ('power_off', 3), ('brake_release', 7)):
            d.create_service(Trigger, f'~/{name}', self._trigger(self._set_mode(mode)))
        d.create_service(Load, '~/load_program', self._on_load)
        d.create_service(GetLoadedProgram, '~/get_loaded_program', self._on_get_loaded)
        d.create_service(GetProgramState, '~/program_state', self._on_program_state)
        d.create_service(IsProgramRunning, '~/program_running', self._on_program_running)
        d.create_service(GetRobotMode, '~/get_robot_mode', self._on_robot_mode)
        self.io.create_service(SetIO, '~/set_io', self._on_set_io)
        for name in ('resend_robot_program', 'hand_back_control'):
            self.io.create_service(Trigger, f'~/{name}', self._trigger(lambda now: (True, 'ok')))
        self._last_running = None
        self.io.create_timer(0.1, self._tick)
        self._tick()

    @property
    def nodes(self):
        return [self.dashboard, self.io]

    def _now(self):
        return time.monotonic()

    def _tick(self):
        with self._lock:
            self.robot.update(self._now())
            running, mode, outputs = bool(self.robot.running), self.robot.robot_mode, list(self.robot.digital_out)
        if running != self._last_running:
            self._last_running = running
            self._running_pub.publish(self._types['Bool'](data=running))
            self._mode_pub.publish(self._types['RobotMode'](mode=mode))
        from ur_msgs.msg import Digital
        self._io_pub.publish(self._types['IOStates'](
            digital_out_states=[Digital(pin=i, state=s) for i, s in enumerate(outputs)],
            digital_in_states=[Digital(pin=i, state=False) for i in range(DIGITAL_PINS)]))

    def _trigger(self, action):
        def callback(request, response):
            with self._lock:
                response.success, response.message = action(self._now())
            self._tick()
            return response
        return callback

    def _set_mode(self, mode):
        def action(now):
            self.robot.robot_mode = mode
            return True, {5: 'Powering on', 3: 'Powering off', 7: 'Brake releasing'}[mode]
        return action

    def _on_load(self, request, response):
        with self._lock:
            response.success, response.answer = self.robot.load(request.filename, self._now())
        return response

    def _on_get_loaded(self, request, response):
        with self._lock:
            response.program_name = self.robot.loaded
        response.success, response.answer = bool(response.program_name), f'Loaded program: {response.program_name}'
        return response

    def _on_program_state(self, request, response):
        with self._lock:
            self.robot.update(self._now())
            response.state.state = 'PLAYING' if self.robot.running else 'STOPPED'
            response.program_name = self.robot.running or self.robot.loaded
        response.success, response.answer = True, f'{response.state.state} {response.program_name}'
        return response

    def _on_program_running(self, request, response):
        with self._lock:
            self.robot.update(self._now())
            response.program_running = bool(self.robot.running)
        response.success, response.answer = True, f'Program running: {response.program_running}'
        return response

    def _on_robot_mode(self, request, response):
        with self._lock:
            response.robot_mode.mode = self.robot.robot_mode
        response.success, response.answer = True, f'Robotmode: {response.robot_mode.mode}'
        return response

    def _on_set_io(self, request, response):
        with self._lock:
            response.success = request.fun == 1 and self.robot.set_digital_out(request.pin, request.state >= 0.5,
                                                                                 self._now())
        return response


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-ur-mock``: ``acme-ur-mock [--speed S] [--ros-args ...]``."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor

    args = list(sys.argv if argv is None else argv)
    summary, _, epilog = __doc__.partition('\n\n')
    parser = program_parser('acme-ur-mock', 'acme_ur', summary, {0: 'stopped', 2: 'a refused parameter'}, epilog)
    parser.add_argument('--speed', type=float, default=1.0, help='program durations divided by this (default 1)')
    parser.add_argument('--namespace', default='/', help="the UR driver's namespace (default /)")
    ros_args = args[args.index('--ros-args'):] if '--ros-args' in args else []
    options = parser.parse_args(args[1:len(args) - len(ros_args)])
    try:
        robot = UrRobot.from_specs(DEFAULT_PROGRAMS, options.speed)
    except ValueError as error:
        print(f'acme-ur-mock: {error}', file=sys.stderr)
        return 2
    rclpy.init(args=ros_args or None)
    mock = UrMock(robot, options.namespace)
    executor = MultiThreadedExecutor(num_threads=2)
    for node in mock.nodes:
        executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=2.0)
        for node in mock.nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
