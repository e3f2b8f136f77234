"""Supervisor of the damper: ramps the coil off, and says why, when the loop is not doing its job.

It runs once per control sample and returns the gain (0..1) the force command is multiplied by.
Trips, each with a reason string for telemetry and ``/diagnostics``:

- ``vibration_growing``: the nose acceleration RMS over consecutive windows of
  ``growth_window_s`` grew by more than ``growth_ratio`` ``growth_windows`` times in a row (above
  ``growth_floor_m_s2``), the signature of a loop going unstable; or exceeded
  ``accel_rms_limit_m_s2``;
- ``stroke_at_stops``: the moving mass hit its end stops more than ``stop_hits_per_s`` times in the
  last second;
- ``sensor_stale``: no fresh accelerometer sample, or the same value repeated, for
  ``stale_samples`` samples (a stuck or disconnected sensor);
- ``loop_overruns``: more than ``overruns_per_s`` periods missed their deadline in the last second:
  the loop no longer keeps its rate. A missed deadline delays one output by one period, and the
  feedback keeps its stability with up to 9 periods of delay at 5 kHz (``check_stability``), so
  the limit is 500 a second (10 % of the periods at 5 kHz), not the first burst: at 50 a second
  the supervisor switched the damper off within a minute on the VM this was developed on, where a
  loop doing no work misses 0.1-0.8 % of its deadlines in bursts; stalls are the watchdog's
  (``live.stall_periods``).

A trip ramps the gain down over ``ramp_s`` (no force step into the structure) and latches: only
:meth:`Supervisor.reset` (the enable service or the drill turning off and on) clears it. Engaging
ramps the gain up over the same time.
"""
from dataclasses import dataclass, fields
import enum
import math

__all__ = ['SupervisorSettings', 'Supervisor', 'SupervisorState', 'TRIP_REASONS']

#: Each trip's reason text from (count, value, settings); the compiled supervisor latches the same.
TRIP_REASONS = {
    'stroke_at_stops': lambda count, value, s: f'stroke_at_stops: {count} end-stop hits within 1 s',
    'loop_overruns': lambda count, value, s: f'loop_overruns: {count} missed deadlines within 1 s',
    'sensor_stale': lambda count, value, s: f'sensor_stale: no new accelerometer value for {count} samples',
    'accel_rms_limit': lambda count, value, s: (f'vibration_growing: nose RMS {value:.1f} m/s^2 above '
                                                f'{s.accel_rms_limit_m_s2} m/s^2'),
    'vibration_growing': lambda count, value, s: (f'vibration_growing: nose RMS grew {count} windows in a row '
                                                  f'to {value:.2f} m/s^2'),
}


class SupervisorState(enum.Enum):
    """Where the supervisor's output gain is."""

    OFF = 'off'
    RAMPING_IN = 'ramping_in'
    ENGAGED = 'engaged'
    RAMPING_OFF = 'ramping_off'
    TRIPPED = 'tripped'


@dataclass(frozen=True)
class SupervisorSettings:
    """Thresholds of the supervisor (see the module docstring); times in s, accelerations in m/s^2."""

    ramp_s: float = 0.05
    growth_window_s: float = 0.05
    growth_ratio: float = 1.5
    growth_windows: int = 4
    growth_floor_m_s2: float = 1.0
    accel_rms_limit_m_s2: float = 60.0
    stop_hits_per_s: int = 20
    stale_samples: int = 10
    overruns_per_s: int = 500

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise ValueError(f'supervisor.{f.name}: finite number > 0 expected, got {value!r}')
        if self.growth_ratio <= 1.0:
            raise ValueError(f'supervisor.growth_ratio: > 1 expected, got {self.growth_ratio!r}')


class Supervisor:
    """Per-sample supervisor; see the module docstring.

    Parameters
    ----------
    settings : SupervisorSettings
    dt_s : float
        Control period, s.
    engaged : bool
        Start engaged (gain 1), as in the comparison runs; otherwise start OFF.
    """

    def __init__(self, settings, dt_s, engaged=True):
        self.settings = settings
        self.dt_s = float(dt_s)
        self._start_engaged = engaged
        self._ramp_step = self.dt_s / settings.ramp_s
        self._window = max(1, int(round(settings.growth_window_s / self.dt_s)))
        self._second = max(1, int(round(1.0 / self.dt_s)))
        self.reset()

    def reset(self):
        """Clear any trip and the statistics; engaged or off as constructed."""
        self.state = SupervisorState.ENGAGED if self._start_engaged else SupervisorState.OFF
        self.gain = 1.0 if self._start_engaged else 0.0
        self.reason = ''
        self._sum_sq = 0.0
        self._n = 0
        self._prev_rms = None
        self._growth = 0
        self._last_accel = None
        self._same = 0
        self._stop_hits = [0, 0]
        self._overruns = [0, 0]
        self._was_at_stop = False
        self._tick = 0

    def engage(self):
        """Ramp in (no effect while tripped)."""
        if self.state in (SupervisorState.OFF, SupervisorState.RAMPING_OFF) and not self.reason:
            self.state = SupervisorState.RAMPING_IN

    def disengage(self):
        """Ramp off without a fault."""
        if self.state in (SupervisorState.ENGAGED, SupervisorState.RAMPING_IN):
            self.state = SupervisorState.RAMPING_OFF

    def trip(self, reason):
        """Ramp off and latch ``reason`` (the first reason is kept)."""
        if not self.reason:
            self.reason = reason
        if self.state is not SupervisorState.TRIPPED:
            self.state = SupervisorState.RAMPING_OFF

    @property
    def tripped(self):
        """Whether a fault has been latched."""
        return bool(self.reason)

    def update(self, accel_m_s2, stroke_m, at_stop, fresh, overrun):
        """Account for one sample and return the command gain (0..1).

        Parameters
        ----------
        accel_m_s2 : float
            Measured nose acceleration.
        stroke_m : float
            Measured stroke (unused by the checks; kept for the call's symmetry with the controller).
        at_stop : bool
            Moving mass on an end stop in this sample.
        fresh : bool
            A new accelerometer sample arrived for this period.
        overrun : bool
            The previous period missed its deadline.
        """
        s = self.settings
        active = self.state in (SupervisorState.ENGAGED, SupervisorState.RAMPING_IN)
        if active:
            self._check_sensor(accel_m_s2, fresh)
            self._check_growth(accel_m_s2)
            if at_stop and not self._was_at_stop:
                self._stop_hits[1] += 1
                if sum(self._stop_hits) > s.stop_hits_per_s:
                    self.trip(TRIP_REASONS['stroke_at_stops'](sum(self._stop_hits), 0.0, s))
            if overrun:
                self._overruns[1] += 1
                if sum(self._overruns) > s.overruns_per_s:
                    self.trip(TRIP_REASONS['loop_overruns'](sum(self._overruns), 0.0, s))
        self._was_at_stop = at_stop
        self._tick += 1
        if self._tick >= self._second:  # two half-open one-second buckets: a sliding count over 1-2 s
            self._tick = 0
            self._stop_hits = [self._stop_hits[1], 0]
            self._overruns = [self._overruns[1], 0]
        self._ramp()
        return self.gain

    def _check_sensor(self, accel, fresh):
        if not fresh or accel == self._last_accel:
            self._same += 1
            if self._same >= self.settings.stale_samples:
                self.trip(TRIP_REASONS['sensor_stale'](self._same, 0.0, self.settings))
        else:
            self._same = 0
        self._last_accel = accel

    def _check_growth(self, accel):
        s = self.settings
        self._sum_sq += accel * accel
        self._n += 1
        if self._n < self._window:
            return
        rms = math.sqrt(self._sum_sq / self._n)
        self._sum_sq, self._n = 0.0, 0
        if rms > s.accel_rms_limit_m_s2:
            self.trip(TRIP_REASONS['accel_rms_limit'](0, rms, s))
        if self._prev_rms is not None and rms > s.growth_floor_m_s2 and rms > s.growth_ratio * self._prev_rms:
            self._growth += 1
            if self._growth >= s.growth_windows:
                self.trip(TRIP_REASONS['vibration_growing'](self._growth, rms, s))
        else:
            self._growth = 0
        self._prev_rms = rms

    def _ramp(self):
        if self.state is SupervisorState.RAMPING_IN:
            self.gain = min(1.0, self.gain + self._ramp_step)
            if self.gain >= 1.0:
                self.state = SupervisorState.ENGAGED
        elif self.state is SupervisorState.RAMPING_OFF:
            self.gain = max(0.0, self.gain - self._ramp_step)
            if self.gain <= 0.0:
                self.state = SupervisorState.TRIPPED if self.reason else SupervisorState.OFF
