/* The per-sample arithmetic of the AVC controllers and supervisor in C (acme_avc.compiled).

   The Python classes (acme_avc.controllers, .spindle, .supervisor) are the reference: every
   operation here is theirs, in their order, so the outputs are the same to the last bit. What
   happens rarely stays in Python and is reached through `event`: the tracker's spectrum
   (acquisition, numpy's FFT), the tracker unlocking, a re-tune of the feedforward on a secondary
   path that is not a SecondaryPath table (on one, avc_tone_retune does it here). Complex numbers are pairs of doubles multiplied as CPython does
   (no C99 complex: its division and special-value rules differ). SI units. */
#ifndef ACME_AVC_STEP_H
#define ACME_AVC_STEP_H

#include <stdint.h>

#define AVC_MAX_HARMONICS 8
#define AVC_MAX_HISTORY 16

typedef struct { double re, im; } avc_cpx;

enum { AVC_FB_THESIS = 1, AVC_FB_VELOCITY = 2 };
enum { AVC_EVENT_ACQUIRE = 1, AVC_EVENT_RETUNE = 2, AVC_EVENT_UNLOCK = 3, AVC_EVENT_ENGAGE = 4 };
enum { AVC_OFF = 0, AVC_RAMPING_IN = 1, AVC_ENGAGED = 2, AVC_RAMPING_OFF = 3, AVC_TRIPPED = 4 };
enum { AVC_TRIP_NONE = 0, AVC_TRIP_STOPS = 1, AVC_TRIP_OVERRUNS = 2, AVC_TRIP_STALE = 3, AVC_TRIP_RMS_LIMIT = 4,
       AVC_TRIP_GROWTH = 5, AVC_TRIP_OTHER = 6 };

typedef struct {
    int64_t kind;
    double kp_vib, kp_pos, x_ref;                                  /* ThesisController */
    double damping, centring, centring_damping, dt, ki, integral_limit, warmup_step, gravity_force;
    double alpha, beta, g, hp;
    int64_t has_warmup;
    double v, s_prev, s_rate, y, a_prev, integral, ramp;           /* VelocityFeedbackController state */
    int64_t s_prev_set;
} avc_feedback;

typedef struct {
    double *buffer;                                                /* the Python tracker's numpy buffer */
    int64_t n, i, filled, since_hop, hop;
    int64_t locked;
    double frequency_hz, dt, band_lo, band_hi, lp, fll_gain, unlock_fraction, lock_level;
    avc_cpx rotor, oscillator, z1, z2;
    avc_cpx history[AVC_MAX_HISTORY];
    int64_t history_len, baseline, since_fll, fll_every, settle, quiet, unlock_samples, count;
} avc_tracker;

/* What a re-tune reads (ToneCanceller._apply_frequency): the SecondaryPath table, the FeedforwardSchedule. */
typedef struct {
    int64_t present;                                               /* 0: re-tuned in Python (another path) */
    const double *path_f, *path_re, *path_im, *path_group_delay;
    int64_t path_n;
    int64_t has_schedule, has_corrections, schedule_n;
    const double *schedule_f, *scales, *log_magnitude, *phase, *phase_step;  /* (schedule_n, harmonics) */
    int64_t h[AVC_MAX_HARMONICS];
    double convergence_s[AVC_MAX_HARMONICS];
    double delay_factor, dt;
} avc_tone_tables;

typedef struct {
    int64_t harmonics, has_tracker, count;
    double leak, fade, max_rms, frequency_hz;
    avc_cpx weights[AVC_MAX_HARMONICS], phasors[AVC_MAX_HARMONICS], rotors[AVC_MAX_HARMONICS];
    avc_cpx gains[AVC_MAX_HARMONICS], contribution[AVC_MAX_HARMONICS];
    double keep[AVC_MAX_HARMONICS], scales[AVC_MAX_HARMONICS];
    avc_tone_tables tables;
    avc_tracker tracker;
} avc_tone;

typedef struct {
    int64_t present, has_stroke_limit, window_n, i;               /* window_n 0: no thermal easing */
    double budget_sq, beta, stroke_limit, stroke_soft, stroke_hard, thermal_soft, ease;
    double fb_ms, cross, stroke_envelope, output_gain, sum, window_budget;
    double *squares;
} avc_composite;

typedef struct {
    avc_feedback fb;
    avc_tone tone;
    avc_composite comp;
    int64_t idle;                                                  /* ControlLoop._idle */
    void (*event)(void *handle, int code);
    void *handle;
} avc_controller;

typedef struct {
    double ramp_step, growth_ratio, growth_floor, accel_rms_limit;
    int64_t window, second, growth_windows, stop_hits_per_s, stale_samples, overruns_per_s;
    int64_t state;
    double gain;
    int64_t reason, reason_count;                                  /* the first trip, kept */
    double reason_value;
    double sum_sq, prev_rms, last_accel;
    int64_t n, has_prev, growth, has_last, same, was_at_stop, tick;
    int64_t stop_hits[2], overruns[2];
} avc_supervisor;

double avc_controller_step(avc_controller *c, double accel, double stroke);
void avc_controller_observe(avc_controller *c, double accel, double stroke);
double avc_supervisor_update(avc_supervisor *s, double accel, int at_stop, int fresh, int overrun);
void avc_tracker_set(avc_tracker *t, double frequency_hz);
void avc_tone_retune(avc_tone *t);
double avc_control(avc_controller *c, avc_supervisor *s, double accel, double stroke, int at_stop, int fresh,
                   int overrun);

#endif
