/* Where the time of one native memory RK4 step goes (issue 21): the parts of cat_sea_step timed
 * one by one on the live instance, with the regular-wave steps as the baseline in the same run.
 * Built and run by benchmarks/bench_native_step_profile.py (it includes radiation_memory.c and
 * sea_excitation.c, so that their static parts can be called alone; the other kernel sources
 * are linked as usual).
 *
 *   native_step_profile <database.bin> <runs> <steps> [<periods>]
 *
 * Prints per line "<case> <part> <calls per step> <us per step (median of runs)>".  Case:
 * JONSWAP Hs 6 cm, Tp 2 pi / 4.5 s, 150 components, memory radiation, Fn 0.226, QNL and linear,
 * max_step_fraction 0.15, dt 0.01 s (one RK4 step), from t ~ <periods> Tp (default 10); baselines: the regular wave
 * (w0 6.5 rad/s, 3 cm) with frequency radiation (per RK4 step) and with memory radiation.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../native/radiation_memory.c"
#include "../native/sea_excitation.c"

/* the memory strategy's hydrostatics as the kernel calls them (an older kernel: the whole lookup
 * at zero wave) */
#ifdef CAT_HYDROSTATIC_LOOKUP
#define HYDROSTATIC_LOOKUP(yl) cat_hydrostatic_lookup(&s.hull, &s.stat, y[0], y[1], yl, NULL)
#else
#define HYDROSTATIC_LOOKUP(yl) cat_lookup(&s.hull, &s.stat, y[0], y[1], 0.0, 0.0, yl)
#endif

#ifdef CAT_STATE_LAYOUT              /* issue 19: the kernel's part of the state (model.h) */
#define KS_time ks.time
#define KS_y ks.y
#define KS_wave_amplitude ks.wave_amplitude
#define KS_wave_frequency ks.wave_frequency
#define KS_forward_speed ks.forward_speed
#else                                /* an older kernel (--old) */
#define KS_time time
#define KS_y y
#define KS_wave_amplitude wave_amplitude
#define KS_wave_frequency wave_frequency
#define KS_forward_speed forward_speed
#endif

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int RUNS = 9, STEPS = 2000;
static double PERIODS = 10.0;     /* the profile starts at t ~ PERIODS Tp */
static volatile double sink;

static void sea_params_default(CatSeaParams *q, int mode, int regular, double U) {
    memset(q, 0, sizeof *q);
    q->memory_speed_terms = "stf";       /* the FMU's defaults (catamaran_slave.py) */
    q->memory_input_speed = 1.0;
    q->convect_memory = 1;
    q->excitation_form = CAT_EXC_PAPER;
    q->hull_interaction = CAT_HI_FULL;
    q->froude_krylov_form = CAT_FK_COMPLETE;
    q->validity = CAT_VALIDITY_WARN;
    q->viscous_damping_factor = 1.0;
    q->mode = mode;
    q->sea_state = regular ? CAT_SEA_REGULAR : CAT_SEA_JONSWAP;
    q->wave_amplitude = 0.03;
    q->wave_frequency = 6.5;
    q->significant_wave_height = 0.06;
    q->peak_period = 2.0 * M_PI / 4.5;
    q->peak_enhancement = 3.3;
    q->wave_seed = 1;
    q->wave_components = 150;
    q->wave_table = "";
    q->forward_speed = U;
    q->ramp_periods = 2.0;
    q->max_step_fraction = regular ? 0.01 : 0.15;
    q->point_x = 0.0;
}

#define PART(label, calls, body)                                                        \
    do {                                                                                \
        double v_[64], t0_;                                                              \
        int r_, k_;                                                                      \
        for (r_ = 0; r_ < RUNS; r_++) {                                                  \
            t0_ = now();                                                                 \
            for (k_ = 0; k_ < STEPS; k_++) { body; }                                     \
            v_[r_] = (now() - t0_) / STEPS * 1e6 * (calls);                              \
        }                                                                                \
        printf("%s %s %d %.4f\n", name, label, (int)(calls), median(v_, RUNS));          \
        parts += median(v_, RUNS);                                                       \
    } while (0)

/* the memory strategy: whole step and its parts */
static void profile_sea(const char *name, const CatDatabase *db, int mode, int regular,
                        double U, double dt) {
    CatSea s;
    CatSeaParams q;
    char err[CAT_ERRLEN];
    double total, parts = 0.0, v[64], t, y[4], h;
    int r, k, nsub, nx, ns;
    void *st;
    Detail o;
    CatSeaExcitation e;
    sea_params_default(&q, mode, regular, U);
    if (cat_sea_init(&s, db, &q, err)) { printf("ERROR %s\n", err); exit(1); }
    nx = s.hull.n_x;
    ns = s.ns;
    while (s.st.KS_time < PERIODS * q.peak_period)        /* t ~ PERIODS Tp: past the ramp */
        if (cat_sea_step(&s, dt, err)) { printf("ERROR %s\n", err); exit(1); }
    st = malloc(cat_sea_state_size(&s));
    cat_sea_get_state(&s, st);
    nsub = (int)ceil(dt / s.hmax - 1e-9);
    if (nsub < 1) nsub = 1;
    h = dt / nsub;
    printf("%s sizes components=%d stations=%d memory_states=%d levels=%d substeps=%d\n",
           name, s.sea.n, nx, s.st.n_memory, s.nlev, nsub);
    for (r = 0; r < RUNS; r++) {                       /* the whole step, from the same state */
        cat_sea_set_state(&s, st, cat_sea_state_size(&s), err);
        t = now();
        for (k = 0; k < STEPS; k++)
            if (cat_sea_step(&s, dt, err)) { printf("ERROR %s\n", err); exit(1); }
        v[r] = (now() - t) / STEPS * 1e6;
    }
    total = median(v, RUNS);
    printf("%s step 1 %.4f\n", name, total);
    t = s.st.KS_time;
    y[0] = s.st.KS_y[0]; y[1] = s.st.KS_y[1]; y[2] = s.st.KS_y[2]; y[3] = s.st.KS_y[3];
    /* per RK4 sub-step: the time vectors at t + h/2 (stages 2, 3) and t + h (stage 4); stage 1 at
     * t reuses the previous sub-step's (cached; computed again only after a state restore) */
#ifdef CAT_SEA_PHASE_ROTATION     /* issue 21: t + h/2 rotated from the exact vectors at t */
    PART("wave_phases", nsub, { s.cs_valid = 0; sink = cat_sea_time_vectors(&s, t); });
    cat_sea_phase_rotation(&s, 0.5 * h);
    PART("wave_phases_rotated", nsub, { s.cs_valid = 1; s.cs_exact = 1; s.cs_t = t;
                                        sink = cat_sea_time_vectors(&s, t + 0.5 * h); });
#else
    PART("wave_phases", 2 * nsub, { s.cs_valid = 0; sink = cat_sea_time_vectors(&s, t); });
#endif
    cat_sea_time_vectors(&s, t);
#ifdef CAT_SEA_STAGE_SHARING      /* issue 21: stage 3 reuses stage 2's row dot products */
    if (mode != CAT_LINEAR) {
        PART("station_tables", 3 * nsub, { s.sta_gen = s.cs_gen + 1;
                                           cat_sea_exciting_forces(&s, y[0], y[1], &e);
                                           sink = e.f3k; });
        PART("station_tables_reused", nsub, { cat_sea_exciting_forces(&s, y[0], y[1], &e);
                                              sink = e.f3k; });
    } else
#endif
    PART("station_tables", 4 * nsub, { cat_sea_exciting_forces(&s, y[0], y[1], &e);
                                       sink = e.f3k; });
    if (mode != CAT_LINEAR) {
        double yl[NY];
        PART("hydrostatic_lookup", 4 * nsub, { HYDROSTATIC_LOOKUP(yl); sink = yl[Y_H3]; });
    }
    /* the whole right-hand side less the two parts above: the memory read-out (a_inf, rho, m
     * at the level of each station), X' and the radiation force sums, the 2x2 solve */
    {
        double vr[64], t0;
        double yl[NY];
        for (r = 0; r < RUNS; r++) {
            double a = 0.0, b = 0.0;
            t0 = now();
            for (k = 0; k < STEPS; k++) {
                rhs(&s, t, y[0], y[1], y[2], y[3], s.Xre, s.Xim, s.Nst, &o, err);
                sink = o.a3;
            }
            a = now() - t0;
            t0 = now();
            for (k = 0; k < STEPS; k++) {           /* rhs's other calls: subtracted */
                cat_sea_exciting_forces(&s, y[0], y[1], &e);
                if (mode != CAT_LINEAR) HYDROSTATIC_LOOKUP(yl);
                sink = e.f3k + cat_sea_time_vectors(&s, t);
            }
            b = now() - t0;
            vr[r] = (a - b) / STEPS * 1e6 * 4 * nsub;
        }
        printf("%s memory_readout 4 %.4f\n", name, median(vr, RUNS));
        parts += median(vr, RUNS);
    }
#if defined(CAT_SEA_STATE_LAYOUT) || defined(CAT_STATE_LAYOUT)   /* issue 21: per pole, signal */
    PART("memory_etd", nsub, {
        double *N = s.Nst;                       /* the forcing rhs wrote */
        etd_stage(ns, N, s.Xre, s.Xim, s.etd, s.Tre, s.Tim);
        etd_stage(ns, N, s.Xre, s.Xim, s.etd, s.Sre, s.Sim);
        etd_stage3(ns, N, s.Nst, s.Tre, s.Tim, s.etd, s.Sre, s.Sim);
        memcpy(s.Sre, s.Xre, sizeof(double) * 2 * ns);     /* keep X: etd_end on a copy */
        memcpy(s.Sim, s.Xim, sizeof(double) * 2 * ns);
        etd_end(ns, N, s.etd, s.Sre, s.Sim);
        sink = s.Sre[0]; });
#else
    PART("memory_etd", nsub, {
        double *N = s.Nst;                       /* the forcing rhs wrote */
        etd_stage(nx, ns, N, s.Xre, s.Xim, s.etd, s.Tre, s.Tim);
        etd_stage(nx, ns, N, s.Xre, s.Xim, s.etd, s.Sre, s.Sim);
        etd_stage3(nx, ns, N, s.Nst, s.Tre, s.Tim, s.etd, s.Sre, s.Sim);
        memcpy(s.Sre, s.Xre, sizeof(double) * nx * ns);    /* keep X: etd_end on a copy */
        memcpy(s.Sim, s.Xim, sizeof(double) * nx * ns);
        etd_end(nx, ns, N, s.etd, s.Sre, s.Sim);
        sink = s.Sre[0]; });
#endif
    if (q.validity != CAT_VALIDITY_IGNORE) {
        CatValidityWave w;
#ifdef CAT_VALIDITY_STATIONS                 /* validity.h: the wave without a message buffer */
        PART("validity_wave", 1, { cat_sea_validity_wave(&s, t, dt, &w); sink = w.zr; });
#else
        char steep[CAT_VALIDITY_MSGLEN];
        PART("validity_wave", 1, { cat_sea_validity_wave(&s, t, dt, &w, steep); sink = w.zr; });
#endif
    }
    printf("%s rest 1 %.4f\n", name, total - parts);
    cat_sea_set_state(&s, st, cat_sea_state_size(&s), err);
    free(st);
    cat_sea_free(&s);
}

/* the frequency-radiation regular wave: per RK4 step (doStep of 10 internal steps / 10) */
static void profile_frequency(const char *name, const CatDatabase *db, int mode, double U) {
    CatSimulator s;
    CatSimState p = {0};
    char err[CAT_ERRLEN];
    double v[64], t, we = 6.5 + 6.5 * 6.5 * U / 9.81, dt10 = 10 * 0.01 * 2 * M_PI / we * (1 - 1e-6);
    int r, k;
    p.mode = mode;
    p.KS_wave_amplitude = 0.03;
    p.KS_wave_frequency = 6.5;
    p.KS_forward_speed = U;
    p.ramp_periods = 2.0;
    p.max_step_fraction = 0.01;
    p.validity = CAT_VALIDITY_WARN;
    p.froude_krylov_form = CAT_FK_COMPLETE;
    if (cat_sim_init(&s, db, &p, err)) { printf("ERROR %s\n", err); exit(1); }
    for (k = 0; k < 100; k++) cat_sim_step(&s, dt10, err);
    for (r = 0; r < RUNS; r++) {
        t = now();
        for (k = 0; k < STEPS / 10; k++)
            if (cat_sim_step(&s, dt10, err)) { printf("ERROR %s\n", err); exit(1); }
        v[r] = (now() - t) / (STEPS / 10) * 1e6 / 10.0;
    }
    printf("%s step 1 %.4f\n", name, median(v, RUNS));
    cat_sim_free(&s);
}

int main(int argc, char **argv) {
    CatDatabase db;
    char err[CAT_ERRLEN];
    double U = 0.226 * sqrt(9.81 * 3.0);
    if (argc != 4 && argc != 5) { fprintf(stderr, "usage: see the source\n"); return 2; }
    RUNS = atoi(argv[2]);
    STEPS = atoi(argv[3]);
    if (argc == 5) PERIODS = atof(argv[4]);
    if (RUNS < 1 || RUNS > 64 || STEPS < 10) { fprintf(stderr, "runs 1..64, steps >= 10\n"); return 2; }
    if (cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    profile_frequency("regular_frequency_qnl", &db, CAT_QUASI_NONLINEAR, U);
    profile_frequency("regular_frequency_linear", &db, CAT_LINEAR, U);
    profile_sea("regular_memory_qnl", &db, CAT_QUASI_NONLINEAR, 1, U, 0.01);
    profile_sea("jonswap150_memory_qnl", &db, CAT_QUASI_NONLINEAR, 0, U, 0.01);
    profile_sea("jonswap150_memory_linear", &db, CAT_LINEAR, 0, U, 0.01);
    cat_database_free(&db);
    return 0;
}
