"""The backend contract: the one interface the `sim` and `serial` backends of the bridge implement.

The bridge (`control.py`, `motion.py`, `commands.py`) and the interlocks (`interlocks.py`) only ever talk to a
:class:`Backend`. A backend owns the machine's I/O (or the simulated machine) and its own worker
thread(s); every method here is non-blocking and thread-safe.

Conventions (shared with the whole stack)
------------------------------------------
- SI units everywhere: m, rad, m/s, rad/s, N, Pa, s. Units are in the field names.
- Joint vector q = (d1, LA, LB, theta4, theta5), in the order of
  ``acme_common.joints.JOINT_NAMES``: Z stroke, CoreXY motor A and B belt travel, tilt B (pitch),
  tilt A (roll). d1 larger = nose farther from the panel; d1 = 0.076 m is fully retracted (home).
  Pressing onto the panel = d1 decreasing below the contact height.
- Times are seconds on the backend's own time base, returned by :meth:`Backend.now_s`:
  simulated time for the sim backend (``simulated_clock`` is True, the bridge publishes it on
  ``/clock``), the monotonic clock (``time.monotonic()``) for the serial backend, so that every
  interlock, dead-man, staleness check and duration is immune to a stepped system clock (a
  Raspberry Pi has no RTC; NTP steps it). :meth:`Backend.stamp_s` turns a backend time into the
  time of a ROS stamp (wall time only there).
- Every sample carries the time it was *measured* (``stamp_s``) and a ``stale`` flag the backend
  raises when it knows the value is old (port lost, device silent). The bridge additionally
  judges staleness itself from ``stamp_s`` against its timeouts; a backend never refreshes a
  stamp without a new measurement.
- Cups are named ``cup_1`` .. ``cup_4`` (:data:`CUP_NAMES`); the four Z actuators sit at the cups,
  same order.

Division of work
----------------
The backend reports raw measurements and the faults only the hardware can see (a servo's hardware
error status, a lost port). Faults that follow from the data (vacuum below the attach threshold,
a stale / stuck / noisy load cell, Z actuators out of sync) are judged by ``interlocks.py`` the same
way for both backends. The backend refuses only what the hardware cannot do (``ValueError``); the
safety interlocks are the bridge's job, not the backend's.

Motion is target-based: :meth:`Backend.command_joints` sets the five-joint goal with per-joint
speed limits; the backend moves there with its acceleration limits and holds. A guarded Z move
(``JointGoal.stop_at_clamp_force_n > 0``) is stopped by the backend itself at the first load-cell
sample at or above that force (on the real machine the I/O board closes that loop locally), and
reported in ``ZActuatorSample.guard_stopped``.

Silence is a fault the devices handle themselves: when commands stop arriving (communication
loss, a crashed bridge) the servos stop through the Dynamixel bus watchdog and the I/O board turns
the drill off and retracts Z after its own watchdog timeout. The sim models the same.
"""
from __future__ import annotations

import abc
import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = [
    'CUP_NAMES', 'CUP_COUNT', 'JOINT_COUNT', 'Z_ACTUATOR_COUNT',
    'Subsystem', 'FaultCode', 'FaultKind',
    'JointSample', 'ZActuatorSample', 'ForceSample', 'VacuumSample', 'ToolSample', 'Fault',
    'MachineState', 'JointGoal', 'DrillLimits', 'MotionLimits', 'FaultInjection',
    'Backend', 'BackendError', 'BackendNotOpenError', 'UnsupportedOperationError',
]

JOINT_COUNT = 5
CUP_NAMES = ('cup_1', 'cup_2', 'cup_3', 'cup_4')
CUP_COUNT = len(CUP_NAMES)
Z_ACTUATOR_COUNT = 4


class Subsystem(enum.Enum):
    """Parts of the machine whose freshness and health are reported (and diagnosed) separately."""

    SERVOS = 'servos'              # Dynamixel bus: CoreXY motors A, B and the two tilts
    Z_ACTUATORS = 'z_actuators'    # the four synchronised linear actuators (I/O board relays)
    LOAD_CELL = 'load_cell'        # HX711 through-hole load cell (clamp / thrust force)
    VACUUM = 'vacuum'              # vacuum sensors of the four cups and the Venturi valve
    TOOL = 'tool'                  # drill solenoid, feed-stroke sensor


class FaultCode(enum.Enum):
    """What went wrong; the value is the name used in diagnostics, logs and ToolState.fault."""

    VACUUM_LOST = 'vacuum_lost'              # a cup fell below the attach threshold while attached
    LOAD_CELL_STALE = 'load_cell_stale'      # no new load-cell sample within the timeout
    LOAD_CELL_STUCK = 'load_cell_stuck'      # the load cell repeats the same value
    LOAD_CELL_NOISY = 'load_cell_noisy'      # sample-to-sample scatter above the limit
    SERVO_FAULT = 'servo_fault'              # servo hardware error (overload, overheating, ...)
    SERVO_TEMPERATURE = 'servo_temperature'  # a servo hotter than its configured maximum (before it shuts down)
    SERVO_VOLTAGE = 'servo_voltage'          # a servo's supply outside its configured range (weak, slow)
    Z_OUT_OF_SYNC = 'z_out_of_sync'          # the four Z actuators disagree beyond tolerance
    CLAMP_LOST = 'clamp_lost'                # clamp force fell below the threshold while drilling
    DRILL_TIMEOUT = 'drill_timeout'          # the drill stayed on longer than drill_max_on_s
    DRILL_REQUESTER_LOST = 'drill_requester_lost'   # a drill goal's client fell silent (crash, link lost)
    CONTACT_WHILE_MOVING = 'contact_while_moving'   # the nose met something during X-Y or tilt motion
    EMERGENCY_STOP = 'emergency_stop'        # the emergency-stop input (board: drill off, Z stopped, latched)
    COBOT_STOP = 'cobot_stop'                # the cobot safety input (UR safety output through the relay)
    AIR_PRESSURE = 'air_pressure'            # supply air below the minimum the drill and Venturi need
    COMM_LOSS = 'comm_loss'                  # a bus / port / device stopped answering
    BACKEND_ERROR = 'backend_error'          # anything else the backend could not do


class FaultKind(enum.Enum):
    """Faults that can be injected (sim backend); values match ``InjectFault.srv`` ``fault``."""

    VACUUM_LEAK = 'vacuum_leak'          # target cup, magnitude: leak rate, Pa/s
    SEAL_LOSS = 'seal_loss'              # target cup: the seal is lost at once (vacuum -> 0)
    LOAD_CELL_STUCK = 'load_cell_stuck'  # the load cell repeats its last value
    LOAD_CELL_NOISY = 'load_cell_noisy'  # magnitude: added noise, N RMS
    SERVO_OVERLOAD = 'servo_overload'    # target joint name: overload error, torque off
    Z_OUT_OF_SYNC = 'z_out_of_sync'      # target cup's actuator lags; magnitude: offset, m
    COMM_LOSS = 'comm_loss'              # every device stops answering
    AIR_LOW = 'air_low'                  # magnitude: the supply air pressure, Pa gauge
    ESTOP = 'estop'                      # the emergency-stop input pressed (clear releases it)
    COBOT_STOP = 'cobot_stop'            # the cobot-safety input active (clear releases it)
    LOAD_CELL_SILENT = 'load_cell_silent'   # the HX711 stops converting (no new samples reach the board)
    BOARD_REBOOT = 'board_reboot'        # the I/O board resets (power-on state, link re-handshake)
    VACUUM_MARGINAL = 'vacuum_marginal'  # target cup held at magnitude Pa of vacuum
    CLEAR = 'clear'                      # remove every injected fault


@dataclass(frozen=True)
class JointSample:
    """The five joints as measured, in the order of ``JOINT_NAMES``.

    Attributes
    ----------
    position : tuple of 5 float
        m (d1, LA, LB) and rad (theta4, theta5). d1 is the mean of the four Z actuators.
    velocity : tuple of 5 float
        m/s and rad/s.
    effort : tuple of 5 float
        N (Z: actuator force) and N m or N of belt pull (servos); ``nan`` where not measured.
    stamp_s : float
        Time of the measurement, backend time base, s.
    stale : bool
        True when the backend knows these values are old.
    referenced : tuple of 5 bool
        Per joint, whether its position is known in the machine's frame. A servo in extended
        position mode counts turns only while powered: after a reboot or a power loss its position
        is off by whole turns until the axes are homed. Z (absolute actuators) is always referenced.
    """

    position: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]
    stamp_s: float
    stale: bool = False
    referenced: tuple[bool, ...] = (True,) * JOINT_COUNT


@dataclass(frozen=True)
class ZActuatorSample:
    """The four Z actuators individually (their spread reveals a loss of synchronisation).

    Attributes
    ----------
    position_m : tuple of 4 float
        Stroke of each actuator, m, same convention as d1, order of :data:`CUP_NAMES`.
    guard_stopped : bool
        True when the last guarded Z move was stopped by the clamp force (not by reaching d1).
    stamp_s : float
        Time of the measurement, s.
    stale : bool
        True when the backend knows these values are old.
    """

    position_m: tuple[float, ...]
    guard_stopped: bool
    stamp_s: float
    stale: bool = False

    @property
    def sync_error_m(self) -> float:
        """Largest spread between the four actuators, m."""
        return max(self.position_m) - min(self.position_m)


@dataclass(frozen=True)
class ForceSample:
    """One HX711 load-cell sample.

    Attributes
    ----------
    force_n : float
        Clamp / thrust force, N, compressive (nose pressed onto the panel) positive.
    seq : int
        Sample counter, +1 per conversion of the HX711; a repeated ``seq`` is the same sample.
    sample_rate_hz : float
        Configured HX711 rate, 10 or 80 Hz.
    stamp_s : float
        Time of the conversion, s.
    stale : bool
        True when the backend knows the load cell is not being read.
    """

    force_n: float
    seq: int
    sample_rate_hz: float
    stamp_s: float
    stale: bool = False


@dataclass(frozen=True)
class VacuumSample:
    """Vacuum of the four cups and the state of the Venturi valve.

    Attributes
    ----------
    vacuum_pa : tuple of 4 float
        Gauge vacuum below ambient per cup, Pa, positive = suction, order of :data:`CUP_NAMES`.
    valve_open : bool
        Vacuum generator solenoid as commanded / read back.
    stamp_s : float
        Time of the measurement, s.
    stale : bool
        True when the backend knows these values are old.
    """

    vacuum_pa: tuple[float, ...]
    valve_open: bool
    stamp_s: float
    stale: bool = False
    cup_names: tuple[str, ...] = CUP_NAMES


@dataclass(frozen=True)
class ToolSample:
    """The pneumatic auto-feed drill.

    Attributes
    ----------
    drill_on : bool
        Drill solenoid as commanded / read back.
    feed_m : float
        Feed-stroke position, m, 0 = retracted, up to 0.032 m.
    feed_at_end : bool
        Feed-stroke end sensor reached.
    stamp_s : float
        Time of the measurement, s.
    stale : bool
        True when the backend knows these values are old.
    normality_error_rad : float
        Angle between the tool axis and the panel's normal under the nose, rad; NaN where the
        backend cannot know it (the real machine has no sensor for it; the sim knows its panel).
    valve_open : bool
        The drill valve as the I/O board reports it (measured, not commanded): the drill runs only
        while this is True, and a hole's on-time is counted from it.
    inhibit : int
        Why the board keeps (or put) the valve closed: ``ToolState.INHIBIT_*``, the board's own codes
        (``io_board_firmware.INHIBIT_*``); 0 = none.
    air_pressure_pa : float
        Supply air, Pa gauge, as the board measures it; NaN where not measured.
    """

    drill_on: bool
    feed_m: float
    feed_at_end: bool
    stamp_s: float
    stale: bool = False
    normality_error_rad: float = math.nan
    valve_open: bool = False
    inhibit: int = 1
    air_pressure_pa: float = math.nan


@dataclass(frozen=True)
class Fault:
    """A fault the backend itself observed (hardware error bits, a lost device).

    Attributes
    ----------
    code : FaultCode
        What went wrong.
    subsystem : Subsystem
        Where.
    target : str
        Which part (a joint name, a cup name, a port) or ``''``.
    message : str
        Human-readable detail, e.g. ``'acme_corexy_a: overload error (hardware error status 0x20)'``.
    since_s : float
        Time the fault was first seen, s.
    """

    code: FaultCode
    subsystem: Subsystem
    target: str
    message: str
    since_s: float

    def __str__(self) -> str:
        return f'{self.code.value}: {self.target}' if self.target else self.code.value


@dataclass(frozen=True)
class MachineState:
    """A consistent snapshot of everything the backend measures.

    Attributes
    ----------
    stamp_s : float
        Backend time when the snapshot was taken, s (>= every sample's stamp).
    joints, z_actuators, load_cell, vacuum, tool
        Latest sample of each subsystem.
    faults : tuple of Fault
        Faults active now, as seen by the backend (empty when healthy).
    """

    stamp_s: float
    joints: JointSample
    z_actuators: ZActuatorSample
    load_cell: ForceSample
    vacuum: VacuumSample
    tool: ToolSample
    faults: tuple[Fault, ...] = ()

    def sample_stamp_s(self, subsystem: Subsystem) -> float:
        """Measurement time of a subsystem's latest sample, s."""
        return self._sample(subsystem).stamp_s

    def is_stale(self, subsystem: Subsystem) -> bool:
        """Whether the backend flagged the subsystem's latest sample as stale."""
        return self._sample(subsystem).stale

    def _sample(self, subsystem: Subsystem):
        return getattr(self, _SAMPLE_FIELDS[subsystem])


_SAMPLE_FIELDS = {Subsystem.SERVOS: 'joints', Subsystem.Z_ACTUATORS: 'z_actuators',
                  Subsystem.LOAD_CELL: 'load_cell', Subsystem.VACUUM: 'vacuum', Subsystem.TOOL: 'tool'}


@dataclass(frozen=True)
class JointGoal:
    """A five-joint motion goal.

    The bridge always gives all five targets (joints meant to hold get their measured position)
    and has already applied the joint and speed limits and the interlocks.

    Attributes
    ----------
    position : tuple of 5 float
        Target q, m and rad.
    max_velocity : tuple of 5 float
        Speed limit per joint for this move, m/s and rad/s, > 0. The backend moves no joint
        faster than ``min(max_velocity[i], its own hardware maximum)``. Where the hardware has
        one fixed speed (relay-driven Z actuators) it runs at that speed if it is within the
        limit and otherwise at the slowest it can (pulsing), reporting the actual velocity.
    stop_at_clamp_force_n : float
        N; > 0 makes the Z part of the move guarded: Z stops (and holds) at the first load-cell
        sample >= this force. 0 = not guarded.
    press_peak_force_n : float
        N; > 0 bounds a guarded descent: at every load-cell sample the Z speed towards the panel
        is limited so that the force at the next sample, plus the braking after it, stays at or
        below this (``io_board_firmware.press_speed_limit``; the board does it on the machine).
        0 = not bounded (full speed until the guard stops Z).
    contact_stiffness_n_per_m : float
        N/m; the panel contact stiffness that bound assumes (> 0 when ``press_peak_force_n`` is).
    """

    position: tuple[float, ...]
    max_velocity: tuple[float, ...]
    stop_at_clamp_force_n: float = 0.0
    press_peak_force_n: float = 0.0
    contact_stiffness_n_per_m: float = 0.0

    def __post_init__(self):
        for name in ('position', 'max_velocity'):
            values = getattr(self, name)
            if len(values) != JOINT_COUNT:
                raise ValueError(f'JointGoal.{name}: expected {JOINT_COUNT} values, got {len(values)}')
            if not all(math.isfinite(v) for v in values):
                raise ValueError(f'JointGoal.{name}: expected finite values, got {tuple(values)}')
        if any(v <= 0.0 for v in self.max_velocity):
            raise ValueError(f'JointGoal.max_velocity: expected > 0, got {tuple(self.max_velocity)}')
        if not (math.isfinite(self.stop_at_clamp_force_n) and self.stop_at_clamp_force_n >= 0.0):
            raise ValueError('JointGoal.stop_at_clamp_force_n: expected a finite force >= 0 N, '
                             f'got {self.stop_at_clamp_force_n}')
        if self.press_peak_force_n and not (math.isfinite(self.press_peak_force_n) and math.isfinite(
                self.contact_stiffness_n_per_m) and self.contact_stiffness_n_per_m > 0.0
                and self.press_peak_force_n >= self.stop_at_clamp_force_n > 0.0):
            raise ValueError('JointGoal.press_peak_force_n: expected >= stop_at_clamp_force_n > 0 with a '
                             f'contact_stiffness_n_per_m > 0, got {self.press_peak_force_n} N, '
                             f'{self.stop_at_clamp_force_n} N, {self.contact_stiffness_n_per_m} N/m')


@dataclass(frozen=True)
class DrillLimits:
    """What a drill-on command may do, carried with it: the I/O board enforces these itself.

    Attributes
    ----------
    max_on_s : float
        Longest the drill may stay on, s (> 0): after it the board turns it off (``drill_timeout``).
    min_clamp_force_n : float
        Clamp force needed to turn the drill on, N.
    hold_clamp_force_n : float
        Clamp force below which a running drill is turned off (``clamp_lost``), N.
    min_vacuum_pa : float
        Vacuum every cup needs for the drill to turn on, Pa.
    """

    max_on_s: float
    min_clamp_force_n: float
    hold_clamp_force_n: float
    min_vacuum_pa: float

    def __post_init__(self):
        if not (math.isfinite(self.max_on_s) and self.max_on_s > 0.0):
            raise ValueError(f'DrillLimits.max_on_s: expected a time > 0 s, got {self.max_on_s}')


@dataclass(frozen=True)
class MotionLimits:
    """What the drives can do per joint, in the order of ``JOINT_NAMES``.

    Attributes
    ----------
    max_velocity : tuple of 5 float
        m/s (d1, CoreXY belt travels LA, LB) and rad/s (tilts), > 0.
    max_acceleration : tuple of 5 float
        m/s^2 and rad/s^2, > 0.
    """

    max_velocity: tuple[float, ...]
    max_acceleration: tuple[float, ...]

    def __post_init__(self):
        for name in ('max_velocity', 'max_acceleration'):
            values = tuple(float(v) for v in getattr(self, name))
            object.__setattr__(self, name, values)
            if len(values) != JOINT_COUNT or not all(math.isfinite(v) and v > 0.0 for v in values):
                raise ValueError(f'MotionLimits.{name}: expected {JOINT_COUNT} finite values > 0, got {values}')

    def capped(self, max_velocity) -> 'MotionLimits':
        """These limits with each speed at most ``max_velocity`` (a configured cap)."""
        return MotionLimits(tuple(min(a, b) for a, b in zip(self.max_velocity, max_velocity)), self.max_acceleration)


@dataclass(frozen=True)
class FaultInjection:
    """A fault to inject into a simulated machine.

    Attributes
    ----------
    kind : FaultKind
        Which fault.
    target : str
        A cup name (vacuum faults, Z sync), a joint name (servo faults) or ``''``.
    magnitude : float
        Size in the fault's SI unit (leak Pa/s, noise N RMS, sync offset m); 0 = the default.
    start_s : float
        Backend time at which the fault starts, s.
    """

    kind: FaultKind
    target: str = ''
    magnitude: float = 0.0
    start_s: float = 0.0


class BackendError(RuntimeError):
    """The backend cannot do what was asked (device error, not open, ...)."""


class BackendNotOpenError(BackendError):
    """A command or read was made before :meth:`Backend.open` or after :meth:`Backend.close`."""


class UnsupportedOperationError(BackendError, NotImplementedError):
    """The backend does not support this operation (e.g. fault injection on real hardware)."""


class Backend(abc.ABC):
    """Interface of a bridge backend.

    Life cycle: construct (validates the configuration, touches no device) -> :meth:`open`
    (devices opened, worker threads started, machine state readable, nothing moves) -> commands
    -> :meth:`close` (drill off, motion stopped, devices released; idempotent). A closed backend
    may be opened again. All methods are thread-safe and return promptly (no blocking I/O in the
    caller's thread beyond a bounded open/close).
    """

    #: True when :meth:`now_s` is a simulated clock that the bridge must publish on ``/clock``.
    simulated_clock: bool = False

    @classmethod
    @abc.abstractmethod
    def from_params(cls, params: Mapping[str, Any]) -> 'Backend':
        """Build the backend from the bridge's parameters of its prefix (``sim.`` / ``serial.``).

        Parameters
        ----------
        params : mapping of str to value
            Parameter names without the prefix (e.g. ``{'real_time_factor': 5.0}`` from
            ``sim.real_time_factor``) to plain Python values. Missing names take defaults.

        Raises
        ------
        ValueError
            An unknown name or an out-of-range value, naming the parameter and what was expected.
        """

    @abc.abstractmethod
    def open(self) -> None:
        """Open the devices and start reading; raises BackendError when the machine is unreachable."""

    @abc.abstractmethod
    def close(self) -> None:
        """Drill off, stop motion, release the devices; safe to call twice or after a failed open."""

    @property
    @abc.abstractmethod
    def is_open(self) -> bool:
        """Whether :meth:`open` succeeded and :meth:`close` has not been called since."""

    @abc.abstractmethod
    def now_s(self) -> float:
        """Current time on the backend's time base, s (simulated or monotonic)."""

    def stamp_s(self, t: float) -> float:
        """Backend time ``t`` as the time of a ROS stamp, s (the default: the same, as for a simulated clock)."""
        return t

    @abc.abstractmethod
    def read_state(self) -> MachineState:
        """Latest consistent snapshot of the machine; raises BackendNotOpenError when closed."""

    @abc.abstractmethod
    def drain_force_samples(self) -> list[ForceSample]:
        """Every load-cell sample measured since the previous call, oldest first.

        The bridge publishes one ``clamp_force`` message per sample, so it must not miss any when
        its own loop is slower than the HX711 (sim speed-up). Bounded: a backend keeps at most
        the last second's worth of samples.
        """

    @abc.abstractmethod
    def motion_limits(self) -> MotionLimits:
        """The drives' speed and acceleration limits (after :meth:`open`: a backend may read them from
        the devices); the bridge enforces the lower of these and its configured speeds."""

    @abc.abstractmethod
    def command_joints(self, goal: JointGoal) -> None:
        """Move towards ``goal`` (replacing any previous goal) and hold there.

        Raises
        ------
        ValueError
            A target the hardware cannot reach (outside its travel).
        BackendError
            The devices cannot be commanded now (not open, port lost).

        A servo whose torque is off after a hardware fault does not follow its target until
        :meth:`clear_faults`; the other joints (in particular Z) still do, so the bridge can
        always retract Z with the same call.
        """

    @abc.abstractmethod
    def stop_motion(self) -> None:
        """Decelerate every joint at its acceleration limit and hold where it stops; ends a referencing run."""

    @abc.abstractmethod
    def set_vacuum(self, on: bool) -> None:
        """Open (True) or close (False) the vacuum generator solenoid valve."""

    @abc.abstractmethod
    def set_drill(self, on: bool, limits: DrillLimits | None = None) -> None:
        """Drill solenoid on (True: spindle and auto-feed run, within ``limits``) or off (feed retracts).

        Raises
        ------
        ValueError
            On without limits.
        """

    def feed_watchdog(self) -> None:
        """Called by the bridge's control loop at every tick, and by nothing else.

        The device watchdog is fed only while these calls keep coming: a dead or hung control
        loop (whatever the backend's own threads still do) leaves the drill off and Z retracted
        after the watchdog timeout. The default does nothing.
        """

    def diagnostics(self) -> dict[str, dict[str, str]]:
        """Per-device details for ``/diagnostics``: device name -> {key: value} (strings).

        E.g. ``{'io_board': {'connected': 'true', 'total_errors': '3'}}``. The default has none.
        """
        return {}

    def clear_faults(self) -> None:
        """Reset recoverable hardware faults (e.g. reboot a servo after an overload, re-enable torque).

        The default does nothing; backends with resettable faults override it.
        """

    def reference_axes(self) -> None:
        """Start referencing the servo axes whose position is lost (``JointSample.referenced``);
        the joints move (Z must be retracted first). The default does nothing: a backend whose axes
        never lose their reference."""

    @property
    def referencing(self) -> bool:
        """Whether a referencing run is going on."""
        return False

    def inject_fault(self, injection: FaultInjection) -> None:
        """Inject a fault into a simulated machine.

        Raises
        ------
        UnsupportedOperationError
            Always, unless the backend simulates the machine.
        ValueError
            An unknown target or an out-of-range magnitude.
        """
        raise UnsupportedOperationError(f'{type(self).__name__} does not support fault injection '
                                        f'(asked for {injection.kind.value}); use the sim backend')

    def __enter__(self) -> 'Backend':
        self.open()
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()
