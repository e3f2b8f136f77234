"""Controllers of the voice coil damper: each maps (nose acceleration, stroke) to a coil force command.

Sign convention: the command is the coil force on the moving mass along +X; the nose feels its
reaction, so a command ``+c v`` (v the nose velocity) damps the nose.

- :class:`ThesisController`: the thesis' two parallel P loops (Eq. 5.2-5.4),
  ``F = Kp_vib a + Kp_pos (x_ref - x)``. Acceleration feedback alone adds (or removes) apparent mass
  at the nose; only the loop delay gives it a little damping.
- :class:`VelocityFeedbackController`: direct velocity feedback from the leaky-integrated nose
  acceleration (skyhook damping at the nose), plus proportional stroke centring. Damping is what
  shortens the ringing of the low, lightly damped modes.
- :class:`ToneCanceller`: adaptive feedforward at the spindle frequency (estimated from the
  accelerometer by :class:`~acme_avc.spindle.SpindleTracker`, or told) and its harmonics:
  filtered-reference LMS on a phasor per harmonic with the loop's secondary path taken from the
  model, gains scheduled over frequency so that no plant of the plant set goes unstable, leakage, the
  output held within an RMS force budget.
- :class:`CompositeController`: feedback plus feedforward, summed (velocity feedback or the thesis P+P
  under the same feedforward).

Every controller has ``reset()``, ``step(accel_m_s2, stroke_m) -> force_n`` (called once per
sample with the latest measurements) and, when it is linear time-invariant,
``state_space(dt_s) -> (Ak, Bk, Ck, Dk)`` for the stability check.
"""
import cmath
import math

import numpy as np

__all__ = ['ThesisController', 'VelocityFeedbackController', 'ToneCanceller', 'CompositeController',
           'build_controller', 'CONTROLLER_KINDS']


def _finite(name, value, minimum=None):
    value = float(value)
    if not math.isfinite(value) or (minimum is not None and value < minimum):
        bound = '' if minimum is None else f' >= {minimum}'
        raise ValueError(f'{name}: finite number{bound} expected, got {value!r}')
    return value


class ThesisController:
    """``F = Kp_vib a + Kp_pos (x_ref - x)`` (thesis Eq. 5.4).

    Parameters
    ----------
    kp_vib_kg : float
        Acceleration gain, N/(m/s^2) = kg.
    kp_pos_n_m : float
        Stroke-centring gain, N/m.
    x_ref_m : float
        Stroke set point, m (0: centre).
    """

    name = 'thesis_pp'

    def __init__(self, kp_vib_kg, kp_pos_n_m, x_ref_m=0.0):
        self.kp_vib_kg = _finite('kp_vib_kg', kp_vib_kg)
        self.kp_pos_n_m = _finite('kp_pos_n_m', kp_pos_n_m)
        self.x_ref_m = _finite('x_ref_m', x_ref_m)

    def reset(self):
        """No state."""

    def step(self, accel_m_s2, stroke_m):
        """Force command, N."""
        return self.kp_vib_kg * accel_m_s2 + self.kp_pos_n_m * (self.x_ref_m - stroke_m)

    def state_space(self, dt_s):
        """Static gain: (Ak, Bk, Ck, Dk) with no state, inputs [accel, stroke]."""
        return (np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)),
                np.array([[self.kp_vib_kg, -self.kp_pos_n_m]]))

    def params(self):
        """Gains as a dict (names as in config/avc.yaml)."""
        return {'kp_vib_kg': self.kp_vib_kg, 'kp_pos_n_m': self.kp_pos_n_m}


class VelocityFeedbackController:
    """``F = c v_hat - k_c x - c_c dx_hat/dt - k_i int(x) - m g_axis``: velocity feedback with stroke centring.

    ``v_hat`` is the nose acceleration, high-passed (corner ``accel_highpass_hz``) and integrated by
    a leaky integrator (corner ``highpass_hz``). The high-pass comes first so that no constant
    reaches an integrator: an accelerometer offset, its drift or gravity along the damper axis
    (a tilted nose) leaves no force and no stroke behind (the leaky integrator alone turns 1 m/s^2
    of offset into 7.5 N). Velocity feedback through a proof-mass actuator is only conditionally
    stable: the moving mass's own suspension mode (9 Hz, nearly undamped) is driven unstable by the
    feedback unless it is damped, hence the stroke-rate term ``c_c``, from the position sensor
    through a first-order differentiator (corner ``stroke_rate_hz``). ``k_c`` pulls the mass back to
    the centre and the integral ``k_i`` (its force held within ``integral_limit_n``, anti-windup)
    removes what remains off centre: gravity on the moving mass when the nose is tilted, which
    :meth:`set_gravity` (from the tilts in ``joint_states``) also feeds forward. The high-pass and
    the stroke differentiator start from the first readings after a reset, so whatever constant
    the accelerometer reads when the loop engages (an offset, gravity) and wherever the mass then
    sits pass no step into the integrator (on the soft centring spring such a step's force would
    carry the mass into its stops); over ``warmup_s`` the output is also ramped in from zero.

    Engaging into a vibration already running (the spindle on before the coil) needs more: started
    from a reset, the high-pass reads the acceleration of that instant as its offset and integrates
    its opposite, a drift of up to 0.3 m/s of velocity estimate (130 N at full gain) that drove the
    mass into its stops within 45 ms. So while the coil is off the loop calls :meth:`observe`, which
    runs the estimates on the readings without an output, and :meth:`engage` then restarts only the
    output side (ramp, integral): the velocity estimate is settled the moment the coil comes on.

    Parameters
    ----------
    damping_n_s_m : float
        Skyhook damping added at the nose, N s/m.
    centring_n_m : float
        Stroke-centring stiffness, N/m.
    centring_damping_n_s_m : float
        Damping of the moving mass relative to the casing, N s/m.
    highpass_hz : float
        Corner of the leaky integrator, Hz.
    stroke_rate_hz : float
        Corner of the stroke differentiator, Hz.
    dt_s : float
        Sample period, s.
    accel_highpass_hz : float
        Corner of the high-pass before the integrator, Hz (0: none).
    centring_integral_n_m_s : float
        Integral gain of the stroke centring, N/(m s) (0: none).
    integral_limit_n : float
        Largest force of the integral term, N.
    moving_mass_kg : float
        Moving mass, for the gravity feedforward, kg.
    warmup_s : float
        Ramp-in time of the output after a reset, s (0: none).
    """

    name = 'velocity_fb'

    def __init__(self, damping_n_s_m, centring_n_m, centring_damping_n_s_m, highpass_hz, stroke_rate_hz, dt_s,
                 accel_highpass_hz=0.0, centring_integral_n_m_s=0.0, integral_limit_n=5.0, moving_mass_kg=0.25,
                 warmup_s=0.0):
        self.damping_n_s_m = _finite('damping_n_s_m', damping_n_s_m)
        self.centring_n_m = _finite('centring_n_m', centring_n_m)
        self.centring_damping_n_s_m = _finite('centring_damping_n_s_m', centring_damping_n_s_m)
        self.highpass_hz = _finite('highpass_hz', highpass_hz, 0.0)
        self.stroke_rate_hz = _finite('stroke_rate_hz', stroke_rate_hz, 1e-3)
        self.dt_s = _finite('dt_s', dt_s, 1e-9)
        self.accel_highpass_hz = _finite('accel_highpass_hz', accel_highpass_hz, 0.0)
        self.centring_integral_n_m_s = _finite('centring_integral_n_m_s', centring_integral_n_m_s, 0.0)
        self.integral_limit_n = _finite('integral_limit_n', integral_limit_n, 0.0)
        self.moving_mass_kg = _finite('moving_mass_kg', moving_mass_kg, 0.0)
        self.warmup_s = _finite('warmup_s', warmup_s, 0.0)
        self._warmup_step = self.dt_s / self.warmup_s if self.warmup_s else 1.0
        self._alpha = math.exp(-2.0 * math.pi * self.highpass_hz * self.dt_s)
        self._beta = math.exp(-2.0 * math.pi * self.stroke_rate_hz * self.dt_s)
        self._g = (1.0 - self._beta) / self.dt_s
        self._hp = math.exp(-2.0 * math.pi * self.accel_highpass_hz * self.dt_s) if self.accel_highpass_hz else 0.0
        self._gravity_force_n = 0.0
        self.reset()

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis (m/s^2, + along +X): its force on the moving mass is fed forward."""
        self._gravity_force_n = -self.moving_mass_kg * _finite('gravity_axis_m_s2', gravity_axis_m_s2)

    def reset(self):
        """Zero the estimates (the gravity feedforward is kept)."""
        self._v = 0.0
        self._s_prev = None  # set from the first readings (see the class docstring)
        self._s_rate = 0.0
        self._y = 0.0
        self._a_prev = 0.0
        self._integral = 0.0
        self._ramp = 0.0 if self.warmup_s else 1.0

    def engage(self):
        """Restart the output (ramp, integral) with the estimates kept: the coil comes on (see the class docstring)."""
        self._integral = 0.0
        self._ramp = 0.0 if self.warmup_s else 1.0

    def observe(self, accel_m_s2, stroke_m):
        """Run the estimates on one sample while the coil is off (no output, no integral)."""
        self._estimate(accel_m_s2, stroke_m)

    def _estimate(self, accel_m_s2, stroke_m):
        """Update the velocity estimate and the stroke rate; return them."""
        if self._s_prev is None:
            self._s_prev, self._a_prev = stroke_m, accel_m_s2
        if self._hp:
            self._y = y = self._hp * (self._y + accel_m_s2 - self._a_prev)
            self._a_prev = accel_m_s2
        else:
            y = accel_m_s2
        self._v = v = self._alpha * self._v + self.dt_s * y
        self._s_rate = s_rate = self._beta * self._s_rate + self._g * (stroke_m - self._s_prev)
        self._s_prev = stroke_m
        return v, s_rate

    def step(self, accel_m_s2, stroke_m):
        """Force command, N."""
        v, s_rate = self._estimate(accel_m_s2, stroke_m)
        force = self.damping_n_s_m * v - self.centring_n_m * stroke_m - self.centring_damping_n_s_m * s_rate
        if self.centring_integral_n_m_s:
            limit = self.integral_limit_n / self.centring_integral_n_m_s
            self._integral = min(max(self._integral + self.dt_s * stroke_m, -limit), limit)
            force -= self.centring_integral_n_m_s * self._integral
        if self._ramp < 1.0:
            self._ramp = min(1.0, self._ramp + self._warmup_step)
            force *= self._ramp
        return force + self._gravity_force_n

    def state_space(self, dt_s):
        """(Ak, Bk, Ck, Dk), states [v_hat, previous stroke, stroke rate(, high-pass, previous accel)(, integral)];
        inputs [accel, stroke]."""
        if abs(dt_s - self.dt_s) > 1e-12:
            raise ValueError(f'controller built for dt_s = {self.dt_s}, asked for {dt_s}')
        a, b, g, dt, h = self._alpha, self._beta, self._g, self.dt_s, self._hp
        c, kc, cc, ki = self.damping_n_s_m, self.centring_n_m, self.centring_damping_n_s_m, self.centring_integral_n_m_s
        # Rows: next value of each state; columns: states then the two inputs.
        rows = {'v': {'v': a, 'a_in': dt}, 's': {'s_in': 1.0}, 'rate': {'s': -g, 'rate': b, 's_in': g}}
        if h:
            rows['v'] = {'v': a, 'y': dt * h, 'ap': -dt * h, 'a_in': dt * h}
            rows['y'] = {'y': h, 'ap': -h, 'a_in': h}
            rows['ap'] = {'a_in': 1.0}
        if ki:
            rows['i'] = {'i': 1.0, 's_in': dt}
        names = list(rows)
        n = len(names)
        A, B = np.zeros((n, n)), np.zeros((n, 2))
        for r, name in enumerate(names):
            for col, value in rows[name].items():
                if col == 'a_in':
                    B[r, 0] = value
                elif col == 's_in':
                    B[r, 1] = value
                else:
                    A[r, names.index(col)] = value
        weights = np.zeros(n)
        weights[names.index('v')], weights[names.index('rate')] = c, -cc
        if ki:
            weights[names.index('i')] = -ki
        C = weights @ A
        D = weights @ B + np.array([0.0, -kc])
        return A, B, C.reshape(1, n), D.reshape(1, 2)

    def params(self):
        """Gains as a dict (names as in config/avc.yaml)."""
        return {'damping_n_s_m': self.damping_n_s_m, 'centring_n_m': self.centring_n_m,
                'centring_damping_n_s_m': self.centring_damping_n_s_m, 'highpass_hz': self.highpass_hz,
                'stroke_rate_hz': self.stroke_rate_hz, 'accel_highpass_hz': self.accel_highpass_hz,
                'centring_integral_n_m_s': self.centring_integral_n_m_s}


class ToneCanceller:
    """Adaptive feedforward at the spindle frequency and its harmonics, output within an RMS budget.

    For each harmonic h the output is ``Re(W_h exp(j h theta))``, theta the spindle phase. The
    weights follow the filtered-reference LMS rule ``W_h = (1 - leak) W_h - mu_h 2 e exp(-j h theta) / S_h``
    where e is the measured acceleration and S_h the secondary path (force command to measured
    acceleration, through the feedback loop) at that harmonic, so each harmonic's error decays by
    (1 - mu_h) per sample, mu_h = dt / convergence time; the leak (time ``leakage_s``) lets weights
    that nothing sustains fade. After each update the weights are scaled back if their RMS exceeds
    ``max_rms_force_n``: the projection keeps the phase that cancels best and uses all of the
    budget. Each harmonic's convergence time is at least ``delay_factor`` times the secondary path's
    group delay there (near a resonance adaptation slows down), and its gain is multiplied by the
    ``schedule`` (:mod:`acme_avc.feedforward_design`): scaled down or dropped where, at that spindle
    frequency, the feedforward would destabilise a plant of the set. The path each harmonic
    adapts on is the model's times the schedule's correction there (where the model's path fails
    over the set: the centre of the set's paths, no plant more than half their phase spread off).

    Frequency: told (``frequency_hz``, :meth:`set_frequency`, as from a drill-speed signal) or, with
    a ``tracker`` (:class:`~acme_avc.spindle.SpindleTracker`), estimated from the accelerometer: the
    tracker is fed the measured acceleration minus the feedforward's own contribution to it (the
    weights through the secondary path), so the tone it cancels stays in view. While the tracker is
    unlocked the weights fade out over ``unlocked_fade_s``, and so do a harmonic's where the schedule drops it.

    Parameters
    ----------
    frequency_hz : float or None
        Spindle frequency told, Hz (None: wait for the tracker to lock).
    secondary_path : callable frequency_hz -> complex (a SecondaryPath table, or any callable)
    convergence_s : sequence of float
        Convergence time constant per harmonic, s (one per entry of ``harmonics``).
    max_rms_force_n : float
        RMS budget of the feedforward output, N.
    dt_s : float
        Sample period, s.
    harmonics : tuple of int
    delay_factor : float
        Smallest ratio of convergence time to the secondary path's group delay.
    leakage_s : float or None
        Time constant of the weights' leak, s (None: no leak).
    schedule : FeedforwardSchedule or None
        Gain scale per harmonic and spindle frequency (None: full gain everywhere).
    tracker : SpindleTracker or None
    """

    name = 'tone_ff'

    def __init__(self, frequency_hz, secondary_path, convergence_s, max_rms_force_n, dt_s, harmonics=(1,),
                 delay_factor=15.0, leakage_s=None, schedule=None, tracker=None, unlocked_fade_s=0.1):
        self.delay_factor = _finite('delay_factor', delay_factor, 0.0)
        self.dt_s = _finite('dt_s', dt_s, 1e-9)
        self.harmonics = tuple(int(h) for h in harmonics)
        if not self.harmonics or min(self.harmonics) < 1:
            raise ValueError(f'harmonics: positive integers expected, got {harmonics!r}')
        self.convergence_s = tuple(_finite('convergence_s', tau, 0.0) for tau in convergence_s)
        if len(self.convergence_s) != len(self.harmonics):
            raise ValueError(f'convergence_s: one time per harmonic ({len(self.harmonics)}) expected, '
                             f'got {len(self.convergence_s)}')
        if min(self.convergence_s) <= 20.0 * self.dt_s:
            raise ValueError(f'convergence_s: each > 20 samples ({20.0 * self.dt_s} s) expected, got {convergence_s!r}')
        self.max_rms_force_n = _finite('max_rms_force_n', max_rms_force_n, 0.0)
        self.leakage_s = None if leakage_s is None else _finite('leakage_s', leakage_s, 1e-6)
        self.leak = 0.0 if leakage_s is None else self.dt_s / self.leakage_s
        self._fade = self.dt_s / _finite('unlocked_fade_s', unlocked_fade_s, 1e-6)
        self.secondary_path = secondary_path
        self.schedule = schedule
        self.tracker = tracker
        self._told_hz = None if frequency_hz is None else _finite('frequency_hz', frequency_hz, 1e-3)
        self.reset()

    # -- frequency and gains ----------------------------------------------------------------------
    def _group_delay_s(self, frequency_hz, step_hz=0.05):
        if hasattr(self.secondary_path, 'group_delay_s'):
            return self.secondary_path.group_delay_s(frequency_hz)
        lower = self.secondary_path(frequency_hz - step_hz)
        upper = self.secondary_path(frequency_hz + step_hz)
        return abs(np.angle(upper / lower)) / (2.0 * math.pi * 2.0 * step_hz)

    def linear_gains(self, frequency_hz, scales, corrections=None):
        """(rotors, adaptation gains) per harmonic at a spindle frequency with gain ``scales``, adapting
        on the model's secondary path times ``corrections`` (one complex factor per harmonic; None: 1)."""
        rotors, gains = [], []
        for i, (h, scale) in enumerate(zip(self.harmonics, scales)):
            f = frequency_hz * h
            rotor = cmath.exp(1j * 2.0 * math.pi * f * self.dt_s)
            tau = self.convergence_time_s(frequency_hz, i)
            path = self.secondary_path(f) * (1.0 if corrections is None else corrections[i])
            # The error read at step k is demodulated with the phasor of step k-1: one rotor of phase.
            rotors.append(rotor)
            # Python complex, not numpy's: the per-sample arithmetic on numpy scalars is several times slower.
            gains.append(complex(scale * 2.0 * (self.dt_s / tau) / (path * rotor)) if f < 0.45 / self.dt_s else 0j)
        return rotors, gains

    def convergence_time_s(self, frequency_hz, index):
        """Convergence time of harmonic ``index`` at a spindle frequency before the schedule's scale:
        ``convergence_s``, at least ``delay_factor`` group delays of the secondary path, s."""
        return max(self.convergence_s[index], self.delay_factor * self._group_delay_s(frequency_hz * self.harmonics[index]))

    def set_frequency(self, frequency_hz):
        """Run at a spindle frequency (Hz): new reference, secondary path and scales, weights kept."""
        self.frequency_hz = _finite('frequency_hz', frequency_hz, 1e-3)
        self._apply_frequency()

    def _apply_frequency(self):
        f = self.frequency_hz
        scales = np.ones(len(self.harmonics)) if self.schedule is None else self.schedule.scale(f)
        self.scales = tuple(float(s) for s in scales)
        corrections = (None if self.schedule is None or self.schedule.path_corrections is None
                       else self.schedule.path_correction(f))
        self._rotors, self._gains = self.linear_gains(f, self.scales, corrections)
        self._contribution = [complex(self.secondary_path(f * h) * (1.0 if corrections is None else corrections[i]) * r)
                              if f * h < 0.45 / self.dt_s else 0j
                              for i, (h, r) in enumerate(zip(self.harmonics, self._rotors))]
        self.effective_convergence_s = tuple(self.convergence_time_s(f, i) for i in range(len(self.harmonics)))
        # A harmonic the schedule drops fades out as when unlocked: its weights, adapted where it
        # ran, no longer match the path (held under the 5 s leak they made a tone worse than the
        # feedback alone: 0.9 % against 12.5 % on the stiffer plant at 57.2 Hz).
        self._keep = [1.0 - self.leak if scale > 0.0 else 1.0 - self._fade for scale in self.scales]

    def reset(self):
        """Zero the weights and the phase; back to the told frequency (or unlocked)."""
        self._weights = [0j] * len(self.harmonics)
        self._phasors = [1.0 + 0j] * len(self.harmonics)
        self._count = 0
        if self.tracker is not None:
            self.tracker.reset()
        self.frequency_hz = self._told_hz if self._told_hz is not None else math.nan
        if math.isfinite(self.frequency_hz):
            self._apply_frequency()
        else:
            self.scales = tuple(0.0 for _ in self.harmonics)
            self._rotors = [1.0 + 0j] * len(self.harmonics)
            self._gains = [0j] * len(self.harmonics)
            self._contribution = [0j] * len(self.harmonics)
            self._keep = [1.0 - self.leak] * len(self.harmonics)

    @property
    def weights(self):
        """Complex output phasor per harmonic, N."""
        return tuple(self._weights)

    @property
    def locked(self):
        """A frequency to run at: told, or the tracker locked."""
        return self.tracker.locked if self.tracker is not None else math.isfinite(self.frequency_hz)

    # -- per sample -------------------------------------------------------------------------------
    def step(self, accel_m_s2, stroke_m):
        """Feedforward force command, N (uses the acceleration as the error to cancel)."""
        weights, phasors = self._weights, self._phasors
        if self.tracker is not None:
            own = 0.0
            for i, phasor in enumerate(phasors):
                own += (self._contribution[i] * weights[i] * phasor).real
            estimate = self.tracker.update(accel_m_s2 - own)
            if not self.tracker.locked:
                keep = 1.0 - self._fade
                for i in range(len(weights)):
                    weights[i] *= keep
            elif not abs(estimate - self.frequency_hz) < 0.01:  # re-tune for 10 mHz (NaN: first lock)
                self.frequency_hz = estimate
                self._apply_frequency()
        keep = self._keep
        power = 0.0
        for i, phasor in enumerate(phasors):
            w = keep[i] * weights[i] - self._gains[i] * accel_m_s2 * phasor.conjugate()
            weights[i] = w
            power += w.real * w.real + w.imag * w.imag
        rms = math.sqrt(0.5 * power)
        if rms > self.max_rms_force_n:
            scale = self.max_rms_force_n / rms
            for i in range(len(weights)):
                weights[i] *= scale
        force = 0.0
        for i, phasor in enumerate(phasors):
            phasor *= self._rotors[i]
            phasors[i] = phasor
            force += (weights[i] * phasor).real
        self._count += 1
        if self._count == 4096:  # keep the rotating phasors on the unit circle
            self._count = 0
            for i, phasor in enumerate(phasors):
                phasors[i] = phasor / abs(phasor)
        return force

    def params(self):
        """Settings as a dict (names as in config/avc.yaml)."""
        return {'convergence_s': list(self.convergence_s), 'harmonics': list(self.harmonics)}


class CompositeController:
    """Feedback plus feedforward, ``F = feedback + feedforward``, sharing one thermal budget.

    The feedback's mean square and its cross term with the feedforward are tracked over
    ``budget_window_s`` (exponential averages, shorter than the thermal window so the budget reacts
    to a transient before the limiter would); the feedforward's RMS limit is set each sample to what remains
    of ``force_budget_rms_n``: ``ff_ms <= budget^2 - fb_ms - 2 <fb ff>``, so the sum stays under
    the thermal limit and the limiter never has to cut in (a limiter cutting under an adapting
    feedforward makes its weights wind up). Near a resonance the feedback's force is correlated
    with the feedforward's, hence the cross term. Where the feedback alone would need more than the
    budget (a tone on a resonance) it is scaled down to the budget: a gain that eases off smoothly
    instead of the limiter clipping the command, which drives the moving mass into its stops.

    Thermal window: the amplifier's limiter holds the RMS over a sliding ``thermal_window_s``, so a
    transient spent early (the feedforward converging) is still counted a second later. The
    composite keeps the same sliding sum of its own output squared and, once it passes
    ``thermal_soft`` of ``force_budget_rms_n`` squared times the window, eases its output gain down
    (over ~10 ms) so that the limiter need not clip.

    Stroke: a tone at a lightly damped mode moves the nose (and so the stroke) by millimetres; the
    linear design knows nothing of the end stops. The stroke's envelope (peak |stroke| decaying over
    ``budget_window_s``) above ``stroke_soft`` of ``stroke_limit_m`` scales the feedforward's budget
    down, to nothing at ``stroke_hard`` of it, so the feedforward backs off before the mass reaches
    its stops instead of driving it into them.

    Parameters
    ----------
    feedback : controller with state_space
    feedforward : ToneCanceller
    force_budget_rms_n : float
        RMS force both parts may use together, N (below the continuous rating, for margin).
    budget_window_s : float
        Averaging time of the feedback's mean square and the cross term, s.
    stroke_limit_m : float or None
        Usable half stroke, m (None: no stroke back-off).
    stroke_soft, stroke_hard : float
        Fractions of the stroke where the back-off starts and where it is complete.
    thermal_window_s : float or None
        Window of the limiter's RMS, s (None: no output easing).
    thermal_soft : float
        Fraction of the window's budget where the easing starts.
    """

    def __init__(self, feedback, feedforward, force_budget_rms_n, budget_window_s=0.2, stroke_limit_m=None,
                 stroke_soft=0.6, stroke_hard=0.85, thermal_window_s=None, thermal_soft=0.95):
        self.name = f'{feedback.name}_tone_ff'
        self.feedback = feedback
        self.feedforward = feedforward
        self.force_budget_rms_n = _finite('force_budget_rms_n', force_budget_rms_n, 0.0)
        self._budget_sq = self.force_budget_rms_n ** 2
        self.budget_window_s = _finite('budget_window_s', budget_window_s, 1e-6)
        self._beta = math.exp(-feedforward.dt_s / self.budget_window_s)
        self.stroke_limit_m = None if stroke_limit_m is None else _finite('stroke_limit_m', stroke_limit_m, 1e-9)
        if not 0.0 < stroke_soft < stroke_hard <= 1.0:
            raise ValueError(f'0 < stroke_soft < stroke_hard <= 1 expected, got {stroke_soft}, {stroke_hard}')
        self.stroke_soft, self.stroke_hard = float(stroke_soft), float(stroke_hard)
        dt = feedforward.dt_s
        self._window_n = None if thermal_window_s is None else max(1, int(round(thermal_window_s / dt)))
        self.thermal_soft = _finite('thermal_soft', thermal_soft, 0.0)
        self._ease = dt / 0.01
        self.reset()

    def reset(self):
        """Reset both parts and the feedback's mean square."""
        self.feedback.reset()
        self._restart()

    def observe(self, accel_m_s2, stroke_m):
        """While the coil is off: the feedback's estimates run if it has any (see VelocityFeedbackController)."""
        if hasattr(self.feedback, 'observe'):
            self.feedback.observe(accel_m_s2, stroke_m)

    def engage(self):
        """The coil comes on: the feedback's output restarts (its estimates kept), the feedforward from reset."""
        if hasattr(self.feedback, 'engage'):
            self.feedback.engage()
        else:
            self.feedback.reset()
        self._restart()

    def _restart(self):
        self.feedforward.reset()
        self._fb_ms = 0.0
        self._cross = 0.0
        self._stroke_envelope = 0.0
        self.output_gain = 1.0
        if self._window_n is not None:
            self._squares = [0.0] * self._window_n
            self._i = 0
            self._sum = 0.0
            self._window_budget = self._window_n * self._budget_sq

    def step(self, accel_m_s2, stroke_m):
        """Force command, N."""
        beta = self._beta
        fb = self.feedback.step(accel_m_s2, stroke_m)
        self._fb_ms = fb_ms = beta * self._fb_ms + (1.0 - beta) * fb * fb
        if fb_ms > self._budget_sq:
            fb *= math.sqrt(self._budget_sq / fb_ms)
        budget = math.sqrt(max(self._budget_sq - min(fb_ms, self._budget_sq) - 2.0 * self._cross, 0.0))
        if self.stroke_limit_m is not None:
            self._stroke_envelope = envelope = max(abs(stroke_m), beta * self._stroke_envelope)
            soft, hard = self.stroke_soft * self.stroke_limit_m, self.stroke_hard * self.stroke_limit_m
            if envelope > soft:
                budget *= max(0.0, (hard - envelope) / (hard - soft))
        self.feedforward.max_rms_force_n = budget
        ff = self.feedforward.step(accel_m_s2, stroke_m)
        self._cross = beta * self._cross + (1.0 - beta) * fb * ff
        if self._window_n is None:
            return fb + ff
        squares, i = self._squares, self._i
        rest = self._sum - squares[i]
        fraction = rest / self._window_budget
        target = 1.0 if fraction < self.thermal_soft else max(0.0, (1.0 - fraction) / (1.0 - self.thermal_soft))
        self.output_gain += self._ease * (target - self.output_gain)
        force = self.output_gain * (fb + ff)
        squares[i] = force * force
        self._sum = rest + squares[i]
        self._i = i + 1 if i + 1 < self._window_n else 0
        return force

    def set_gravity(self, gravity_axis_m_s2):
        """Gravity along the damper axis, m/s^2 (to the feedback, if it compensates it)."""
        if hasattr(self.feedback, 'set_gravity'):
            self.feedback.set_gravity(gravity_axis_m_s2)

    @property
    def spindle_frequency_hz(self):
        """The frequency the feedforward runs at (told or tracked), Hz; NaN while unlocked."""
        return self.feedforward.frequency_hz if self.feedforward.locked else math.nan

    def state_space(self, dt_s):
        """The feedback part (the feedforward's stability is checked over frequency by its schedule)."""
        return self.feedback.state_space(dt_s)

    def params(self):
        """Settings of both parts."""
        return {**self.feedback.params(), **self.feedforward.params(), 'force_budget_rms_n': self.force_budget_rms_n,
                'budget_window_s': self.budget_window_s}


CONTROLLER_KINDS = ('thesis_pp', 'velocity_fb', 'velocity_fb_tone_ff', 'thesis_pp_tone_ff')

_VELOCITY_OPTIONAL = ('accel_highpass_hz', 'centring_integral_n_m_s', 'integral_limit_n', 'warmup_s')


def build_controller(kind, gains, dt_s, secondary_path=None, spindle_frequency_hz=None, tracker=None,
                     stroke_limit_m=None, thermal_window_s=None):
    """A controller from its kind and a gains mapping (as in config/avc.yaml).

    Parameters
    ----------
    kind : str
        One of CONTROLLER_KINDS.
    gains : mapping
        ``thesis_pp``: kp_vib_kg, kp_pos_n_m; ``velocity_fb``: damping_n_s_m, centring_n_m,
        centring_damping_n_s_m, highpass_hz, stroke_rate_hz (optional accel_highpass_hz,
        centring_integral_n_m_s, integral_limit_n, warmup_s); ``*_tone_ff``: those of the feedback plus
        convergence_s, force_budget_rms_n, harmonics (optional budget_window_s, delay_factor, leakage_s).
    dt_s : float
    secondary_path : callable frequency_hz -> complex, needed for the feedforward.
    spindle_frequency_hz : float or None
        Spindle frequency told to the feedforward; None with a ``tracker``.
    tracker : SpindleTracker or None
        Estimates the spindle frequency from the accelerometer.
    stroke_limit_m : float or None
        Usable half stroke, for the feedforward's stroke back-off.
    thermal_window_s : float or None
        Window of the thermal limit, for the composite's output easing.
    """
    def need(*names):
        missing = [name for name in names if name not in gains]
        if missing:
            raise ValueError(f'controller {kind!r}: missing gain(s) {", ".join(missing)}')
        return [gains[name] for name in names]

    if kind not in CONTROLLER_KINDS:
        raise ValueError(f'controller kind: one of {CONTROLLER_KINDS} expected, got {kind!r}')
    if kind.startswith('thesis_pp'):
        feedback = ThesisController(*need('kp_vib_kg', 'kp_pos_n_m'))
    else:
        feedback = VelocityFeedbackController(*need('damping_n_s_m', 'centring_n_m', 'centring_damping_n_s_m',
                                                    'highpass_hz', 'stroke_rate_hz'), dt_s,
                                              **{name: gains[name] for name in _VELOCITY_OPTIONAL if name in gains})
    if not kind.endswith('_tone_ff'):
        return feedback
    if secondary_path is None or (spindle_frequency_hz is None and tracker is None):
        raise ValueError(f'controller {kind!r} needs the secondary path and the spindle frequency or a tracker')
    convergence, budget, harmonics = need('convergence_s', 'force_budget_rms_n', 'harmonics')
    feedforward = ToneCanceller(spindle_frequency_hz, secondary_path, convergence, budget, dt_s, tuple(harmonics),
                                gains.get('delay_factor', 15.0), gains.get('leakage_s'), tracker=tracker)
    return CompositeController(feedback, feedforward, budget, gains.get('budget_window_s', 0.2), stroke_limit_m,
                               thermal_window_s=thermal_window_s)
