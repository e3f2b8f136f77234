"""The `serial` backend: ACME's real buses behind the bridge's `Backend` interface.

Two serial devices, each on its own port (PROTOCOL.md, config/serial.yaml):

- the Dynamixel Protocol 2.0 bus of the CoreXY motors A and B and the tilts B and A
  (`serial.dynamixel.DynamixelBus`): joint = scale x shaft angle + offset, the scale being the
  pulley radius (m/rad) for the CoreXY motors and the gear ratio for the tilts;
- the I/O board (`serial.io_board`): the four Z actuators, the HX711 load cell, the cup vacuum
  sensors, the drill and vacuum valves and the feed-stroke end sensor.

One worker thread per device runs its cycle (default 100 Hz): Sync Read of the servos and Sync
Write of their goals; one SetOutputs/Status exchange with the board. The devices are independent,
so trouble on the servo bus (timeouts, reconnection attempts) never delays Z, the load cell or the
drill valve. Commands from the bridge only update the targets the next cycles send. A failed exchange leaves that device's last samples with their own stamps (never
re-stamped, so they age and the bridge's age check sees it); more consecutive failures than the
tolerance flag them stale, raise `COMM_LOSS`, and the port is closed and reopened with backoff. After a reconnect the
joints hold where they are measured (nothing resumes a stale goal); the bridge re-commands.
Servo hardware error bits become `SERVO_FAULT` after their tolerance; `clear_faults` reboots the
servo. Silence is handled by the devices: the servos' bus watchdog and the board's watchdog.
"""
import collections
import dataclasses
import math
import termios
import threading
import time

import serial

from acme_hw_bridge import backend as api
from acme_hw_bridge.serial import io_board as proto
from acme_hw_bridge.serial.board_faults import track_board_faults
from acme_hw_bridge.serial.config import SerialConfig
from acme_hw_bridge.serial.dynamixel import BridgePortHandler, DynamixelBus, DynamixelCommError, OperatingMode
from acme_hw_bridge.serial.homing import HomingRun
from acme_hw_bridge.serial.io_link import IoBoardLink, IoBoardRefused, IoBoardTimeout
from acme_hw_bridge.serial.port import Backoff, open_serial_port
from acme_hw_bridge.serial.tolerance import ErrorTolerance

__all__ = ['SerialConfig', 'SerialBackend']

# A port that fails this way is gone (unplugged adapter, hung-up pty): close it and reopen.
_PORT_ERRORS = (serial.SerialException, OSError, termios.error)
_FEED_STROKE_M = 0.032
_MAX_GUARD_FORCE_N = 65535.0            # u16 newtons on the wire
_MAX_SHAFT_RAD = 256 * 2 * math.pi      # extended position mode range: +-256 turns
_SAMPLE_FIELDS = {api.Subsystem.SERVOS: 'joints', api.Subsystem.Z_ACTUATORS: 'z_actuators',
                  api.Subsystem.LOAD_CELL: 'load_cell', api.Subsystem.VACUUM: 'vacuum', api.Subsystem.TOOL: 'tool'}


class SerialBackend(api.Backend):
    """ACME's Dynamixel bus and I/O board as a bridge backend (see the module docstring).

    Parameters
    ----------
    config : SerialConfig
    """

    simulated_clock = False

    def __init__(self, config=None):
        self.config = config or SerialConfig()
        self._joints = self.config.servo_joints()
        self._lock = threading.Lock()
        self._threads = ()
        self._stop = threading.Event()
        self._first_cycle = threading.Event()
        self._is_open = False
        self._force_samples = collections.deque(maxlen=self.config.io_board_hx711_rate_hz)
        self._reset_state()

    @classmethod
    def from_params(cls, params):
        """Build from the bridge's ``serial.*`` parameters (names without the prefix)."""
        return cls(SerialConfig.from_params(params))

    # -- life cycle -------------------------------------------------------------------------
    def open(self):
        """Open both ports and start the cycles; waits for one good cycle of both devices.

        Raises
        ------
        BackendError
            A device did not answer within ``open_timeout_s``; the message names it and why.
        """
        if self._is_open:
            return
        self._reset_state()
        self._stop.clear()
        self._first_cycle.clear()
        self._threads = (threading.Thread(target=self._run, args=(self._servo_link, self._servo_cycle),
                                          name='serial-dynamixel', daemon=True),
                         threading.Thread(target=self._run, args=(self._board_link, self._board_cycle),
                                          name='serial-io-board', daemon=True))
        for thread in self._threads:
            thread.start()
        deadline = time.monotonic() + self.config.open_timeout_s
        while not self._first_cycle.wait(0.02):
            refused = [link.refused for link in self._links if link.refused]
            if refused or time.monotonic() > deadline:
                self._shutdown()
                if refused:      # the hardware cannot do what the configuration asks: no retry helps
                    raise ValueError('; '.join(refused))
                reasons = '; '.join(link.last_error or f'{link.name}: no answer' for link in self._links
                                    if not link.connected) or 'no complete cycle'
                raise api.BackendError(f'serial backend: machine unreachable after {self.config.open_timeout_s} s: '
                                       f'{reasons}')
        self._is_open = True

    def close(self):
        """Drill off, Z and servos hold where they are, ports released (idempotent)."""
        self._is_open = False
        self._shutdown()

    @property
    def is_open(self):
        return self._is_open

    def now_s(self):
        """Monotonic time, s: every interlock, dead-man, staleness check and duration is immune to a
        stepped system clock (no RTC on a Raspberry Pi; NTP steps it)."""
        return time.monotonic()

    def stamp_s(self, t):
        """Monotonic ``t`` as wall time, for ROS stamps only."""
        return t + (time.time() - time.monotonic())

    # -- reading ----------------------------------------------------------------------------
    def read_state(self):
        self._require_open()
        with self._lock:
            return dataclasses.replace(self._state, stamp_s=max(self.now_s(), self._state.stamp_s),
                                       faults=tuple(self._faults.values()))

    def drain_force_samples(self):
        self._require_open()
        with self._lock:
            samples = list(self._force_samples)
            self._force_samples.clear()
        return samples

    def motion_limits(self):
        """Z and the servos as configured (``open`` has checked the servos can do it)."""
        c = self.config
        return api.MotionLimits((c.z_max_speed_m_s,) + c.dynamixel_max_velocity,
                                (c.z_max_acceleration_m_s2,) + c.dynamixel_max_acceleration)

    # -- commands ---------------------------------------------------------------------------
    def command_joints(self, goal):
        """Set the goal; raises BackendError only when Z cannot be commanded (I/O board port lost).

        While the servo port is lost the servo part is accepted but superseded on reconnect, when
        the servos hold where they are measured.
        """
        self._require_open()
        if not self._board_link.connected:
            raise api.BackendError(f'serial backend: cannot command Z, I/O board port lost '
                                   f'({self._board_link.last_error}); reconnecting')
        z_target_m = goal.position[0]
        if not 0.0 <= z_target_m <= self.config.z_stroke_m:
            raise ValueError(f'acme_z: target expected 0..{self.config.z_stroke_m} m (actuator stroke), '
                             f'got {z_target_m}')
        if goal.stop_at_clamp_force_n > _MAX_GUARD_FORCE_N:
            raise ValueError(f'stop_at_clamp_force_n: expected 0..{_MAX_GUARD_FORCE_N} N (I/O-board field), '
                             f'got {goal.stop_at_clamp_force_n}')
        servo_goals = {}
        for joint, target, speed_limit, hardware_max in zip(self._joints, goal.position[1:], goal.max_velocity[1:],
                                                            self.config.dynamixel_max_velocity):
            shaft_rad = self._to_shaft(joint, target)
            if abs(shaft_rad) > _MAX_SHAFT_RAD:
                raise ValueError(f'{joint.joint_name}: target expected within +-{joint.to_joint(_MAX_SHAFT_RAD):.3g} '
                                 f'(256 turns of extended position mode), got {target}')
            shaft_speed = min(speed_limit, hardware_max) / abs(joint.scale)
            servo_goals[joint.servo_id] = (shaft_rad, shaft_speed)
        with self._lock:
            self._servo_goals = servo_goals
            self._z_command = (z_target_m, min(goal.max_velocity[0], self.config.z_max_speed_m_s),
                               goal.stop_at_clamp_force_n, goal.press_peak_force_n, goal.contact_stiffness_n_per_m)

    def stop_motion(self):
        """Goals := where each joint stops at its acceleration limit, from the latest measurement; a
        homing run ends (its jog goals must not replace the braking ones)."""
        self._require_open()
        with self._lock:
            if self._homing is not None or self._homing_requested:
                self._homing = None
                self._homing_requested = False
                self._homing_aborted = True     # the servo worker restores the current limit
            if self._servo_measured is not None:
                positions, velocities, _, stamp = self._servo_measured
                age_s = max(0.0, self.now_s() - stamp)     # the joints kept moving since they were measured
                goals = {}
                for joint, position, velocity, accel in zip(self._joints, positions, velocities,
                                                            self.config.dynamixel_max_acceleration):
                    stop_at = position + velocity * age_s + velocity * abs(velocity) / (2 * accel)
                    speed = self._servo_goals.get(joint.servo_id, (0.0, 1.0))[1]
                    goals[joint.servo_id] = (self._to_shaft(joint, stop_at), speed)
                self._servo_goals = goals
            if self._board_measured is not None:
                self._z_command = (self._board_measured[0], self._z_command[1], 0.0, 0.0, 0.0)

    def set_vacuum(self, on):
        self._require_open()
        with self._lock:
            self._vacuum_on = bool(on)

    def set_drill(self, on, limits=None):
        """Drill on within ``limits`` (sent with every SetOutputs: the board enforces them) or off."""
        self._require_open()
        if on and limits is None:
            raise ValueError('set_drill: drill on needs its DrillLimits')
        with self._lock:
            self._drill_on = bool(on)
            self._drill_limits = limits if on else None

    def feed_watchdog(self):
        """Advance the heartbeat every SetOutputs carries: the board's watchdog is fed only while it moves."""
        with self._lock:
            self._heartbeat = (self._heartbeat + 1) & 0xFFFF
            self._loop_feeding = True

    def clear_faults(self):
        """Reboot servos with a hardware error (torque back on where they stand), clear board faults,
        reset the error counters; done by each device's worker at its next cycle, waited for (a few
        cycles at most) so that the faults read next show what the clear left."""
        self._require_open()
        with self._lock:
            for link in self._links:
                link.cleared.clear()
                link.clear_requested = True
        deadline = time.monotonic() + 5 * self.config.cycle_period_s + self.config.io_board_reply_timeout_s
        for link in self._links:
            link.cleared.wait(max(0.0, deadline - time.monotonic()))

    # -- worker -----------------------------------------------------------------------------
    def _run(self, link, cycle):
        """Worker of one device: `cycle()` every cycle period until close."""
        next_cycle = time.monotonic()
        while not self._stop.is_set():
            started = time.perf_counter()
            clearing = link.clear_requested
            try:
                cycle()
            except Exception as error:   # a bug must not leave a dead worker behind plausible state
                self._worker_failed(link, error)
            if clearing:
                link.cleared.set()
            link.cycle_durations_s.append(time.perf_counter() - started)
            link.cycles += 1
            # Open is done once both devices answered and the board's load cell has converted (it settles
            # for a while after Configure): the bridge's first tick must not judge a sample not yet taken.
            if self._servo_measured is not None and self._board_measured is not None and self._load_cell_seq and \
                    all(each.connected for each in self._links):
                self._first_cycle.set()
            next_cycle += self.config.cycle_period_s
            delay = next_cycle - time.monotonic()
            if delay < 0:   # overrun: start the next cycle now, do not try to catch up
                next_cycle = time.monotonic()
                delay = 0.0
            self._stop.wait(delay)
        self._final_outputs(link)
        link.disconnect()

    def _servo_cycle(self):
        """One Sync Read and Sync Write of the servos (after a requested fault reset)."""
        link = self._servo_link
        with self._lock:
            clear, link.clear_requested = link.clear_requested, False
        if clear:
            self._clear_servo_faults()
        with self._lock:
            servo_goals = dict(self._servo_goals)
        if not link.ensure_connected(self._connect_servos):
            self._mark_stale(link)
            return
        try:
            start = self.now_s()
            if start - link.last_success_s > 0.8 * self.config.dynamixel_watchdog_timeout_s > 0:
                # This process was silent long enough for the servos' watchdog to trip (a stall):
                # tripped servos refuse goals without telling, so check and re-arm them.
                link.watchdog_rearms += len(self._bus.rearm_tripped_watchdogs())
            samples = self._bus.read_state()
            stamp = (start + self.now_s()) / 2
            self._check_hardware_errors(samples, stamp)
            self._check_temperature_and_voltage(samples, stamp)
            if servo_goals:
                self._bus.write_goals(servo_goals)
            positions, velocities, efforts = [], [], []
            for joint in self._joints:
                sample = samples[joint.servo_id]
                positions.append(joint.to_joint(sample.position_rad) + self._corrections[joint.servo_id])
                velocities.append(sample.velocity_rad_s * joint.scale)
                efforts.append(sample.torque_n_m / joint.scale)
            self._step_homing(positions, stamp)     # its current-limit writes fail like any transaction
        except DynamixelCommError as error:
            self._transaction_failed(link, str(error))
            return
        except _PORT_ERRORS as error:
            self._port_lost(link, error)
            return
        link.tolerance.success()
        link.last_success_s = stamp
        with self._lock:
            self._servo_measured = (tuple(positions), tuple(velocities), tuple(efforts), stamp)
            link.stale = False
            self._faults.pop(('comm', link.name), None)
            self._publish_joints()

    def _board_cycle(self):
        """One SetOutputs/Status exchange with the I/O board."""
        link = self._board_link
        with self._lock:
            clear, link.clear_requested = link.clear_requested, False
        if clear:
            with self._lock:
                link.tolerance.reset()
                self._faults.pop(('worker', link.name), None)
        if not link.ensure_connected(self._connect_board):
            self._mark_stale(link)
            return
        with self._lock:
            request = self._outputs(clear_fault=clear)
        try:
            status = self._io.transact(request)
        except IoBoardRefused as error:
            if error.reason is not proto.NackReason.NOT_CONFIGURED:
                self._transaction_failed(link, str(error))
                return
            # The board restarted (power, brown-out, its own watchdog): configure it again.
            self._mark_stale(link)
            self._raise_comm_loss(link, 'the board restarted (it answers "not configured"); configuring it again')
            link.disconnect()
            return
        except IoBoardTimeout as error:
            self._transaction_failed(link, str(error))
            return
        except _PORT_ERRORS as error:
            self._port_lost(link, error)
            return
        link.tolerance.success()
        self._take_status(status, self._io.reply_received_s)

    def _take_status(self, status, stamp):
        d1 = sum(status.z_positions_m) / len(status.z_positions_m)
        with self._lock:
            previous = self._board_measured
            z_velocity = ((d1 - previous[0]) / (stamp - previous[1])
                          if previous is not None and stamp > previous[1] else 0.0)
            self._board_measured = (d1, stamp, z_velocity)
            self._state = dataclasses.replace(
                self._state,
                z_actuators=api.ZActuatorSample(tuple(status.z_positions_m), status.guard_stopped, stamp),
                vacuum=api.VacuumSample(tuple(status.vacuum_pa), status.vacuum_valve, stamp),
                tool=api.ToolSample(status.drill_valve, _feed_estimate_m(status), status.feed_at_end, stamp,
                                    valve_open=status.drill_valve, inhibit=int(status.drill_inhibit),
                                    air_pressure_pa=status.air_pressure_pa))
            count = status.load_cell_sample_count
            # First status: only the newest conversion counts, and only if the board has made one since its
            # boot (before that its history holds placeholders whose age is the board's uptime).
            new = min(count, 1) if self._load_cell_count is None else (count - self._load_cell_count) & 0xFFFF
            self._load_cell_count = count
            if new:
                self.load_cell_samples_lost += max(0, new - proto.LOAD_CELL_HISTORY)
                self._load_cell_seq += new
                for age_index in reversed(range(min(new, proto.LOAD_CELL_HISTORY))):    # oldest first
                    # Conversion time = reception - age; kept monotonic against reception jitter.
                    conversion_s = max(stamp - status.load_cell_ages_s[age_index], self._last_force_stamp_s + 1e-6)
                    self._last_force_stamp_s = conversion_s
                    sample = api.ForceSample(status.load_cell_forces_n[age_index], self._load_cell_seq - age_index,
                                             float(self.config.io_board_hx711_rate_hz), conversion_s)
                    self._force_samples.append(sample)
                self._state = dataclasses.replace(self._state, load_cell=sample)
            elif self._state.load_cell.stale:
                self._state = dataclasses.replace(self._state, load_cell=dataclasses.replace(
                    self._state.load_cell, stale=False))
            self._board_link.stale = False
            if status.fault != proto.BoardFault.NONE:
                self._drill_on = False      # the board closed the drill valve: clearing the fault must not reopen it
            self._faults.pop(('comm', self._board_link.name), None)
            self.board_status = status
            track_board_faults(self._faults, status.fault, stamp)
            self._publish_joints()

    def _publish_joints(self):
        """Combine servos and Z into the joint sample (lock held); stale if either part is."""
        if self._servo_measured is None or self._board_measured is None:
            return
        positions, velocities, efforts, servo_stamp = self._servo_measured
        d1, board_stamp, z_velocity = self._board_measured
        self._state = dataclasses.replace(
            self._state, stamp_s=max(servo_stamp, board_stamp),
            joints=api.JointSample((d1,) + positions, (z_velocity,) + velocities,
                                   (self._state.load_cell.force_n,) + efforts, min(servo_stamp, board_stamp),
                                   stale=self._servo_link.stale or self._board_link.stale,
                                   referenced=(True,) + tuple(joint.servo_id not in self._unreferenced
                                                              for joint in self._joints)))

    def _outputs(self, clear_fault=False, z_command=None):
        """The SetOutputs of the current commands (lock held): Z, valves, drill bounds, heartbeat."""
        target_m, speed_m_s, guard_n, peak_n, stiffness = z_command or self._z_command
        if not self._loop_feeding:
            # From open until the bridge's control loop first feeds the watchdog (configure), the
            # worker does: nothing can run then (no drill, no commands accepted).
            self._heartbeat = (self._heartbeat + 1) & 0xFFFF
        limits = self._drill_limits if self._drill_on else None
        return proto.SetOutputs(
            self._io.next_seq(), target_m, speed_m_s, guard_n, drill_valve=limits is not None,
            vacuum_valve=self._vacuum_on, clear_fault=clear_fault, z_peak_force_n=peak_n,
            contact_stiffness_n_per_m=stiffness, heartbeat=self._heartbeat,
            drill_max_on_s=limits.max_on_s if limits else 0.0,
            drill_min_clamp_n=limits.min_clamp_force_n if limits else 0.0,
            drill_hold_clamp_n=limits.hold_clamp_force_n if limits else 0.0,
            drill_min_vacuum_pa=limits.min_vacuum_pa if limits else 0.0)

    # -- referencing ------------------------------------------------------------------------
    def reference_axes(self):
        """Start homing the servo axes against their hard stops (``serial.homing``); progress in
        :attr:`referencing`, the result in ``JointSample.referenced``. Z must be retracted first."""
        self._require_open()
        with self._lock:
            self._homing_requested = True

    @property
    def referencing(self):
        """Whether a homing run is going on (requested or running)."""
        return self._homing_requested or self._homing is not None

    def _to_shaft(self, joint, value):
        return joint.to_shaft(value - self._corrections[joint.servo_id])

    def _step_homing(self, positions, stamp):
        """Servo worker: start a requested homing run, feed it, apply its corrections when done."""
        ids = [joint.servo_id for joint in self._joints]
        with self._lock:
            requested, aborted, self._homing_aborted = self._homing_requested, self._homing_aborted, False
        if aborted and not requested:
            self._bus.set_current_limit(ids, 1.0)     # stop_motion ended the run
        if requested:
            self._bus.set_current_limit(ids, self.config.dynamixel_homing_current_fraction)
            with self._lock:     # `referencing` stays true from the request to the end of the run
                if self._homing_requested:     # not ended by a stop_motion meanwhile
                    self._homing = HomingRun(self.config.dynamixel_homing_stops,
                                             self.config.dynamixel_homing_speed, stamp)
                    self._homing_requested = False
        run = self._homing
        if run is None:
            return
        goals = run.step(positions, stamp)
        if run.done:
            self._bus.set_current_limit(ids, 1.0)
        with self._lock:
            if self._homing is not run:     # a stop_motion ended it while this step ran: its goals stand
                return
            if not run.done:
                self._servo_goals = {joint.servo_id: (self._to_shaft(joint, goals[i][0]),
                                                      goals[i][1] / abs(joint.scale))
                                     for i, joint in enumerate(self._joints)}
                return
            for joint, correction in zip(self._joints, run.corrections):
                self._corrections[joint.servo_id] += correction
                positions[ids.index(joint.servo_id)] += correction
            self._unreferenced.clear()
            self._servo_goals = {}     # hold where they are, in the corrected frame
            self._homing = None

    # -- connection management --------------------------------------------------------------
    def _connect_servos(self, link):
        link.open_port(self.config.dynamixel_port, self.config.dynamixel_baud_rate, self.config.lock_dir)
        self._bus = DynamixelBus(BridgePortHandler(link.port.serial, self.config.dynamixel_latency_s),
                                 [joint.servo_id for joint in self._joints])
        accelerations = {joint.servo_id: accel / abs(joint.scale)
                         for joint, accel in zip(self._joints, self.config.dynamixel_max_acceleration)}
        # Current-based position: multi-turn like extended position, with a current limit for homing.
        modes = {joint.servo_id: OperatingMode.CURRENT_BASED_POSITION for joint in self._joints}
        self._bus.setup(modes, self.config.dynamixel_watchdog_timeout_s, accelerations)
        self._check_speeds()
        self._bus.set_current_limit(list(modes), 1.0)     # a homing run cut short left it lowered
        with self._lock:
            self._homing = None          # a lost bus ends a homing run: home again
            self._servo_goals = {}     # hold where measured: never resume a goal from before the loss
            self._unreferenced.update(self._bus.started_unpowered)

    def _check_speeds(self):
        """Refuse (ServoSpeedRefused) a configured speed above a servo's model no-load speed or its
        Velocity Limit register, naming both: a profile velocity above them is silently not reached."""
        problems = []
        for index, (joint, wanted) in enumerate(zip(self._joints, self.config.dynamixel_max_velocity)):
            model = self._bus.models[joint.servo_id]
            no_load, register = model.no_load_rad_s * abs(joint.scale), \
                self._bus.velocity_limits_rad_s[joint.servo_id] * abs(joint.scale)
            if wanted > min(no_load, register) * (1 + 1e-9):
                unit = 'm/s' if index < 2 else 'rad/s'
                problems.append(
                    f'serial.dynamixel.max_velocity[{index}] ({joint.joint_name}) {wanted:g} {unit} is above what '
                    f'servo {joint.servo_id} can do: {model.name} no-load speed {model.no_load_rev_min:g} rev/min = '
                    f'{no_load:.4g} {unit}, Velocity Limit register {register / abs(joint.scale) * 60 / (2 * math.pi):.1f} '
                    f'rev/min = {register:.4g} {unit} (scale {abs(joint.scale):g} per shaft rad)')
        if problems:
            raise ServoSpeedRefused('; '.join(problems))

    def _connect_board(self, link):
        link.open_port(self.config.io_board_port, self.config.io_board_baud_rate, self.config.lock_dir)
        self._io = IoBoardLink(link.port.serial, self.config.io_board_reply_timeout_s)
        try:
            ack = self._io.transact(proto.Configure(self._io.next_seq(), self.config.io_board_hx711_rate_hz,
                                                    self.config.io_board_watchdog_timeout_s,
                                                    self.config.io_board_min_air_pressure_pa))
        except IoBoardRefused as error:
            raise ValueError(f'I/O board refused the version handshake (host speaks protocol '
                             f'{proto.PROTOCOL_VERSION}): {error}') from None
        if ack.protocol_version != proto.PROTOCOL_VERSION:
            raise ValueError(f'I/O board: expected protocol version {proto.PROTOCOL_VERSION}, '
                             f'got {ack.protocol_version}')
        self.board_info = ack
        with self._lock:
            self._drill_on = False
            request = self._outputs(z_command=(self.config.z_stroke_m, 0.0, 0.0, 0.0, 0.0))
        status = self._io.transact(request)
        with self._lock:
            # Hold Z where it is; if the board tripped its watchdog it is retracting: keep retracting.
            hold_m = self.config.z_stroke_m if status.fault != proto.BoardFault.NONE else \
                sum(status.z_positions_m) / len(status.z_positions_m)
            self._z_command = (hold_m, self.config.z_max_speed_m_s, 0.0, 0.0, 0.0)
            # The board may have restarted its sample counter: take its newest sample as the next one.
            self._load_cell_count = None
        self._take_status(status, self._io.reply_received_s)

    def _worker_failed(self, link, error):
        """Unexpected error in a device's cycle: its samples stale, a backend_error fault, port reopened."""
        message = f'{link.name} worker: {type(error).__name__}: {error}'
        self._mark_stale(link)
        link.last_error = message
        link.disconnect()
        with self._lock:
            self._faults.setdefault(('worker', link.name), api.Fault(
                api.FaultCode.BACKEND_ERROR, link.subsystems[0], link.name, message, self.now_s()))

    def _transaction_failed(self, link, message):
        # Within the tolerance the last samples stay as they are: their stamps are not refreshed, so
        # the bridge's own age check still sees them get old. Beyond it they are flagged stale.
        link.last_error = f'{link.name}: {message}'
        if link.tolerance.error():
            self._mark_stale(link)
            self._raise_comm_loss(link, f'{link.tolerance.consecutive} consecutive errors, last: {message}')
            link.disconnect()   # and reopen: a wedged adapter or board is reset by reopening

    def _port_lost(self, link, error):
        self._mark_stale(link)
        link.last_error = f'{link.name}: port lost: {error}'
        self._raise_comm_loss(link, f'port lost: {error}')
        link.disconnect()

    def _raise_comm_loss(self, link, message):
        with self._lock:
            key = ('comm', link.name)
            if key not in self._faults:
                self._faults[key] = api.Fault(api.FaultCode.COMM_LOSS, link.subsystems[0], link.name,
                                              f'{link.name}: {message}', self.now_s())

    def _mark_stale(self, link):
        """Flag the device's samples stale; they keep their measurement stamps (lock taken here)."""
        with self._lock:
            link.stale = True
            # Joints combine both devices (d1 comes from the board): stale when either is.
            for field in ('joints',) + tuple(_SAMPLE_FIELDS[subsystem] for subsystem in link.subsystems):
                sample = getattr(self._state, field)
                if not sample.stale:
                    self._state = dataclasses.replace(self._state, **{field: dataclasses.replace(sample, stale=True)})

    # -- faults -----------------------------------------------------------------------------
    def _check_hardware_errors(self, samples, stamp):
        for joint in self._joints:
            key = ('servo', joint.joint_name)
            tolerance = self._hardware_tolerance[joint.servo_id]
            if not samples[joint.servo_id].alert:
                tolerance.success()
                continue
            if tolerance.faulted:
                continue   # latched until clear_faults: no need to read the status again
            bits = self._bus.read_hardware_error(joint.servo_id)
            if bits and tolerance.error():
                names = ', '.join(flag.name.lower() for flag in type(bits) if flag in bits)
                with self._lock:
                    self._faults[key] = api.Fault(
                        api.FaultCode.SERVO_FAULT, api.Subsystem.SERVOS, joint.joint_name,
                        f'{joint.joint_name}: {names} error (hardware error status 0x{int(bits):02X})', stamp)

    def _check_temperature_and_voltage(self, samples, stamp):
        """A fault per servo while it is hotter than the configured maximum or its supply is outside the
        configured range (reported while it lasts; the bridge latches it). The servo's own overheating
        error comes later (its Temperature Limit); a low supply only makes it weak and slow."""
        max_degc = self.config.dynamixel_max_temperature_degc
        low_v, high_v = self.config.dynamixel_input_voltage_range_v
        with self._lock:
            for joint in self._joints:
                sample = samples[joint.servo_id]
                checks = (
                    ('servo_temperature', api.FaultCode.SERVO_TEMPERATURE, sample.temperature_degc > max_degc,
                     f'{joint.joint_name}: temperature {sample.temperature_degc:.0f} degC above '
                     f'serial.dynamixel.max_temperature_degc {max_degc:g} degC'),
                    ('servo_voltage', api.FaultCode.SERVO_VOLTAGE, not low_v <= sample.input_voltage_v <= high_v,
                     f'{joint.joint_name}: input voltage {sample.input_voltage_v:.1f} V outside '
                     f'serial.dynamixel.input_voltage_range_v [{low_v:g}, {high_v:g}] V'))
                for kind, code, present, message in checks:
                    key = (kind, joint.joint_name)
                    if not present:
                        self._faults.pop(key, None)
                    elif key not in self._faults:
                        self._faults[key] = api.Fault(code, api.Subsystem.SERVOS, joint.joint_name, message, stamp)

    def _clear_servo_faults(self):
        with self._lock:
            faulted = [key[1] for key in self._faults if key[0] == 'servo']
        for joint in self._joints:
            if joint.joint_name not in faulted or not self._servo_link.connected:
                continue
            try:
                self._bus.reboot(joint.servo_id)
                with self._lock:
                    self._unreferenced.add(joint.servo_id)     # the reboot reset its turn count
                self._servo_link.disconnect()   # setup() on reconnect re-enables torque at the present position
            except (DynamixelCommError, *_PORT_ERRORS) as error:
                self._servo_link.last_error = f'{self._servo_link.name}: reboot failed: {error}'
        with self._lock:
            for tolerance in self._hardware_tolerance.values():
                tolerance.reset()
            self._servo_link.tolerance.reset()
            for key in [key for key in self._faults if key[0] == 'servo' or key[1] == self._servo_link.name]:
                del self._faults[key]

    def _final_outputs(self, link):
        """On close: drill off and Z held / servos held, one last time (best effort: the devices'
        watchdogs back it up)."""
        if not link.connected:
            return
        try:
            if link is self._board_link:
                d1 = self._board_measured[0] if self._board_measured else self.config.z_stroke_m
                with self._lock:
                    self._drill_on = False
                    request = self._outputs(z_command=(d1, self.config.z_max_speed_m_s, 0.0, 0.0, 0.0))
                self._io.transact(request)
            elif self._servo_measured is not None:
                self._bus.write_goals({joint.servo_id: (self._to_shaft(joint, position), 1.0)
                                       for joint, position in zip(self._joints, self._servo_measured[0])})
        except (DynamixelCommError, IoBoardTimeout, IoBoardRefused, *_PORT_ERRORS):
            pass

    # -- internals --------------------------------------------------------------------------
    def _reset_state(self):
        nan4 = (math.nan,) * 4
        self._state = api.MachineState(
            stamp_s=0.0,
            joints=api.JointSample((math.nan,) * 5, (math.nan,) * 5, (math.nan,) * 5, 0.0, stale=True),
            z_actuators=api.ZActuatorSample(nan4, False, 0.0, stale=True),
            load_cell=api.ForceSample(math.nan, 0, float(self.config.io_board_hx711_rate_hz), 0.0, stale=True),
            vacuum=api.VacuumSample(nan4, False, 0.0, stale=True),
            tool=api.ToolSample(False, math.nan, False, 0.0, stale=True))
        self._faults = {}
        self._servo_goals = {}
        # Servo IDs whose position is not known since homing: all of them at open, as the homing
        # corrections live in this process (the bridge references at configure); then those whose turn
        # count a reboot or a power loss reset.
        self._unreferenced = {joint.servo_id for joint in self._joints}
        self._corrections = {joint.servo_id: 0.0 for joint in self._joints}   # from homing: true - mapped
        self._homing_requested = False
        self._homing_aborted = False
        self._homing = None
        self._z_command = (self.config.z_stroke_m, self.config.z_max_speed_m_s, 0.0, 0.0, 0.0)
        self._drill_on = self._vacuum_on = False
        self._drill_limits = None
        self._heartbeat = 0
        self._loop_feeding = False
        self.board_info = None       # the board's ConfigAck: versions, reset cause, boot count
        self.board_status = None     # its latest Status
        self._servo_measured = self._board_measured = None
        self._load_cell_count = None
        self._load_cell_seq = 0
        self._last_force_stamp_s = 0.0
        self._force_samples.clear()
        self.load_cell_samples_lost = 0   # samples the history of a Status could not cover (host very late)
        self._hardware_tolerance = {joint.servo_id: ErrorTolerance(self.config.dynamixel_hardware_error_tolerance)
                                    for joint in self._joints}
        backoff = (self.config.reconnect_initial_s, self.config.reconnect_max_s)
        self._servo_link = _Link('dynamixel', self.config.dynamixel_port, (api.Subsystem.SERVOS,),
                                 ErrorTolerance(self.config.dynamixel_comm_error_tolerance), Backoff(*backoff))
        self._board_link = _Link('io_board', self.config.io_board_port,
                                 (api.Subsystem.Z_ACTUATORS, api.Subsystem.LOAD_CELL, api.Subsystem.VACUUM,
                                  api.Subsystem.TOOL),
                                 ErrorTolerance(self.config.io_board_comm_error_tolerance), Backoff(*backoff))
        self._links = (self._servo_link, self._board_link)
        self._bus = self._io = None

    def _shutdown(self):
        self._stop.set()
        for thread in self._threads:
            thread.join(timeout=2.0)
        self._threads = ()

    def _require_open(self):
        if not self._is_open:
            raise api.BackendNotOpenError('serial backend is not open')

    def diagnostics(self):
        """Per device (``dynamixel``, ``io_board``): string values for /diagnostics, with cycle statistics."""
        details = {}
        for link in self._links:
            values = {key: _text(value) for key, value in self.link_status[link.name].items()}
            values['port'] = link.path
            durations_ms = sorted(d * 1e3 for d in list(link.cycle_durations_s))   # a copy: the worker appends
            if durations_ms:
                values.update(cycle_p50_ms=f'{durations_ms[len(durations_ms) // 2]:.2f}',
                              cycle_p99_ms=f'{durations_ms[int(0.99 * (len(durations_ms) - 1))]:.2f}',
                              cycle_max_ms=f'{durations_ms[-1]:.2f}')
            details[link.name] = values
        board = details['io_board']
        board['load_cell_samples_lost'] = str(self.load_cell_samples_lost)
        info, status = self.board_info, self.board_status
        if info is not None:
            board.update(protocol_version=str(info.protocol_version),
                         firmware_version='.'.join(str(v) for v in info.firmware_version),
                         reset_cause=info.reset_cause.name.lower(), boot_count=str(info.boot_count))
        if status is not None:
            board.update(board_faults=', '.join(f.name.lower() for f in proto.BoardFault if f and f in status.fault),
                         air_pressure_pa=f'{status.air_pressure_pa:.0f}', drill_inhibit=status.drill_inhibit.name.lower(),
                         estop_input=_text(status.estop_input), cobot_stop_input=_text(status.cobot_stop_input))
        return details

    def cycle_durations_s(self, device):
        """Durations of the last (up to 1000) cycles of ``'dynamixel'`` or ``'io_board'``, s, oldest first."""
        return list({link.name: link for link in self._links}[device].cycle_durations_s)

    @property
    def link_status(self):
        """Per device: connected, stale, reconnect attempts, errors, last error, cycles (for diagnostics)."""
        return {link.name: {'connected': link.connected, 'stale': link.stale, 'attempts': link.backoff.attempts,
                            'consecutive_errors': link.tolerance.consecutive, 'total_errors': link.tolerance.total,
                            'last_error': link.last_error, 'watchdog_rearms': link.watchdog_rearms,
                            'low_latency': bool(link.port and link.port.low_latency), 'cycles': link.cycles}
                for link in self._links}


class ServoSpeedRefused(ValueError):
    """The configured speeds exceed what the servos on the bus can do (open fails with it, no retry)."""


class _Link:
    """One serial device's port, its reconnection schedule and error counters (worker thread only)."""

    def __init__(self, name, path, subsystems, tolerance, backoff):
        self.name, self.path, self.subsystems = name, path, subsystems
        self.tolerance, self.backoff = tolerance, backoff
        self.port = None
        self.connected = False
        self.stale = True
        self.last_error = ''
        self.refused = ''                  # why the device cannot serve this configuration (open fails)
        self.last_success_s = math.inf     # time of the last good exchange (now_s), inf before the first
        self.watchdog_rearms = 0
        self.clear_requested = False       # clear_faults() asked; the worker does it at its next cycle
        self.cleared = threading.Event()   # ... and sets this once that cycle is done
        self.cycles = 0
        self.cycle_durations_s = collections.deque(maxlen=1000)
        self._next_attempt_s = 0.0

    def open_port(self, path, baud_rate, lock_dir):
        self.port = open_serial_port(path, baud_rate, lock_dir or None)

    def ensure_connected(self, connect):
        """Connected now, or (when due) try `connect(self)`; on failure schedule the next try."""
        if self.connected:
            return True
        now = time.monotonic()
        if now < self._next_attempt_s:
            return False
        try:
            connect(self)
        except ServoSpeedRefused as error:
            self.refused = self.last_error = f'{self.name}: {error}'
            self.disconnect()
            self._next_attempt_s = now + self.backoff.next_delay_s()
            return False
        except (*_PORT_ERRORS, DynamixelCommError, IoBoardTimeout, IoBoardRefused, ValueError) as error:
            self.last_error = f'{self.name}: cannot open {self.path}: {error}'
            self.disconnect()
            self._next_attempt_s = now + self.backoff.next_delay_s()
            return False
        self.connected = True
        self.stale = False
        self.last_success_s = time.monotonic()    # connect() has just talked to the device
        self.backoff.reset()
        self.tolerance.success()
        return True

    def disconnect(self):
        self.connected = False
        self.stale = True
        if self.port is not None:
            try:
                self.port.close()
            except _PORT_ERRORS:
                pass
            self.port = None


def _text(value):
    return str(value).lower() if isinstance(value, bool) else str(value)


def _feed_estimate_m(status):
    """Feed position, m: only the end sensor exists; 0 with the drill off, NaN while feeding."""
    if status.feed_at_end:
        return _FEED_STROKE_M
    return math.nan if status.drill_valve else 0.0
