"""The control loop the ``avc`` node runs in its own thread (pure core, no ROS).

:class:`ControlLoop` does one control period per :meth:`ControlLoop.step`: read the sensors,
compute the controller's command, scale it by the supervisor's gain, apply it. It runs in two modes:

- ``sim``: in lockstep with the structural model (:class:`~acme_avc.closed_loop.DamperPlant` under
  a looping load case), as fast as the CPU allows or paced at ``sim_real_time_factor``;
- ``live``: a real-time loop at the configured rate against an accelerometer source (anything with
  ``read() -> (accel_m_s2, stroke_m)`` and ``apply(force_n)``; here the simulated damper stands in
  for the hardware driver). Each period waits for its deadline (sleeping, then spinning for the
  last ``spin_s``), and the loop measures its achieved rate, the jitter of its period and the
  periods that overran their deadline. The ``avc`` node runs it in a process of its own
  (:mod:`acme_avc.live_loop`), out of reach of the executor's interpreter lock.

:meth:`ControlLoop.snapshot` returns the figures of the telemetry window since the previous
snapshot (thread-safe), which the node publishes: with the spindle frequency the feedforward runs
at (:func:`spindle_state`). :meth:`ControlLoop.set_gravity` passes gravity along the damper axis
(from the tilts in ``joint_states``) to the controller's feedforward of the moving mass's weight and
to a simulated source.
"""
from collections import deque
from dataclasses import dataclass
import math
import threading
import time

import numpy as np

from . import compiled
from .cases import thesis_cases
from .closed_loop import DamperPlant
from .structure import loads
from .supervisor import Supervisor, SupervisorState

__all__ = ['ControlLoop', 'LoopSnapshot', 'LoopTiming', 'sim_load', 'build_sim_loop', 'spindle_state']

_IDLE = (SupervisorState.OFF, SupervisorState.TRIPPED)

_SPIN_S = 1.0e-4

_clock = time.perf_counter_ns


@dataclass(frozen=True)
class LoopSnapshot:
    """Telemetry window figures (SI units; NaN where not known)."""

    engaged: bool
    controller: str
    accel_rms_m_s2: float
    accel_rms_uncontrolled_m_s2: float
    force_n: float
    force_rms_n: float
    stroke_m: float
    force_saturated: bool
    stroke_at_stop: bool
    loop_rate_hz: float
    loop_jitter_p99_s: float
    overruns: int
    supervisor: str
    steps: int
    spindle_frequency_hz: float = math.nan
    spindle_locked: bool = False
    gravity_axis_m_s2: float = 0.0


@dataclass(frozen=True)
class LoopTiming:
    """Timing of a live run: achieved rate, |period - nominal| percentiles, overruns."""

    rate_hz: float
    jitter_p50_s: float
    jitter_p99_s: float
    jitter_max_s: float
    overruns: int
    periods: int


def spindle_state(controller):
    """(frequency Hz, locked) the controller's feedforward runs at; (NaN, False) without one."""
    frequency = getattr(controller, 'spindle_frequency_hz', math.nan)
    return frequency, math.isfinite(frequency)


def sim_load(case_name, t_s, spindle_hz, seed=0):
    """Load record for the node's sim mode, made to repeat without a jump.

    'drilling': the synthetic profile (26 s: it ends idle, as it starts); 'sine': the 45 N sine
    without lead-in (``t_s`` should span whole periods); 'step': 45 N on at 0.5 s, off at the wrap;
    'none': zeros.
    """
    if case_name == 'none':
        return np.zeros((len(t_s), 3))
    if case_name == 'sine':
        return loads.spindle_sine(t_s, amplitude_n=45.0, frequency_hz=spindle_hz)
    case = next(c for c in thesis_cases(spindle_hz, seed) if c.name == case_name)
    return case.load(t_s)


class ControlLoop:
    """One controller, one supervisor and one source, stepped at ``dt_s``.

    Parameters
    ----------
    controller : controller object (``reset``, ``step``, ``name``)
    source : DamperPlant or any object with ``read()``, ``apply(force_n)`` and the attributes
        ``accel_m_s2``, ``accel_uncontrolled_m_s2`` (NaN when not known), ``force_n``, ``stroke_m``,
        ``force_saturated``, ``at_stop``, ``thermal_rms_n``, ``fresh``.

    While the supervisor is off or tripped the controller is not stepped (an adaptive feedforward
    whose output is not applied would wind up): a controller with estimates ``observe``s the readings
    and is ``engage``d when the supervisor engages (bumpless: its estimates are settled on the
    vibration already running); one without is reset then.
    supervisor : Supervisor
    dt_s : float
        Control period, s.
    step : str
        ``auto``, ``compiled`` or ``python``: which step runs the controller and the supervisor
        (:mod:`acme_avc.compiled`; ``step_implementation`` says which one does).
    """

    def __init__(self, controller, source, supervisor, dt_s, step='python'):
        self.dt_s = float(dt_s)
        self.source = source
        self.step_implementation = compiled.resolve(step)
        controller, supervisor = compiled.compile_loop_parts(self.step_implementation, controller, supervisor)
        self.supervisor = supervisor
        self._lock = threading.Lock()
        self._controller = controller
        self._pending_controller = None
        self._period = None
        self._bind()
        self._periods = deque(maxlen=20000)
        self.overruns = 0
        self.steps = 0
        self.control_ns = 0  # the last period's controller and supervisor (the step without the sensors and coil)
        self._idle = True
        self.gravity_axis_m_s2 = 0.0
        self._reset_window()
        self._rate_hz = float('nan')

    # -- commands from other threads ---------------------------------------------------------------
    def set_engaged(self, engaged, clear_trip=False):
        """Engage (ramp in) or disengage (ramp off); ``clear_trip`` resets a latched trip first."""
        with self._lock:
            if clear_trip and self.supervisor.tripped:
                self.supervisor.reset()
            if engaged:
                self.supervisor.engage()
            else:
                self.supervisor.disengage()

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis (m/s^2) to the controller (and its successors) and a simulated source;
        True (taken)."""
        with self._lock:
            self.gravity_axis_m_s2 = float(gravity_axis_m_s2)
            for target in (self._controller, self._pending_controller, self.source):
                if hasattr(target, 'set_gravity'):
                    target.set_gravity(self.gravity_axis_m_s2)
        return True

    def replace_controller(self, controller):
        """Swap the controller at the next period (its state starts from reset, with the gravity known)."""
        if hasattr(controller, 'set_gravity'):
            controller.set_gravity(self.gravity_axis_m_s2)
        controller.reset()
        if self.step_implementation == 'compiled':
            controller = compiled.compile_controller(controller)
        with self._lock:
            self._pending_controller = controller

    @property
    def controller(self):
        """The controller in use."""
        return self._controller

    def _bind(self):
        # Both parts compiled: the period's control part is one C call (acme_avc.compiled), else Python.
        idle = self._period_idle()
        fused = isinstance(self._controller, compiled.CompiledController) and isinstance(
            self.supervisor, compiled.CompiledSupervisor)
        self._period = self._controller.period(self.supervisor, idle) if fused else None
        self._idle = idle

    def _period_idle(self):
        if self._period is not None:
            return self._controller.idle
        return getattr(self, '_idle', True)

    # -- the loop ---------------------------------------------------------------------------------
    def step(self, overran=False):
        """One control period; ``overran``: the previous period missed its deadline (for the supervisor)."""
        with self._lock:
            if self._pending_controller is not None:
                idle = self._period_idle()
                self._controller, self._pending_controller = self._pending_controller, None
                self._period = None
                self._idle = idle
                self._bind()
            src = self.source
            accel, stroke = src.read()
            start = _clock()
            if self._period is not None:
                command = self._period(accel, stroke, src.at_stop, src.fresh, overran)
                self.control_ns = _clock() - start
                src.apply(command)
            else:
                self._python_period(src, accel, stroke, start, overran)
            self._sum_sq += src.accel_m_s2 * src.accel_m_s2
            uncontrolled = src.accel_uncontrolled_m_s2
            self._sum_sq_uncontrolled += uncontrolled * uncontrolled
            self._n += 1
            self._saturated |= src.force_saturated
            self._at_stop |= src.at_stop
            self.steps += 1

    def _python_period(self, src, accel, stroke, start, overran):
        """The control part of a period in Python: the reference, and the step for a controller C does not cover."""
        if self.supervisor.state in _IDLE:
            self._idle = True
            if hasattr(self._controller, 'observe'):
                self._controller.observe(accel, stroke)
            command = 0.0
        else:
            if self._idle:
                getattr(self._controller, 'engage', self._controller.reset)()
                self._idle = False
            command = self._controller.step(accel, stroke)
        gain = self.supervisor.update(accel, stroke, src.at_stop, src.fresh, overran)
        self.control_ns = _clock() - start
        src.apply(command * gain)

    def run_sim(self, stop_event, real_time_factor=0.0):
        """Lockstep until ``stop_event``: free-running (0) or paced so sim time = factor x wall time."""
        start = time.perf_counter()
        k = 0
        while not stop_event.is_set():
            self.step()
            k += 1
            if real_time_factor > 0.0:
                ahead = k * self.dt_s / real_time_factor - (time.perf_counter() - start)
                if ahead > 1e-3:
                    time.sleep(ahead)
            elif k % 200 == 0:
                time.sleep(0)  # let the executor thread have the interpreter
            if k % 100 == 0:
                self._rate_hz = k / max(time.perf_counter() - start, 1e-9)

    def run_live(self, stop_event, max_periods=None, spin_s=_SPIN_S, on_period=None):
        """Real-time loop at 1/dt_s until ``stop_event.is_set()`` (or ``max_periods``); returns its LoopTiming.

        Each period sleeps until ``spin_s`` before its deadline (the sleep's wake-up is late by a
        scheduler latency), then spins on the clock to the deadline, recording the longest gap
        between two clock reads (the loop was off the CPU: preempted, interrupted, or its vCPU
        descheduled), then steps. A period whose work (``on_period`` included) ends after the
        next deadline is an overrun: the missed deadlines are dropped, the next period starts
        one period later. ``on_period(start_ns, late_ns, work_ns, gap_ns, overran)`` is called
        after each step, times in ns (``time.perf_counter_ns``, CLOCK_MONOTONIC on Linux).
        """
        period = int(round(self.dt_s * 1e9))
        spin = int(round(spin_s * 1e9))
        clock = time.perf_counter_ns
        sleep = time.sleep
        start = clock()
        deadline = start + period
        previous = start
        count = 0
        overran = False
        while not stop_event.is_set() and (max_periods is None or count < max_periods):
            ahead = deadline - clock() - spin
            if ahead > 0:
                sleep(ahead * 1e-9)
            gap = 0
            now = clock()
            while now < deadline:
                read = clock()
                if read - now > gap:
                    gap = read - now
                now = read
            self._periods.append((now - previous) * 1e-9)
            previous = now
            self.step(overran)
            count += 1
            if on_period is not None:
                on_period(now, now - deadline, clock() - now, gap, overran)
            end = clock()
            overran = end > deadline + period
            if overran:
                self.overruns += 1
                deadline = end + period  # drop the missed periods, keep the rate afterwards
            else:
                deadline += period
            if count % 100 == 0:
                self._rate_hz = count / ((end - start) * 1e-9)
        self._rate_hz = count / max((clock() - start) * 1e-9, 1e-9)
        return self.timing()

    def timing(self):
        """Achieved rate and jitter over the last (up to 20000) periods."""
        periods = np.asarray(self._periods, dtype=float)[1:]
        jitter = np.abs(periods - self.dt_s) if periods.size else np.array([math.nan])
        return LoopTiming(self._rate_hz, float(np.percentile(jitter, 50)), float(np.percentile(jitter, 99)),
                          float(np.max(jitter)), self.overruns, int(periods.size))

    def spindle(self):
        """(frequency Hz, locked) of the controller's feedforward; (NaN, False) while idle (its tracker is not fed)."""
        return (math.nan, False) if self._period_idle() else spindle_state(self._controller)

    def snapshot(self):
        """Figures of the telemetry window since the previous snapshot (then starts a new window)."""
        with self._lock:
            spindle_hz, locked = self.spindle()
            n = max(self._n, 1)
            src = self.source
            jitter = math.nan
            if len(self._periods) > 2:
                recent = np.asarray(list(self._periods)[-5000:][1:])
                jitter = float(np.percentile(np.abs(recent - self.dt_s), 99))
            snap = LoopSnapshot(
                engaged=self.supervisor.gain > 0.0, controller=self._controller.name,
                accel_rms_m_s2=math.sqrt(self._sum_sq / n) if self._n else math.nan,
                accel_rms_uncontrolled_m_s2=math.sqrt(self._sum_sq_uncontrolled / n) if self._n else math.nan,
                force_n=src.force_n, force_rms_n=src.thermal_rms_n, stroke_m=src.stroke_m,
                force_saturated=self._saturated, stroke_at_stop=self._at_stop, loop_rate_hz=self._rate_hz,
                loop_jitter_p99_s=jitter, overruns=self.overruns, supervisor=self.supervisor.reason,
                steps=self.steps, spindle_frequency_hz=spindle_hz, spindle_locked=locked,
                gravity_axis_m_s2=self.gravity_axis_m_s2)
            self._reset_window()
        return snap

    def _reset_window(self):
        self._sum_sq = 0.0
        self._sum_sq_uncontrolled = 0.0
        self._n = 0
        self._saturated = False
        self._at_stop = False


def build_sim_loop(settings, plant, controller, duration_s=None, source_type=DamperPlant):
    """A ControlLoop on the simulated damper under the settings' sim load case (looping).

    Parameters
    ----------
    settings : AvcSettings
    plant : CoupledPlant
    controller : controller object
    duration_s : float, optional
        Length of the load record before it repeats (default: 26 s for drilling, 3.5 s for the step,
        whole spindle periods near 2 s for the sine).
    source_type : DamperPlant or a subclass of it
    """
    values = settings.values
    name = values['sim_load_case']
    spindle_hz = values['spindle_frequency_hz']
    if duration_s is None:
        duration_s = {'drilling': 26.0, 'step': 3.5, 'none': 1.0}.get(name, round(2.0 * spindle_hz) / spindle_hz)
    t = np.arange(int(round(duration_s / settings.dt_s))) * settings.dt_s
    source = source_type(plant, sim_load(name, t, spindle_hz), settings.limits, settings.sensors, streamed=True)
    supervisor = Supervisor(settings.supervisor, settings.dt_s, engaged=False)
    controller.reset()
    return ControlLoop(controller, source, supervisor, settings.dt_s, values['step'])
