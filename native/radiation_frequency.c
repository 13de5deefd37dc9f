/* The frequency radiation strategy (model.py Simulator): the paper's coefficients of eqs. 6-13
 * and exciting forces of eqs. 14-20 at the encounter frequency of one regular wave, looked up
 * at the instantaneous draught (model.c cat_lookup); both radiation_forms; start from the
 * linear frequency-domain solution.  The step, the ramp, the equations of motion and the
 * outputs are the kernel's (simulator.c).
 */
#include "loads.h"
#include "model.h"
#include "sea.h"
#include "section_values.h"
#include "simulator.h"
#include "validity.h"
#include "viscous.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* eq. (1): inertia part of -A xi'' and the equivalent stiffness at w_e (model.py) */
static void radiation_inertia_split(double M, double I55, double A33, double A35, double A53,
                                    double A55, double A33_0, double A35_0, double A55_0,
                                    double r[8]) {
    const double mu = 0.3;
    double m11 = M + A33_0, m22 = I55 + A55_0, lim, m12;
    if (m11 < mu * M) m11 = mu * M;
    if (m22 < mu * I55) m22 = mu * I55;
    lim = sqrt(0.8 * m11 * m22);
    m12 = (-lim <= A35_0 && A35_0 <= lim) ? A35_0 : copysign(lim, A35_0);
    r[0] = m11; r[1] = m12; r[2] = m12; r[3] = m22;
    r[4] = M + A33 - m11; r[5] = A35 - m12; r[6] = A53 - m12; r[7] = I55 + A55 - m22;
}

/* ------------------------------------------------------------------------------------------
 * Simulator (model.py Simulator)
 * ---------------------------------------------------------------------------------------- */
/* the steepness message of the regular wave (the sea's, sea_state.c), when k or zeta0 change */
static void sim_steepness(CatSimulator *s) {
    cat_waves_steepness(&s->sea, CAT_SEA_REGULAR, s->k, 0.0, s->hull.db->g, s->steepness,
                        sizeof s->steepness);
}

static int sim_prepare(CatSimulator *s, char *err) {              /* Simulator._prepare */
    if (cat_prepare(&s->hull, s->sea.frequency[0], s->st.ks.forward_speed, &s->tab, err) != 0)
        return -1;
    s->omega_e = s->tab.omega_e;
    s->k = s->tab.k;
    s->encounter_period = 2.0 * M_PI / s->tab.omega_e;
    sim_steepness(s);
    if (s->st.ks.ramp_duration < 0.0)    /* fixed by the first preparation (encounter period) */
        s->st.ks.ramp_duration = s->st.ramp_periods * s->encounter_period;
    s->ramp_end = s->st.start_from_linear ? 0.0 : s->st.ks.ramp_duration;
    cat_viscous_prepare(s);          /* hook: viscous cross-flow drag (default off) */
    {   /* the sectional values at rest (the loads: cat_sim_station_forces) */
        double yl[NY];
        cat_lookup_stations(&s->hull, &s->tab, 0.0, 0.0, 0.0, 0.0, yl, s->rest_station);
    }
    return 0;
}

static int sim_hull(CatSimulator *s, const CatDatabase *db, char *err) {
    if (s->have_hull) {
        cat_viscous_free(s); cat_tables_free(&s->tab); cat_hull_free(&s->hull);
        free(s->rest_station);
        s->rest_station = s->out_station = s->zeta = NULL;
        s->have_hull = 0;
    }
    if (cat_hull_init(&s->hull, db, s->st.sinkage, s->st.trim, err) != 0) return -1;
    s->hull.froude_krylov_form = s->st.froude_krylov_form;
    s->hull.excitation_form = s->st.excitation_form;
    s->hull.hull_interaction = s->st.hull_interaction;
    s->hull.radiation_speed_terms = s->st.radiation_speed_terms;
    s->rest_station = malloc((2 * (size_t)CAT_NSV + 1) * s->hull.n_x * sizeof(double));
    s->out_station = s->rest_station ? s->rest_station + (size_t)s->hull.n_x * CAT_NSV : NULL;
    s->zeta = s->out_station ? s->out_station + (size_t)s->hull.n_x * CAT_NSV : NULL;
    if (!s->rest_station || cat_tables_alloc(&s->tab, &s->hull) != 0
        || cat_viscous_alloc(s) != 0) {
        cat_tables_free(&s->tab);
        cat_hull_free(&s->hull);
        free(s->rest_station);
        s->rest_station = s->out_station = s->zeta = NULL;
        cat_fail(err, "out of memory");
        return -1;
    }
    s->have_hull = 1;
    return 0;
}

/* LinearSystem.response: H = Z^-1 F, Z = -w^2 (M + A) - i w B + C (complex 2x2) */
/* the linear frequency-domain system without the viscous drag: impedance
 * Z = -w^2 (M + A) - i w B + C (row-major, real and imaginary parts) and F = F_FK + F_D */
void cat_linear_system(const CatSimulator *s, double zr[4], double zi[4], double fr[2],
                       double fi[2]) {
    const double *L = s->tab.lin;
    double w = s->omega_e, w2 = w * w;
    zr[0] = -w2 * (s->hull.mass + L[0]) + L[8]; zr[1] = -w2 * L[1] + L[9];
    zr[2] = -w2 * L[2] + L[10]; zr[3] = -w2 * (s->hull.inertia + L[3]) + L[11];
    zi[0] = -w * L[4]; zi[1] = -w * L[5]; zi[2] = -w * L[6]; zi[3] = -w * L[7];
    fr[0] = L[12] + L[16]; fr[1] = L[14] + L[18]; fi[0] = L[13] + L[17]; fi[1] = L[15] + L[19];
}

/* H = Z^-1 F for a complex 2x2 Z (Cramer's rule) */
void cat_solve2(const double zr[4], const double zi[4], const double fr[2], const double fi[2],
                double Hr[2], double Hi[2]) {
    /* det = z00 z11 - z01 z10 */
    double dr = zr[0] * zr[3] - zi[0] * zi[3] - (zr[1] * zr[2] - zi[1] * zi[2]);
    double di = zr[0] * zi[3] + zi[0] * zr[3] - (zr[1] * zi[2] + zi[1] * zr[2]);
    double dd = dr * dr + di * di;
    /* H0 = (z11 f0 - z01 f1)/det, H1 = (z00 f1 - z10 f0)/det */
    double n0r = zr[3] * fr[0] - zi[3] * fi[0] - (zr[1] * fr[1] - zi[1] * fi[1]);
    double n0i = zr[3] * fi[0] + zi[3] * fr[0] - (zr[1] * fi[1] + zi[1] * fr[1]);
    double n1r = zr[0] * fr[1] - zi[0] * fi[1] - (zr[2] * fr[0] - zi[2] * fi[0]);
    double n1i = zr[0] * fi[1] + zi[0] * fr[1] - (zr[2] * fi[0] + zi[2] * fr[0]);
    Hr[0] = (n0r * dr + n0i * di) / dd; Hi[0] = (n0i * dr - n0r * di) / dd;
    Hr[1] = (n1r * dr + n1i * di) / dd; Hi[1] = (n1i * dr - n1r * di) / dd;
}

static void linear_response(const CatSimulator *s, double Hr[2], double Hi[2]) {
    double zr[4], zi[4], fr[2], fi[2];
    cat_linear_system(s, zr, zi, fr, fi);
    if (s->visc_linear) {    /* LinearSystem.response with B_V, C_V, F_V (viscous.c) */
        const double *L = s->tab.lin, w = s->omega_e;
        int j;
        for (j = 0; j < 4; j++) {
            zr[j] += s->visc_C[j];
            zi[j] = -w * (L[4 + j] + s->visc_B[j]);
        }
        for (j = 0; j < 2; j++) { fr[j] += s->visc_Fr[j]; fi[j] += s->visc_Fi[j]; }
    }
    cat_solve2(zr, zi, fr, fi, Hr, Hi);
}

static void init_from_linear(CatSimulator *s) {                 /* Simulator._init_from_linear */
    double Hr[2], Hi[2], er = cos(s->st.phase), ei = -sin(s->st.phase), w = s->omega_e;
    int j;
    linear_response(s, Hr, Hi);
    for (j = 0; j < 2; j++) {
        double hr = Hr[j] * s->sea.amplitude[0], hi = Hi[j] * s->sea.amplitude[0];
        double pr = hr * er - hi * ei, pi = hr * ei + hi * er;     /* H e */
        s->st.ks.y[j] = pr;
        s->st.ks.y[2 + j] = w * pi;                                  /* Re(-i w H e) */
    }
}

void cat_sim_free(CatSimulator *s) {
    if (s->have_hull) { cat_viscous_free(s); cat_tables_free(&s->tab); cat_hull_free(&s->hull); }
    free(s->rest_station);
    cat_waves_free(&s->sea);
    memset(s, 0, sizeof *s);
}

int cat_sim_sea_problem(const CatWaves *sea, char *err) {
    if (sea->n == 1) return 0;
    cat_fail(err, "radiation_model = 'frequency' takes one regular wave, not a sea of %d "
             "components: irregular seas need radiation_model = 'memory' (the "
             "frequency-domain coefficients hold for one encounter frequency only)", sea->n);
    return 1;
}

int cat_sim_init(CatSimulator *s, const CatDatabase *db, const CatSimState *params, char *err) {
    memset(s, 0, sizeof *s);
    s->st = *params;
    s->st.ks.layout = CAT_STATE_LAYOUT;
    s->st.ks.time = 0.0; s->st.phase = 0.0;
    s->st.ks.y[0] = s->st.ks.y[1] = s->st.ks.y[2] = s->st.ks.y[3] = 0.0;
    s->st.ks.ext3 = s->st.ks.ext5 = 0.0;
    s->st.ks.clamp_events = 0;
    s->st.ks.ramp_duration = -1.0;
    memset(s->st.ks.validity_active, 0, sizeof s->st.ks.validity_active);   /* no episode yet */
    memset(s->st.ks.validity_last, 0, sizeof s->st.ks.validity_last);
    /* the wave: a sea of one component (sea_state.c), its phase theta = st.phase at time */
    if (cat_regular_component(s->st.ks.wave_amplitude, s->st.ks.wave_frequency, &s->sea) != 0) {
        cat_fail(err, "out of memory");
        return -1;
    }
    s->st.phase = s->sea.phase[0];
    if (cat_sim_sea_problem(&s->sea, err) || sim_hull(s, db, err) != 0
        || sim_prepare(s, err) != 0) {
        cat_sim_free(s);
        return -1;
    }
    if (s->st.start_from_linear) init_from_linear(s);
    return 0;
}

int cat_sim_set_state(CatSimulator *s, const CatDatabase *db, const CatSimState *st, char *err) {
    int new_hull = !s->have_hull || st->sinkage != s->st.sinkage || st->trim != s->st.trim
                   || st->froude_krylov_form != s->st.froude_krylov_form
                   || st->excitation_form != s->st.excitation_form
                   || st->hull_interaction != s->st.hull_interaction
                   || st->radiation_speed_terms != s->st.radiation_speed_terms;
    int new_tab = new_hull || st->ks.wave_frequency != s->tab.wave_frequency
                  || st->ks.forward_speed != s->tab.forward_speed
                  || st->viscous_damping != s->st.viscous_damping
                  || st->viscous_damping_factor != s->st.viscous_damping_factor
                  || (st->viscous_damping && st->ks.wave_amplitude != s->st.ks.wave_amplitude);
    CatSimState old = s->st;
    s->st = *st;
    cat_waves_set_regular(&s->sea, st->ks.wave_amplitude, st->ks.wave_frequency);
    if (new_hull && sim_hull(s, db, err) != 0) { s->st = old; goto restore_sea; }
    if (new_tab) {
        if (sim_prepare(s, err) != 0) { s->st = old; goto restore_sea; }
    } else {
        s->ramp_end = s->st.start_from_linear ? 0.0 : s->st.ks.ramp_duration;
        sim_steepness(s);                /* the restored amplitude's */
    }
    return 0;
restore_sea:
    cat_waves_set_regular(&s->sea, s->st.ks.wave_amplitude, s->st.ks.wave_frequency);
    return -1;
}

/* the frequency strategy's part of a speed or wave change: the regular wave's frequency at a
 * new speed; the phase is a state (nothing to hold); the tables; a new amplitude: the viscous
 * drag's Lorentz linearisation (linear mode) depends on it */
static int speed_check(void *ctx, double U, char *err) {
    CatSimulator *s = ctx;
    return cat_check_frequency_and_speed(&s->hull, s->sea.frequency[0], U, err);
}

static int parameters_prepare(void *ctx, char *err) { return sim_prepare(ctx, err); }

static void amplitude_set(void *ctx, int changed) {
    CatSimulator *s = ctx;
    if (changed && s->visc_linear) cat_viscous_prepare(s);
    sim_steepness(s);
}

static const CatParameterStrategy FREQUENCY_PARAMETERS = {speed_check, NULL, parameters_prepare,
                                                          amplitude_set};

int cat_sim_set_forward_speed(CatSimulator *s, double U, char *err) {
    return cat_set_forward_speed(&FREQUENCY_PARAMETERS, s, &s->hull, &s->st.ks, U, err);
}

int cat_sim_set_wave(CatSimulator *s, double amplitude, double frequency, char *err) {
    return cat_set_wave(&FREQUENCY_PARAMETERS, s, &s->hull, &s->st.ks, &s->sea, 1, amplitude,
                        frequency, err);
}

static double sim_ramp(const CatSimulator *s, double t) {         /* R(t) of eq. (27) */
    return s->st.start_from_linear ? 1.0 : cat_ramp(t, s->st.ks.ramp_duration);
}

/* accelerations of eq. (1) at time t, wave phase theta (Simulator._rhs); f: the force terms */
static int rhs(CatSimulator *s, double t, double theta, const double *y, double acc[2],
               CatForces *f, char *err) {
    double y3 = y[0], y5 = y[1], v3 = y[2], v5 = y[3];
    double zr, a, b, h3, h5, ncl = 0, ncs = 0, fk3, fk5, fd3, fd5, M, I55, fv3 = 0.0, fv5 = 0.0;
    double m[4], k3 = 0, k5 = 0, r3, r5, det;
    double A33, A35, A53, A55, B33, B35, B53, B55, f3c, f3s, f5c, f5s, d3c, d3s, d5c, d5s;
    double A33_0, A35_0, A55_0;
    /* a non-finite stage (a diverging step) is not refused here: cat_lookup sends a NaN draught
     * to the bottom row and physical_range.c reports the sub-step's end, as in Python */
    if (t >= s->ramp_end) zr = s->sea.amplitude[0];
    else zr = s->sea.amplitude[0] * sim_ramp(s, t);
    a = zr * cos(theta);
    b = zr * sin(theta);
    if (s->st.mode == CAT_LINEAR) {
        const double *L = s->tab.lin;
        A33 = L[0]; A35 = L[1]; A53 = L[2]; A55 = L[3];
        B33 = L[4]; B35 = L[5]; B53 = L[6]; B55 = L[7];
        f3c = L[12]; f3s = L[13]; f5c = L[14]; f5s = L[15];
        d3c = L[16]; d3s = L[17]; d5c = L[18]; d5s = L[19];
        A33_0 = L[20]; A35_0 = L[21]; A55_0 = L[22];
        cat_hydrostatic_force(L + 8, NULL, 0.0, 0.0, y3, y5, &h3, &h5);
    } else {
        double yl[NY];
        if (f) {    /* the outputs: the sectional values kept for the loads (out_station) */
            cat_lookup_stations(&s->hull, &s->tab, y3, y5, a, b, yl, s->out_station);
            memcpy(s->out_y, yl, sizeof yl);
        } else {
            cat_lookup(&s->hull, &s->tab, y3, y5, a, b, yl);
        }
        A33 = yl[Y_A33]; A35 = yl[Y_A35]; A53 = yl[Y_A53]; A55 = yl[Y_A55];
        B33 = yl[Y_B33]; B35 = yl[Y_B35]; B53 = yl[Y_B53]; B55 = yl[Y_B55];
        f3c = yl[Y_F3FK_RE]; f3s = yl[Y_F3FK_IM]; f5c = yl[Y_F5FK_RE]; f5s = yl[Y_F5FK_IM];
        d3c = yl[Y_F3D_RE]; d3s = yl[Y_F3D_IM]; d5c = yl[Y_F5D_RE]; d5s = yl[Y_F5D_IM];
        A33_0 = yl[Y_A33_0]; A35_0 = yl[Y_A35_0]; A55_0 = yl[Y_A55_0];
        cat_hydrostatic_force(NULL, yl, s->tab.y_rest[Y_H3], s->tab.y_rest[Y_H5], y3, y5, &h3,
                              &h5);                                  /* eqs. (21)-(23) */
        ncl = yl[Y_NCLAMP]; ncs = yl[Y_NCLAMP_STATIC];
        if (ncl != 0.0) s->st.ks.clamp_events += (long)floor(ncl + 0.5);
    }
    fk3 = f3c * a + f3s * b;                                          /* eqs. (14)-(20) */
    fk5 = f5c * a + f5s * b;
    fd3 = d3c * a + d3s * b;
    fd5 = d5c * a + d5s * b;
    M = s->hull.mass;
    I55 = s->hull.inertia;
    if (s->st.radiation_form == CAT_STABILISED) {
        double r[8], w2 = s->omega_e * s->omega_e;
        radiation_inertia_split(M, I55, A33, A35, A53, A55, A33_0, A35_0, A55_0, r);
        m[0] = r[0]; m[1] = r[1]; m[2] = r[2]; m[3] = r[3];
        k3 = w2 * (r[4] * y3 + r[5] * y5);
        k5 = w2 * (r[6] * y3 + r[7] * y5);
    } else {
        m[0] = M + A33; m[1] = A35; m[2] = A53; m[3] = I55 + A55;
    }
    if (s->st.viscous_damping)      /* hook: viscous cross-flow drag (viscous.c) */
        cat_viscous_force(s, y5, v3, v5, a, b, &fv3, &fv5);
    r3 = fk3 + fd3 + h3 + s->st.ks.ext3 - B33 * v3 - B35 * v5 + k3 + fv3;  /* eq. (1) */
    r5 = fk5 + fd5 + h5 + s->st.ks.ext5 - B53 * v3 - B55 * v5 + k5 + fv5;
    if (cat_accelerations(m, r3, r5, &acc[0], &acc[1], &det)) {
        cat_fail(err, "singular or non-positive mass matrix at t = %.6g s (det = %.6g); "
                 "radiation_form = '%s'", t, det,
                 s->st.radiation_form == CAT_STABILISED ? "stabilised" : "paper");
        return -1;
    }
    if (f) {
        f->acc3 = acc[0]; f->acc5 = acc[1];
        f->fk3 = fk3; f->fd3 = fd3; f->h3 = h3; f->fk5 = fk5; f->fd5 = fd5; f->h5 = h5;
        f->fv3 = fv3; f->fv5 = fv5;
        f->rad3 = -((m[0] - M) * acc[0] + m[1] * acc[1] + B33 * v3 + B35 * v5) + k3;
        f->rad5 = -(m[2] * acc[0] + (m[3] - I55) * acc[1] + B53 * v3 + B55 * v5) + k5;
        f->ncl = floor(ncl + 0.5); f->ncs = floor(ncs + 0.5);
        f->ramp = s->sea.amplitude[0] > 0 ? zr / s->sea.amplitude[0] : sim_ramp(s, t);
    }
    return 0;
}

/* ---------------------------------------------------------------- the kernel's strategy */
/* the wave's phase at t inside the step from ks.time (the sea's theta, t_ref = ks.time) */
static double phase_at(const CatSimulator *s, double t) {
    double th;
    cat_waves_theta(1, &s->omega_e, s->st.ks.time, &s->st.phase, t, &th);
    return th;
}

/* and at the step's end, dt after ks.time (the phase the commit keeps) */
static double phase_after(const CatSimulator *s, double dt) {
    double th;
    cat_waves_theta(1, &s->omega_e, 0.0, &s->st.phase, dt, &th);
    return th;
}

/* the time vector cs = R a (cos theta, sin theta) of the one component at t, phase th */
static void time_vector(const CatSimulator *s, double t, double th, double cs[2]) {
    double zr = s->sea.amplitude[0] * sim_ramp(s, t);
    cs[0] = zr * cos(th);
    cs[1] = zr * sin(th);
}

static int stage(void *ctx, int k, int i, double h, double t, const double y[4], double acc[2],
                 char *err) {
    CatSimulator *s = ctx;
    return rhs(s, t, phase_at(s, t), y, acc, NULL, err);
}

/* the regular wave at the stations at zeta_t, zeta_phase (the sea's elevation, with the tables'
 * cos kx, sin kx: -sin(k x) cs_1 = sin(k x) (-cs_1) to the bit) */
static const double *station_elevation(void *ctx) {
    CatSimulator *s = ctx;
    double cs[2];
    int i;
    time_vector(s, s->zeta_t, s->zeta_phase, cs);
    cs[1] = -cs[1];
    for (i = 0; i < s->hull.n_x; i++)
        s->zeta[i] = cat_waves_elevation_rows(1, s->tab.c + i, s->tab.s + i, cs);
    return s->zeta;
}

/* ValidityMonitor._wave_terms: the regular wave at the step end (its elevation at the stations
 * made only when a check reaches them) */
static void validity_wave(void *ctx, double t, double dt, CatValidityWave *w) {
    CatSimulator *s = ctx;
    s->zeta_t = t;
    s->zeta_phase = phase_after(s, dt);
    w->hull = &s->hull;
    w->zr = s->sea.amplitude[0] * sim_ramp(s, t);
    w->zeta = NULL;
    w->stations = station_elevation;
    w->ctx = s;
    w->encounter_period = s->encounter_period;
    w->linear = s->st.mode == CAT_LINEAR;
    w->steepness = s->steepness[0] ? s->steepness : NULL;
}

static void commit(void *ctx, double dt) {
    CatSimulator *s = ctx;
    s->st.phase = phase_after(s, dt);
}

static const CatStrategy FREQUENCY = {NULL, stage, NULL, NULL, validity_wave, commit, 0};

/* Simulator.step: the kernel's RK4 (simulator.c) on this strategy */
int cat_sim_step(CatSimulator *s, double dt, char *err) {
    const CatStep p = {&s->hull, 0, NULL, s->st.ks.ext3, s->st.ks.ext5, s->st.ks.forward_speed,
                       s->st.max_step_fraction, s->st.max_step_fraction * s->encounter_period,
                       s->sea.amplitude[0], s->st.validity, s->st.ks.validity_active,
                       s->st.ks.validity_last, s->validity_messages, &s->n_validity_messages};
    return cat_step(&FREQUENCY, s, &p, s->st.ks.y, &s->st.ks.time, dt, err);
}

/* named outputs at the current state (Simulator.outputs) */
int cat_sim_outputs(CatSimulator *s, double o[N_OUTPUTS], char *err) {
    double acc[2], cs[2];
    CatForces f;
    CatWaveOutputs w;
    if (rhs(s, s->st.ks.time, s->st.phase, s->st.ks.y, acc, &f, err)) return -1;
    time_vector(s, s->st.ks.time, s->st.phase, cs);
    w.zeta_cg = cat_waves_elevation(1, &s->k, cs, 0.0);
    w.zeta_bow = cat_waves_elevation(1, &s->k, cs, s->hull.x_bow);
    w.zeta_point = cat_waves_elevation(1, &s->k, cs, s->st.point_x);
    w.omega_e = s->omega_e;
    w.k = s->k;
    w.dropped = 0.0;                     /* one regular wave: nothing dropped */
    cat_outputs(o, s->st.ks.time, s->st.ks.y, &f, s->st.ks.ext3, s->st.ks.ext5, s->hull.x_bow,
                s->st.point_x, &w);
    return 0;
}

/* the per-station sectional values at the current state (cat_lookup_stations: station[n_x *
 * CAT_NSV]; linear mode: at rest, where the linear model's coefficients are) and the wave's
 * a = R zeta0 cos(theta), b = R zeta0 sin(theta) that multiply the exciting-force values */
void cat_sim_station_values(CatSimulator *s, double *station, double *a, double *b) {
    double cs[2], yl[NY];
    time_vector(s, s->st.ks.time, s->st.phase, cs);
    *a = cs[0];
    *b = cs[1];
    if (s->st.mode == CAT_LINEAR)
        cat_lookup_stations(&s->hull, &s->tab, 0.0, 0.0, 0.0, 0.0, yl, station);
    else
        cat_lookup_stations(&s->hull, &s->tab, s->st.ks.y[0], s->st.ks.y[1], *a, *b, yl, station);
}

/* Simulator.station_forces (fmu_src/model.py, docs/loads.md s. 6): every part's per-station
 * densities at the current state (loads.h), from the sectional values of the lookup (at the
 * draught of eq. 3 in quasi-non-linear mode, at rest in linear mode), wave = R zeta0
 * e^{-i(kx + theta)}, eta = xi3 - x xi5:
 *   Froude-Krylov q = Re[f_FK wave], mu = Re[i k m_FK wave] ("complete")
 *   diffraction q = Re[f_D wave] (x w0/w_e for "wave_frequency"), G = Re[(U/(i w_e)) f_D wave]
 *     ("paper" only)
 *   hydrostatic (QNL) q = n rho g [S(d_s) - S(d_rest) + (M1' - z_G S') xi5^2/2], mu =
 *     -n rho g (M1 - z_G S) xi5; (linear) q = -n rho g Bw eta, mu the same at rest
 *   radiation (section_densities.radiation): "paper" f = -a33 Vdot - b33 V~, G = U (a33 V~ -
 *     (b33/w_e^2) Vdot), V~ = xi3' - x xi5' - (U/w_e^2) xi5''; "stabilised" the density of the
 *     harmonic motion plus -a33 (E3 - x E5), E = xi'' + w_e^2 xi (the clipped inertia's force
 *     spread uniformly); Gerritsma-Beukelman G = U a33 V
 *   viscous q = -(c/w) |v_r| v_r (linear mode: -(b_eq/w) v_r)
 * 0, or -1 with the message */
int cat_sim_station_forces(CatSimulator *s, const double *accelerations, CatStationForces *f,
                           char *err) {
    const CatHull *h = &s->hull;
    const CatDatabase *db = h->db;
    const double *x = h->x, *y = s->st.ks.y;
    int nx = h->n_x, i, linear = s->st.mode == CAT_LINEAR;
    int gb = h->radiation_speed_terms == CAT_RS_GERRITSMA_BEUKELMAN;
    double y3 = y[0], y5 = y[1], v3 = y[2], v5 = y[3], acc[2], a, b, yl[NY], *sv, *s0;
    double U = s->st.ks.forward_speed, w = s->omega_e, w2 = w * w, k = s->k, th = s->st.phase;
    double rgn = db->rho * db->g * db->n_hulls, zg = db->vcg, zr, A[7], c3 = 0.0, c5 = 0.0;
    double cth, sth;
    double dscale = h->excitation_form == CAT_EXC_WAVE_FREQUENCY ? s->sea.frequency[0] / w
                                                                 : 1.0;
    CatForces d;
    if (f->n_x != nx) {
        cat_fail(err, "station forces of %d stations, the hull has %d", f->n_x, nx);
        return -1;
    }
    if (accelerations) {            /* those of the outputs at this state */
        acc[0] = accelerations[0];
        acc[1] = accelerations[1];
    } else {  /* the accelerations at the state (the outputs' rhs; its clamp count not again) */
        long events = s->st.ks.clamp_events;
        int r = rhs(s, s->st.ks.time, th, y, acc, &d, err);
        s->st.ks.clamp_events = events;
        if (r) return -1;
    }
    f->a3 = acc[0];
    f->a5 = acc[1];
    sv = s->out_station;     /* QNL: filled by the outputs' lookup, or by the one below */
    s0 = s->rest_station;                              /* at rest (sim_prepare) */
    zr = s->sea.amplitude[0] * sim_ramp(s, s->st.ks.time);
    a = zr * cos(th);
    b = zr * sin(th);
    cth = cos(th);
    sth = sin(th);
    if (linear) {
        const double *L = s->tab.lin;
        A[0] = L[0]; A[1] = L[1]; A[2] = L[2]; A[3] = L[3]; A[4] = L[20]; A[5] = L[21];
        A[6] = L[22];
    } else {
        if (accelerations) memcpy(yl, s->out_y, sizeof yl);      /* the outputs' lookup */
        else cat_lookup_stations(&s->hull, &s->tab, y3, y5, a, b, yl, sv);
        A[0] = yl[Y_A33]; A[1] = yl[Y_A35]; A[2] = yl[Y_A53]; A[3] = yl[Y_A55];
        A[4] = yl[Y_A33_0]; A[5] = yl[Y_A35_0]; A[6] = yl[Y_A55_0];
    }
    if (s->st.radiation_form == CAT_STABILISED) {    /* the inertia the split clipped */
        double r[8], M = h->mass, I55 = h->inertia, e3 = acc[0] + w2 * y3, e5 = acc[1] + w2 * y5;
        double d11, d12, d22;
        radiation_inertia_split(M, I55, A[0], A[1], A[2], A[3], A[4], A[5], A[6], r);
        d11 = r[0] == M + A[4] ? 0.0 : r[0] - M - A[4];
        d12 = r[1] == A[5] ? 0.0 : r[1] - A[5];
        d22 = r[3] == I55 + A[6] ? 0.0 : r[3] - I55 - A[6];
        if (d11 != 0.0 || d12 != 0.0 || d22 != 0.0) {
            double wt = 0.0, wx = 0.0, f3 = -(d11 * e3 + d12 * e5), f5 = -(d12 * e3 + d22 * e5);
            for (i = 0; i < nx; i++) { wt += h->w[i]; wx += h->w[i] * x[i]; }
            c3 = f3 / wt;
            c5 = (f5 + f3 * wx / wt) / wt;
        }
    }
    memset(f->q, 0, 4 * (size_t)CAT_N_PARTS * nx * sizeof(double));
    for (i = 0; i < nx; i++) {
        const double *o = (linear ? s0 : sv) + (size_t)i * CAT_NSV, *o0 = s0 + (size_t)i * CAT_NSV;
        /* wave = zr e^{-i(kx + theta)}: cos, sin(kx) of the tables, (cos, sin) theta */
        double wr = zr * (s->tab.c[i] * cth - s->tab.s[i] * sth);
        double wi = -zr * (s->tab.s[i] * cth + s->tab.c[i] * sth);
        double e = i == 0 ? -1.0 : (i == nx - 1 ? 1.0 : 0.0), a33 = o[CAT_SV_A], b33 = o[CAT_SV_B];
        double V, Vd, pitch, a3 = acc[0], a5 = acc[1], qr, Gr, hr, hi;
        /* Froude-Krylov: Re[f wave], Re[i k m wave] = -k m Im[wave] */
        f->q[CAT_PART_FROUDE_KRYLOV * nx + i] = o[CAT_SV_FK] * wr;
        if (h->froude_krylov_form == CAT_FK_COMPLETE)
            f->m[CAT_PART_FROUDE_KRYLOV * nx + i] = -(k * o[CAT_SV_FKM]) * wi;
        /* diffraction: h = f_D wave; G = Re[(U/(i w)) h] = (U/w) Im h */
        hr = o[CAT_SV_FDRE] * wr - o[CAT_SV_FDIM] * wi;
        hi = o[CAT_SV_FDRE] * wi + o[CAT_SV_FDIM] * wr;
        f->q[CAT_PART_DIFFRACTION * nx + i] = dscale * hr;
        if (h->excitation_form == CAT_EXC_PAPER) {
            double G = (U / w) * hi;
            f->G[CAT_PART_DIFFRACTION * nx + i] = G;
            f->m[CAT_PART_DIFFRACTION * nx + i] = G;
            f->P[CAT_PART_DIFFRACTION * nx + i] = e * G;
        }
        /* hydrostatic */
        if (linear) {
            double dr = h->d_rest[i];
            size_t il = (size_t)i * h->n_lv, jf = (size_t)i * h->n_fine;
            double Bw = cat_interp_clipped(h->levels, h->Bw_levels + il, h->n_lv, dr);
            double S = cat_interp_clipped(h->fine, h->S_fine + jf, h->n_fine, dr);
            double M1 = cat_interp_clipped(h->fine, h->M1_fine + jf, h->n_fine, dr);
            f->q[CAT_PART_HYDROSTATIC * nx + i] = -rgn * Bw * (y3 - x[i] * y5);
            f->m[CAT_PART_HYDROSTATIC * nx + i] = -rgn * (M1 - zg * S) * y5;
        } else {
            f->q[CAT_PART_HYDROSTATIC * nx + i] =
                rgn * (o[CAT_SV_S] + 0.5 * (o[CAT_SV_M1P] - zg * o[CAT_SV_SP]) * y5 * y5)
                - rgn * o0[CAT_SV_S];
            f->m[CAT_PART_HYDROSTATIC * nx + i] = -rgn * (o[CAT_SV_M1] - zg * o[CAT_SV_S]) * y5;
        }
        /* radiation (section_densities.radiation) */
        if (s->st.radiation_form == CAT_STABILISED) {
            pitch = y5;
            a3 = -w2 * y3;
            a5 = -w2 * y5;
        } else {
            pitch = -acc[1] / w2;
        }
        V = v3 - x[i] * v5 + U * pitch;
        Vd = a3 - x[i] * a5 + U * v5;
        qr = -a33 * Vd - b33 * V;
        Gr = gb ? U * (a33 * V) : U * (a33 * V - (b33 / (w * w)) * Vd);
        if (s->st.radiation_form == CAT_STABILISED) {
            qr = qr + -a33 * ((acc[0] + w2 * y3) - x[i] * (acc[1] + w2 * y5)) + c3;
            f->m[CAT_PART_RADIATION * nx + i] = c5 + Gr;
        } else {
            f->m[CAT_PART_RADIATION * nx + i] = Gr;
        }
        f->q[CAT_PART_RADIATION * nx + i] = qr;
        f->G[CAT_PART_RADIATION * nx + i] = Gr;
        f->P[CAT_PART_RADIATION * nx + i] = e * Gr;
    }
    if (s->st.viscous_damping)
        cat_viscous_station_loads(s, y5, v3, v5, a, b, f->q + (size_t)CAT_PART_VISCOUS * nx);
    return 0;
}
