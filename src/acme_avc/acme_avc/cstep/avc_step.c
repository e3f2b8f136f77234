/* See avc_step.h. Each function mirrors a Python method (named in its comment); keep them in step. */
#include <math.h>

#include "avc_step.h"

/* CPython's complex arithmetic (_Py_c_prod, _Py_c_quot by a real, c_powu): a real operand is (r, 0). */
static avc_cpx cmul(avc_cpx a, avc_cpx b)
{
    avc_cpx r = {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
    return r;
}

static avc_cpx cmulr(avc_cpx a, double r)
{
    avc_cpx b = {r, 0.0};
    return cmul(a, b);
}

static avc_cpx csub(avc_cpx a, avc_cpx b)
{
    avc_cpx r = {a.re - b.re, a.im - b.im};
    return r;
}

static avc_cpx cadd(avc_cpx a, avc_cpx b)
{
    avc_cpx r = {a.re + b.re, a.im + b.im};
    return r;
}

static avc_cpx conj_(avc_cpx a)
{
    avc_cpx r = {a.re, -a.im};
    return r;
}

static avc_cpx cdivr(avc_cpx a, double r)
{
    double ratio = 0.0 / r, denom = r + 0.0 * ratio;
    avc_cpx q = {(a.re + a.im * ratio) / denom, (a.im - a.re * ratio) / denom};
    return q;
}

static avc_cpx cpowu(avc_cpx x, long n)
{
    avc_cpx r = {1.0, 0.0}, p = x;
    long mask = 1;
    while (mask > 0 && n >= mask) {
        if (n & mask)
            r = cmul(r, p);
        mask <<= 1;
        p = cmul(p, p);
    }
    return r;
}

/* cmath.exp of the purely imaginary -2j*pi*x*...: CPython's product chain leaves a zero real part. */
static avc_cpx expj(double phase)
{
    avc_cpx r = {1.0 * cos(phase), 1.0 * sin(phase)};
    return r;
}

static double pymin(double a, double b) { return b < a ? b : a; }
static double pymax(double a, double b) { return b > a ? b : a; }

/* -- feedback ------------------------------------------------------------------------------- */

/* VelocityFeedbackController._estimate */
static void velocity_estimate(avc_feedback *f, double accel, double stroke)
{
    double y;
    if (!f->s_prev_set) {
        f->s_prev = stroke;
        f->a_prev = accel;
        f->s_prev_set = 1;
    }
    if (f->hp != 0.0) {
        f->y = y = f->hp * (f->y + accel - f->a_prev);
        f->a_prev = accel;
    } else {
        y = accel;
    }
    f->v = f->alpha * f->v + f->dt * y;
    f->s_rate = f->beta * f->s_rate + f->g * (stroke - f->s_prev);
    f->s_prev = stroke;
}

/* ThesisController.step, VelocityFeedbackController.step */
static double feedback_step(avc_feedback *f, double accel, double stroke)
{
    double force;
    if (f->kind == AVC_FB_THESIS)
        return f->kp_vib * accel + f->kp_pos * (f->x_ref - stroke);
    velocity_estimate(f, accel, stroke);
    force = f->damping * f->v - f->centring * stroke - f->centring_damping * f->s_rate;
    if (f->ki != 0.0) {
        double limit = f->integral_limit / f->ki;
        f->integral = pymin(pymax(f->integral + f->dt * stroke, -limit), limit);
        force -= f->ki * f->integral;
    }
    if (f->ramp < 1.0) {
        f->ramp = pymin(1.0, f->ramp + f->warmup_step);
        force *= f->ramp;
    }
    return force + f->gravity_force;
}

/* -- spindle tracker ------------------------------------------------------------------------ */

/* SpindleTracker._set */
void avc_tracker_set(avc_tracker *t, double frequency_hz)
{
    t->frequency_hz = pymin(pymax(frequency_hz, t->band_lo), t->band_hi);
    t->rotor = expj(-2.0 * M_PI * t->frequency_hz * t->dt);
}

/* SpindleTracker._track */
static void tracker_track(avc_controller *c, double sample)
{
    avc_tracker *t = &c->tone.tracker;
    avc_cpx lp = {t->lp, 0.0}, z, sample_c = {sample, 0.0};
    double level;
    int64_t k;
    t->oscillator = cmul(t->oscillator, t->rotor);
    t->count += 1;
    if (t->count == 4096) {
        t->count = 0;
        t->oscillator = cdivr(t->oscillator, hypot(t->oscillator.re, t->oscillator.im));
    }
    t->z1 = cadd(t->z1, cmul(lp, csub(cmul(sample_c, t->oscillator), t->z1)));
    t->z2 = cadd(t->z2, cmul(lp, csub(t->z1, t->z2)));
    t->since_fll += 1;
    if (t->since_fll < t->fll_every)
        return;
    t->since_fll = 0;
    z = t->z2;
    if (t->settle > 0) {
        t->settle -= t->fll_every;
        return;
    }
    level = hypot(z.re, z.im);
    t->history[t->history_len++] = z;
    if (t->history_len > t->baseline) {
        avc_cpx old = t->history[0];
        for (k = 1; k < t->history_len; k++)
            t->history[k - 1] = t->history[k];
        t->history_len -= 1;
        if (level > 0.0 && (old.re != 0.0 || old.im != 0.0)) {
            double span_s = (double)(t->baseline * t->fll_every) * t->dt;
            avc_cpx rotation = cmul(z, conj_(old));
            double error_hz = atan2(rotation.im, rotation.re) / (2.0 * M_PI * span_s);
            avc_cpx turn;
            avc_tracker_set(t, t->frequency_hz + t->fll_gain * error_hz);
            turn = expj(-2.0 * M_PI * t->fll_gain * error_hz * (double)t->fll_every * t->dt);
            for (k = 0; k < t->history_len; k++)
                t->history[k] = cmul(t->history[k], cpowu(turn, (long)(t->history_len - k)));
        }
    }
    t->lock_level = pymax(t->lock_level * (1.0 - (double)t->fll_every * t->dt / 2.0), level);
    if (level < t->unlock_fraction * t->lock_level) {
        t->quiet += t->fll_every;
        if (t->quiet >= t->unlock_samples) {
            t->locked = 0;
            t->frequency_hz = NAN;
            c->event(c->handle, AVC_EVENT_UNLOCK);
        }
    } else {
        t->quiet = 0;
    }
}

/* SpindleTracker.update */
static double tracker_update(avc_controller *c, double sample)
{
    avc_tracker *t = &c->tone.tracker;
    t->buffer[t->i] = sample;
    t->i = t->i + 1 < t->n ? t->i + 1 : 0;
    if (t->filled < t->n)
        t->filled += 1;
    t->since_hop += 1;
    if (t->since_hop >= (t->locked ? 5 * t->hop : t->hop) && t->filled == t->n) {
        t->since_hop = 0;
        c->event(c->handle, AVC_EVENT_ACQUIRE);
    }
    if (t->locked)
        tracker_track(c, sample);
    return t->frequency_hz;
}

/* -- feedforward ---------------------------------------------------------------------------- */

/* _Py_c_quot */
static avc_cpx cquot(avc_cpx a, avc_cpx b)
{
    double abs_re = b.re < 0 ? -b.re : b.re, abs_im = b.im < 0 ? -b.im : b.im;
    avc_cpx r = {0.0, 0.0};
    if (abs_re >= abs_im) {
        if (abs_re != 0.0) {
            double ratio = b.im / b.re, denom = b.re + b.im * ratio;
            r.re = (a.re + a.im * ratio) / denom;
            r.im = (a.im - a.re * ratio) / denom;
        }
    } else if (abs_im >= abs_re) {
        double ratio = b.re / b.im, denom = b.re * ratio + b.im;
        r.re = (a.re * ratio + a.im) / denom;
        r.im = (a.im * ratio - a.re) / denom;
    } else {
        r.re = r.im = NAN;
    }
    return r;
}

/* numpy.interp at one point (left and right: the end values) */
static double interp(double x, const double *xp, const double *fp, int64_t n)
{
    int64_t lo = 0, hi = n - 1;
    double slope, r;
    if (isnan(x))
        return x;
    if (x < xp[0])
        return fp[0];
    if (x > xp[n - 1])
        return fp[n - 1];
    while (hi - lo > 1) {                      /* xp[lo] <= x, and x < xp[hi] or hi == n - 1 */
        int64_t mid = lo + (hi - lo) / 2;
        if (xp[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    if (xp[hi] <= x)
        lo = hi;
    if (lo == n - 1 || xp[lo] == x)
        return fp[lo];
    slope = (fp[lo + 1] - fp[lo]) / (xp[lo + 1] - xp[lo]);
    r = slope * (x - xp[lo]) + fp[lo];
    if (isnan(r)) {
        r = slope * (x - xp[lo + 1]) + fp[lo + 1];
        if (isnan(r) && fp[lo] == fp[lo + 1])
            r = fp[lo];
    }
    return r;
}

/* numpy.searchsorted(a, x) (side left): the first index whose value is >= x */
static int64_t searchsorted(const double *a, int64_t n, double x)
{
    int64_t lo = 0, hi = n;
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (a[mid] < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* ToneCanceller._apply_frequency with linear_gains, convergence_time_s, SecondaryPath.__call__ and
   .group_delay_s, FeedforwardSchedule.scale and .path_correction */
void avc_tone_retune(avc_tone *t)
{
    const avc_tone_tables *T = &t->tables;
    double f = t->frequency_hz, dt = T->dt, x = 0.0;
    int64_t j, i_scale_lo = 0, i_scale_hi = 0, i_corr = 0, in_grid = 0, H = t->harmonics;
    if (T->has_schedule) {
        int64_t n = T->schedule_n;
        in_grid = T->schedule_f[0] <= f && f <= T->schedule_f[n - 1];
        if (in_grid) {
            int64_t i = searchsorted(T->schedule_f, n, f);
            i_scale_lo = i - 1 > 0 ? i - 1 : 0;
            i_scale_hi = i < n - 1 ? i : n - 1;
            i_corr = i < 1 ? 1 : i;
            i_corr = i_corr < n - 1 ? i_corr : n - 1;
            x = (f - T->schedule_f[i_corr - 1]) / (T->schedule_f[i_corr] - T->schedule_f[i_corr - 1]);
        }
    }
    for (j = 0; j < H; j++) {
        double scale = 1.0, fh = f * (double)T->h[j], tau, numerator;
        avc_cpx correction = {1.0, 0.0}, path, rotor;
        if (T->has_schedule) {
            scale = 0.0;
            if (in_grid) {
                double a = T->scales[i_scale_lo * H + j], b = T->scales[i_scale_hi * H + j];
                scale = a <= b ? a : b;
            }
        }
        if (T->has_corrections && in_grid) {
            double lo = T->log_magnitude[(i_corr - 1) * H + j];
            double magnitude = exp(lo + x * (T->log_magnitude[i_corr * H + j] - lo));
            double phase = T->phase[(i_corr - 1) * H + j] + x * T->phase_step[(i_corr - 1) * H + j];
            correction.re = magnitude * cos(phase);
            correction.im = magnitude * sin(phase);
        }
        t->scales[j] = scale;
        rotor = expj(2.0 * M_PI * fh * dt);
        tau = pymax(T->convergence_s[j], T->delay_factor * fabs(interp(fh, T->path_f, T->path_group_delay, T->path_n)));
        path.re = interp(fh, T->path_f, T->path_re, T->path_n);
        path.im = interp(fh, T->path_f, T->path_im, T->path_n);
        path = cmul(path, correction);
        t->rotors[j] = rotor;
        if (fh < 0.45 / dt) {
            avc_cpx num;
            numerator = scale * 2.0 * (dt / tau);
            num.re = numerator;
            num.im = 0.0;
            t->gains[j] = cquot(num, cmul(path, rotor));
            t->contribution[j] = cmul(path, rotor);
        } else {
            t->gains[j].re = t->gains[j].im = 0.0;
            t->contribution[j].re = t->contribution[j].im = 0.0;
        }
        t->keep[j] = scale > 0.0 ? 1.0 - t->leak : 1.0 - t->fade;
    }
}

/* ToneCanceller.step */
static double tone_step(avc_controller *c, double accel)
{
    avc_tone *t = &c->tone;
    int64_t i, n = t->harmonics;
    double power = 0.0, rms, force = 0.0;
    if (t->has_tracker) {
        double own = 0.0, estimate;
        for (i = 0; i < n; i++)
            own += cmul(cmul(t->contribution[i], t->weights[i]), t->phasors[i]).re;
        estimate = tracker_update(c, accel - own);
        if (!t->tracker.locked) {
            double keep = 1.0 - t->fade;
            for (i = 0; i < n; i++)
                t->weights[i] = cmulr(t->weights[i], keep);
        } else if (!(fabs(estimate - t->frequency_hz) < 0.01)) {
            t->frequency_hz = estimate;
            if (t->tables.present)
                avc_tone_retune(t);
            else
                c->event(c->handle, AVC_EVENT_RETUNE);
        }
    }
    for (i = 0; i < n; i++) {
        avc_cpx w = csub(cmulr(t->weights[i], t->keep[i]), cmul(cmulr(t->gains[i], accel), conj_(t->phasors[i])));
        t->weights[i] = w;
        power += w.re * w.re + w.im * w.im;
    }
    rms = sqrt(0.5 * power);
    if (rms > t->max_rms) {
        double scale = t->max_rms / rms;
        for (i = 0; i < n; i++)
            t->weights[i] = cmulr(t->weights[i], scale);
    }
    for (i = 0; i < n; i++) {
        avc_cpx phasor = cmul(t->phasors[i], t->rotors[i]);
        t->phasors[i] = phasor;
        force += cmul(t->weights[i], phasor).re;
    }
    t->count += 1;
    if (t->count == 4096) {
        t->count = 0;
        for (i = 0; i < n; i++)
            t->phasors[i] = cdivr(t->phasors[i], hypot(t->phasors[i].re, t->phasors[i].im));
    }
    return force;
}

/* -- the controller ------------------------------------------------------------------------- */

/* CompositeController.step (or the feedback's alone) */
double avc_controller_step(avc_controller *c, double accel, double stroke)
{
    avc_composite *k = &c->comp;
    double beta, fb, fb_ms, budget, ff, rest, fraction, target, force;
    int64_t i;
    if (!k->present)
        return feedback_step(&c->fb, accel, stroke);
    beta = k->beta;
    fb = feedback_step(&c->fb, accel, stroke);
    k->fb_ms = fb_ms = beta * k->fb_ms + (1.0 - beta) * fb * fb;
    if (fb_ms > k->budget_sq)
        fb *= sqrt(k->budget_sq / fb_ms);
    budget = sqrt(pymax(k->budget_sq - pymin(fb_ms, k->budget_sq) - 2.0 * k->cross, 0.0));
    if (k->has_stroke_limit) {
        double envelope, soft, hard;
        k->stroke_envelope = envelope = pymax(fabs(stroke), beta * k->stroke_envelope);
        soft = k->stroke_soft * k->stroke_limit;
        hard = k->stroke_hard * k->stroke_limit;
        if (envelope > soft)
            budget *= pymax(0.0, (hard - envelope) / (hard - soft));
    }
    c->tone.max_rms = budget;
    ff = tone_step(c, accel);
    k->cross = beta * k->cross + (1.0 - beta) * fb * ff;
    if (!k->window_n)
        return fb + ff;
    i = k->i;
    rest = k->sum - k->squares[i];
    fraction = rest / k->window_budget;
    target = fraction < k->thermal_soft ? 1.0 : pymax(0.0, (1.0 - fraction) / (1.0 - k->thermal_soft));
    k->output_gain += k->ease * (target - k->output_gain);
    force = k->output_gain * (fb + ff);
    k->squares[i] = force * force;
    k->sum = rest + k->squares[i];
    k->i = i + 1 < k->window_n ? i + 1 : 0;
    return force;
}

/* CompositeController.observe, VelocityFeedbackController.observe */
void avc_controller_observe(avc_controller *c, double accel, double stroke)
{
    if (c->fb.kind == AVC_FB_VELOCITY)
        velocity_estimate(&c->fb, accel, stroke);
}

/* -- supervisor ----------------------------------------------------------------------------- */

/* Supervisor.trip (the first reason is kept) */
static void supervisor_trip(avc_supervisor *s, int64_t reason, int64_t count, double value)
{
    if (s->reason == AVC_TRIP_NONE) {
        s->reason = reason;
        s->reason_count = count;
        s->reason_value = value;
    }
    if (s->state != AVC_TRIPPED)
        s->state = AVC_RAMPING_OFF;
}

/* Supervisor.update */
double avc_supervisor_update(avc_supervisor *s, double accel, int at_stop, int fresh, int overrun)
{
    if (s->state == AVC_ENGAGED || s->state == AVC_RAMPING_IN) {
        /* _check_sensor */
        if (!fresh || (s->has_last && accel == s->last_accel)) {
            s->same += 1;
            if (s->same >= s->stale_samples)
                supervisor_trip(s, AVC_TRIP_STALE, s->same, 0.0);
        } else {
            s->same = 0;
        }
        s->last_accel = accel;
        s->has_last = 1;
        /* _check_growth */
        s->sum_sq += accel * accel;
        s->n += 1;
        if (s->n >= s->window) {
            double rms = sqrt(s->sum_sq / (double)s->n);
            s->sum_sq = 0.0;
            s->n = 0;
            if (rms > s->accel_rms_limit)
                supervisor_trip(s, AVC_TRIP_RMS_LIMIT, 0, rms);
            if (s->has_prev && rms > s->growth_floor && rms > s->growth_ratio * s->prev_rms) {
                s->growth += 1;
                if (s->growth >= s->growth_windows)
                    supervisor_trip(s, AVC_TRIP_GROWTH, s->growth, rms);
            } else {
                s->growth = 0;
            }
            s->prev_rms = rms;
            s->has_prev = 1;
        }
        if (at_stop && !s->was_at_stop) {
            s->stop_hits[1] += 1;
            if (s->stop_hits[0] + s->stop_hits[1] > s->stop_hits_per_s)
                supervisor_trip(s, AVC_TRIP_STOPS, s->stop_hits[0] + s->stop_hits[1], 0.0);
        }
        if (overrun) {
            s->overruns[1] += 1;
            if (s->overruns[0] + s->overruns[1] > s->overruns_per_s)
                supervisor_trip(s, AVC_TRIP_OVERRUNS, s->overruns[0] + s->overruns[1], 0.0);
        }
    }
    s->was_at_stop = at_stop ? 1 : 0;
    s->tick += 1;
    if (s->tick >= s->second) {
        s->tick = 0;
        s->stop_hits[0] = s->stop_hits[1];
        s->stop_hits[1] = 0;
        s->overruns[0] = s->overruns[1];
        s->overruns[1] = 0;
    }
    /* _ramp */
    if (s->state == AVC_RAMPING_IN) {
        s->gain = pymin(1.0, s->gain + s->ramp_step);
        if (s->gain >= 1.0)
            s->state = AVC_ENGAGED;
    } else if (s->state == AVC_RAMPING_OFF) {
        s->gain = pymax(0.0, s->gain - s->ramp_step);
        if (s->gain <= 0.0)
            s->state = s->reason != AVC_TRIP_NONE ? AVC_TRIPPED : AVC_OFF;
    }
    return s->gain;
}

/* -- one period ----------------------------------------------------------------------------- */

/* ControlLoop.step between reading the sensors and applying the command: the controller observes
   while the supervisor is off or tripped, is engaged (in Python) when it comes on, then steps; the
   command scaled by the supervisor's gain. */
double avc_control(avc_controller *c, avc_supervisor *s, double accel, double stroke, int at_stop, int fresh,
                   int overrun)
{
    double command = 0.0;
    if (s->state == AVC_OFF || s->state == AVC_TRIPPED) {
        c->idle = 1;
        avc_controller_observe(c, accel, stroke);
    } else {
        if (c->idle) {
            c->event(c->handle, AVC_EVENT_ENGAGE);
            c->idle = 0;
        }
        command = avc_controller_step(c, accel, stroke);
    }
    return command * avc_supervisor_update(s, accel, at_stop, fresh, overrun);
}
