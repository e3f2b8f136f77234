"""The simulated ACME: actuators, contact and clamping, HX711 load cell, vacuum, drill, faults.

Pure and deterministic: :class:`SimMachine` advances by :meth:`SimMachine.step` and knows nothing
of wall-clock time or threads (see ``sim.backend`` for those).

Model
-----
- Servos (CoreXY motors A, B, tilts B, A) and the four Z actuators follow time-optimal
  trapezoidal profiles within their speed and acceleration limits.
- The panel is a surface (plane, cylinder, sphere, saddle or a point-normal grid, ``sim.panel``)
  placed in {0}; the nose (the TCP of the kinematic model, its tool axis included) meets it where
  it really is, and the clamp force is the contact of a flat nose pressed at the tilt error between
  tool axis and surface normal (``sim.panel.nose_contact``): ``k (d1_contact - d1)`` for a square
  nose on a plane (quasi-static: the structure's first mode, ~130 Hz, is far above the actuators'
  bandwidth). The tilt error is published with the tool state. The actuators slow down with load,
  ``v = v_cmd (1 - F / F_stall)``, so the force approaches the stall force
  ``actuator_force_limit_n`` and never exceeds it.
- Load cell: one conversion every 1 / ``load_cell_rate_hz`` (10 or 80 Hz), value = clamp force +
  drilling thrust (bit in the material) + spindle tone (drill running) + Gaussian noise.
- Vacuum per cup: first-order pump-down towards ``vacuum_max_pa`` lowered by the cup's leak
  (exact discretisation), first-order release when the valve closes; a lost seal holds no vacuum.
- Drill: the auto-feed advances at ``drill_feed_rate_m_s`` over the stroke while its valve is
  open, retracts when closed; the bit is in the material between ``drill_engage_feed_m`` and that
  plus the panel thickness.
- The I/O board is the firmware core itself (``sim.board``): it drives the Z actuators and the two
  valves from the pins the physics above gives it (Z positions, load-cell conversions, gauge
  vacuum, supply air ``supply_air_pa``, feed end, emergency-stop and cobot-stop inputs), so every
  drill, Z and press safety decision (floors, interlocks, on-time, guarded and bounded press,
  overdue sample, safety inputs, watchdog) is the board's own; the host commands reach it as
  ``SetOutputs`` once per ``board_cycle_s``, and the valve, inhibit, air, guard stop and board
  faults the bridge reads come from its ``Status``, as on the serial backend. The Venturi's vacuum
  falls with the supply below its 6 bar.
- Faults (``FaultInjection``, scheduled at a sim time): vacuum leak / seal loss / a marginal cup,
  load cell stuck / noisy / silent, servo overload (error latched, torque off until
  ``clear_faults``), one Z actuator out of sync (it slips by the offset and keeps it), low supply
  air, the emergency-stop and cobot-stop inputs, a board reboot, communication loss (state frozen
  and flagged stale, commands refused; the board's watchdog closes the drill and retracts Z, the
  servos' bus watchdog stops them).
"""
from __future__ import annotations

import collections
import math
from dataclasses import replace

import numpy as np

import acme_kinematics as ak

from ..backend import (CUP_NAMES, JOINT_COUNT, BackendError, DrillLimits, Fault, FaultCode, FaultInjection,
                       FaultKind, ForceSample, JointGoal, JointSample, MachineState, Subsystem,
                       ToolSample, VacuumSample, ZActuatorSample)
from .axes import advance_axes, stop_distance
from ..board_pins import BoardPins
from .board import BoardLink
from .config import SimConfig
from .panel import Contact, nose_contact

__all__ = ['SimMachine', 'SERVO_JOINT_NAMES', 'DEFAULT_FAULT_MAGNITUDES']

# Joint names of the servo joints q[1:], for fault targets (same as acme_common.joints.JOINT_NAMES[1:]).
SERVO_JOINT_NAMES = ('acme_corexy_a', 'acme_corexy_b', 'acme_tilt_b', 'acme_tilt_a')
DEFAULT_FAULT_MAGNITUDES = {
    FaultKind.VACUUM_LEAK: 150_000.0,     # Pa/s: holds ~20 kPa, far below any attach threshold
    FaultKind.LOAD_CELL_NOISY: 150.0,     # N RMS
    FaultKind.Z_OUT_OF_SYNC: 0.002,       # m
    FaultKind.AIR_LOW: 600e3,             # Pa: under the board's 620 kPa
    FaultKind.VACUUM_MARGINAL: 49e3,      # Pa: in the host's attach hysteresis band (48-50 kPa)
}
_CUP_FAULTS = (FaultKind.VACUUM_LEAK, FaultKind.SEAL_LOSS, FaultKind.Z_OUT_OF_SYNC, FaultKind.VACUUM_MARGINAL)
_VENTURI_RATED_PA = 600e3       # 6 bar for the vacuum (3.4): below it the Venturi pulls less
# What the board's link fields carry (PROTOCOL.md: u16 N and kN/m).
_MAX_FORCE_N, _MAX_STIFFNESS_N_PER_M = 65535.0, 65535e3
_WORKSPACE_X_M = (0.0, 0.302)   # maximum workspace (3.4): the stage's mechanical travel
_WORKSPACE_Y_M = (0.0, 0.237)
_TILT_STOP_RAD = math.radians(12.0)   # hard stops just beyond the +-10 deg range


class SimMachine:
    """A simulated ACME stepped in sim time.

    Parameters
    ----------
    config : SimConfig
        Physical parameters; ``config.faults`` are scheduled at construction.
    geometry : acme_kinematics.Geometry
        The kinematic model placing the nose and its tool axis (default: Table 4-1).
    """

    def __init__(self, config: SimConfig, geometry: ak.Geometry = ak.Geometry()):
        self.config = config
        self.geometry = geometry
        c = config
        self._tcp_offset = tuple(map(float, geometry.tcp_offset_m))
        self.panel = c.panel_surface(c.panel_contact_d1_m + self._tcp_offset[2])
        self._contact_cache: tuple[tuple[float, ...], Contact] | None = None
        self._under_cache: tuple | None = None
        self._rng = np.random.default_rng(c.seed)
        self._t = c.start_time_s
        q = np.asarray(c.initial_q, dtype=float)
        # Servos: q[1:] = (LA, LB, theta4, theta5).
        self._servo_pos = q[1:].copy()
        self._servo_vel = np.zeros(4)
        self._servo_target = q[1:].copy()
        self._servo_hw_speed = np.array([c.xy_motor_speed_m_s, c.xy_motor_speed_m_s,
                                         c.tilt_speed_rad_s, c.tilt_speed_rad_s])
        self._servo_accel = np.array([c.xy_motor_accel_m_s2, c.xy_motor_accel_m_s2,
                                      c.tilt_accel_rad_s2, c.tilt_accel_rad_s2])
        self._servo_speed = self._servo_hw_speed.copy()
        self._servo_torque_off = np.zeros(4, dtype=bool)
        # Z: four actuators, one commanded d1.
        self._z_pos = np.full(4, q[0])
        self._z_vel = np.zeros(4)
        self._z_offset = np.zeros(4)
        self._z_target = self._z_pos.copy()
        self._z_goal_m = float(q[0])         # the board's Z target (``_z_target``: per actuator, with offsets)
        # Vacuum, drill, air, safety inputs.
        self._vacuum = np.zeros(4)
        self._vacuum_reading = np.zeros(4)    # the gauges' latest sample (noise drawn once per step)
        self._extra_leak = np.zeros(4)
        self._seal_lost = np.zeros(4, dtype=bool)
        self._vacuum_held_at = np.full(4, math.inf)   # vacuum_marginal: the most a cup holds, Pa
        self._feed = 0.0
        self._supply_air_pa = c.supply_air_pa
        self._estop = self._cobot_stop = False
        # Load cell.
        self._lc_period = 1.0 / c.load_cell_rate_hz
        self._lc_next_t = self._t
        self._lc_seq = 0
        self._lc_stuck = False
        self._lc_silent = False
        self._lc_extra_noise = 0.0
        self._lc_latest = ForceSample(0.0, 0, c.load_cell_rate_hz, self._t)
        self._lc_queue: collections.deque[ForceSample] = collections.deque(
            maxlen=int(c.load_cell_rate_hz))
        # Faults.
        self._pending: list[FaultInjection] = sorted(c.faults, key=lambda f: f.start_s)
        self._hw_faults: dict[tuple[FaultCode, str], Fault] = {}
        self._comm_lost_since: float | None = None
        self._watchdog_fired = False
        self._frozen: MachineState | None = None
        # The I/O board: the firmware core on these physics, configured by the host at once.
        self._pins = BoardPins(self._z_pos, c.z_travel_m[1], c.z_speed_m_s, c.z_accel_m_s2, self._supply_air_pa)
        self._link = BoardLink(self._pins, c.load_cell_rate_hz, c.watchdog_timeout_s, c.board_cycle_s,
                               c.z_travel_m[1], c.z_speed_m_s)
        self._sample_load_cell()
        self._update_pins()
        self._link.exchange_if_due(self._t)

    # ------------------------------------------------------------------ time
    @property
    def time_s(self) -> float:
        """Current sim time, s."""
        return self._t

    def step(self, dt_s: float) -> None:
        """Advance the machine by ``dt_s`` seconds of sim time."""
        self._t += dt_s
        self._start_due_faults()
        self._step_servos(dt_s)
        self._step_z(dt_s)
        self._step_vacuum(dt_s)
        self._step_drill(dt_s)
        self._step_watchdog()
        while self._lc_next_t <= self._t + 1e-12:
            self._sample_load_cell()
        self._update_pins()
        if self._comm_lost_since is None:
            self._link.exchange_if_due(self._t)
        self._link.tick(self._t)

    # ------------------------------------------------------------------ commands
    def command_joints(self, goal: JointGoal) -> None:
        """Set the joint goal (see ``Backend.command_joints``); raises ValueError / BackendError."""
        self._refuse_when_silent('command_joints')
        d1, la, lb, tb, ta = goal.position
        low, high = self.config.z_travel_m
        if not low - 1e-9 <= d1 <= high + 1e-9:
            raise ValueError(f'd1: expected within the Z travel {self.config.z_travel_m} m, got {d1}')
        x, y = (la + lb) / 2.0, (lb - la) / 2.0
        if not (_WORKSPACE_X_M[0] - 1e-9 <= x <= _WORKSPACE_X_M[1] + 1e-9
                and _WORKSPACE_Y_M[0] - 1e-9 <= y <= _WORKSPACE_Y_M[1] + 1e-9):
            raise ValueError(f'CoreXY target X={x:.4f} m, Y={y:.4f} m: expected within the stage travel '
                             f'X {_WORKSPACE_X_M}, Y {_WORKSPACE_Y_M} m')
        for name, angle in (('theta4', tb), ('theta5', ta)):
            if abs(angle) > _TILT_STOP_RAD:
                raise ValueError(f'{name}: expected within the hard stops +-{_TILT_STOP_RAD:.4f} rad, '
                                 f'got {angle}')
        for name, value, most in (('stop_at_clamp_force_n', goal.stop_at_clamp_force_n, _MAX_FORCE_N),
                                  ('press_peak_force_n', goal.press_peak_force_n, _MAX_FORCE_N),
                                  ('contact_stiffness_n_per_m', goal.contact_stiffness_n_per_m,
                                   _MAX_STIFFNESS_N_PER_M)):
            if value > most:
                raise ValueError(f'{name}: expected 0..{most:g} (I/O-board field), got {value}')
        self._servo_target = np.array([la, lb, tb, ta])
        self._servo_speed = np.minimum(np.asarray(goal.max_velocity[1:]), self._servo_hw_speed)
        self._link.z_command = (float(d1), min(goal.max_velocity[0], self.config.z_speed_m_s),
                                goal.stop_at_clamp_force_n, goal.press_peak_force_n, goal.contact_stiffness_n_per_m)

    def stop_motion(self) -> None:
        """Brake every axis at its acceleration limit and hold where it stops."""
        self._refuse_when_silent('stop_motion')
        self._stop_all_axes()

    def set_vacuum(self, on: bool) -> None:
        """Ask the board to open or close the Venturi valve (at the next host cycle)."""
        self._refuse_when_silent('set_vacuum')
        self._link.vacuum_on = bool(on)

    def set_drill(self, on: bool, limits: DrillLimits | None = None) -> None:
        """Ask the board for the drill within ``limits`` (it opens the valve only within its own
        interlocks and floors), or for the drill off (at the next host cycle)."""
        self._refuse_when_silent('set_drill')
        if on and limits is None:
            raise ValueError('set_drill: drill on needs its DrillLimits')
        self._link.drill_limits = limits if on else None

    def clear_faults(self) -> None:
        """Reboot faulted servos (torque back on, holding where they are) and clear the board's
        faults whose cause is gone (an exchange at once, so the next state shows what it left)."""
        self._refuse_when_silent('clear_faults')
        self._servo_target[self._servo_torque_off] = self._servo_pos[self._servo_torque_off]
        self._servo_torque_off[:] = False
        for key in [k for k in self._hw_faults if k[0] is FaultCode.SERVO_FAULT]:
            del self._hw_faults[key]
        self._link.clear_faults()
        self._link.exchange(self._t)

    def inject_fault(self, injection: FaultInjection) -> None:
        """Schedule a fault (starts at ``injection.start_s``, at once if that has passed).

        Raises
        ------
        ValueError
            A target that does not exist for that fault, or a negative magnitude.
        """
        self._validate_injection(injection)
        self._pending.append(injection)
        self._pending.sort(key=lambda f: f.start_s)
        self._start_due_faults()

    # ------------------------------------------------------------------ measurements
    def read_state(self) -> MachineState:
        """Snapshot of the measurements (frozen and flagged stale during a communication loss)."""
        if self._frozen is not None:
            return self._frozen
        return self._snapshot()

    def ground_truth(self) -> MachineState:
        """What the machine really does now, even during a communication loss (for tests)."""
        return self._snapshot()

    def drain_force_samples(self) -> list[ForceSample]:
        """Load-cell samples since the previous call (none arrive during a communication loss)."""
        samples = list(self._lc_queue)
        self._lc_queue.clear()
        return samples

    @property
    def true_clamp_force_n(self) -> float:
        """Force between nose and panel along the tool axis, N (ground truth, no sensor)."""
        return self.contact().axial_force_n

    def contact(self) -> Contact:
        """The nose against the panel now (ground truth); no contact and a NaN tilt error off the panel."""
        q = (float(np.mean(self._z_pos)), *map(float, self._servo_pos))
        if self._contact_cache is None or self._contact_cache[0] != q:
            d1, la, lb, theta4, theta5 = q
            x, y = ak.motors_to_xy(la, lb)
            tcp = (x + self._tcp_offset[0], y + self._tcp_offset[1], d1 + self._tcp_offset[2])
            if self._under_cache is None or self._under_cache[0] != q[1:]:
                # What is under the nose and where the tool points change with X-Y and the tilts only.
                axis = ak.tool_axis(theta4, theta5, self.geometry)
                try:
                    under = self.panel.height_and_normal(tcp[0], tcp[1])
                except ValueError:  # beyond the edge of a cylinder or sphere: nothing under the nose
                    under = None
                self._under_cache = (q[1:], axis, under)
            _, axis, under = self._under_cache
            if under is None:
                contact = Contact(0.0, 0.0, math.nan, -math.inf)
            else:
                contact = nose_contact(self.panel, tcp, axis, self.config.contact_stiffness_n_per_m,
                                       self.config.nose_radius_m, under)
            self._contact_cache = (q, contact)
        return self._contact_cache[1]

    # ------------------------------------------------------------------ internals
    def _snapshot(self) -> MachineState:
        t = self._t
        d1 = float(np.mean(self._z_pos))
        force = self.true_clamp_force_n
        joints = JointSample(
            position=(d1, *map(float, self._servo_pos)),
            velocity=(float(np.mean(self._z_vel)), *map(float, self._servo_vel)),
            effort=(force,) + (math.nan,) * (JOINT_COUNT - 1),
            stamp_s=t)
        status = self._link.status      # what the bridge reads of the board, as on the serial backend
        z = ZActuatorSample(tuple(map(float, self._z_pos)), status.guard_stopped, t)
        vacuum = VacuumSample(tuple(map(float, self._vacuum_reading)), status.vacuum_valve, t)
        tool = ToolSample(self._pins.drill_valve, self._feed, self._feed >= self.config.drill_stroke_m - 1e-6, t,
                          normality_error_rad=self.contact().tilt_error_rad, valve_open=status.drill_valve,
                          inhibit=int(status.drill_inhibit), air_pressure_pa=status.air_pressure_pa)
        return MachineState(t, joints, z, self._lc_latest, vacuum, tool,
                            tuple(self._hw_faults.values()) + tuple(self._link.faults.values()))

    def _refuse_when_silent(self, what: str) -> None:
        if self._comm_lost_since is not None:
            raise BackendError(f'{what}: communication lost since t={self._comm_lost_since:.3f} s; '
                               'the devices do not answer')

    def _stop_all_axes(self) -> None:
        c = self.config
        self._servo_target = self._servo_pos + stop_distance(self._servo_vel, self._servo_accel)
        stop_d1 = float(np.mean(self._z_pos + stop_distance(self._z_vel, c.z_accel_m_s2)))
        self._link.z_command = (min(max(stop_d1, c.z_travel_m[0]), c.z_travel_m[1]), c.z_speed_m_s, 0.0, 0.0, 0.0)

    def _update_z_target(self) -> None:
        low, high = self.config.z_travel_m
        offset = np.where(self._z_goal_m + self._z_offset > high, -self._z_offset, self._z_offset)
        self._z_target = np.clip(self._z_goal_m + offset, low, high)

    def _update_pins(self) -> None:
        """What the board's inputs read now."""
        pins = self._pins
        pins.z_positions_m = self._z_pos.tolist()
        pins.vacuum_pa = self._vacuum_reading.tolist()
        pins.air_pressure_pa = self._supply_air_pa
        pins.feed_at_end = self._feed >= self.config.drill_stroke_m - 1e-6
        pins.estop, pins.cobot_stop = self._estop, self._cobot_stop
        # The drivers' current limit: only while the actuators push (a nose that merely rests there does not).
        pins.overloaded = bool(np.any(self._z_vel < 0.0)) and \
            self.true_clamp_force_n >= self.config.actuator_force_limit_n

    def _step_servos(self, dt: float) -> None:
        pos, vel = advance_axes(self._servo_pos, self._servo_vel, self._servo_target,
                                self._servo_speed, self._servo_accel, dt)
        off = self._servo_torque_off
        self._servo_pos = np.where(off, self._servo_pos, pos)
        self._servo_vel = np.where(off, 0.0, vel)

    def _step_z(self, dt: float) -> None:
        """The four actuators towards the board's command (an out-of-sync one offset into the travel,
        so the spread shows even at home)."""
        c = self.config
        goal = self._pins.z_target_m
        if goal != self._z_goal_m:
            self._z_goal_m = goal
            self._update_z_target()
        # advance_axes needs a speed limit > 0: a tiny one brakes Z and holds it where the board says stop.
        speed = max(1e-9, self._pins.z_speed_m_s)
        pos, vel = advance_axes(self._z_pos, self._z_vel, self._z_target, speed, c.z_accel_m_s2, dt)
        force = self.true_clamp_force_n
        if force > 0.0:
            # The actuators slow down under load and stall at their force limit.
            load_factor = max(0.0, 1.0 - force / c.actuator_force_limit_n)
            vel = np.where(vel < 0.0, vel * load_factor, vel)
            pos = self._z_pos + np.where(vel < 0.0, vel * dt, pos - self._z_pos)
        self._z_pos = np.clip(pos, *c.z_travel_m)
        self._z_vel = vel

    def _step_vacuum(self, dt: float) -> None:
        c = self.config
        leak = np.asarray(c.cup_leak_rates_pa_s) + self._extra_leak
        if self._pins.vacuum_valve:
            tau = c.vacuum_pump_time_constant_s
            steady = c.vacuum_max_pa * min(1.0, self._supply_air_pa / _VENTURI_RATED_PA) - leak * tau
        else:
            tau = c.vacuum_release_time_constant_s
            steady = -leak * tau
        decay = math.exp(-dt / tau)
        self._vacuum = np.maximum(steady + (self._vacuum - steady) * decay, 0.0)
        self._vacuum[self._seal_lost] = 0.0
        self._vacuum = np.minimum(self._vacuum, self._vacuum_held_at)
        # Sampled here, not at each read: reading the same instant twice gives the same sample.
        self._vacuum_reading = np.maximum(self._vacuum + self._rng.normal(0.0, c.vacuum_noise_pa, 4), 0.0)

    def _step_drill(self, dt: float) -> None:
        c = self.config
        if self._pins.drill_valve:
            self._feed = min(self._feed + c.drill_feed_rate_m_s * dt, c.drill_stroke_m)
        else:
            self._feed = max(self._feed - c.drill_retract_rate_m_s * dt, 0.0)

    def _step_watchdog(self) -> None:
        if (self._comm_lost_since is None or self._watchdog_fired
                or self._t - self._comm_lost_since < self.config.watchdog_timeout_s):
            return
        # The servos heard nothing for their bus watchdog: they stop (the board's own watchdog closes
        # the drill and retracts Z).
        self._watchdog_fired = True
        self._servo_target = self._servo_pos + stop_distance(self._servo_vel, self._servo_accel)

    def _sample_load_cell(self) -> None:
        c = self.config
        t = self._lc_next_t
        self._lc_next_t += self._lc_period
        if self._lc_silent:
            return                    # the HX711 does not convert: neither the board nor the host hear of it
        self._lc_seq += 1
        if self._lc_stuck:
            value = self._lc_latest.force_n
        else:
            value = self.true_clamp_force_n
            bit_in = c.drill_engage_feed_m <= self._feed <= c.drill_engage_feed_m + c.panel_thickness_m
            drilling = self._pins.drill_valve
            if drilling and bit_in:
                value += c.drill_thrust_n
            if drilling:
                value += c.spindle_force_amplitude_n * math.sin(2.0 * math.pi * c.spindle_frequency_hz * t)
            value += self._rng.normal(0.0, math.hypot(c.load_cell_noise_n, self._lc_extra_noise))
        sample = ForceSample(float(value), self._lc_seq, c.load_cell_rate_hz, t)
        self._pins.convert(sample.force_n)
        if self._frozen is None:
            self._lc_latest = sample
            self._lc_queue.append(sample)

    def _validate_injection(self, injection: FaultInjection) -> None:
        kind, target = injection.kind, injection.target
        if not math.isfinite(injection.magnitude) or injection.magnitude < 0.0:
            raise ValueError(f'{kind.value}: magnitude: expected a finite value >= 0, got {injection.magnitude}')
        if kind in _CUP_FAULTS:
            if target not in CUP_NAMES:
                raise ValueError(f'{kind.value}: target: expected one of {CUP_NAMES}, got {target!r}')
        elif kind is FaultKind.SERVO_OVERLOAD:
            if target not in SERVO_JOINT_NAMES:
                raise ValueError(f'{kind.value}: target: expected one of {SERVO_JOINT_NAMES}, got {target!r}')

    def _start_due_faults(self) -> None:
        while self._pending and self._pending[0].start_s <= self._t + 1e-12:
            self._start_fault(self._pending.pop(0))

    def _start_fault(self, injection: FaultInjection) -> None:
        kind = injection.kind
        magnitude = injection.magnitude or DEFAULT_FAULT_MAGNITUDES.get(kind, 0.0)
        if kind is FaultKind.VACUUM_LEAK:
            self._extra_leak[CUP_NAMES.index(injection.target)] += magnitude
        elif kind is FaultKind.SEAL_LOSS:
            self._seal_lost[CUP_NAMES.index(injection.target)] = True
        elif kind is FaultKind.LOAD_CELL_STUCK:
            self._lc_stuck = True
        elif kind is FaultKind.LOAD_CELL_NOISY:
            self._lc_extra_noise = magnitude
        elif kind is FaultKind.SERVO_OVERLOAD:
            index = SERVO_JOINT_NAMES.index(injection.target)
            self._servo_torque_off[index] = True
            self._hw_faults[(FaultCode.SERVO_FAULT, injection.target)] = Fault(
                FaultCode.SERVO_FAULT, Subsystem.SERVOS, injection.target,
                f'{injection.target}: overload error (hardware error status bit 5), torque off', self._t)
        elif kind is FaultKind.Z_OUT_OF_SYNC:
            # The actuator slips by the offset at once (so the spread shows even while the board holds
            # Z still) and keeps it as Z moves.
            index = CUP_NAMES.index(injection.target)
            self._z_offset[index] = magnitude
            self._update_z_target()
            low, high = self.config.z_travel_m
            slip = self._z_target[index] - min(max(self._z_goal_m, low), high)
            self._z_pos[index] = min(max(self._z_pos[index] + slip, low), high)
        elif kind is FaultKind.AIR_LOW:
            self._supply_air_pa = magnitude
        elif kind is FaultKind.ESTOP:
            self._estop = True
        elif kind is FaultKind.COBOT_STOP:
            self._cobot_stop = True
        elif kind is FaultKind.LOAD_CELL_SILENT:
            self._lc_silent = True
        elif kind is FaultKind.BOARD_REBOOT:
            self._link.reboot()
        elif kind is FaultKind.VACUUM_MARGINAL:
            self._vacuum_held_at[CUP_NAMES.index(injection.target)] = magnitude
        elif kind is FaultKind.COMM_LOSS:
            if self._comm_lost_since is None:
                state = self._snapshot()
                self._frozen = _stale_copy(state)
                self._comm_lost_since = self._t
                self._watchdog_fired = False
        elif kind is FaultKind.CLEAR:
            self._clear_injected()

    def _clear_injected(self) -> None:
        self._pending.clear()
        self._extra_leak[:] = 0.0
        self._seal_lost[:] = False
        self._lc_stuck = self._lc_silent = False
        self._lc_extra_noise = 0.0
        self._z_offset[:] = 0.0
        self._update_z_target()
        self._vacuum_held_at[:] = math.inf
        self._supply_air_pa = self.config.supply_air_pa
        self._estop = self._cobot_stop = False     # the inputs released (the board keeps its latch)
        if self._comm_lost_since is not None:
            self._link.reconnect()
        self._comm_lost_since = None
        self._frozen = None
        # A latched servo error stays until clear_faults() reboots the servo, as on the real bus.


def _stale_copy(state: MachineState) -> MachineState:
    """The same measurements, every sample flagged stale (what a silent bus leaves behind)."""
    return replace(
        state,
        joints=replace(state.joints, stale=True),
        z_actuators=replace(state.z_actuators, stale=True),
        load_cell=replace(state.load_cell, stale=True),
        vacuum=replace(state.vacuum, stale=True),
        tool=replace(state.tool, stale=True),
        faults=state.faults + (Fault(FaultCode.COMM_LOSS, Subsystem.SERVOS, 'all devices',
                                     'no answer from the servo bus or the I/O board', state.stamp_s),))
