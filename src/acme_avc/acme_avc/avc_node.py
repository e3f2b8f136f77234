"""``avc`` node: the voice coil damper's control loop as a ROS 2 node (thin shell over :mod:`loop`).

Run: ``acme-avc --ros-args -r __ns:=/acme --params-file config/avc.yaml`` (or ``ros2 run acme_avc avc``).

- ``mode: sim`` runs :class:`~acme_avc.loop.ControlLoop` in a thread of its own, in lockstep with
  the structural model (faster than real time unless ``sim_real_time_factor`` paces it).
- ``mode: live`` starts the real-time loop process (:class:`~acme_avc.live_loop.LiveLoop`: pinned
  core, SCHED_FIFO, shared-memory rings) at ``rate_hz`` and supervises it: a loop that dies or
  stalls gets the amplifier disabled and a latched fault (``loop_died`` / ``loop_stalled``), and
  is restarted only by ``avc/enable`` true.
- Engages while the bridge's ``tool_state.drill_on`` is true (``engage_on_drill``) or while
  enabled through the ``avc/enable`` service (std_srvs/SetBool; enabling also clears a trip and
  restarts a failed live loop).
- Follows the tilts in ``joint_states`` (sensor_msgs/JointState; ``acme_tilt_a``, ``acme_tilt_b``,
  rad): gravity along the damper axis (``gravity_base_m_s2`` in {0}) goes to the loop, whose
  controller feeds the moving mass's weight forward.
- Publishes ``avc/telemetry`` (acme_msgs/AvcTelemetry: with the spindle frequency the
  feedforward tracks, its lock, and the gravity fed forward) at ``telemetry_rate_hz`` and
  ``/diagnostics`` (diagnostic_msgs/DiagnosticArray) at a tenth of it and on every supervisor trip.
- Parameters from config/avc.yaml (``settings.PARAMETERS``: descriptors with the bounds, those read
  only at start-up read-only), validated at start-up and on every change: a limit beyond the
  actuator's rating or gains that destabilise the loop on the model are refused with the reason.
"""
import math
import sys
import threading

from rclpy.node import Node
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

from acme_common.diagnostics import status_name
from acme_common.frames import TCP_FRAME, frame_prefix
from acme_common.graph import run_node
from acme_common.parameters import declare, on_change
from acme_common.joints import JOINT_NAMES, TILT_A, TILT_B
from acme_msgs.msg import AvcTelemetry, ToolState

from . import compiled
from .actuator import damper_gravity_m_s2

from .live_loop import LiveLoop
from .loop import build_sim_loop
from .settings import PARAMETERS, AvcSettings, build_controllers, build_plant

#: A change of gravity along the axis smaller than this is not sent to the loop, m/s^2 (0.3 mN on the mass).
_GRAVITY_STEP_M_S2 = 1e-3


class AvcNode(Node):
    """The damper's control loop, its engagement and its telemetry."""

    def __init__(self, **kwargs):
        super().__init__('avc', **kwargs)
        self._settings = AvcSettings.from_flat(declare(self, PARAMETERS))
        values = self._settings.values
        self._plant = build_plant(self._settings)
        controller = self._build_controller(self._settings)
        self._live = values['mode'] == 'live'
        self._drill_on = False
        self._enabled = False
        self._last_trip = ''
        self._telemetry_pub = self.create_publisher(AvcTelemetry, 'avc/telemetry', 10)
        self._telemetry_frame = frame_prefix(self) + TCP_FRAME    # the accelerometer sits on the nose
        self._diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(ToolState, 'tool_state', self._tool_state_callback, 10)
        self._gravity_sent = math.nan
        self._joint_state_error = ''
        self.create_subscription(JointState, 'joint_states', self._joint_states_callback, 10)
        self.create_service(SetBool, 'avc/enable', self._enable_callback)
        self._telemetry_count = 0
        self.create_timer(1.0 / values['telemetry_rate_hz'], self._telemetry_callback)
        on_change(self, PARAMETERS, self._take_settings)
        if self._live:
            self._loop = LiveLoop(self._settings)
            self._thread = threading.Thread(target=self._report_live_start, name='avc_loop_start', daemon=True)
        else:
            self._loop = build_sim_loop(self._settings, self._plant, controller)
            self._stop = threading.Event()
            self._thread = threading.Thread(target=self._loop.run_sim, args=(self._stop, values['sim_real_time_factor']),
                                            name='avc_loop', daemon=True)
        self._thread.start()
        self.get_logger().info(f'avc: {values["mode"]} loop at {values["rate_hz"]:.0f} Hz, controller '
                               f'{controller.name}, {compiled.describe(values["step"])}, waiting for drill_on or avc/enable')

    def _report_live_start(self):
        """Log what real time the loop process got (or why it did not start)."""
        try:
            report = self._loop.wait_running(self._settings.values['live.start_timeout_s'])
        except RuntimeError as error:
            self.get_logger().error(f'avc: {error}')
            return
        log = self.get_logger().warning if 'WARNING' in report else self.get_logger().info
        log(f'avc: live loop process {self._loop.pid} running: {report}')

    def _build_controller(self, settings):
        """The configured controller; every kind's gains are checked, so none in the file is unstable."""
        kind = settings.values['controller']
        build_controllers(settings, self._plant, schedule=False)  # every kind's gains; the schedule for one
        return build_controllers(settings, self._plant, kinds=(kind,))[kind]

    # -- callbacks ----------------------------------------------------------------------------------
    def _tool_state_callback(self, msg):
        """Follow the drill: engage while it runs (when engage_on_drill)."""
        if self._settings.values['engage_on_drill'] and msg.drill_on != self._drill_on:
            self._drill_on = msg.drill_on
            self._apply_engagement(clear_trip=msg.drill_on)

    def _joint_states_callback(self, msg):
        """Gravity along the damper axis from the tilts (the only joints that turn the axis) to the loop."""
        by_name = dict(zip(msg.name, msg.position))
        try:
            tilt_b, tilt_a = by_name[JOINT_NAMES[TILT_B]], by_name[JOINT_NAMES[TILT_A]]
        except KeyError:
            error = (f'joint_states without {JOINT_NAMES[TILT_B]} and {JOINT_NAMES[TILT_A]} (got {list(msg.name)}): '
                     'gravity feedforward not updated')
            if error != self._joint_state_error:
                self.get_logger().warning(f'avc: {error}')
            self._joint_state_error = error
            return
        self._joint_state_error = ''
        gravity = damper_gravity_m_s2([0.0, 0.0, 0.0, tilt_b, tilt_a], self._settings.values['gravity_base_m_s2'])
        if not abs(gravity - self._gravity_sent) < _GRAVITY_STEP_M_S2 and self._loop.set_gravity(gravity):
            self._gravity_sent = gravity

    def _enable_callback(self, request, response):
        """avc/enable: true engages (clears a latched trip, restarts a failed live loop), false releases the request."""
        self._enabled = request.data
        restarted = ''
        if request.data and self._live and self._loop.fault:
            restarted = f' (live loop restarted after: {self._loop.fault})'
            self.get_logger().warning(f'avc: restarting the live loop on request{restarted}')
            self._loop.restart()
            self._thread = threading.Thread(target=self._report_live_start, name='avc_loop_start', daemon=True)
            self._thread.start()
        self._apply_engagement(clear_trip=request.data)
        response.success = True
        response.message = ('enabled' if request.data else 'disabled') + restarted + (
            ' (drill running: stays engaged)' if self._drill_on and not request.data else '')
        return response

    def _apply_engagement(self, clear_trip):
        self._loop.set_engaged(self._enabled or self._drill_on, clear_trip=clear_trip)

    def _take_settings(self, changes):
        """Validate a change (ValueError refuses it) and swap the gains into the running loop; what is
        only read at start-up is read-only."""
        settings = AvcSettings.from_flat({**self._settings.values, **changes})
        controller = self._build_controller(settings)
        self._settings = settings
        if self._live:
            self._loop.replace_settings(settings)
        else:
            self._loop.replace_controller(controller)
        self.get_logger().info(f'avc: controller now {controller.name} {controller.params()}')

    def _telemetry_callback(self):
        """Publish the loop's figures since the last tick; diagnostics every tenth tick and on a trip."""
        snap = self._loop.snapshot()
        msg = AvcTelemetry()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self._telemetry_frame
        msg.engaged = bool(snap.engaged)
        msg.controller = snap.controller
        msg.accel_rms = float(snap.accel_rms_m_s2)
        msg.accel_rms_uncontrolled = float(snap.accel_rms_uncontrolled_m_s2)
        msg.force = float(snap.force_n)
        msg.force_rms = float(snap.force_rms_n)
        msg.stroke = float(snap.stroke_m)
        msg.force_saturated = bool(snap.force_saturated)
        msg.stroke_at_stop = bool(snap.stroke_at_stop)
        msg.loop_rate = float(snap.loop_rate_hz)
        msg.loop_jitter_p99 = float(snap.loop_jitter_p99_s)
        msg.overruns = int(snap.overruns)
        msg.supervisor = snap.supervisor
        msg.spindle_frequency = float(snap.spindle_frequency_hz)
        msg.spindle_locked = bool(snap.spindle_locked)
        msg.gravity_axis = float(snap.gravity_axis_m_s2)
        self._telemetry_pub.publish(msg)
        self._telemetry_count += 1
        if snap.supervisor and snap.supervisor != self._last_trip:
            what = ('amplifier disabled, live loop stopped' if self._live and self._loop.fault
                    else 'supervisor ramped the actuator off')
            self.get_logger().error(f'avc: {what}: {snap.supervisor}')
        if self._telemetry_count % 10 == 1 or snap.supervisor != self._last_trip:
            self._publish_diagnostics(snap, msg.header.stamp)
        self._last_trip = snap.supervisor

    def _publish_diagnostics(self, snap, stamp):
        status = DiagnosticStatus()
        status.name = status_name(self.get_namespace(), 'avc', 'vibration control')
        status.hardware_id = 'H2W NCM01-19-050-2I'
        if self._live and self._loop.fault:
            status.level, status.message = DiagnosticStatus.ERROR, (
                f'amplifier disabled, live loop stopped: {snap.supervisor} (avc/enable true restarts it)')
        elif snap.supervisor:
            status.level, status.message = DiagnosticStatus.ERROR, f'actuator ramped off: {snap.supervisor}'
        elif snap.force_saturated or snap.stroke_at_stop:
            status.level, status.message = DiagnosticStatus.WARN, 'force limit or end stop reached'
        else:
            status.level, status.message = DiagnosticStatus.OK, 'engaged' if snap.engaged else 'idle'
        figures = {'controller': snap.controller, 'accel_rms_m_s2': snap.accel_rms_m_s2,
                   'force_rms_n': snap.force_rms_n, 'stroke_m': snap.stroke_m, 'loop_rate_hz': snap.loop_rate_hz,
                   'loop_jitter_p99_s': snap.loop_jitter_p99_s, 'overruns': snap.overruns,
                   'spindle_frequency_hz': snap.spindle_frequency_hz, 'spindle_locked': snap.spindle_locked,
                   'gravity_axis_m_s2': snap.gravity_axis_m_s2}
        status.values = [KeyValue(key=k, value=f'{v:.6g}' if isinstance(v, float) else str(v)) for k, v in figures.items()]
        array = DiagnosticArray()
        array.header.stamp = stamp
        array.status = [status]
        self._diagnostics_pub.publish(array)

    def destroy_node(self):
        """Stop the loop (amplifier off first in live mode; the coil command ends at zero), then the node."""
        if self._live:
            self._loop.close()
        else:
            self._stop.set()
            self._thread.join(timeout=2.0)
        return super().destroy_node()


def main(args=None):
    """Run the avc node until shut down (Ctrl-C)."""
    return run_node(AvcNode, args)


if __name__ == '__main__':
    sys.exit(main())
