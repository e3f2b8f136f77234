"""The compiled step: the controllers and the supervisor stepped in C (cffi), the Python classes kept as reference.

``acme_avc._cstep`` (built by ``make env``: ``src/acme_avc/acme_avc/cstep/build.py``, C in
``cstep/avc_step.c``) does each sample's arithmetic of :class:`~acme_avc.controllers.ThesisController`,
:class:`~acme_avc.controllers.VelocityFeedbackController`, :class:`~acme_avc.controllers.CompositeController`
with its :class:`~acme_avc.controllers.ToneCanceller` and :class:`~acme_avc.spindle.SpindleTracker`, and
of :class:`~acme_avc.supervisor.Supervisor`: the same operations in the same order on the same
doubles, so a run gives the same outputs to the last bit (``tests/acme_avc/test_compiled_step.py``).

:class:`CompiledController` and :class:`CompiledSupervisor` wrap a Python object built as usual
(settings, schedule, checks) and offer its interface. The state lives in C while stepping; what is
rare runs on the Python object, whose state is copied out of C and back around it: the tracker's
spectrum (numpy's FFT) every hop and its unlocking (C calls back through ``avc_event``), engaging,
resetting, a supervisor command. A re-tune of the feedforward to a new frequency is C's too (it
reads the SecondaryPath and FeedforwardSchedule tables in place; on another kind of path it calls
back).
Any other attribute is read from the Python object after copying the state out (``.feedforward.weights``).

Which step runs (``step`` in config/avc.yaml): ``auto`` the compiled one when the module is built,
else Python; ``compiled`` (refused if not built); ``python`` (the reference). :func:`describe` says
which, and why; the node and the live loop log it.
"""
import functools
import math

import numpy as np

from .controllers import CompositeController, ThesisController, ToneCanceller, VelocityFeedbackController
from .feedforward_design import SecondaryPath
from .supervisor import TRIP_REASONS, Supervisor, SupervisorState

try:
    from ._cstep import ffi, lib
    _MISSING = None
except ImportError as error:  # not built: the pure-Python step
    ffi = lib = None
    _MISSING = f'{type(error).__name__}: {error}'

__all__ = ['STEPS', 'available', 'resolve', 'describe', 'CompiledController', 'CompiledSupervisor', 'compile_loop_parts']

STEPS = ('auto', 'compiled', 'python')

_STATES = (SupervisorState.OFF, SupervisorState.RAMPING_IN, SupervisorState.ENGAGED, SupervisorState.RAMPING_OFF,
           SupervisorState.TRIPPED)
_STATE_CODES = {state: code for code, state in enumerate(_STATES)}
# Trip codes of avc_step.h (AVC_TRIP_*) and the reason each one's text comes from.
_TRIPS = {1: 'stroke_at_stops', 2: 'loop_overruns', 3: 'sensor_stale', 4: 'accel_rms_limit', 5: 'vibration_growing'}
_TRIP_OTHER = 6


def available():
    """Whether the compiled module is built and importable."""
    return lib is not None


def resolve(step):
    """'compiled' or 'python' for a ``step`` setting; ValueError for 'compiled' when the module is absent."""
    if step not in STEPS:
        raise ValueError(f'step: one of {STEPS} expected, got {step!r}')
    if step == 'compiled' and not available():
        raise ValueError(f'step: compiled, but acme_avc._cstep is not built ({_MISSING}; `make env` builds it)')
    return 'compiled' if step != 'python' and available() else 'python'


def describe(step):
    """One line for the log: which step runs and why."""
    chosen = resolve(step)
    if chosen == 'compiled':
        return 'step: compiled (acme_avc._cstep)'
    why = 'asked for' if step == 'python' else f'compiled module absent: {_MISSING}'
    return f'step: python ({why})'


def compile_loop_parts(step, controller, supervisor):
    """(controller, supervisor) for a ControlLoop: wrapped in the compiled step if ``step`` resolves to it."""
    if resolve(step) != 'compiled':
        return controller, supervisor
    return compile_controller(controller), CompiledSupervisor(supervisor)


def compile_controller(controller):
    """The compiled form of a controller the C step knows, else the controller itself (an Excitation)."""
    if isinstance(controller, CompiledController) or not CompiledController.supports(controller):
        return controller
    return CompiledController(controller)


def _cpx(target, value):
    target.re, target.im = value.real, value.imag


if lib is not None:
    @ffi.def_extern()
    def avc_event(handle, code):
        """The C step's call back into Python (avc_step.h, AVC_EVENT_*)."""
        controller = ffi.from_handle(handle)
        try:
            controller._event(code)
        except BaseException as error:  # raised by step() once C has returned
            controller._error = error


class CompiledController:
    """A controller stepped in C (see the module docstring); ``reference``: the Python controller."""

    @staticmethod
    def supports(controller):
        """Whether the C step covers this controller."""
        if isinstance(controller, CompositeController):
            tone = controller.feedforward
            return (type(tone) is ToneCanceller and len(tone.harmonics) <= 8
                    and type(controller.feedback) in (ThesisController, VelocityFeedbackController)
                    and (tone.tracker is None or tone.tracker._baseline < 16))
        return type(controller) in (ThesisController, VelocityFeedbackController)

    def __init__(self, reference):
        self.reference = reference
        composite = isinstance(reference, CompositeController)
        self._composite = reference if composite else None
        self._feedback = reference.feedback if composite else reference
        self._tone = reference.feedforward if composite else None
        self._tracker = self._tone.tracker if composite else None
        self.name = reference.name
        self._error = None
        self._c = c = ffi.new('avc_controller *')
        self._handle = ffi.new_handle(self)
        c.handle = self._handle
        c.event = lib.avc_event
        self._squares = None
        if composite and reference._window_n is not None:
            self._squares = ffi.new('double[]', reference._window_n)
            self._zeros = bytes(8 * reference._window_n)
            c.comp.squares = self._squares
        if not composite:  # nothing to call back: the C function itself, one call less
            self.step = functools.partial(lib.avc_controller_step, c)
        self._buffer = None
        self._tables = []  # the numpy arrays the C re-tune reads, kept alive
        if composite and type(self._tone.secondary_path) is SecondaryPath:
            self._push_tables()
        self._push(squares_zero=False)

    # -- the per-sample calls -------------------------------------------------------------------
    def step(self, accel_m_s2, stroke_m):
        """Force command, N."""
        force = lib.avc_controller_step(self._c, accel_m_s2, stroke_m)
        if self._error is not None:
            error, self._error = self._error, None
            raise error
        return force

    def observe(self, accel_m_s2, stroke_m):
        """While the coil is off: the feedback's estimates run (see VelocityFeedbackController)."""
        lib.avc_controller_observe(self._c, accel_m_s2, stroke_m)

    def period(self, supervisor, idle):
        """ControlLoop.step's control part in one C call with a CompiledSupervisor, starting ``idle`` or not:
        ``(accel, stroke, at_stop, fresh, overran) -> command`` (times the supervisor's gain)."""
        control, c, s = lib.avc_control, self._c, supervisor._c
        c.idle = idle

        def step(accel_m_s2, stroke_m, at_stop, fresh, overran):
            command = control(c, s, accel_m_s2, stroke_m, at_stop, fresh, overran)
            if self._error is not None:
                error, self._error = self._error, None
                raise error
            return command
        return step

    @property
    def idle(self):
        """Whether the last period left the coil off (the controller observing), as ControlLoop's."""
        return bool(self._c.idle)

    # -- rare: on the Python object ------------------------------------------------------------------
    def reset(self):
        """As the reference's reset."""
        self.reference.reset()
        self._push(squares_zero=True)

    def engage(self):
        """As the reference's engage (its reset when it has none): the estimates carried over."""
        self._pull()
        getattr(self.reference, 'engage', self.reference.reset)()
        self._push(squares_zero=True)

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis, m/s^2 (to the feedback's feedforward of the moving mass's weight)."""
        if hasattr(self.reference, 'set_gravity'):
            self.reference.set_gravity(gravity_axis_m_s2)
            if isinstance(self._feedback, VelocityFeedbackController):
                self._c.fb.gravity_force = self._feedback._gravity_force_n

    @property
    def spindle_frequency_hz(self):
        """The frequency the feedforward runs at, Hz; NaN while unlocked (as CompositeController's)."""
        if self._tone is None:
            return math.nan
        tone = self._c.tone
        locked = bool(tone.tracker.locked) if self._tracker is not None else math.isfinite(tone.frequency_hz)
        return tone.frequency_hz if locked else math.nan

    def state_space(self, dt_s):
        return self.reference.state_space(dt_s)

    def params(self):
        return self.reference.params()

    def __getattr__(self, name):
        # Anything else is the Python object's, with the state copied out of C first.
        reference = self.__dict__.get('reference')
        if name.startswith('__') or not hasattr(reference, name):  # no copy for what it lacks (the loop asks each period)
            raise AttributeError(name)
        self._pull()
        return getattr(reference, name)

    def _event(self, code):
        tracker, tone, c = self._tracker, self._tone, self._c
        if code == lib.AVC_EVENT_ACQUIRE:
            self._pull_tracker()
            tracker._acquire()
            self._push_tracker()
        elif code == lib.AVC_EVENT_RETUNE:
            tone.frequency_hz = c.tone.frequency_hz
            tone._apply_frequency()
            self._push_tone_gains()
        elif code == lib.AVC_EVENT_ENGAGE:
            self.engage()
        elif code == lib.AVC_EVENT_UNLOCK:
            tracker.locked, tracker.frequency_hz = False, math.nan
            tracker._candidate, tracker._confirmations = None, 0

    # -- copying the state ------------------------------------------------------------------------
    def _push(self, squares_zero):
        c, f = self._c, self._feedback
        fb = c.fb
        if isinstance(f, ThesisController):
            fb.kind = lib.AVC_FB_THESIS
            fb.kp_vib, fb.kp_pos, fb.x_ref = f.kp_vib_kg, f.kp_pos_n_m, f.x_ref_m
        else:
            fb.kind = lib.AVC_FB_VELOCITY
            fb.damping, fb.centring, fb.centring_damping = f.damping_n_s_m, f.centring_n_m, f.centring_damping_n_s_m
            fb.dt, fb.ki, fb.integral_limit = f.dt_s, f.centring_integral_n_m_s, f.integral_limit_n
            fb.warmup_step, fb.gravity_force = f._warmup_step, f._gravity_force_n
            fb.alpha, fb.beta, fb.g, fb.hp = f._alpha, f._beta, f._g, f._hp
            fb.v, fb.s_rate, fb.y, fb.a_prev, fb.integral, fb.ramp = f._v, f._s_rate, f._y, f._a_prev, f._integral, f._ramp
            fb.s_prev_set = f._s_prev is not None
            fb.s_prev = 0.0 if f._s_prev is None else f._s_prev
        k = self._composite
        c.comp.present = k is not None
        if k is None:
            return
        comp = c.comp
        comp.has_stroke_limit = k.stroke_limit_m is not None
        comp.stroke_limit = 0.0 if k.stroke_limit_m is None else k.stroke_limit_m
        comp.budget_sq, comp.beta, comp.stroke_soft, comp.stroke_hard = k._budget_sq, k._beta, k.stroke_soft, k.stroke_hard
        comp.thermal_soft, comp.ease = k.thermal_soft, k._ease
        comp.fb_ms, comp.cross, comp.stroke_envelope, comp.output_gain = k._fb_ms, k._cross, k._stroke_envelope, k.output_gain
        comp.window_n = k._window_n or 0
        if k._window_n is not None:
            comp.i, comp.sum, comp.window_budget = k._i, k._sum, k._window_budget
            if squares_zero:
                ffi.buffer(self._squares)[:] = self._zeros
            else:
                self._squares[0:k._window_n] = k._squares
        t, tone = c.tone, self._tone
        t.harmonics, t.has_tracker = len(tone.harmonics), self._tracker is not None
        t.leak, t.fade, t.max_rms, t.frequency_hz, t.count = tone.leak, tone._fade, tone.max_rms_force_n, tone.frequency_hz, tone._count
        for i, (w, p) in enumerate(zip(tone._weights, tone._phasors)):
            _cpx(t.weights[i], w)
            _cpx(t.phasors[i], p)
        self._push_tone_gains()
        if self._tracker is not None:
            tr = t.tracker
            s = self._tracker
            tr.n, tr.hop, tr.dt, tr.band_lo, tr.band_hi = s._n, s._hop, s.dt_s, s.band_hz[0], s.band_hz[1]
            tr.lp, tr.fll_gain, tr.unlock_fraction = s._lp, s.fll_gain, s.unlock_fraction
            tr.baseline, tr.fll_every, tr.unlock_samples = s._baseline, s._fll_every, s._unlock_samples
            self._push_tracker()

    def _table(self, array):
        array = np.ascontiguousarray(array, dtype=float)
        self._tables.append(array)
        return ffi.cast('double *', ffi.from_buffer(array))

    def _push_tables(self):
        T, tone = self._c.tone.tables, self._tone
        path, schedule = tone.secondary_path, tone.schedule
        T.path_f, T.path_re, T.path_im = self._table(path.frequencies_hz), self._table(path._re), self._table(path._im)
        T.path_group_delay, T.path_n = self._table(path._group_delay_s), len(path.frequencies_hz)
        T.has_schedule = schedule is not None
        if schedule is not None:
            T.schedule_f, T.scales, T.schedule_n = self._table(schedule.frequencies_hz), self._table(schedule.scales), len(
                schedule.frequencies_hz)
            T.has_corrections = schedule.path_corrections is not None
            if schedule.path_corrections is not None:
                T.log_magnitude, T.phase = self._table(schedule.log_magnitude), self._table(schedule.phase)
                T.phase_step = self._table(schedule.phase_step)
        for i, (h, tau) in enumerate(zip(tone.harmonics, tone.convergence_s)):
            T.h[i], T.convergence_s[i] = h, tau
        T.delay_factor, T.dt = tone.delay_factor, tone.dt_s
        T.present = True

    def _push_tone_gains(self):
        t, tone = self._c.tone, self._tone
        for i in range(len(tone.harmonics)):
            _cpx(t.rotors[i], tone._rotors[i])
            _cpx(t.gains[i], tone._gains[i])
            _cpx(t.contribution[i], tone._contribution[i])
            t.keep[i] = tone._keep[i]

    def _push_tracker(self):
        tr, s = self._c.tone.tracker, self._tracker
        if self._buffer is None or self._buffer_source is not s._buffer:
            self._buffer_source = s._buffer
            self._buffer = ffi.from_buffer('double[]', s._buffer)
            tr.buffer = self._buffer
        tr.i, tr.filled, tr.since_hop, tr.locked, tr.frequency_hz = s._i, s._filled, s._since_hop, s.locked, s.frequency_hz
        _cpx(tr.rotor, s._rotor)
        _cpx(tr.oscillator, s._oscillator)
        _cpx(tr.z1, s._z1)
        _cpx(tr.z2, s._z2)
        tr.history_len = len(s._history)
        for i, z in enumerate(s._history):
            _cpx(tr.history[i], z)
        tr.since_fll, tr.settle, tr.lock_level = s._since_fll, getattr(s, '_settle', 0), s._lock_level
        tr.quiet, tr.count = s._quiet, s._count

    def _pull(self):
        fb, f = self._c.fb, self._feedback
        if isinstance(f, VelocityFeedbackController):
            f._v, f._s_rate, f._y, f._a_prev, f._integral, f._ramp = fb.v, fb.s_rate, fb.y, fb.a_prev, fb.integral, fb.ramp
            f._s_prev = fb.s_prev if fb.s_prev_set else None
        k = self._composite
        if k is None:
            return
        comp = self._c.comp
        k._fb_ms, k._cross, k._stroke_envelope, k.output_gain = comp.fb_ms, comp.cross, comp.stroke_envelope, comp.output_gain
        if k._window_n is not None:
            k._i, k._sum, k._squares = comp.i, comp.sum, ffi.unpack(self._squares, k._window_n)
        t, tone = self._c.tone, self._tone
        n = len(tone.harmonics)
        tone._weights = [complex(t.weights[i].re, t.weights[i].im) for i in range(n)]
        tone._phasors = [complex(t.phasors[i].re, t.phasors[i].im) for i in range(n)]
        tone._count, tone.frequency_hz, tone.max_rms_force_n = t.count, t.frequency_hz, t.max_rms
        if t.tables.present and math.isfinite(tone.frequency_hz):
            tone._apply_frequency()  # what C re-tuned to (scales, gains, ...): the same numbers
        if self._tracker is not None:
            self._pull_tracker()

    def _pull_tracker(self):
        tr, s = self._c.tone.tracker, self._tracker
        s._i, s._filled, s._since_hop, s.locked, s.frequency_hz = tr.i, tr.filled, tr.since_hop, bool(tr.locked), tr.frequency_hz
        s._rotor = complex(tr.rotor.re, tr.rotor.im)
        s._oscillator = complex(tr.oscillator.re, tr.oscillator.im)
        s._z1, s._z2 = complex(tr.z1.re, tr.z1.im), complex(tr.z2.re, tr.z2.im)
        s._history = [complex(tr.history[i].re, tr.history[i].im) for i in range(tr.history_len)]
        s._since_fll, s._settle, s._lock_level, s._quiet, s._count = tr.since_fll, tr.settle, tr.lock_level, tr.quiet, tr.count


class CompiledSupervisor:
    """A Supervisor stepped in C (see the module docstring); ``reference``: the Python supervisor."""

    def __init__(self, reference):
        if isinstance(reference, CompiledSupervisor):
            reference = reference.reference
        self.reference = reference
        self.settings, self.dt_s = reference.settings, reference.dt_s
        self._c = c = ffi.new('avc_supervisor *')
        s = reference.settings
        c.ramp_step, c.growth_ratio, c.growth_floor = reference._ramp_step, s.growth_ratio, s.growth_floor_m_s2
        c.accel_rms_limit, c.window, c.second = s.accel_rms_limit_m_s2, reference._window, reference._second
        c.growth_windows, c.stop_hits_per_s = s.growth_windows, s.stop_hits_per_s
        c.stale_samples, c.overruns_per_s = s.stale_samples, s.overruns_per_s
        self._update = lib.avc_supervisor_update
        self._reason_code, self._reason = 0, ''
        self._push()

    def update(self, accel_m_s2, stroke_m, at_stop, fresh, overrun):
        """As Supervisor.update: the command gain (0..1)."""
        return self._update(self._c, accel_m_s2, at_stop, fresh, overrun)

    @property
    def state(self):
        return _STATES[self._c.state]

    @property
    def gain(self):
        return self._c.gain

    @property
    def reason(self):
        """The latched trip's text ('' when none)."""
        code = self._c.reason
        if code != self._reason_code:
            c = self._c
            self._reason_code = code
            self._reason = TRIP_REASONS[_TRIPS[code]](c.reason_count, c.reason_value, self.settings)
        return self._reason

    @property
    def tripped(self):
        return self._c.reason != 0

    def reset(self):
        self._around(self.reference.reset)

    def engage(self):
        self._around(self.reference.engage)

    def disengage(self):
        self._around(self.reference.disengage)

    def trip(self, reason):
        self._around(lambda: self.reference.trip(reason))

    def _around(self, command):
        self._pull()
        command()
        self._push()

    def _pull(self):
        c, r = self._c, self.reference
        r.state, r.gain, r.reason = _STATES[c.state], c.gain, self.reason
        r._sum_sq, r._n, r._growth, r._same, r._was_at_stop, r._tick = c.sum_sq, c.n, c.growth, c.same, bool(c.was_at_stop), c.tick
        r._prev_rms = c.prev_rms if c.has_prev else None
        r._last_accel = c.last_accel if c.has_last else None
        r._stop_hits, r._overruns = [c.stop_hits[0], c.stop_hits[1]], [c.overruns[0], c.overruns[1]]

    def _push(self):
        c, r = self._c, self.reference
        c.state, c.gain = _STATE_CODES[r.state], r.gain
        if r.reason != self.reason:  # a reason set on the Python side: kept as its text
            c.reason, c.reason_count, c.reason_value = (_TRIP_OTHER if r.reason else 0), 0, 0.0
            self._reason_code, self._reason = c.reason, r.reason
        c.sum_sq, c.n, c.growth, c.same, c.was_at_stop, c.tick = r._sum_sq, r._n, r._growth, r._same, r._was_at_stop, r._tick
        c.has_prev, c.prev_rms = r._prev_rms is not None, r._prev_rms or 0.0
        c.has_last, c.last_accel = r._last_accel is not None, r._last_accel or 0.0
        c.stop_hits[0], c.stop_hits[1] = r._stop_hits
        c.overruns[0], c.overruns[1] = r._overruns
