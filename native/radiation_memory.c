/* The memory radiation strategy (fmu_src/sea_simulator.py SeaSimulator; sea.h): heave-pitch with
 * memory-effect (Cummins) radiation in a regular or irregular head sea; the kernel's RK4
 * (simulator.c) on the motion, the exponential RK4 on the memory states in the same stages.
 *
 *   W = xi3' - x xi5',  V = W + U xi5,  P = a_inf V + mu,  f = -(d/dt - U d/dx) P  (per station)
 *   x_k' = p_k x_k + W,  r = Re sum rho_k x_k,  mu = Re sum m_k x_k          (memory states)
 *
 * memory_speed_terms (fmu_src/memory_speed.py, CatSeaParams): the memory input is
 * W + s U xi5 (s = 1 for "stf", else 0: the U xi5 momentum is then a_inf U xi5) and the
 * convected momentum P_c = a_inf V + mu ("stf", "convected") or a_inf V ("infinite_frequency").
 *
 * The a_inf V' part is on the left-hand side (M + A_inf).  Linear: every coefficient at the
 * at-rest draught; quasi-non-linear: a_inf, rho, m at the instantaneous draught d = d_rest +
 * zeta - (xi3 - x xi5) of every station (zeta the summed elevation; the level the sea's
 * exciting forces found there, sea_excitation.c), the hydrostatic force from model.c's static
 * lookup.  Per stage one pass over the stations, each a few dot products over the states.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sea.h"
#include "simulator.h"
#include "physical_range.h"
#include "step_rule.h"
#include "validity.h"
#include "viscous.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ------------------------------------------------------------------ memory read-out tables */
/* The memory states per distinct pole and input signal (issue 21): every station's memory input
 * is V_i = (xi3' + s U xi5) - x_i xi5', a combination of two global signals, so the states of
 * station i and pole p are X_ip = Y_a,p - x_i Y_b,p with Y_a' = p Y_a + (xi3' + s U xi5),
 * Y_b' = p Y_b + xi5' (exact: the ODE is linear and the read-outs rho, m multiply X outside it).
 * The poles: the union over the stations of the fit's poles (they differ at a few stations)
 * whose read-out is not zero at every level; a station's read-out row holds, per union pole, the
 * sum of its states' read-outs at that pole (0 where it has none).  Rows (station, level) of
 * (a_inf, rho[P], m[P]) (re, im), then the slopes to the next level
 * (SeaSimulator._radiation_tables). */
static int union_poles(CatSea *s, const CatMemoryFit *mf, int nx, int nl, int ns, int *map) {
    int i, c, g, j, P = 0;
    for (i = 0; i < nx; i++)
        for (c = 0; c < ns; c++) {
            double pr = mf->pole_re[i * ns + c], pi = mf->pole_im[i * ns + c];
            int used = 0;
            for (j = 0; j < nl && !used; j++) {
                size_t q = ((size_t)i * nl + j) * ns + c;
                used = mf->rho_re[q] != 0.0 || mf->rho_im[q] != 0.0 || mf->m_re[q] != 0.0
                       || mf->m_im[q] != 0.0;
            }
            map[i * ns + c] = -1;
            if (!used) continue;                /* contributes nothing to any read-out */
            for (g = 0; g < P; g++)
                if (s->pole_re[g] == pr && s->pole_im[g] == pi) break;
            if (g == P) { s->pole_re[P] = pr; s->pole_im[P] = pi; P++; }
            map[i * ns + c] = g;
        }
    return P;
}

static int radiation_tables(CatSea *s, char *err) {
    const CatDatabase *db = s->db;
    const CatMemoryFit *mf = &db->memory_fit[s->p.hull_interaction];   /* full or none */
    int nx = db->n_x, nl = s->nlev, nsf = mf->states, i, j, c, P, *map;
    size_t w;
    s->pole_re = malloc(((size_t)nx * nsf + 1) * sizeof(double));
    s->pole_im = malloc(((size_t)nx * nsf + 1) * sizeof(double));
    map = malloc(((size_t)nx * nsf + 1) * sizeof(int));
    if (!s->pole_re || !s->pole_im || !map) {
        free(map);
        cat_fail(err, "out of memory");
        return -1;
    }
    P = union_poles(s, mf, nx, nl, nsf, map);
    s->ns = P;
    s->nr = 1 + 2 * P;
    w = 2 * (size_t)s->nr;                          /* (re, im) per entry */
    s->rad = calloc((size_t)nx * nl * 2 * w, sizeof(double));
    s->rad_rest = calloc((size_t)nx * w, sizeof(double));
    if (!s->rad || !s->rad_rest) {
        free(map);
        cat_fail(err, "out of memory");
        return -1;
    }
    for (i = 0; i < nx; i++)
        for (j = 0; j < nl; j++) {
            double *r = s->rad + ((size_t)i * nl + j) * 2 * w;
            size_t q = ((size_t)i * nl + j) * nsf;
            r[0] = mf->a_inf[i * nl + j];
            r[1] = 0.0;
            for (c = 0; c < nsf; c++) {
                int g = map[i * nsf + c];
                if (g < 0) continue;
                r[2 + 2 * g] += mf->rho_re[q + c];
                r[3 + 2 * g] += mf->rho_im[q + c];
                r[2 + 2 * P + 2 * g] += mf->m_re[q + c];
                r[3 + 2 * P + 2 * g] += mf->m_im[q + c];
            }
        }
    free(map);
    for (i = 0; i < nx; i++)
        for (j = 0; j < nl - 1; j++) {
            double *r = s->rad + ((size_t)i * nl + j) * 2 * w, *r1 = r + 2 * w;
            size_t c2;
            for (c2 = 0; c2 < w; c2++) r[w + c2] = r1[c2] - r[c2];
        }
    for (i = 0; i < nx; i++) {                      /* _rad_rest: at the at-rest draught */
        int jj;
        double t;
        const double *r;
        size_t c2;
        cat_sea_level_index(s, s->hull.d_rest[i], &jj, &t);
        r = s->rad + ((size_t)i * nl + jj) * 2 * w;
        for (c2 = 0; c2 < w; c2++) s->rad_rest[i * w + c2] = r[c2] + t * r[w + c2];
    }
    return 0;
}

/* linear mode: the at-rest read-outs summed over the stations once (rest_sums), as five vectors
 * over the 2P states (Y_a, Y_b) of every pole ((re, im) interleaved), so that X_i = Y_a - x_i Y_b
 * is never formed: w rho X = [w rho; -w x rho] . Y, w x rho X = [w x rho; -w x^2 rho] . Y,
 * w m X = [w m; -w x m] . Y and the two ends of [P_c]_L m_e = m(x_L) -
 * m(x_0) and x m_e: [m_e; -(x m)_e] . Y, [(x m)_e; -(x^2 m)_e] . Y (issue 21: one pass of five
 * dot products per stage instead of eight and two station read-outs); the sums of a_inf */
static int rest_sums(CatSea *s, char *err) {
    int nx = s->hull.n_x, P = s->ns, nr2 = 2 * s->nr, i, g;
    const double *x = s->hull.x;
    size_t v = 4 * (size_t)P;                      /* one vector: 2P states (re, im) */
    s->lin = calloc(5 * (v > 0 ? v : 1), sizeof(double));
    if (!s->lin) { cat_fail(err, "out of memory"); return -1; }
    s->A_rest[0] = s->A_rest[1] = s->A_rest[2] = 0.0;
    for (i = 0; i < nx; i++) {
        const double *q = s->rad_rest + (size_t)i * nr2, *rho = q + 2, *mm = q + 2 + 2 * P;
        double w = s->wb[i], wx = w * x[i], wxx = s->wxx[i];
        double e = (i == nx - 1) - (i == 0);       /* the ends: [.]_L (0 if nx = 1) */
        double *L = s->lin;
        s->A_rest[0] += w * q[0];
        s->A_rest[1] += w * x[i] * q[0];
        s->A_rest[2] += wxx * q[0];
        for (g = 0; g < 2 * P; g++) {
            L[g] += w * rho[g];                    /* Y_a half: [0, 2P) */
            L[2 * P + g] -= wx * rho[g];           /* Y_b half: [2P, 4P) */
            L[v + g] += wx * rho[g];
            L[v + 2 * P + g] -= wxx * rho[g];
            L[2 * v + g] += w * mm[g];
            L[2 * v + 2 * P + g] -= wx * mm[g];
            if (e != 0.0) {
                L[3 * v + g] += e * mm[g];
                L[3 * v + 2 * P + g] -= e * x[i] * mm[g];
                L[4 * v + g] += e * x[i] * mm[g];
                L[4 * v + 2 * P + g] -= e * (x[i] * x[i]) * mm[g];
            }
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ per forward speed */
static void free_speed(CatSea *s) {
    free(s->k); free(s->wave); free(s->Y_rest); free(s->Y_lin); free(s->axis);
    s->axis = NULL;
    s->k = s->we = s->amp2 = s->uq = s->Ec = s->Es = s->wave = s->Y_rest = s->Y_lin = NULL;
    free(s->drag_c);
    s->drag_c = s->drag_ze = s->drag_W = NULL;
    if (s->have_stat) { cat_tables_free(&s->stat); s->have_stat = 0; }
}

static int prepare_speed(CatSea *s, char *err) {
    s->cs_valid = 0;                                 /* the time vectors change */
    s->zb_valid = 0;                                 /* and the bound of zeta (omega_e) */
    s->rot_dt = 0.0;                                 /* and their rotation (omega_e) */
    const CatDatabase *db = s->db;
    const CatWaves *sea = &s->sea;
    double U = s->st.ks.forward_speed, lo, hi, flo, fhi;
    int n = sea->n, nx = db->n_x, i, j, bad = 0, first = -1;
    cat_wave_frequency_range(db, U, &lo, &hi);
    for (j = 0; j < n; j++)
        if (cat_sea_outside(s, lo, hi, j)) {
            if (first < 0) first = j;
            bad++;
        }
    if (bad && (s->p.sea_state == CAT_SEA_REGULAR || s->p.sea_state == CAT_SEA_TABLE)) {
        double wmx = sea->frequency[0];
        for (j = 1; j < n; j++) if (sea->frequency[j] > wmx) wmx = sea->frequency[j];
        cat_fail(err, "forward_speed = %.6g m/s: %d wave component(s) lie outside the database "
                 "range [%.6g, %.6g] rad/s (e.g. %.6g rad/s); the allowed forward_speed range "
                 "is [0, %.6g] m/s", U, bad, lo, hi, sea->frequency[first],
                 cat_forward_speed_max(db, wmx));
        return -1;
    }
    if (cat_sea_excitation_tables(s, lo, hi, err) != 0) return -1;
    if (s->p.viscous_damping) {  /* hook: CrossFlowDrag (sea_options): c, W = (cw, sw) rows */
        if (!s->drag_c) {
            s->drag_c = malloc((size_t)nx * (2 + 2 * n) * sizeof(double));
            if (!s->drag_c) { cat_fail(err, "out of memory"); return -1; }
            s->drag_ze = s->drag_c + nx;
            s->drag_W = s->drag_ze + nx;
            cat_viscous_stations(&s->hull, s->p.viscous_damping_factor, s->drag_c, s->drag_ze);
        }
        for (i = 0; i < nx; i++)          /* viscous_damping.wave_velocity_rows per component */
            for (j = 0; j < n; j++) {
                double kj = s->k[j], x = s->hull.x[i];
                double decay = sea->frequency[j] * exp(-kj * s->drag_ze[i]);
                s->drag_W[(size_t)i * 2 * n + j] = -decay * sin(kj * x);
                s->drag_W[(size_t)i * 2 * n + n + j] = -decay * cos(kj * x);
            }
    }
    cat_wave_frequency_range(db, U, &flo, &fhi);
    if (!s->have_stat && cat_tables_alloc(&s->stat, &s->hull) != 0) {
        cat_fail(err, "out of memory");
        return -1;
    }
    s->have_stat = 1;
    if (cat_prepare(&s->hull, 0.5 * (flo + fhi), U, &s->stat, err) != 0) return -1;
    s->h3_rest = s->stat.y_rest[Y_H3];
    s->h5_rest = s->stat.y_rest[Y_H5];
    {   /* the internal step (step_rule.c, SeaSimulator._step_rule) */
        double stiff[2] = {s->hull.C[0], s->hull.C[3]}, inert[2], *wk, *q;
        int *fw, on = s->p.excitation_form == CAT_EXC_PAPER;
        size_t w2 = 2 * (size_t)s->nr;
        inert[0] = s->hull.mass; inert[1] = s->hull.inertia;
        {
            double a0 = 0.0, a2 = 0.0;
            for (i = 0; i < nx; i++) {
                a0 += s->wb[i] * s->rad_rest[i * w2];
                a2 += s->wxx[i] * s->rad_rest[i * w2];
            }
            inert[0] += a0; inert[1] += a2;
        }
        wk = malloc((size_t)(n > 0 ? n : 1) * 4 * sizeof(double));
        fw = malloc((size_t)(n > 0 ? n : 1) * 2 * sizeof(int));
        if (!wk || !fw) { free(wk); free(fw); cat_fail(err, "out of memory"); return -1; }
        q = wk + 3 * (size_t)n;
        for (j = 0; j < n; j++) {
            q[j] = on ? U / s->we[j] : 0.0;
            fw[n + j] = !cat_sea_outside(s, lo, hi, j);
        }
        s->omega_force = cat_force_frequency(n, s->we, sea->amplitude, s->Y_rest, s->L, q, stiff,
                                             inert, fw + n, wk, fw);
        s->hmax = cat_internal_step(s->p.max_step_fraction, s->omega_force, stiff, inert);
        free(wk); free(fw);
    }
    cat_sea_steepness(s);
    return 0;
}

/* ------------------------------------------------------------------ life cycle */
void cat_sea_free(CatSea *s) {
    free_speed(s);
    if (s->have_hull) cat_hull_free(&s->hull);
    cat_waves_free(&s->sea);
    free(s->rad); free(s->rad_rest); free(s->pole_re); free(s->pole_im); free(s->wb);
    free(s->lin);
    free(s->theta_ref); free(s->phase0); free(s->work); free(s->lev_j);
    free(s->snapshot); free(s->zeta); free(s->unit); free(s->sta_ab); free(s->sta_lev);
    memset(s, 0, sizeof *s);
}

int cat_sea_init(CatSea *s, const CatDatabase *db, const CatSeaParams *p, char *err) {
    int nx = db->n_x, n, i, nX, P;
    double lo, hi;
    memset(s, 0, sizeof *s);
    s->db = db;
    s->p = *p;
    if (!s->p.memory_speed_terms) s->p.memory_speed_terms = "stf";
    snprintf(s->wave_table, sizeof s->wave_table, "%s", p->wave_table ? p->wave_table : "");
    s->p.wave_table = s->wave_table;
    s->p.table_frequency = s->p.table_amplitude = s->p.table_phase = NULL;   /* init only */
    if (!(p->hull_interaction >= 0 && p->hull_interaction < CAT_N_MEMORY_FITS)
        || !db->memory_fit[p->hull_interaction].levels) {
        cat_fail(err, "the database resource has no memory fit for this hull_interaction");
        return -1;
    }
    if (cat_hull_init(&s->hull, db, p->sinkage, p->trim, err) != 0) return -1;
    s->have_hull = 1;
    s->hull.froude_krylov_form = p->froude_krylov_form;
    s->nlev = s->hull.n_lv;
    if (db->memory_fit[p->hull_interaction].levels != s->nlev) {
        cat_fail(err, "the memory fit has %d draught levels, the hull %d",
                 db->memory_fit[p->hull_interaction].levels,
                 s->nlev);
        goto fail;
    }
    s->wb = calloc(5 * (size_t)nx, sizeof(double));            /* station_weight_rows */
    if (!s->wb) { cat_fail(err, "out of memory"); goto fail; }
    s->wxx = s->wb + 4 * nx;
    for (i = 0; i < nx; i++) {
        double w = s->hull.w[i], x = s->hull.x[i];
        s->wb[i] = w;
        s->wb[nx + i] = w * x;
        s->wxx[i] = w * x * x;
    }
    s->wb[2 * nx] = -1.0; s->wb[3 * nx - 1] = 1.0;
    s->wb[3 * nx] = -1.0 * s->hull.x[0]; s->wb[4 * nx - 1] = 1.0 * s->hull.x[nx - 1];
    if (radiation_tables(s, err) != 0 || rest_sums(s, err) != 0) goto fail;
    s->st.ks.forward_speed = p->forward_speed;
    s->st.ks.wave_amplitude = p->wave_amplitude;
    s->st.ks.wave_frequency = p->wave_frequency;
    cat_wave_frequency_range(db, p->forward_speed, &lo, &hi);             /* _make_sea */
    if (p->sea_state == CAT_SEA_REGULAR) {
        if (cat_regular_component(p->wave_amplitude, p->wave_frequency, &s->sea) != 0) {
            cat_fail(err, "out of memory"); goto fail;
        }
        if (cat_check_frequency_and_speed(&s->hull, p->wave_frequency, p->forward_speed, err))
            goto fail;
    } else if (p->sea_state == CAT_SEA_TABLE) {
        if (!s->wave_table[0] && p->table_frequency) {      /* the arrays (FMI 3.0) */
            if (cat_array_components(p->table_frequency, p->table_amplitude, p->table_phase,
                                     p->table_n, lo, hi, &s->sea, err) != 0) goto fail;
        } else if (cat_table_components(s->wave_table, lo, hi, &s->sea, err) != 0) goto fail;
    } else {
        double gam = p->sea_state == CAT_SEA_JONSWAP ? p->peak_enhancement : 1.0;
        if (cat_spectrum_components(p->significant_wave_height, p->peak_period, gam,
                                    p->wave_components, p->wave_seed, lo, hi, 1, &s->sea, err))
            goto fail;
    }
    n = s->sea.n;
    P = s->ns;
    nX = 2 * P;                         /* the states Y_a, Y_b per pole (layout 2) */
    s->theta_ref = malloc((size_t)(n + 2 * nX) * sizeof(double));
    s->phase0 = malloc((size_t)2 * n * sizeof(double));
    /* work: cs, cq (2n each), level fractions (nx), S and T (2 nX each), the exponential RK4's
     * coefficients per pole (12 P), the stage forcing (4 stages x 2 signals) and one station's
     * states X = Y_a - x Y_b (2 P) */
    s->work = malloc(((size_t)4 * n + (size_t)nx + 4 * (size_t)nX + 14 * (size_t)P + 8)
                     * sizeof(double));
    s->lev_j = malloc((size_t)nx * sizeof(int));
    s->zeta = malloc((size_t)nx * sizeof(double));
    s->unit = malloc((size_t)4 * n * sizeof(double));     /* unit[2n], rot[2n] */
    s->sta_ab = malloc((size_t)9 * nx * sizeof(double));
    s->sta_lev = malloc((size_t)nx * sizeof(int));
    if (!s->theta_ref || !s->phase0 || !s->work || !s->lev_j || !s->zeta || !s->unit
        || !s->sta_ab || !s->sta_lev) {
        cat_fail(err, "out of memory");
        goto fail;
    }
    s->rot = s->unit + 2 * (size_t)n;
    s->sta_gen = (unsigned long)-1;     /* nothing cached yet (cs_gen counts up from 0) */
    s->Xre = s->theta_ref + n;
    s->Xim = s->Xre + nX;
    s->cs = s->work;
    s->cq = s->cs + 2 * n;
    s->lev_t = s->cq + 2 * n;
    s->Sre = s->lev_t + nx;
    s->Sim = s->Sre + nX;
    s->Tre = s->Sim + nX;
    s->Tim = s->Tre + nX;
    s->etd = s->Tim + nX;                           /* 12 P: E2, E, Q, f1, f2, f3 (re, im) */
    s->Nst = s->etd + 12 * (size_t)P;               /* (4, 2): the two signals per stage */
    s->xs = s->Nst + 8;                             /* 2 P */
    s->etd_h = 0.0;                                 /* none yet */
    if (prepare_speed(s, err) != 0) goto fail;
    s->st.ks.ramp_duration = p->ramp_periods * (2.0 * M_PI / s->peak_we);
    s->st.ks.time = 0.0;
    cat_sea_phase_reference(s, 0.0, s->sea.phase);
    s->st.n_components = n;
    s->st.n_memory = nX;
    s->st.ks.layout = CAT_STATE_LAYOUT;
    memset(s->Xre, 0, 2 * (size_t)nX * sizeof(double));
    s->snapshot = malloc(cat_sea_state_size(s));
    if (!s->snapshot) { cat_fail(err, "out of memory"); goto fail; }
    return 0;
fail:
    cat_sea_free(s);
    return -1;
}

/* ------------------------------------------------------------------ parameters */
/* the memory strategy's part of a speed or wave change: the phases held (the encounter
 * frequencies change), the excitation tables; a new amplitude: the amplitude vectors, the
 * speed terms, the steepness, the time vectors' cache */
static void speed_hold_phases(void *ctx) {
    CatSea *s = ctx;
    cat_sea_theta(s, s->st.ks.time, s->theta_ref);        /* phases continuous */
    cat_sea_phase_reference(s, s->st.ks.time, s->theta_ref);
}

static int speed_prepare(void *ctx, char *err) { return prepare_speed(ctx, err); }

static void amplitude_set(void *ctx, int changed) {
    CatSea *s = ctx;
    int j;
    (void)changed;
    s->cs_valid = 0;
    s->zb_valid = 0;                                 /* the bound of zeta (amplitudes) */
    for (j = 0; j < 2 * s->sea.n; j++) s->amp2[j] = s->st.ks.wave_amplitude;
    cat_sea_speed_terms(s);
    cat_sea_steepness(s);
}

static const CatParameterStrategy MEMORY_PARAMETERS = {NULL, speed_hold_phases, speed_prepare,
                                                  amplitude_set};

int cat_sea_set_forward_speed(CatSea *s, double U, char *err) {
    return cat_set_forward_speed(&MEMORY_PARAMETERS, s, &s->hull, &s->st.ks, U, err);
}

/* memory_speed.static_pitch_stiffness: C55 - U^2 (w - e x) @ c, c = a(0) of the fit (a_inf -
 * Re sum m/p over the poles p != 0, zero_frequency_readout) when the U xi5 memory is convected
 * ("stf"), else a_inf; at the at-rest draught */
static double static_pitch_stiffness(const CatSea *s, int zero) {
    int nx = s->hull.n_x, ns = s->ns, nr2 = 2 * s->nr, i, c;
    double U = s->st.ks.forward_speed, sum = 0.0;
    for (i = 0; i < nx; i++) {
        const double *q = s->rad_rest + (size_t)i * nr2, *mm = q + 2 + 2 * ns;
        const double *pr = s->pole_re, *pi = s->pole_im;      /* the union's poles */
        double a = q[0];
        if (zero)
            for (c = 0; c < ns; c++) {
                double d = pr[c] * pr[c] + pi[c] * pi[c];
                if (d > 0.0) a -= (mm[2 * c] * pr[c] + mm[2 * c + 1] * pi[c]) / d;
            }
        sum += (s->wb[i] - s->wb[3 * nx + i]) * a;
    }
    return s->hull.C[3] - U * U * sum;
}

/* SeaSimulator.static_stiffness_problem (fmu_src/memory_speed.py static_stiffness_problem) */
int cat_sea_static_problem(const CatSea *s, char *msg, size_t n) {
    double U = s->st.ks.forward_speed, k, k_conv;
    int zero = s->p.memory_input_speed != 0.0 && s->p.convect_memory;
    char hint[160];
    if (!(U > 0.0)) return 0;
    k = static_pitch_stiffness(s, zero);
    if (k > 0.0) return 0;
    k_conv = static_pitch_stiffness(s, 0);
    if (zero && k_conv > 0.0)
        snprintf(hint, sizeof hint, "memory_speed_terms = 'convected' is stable here (C55 - "
                 "U^2 int a_inf dx = %.3g N m/rad)", k_conv);
    else
        snprintf(hint, sizeof hint, "lower forward_speed");
    snprintf(msg, n, "forward_speed = %.4g m/s (Froude number %.3g) is beyond the stable range "
             "of memory_speed_terms = '%s': static pitch stiffness C55 - U^2 int %s dx = %.3g "
             "N m/rad <= 0 (docs/time_domain.md 13.3); %s", U,
             U / sqrt(s->db->g * s->db->length), s->p.memory_speed_terms,
             zero ? "a(0)" : "a_inf", k, hint);
    return 1;
}

int cat_sea_set_wave(CatSea *s, double amplitude, double frequency, char *err) {
    return cat_set_wave(&MEMORY_PARAMETERS, s, &s->hull, &s->st.ks, &s->sea,
                        s->p.sea_state == CAT_SEA_REGULAR, amplitude, frequency, err);
}

/* ------------------------------------------------------------------ dynamics */
typedef struct {
    double a3, a5, f3k, f3d, f5k, f5d, h3, h5, rad3, rad5, A0, A1, A2, ncl, ncs, R, fv3, fv5;
} Detail;

/* a station's memory read-out sums r = Re sum rho x, mu = Re sum m x over its ns states (rho, m:
 * (re, im) interleaved; x: re, im arrays): the re and im products summed apart, in two
 * interleaved halves (SSE2 lanes on x86-64, the same order in the portable loop), then
 * (re - im) */
#if defined(__SSE2__) && !defined(CAT_NO_SIMD)     /* CAT_NO_SIMD: the portable loop (tested) */
#include <emmintrin.h>
static void readout_sums(const double *rho, const double *mm, const double *xr,
                         const double *xi, int ns, double *r, double *mu) {
    __m128d rr = _mm_setzero_pd(), ri = rr, mr = rr, mi = rr;
    double o[2], p[2];
    int c;
    for (c = 0; c + 1 < ns; c += 2) {     /* states c, c + 1 in the two lanes */
        __m128d a = _mm_loadu_pd(xr + c), b = _mm_loadu_pd(xi + c);
        __m128d g0 = _mm_loadu_pd(rho + 2 * c), g1 = _mm_loadu_pd(rho + 2 * c + 2);
        __m128d h0 = _mm_loadu_pd(mm + 2 * c), h1 = _mm_loadu_pd(mm + 2 * c + 2);
        rr = _mm_add_pd(rr, _mm_mul_pd(_mm_unpacklo_pd(g0, g1), a));
        ri = _mm_add_pd(ri, _mm_mul_pd(_mm_unpackhi_pd(g0, g1), b));
        mr = _mm_add_pd(mr, _mm_mul_pd(_mm_unpacklo_pd(h0, h1), a));
        mi = _mm_add_pd(mi, _mm_mul_pd(_mm_unpackhi_pd(h0, h1), b));
    }
    _mm_storeu_pd(o, rr); _mm_storeu_pd(p, ri);
    *r = (o[0] + o[1]) - (p[0] + p[1]);
    _mm_storeu_pd(o, mr); _mm_storeu_pd(p, mi);
    *mu = (o[0] + o[1]) - (p[0] + p[1]);
    if (c < ns) {                         /* ns odd: the last state */
        *r += rho[2 * c] * xr[c] - rho[2 * c + 1] * xi[c];
        *mu += mm[2 * c] * xr[c] - mm[2 * c + 1] * xi[c];
    }
}
#else
static void readout_sums(const double *rho, const double *mm, const double *xr,
                         const double *xi, int ns, double *r, double *mu) {
    double rr0 = 0, rr1 = 0, ri0 = 0, ri1 = 0, mr0 = 0, mr1 = 0, mi0 = 0, mi1 = 0;
    int c;
    for (c = 0; c + 1 < ns; c += 2) {
        rr0 += rho[2 * c] * xr[c]; rr1 += rho[2 * c + 2] * xr[c + 1];
        ri0 += rho[2 * c + 1] * xi[c]; ri1 += rho[2 * c + 3] * xi[c + 1];
        mr0 += mm[2 * c] * xr[c]; mr1 += mm[2 * c + 2] * xr[c + 1];
        mi0 += mm[2 * c + 1] * xi[c]; mi1 += mm[2 * c + 3] * xi[c + 1];
    }
    *r = (rr0 + rr1) - (ri0 + ri1);
    *mu = (mr0 + mr1) - (mi0 + mi1);
    if (c < ns) {
        *r += rho[2 * c] * xr[c] - rho[2 * c + 1] * xi[c];
        *mu += mm[2 * c] * xr[c] - mm[2 * c + 1] * xi[c];
    }
}
#endif

/* linear mode: o[k] = Re sum V_k Y over the m = 2P states of every pole (Y_a then Y_b: re, im
 * arrays) for the five rest vectors V_k of rest_sums (v = 2m doubles apart, (re, im)
 * interleaved); one pass, per vector the re and im products summed apart in two interleaved
 * halves (SSE2 lanes on x86-64, the same order in the portable loop), then (re - im) */
#if defined(__SSE2__) && !defined(CAT_NO_SIMD)
static void readout_dots5(const double *V, int m, const double *yr, const double *yi,
                          double o[5]) {
    __m128d ar[5], ai[5];
    double u[2], w[2];
    size_t v = 2 * (size_t)m;
    int c, k;
    for (k = 0; k < 5; k++) ar[k] = ai[k] = _mm_setzero_pd();
    for (c = 0; c + 1 < m; c += 2) {
        __m128d a = _mm_loadu_pd(yr + c), b = _mm_loadu_pd(yi + c);
        for (k = 0; k < 5; k++) {
            const double *g = V + k * v + 2 * c;
            __m128d g0 = _mm_loadu_pd(g), g1 = _mm_loadu_pd(g + 2);
            ar[k] = _mm_add_pd(ar[k], _mm_mul_pd(_mm_unpacklo_pd(g0, g1), a));
            ai[k] = _mm_add_pd(ai[k], _mm_mul_pd(_mm_unpackhi_pd(g0, g1), b));
        }
    }
    for (k = 0; k < 5; k++) {
        _mm_storeu_pd(u, ar[k]); _mm_storeu_pd(w, ai[k]);
        o[k] = (u[0] + u[1]) - (w[0] + w[1]);
        if (c < m) o[k] += V[k * v + 2 * c] * yr[c] - V[k * v + 2 * c + 1] * yi[c];
    }
}
#else
static void readout_dots5(const double *V, int m, const double *yr, const double *yi,
                          double o[5]) {
    double acc[5][4] = {{0}};
    size_t v = 2 * (size_t)m;
    int c, k;
    for (c = 0; c + 1 < m; c += 2)
        for (k = 0; k < 5; k++) {
            const double *g = V + k * v + 2 * c;
            acc[k][0] += g[0] * yr[c]; acc[k][1] += g[2] * yr[c + 1];
            acc[k][2] += g[1] * yi[c]; acc[k][3] += g[3] * yi[c + 1];
        }
    for (k = 0; k < 5; k++) {
        o[k] = (acc[k][0] + acc[k][1]) - (acc[k][2] + acc[k][3]);
        if (c < m) o[k] += V[k * v + 2 * c] * yr[c] - V[k * v + 2 * c + 1] * yi[c];
    }
}
#endif

/* QNL: one station's states X = Y_a - x Y_b, made in registers, and its four read-out sums
 * o = (Re sum rho X, Re sum m X) of the value row q and of the slope row qs (rows: a_inf,
 * rho[P], m[P] (re, im)): one pass over the four rows; the products summed per lane as in
 * readout_sums (SSE2 lanes on x86-64, the same order in the portable loop) */
#if defined(__SSE2__) && !defined(CAT_NO_SIMD)
#define RQ_ROW(row, ar, ai) do {                                                             \
        __m128d g0 = _mm_loadu_pd((row) + 2 * c), g1 = _mm_loadu_pd((row) + 2 * c + 2);      \
        ar = _mm_add_pd(ar, _mm_mul_pd(_mm_unpacklo_pd(g0, g1), a));                         \
        ai = _mm_add_pd(ai, _mm_mul_pd(_mm_unpackhi_pd(g0, g1), b));                         \
    } while (0)
static void readout_sums_qnl(const double *q, const double *qs, int P, const double *Yre,
                             const double *Yim, double x, double o[4]) {
    const double *r0 = q + 2, *m0 = q + 2 + 2 * P, *r1 = qs + 2, *m1 = qs + 2 + 2 * P;
    const double *Ybr = Yre + P, *Ybi = Yim + P;
    __m128d xv = _mm_set1_pd(x), z = _mm_setzero_pd();
    __m128d s0r = z, s0i = z, s1r = z, s1i = z, s2r = z, s2i = z, s3r = z, s3i = z;
    double u[2], v[2];
    int c;
    for (c = 0; c + 1 < P; c += 2) {
        __m128d a = _mm_sub_pd(_mm_loadu_pd(Yre + c), _mm_mul_pd(xv, _mm_loadu_pd(Ybr + c)));
        __m128d b = _mm_sub_pd(_mm_loadu_pd(Yim + c), _mm_mul_pd(xv, _mm_loadu_pd(Ybi + c)));
        RQ_ROW(r0, s0r, s0i);
        RQ_ROW(m0, s1r, s1i);
        RQ_ROW(r1, s2r, s2i);
        RQ_ROW(m1, s3r, s3i);
    }
#define RQ_SUM(k, ar, ai) do { _mm_storeu_pd(u, ar); _mm_storeu_pd(v, ai);                     \
        o[k] = (u[0] + u[1]) - (v[0] + v[1]); } while (0)
    RQ_SUM(0, s0r, s0i); RQ_SUM(1, s1r, s1i); RQ_SUM(2, s2r, s2i); RQ_SUM(3, s3r, s3i);
#undef RQ_SUM
    if (c < P) {                          /* P odd: the last pole */
        double xr = Yre[c] - x * Ybr[c], xi = Yim[c] - x * Ybi[c];
        o[0] += r0[2 * c] * xr - r0[2 * c + 1] * xi;
        o[1] += m0[2 * c] * xr - m0[2 * c + 1] * xi;
        o[2] += r1[2 * c] * xr - r1[2 * c + 1] * xi;
        o[3] += m1[2 * c] * xr - m1[2 * c + 1] * xi;
    }
}
#undef RQ_ROW
#else
static void readout_sums_qnl(const double *q, const double *qs, int P, const double *Yre,
                             const double *Yim, double x, double o[4]) {
    const double *rows[4] = {q + 2, q + 2 + 2 * P, qs + 2, qs + 2 + 2 * P};
    double acc[8][2] = {{0}};
    int c, j, l;
    for (c = 0; c + 1 < P; c += 2)
        for (l = 0; l < 2; l++) {
            int k = c + l;
            double xr = Yre[k] - x * Yre[P + k], xi = Yim[k] - x * Yim[P + k];
            for (j = 0; j < 4; j++) {
                acc[2 * j][l] += rows[j][2 * k] * xr;
                acc[2 * j + 1][l] += rows[j][2 * k + 1] * xi;
            }
        }
    for (j = 0; j < 4; j++)
        o[j] = (acc[2 * j][0] + acc[2 * j][1]) - (acc[2 * j + 1][0] + acc[2 * j + 1][1]);
    if (c < P) {
        double xr = Yre[c] - x * Yre[P + c], xi = Yim[c] - x * Yim[P + c];
        for (j = 0; j < 4; j++) o[j] += rows[j][2 * c] * xr - rows[j][2 * c + 1] * xi;
    }
}
#endif

/* station i's a_inf, memory force r = Re sum rho X and momentum mu = Re sum m X (per unit
 * length) with its states X_p = Y_a,p - x_i Y_b,p (into s->xs), the read-out at the level of
 * the stage (QNL: lev_j, lev_t, value + t slope) or at rest (linear) */
static void station_readout(CatSea *s, int i, const double *Yre, const double *Yim,
                            double *ainf, double *r, double *mu) {
    int P = s->ns, nr2 = 2 * s->nr, g;
    double xi = s->hull.x[i];
    if (s->p.mode == CAT_LINEAR) {
        const double *q = s->rad_rest + (size_t)i * nr2;
        double *xr = s->xs, *xm = s->xs + P;
        for (g = 0; g < P; g++) {
            xr[g] = Yre[g] - xi * Yre[P + g];
            xm[g] = Yim[g] - xi * Yim[P + g];
        }
        readout_sums(q + 2, q + 2 + 2 * P, xr, xm, P, r, mu);
        *ainf = q[0];
    } else {                                     /* value + t slope */
        const double *q = s->rad + ((size_t)i * s->nlev + s->lev_j[i]) * 2 * nr2, *qs = q + nr2;
        double t = s->lev_t[i], o[4];
        readout_sums_qnl(q, qs, P, Yre, Yim, xi, o);
        *ainf = q[0] + t * qs[0]; *r = o[0] + t * o[2]; *mu = o[1] + t * o[3];
    }
}

/* _rhs: accelerations and the memory forcing at time t: N[0] = xi3' + s U xi5 and N[1] = xi5',
 * the inputs of Y_a and Y_b (every pole's) */
static int rhs(CatSea *s, double t, double y3, double y5, double v3, double v5,
               const double *Yre, const double *Yim, double *N, Detail *o, char *err) {
    const double *x = s->hull.x, *wb = s->wb;
    int nx = s->hull.n_x, n = s->sea.n, n2 = 2 * n, P = s->ns, i;
    double U = s->st.ks.forward_speed, f3k, f3d, f5k, f5d, h3, h5, ncl = 0.0, ncs = 0.0;
    double A0 = 0, A1 = 0, A2 = 0, wr = 0, wxr = 0, wP = 0, eP = 0, exP = 0;
    double rad3, rad5, r3, r5, m[4], det, fv3 = 0.0, fv5 = 0.0;
    double su = s->p.memory_input_speed * U;
    int convect = s->p.convect_memory, linear = s->p.mode == CAT_LINEAR;
    double R = cat_sea_time_vectors(s, t);
    CatSeaExcitation e;
    cat_sea_exciting_forces(s, y3, y5, &e);          /* the sea's exciting forces */
    f3k = e.f3k; f3d = e.f3d; f5k = e.f5k; f5d = e.f5d; ncl = e.ncl;
    if (linear) {
        cat_hydrostatic_force(s->hull.C, NULL, 0.0, 0.0, y3, y5, &h3, &h5);
    } else {
        double yl[NY];
        cat_hydrostatic_lookup(&s->hull, &s->stat, y3, y5, yl, NULL);
        ncs = floor(yl[Y_NCLAMP_STATIC] + 0.5);
        cat_hydrostatic_force(NULL, yl, s->h3_rest, s->h5_rest, y3, y5, &h3, &h5);
    }
    N[0] = v3 + su * y5;                 /* memory_speed_terms: the input Vm = W + s U xi5 */
    N[1] = v5;
    if (s->drag_c) {          /* hook: quadratic cross-flow drag on v_r = V - w (both modes) */
        const double *cs = s->cs;
        for (i = 0; i < nx; i++) {
            double V = (v3 - x[i] * v5) + U * y5;
            double vr = V - cat_dot(s->drag_W + (size_t)i * n2, cs, n2), g = fabs(vr) * vr;
            fv3 += -s->drag_c[i] * g;
            fv5 += (x[i] * s->drag_c[i]) * g;
        }
    }
    if (linear) {   /* the at-rest read-outs summed over the stations once (rest_sums) */
        const double *q0 = s->rad_rest, *q1 = s->rad_rest + (size_t)(nx - 1) * 2 * s->nr;
        double o[5], P0, P1;
        readout_dots5(s->lin, 2 * P, Yre, Yim, o);
        A0 = s->A_rest[0]; A1 = s->A_rest[1]; A2 = s->A_rest[2];
        wr = o[0];
        wxr = o[1];
        wP = A0 * (v3 + U * y5) - A1 * v5 + (convect ? o[2] : 0.0);
        P0 = q0[0] * ((v3 - x[0] * v5) + U * y5);           /* the ends: [P_c]_L */
        P1 = q1[0] * ((v3 - x[nx - 1] * v5) + U * y5);
        eP = (P1 - P0) + (convect ? o[3] : 0.0);
        exP = (x[nx - 1] * P1 - x[0] * P0) + (convect ? o[4] : 0.0);
    } else
        for (i = 0; i < nx; i++) {   /* per station: a_inf, r, mu at its level */
            double ainf, r, mu, V = (v3 - x[i] * v5) + U * y5, Pc, w = wb[i];
            station_readout(s, i, Yre, Yim, &ainf, &r, &mu);
            Pc = convect ? ainf * V + mu : ainf * V;        /* the convected momentum P_c */
            A0 += w * ainf; A1 += w * x[i] * ainf; A2 += s->wxx[i] * ainf;
            wr += w * r; wxr += w * x[i] * r;
            wP += w * Pc;
            if (i == 0) { eP -= Pc; exP -= x[i] * Pc; }
            if (i == nx - 1) { eP += Pc; exP += x[i] * Pc; }
        }
    rad3 = -U * A0 * v5 - wr + U * eP;             /* radiation force without -A_inf xi'' */
    rad5 = U * A1 * v5 + wxr - U * exP + U * wP;
    r3 = f3k + f3d + h3 + s->st.ks.ext3 + rad3 + fv3;
    r5 = f5k + f5d + h5 + s->st.ks.ext5 + rad5 + fv5;
    m[0] = s->hull.mass + A0;
    m[1] = m[2] = -A1;
    m[3] = s->hull.inertia + A2;
    if (cat_accelerations(m, r3, r5, &o->a3, &o->a5, &det)) {       /* eq. (1) */
        cat_fail(err, "singular inertia matrix at t = %.6g s (det = %.6g)", t, det);
        return -1;
    }
    o->f3k = f3k; o->f3d = f3d; o->f5k = f5k; o->f5d = f5d; o->h3 = h3; o->h5 = h5;
    o->rad3 = rad3; o->rad5 = rad5; o->A0 = A0; o->A1 = A1; o->A2 = A2;
    o->ncl = ncl; o->ncs = ncs; o->R = R; o->fv3 = fv3; o->fv5 = fv5;
    return 0;
}

/* the per-station memory force r[i] and momentum mu[i] at the current state (sea.h; the loads,
 * issue 20): the levels of the current motion (QNL), X_i = Y_a - x_i Y_b */
void cat_sea_memory_station_forces(CatSea *s, double *r, double *mu) {
    const double *y = s->st.ks.y;
    int i;
    double ainf;
    if (s->p.mode != CAT_LINEAR)      /* lev_j, lev_t at the current time and motion */
        cat_sea_station_densities(s, s->st.ks.time, y[0], y[1], NULL);
    for (i = 0; i < s->hull.n_x; i++) station_readout(s, i, s->Xre, s->Xim, &ainf, r + i, mu + i);
}

/* The exponential RK4 of the memory states (SeaSimulator.step; the same operations in the same
 * order), driven by the stations' forcing N of rhs. */

/* The exponential RK4's element-wise complex updates, two states per SSE2 operation on x86-64
 * (issue 21; element-wise: the same operations in the same order per state as the portable
 * loop, so the same bits).  CMUL_ADD(z, e, x, w, q): z = (e x) + q w for complex e, x, q and
 * real w, the real and imaginary parts in separate arrays. */
#if defined(__SSE2__) && !defined(CAT_NO_SIMD)
#include <emmintrin.h>
#define ETD_SSE2 1
#endif

/* out = E2 b + Q a over the P states of one signal (stages 1-3): coefficients e (re er, im ei)
 * and q per pole, states b and out of that signal */
static void etd_axpy(int P, double a, const double *restrict er, const double *restrict ei,
                     const double *restrict br, const double *restrict bi,
                     const double *restrict qr, const double *restrict qi,
                     double *restrict outr, double *restrict outi) {
    int k = 0;
#ifdef ETD_SSE2
    __m128d av = _mm_set1_pd(a);
    for (; k + 1 < P; k += 2) {
        __m128d e2r = _mm_loadu_pd(er + k), e2i = _mm_loadu_pd(ei + k);
        __m128d xr = _mm_loadu_pd(br + k), xi = _mm_loadu_pd(bi + k);
        __m128d re = _mm_sub_pd(_mm_mul_pd(e2r, xr), _mm_mul_pd(e2i, xi));
        __m128d im = _mm_add_pd(_mm_mul_pd(e2r, xi), _mm_mul_pd(e2i, xr));
        _mm_storeu_pd(outr + k, _mm_add_pd(re, _mm_mul_pd(_mm_loadu_pd(qr + k), av)));
        _mm_storeu_pd(outi + k, _mm_add_pd(im, _mm_mul_pd(_mm_loadu_pd(qi + k), av)));
    }
#endif
    for (; k < P; k++) {
        outr[k] = (er[k] * br[k] - ei[k] * bi[k]) + qr[k] * a;
        outi[k] = (er[k] * bi[k] + ei[k] * br[k]) + qi[k] * a;
    }
}

/* stages 1, 2: out = E2 b + Q N, per signal (Y_a: N[0], Y_b: N[1]) */
static void etd_stage(int P, const double *restrict nrm, const double *restrict br,
                      const double *restrict bi, const double *restrict c,
                      double *restrict outr, double *restrict outi) {
    int g;
    for (g = 0; g < 2; g++)
        etd_axpy(P, nrm[g], c, c + P, br + g * P, bi + g * P, c + 4 * P, c + 5 * P,
                 outr + g * P, outi + g * P);
}

/* stage 3: X4 = E2 X2 + Q (2 N3 - N1) */
static void etd_stage3(int P, const double *restrict n3, const double *restrict n1,
                       const double *restrict tr, const double *restrict ti,
                       const double *restrict c, double *restrict sr, double *restrict si) {
    int g;
    for (g = 0; g < 2; g++)
        etd_axpy(P, 2.0 * n3[g] - n1[g], c, c + P, tr + g * P, ti + g * P, c + 4 * P,
                 c + 5 * P, sr + g * P, si + g * P);
}

/* the end: X = f2 (N2 + N3) + f1 N1 + f3 N4 + E X, per signal */
static void etd_end(int P, const double *restrict nrm, const double *restrict c,
                    double *restrict Xr, double *restrict Xi) {
    const double *er = c + 2 * P, *ei = c + 3 * P, *f1r = c + 6 * P, *f1i = c + 7 * P;
    const double *f2r = c + 8 * P, *f2i = c + 9 * P, *f3r = c + 10 * P, *f3i = c + 11 * P;
    int g;
    for (g = 0; g < 2; g++) {
        double a = nrm[2 + g] + nrm[4 + g], b1 = nrm[g], b4 = nrm[6 + g];
        double *xr = Xr + g * P, *xi = Xi + g * P;
        int k = 0;
#ifdef ETD_SSE2
        {
            __m128d av = _mm_set1_pd(a), b1v = _mm_set1_pd(b1), b4v = _mm_set1_pd(b4);
            for (; k + 1 < P; k += 2) {
                __m128d zr = _mm_mul_pd(_mm_loadu_pd(f2r + k), av);
                __m128d zi = _mm_mul_pd(_mm_loadu_pd(f2i + k), av);
                __m128d e_r = _mm_loadu_pd(er + k), e_i = _mm_loadu_pd(ei + k);
                __m128d x_r = _mm_loadu_pd(xr + k), x_i = _mm_loadu_pd(xi + k);
                zr = _mm_add_pd(zr, _mm_mul_pd(_mm_loadu_pd(f1r + k), b1v));
                zi = _mm_add_pd(zi, _mm_mul_pd(_mm_loadu_pd(f1i + k), b1v));
                zr = _mm_add_pd(zr, _mm_mul_pd(_mm_loadu_pd(f3r + k), b4v));
                zi = _mm_add_pd(zi, _mm_mul_pd(_mm_loadu_pd(f3i + k), b4v));
                zr = _mm_add_pd(zr, _mm_sub_pd(_mm_mul_pd(e_r, x_r), _mm_mul_pd(e_i, x_i)));
                zi = _mm_add_pd(zi, _mm_add_pd(_mm_mul_pd(e_r, x_i), _mm_mul_pd(e_i, x_r)));
                _mm_storeu_pd(xr + k, zr);
                _mm_storeu_pd(xi + k, zi);
            }
        }
#endif
        for (; k < P; k++) {
            double zr = f2r[k] * a, zi = f2i[k] * a;
            zr += f1r[k] * b1;
            zi += f1i[k] * b1;
            zr += f3r[k] * b4;
            zi += f3i[k] * b4;
            zr += er[k] * xr[k] - ei[k] * xi[k];
            zi += er[k] * xi[k] + ei[k] * xr[k];
            xr[k] = zr;
            xi[k] = zi;
        }
    }
}

/* the kernel's strategy: rigid body by the kernel's classical RK4; memory states Y' = p Y + N
 * (per pole and signal) by the exponential RK4 of Cox & Matthews (step_rule.c) in the same
 * stages */
static void begin(void *ctx, double h) {
    CatSea *s = ctx;
    if (h != s->etd_h) {                  /* the exponential RK4 coefficients of this sub-step */
        cat_etd_coefficients(s->ns, s->pole_re, s->pole_im, h, s->etd);     /* per pole */
        s->etd_h = h;
    }
    cat_sea_phase_rotation(s, 0.5 * h);     /* the mid-stage time vectors (once per h, U) */
}

static int stage(void *ctx, int k, int i, double h, double t, const double y[4], double acc[2],
                 char *err) {
    CatSea *s = ctx;
    int P = s->ns;
    double *Nk = s->Nst + 2 * (size_t)k;
    /* the memory states of stage k: X, X2 (T), X3 (S), X4 (S) */
    const double *xr = k == 0 ? s->Xre : k == 1 ? s->Tre : s->Sre;
    const double *xi = k == 0 ? s->Xim : k == 1 ? s->Tim : s->Sim;
    Detail o;
    (void)i; (void)h;
    if (rhs(s, t, y[0], y[1], y[2], y[3], xr, xi, Nk, &o, err)) return -1;
    acc[0] = o.a3;
    acc[1] = o.a5;
    if (k == 0) etd_stage(P, Nk, s->Xre, s->Xim, s->etd, s->Tre, s->Tim);               /* X2 */
    else if (k == 1) etd_stage(P, Nk, s->Xre, s->Xim, s->etd, s->Sre, s->Sim);          /* X3 */
    else if (k == 2)                                                                    /* X4 */
        etd_stage3(P, Nk, s->Nst, s->Tre, s->Tim, s->etd, s->Sre, s->Sim);
    return 0;
}

static void substep_end(void *ctx) {
    CatSea *s = ctx;
    etd_end(s->ns, s->Nst, s->etd, s->Xre, s->Xim);
}

static int states_check(void *ctx, const CatPhysicalRange *r, double t, char *err) {
    CatSea *s = ctx;
    int k, nX = s->st.n_memory;
    for (k = 0; k < nX; k++)
        if (!(isfinite(s->Xre[k]) && isfinite(s->Xim[k])))
            return cat_range_fail(r, t, "the memory states are not finite (they overflowed)",
                                  err);
    return 0;
}

static const CatStrategy MEMORY = {begin, stage, substep_end, states_check,
                                   cat_sea_validity_wave, NULL, 1};

/* SeaSimulator.step: the kernel's RK4 (simulator.c) on this strategy */
int cat_sea_step(CatSea *s, double dt, char *err) {
    double zmax = 0.0;       /* the sum of the component amplitudes (SeaSimulator._zeta_max) */
    int k;
    for (k = 0; k < s->sea.n; k++) zmax += fabs(s->sea.amplitude[k]);
    {
        const CatStep p = {&s->hull, 1, s->p.memory_speed_terms, s->st.ks.ext3, s->st.ks.ext5,
                           s->st.ks.forward_speed, s->p.max_step_fraction, s->hmax, zmax,
                           s->p.validity, s->st.ks.validity_active, s->st.ks.validity_last,
                           s->validity_messages, &s->n_validity_messages};
        return cat_step(&MEMORY, s, &p, s->st.ks.y, &s->st.ks.time, dt, err);
    }
}

/* ------------------------------------------------------------------ outputs */
/* SeaSimulator.outputs: the kernel's outputs (simulator.c) of the force terms at the state */
void cat_sea_outputs(CatSea *s, double o[N_OUTPUTS]) {
    const double *y = s->st.ks.y;
    char err[CAT_ERRLEN];
    Detail d;
    CatForces f;
    CatWaveOutputs w;
    memset(&d, 0, sizeof d);
    /* N into the first stage's row: it is written again by the next step's first stage */
    if (rhs(s, s->st.ks.time, y[0], y[1], y[2], y[3], s->Xre, s->Xim, s->Nst, &d, err))
        d.a3 = d.a5 = NAN;                             /* non-finite outputs: refused */
    cat_sea_time_vectors(s, s->st.ks.time);
    w.zeta_cg = cat_sea_elevation(s, 0.0);
    w.zeta_bow = cat_sea_elevation(s, s->hull.x_bow);
    w.zeta_point = cat_sea_elevation(s, s->p.point_x);
    w.omega_e = s->peak_we;
    w.k = s->k_peak;
    w.dropped = s->dropped;
    f.acc3 = d.a3; f.acc5 = d.a5;
    f.fk3 = d.f3k; f.fd3 = d.f3d; f.h3 = d.h3; f.fv3 = d.fv3;
    f.fk5 = d.f5k; f.fd5 = d.f5d; f.h5 = d.h5; f.fv5 = d.fv5;
    f.rad3 = d.rad3 - d.A0 * d.a3 + d.A1 * d.a5;       /* with the -A_inf xi'' part */
    f.rad5 = d.rad5 + d.A1 * d.a3 - d.A2 * d.a5;
    f.ncl = d.ncl; f.ncs = d.ncs; f.ramp = d.R;
    cat_outputs(o, s->st.ks.time, y, &f, s->st.ks.ext3, s->st.ks.ext5, s->hull.x_bow,
                s->p.point_x, &w);
}

/* ------------------------------------------------------------------ state */
size_t cat_sea_state_size(const CatSea *s) {
    return sizeof(CatSeaState) + (size_t)(s->sea.n + 2 * s->st.n_memory) * sizeof(double);
}

void cat_sea_get_state(const CatSea *s, void *buffer) {
    unsigned char *b = buffer;
    memcpy(b, &s->st, sizeof s->st);
    memcpy(b + sizeof s->st, s->theta_ref,
           (size_t)(s->sea.n + 2 * s->st.n_memory) * sizeof(double));
}

int cat_sea_set_state(CatSea *s, const void *buffer, size_t size, char *err) {
    CatSeaState st;
    const unsigned char *b = buffer;
    if (size < sizeof st) { cat_fail(err, "not a SeaSimulator state"); return -1; }
    memcpy(&st, b, sizeof st);
    if (st.ks.layout != CAT_STATE_LAYOUT) {
        cat_fail(err, "the state is in layout %d, not layout %d of this FMU (the kernel's part "
                 "written once, issue 19): a state of another build", st.ks.layout,
                 CAT_STATE_LAYOUT);
        return -1;
    }
    if (st.n_components != s->sea.n || st.n_memory != s->st.n_memory
        || size != cat_sea_state_size(s)) {
        cat_fail(err, "state does not match the sea/memory dimensions");
        return -1;
    }
    if (s->p.sea_state == CAT_SEA_REGULAR
        && (st.ks.wave_amplitude != s->st.ks.wave_amplitude
            || st.ks.wave_frequency != s->st.ks.wave_frequency)) {
        if (cat_sea_set_wave(s, st.ks.wave_amplitude, st.ks.wave_frequency, err) != 0) return -1;
    }
    if (st.ks.forward_speed != s->st.ks.forward_speed) {
        s->st.ks.forward_speed = st.ks.forward_speed;
        if (prepare_speed(s, err) != 0) return -1;
    }
    memcpy(s->theta_ref, b + sizeof st, (size_t)(s->sea.n + 2 * st.n_memory) * sizeof(double));
    s->st = st;
    cat_sea_phase_reference(s, st.t_ref, s->theta_ref);
    return 0;
}

/* ------------------------------------------------------------------ per-station forces */
/* SeaSimulator.station_forces: the per-station force densities of every part at the current
 * state (loads.h CatStationForces, fmu_src/station_forces.py); f must hold n_x stations.
 * Radiation: -(a_inf (xi3'' - x xi5'' + U xi5') + r) per unit length, U P_c at the ends and
 * U P_c as a moment; hydrostatic: n rho g (S(d_s) - S(d_rest)) + n rho g/2 (M1' - z_G S') xi5^2
 * (QNL; linear: -n rho g Bw (xi3 - x xi5) at rest), moment -n rho g (M1 - z_G S) xi5;
 * Froude-Krylov p and its moment density m; diffraction d, its moment q and end forces e q;
 * viscous -(c / w) |v_r| v_r.  0, or -1 with the message (the state's accelerations) */
int cat_sea_station_forces(CatSea *s, const double *accelerations, CatStationForces *f,
                           char *err) {
    const CatDatabase *db = s->db;
    const double *x = s->hull.x, *y = s->st.ks.y, *w = s->hull.w;
    int nx = s->hull.n_x, n2 = 2 * s->sea.n, i;
    double U = s->st.ks.forward_speed, rgn = db->rho * db->g * db->n_hulls, zg = db->vcg;
    double *r, *mu, *ainf, *dens, *sv, *s0, yl[NY];
    double y3 = y[0], y5 = y[1], v3 = y[2], v5 = y[3];
    Detail d;
    int linear = s->p.mode == CAT_LINEAR;
    if (f->n_x != nx) { cat_fail(err, "station forces of %d stations, the hull has %d", f->n_x,
                                 nx); return -1; }
    /* work: dens (4 n_x), r, mu, ainf (n_x each), sv, s0 (CAT_NSV n_x each) */
    dens = malloc((size_t)nx * (7 + 2 * CAT_NSV) * sizeof(double));
    if (!dens) { cat_fail(err, "out of memory"); return -1; }
    r = dens + 4 * (size_t)nx;
    mu = r + nx;
    ainf = mu + nx;
    sv = ainf + nx;
    s0 = sv + (size_t)nx * CAT_NSV;
    if (accelerations) {            /* those of the outputs at this state */
        f->a3 = accelerations[0];
        f->a5 = accelerations[1];
    } else {
        if (rhs(s, s->st.ks.time, y3, y5, v3, v5, s->Xre, s->Xim, s->Nst, &d, err)) {
            free(dens);
            return -1;
        }
        f->a3 = d.a3;
        f->a5 = d.a5;
    }
    /* the station pass at t sets the read-out levels (QNL) and the time vectors */
    cat_sea_station_densities(s, s->st.ks.time, y3, y5, dens);
    for (i = 0; i < nx; i++) station_readout(s, i, s->Xre, s->Xim, ainf + i, r + i, mu + i);
    cat_hydrostatic_lookup(&s->hull, &s->stat, 0.0, 0.0, yl, s0);
    if (!linear) cat_hydrostatic_lookup(&s->hull, &s->stat, y3, y5, yl, sv);
    memset(f->q, 0, 4 * (size_t)CAT_N_PARTS * nx * sizeof(double));
    for (i = 0; i < nx; i++) {
        const double *o = linear ? s0 + (size_t)i * CAT_NSV : sv + (size_t)i * CAT_NSV;
        double Vs = v3 - x[i] * v5 + U * y5, Pc;
        double e = i == 0 ? -1.0 : (i == nx - 1);
        Pc = s->p.convect_memory ? ainf[i] * Vs + mu[i] : ainf[i] * Vs;
        if (linear) {
            double Bw = cat_interp_clipped(s->hull.levels,
                                           s->hull.Bw_levels + (size_t)i * s->hull.n_lv,
                                           s->hull.n_lv, s->hull.d_rest[i]);
            f->q[CAT_PART_HYDROSTATIC * nx + i] = -rgn * Bw * (y3 - x[i] * y5);
        } else {
            const double *o0 = s0 + (size_t)i * CAT_NSV;
            f->q[CAT_PART_HYDROSTATIC * nx + i] = rgn * (o[CAT_SV_S] - o0[CAT_SV_S])
                + 0.5 * rgn * (o[CAT_SV_M1P] - zg * o[CAT_SV_SP]) * y5 * y5;
        }
        f->m[CAT_PART_HYDROSTATIC * nx + i] = -rgn * (o[CAT_SV_M1] - zg * o[CAT_SV_S]) * y5;
        f->q[CAT_PART_FROUDE_KRYLOV * nx + i] = dens[4 * i];
        f->m[CAT_PART_FROUDE_KRYLOV * nx + i] = dens[4 * i + 3];
        f->q[CAT_PART_DIFFRACTION * nx + i] = dens[4 * i + 1];
        f->m[CAT_PART_DIFFRACTION * nx + i] = dens[4 * i + 2];
        f->P[CAT_PART_DIFFRACTION * nx + i] = e * dens[4 * i + 2];
        f->G[CAT_PART_DIFFRACTION * nx + i] = dens[4 * i + 2];
        f->q[CAT_PART_RADIATION * nx + i] = -ainf[i] * (f->a3 - x[i] * f->a5 + U * v5) - r[i];
        f->m[CAT_PART_RADIATION * nx + i] = U * Pc;
        f->P[CAT_PART_RADIATION * nx + i] = U * e * Pc;
        f->G[CAT_PART_RADIATION * nx + i] = U * Pc;
        if (s->drag_c) {
            double vr = Vs - cat_dot(s->drag_W + (size_t)i * n2, s->cs, n2);
            f->q[CAT_PART_VISCOUS * nx + i] = -(s->drag_c[i] / w[i]) * fabs(vr) * vr;
        }
    }
    free(dens);
    return 0;
}
