/* The one time-domain kernel (simulator.h): ramp, equations of motion, RK4 step, outputs. */
#include "simulator.h"
#include "sea.h"

#include <math.h>
#include <stdio.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

double cat_ramp(double t, double duration) {                          /* eq. (27) */
    if (!(duration > 0.0) || t >= duration) return 1.0;
    if (t <= 0.0) return 0.0;
    return 0.5 * (1.0 - cos(M_PI * t / duration));
}

void cat_outputs(double o[N_OUTPUTS], double time, const double y[4], const CatForces *f,
                 double ext3, double ext5, double x_bow, double point_x,
                 const CatWaveOutputs *w) {
    double y3 = y[0], y5 = y[1], v3 = y[2], v5 = y[3], a3 = f->acc3, a5 = f->acc5;
    int p;
    o[O_TIME] = time;
    o[O_HEAVE] = y3; o[O_PITCH] = y5; o[O_HEAVE_VELOCITY] = v3; o[O_PITCH_VELOCITY] = v5;
    o[O_HEAVE_ACCELERATION] = a3; o[O_PITCH_ACCELERATION] = a5;
    o[O_HEAVE_FORCE_FROUDE_KRYLOV] = f->fk3; o[O_HEAVE_FORCE_DIFFRACTION] = f->fd3;
    o[O_HEAVE_FORCE_HYDROSTATIC] = f->h3; o[O_HEAVE_FORCE_EXTERNAL] = ext3;
    o[O_HEAVE_FORCE_RADIATION] = f->rad3; o[O_HEAVE_FORCE_VISCOUS] = f->fv3;
    o[O_PITCH_MOMENT_FROUDE_KRYLOV] = f->fk5; o[O_PITCH_MOMENT_DIFFRACTION] = f->fd5;
    o[O_PITCH_MOMENT_HYDROSTATIC] = f->h5; o[O_PITCH_MOMENT_EXTERNAL] = ext5;
    o[O_PITCH_MOMENT_RADIATION] = f->rad5; o[O_PITCH_MOMENT_VISCOUS] = f->fv5;
    o[O_CLAMPED_SECTIONS] = f->ncl; o[O_CLAMPED_SECTIONS_STATIC] = f->ncs;
    o[O_RAMP] = f->ramp;
    o[O_WAVE_ELEVATION_CG] = w->zeta_cg;
    for (p = 0; p < 2; p++) {             /* bow (x = x_bow), user point (x = point_x) */
        double xp = p == 0 ? x_bow : point_x, zeta = p == 0 ? w->zeta_bow : w->zeta_point;
        int base = p == 0 ? O_BOW_VERTICAL_DISPLACEMENT : O_POINT_VERTICAL_DISPLACEMENT;
        o[base] = y3 - xp * y5;
        o[base + 1] = v3 - xp * v5;
        o[base + 2] = a3 - xp * a5;
        o[base + 3] = zeta - (y3 - xp * y5);
    }
    o[O_POINT_WAVE_ELEVATION] = w->zeta_point;
    o[O_ENCOUNTER_FREQUENCY] = w->omega_e;
    o[O_WAVENUMBER] = w->k;
    o[O_DROPPED_WAVE_ENERGY_FRACTION] = w->dropped;
    for (p = O_VERTICAL_SHEAR_FORCE; p <= O_WET_DECK_CLEARANCE_POINT; p++)
        o[p] = NAN;              /* the loads: loads.c cat_time_loads_outputs fills them */
}

int cat_step(const CatStrategy *S, void *ctx, const CatStep *p, double y[4], double *time,
             double dt, char *err) {
    double t0 = *time, y3 = y[0], y5 = y[1], v3 = y[2], v5 = y[3], h, lo, hi;
    int n, i, whole = CAT_RANGE_DRY | CAT_RANGE_SUBMERGED;
    CatPhysicalRange rng;
    char r[40];
    if (!isfinite(dt)) {
        cat_repr(dt, r, sizeof r);
        cat_fail(err, "dt = %s is not finite; dt must be a finite number in s", r);
        return -1;
    }
    if (!(dt > 0)) {
        cat_repr(dt, r, sizeof r);
        cat_fail(err, "dt = %s s must be positive; allowed range (0, inf) s", r);
        return -1;
    }
    *p->n_validity_messages = 0;
    n = (int)ceil(dt / p->hmax - 1e-9);
    if (n < 1) n = 1;
    h = dt / n;
    if (S->begin) S->begin(ctx, h);
    /* the physically possible range (physical_range.c), at the end of every sub-step */
    cat_range_init(&rng, p->hull, p->memory, p->ext3, p->ext5, p->forward_speed,
                   p->max_step_fraction, t0);
    if (p->memory_speed_terms) rng.memory_speed_terms = p->memory_speed_terms;
    cat_range_band(&rng, p->zeta_max, &lo, &hi);
    for (i = 0; i < n; i++) {            /* classical RK4 on the motion */
        double t = t0 + i * h, hh = 0.5 * h, h6, a[4][2], ys[4];
        double t_end = !S->exact_end ? t + h : (i == n - 1 ? t0 + dt : t0 + (i + 1) * h);
        double q3, q5, s3, s5, w3, w5;
        ys[0] = y3; ys[1] = y5; ys[2] = v3; ys[3] = v5;
        if (S->stage(ctx, 0, i, h, t, ys, a[0], err)) return -1;
        ys[0] = y3 + hh * v3; ys[1] = y5 + hh * v5;
        ys[2] = q3 = v3 + hh * a[0][0]; ys[3] = q5 = v5 + hh * a[0][1];
        if (S->stage(ctx, 1, i, h, t + hh, ys, a[1], err)) return -1;
        ys[0] = y3 + hh * q3; ys[1] = y5 + hh * q5;
        ys[2] = s3 = v3 + hh * a[1][0]; ys[3] = s5 = v5 + hh * a[1][1];
        if (S->stage(ctx, 2, i, h, t + hh, ys, a[2], err)) return -1;
        ys[0] = y3 + h * s3; ys[1] = y5 + h * s5;
        ys[2] = w3 = v3 + h * a[2][0]; ys[3] = w5 = v5 + h * a[2][1];
        if (S->stage(ctx, 3, i, h, t_end, ys, a[3], err)) return -1;
        h6 = h / 6.0;
        y3 += h6 * (v3 + 2.0 * (q3 + s3) + w3);
        y5 += h6 * (v5 + 2.0 * (q5 + s5) + w5);
        v3 += h6 * (a[0][0] + 2.0 * (a[1][0] + a[2][0]) + a[3][0]);
        v5 += h6 * (a[0][1] + 2.0 * (a[1][1] + a[2][1]) + a[3][1]);
        if (S->substep_end) S->substep_end(ctx);
        if (cat_range_inside(lo, hi, y3, y5, v3, v5)) whole = 0;
        else {
            double te = S->exact_end ? t_end : t0 + (i + 1) * h;
            int f = cat_range_substep(&rng, y3, y5, v3, v5, te, p->zeta_max, err);
            if (f < 0) return -1;                   /* not committed */
            whole &= f;
        }
    }
    if (S->states_check && S->states_check(ctx, &rng, t0 + dt, err)) return -1;
    if (whole) return cat_range_whole_step(&rng, whole, y3, y5, t0 + dt, err);
    if (p->validity != CAT_VALIDITY_IGNORE) {  /* hook: validity checks (validity.c) */
        CatValidityWave w;
        S->validity_wave(ctx, t0 + dt, dt, &w);
        if (cat_validity_episodes(&w, p->validity, p->validity_active, p->validity_last, y3, y5,
                                  t0 + dt, p->validity_messages, p->n_validity_messages, err))
            return -1;                              /* not committed */
    }
    y[0] = y3; y[1] = y5; y[2] = v3; y[3] = v5;
    *time = t0 + dt;
    if (S->commit) S->commit(ctx, dt);
    return 0;
}

int cat_set_forward_speed(const CatParameterStrategy *S, void *ctx, const CatHull *hull,
                          CatKernelState *ks, double U, char *err) {
    double uhi, old = ks->forward_speed;
    char r[40];
    if (!isfinite(U)) {
        cat_repr(U, r, sizeof r);
        cat_fail(err, "forward_speed = %s is not finite; forward_speed must be a finite number "
                 "in m/s", r);
        return -1;
    }
    if (U == old) return 0;
    uhi = cat_forward_speed_max(hull->db, 0.0);
    if (!(0.0 <= U && U <= uhi * (1 + 1e-9))) {
        cat_fail(err, "forward_speed = %.6g m/s is outside the allowed range [0, %.6g] m/s", U,
                 uhi);
        return -1;
    }
    if (S->speed_check && S->speed_check(ctx, U, err)) return -1;
    if (S->hold_phases) S->hold_phases(ctx);
    ks->forward_speed = U;
    if (S->prepare(ctx, err) != 0) {         /* rolled back: the old speed's tables */
        char e2[CAT_ERRLEN];
        ks->forward_speed = old;
        S->prepare(ctx, e2);
        return -1;
    }
    return 0;
}

int cat_set_wave(const CatParameterStrategy *S, void *ctx, const CatHull *hull,
                 CatKernelState *ks, CatWaves *sea, int regular, double amplitude,
                 double frequency, char *err) {
    double old = ks->wave_frequency;
    int changed = amplitude != ks->wave_amplitude;
    if (!regular) return 0;
    ks->wave_amplitude = amplitude;
    cat_waves_set_regular(sea, amplitude, old);
    if (S->amplitude_set) S->amplitude_set(ctx, changed);
    if (frequency == old) return 0;
    if (cat_check_frequency_and_speed(hull, frequency, ks->forward_speed, err)) return -1;
    if (S->hold_phases) S->hold_phases(ctx);
    ks->wave_frequency = frequency;
    cat_waves_set_regular(sea, amplitude, frequency);
    if (S->prepare(ctx, err) != 0) {         /* rolled back: the old frequency's tables */
        char e2[CAT_ERRLEN];
        ks->wave_frequency = old;
        cat_waves_set_regular(sea, amplitude, old);
        S->prepare(ctx, e2);
        return -1;
    }
    return 0;
}

int cat_kernel_state_problem(const CatKernelState *k, const char *who, char *why, size_t n) {
    const double dyn[] = {k->time, k->y[0], k->y[1], k->y[2], k->y[3], k->ext3, k->ext5,
                          k->ramp_duration, k->forward_speed, k->wave_amplitude,
                          k->wave_frequency};
    char r[40];
    int i;
    if (k->layout != CAT_STATE_LAYOUT) {
        snprintf(why, n, "stored %s state is in layout %d, not layout %d of this FMU (the "
                 "kernel's part written once, issue 19; the memory states per pole and input "
                 "signal): a state of another build", who, k->layout, CAT_STATE_LAYOUT);
        return 1;
    }
    for (i = 0; i < (int)(sizeof dyn / sizeof dyn[0]); i++)
        if (!isfinite(dyn[i])) {
            cat_repr(dyn[i], r, sizeof r);
            snprintf(why, n, "stored %s state has a value that is not finite (%s)", who, r);
            return 1;
        }
    if (k->time < 0 || k->ramp_duration < 0 || k->clamp_events < 0 || k->forward_speed < 0) {
        snprintf(why, n, "stored %s state has a negative time, speed, ramp or count", who);
        return 1;
    }
    for (i = 0; i < N_VC; i++)
        if ((k->validity_active[i] != 0 && k->validity_active[i] != 1)
            || !isfinite(k->validity_last[i])) {
            snprintf(why, n, "stored validity episode %d is invalid", i);
            return 1;
        }
    return 0;
}
