"""Safety interlocks of the bridge (pure): what may be commanded, and what a fault makes happen.

Whoever sends a command, it passes here before it reaches the backend:

- joint limits (``acme_kinematics.JointLimits``: d1, carriage X and Y, tilts) and speed limits
  (per joint, from ``speed_scale`` x the hardware maximum, scaled so that all joints arrive
  together);
- no X-Y or tilt motion while the nose is pressed onto the panel (refused when commanded, and a
  ``contact_while_moving`` fault when contact appears during such a motion), nor with Z less than
  ``xy_clearance_m`` above the last contact, and no motion at all while the drill runs;
- no motion of an axis whose reference is lost (a servo reboot or power loss: home first);
- every move that lowers Z is guarded at the maximum clamp force at least, and every guarded
  descent is bounded: it slows near the force so that the peak stays within
  ``press_overshoot_fraction`` of it and never above the maximum clamp force;
- the drill only while every cup is attached, the clamp force is at or above the threshold on a
  trustworthy load cell, and no fault is latched;
- the vacuum cannot be released while the nose is pressed or the drill runs;
- the drill stays on no longer than ``drill_max_on_s`` (a dead-man: a client that dies with the
  drill on does not leave it running).

A refused command raises :class:`CommandRefusedError` whose message is the reason.

:class:`Interlocks.update` watches the machine state and latches faults: vacuum lost on a cup, a
stale / stuck / noisy load cell, clamp lost while drilling, the drill on longer than
``drill_max_on_s``, contact while X-Y or tilts move, Z actuators out of sync, a servo fault or a
communication loss reported by the backend, stale subsystems. Each newly latched fault must be
answered by the bridge with the :meth:`Interlocks.safe_reaction`: drill off and Z retracted (X-Y and
tilts hold; the vacuum stays on so ACME stays on the panel). Latched faults block the drill and
lowering Z until :meth:`Interlocks.reset` finds their cause gone.
"""
from __future__ import annotations

import collections
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

import acme_kinematics as ak
from acme_common.settings import check_bounds, setting

from . import io_board_firmware as firmware
from .backend import (CUP_NAMES, JOINT_COUNT, DrillLimits, Fault, FaultCode, ForceSample, JointGoal,
                      MachineState, Subsystem)

__all__ = ['InterlockConfig', 'Interlocks', 'CommandRefusedError', 'InvalidCommandError', 'LimitRefusedError',
           'NotReferencedError', 'STOP_FAULTS', 'SubsystemHealth',
           'HARDWARE_MAX_VELOCITY', 'synchronised_velocities']

#: Hardware speed limits of (d1, LA, LB, theta4, theta5): Z 10 mm/s, CoreXY motors 62 mm/s,
#: tilts 5.5 rev/min (thesis 3.4).
HARDWARE_MAX_VELOCITY = (0.010, 0.062, 0.062, 5.5 * 2.0 * math.pi / 60.0, 5.5 * 2.0 * math.pi / 60.0)
_POSITION_TOLERANCE = 1e-6      # m / rad: a "move" smaller than this is a hold
_MIN_VELOCITY = 1e-6            # m/s or rad/s given to joints that hold (the contract wants > 0)
_NOISE_WINDOW = 16              # load-cell samples in the noise estimate
_RATE_WINDOW_S = 1.0            # s of samples in the per-subsystem rate estimate
_MIN_AUTO_LC_TIMEOUT_S = 0.15   # s: a host poll stalled by a loaded CPU is not a dead load cell
_MOVING_VELOCITY = 1e-4         # m/s, rad/s: a servo joint faster than this is moving
_SERVO_JOINT_LABELS = ('corexy_a', 'corexy_b', 'tilt_b', 'tilt_a')
#: Faults of the stop inputs (e-stop, cobot safety): no motion at all while latched or present.
STOP_FAULTS = frozenset((FaultCode.EMERGENCY_STOP, FaultCode.COBOT_STOP))
#: Hard bounds of the interlock settings (thesis): passive normalisation (3.3), the maximum clamp
#: force every unit takes (Table 3-4, lower end of 1500-2360 N), the vacuum at which four 100 mm cups
#: (3.5: 100-120 mm) hold that clamp reaction, one atmosphere.
PASSIVE_NORMALISATION_N = 565.77
MAX_CLAMP_FORCE_N = 1500.0
CUP_HOLD_MIN_PA = MAX_CLAMP_FORCE_N / (4 * math.pi * 0.05 ** 2)
ATMOSPHERE_PA = 101_325.0


class CommandRefusedError(ValueError):
    """A command an interlock refuses; the message says why (the subclass, what kind of refusal)."""


class InvalidCommandError(CommandRefusedError):
    """A command malformed or out of its field's range (not a value of the machine)."""


class LimitRefusedError(CommandRefusedError):
    """A target beyond a joint limit (or a pose out of reach)."""


class NotReferencedError(CommandRefusedError):
    """A motion of an axis whose position is not known (home first)."""


@dataclass(frozen=True)
class InterlockConfig:
    """Thresholds and timeouts of the interlocks (SI units).

    Attributes
    ----------
    limits : acme_kinematics.JointLimits
        Joint limits (d1, X, Y, tilts).
    max_velocity : tuple of 5 float
        Hardware speed limit per joint, m/s and rad/s.
    clamp_force_threshold_n : float
        Clamp force required before (and while) drilling, N. Default 600 N: above the 565.77 N
        that passive normalisation needs (3.3), below the sequencer's 700 N press target so that
        noise and the spindle tone around a 700 N press do not trip it.
    clamp_hysteresis_n : float
        While drilling, the force may fall this far below the threshold before ``clamp_lost``, N.
    max_clamp_force_n : float
        Largest clamp force any Z move may build, N (thesis: 1500-2360 N maximum).
    contact_force_n : float
        Force above which the nose counts as pressed onto the panel, N.
    attach_threshold_pa : float
        Gauge vacuum above which a cup counts as attached, Pa.
    vacuum_hysteresis_pa : float
        Once attached, a cup stays attached until its vacuum falls this far below
        ``attach_threshold_pa``, Pa: gauge noise around the threshold (the pump-down crossing it, a
        leaky cup holding just above it) is not a vacuum loss.
    state_timeout_s : float
        Age after which servo, Z, vacuum or tool samples count as stale, s.
    load_cell_timeout_s : float
        Age after which the load cell counts as stale, s; 0 = 3.5 sample periods, at least 0.15 s.
    stuck_samples : int
        Consecutive identical load-cell samples that mean a stuck load cell.
    noise_limit_n : float
        Load-cell noise (robust RMS estimate) above which it counts as noisy, N.
    z_sync_tolerance_m : float
        Largest spread between the four Z actuators before ``z_out_of_sync``, m.
    retracted_clearance_m : float
        Z within this of d1 max counts as retracted (used when the load cell cannot be trusted), m.
    drill_max_on_s : float
        Longest the drill may stay on before ``drill_timeout``, s of backend time. Default 30 s:
        well above the sequencer's 5 s drill time and its 15 s feed-sensor timeout.
    xy_clearance_m : float
        X-Y and tilt moves only with Z at least this above the last contact (the highest d1 at which
        the nose touched), m. Default 0.002: below the sequencer's 3 mm retract between holes.
    drill_requester_timeout_s : float
        Wall seconds without a heartbeat from a drill goal's client after which the drill is turned
        off (the client crashed or hangs). Default 0.6 s (6 heartbeats at 10 Hz): a requester that
        disappears has the drill stopped within 1 s with 0.4 s left for the control tick, the drill's
        own switch-off and a loaded host's scheduling, while hiccups of a few hundred ms do not stop a
        healthy drill.
    press_overshoot_fraction : float
        Bounded press: the guarded descent slows near the force so that one load-cell sample's
        travel plus the stop adds at most this fraction of the target. Default 0.04: within the
        5 % the press must hold, the rest left to noise and a stiffer spot of the panel.
    contact_stiffness_n_per_m : float
        Panel contact stiffness the bounded press assumes, N/m (Appendix C: 2.77e6); a stiffer
        panel overshoots in proportion.
    drill_valve_open_timeout_s : float
        A drill goal whose valve the board has not reported open this long after the command fails
        (``VALVE_NOT_OPENED``, with the board's inhibit reason), s of backend time. Default 0.3 s:
        a few board cycles and control ticks on a loaded host.
    min_air_pressure_pa : float
        Supply air below which the drill is refused, Pa gauge; never below the board's own minimum
        (``io_board_firmware.AIR_MIN_PA``, 620 kPa = 90 psi), so the host never accepts what the board
        refuses.
    """

    limits: ak.JointLimits = field(default_factory=ak.JointLimits)
    max_velocity: tuple[float, ...] = setting(HARDWARE_MAX_VELOCITY, high=HARDWARE_MAX_VELOCITY,
                                              source='thesis 3.4: Z 10 mm/s, X-Y 62 mm/s, tilts 5.5 rev/min')
    clamp_force_threshold_n: float = setting(600.0, low=PASSIVE_NORMALISATION_N, high=MAX_CLAMP_FORCE_N,
                                             source='thesis 3.3: passive normalisation needs 565.77 N; '
                                                    'at most the maximum clamp force')
    clamp_hysteresis_n: float = setting(100.0, low=0.0, high=PASSIVE_NORMALISATION_N,
                                        source='the hold minimum, threshold - hysteresis, is never negative')
    max_clamp_force_n: float = setting(1500.0, low=700.0, high=MAX_CLAMP_FORCE_N,
                                       source='thesis Table 3-2: 700 N required; Table 3-4: 1500-2360 N '
                                              'achievable, the lower end is what every unit takes')
    contact_force_n: float = 30.0
    attach_threshold_pa: float = setting(50_000.0, low=CUP_HOLD_MIN_PA, high=ATMOSPHERE_PA,
                                         source='thesis 3.5: four 100 mm cups hold the 1500 N clamp reaction '
                                                'from 1500 N / (4 pi (0.05 m)^2) = 47.7 kPa; gauge vacuum '
                                                'cannot exceed one atmosphere')
    vacuum_hysteresis_pa: float = 2_000.0
    state_timeout_s: float = 0.25
    load_cell_timeout_s: float = 0.0
    stuck_samples: int = 10
    noise_limit_n: float = 40.0
    z_sync_tolerance_m: float = 0.001
    retracted_clearance_m: float = 0.002
    drill_max_on_s: float = setting(30.0, high=60.0, source='thesis 4.4.2: a hole drills in about 16 s; '
                                                            'a longer limit is no dead-man')
    xy_clearance_m: float = 0.002
    drill_requester_timeout_s: float = setting(0.6, low=0.05, high=1.0,
                                               source='a silent requester has the drill stopped within 1 s')
    press_overshoot_fraction: float = setting(0.04, low=0.001, high=0.05,
                                              source='the press must hold within 5 % of its force')
    contact_stiffness_n_per_m: float = setting(2.77e6, low=2.77e6,
                                               source='Appendix C: a softer assumption lets the measured '
                                                      'panel overshoot the bounded press')
    drill_valve_open_timeout_s: float = setting(0.3, low=0.05, high=1.0,
                                                source='the board opens the valve within a few of its 10 ms loops')
    min_air_pressure_pa: float = setting(firmware.AIR_MIN_PA, low=firmware.AIR_MIN_PA,
                                         source="the I/O board's own floor (firmware AIR_MIN_PA)")

    def __post_init__(self):
        if len(self.max_velocity) != JOINT_COUNT or not all(
                math.isfinite(v) and v > 0.0 for v in self.max_velocity):
            raise ValueError(f'max_velocity: expected {JOINT_COUNT} speeds > 0, got {self.max_velocity}')
        for name in ('clamp_force_threshold_n', 'max_clamp_force_n', 'contact_force_n',
                     'attach_threshold_pa', 'state_timeout_s', 'noise_limit_n',
                     'z_sync_tolerance_m', 'retracted_clearance_m', 'drill_max_on_s',
                     'xy_clearance_m', 'drill_requester_timeout_s', 'press_overshoot_fraction',
                     'contact_stiffness_n_per_m', 'drill_valve_open_timeout_s', 'min_air_pressure_pa'):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise ValueError(f'{name}: expected a finite value > 0, got {value!r}')
        for name in ('clamp_hysteresis_n', 'vacuum_hysteresis_pa', 'load_cell_timeout_s'):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name}: expected a finite value >= 0, got {value!r}')
        if not self.contact_force_n < self.clamp_force_threshold_n <= self.max_clamp_force_n:
            raise ValueError('expected contact_force_n < clamp_force_threshold_n <= max_clamp_force_n, got '
                             f'{self.contact_force_n}, {self.clamp_force_threshold_n}, {self.max_clamp_force_n}')
        if int(self.stuck_samples) != self.stuck_samples or self.stuck_samples < 3:
            raise ValueError(f'stuck_samples: expected an integer >= 3, got {self.stuck_samples!r}')
        check_bounds(self)
        if self.attach_threshold_pa - self.vacuum_hysteresis_pa < CUP_HOLD_MIN_PA:
            raise ValueError(f'vacuum_hysteresis_pa: expected attach_threshold_pa - vacuum_hysteresis_pa >= '
                             f'{CUP_HOLD_MIN_PA:.0f} Pa (a cup that counts as attached holds the maximum clamp '
                             f'reaction), got {self.attach_threshold_pa} - {self.vacuum_hysteresis_pa}')
        if self.clamp_force_threshold_n - self.clamp_hysteresis_n < self.contact_force_n:
            raise ValueError(f'clamp_hysteresis_n: expected the hold minimum clamp_force_threshold_n - '
                             f'clamp_hysteresis_n >= contact_force_n ({self.contact_force_n} N), got '
                             f'{self.clamp_force_threshold_n} - {self.clamp_hysteresis_n}')

    @classmethod
    def from_params(cls, params: Mapping[str, Any], limits: ak.JointLimits | None = None) -> 'InterlockConfig':
        """Build from plain parameter values (``interlocks.*`` of the bridge, prefix removed).

        Raises
        ------
        ValueError
            An unknown name or a bad value, naming it.
        """
        known = {f.name for f in fields(cls)} - {'limits'}
        values: dict[str, Any] = {}
        for name, value in params.items():
            if name not in known:
                raise ValueError(f'interlocks.{name}: unknown parameter; expected one of {sorted(known)}')
            if name == 'max_velocity':
                values[name] = tuple(float(v) for v in value)
            elif name == 'stuck_samples':
                values[name] = int(value)
            else:
                values[name] = float(value)
        try:
            return cls(limits=limits or ak.JointLimits(), **values)
        except ValueError as exc:
            raise ValueError(f'interlocks.{exc}') from None


@dataclass(frozen=True)
class SubsystemHealth:
    """Freshness and faults of one subsystem, for ``/diagnostics``.

    Attributes
    ----------
    age_s : float
        Age of the latest sample, s.
    stale : bool
        Older than its timeout, or flagged stale by the backend.
    sample_rate_hz : float
        Measured rate of new samples over the last second, Hz.
    faults : tuple of Fault
        Latched faults of the subsystem.
    """

    age_s: float
    stale: bool
    sample_rate_hz: float
    faults: tuple[Fault, ...] = ()


def synchronised_velocities(current: Sequence[float], target: Sequence[float],
                            max_velocity: Sequence[float]) -> tuple[float, ...]:
    """Per-joint speeds so that every joint arrives together, none above its limit.

    The move takes the time of its slowest joint at full speed; the others are slowed to match,
    which gives straight lines in joint space (and in X-Y, through the linear CoreXY map).

    Parameters
    ----------
    current, target : sequence of 5 float
        Joint vectors, m and rad.
    max_velocity : sequence of 5 float
        Speed limits, m/s and rad/s, > 0.

    Returns
    -------
    tuple of 5 float
        Speeds, m/s and rad/s (a tiny positive value for joints that do not move).
    """
    distance = np.abs(np.asarray(target, float) - np.asarray(current, float))
    limit = np.asarray(max_velocity, float)
    duration = float(np.max(distance / limit))
    if duration <= 0.0:
        return tuple(float(v) for v in limit)
    return tuple(float(v) for v in np.clip(distance / duration, _MIN_VELOCITY, limit))


class Interlocks:
    """Command checks and fault supervision over a stream of machine states.

    Parameters
    ----------
    config : InterlockConfig
    load_cell_rate_hz : float
        Configured HX711 rate (sets the automatic load-cell timeout).
    """

    def __init__(self, config: InterlockConfig, load_cell_rate_hz: float = 80.0):
        self.config = config
        self.load_cell_timeout_s = config.load_cell_timeout_s or max(3.5 / load_cell_rate_hz, _MIN_AUTO_LC_TIMEOUT_S)
        self._latched: dict[tuple[FaultCode, str], Fault] = {}
        self._state: MachineState | None = None
        self._now_s = 0.0
        self._last_force: ForceSample | None = None
        self._identical_run = 0
        self._force_window: collections.deque[float] = collections.deque(maxlen=_NOISE_WINDOW)
        self._noise_n = 0.0
        self._vacuum_armed = False
        self._cups_held = (False,) * len(CUP_NAMES)   # per cup: attached at the previous update
        self._drill_on_since_s: float | None = None
        self.last_contact_d1_m: float | None = None    # highest d1 of the latest contact
        self._in_contact = False
        self._stamps = {s: collections.deque() for s in Subsystem}

    # ---------------------------------------------------------------- supervision
    def update(self, state: MachineState, force_samples: Iterable[ForceSample], now_s: float) -> list[Fault]:
        """Take a new state and the load-cell samples since the last call; return faults newly latched.

        Parameters
        ----------
        state : MachineState
            Latest snapshot.
        force_samples : iterable of ForceSample
            Every load-cell sample since the previous call, oldest first.
        now_s : float
            Backend time now, s.

        Returns
        -------
        list of Fault
            Faults latched by this update; the bridge answers each with the safe reaction.
        """
        self._state, self._now_s = state, now_s
        for sample in force_samples:
            self._take_force_sample(sample)
        self._record_stamps(state)
        self._cups_held = self.cups_attached(state) if state.vacuum.valve_open else (False,) * len(CUP_NAMES)
        self._arm_vacuum(state, now_s)
        self._time_drill(state)
        self._track_contact(state)
        new: list[Fault] = []
        for fault in self._present_faults(state, now_s):
            key = (fault.code, fault.target)
            if key not in self._latched:
                self._latched[key] = fault
                new.append(fault)
        return new

    def latch(self, fault: Fault) -> None:
        """Latch a fault that an event raised (not a condition of the state): ``reset`` clears it."""
        self._latched.setdefault((fault.code, fault.target), fault)

    @property
    def active_faults(self) -> tuple[Fault, ...]:
        """Latched faults, oldest first."""
        return tuple(self._latched.values())

    def reset(self) -> tuple[Fault, ...]:
        """Unlatch the faults whose cause is gone; return those that remain."""
        if self._state is None:
            return self.active_faults
        present = {(f.code, f.target) for f in self._present_faults(self._state, self._now_s)}
        self._latched = {k: f for k, f in self._latched.items() if k in present}
        return self.active_faults

    def safe_reaction(self, state: MachineState) -> JointGoal:
        """Goal that retracts Z at full speed while every other joint holds where it is measured.

        Send it once the servos have stopped (after ``Backend.stop_motion``), so that holding the
        measured position does not mean driving back over the braking distance.
        """
        position = list(state.joints.position)
        position[0] = self.config.limits.d1_max_m
        return JointGoal(tuple(position), tuple(self.config.max_velocity))

    def health(self, state: MachineState, now_s: float) -> dict[Subsystem, SubsystemHealth]:
        """Freshness, measured sample rate and latched faults per subsystem."""
        result = {}
        for subsystem in Subsystem:
            age = max(0.0, now_s - state.sample_stamp_s(subsystem))
            stamps = self._stamps[subsystem]
            rate = (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 and stamps[-1] > stamps[0] else 0.0
            faults = tuple(f for f in self._latched.values() if f.subsystem is subsystem)
            result[subsystem] = SubsystemHealth(age, self.is_stale(state, subsystem, now_s), rate, faults)
        return result

    # ---------------------------------------------------------------- derived state
    def load_cell_trusted(self, state: MachineState | None = None) -> bool:
        """Fresh, neither stuck nor noisy."""
        state = state or self._state
        if state is None or self.is_stale(state, Subsystem.LOAD_CELL, self._now_s):
            return False
        return not any(code in self._latched_codes() for code in
                       (FaultCode.LOAD_CELL_STALE, FaultCode.LOAD_CELL_STUCK, FaultCode.LOAD_CELL_NOISY))

    def nose_pressed(self, state: MachineState) -> bool:
        """Nose on the panel: by the clamp force, or (load cell untrusted) unless Z is retracted."""
        if self.load_cell_trusted(state):
            return state.load_cell.force_n >= self.config.contact_force_n
        return state.joints.position[0] < self.config.limits.d1_max_m - self.config.retracted_clearance_m

    def cups_attached(self, state: MachineState) -> tuple[bool, ...]:
        """Per cup: vacuum above the attach threshold, or (attached at the previous update) not yet
        ``vacuum_hysteresis_pa`` below it; False when the vacuum sensors are stale."""
        if self.is_stale(state, Subsystem.VACUUM, self._now_s):
            return (False,) * len(CUP_NAMES)
        c = self.config
        return tuple(v >= c.attach_threshold_pa - (c.vacuum_hysteresis_pa if held else 0.0)
                     for v, held in zip(state.vacuum.vacuum_pa, self._cups_held))

    def clamp_above_threshold(self, state: MachineState) -> bool:
        """Clamp force at or above the drilling threshold on a trustworthy load cell."""
        return self.load_cell_trusted(state) and state.load_cell.force_n >= self.config.clamp_force_threshold_n

    # ---------------------------------------------------------------- command checks
    def check_move(self, state: MachineState, target: Sequence[float], speed_scale: float = 1.0,
                   stop_at_clamp_force_n: float = 0.0) -> JointGoal:
        """Check a joint move and turn it into a backend goal.

        Parameters
        ----------
        state : MachineState
            Latest snapshot.
        target : sequence of 5 float
            Target q, m and rad.
        speed_scale : float
            Fraction (0, 1] of each joint's maximum speed; 0 means 1.
        stop_at_clamp_force_n : float
            N; > 0 guards the Z part of the move at this force.

        Returns
        -------
        JointGoal
            The goal to send (speeds synchronised, every Z descent guarded).

        Raises
        ------
        CommandRefusedError
            Naming the limit or interlock and the values.
        """
        c = self.config
        target = tuple(float(v) for v in target)
        if len(target) != JOINT_COUNT or not all(math.isfinite(v) for v in target):
            raise InvalidCommandError(f'target: expected {JOINT_COUNT} finite joint values, got {target}')
        if not (math.isfinite(speed_scale) and 0.0 <= speed_scale <= 1.0):
            raise InvalidCommandError(f'speed_scale: expected a fraction in (0, 1] (0 = 1), got {speed_scale}')
        if not (math.isfinite(stop_at_clamp_force_n) and 0.0 <= stop_at_clamp_force_n <= c.max_clamp_force_n):
            raise InvalidCommandError(f'stop_at_clamp_force_n: expected 0..{c.max_clamp_force_n:.0f} N '
                                      f'(max_clamp_force_n), got {stop_at_clamp_force_n}')
        self.check_no_stop(state)
        self._check_limits(target)
        current = state.joints.position
        moves = [abs(t - q) > _POSITION_TOLERANCE for t, q in zip(target, current)]
        lowers_z = target[0] < current[0] - _POSITION_TOLERANCE
        if state.tool.drill_on:
            raise CommandRefusedError('drill is on: no motion while drilling; turn the drill off first')
        if any(moves[1:]) and self.nose_pressed(state):
            raise CommandRefusedError(
                f'nose is pressed onto the panel (clamp force {state.load_cell.force_n:.0f} N, '
                f'd1 {current[0]:.4f} m): no X-Y or tilt motion until Z is retracted')
        clear_d1 = None if self.last_contact_d1_m is None else self.last_contact_d1_m + c.xy_clearance_m
        if any(moves[1:]) and clear_d1 is not None and current[0] < clear_d1 - _POSITION_TOLERANCE:
            raise CommandRefusedError(
                f'Z at d1 {current[0]:.4f} m, less than xy_clearance_m {c.xy_clearance_m * 1e3:g} mm above the last '
                f'contact (d1 {self.last_contact_d1_m:.4f} m): no X-Y or tilt motion until Z is at {clear_d1:.4f} m')
        if lowers_z and self._latched:
            raise CommandRefusedError(f'fault latched ({self._fault_names()}): Z may only retract; '
                                      'call home once the cause is gone')
        if any(self.is_stale(state, s, self._now_s) for s in (Subsystem.SERVOS, Subsystem.Z_ACTUATORS)):
            raise CommandRefusedError('joint states are stale: no motion on an unknown position')
        lost = [name for name, moving, known in zip(('z',) + _SERVO_JOINT_LABELS, moves, state.joints.referenced)
                if moving and not known]
        if lost:
            raise NotReferencedError(f'axes not referenced ({", ".join(lost)}): a servo reboot or power loss reset '
                                      'its turn count; home to reference them')
        scale = speed_scale or 1.0
        speeds = synchronised_velocities(current, target, [scale * v for v in c.max_velocity])
        guard = stop_at_clamp_force_n if stop_at_clamp_force_n > 0.0 else (c.max_clamp_force_n if lowers_z else 0.0)
        if guard <= 0.0:
            return JointGoal(target, speeds)
        # Bounded press: the peak stays within the overshoot fraction and never above the maximum
        # (a guard near the maximum stops that much earlier).
        guard = min(guard, c.max_clamp_force_n / (1.0 + c.press_overshoot_fraction))
        peak = min(guard * (1.0 + c.press_overshoot_fraction), c.max_clamp_force_n)
        return JointGoal(target, speeds, guard, peak, c.contact_stiffness_n_per_m)

    def check_no_stop(self, state: MachineState) -> None:
        """Refuse any motion while a stop input (e-stop, cobot safety) is active or its fault latched."""
        stops = sorted({f.code.value for f in state.faults if f.code in STOP_FAULTS}
                       | {code.value for code in self._latched_codes() & STOP_FAULTS})
        if stops:
            raise CommandRefusedError(f'stop active ({", ".join(stops)}): no motion until the input is released '
                                      'and home clears it')

    def check_drill(self, state: MachineState, on: bool) -> None:
        """Refuse the drill unless attached, clamped on a trustworthy load cell, air supplied and fault-free.

        The thresholds are the ones the drill command carries to the board (:meth:`drill_limits`), with
        no hysteresis, and the air minimum at least the board's: the host never accepts what the board
        refuses.
        """
        if not on:
            return
        if self._latched:
            raise CommandRefusedError(f'drill refused: fault latched ({self._fault_names()})')
        c = self.config
        fresh = not self.is_stale(state, Subsystem.VACUUM, self._now_s)
        low = [n for n, v in zip(CUP_NAMES, state.vacuum.vacuum_pa) if not (fresh and v >= c.attach_threshold_pa)]
        if not state.vacuum.valve_open or low:
            raise CommandRefusedError(
                f'drill refused: vacuum not attached (valve {"open" if state.vacuum.valve_open else "closed"}, '
                f'cups below {c.attach_threshold_pa:.0f} Pa: {", ".join(low) or "none"})')
        if not self.load_cell_trusted(state):
            raise CommandRefusedError('drill refused: load cell stale or untrusted')
        if state.load_cell.force_n < c.clamp_force_threshold_n:
            raise CommandRefusedError(f'drill refused: clamp force {state.load_cell.force_n:.0f} N below the '
                                      f'threshold {c.clamp_force_threshold_n:.0f} N')
        air_min = self.min_air_pressure_pa
        if state.tool.air_pressure_pa < air_min:     # NaN: this backend does not measure it (the board does)
            raise CommandRefusedError(f'drill refused: air pressure {state.tool.air_pressure_pa / 1e3:.0f} kPa '
                                      f'below the minimum {air_min / 1e3:.0f} kPa')

    @property
    def min_air_pressure_pa(self) -> float:
        """The air minimum of the drill: the configured one, never below the board's."""
        return max(self.config.min_air_pressure_pa, firmware.AIR_MIN_PA)

    def drill_limits(self, max_on_s: float | None = None) -> DrillLimits:
        """The bounds a drill-on command carries to the device (the I/O board enforces them itself);
        the on-time limit is ``drill_max_on_s`` or, when given, the shorter ``max_on_s``."""
        c = self.config
        on_s = min(max_on_s, c.drill_max_on_s) if max_on_s else c.drill_max_on_s
        return DrillLimits(on_s, c.clamp_force_threshold_n, c.clamp_force_threshold_n - c.clamp_hysteresis_n,
                           c.attach_threshold_pa)

    def check_vacuum(self, state: MachineState, on: bool) -> None:
        """Refuse releasing the vacuum while the drill runs or the nose is pressed."""
        if on:
            return
        if state.tool.drill_on:
            raise CommandRefusedError('vacuum off refused: the drill is on')
        if self.nose_pressed(state):
            raise CommandRefusedError('vacuum off refused: the nose is pressed onto the panel; retract Z first')

    # ---------------------------------------------------------------- internals
    def _check_limits(self, target: tuple[float, ...]) -> None:
        limits = self.config.limits
        d1, la, lb, tb, ta = target
        x, y = ak.motors_to_xy(la, lb)
        tol = limits.tolerance
        low, high = limits.bounds()
        for name, value, lo, hi, unit in zip(ak.LIMIT_NAMES, (d1, x, y, tb, ta), low, high,
                                             ('m', 'm', 'm', 'rad', 'rad')):
            if not lo - tol <= value <= hi + tol:
                raise LimitRefusedError(f'joint limit: {name} = {value:.5f} {unit} outside '
                                          f'[{lo:.5f}, {hi:.5f}] {unit}')

    def _latched_codes(self) -> set[FaultCode]:
        return {code for code, _ in self._latched}

    def _fault_names(self) -> str:
        return ', '.join(str(f) for f in self._latched.values())

    def is_stale(self, state: MachineState, subsystem: Subsystem, now_s: float) -> bool:
        """Whether a subsystem's latest sample is flagged stale or older than its timeout."""
        timeout = self.load_cell_timeout_s if subsystem is Subsystem.LOAD_CELL else self.config.state_timeout_s
        return state.is_stale(subsystem) or now_s - state.sample_stamp_s(subsystem) > timeout

    def _take_force_sample(self, sample: ForceSample) -> None:
        last = self._last_force
        if last is not None and sample.seq == last.seq:
            return
        self._identical_run = self._identical_run + 1 if last is not None and sample.force_n == last.force_n else 0
        self._force_window.append(sample.force_n)
        self._noise_n = self._noise_estimate_n()
        self._last_force = sample
        self._record_stamp(Subsystem.LOAD_CELL, sample.stamp_s)

    def _noise_estimate_n(self) -> float:
        """Robust RMS noise from second differences (blind to ramps and to a single kink)."""
        if len(self._force_window) < _NOISE_WINDOW:
            return 0.0
        second = np.diff(np.asarray(self._force_window), 2)
        return float(1.4826 * np.median(np.abs(second - np.median(second))) / math.sqrt(6.0))

    def _record_stamps(self, state: MachineState) -> None:
        for subsystem in Subsystem:
            if subsystem is not Subsystem.LOAD_CELL:   # counted per sample in _take_force_sample
                self._record_stamp(subsystem, state.sample_stamp_s(subsystem))

    def _record_stamp(self, subsystem: Subsystem, stamp: float) -> None:
        stamps = self._stamps[subsystem]
        if not stamps or stamp > stamps[-1]:
            stamps.append(stamp)
        while stamps and stamps[0] < stamp - _RATE_WINDOW_S:
            stamps.popleft()

    def _arm_vacuum(self, state: MachineState, now_s: float) -> None:
        """Vacuum loss counts once every cup was attached with the valve open, until the valve closes."""
        if not state.vacuum.valve_open:
            self._vacuum_armed = False
        elif all(self.cups_attached(state)) and not self.is_stale(state, Subsystem.VACUUM, now_s):
            self._vacuum_armed = True

    def _track_contact(self, state: MachineState) -> None:
        """The highest d1 at which the nose touched in the latest contact (a new contact replaces it)."""
        touching = self.load_cell_trusted(state) and state.load_cell.force_n >= self.config.contact_force_n
        d1 = state.joints.position[0]
        if touching:
            self.last_contact_d1_m = d1 if not self._in_contact else max(d1, self.last_contact_d1_m)
        self._in_contact = touching

    def _time_drill(self, state: MachineState) -> None:
        """Start of the current drill-on period: the stamp of the first sample showing it on."""
        if not state.tool.drill_on:
            self._drill_on_since_s = None
        elif self._drill_on_since_s is None:
            self._drill_on_since_s = state.tool.stamp_s

    def _present_faults(self, state: MachineState, now_s: float) -> list[Fault]:
        """Every fault condition true in this state (latched or not)."""
        c = self.config
        faults = list(state.faults)
        codes = {f.code for f in faults}

        def add(code, subsystem, target, message):
            faults.append(Fault(code, subsystem, target, message, now_s))

        stale = [s for s in (Subsystem.SERVOS, Subsystem.Z_ACTUATORS, Subsystem.VACUUM, Subsystem.TOOL)
                 if self.is_stale(state, s, now_s)]
        if stale and FaultCode.COMM_LOSS not in codes:
            add(FaultCode.COMM_LOSS, stale[0], ', '.join(s.value for s in stale),
                f'no fresh data from {", ".join(s.value for s in stale)} within {c.state_timeout_s} s')
        if self.is_stale(state, Subsystem.LOAD_CELL, now_s):
            age = now_s - state.load_cell.stamp_s
            add(FaultCode.LOAD_CELL_STALE, Subsystem.LOAD_CELL, 'load_cell',
                f'no load-cell sample for {age:.3f} s (timeout {self.load_cell_timeout_s:.3f} s)')
        if self._identical_run >= c.stuck_samples - 1:
            add(FaultCode.LOAD_CELL_STUCK, Subsystem.LOAD_CELL, 'load_cell',
                f'{self._identical_run + 1} identical load-cell samples ({state.load_cell.force_n:.1f} N)')
        noise = self._noise_n
        if noise > c.noise_limit_n:
            add(FaultCode.LOAD_CELL_NOISY, Subsystem.LOAD_CELL, 'load_cell',
                f'load-cell noise {noise:.0f} N RMS above {c.noise_limit_n:.0f} N')
        if self._vacuum_armed and not self.is_stale(state, Subsystem.VACUUM, now_s):
            for name, ok, vacuum in zip(CUP_NAMES, self.cups_attached(state), state.vacuum.vacuum_pa):
                if not ok:
                    add(FaultCode.VACUUM_LOST, Subsystem.VACUUM, name,
                        f'{name}: vacuum {vacuum:.0f} Pa below the attach threshold '
                        f'{c.attach_threshold_pa:.0f} Pa - {c.vacuum_hysteresis_pa:.0f} Pa hysteresis while attached')
        spread = state.z_actuators.sync_error_m
        if spread > c.z_sync_tolerance_m:
            positions = np.asarray(state.z_actuators.position_m)
            worst = int(np.argmax(np.abs(positions - np.median(positions))))
            add(FaultCode.Z_OUT_OF_SYNC, Subsystem.Z_ACTUATORS, CUP_NAMES[worst],
                f'Z actuators spread {spread * 1e3:.2f} mm (tolerance {c.z_sync_tolerance_m * 1e3:.2f} mm), '
                f'worst at {CUP_NAMES[worst]}')
        moving = [name for name, v in zip(_SERVO_JOINT_LABELS, state.joints.velocity[1:])
                  if abs(v) > _MOVING_VELOCITY]
        if moving and self.load_cell_trusted(state) and state.load_cell.force_n >= c.contact_force_n:
            add(FaultCode.CONTACT_WHILE_MOVING, Subsystem.LOAD_CELL, 'load_cell',
                f'clamp force {state.load_cell.force_n:.0f} N (contact) while {", ".join(moving)} moving')
        if state.tool.drill_on and self.load_cell_trusted(state) and \
                state.load_cell.force_n < c.clamp_force_threshold_n - c.clamp_hysteresis_n:
            add(FaultCode.CLAMP_LOST, Subsystem.LOAD_CELL, 'load_cell',
                f'clamp force {state.load_cell.force_n:.0f} N fell below '
                f'{c.clamp_force_threshold_n - c.clamp_hysteresis_n:.0f} N while drilling')
        if self._drill_on_since_s is not None and now_s - self._drill_on_since_s > c.drill_max_on_s:
            add(FaultCode.DRILL_TIMEOUT, Subsystem.TOOL, 'drill',
                f'drill on for {now_s - self._drill_on_since_s:.1f} s > drill_max_on_s {c.drill_max_on_s:g} s')
        return faults

