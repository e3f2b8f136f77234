"""Lifecycle node `bridge`: the only node that touches ACME (sim or serial backend).

Run: ``acme-bridge --ros-args -r __ns:=/acme -r /clock:=/acme/clock -p autostart:=true
--params-file config/bridge.yaml`` (``ros2 run acme_hw_bridge bridge`` on a ROS install).
Without ``autostart`` the node waits in *unconfigured* for a lifecycle manager
(``configure`` opens the backend, ``activate`` enables commands).

Topics published (relative names, so they land in the graph's namespace), from *configure* on:

- ``joint_states`` (sensor_msgs/JointState): the five joints of the URDF (``acme_description``:
  ``acme_z``, ``acme_y``, ``acme_x``, ``acme_tilt_b``, ``acme_tilt_a``) in axis coordinates (d1, Y, X,
  theta4, theta5), m and rad, at ``joint_state_rate_hz`` (default 100 Hz of backend time), stamped with
  the sample time; effort[0] is the Z actuator force (N). Under a sim speed-up the loop's wall-clock cap
  (``max_loop_rate_hz``) bounds it: about 20 Hz of sim time at 10 x real time.
- ``motor_states`` (sensor_msgs/JointState): the same sample as the motors measure it, in the names
  of ``acme_common.joints.JOINT_NAMES`` (d1, CoreXY belt travels LA and LB, tilts): what the sequencer reads.
- ``tcp_pose`` (geometry_msgs/PoseStamped, frame ``acme_base``): ``acme_kinematics.fpk`` of the
  same sample, same rate.
- ``clamp_force`` (acme_msgs/ClampForce): one message per HX711 sample (10 or 80 Hz), plus a
  ``stale: true`` message at ``status_rate_hz`` while no sample arrives.
- ``vacuum`` (acme_msgs/VacuumState) and ``tool_state`` (acme_msgs/ToolState) at
  ``status_rate_hz`` (default 20 Hz); ``tool_state.fault`` lists the latched faults (``'; '``-separated,
  e.g. ``vacuum_lost: cup_2``), empty when healthy.
- ``/diagnostics`` (diagnostic_msgs/DiagnosticArray) every ``diagnostics_period_s``: one status per
  subsystem (``<ns>/bridge: servos``, ``z_actuators``, ``load_cell``, ``vacuum``, ``tool``) with age,
  sample rate, staleness and latched faults, ``<ns>/bridge: node`` (lifecycle state, publish rates and
  jitter, latched faults, last fault reaction) and ``<ns>/bridge: backend <device>`` (the backend's own
  details, ``Backend.diagnostics()``). Levels: ERROR with a fault, STALE when stale, else OK.
- ``machine_state`` (acme_msgs/MachineState, latched: transient_local, depth 1) on every change and
  every ``machine_state_period_s``: the mode (``machine_state.MachineMode``: e-stop, fault, referencing,
  unreferenced, drilling, pressing, moving, ready, the first that applies), whether commands are
  accepted, the references, the effective speed and acceleration limits, every latched fault.
- ``/clock`` (rosgraph_msgs/Clock), sim backend only: the sim time at ``clock_rate_hz`` of wall time
  (remap it to ``<ns>/clock``; the other nodes of the graph run with ``use_sim_time``). Stamps of
  the serial backend are system time.

Commands (refused with the reason unless the node is *active*; ``drill`` off and ``stop_all`` are
accepted whenever the backend is open):

- action ``move_to`` (acme_msgs/MoveTo): JOINT mode (``joint_target.name`` selects the joints,
  the others hold; no names = all five) or CARTESIAN (``tcp_target`` through IPK). The move runs in
  phases so that the nose never travels pressed: Z up first when the target is higher, then X-Y and
  tilts, then Z down. ``speed_scale`` (0, 1] scales every joint's maximum speed; the joints of a
  phase arrive together. ``stop_at_clamp_force > 0`` makes the Z descent a guarded press that stops
  at the first load-cell sample at or above that force (success; ``clamp_force`` in the result); a
  guarded press that reaches its d1 without the force fails, with the measured force in the message.
  Every descent is guarded at ``interlocks.max_clamp_force_n`` anyway. Feedback at ``status_rate_hz``.
  One goal at a time: a new goal, ``stop_all``, ``home`` or a fault ends the running one (aborted,
  with the reason). Cancel: drill off, motion stopped, Z retracted.
- action ``drill`` (acme_msgs/Drill): one hole, owned and bounded by the bridge (``drilling``):
  ``duration`` of on-time, optionally until the feed-stroke end sensor (``until_feed_end``),
  ``timeout`` (<= ``interlocks.drill_max_on_s``), feedback of the feed, cancel (drill off, Z
  retracted). Refused while any axis moves or a motion goal runs; motion is refused while it runs.
  Its client publishes the goal's UUID on ``drill/heartbeat`` (unique_identifier_msgs/UUID) at
  10 Hz or faster; silent for ``interlocks.drill_requester_timeout_s`` (0.6 s wall) the drill
  stops (drill off, Z retracted): a requester that disappears stops the drill within 1 s.
- services ``vacuum`` and ``drill`` (std_srvs/SetBool): the Venturi valve; the drill solenoid **off
  only** (true is refused: only the bounded, heartbeat-watched ``drill`` action switches the drill on;
  false ends a running drill goal as failed ``STOPPED``). The drill action passes the checks of
  ``Interlocks.check_drill`` (still axes, no motion goal, every cup at or above
  ``interlocks.attach_threshold_pa`` with no hysteresis, the clamp force >=
  ``interlocks.clamp_force_threshold_n`` (default 600 N) on a trustworthy load cell, the supply air
  >= ``interlocks.min_air_pressure_pa`` and never below the board's 620 kPa, no latched fault), the
  very thresholds it sends the board; its outcome is the board's measured valve (``drilling``), with a
  typed ``error_code`` and the board's ``inhibit`` reason. Vacuum off is refused while the nose is
  pressed or the drill runs. Attachment itself is seen on ``vacuum`` (``all_attached``).
- ``home`` (std_srvs/Trigger): drill off, clears faults whose cause is gone (reboots faulted servos),
  retracts Z, then moves X-Y and tilts to ``acme_kinematics.HOME_Q``; answers when home is reached
  (success) or with the faults that remain latched.
- ``stop_all`` (std_srvs/Trigger): drill off, X-Y and tilts braked, Z retracted; answers at once.
- ``inject_fault`` (acme_msgs/InjectFault): sim backend only (see ``sim.plant``).

Faults (``interlocks.py``): vacuum lost on a cup, load cell stale / stuck / noisy, clamp lost while
drilling, drill on longer than ``interlocks.drill_max_on_s`` (``drill_timeout``: a dead-man for a
client that dies with the drill on), contact while X-Y or tilts move, Z out of sync, servo fault,
communication loss. Each is latched, logged as an error and answered at once with drill off and Z
retracted (vacuum kept on so that ACME stays on the panel); it shows in ``tool_state.fault`` and
``/diagnostics`` until ``home`` finds its cause gone.

Lifecycle: *configure* builds the interlocks and opens the backend (``backend: sim|serial``), whose
drives' limits cap ``interlocks.max_velocity`` (the lower is enforced and published);
*activate* sets the command to the measured state (nothing jumps to a stale target); *deactivate*
ends any goal, drill off, Z retracted; *cleanup* closes the backend. A failed configure returns to
*unconfigured*; a backend that dies while active makes the node deactivate itself (cleanup,
configure and activate again to recover). No error needs a process restart.

Parameters are read at *configure*. Each has a descriptor (``ros2 param describe``: description, hard
bounds and their source, e.g. ``interlocks.max_clamp_force_n`` 700..1500 N); a value outside them
ends the program at start (exit 2, naming it) and is refused by ``ros2 param set``, as is any change
while the node is configured (cleanup first: nothing is taken silently for the next configure).

Parameters (config/bridge.yaml, ``/**/bridge: ros__parameters:``):
``backend`` (``sim``), ``autostart`` (false), ``joint_state_rate_hz`` (100), ``status_rate_hz`` (20),
``diagnostics_period_s`` (1.0), ``machine_state_period_s`` (1.0), ``max_loop_rate_hz`` (250, wall), ``clock_rate_hz`` (100, wall),
``goal_tolerance_m`` (2e-4), ``goal_tolerance_rad`` (2e-3), ``move_timeout_margin_s`` (5.0),
``limits.*`` (``acme_kinematics.JointLimits`` fields), ``interlocks.*`` (``interlocks.InterlockConfig``
fields, e.g. ``interlocks.drill_max_on_s`` (30 s of backend time, > 0)), ``sim.*``
(``sim.SimConfig`` fields, e.g. ``sim.real_time_factor``, ``sim.load_cell_rate_hz``,
``sim.panel_contact_d1_m``, ``sim.faults``) and ``serial.*`` (the serial backend's).

Modules: this node only wires them. ``control`` (the control loop, the lock and the safe
reaction), ``motion`` (the phased motion executor), ``drilling`` (the drill executor),
``commands`` (the actions and services),
``publishing`` (the state topics), ``machine_state`` (the mode), ``diagnostics``, ``settings`` (parameters), ``interlocks``,
``backend`` (the contract), ``sim/`` and ``serial/`` (the two backends).
"""
from __future__ import annotations

import dataclasses
import sys
import threading

from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn

import acme_kinematics as ak
from acme_common.graph import run_node
from acme_common.parameters import on_change

from .backend import Backend, BackendError, JointGoal, MachineState
from .commands import CommandInterfaces
from .control import ControlLoop
from .drilling import DrillExecutor
from .interlocks import InterlockConfig, Interlocks
from .motion import MotionExecutor
from .publishing import StatePublishers
from .referencing import move_home, retract_z, run_referencing
from .settings import (BridgeSettings, check_parameter_change, declare_parameters, make_backend, prefixed,
                       read_settings)

__all__ = ['BridgeNode', 'BridgeSettings', 'main']


class BridgeNode(LifecycleNode):
    """The hardware bridge: backend <-> ROS, with the interlocks in between."""

    def __init__(self, **kwargs):
        super().__init__('bridge', **kwargs)
        specs = declare_parameters(self)
        self._settings = BridgeSettings()
        self._control = ControlLoop(self.get_logger(), self.context.ok, self._on_backend_dead)
        self._motion = MotionExecutor(self._control, lambda: self._settings, self.context.ok)
        self._state_publishers: StatePublishers | None = None
        self._drilling = DrillExecutor(self._control, lambda: 1.0 / self._settings.status_rate_hz, self.context.ok)
        self._commands = CommandInterfaces(self, self._control, self._motion, self._drilling,
                                           lambda: self._settings.geometry)
        on_change(self, specs, lambda changes: check_parameter_change(self, changes, self._control.backend is not None))

    # ================================================================ lifecycle
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Open the backend: SUCCESS -> inactive (state published), FAILURE -> unconfigured."""
        try:
            self._settings = read_settings(self)
            limits = ak.JointLimits.from_mapping(prefixed(self, 'limits'))
            backend = make_backend(self._settings.backend, prefixed(self, self._settings.backend),
                                   self._settings.geometry)
            config = InterlockConfig.from_params(prefixed(self, 'interlocks'), limits)
            backend.open()
            lc_rate = backend.read_state().load_cell.sample_rate_hz
            # The lower of the configured speeds and what the drives can do: every plan and every
            # synchronised move uses these (published on machine_state).
            motion_limits = backend.motion_limits().capped(config.max_velocity)
        except (ValueError, BackendError, ImportError) as exc:
            self.get_logger().error(f'configure failed: {exc}')
            return TransitionCallbackReturn.FAILURE
        if motion_limits.max_velocity != config.max_velocity:
            self.get_logger().info(f'interlocks.max_velocity {list(config.max_velocity)} above what the '
                                   f'{self._settings.backend} drives can do: enforcing {list(motion_limits.max_velocity)}')
            config = dataclasses.replace(config, max_velocity=motion_limits.max_velocity)
        self._control.attach(backend, Interlocks(config, lc_rate), motion_limits)
        self._state_publishers = StatePublishers(self, self._control, self._settings)
        self._control.start(self._state_publishers.loop_period_s, self._state_publishers.publish)
        self.get_logger().info(f'configured: {self._settings.backend} backend open'
                               + (f', sim time x{backend.config.real_time_factor:g}'
                                  if backend.simulated_clock else '') + f', kinematic model {self._settings.kinematic_model}')
        self._reference_at_configure()
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Hold the measured position, accept commands: SUCCESS -> active (FAILURE: stays inactive)."""
        c = self._control
        with c.lock:
            if c.backend_dead:
                self.get_logger().error('activate refused: the backend failed; cleanup and configure again')
                return TransitionCallbackReturn.FAILURE
            try:
                measured = c.backend.read_state()
                c.backend.set_drill(False)
                c.backend.command_joints(JointGoal(measured.joints.position, c.interlocks.config.max_velocity))
            except BackendError as exc:
                self.get_logger().error(f'activate failed: {exc}')
                return TransitionCallbackReturn.FAILURE
            c.active = True
        self.get_logger().info('active: command set to the measured state')
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """End any goal, drill off, Z retracted: SUCCESS -> inactive."""
        self._make_inactive('deactivated')
        self.get_logger().info('inactive: drill off, Z retracted')
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Close the backend: SUCCESS -> unconfigured."""
        self._close()
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Make safe and close: SUCCESS -> finalized."""
        self._make_inactive('shutdown')
        self._close()
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Make safe and close: SUCCESS -> unconfigured (configure again to recover)."""
        self._make_inactive('lifecycle error')
        self._close()
        return TransitionCallbackReturn.SUCCESS

    # ================================================================ public helpers
    @property
    def backend(self) -> Backend | None:
        """The open backend (None when unconfigured), e.g. for tests to read the sim's ground truth."""
        return self._control.backend

    @property
    def lifecycle_state(self) -> str:
        """Label of the current lifecycle state ('unconfigured', 'inactive', 'active', ...)."""
        return self._state_machine.current_state[1]

    @property
    def is_active(self) -> bool:
        """Whether commands are accepted."""
        return self._control.active

    def wait_for_tick(self, timeout_s: float) -> MachineState | None:
        """Block until the next control tick has read the machine (or timeout); the state read."""
        return self._control.wait_for_tick(timeout_s)

    def shutdown_safely(self, retract_timeout_s: float = 10.0) -> None:
        """Drill off, Z retracted (waiting up to ``retract_timeout_s`` wall seconds), backend closed."""
        if self._control.backend is None:
            return
        reaction = self._control.retract_for_exit('process exit', retract_timeout_s)
        self.get_logger().info(f'process exit: {reaction}; backend closed')
        self._close()

    def destroy_node(self):
        """Stop the control loop and close the backend (drill off, motion stopped), then destroy."""
        with self._control.lock:
            self._control.active = False
        self._close()
        super().destroy_node()

    # ================================================================ internals
    def _reference_at_configure(self) -> None:
        """Reference the axes that do not know their position (Z up first), then go home, waited for.
        A failure leaves them unreferenced: configured all the same, their motion refused until
        ``home`` references them."""
        c = self._control
        state = c.wait_for_tick(1.0)
        if state is None or all(state.joints.referenced):
            return
        self.get_logger().info('configure: referencing the servo axes against their hard stops (Z up first)')
        success, message = run_referencing(c, lambda: retract_z(c), lambda: c.backend is not None)
        if success:
            success, message = move_home(c)     # off the hard stops (the tilts' lie beyond their limits)
        if success:
            self.get_logger().info(f'configure: axes referenced, {message}')
        else:
            self.get_logger().error(f'configure: {message}; motion of the unreferenced axes is refused '
                                    'until home references them')

    def _make_inactive(self, reason: str) -> None:
        with self._control.lock:
            self._control.active = False
            self._control.make_safe(reason)

    def _on_backend_dead(self, was_active: bool) -> None:
        if was_active:
            # The transition runs on a thread of its own: it must not wait for the control loop.
            threading.Thread(target=self.trigger_deactivate, daemon=True).start()

    def _close(self) -> None:
        backend = self._control.detach()
        if self._state_publishers is not None:
            self._state_publishers.destroy()
            self._state_publishers = None
        if backend is not None:
            backend.close()


def _autostart(node):
    if node.get_parameter('autostart').value:
        if node.trigger_configure() == TransitionCallbackReturn.SUCCESS:
            node.trigger_activate()


def main(args=None):
    """Entry point of `acme-bridge` / `ros2 run acme_hw_bridge bridge`."""
    return run_node(BridgeNode, args, num_threads=4, on_start=_autostart, on_exit=BridgeNode.shutdown_safely)


if __name__ == '__main__':
    sys.exit(main())
