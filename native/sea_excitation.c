/* The sea's exciting forces (fmu_src/irregular_excitation.py, sea_options.py): the per-speed
 * excitation tables of the wave components, the time vectors, the summed exciting forces and
 * their per-station densities, the elevation, the wave of the validity checks.  The sea is a
 * list of components (sea_state.c; a regular wave is a sea of one); the memory radiation
 * strategy (radiation_memory.c) takes its exciting forces from here.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sea.h"
#include "simulator.h"
#include "validity.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double sea_ramp(const CatSea *s, double t) { return cat_ramp(t, s->st.ks.ramp_duration); }

/* np.interp(d, levels, arange(n)) -> j, t (SeaSimulator._level_index) */
void cat_sea_level_index(const CatSea *s, double d, int *j, double *t) {
    const double *lv = s->hull.levels;
    int n = s->nlev, lo = 0, hi = n, i;
    double u;
    if (!(d >= lv[0])) u = 0.0;                       /* NaN: the stage is refused later */
    else if (d >= lv[n - 1]) u = n - 1;
    else {
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (d < lv[mid]) hi = mid; else lo = mid + 1;
        }
        i = lo - 1;
        u = lv[i] == d ? (double)i : 1.0 / (lv[i + 1] - lv[i]) * (d - lv[i]) + i;
    }
    *j = (int)u < n - 2 ? (int)u : n - 2;
    *t = u - *j;
}

/* SeaSimulator._set_speed_term_vector: (U/omega_e)(-a, a) of the diffraction speed terms, 0 for
 * the excitation forms without them (sea_options.has_speed_terms: only "paper") */
void cat_sea_speed_terms(CatSea *s) {
    int n = s->sea.n, j, on = s->p.excitation_form == CAT_EXC_PAPER;
    double U = s->st.ks.forward_speed;
    for (j = 0; j < n; j++) {
        s->uq[j] = on ? -U / s->we[j] * s->amp2[j] : 0.0;
        s->uq[n + j] = on ? U / s->we[j] * s->amp2[n + j] : 0.0;
    }
}

/* fmu_src/sea_options.py component_diffraction with hull_interaction "full" or "none" (the
 * isolated demi-hull coefficients): the sectional values v (section_values.c) of component j at
 * station i, draught c, with f_D in the excitation form of the sea (f_D at omega_e, at omega_0
 * for "zero_speed" -- the component's axis point --, the relative-motion force for
 * "relative_motion", scaled by omega_0/omega_e for "wave_frequency") */
static void component_values(const CatSea *s, int i, int c, int j, double v[NWC]) {
    const CatDatabase *db = s->db;
    const CatAxisPoint *pt = s->axis + j;
    int nd = db->n_d, nx = db->n_x, hi = s->p.hull_interaction;
    double w0 = s->sea.frequency[j], wt = hi == CAT_HI_NONE ? 0.0 : 1.0;
    size_t q = (size_t)i * nd + c, nk = db->n_k;
    if (s->p.excitation_form == CAT_EXC_RELATIVE_MOTION) {    /* excitation.py, eq. per level */
        double a3[3];
        int m;
        cat_section_values(db, pt, q, hi, wt, v);
        for (m = 0; m < 3; m++) {          /* a33 of the neighbours: d a33/dx (numpy.gradient) */
            int ii = i - 1 + m;
            a3[m] = ii >= 0 && ii < nx
                    ? cat_section_added_mass(db, pt, (size_t)ii * nd + c, hi, wt) : 0.0;
        }
        cat_section_relative_motion(db, s->hull.x, i, q, a3, s->beam_max, w0,
                                    s->st.ks.forward_speed, v);
        return;
    }
    /* the columns the sea uses, inline (once per component, station and level) */
    v[WR_FK] = cat_along_k(db->froude_krylov + q * nk, pt);
    v[WR_FKM] = cat_along_k(db->froude_krylov_moment + q * nk, pt);
    cat_section_diffraction(db, pt, q, hi, wt, &v[WR_FDRE], &v[WR_FDIM]);
    if (s->p.excitation_form == CAT_EXC_WAVE_FREQUENCY) {
        double r = w0 / s->we[j];
        v[WR_FDRE] *= r;
        v[WR_FDIM] *= r;
    }
}

/* SeaSimulator._steepness_check: the steepness message of the sea, "" if none: a regular wave
 * H/lambda > 1/7, an irregular sea Hs/lambda_p = 2 pi Hs/(g Tp^2) > 1/15 (Hs = 4 sqrt(m0) for a
 * table) */
void cat_sea_steepness(CatSea *s) {
    cat_waves_steepness(&s->sea, s->p.sea_state, s->k[0], s->p.significant_wave_height,
                        s->db->g, s->steepness, sizeof s->steepness);
}

/* SeaSimulator._prepare_speed: encounter frequencies, excitation tables (excitation_tables),
 * the static lookup tables and the time step */
/* a component outside the database range [lo, hi] of the wave frequency at this speed */
int cat_sea_outside(const CatSea *s, double lo, double hi, int j) {
    double f = s->sea.frequency[j];
    return f < lo * (1 - 1e-9) || f > hi * (1 + 1e-9);
}

/* excitation_tables (SeaSimulator._prepare_speed): wavenumbers, encounter frequencies, the
 * rows of the components per (station, level), the dropped energy, Y_rest and the peak */
int cat_sea_excitation_tables(CatSea *s, double lo, double hi, char *err) {
    const CatDatabase *db = s->db;
    const CatWaves *sea = &s->sea;
    double U = s->st.ks.forward_speed, g = db->g;
    int n = sea->n, nx = db->n_x, nd = db->n_d;
    int nl = s->nlev, pz = s->hull.prepended_zero;
    int complete = s->p.froude_krylov_form == CAT_FK_COMPLETE;
    int i, j, c, L;
    double *rows;
    L = s->L = (complete ? 6 : 4) * n;
    if (!s->k) {           /* once per instance: a speed change rewrites the same tables */
        s->k = malloc((size_t)n * (6 + 2 * nx) * sizeof(double));
        s->wave = calloc((size_t)nx * nl * L, sizeof(double));       /* the dry level: 0 */
        s->Y_rest = malloc(4 * (size_t)L * sizeof(double));
        s->Y_lin = malloc(12 * (size_t)(n > 0 ? n : 1) * sizeof(double));
        s->axis = malloc((size_t)(n > 0 ? n : 1) * sizeof *s->axis);
        if (!s->k || !s->wave || !s->Y_rest || !s->Y_lin || !s->axis) {
            cat_fail(err, "out of memory");
            return -1;
        }
    }
    memset(s->Y_rest, 0, 4 * (size_t)L * sizeof(double));
    s->we = s->k + n;
    s->amp2 = s->we + n;                    /* 2 n */
    s->uq = s->amp2 + 2 * n;                /* 2 n */
    s->Ec = s->uq + 2 * n;                  /* (n_x, n) */
    s->Es = s->Ec + (size_t)nx * n;
    for (j = 0; j < n; j++) {
        double f = sea->frequency[j];
        s->k[j] = f * f / g;                                   /* eq. (2) */
        s->we[j] = f + f * f / g * U;
        s->amp2[j] = s->amp2[n + j] = sea->amplitude[j];
    }
    cat_sea_speed_terms(s);
    for (i = 0; i < nx; i++)
        for (j = 0; j < n; j++) {
            double kx = s->hull.x[i] * s->k[j];
            s->Ec[(size_t)i * n + j] = cos(kx);
            s->Es[(size_t)i * n + j] = -sin(kx);
        }
    /* excitation_tables: rows (station, level) of Re, Im of f_FK e^{-ikx}, h = f_D e^{-ikx} and
     * (complete) i k m_FK e^{-ikx}; the d = 0 level zero (HullModel._pad) */
    rows = s->wave;
    /* every component's point of the axes: omega_e (radiation), the omega of f_D (omega_0 for
     * "zero_speed") and the wavenumber (section_values.c) */
    s->beam_max = cat_beam_max(db);
    for (j = 0; j < n; j++)
        cat_axis_point(db, s->we[j],
                       s->p.excitation_form == CAT_EXC_ZERO_SPEED ? sea->frequency[j] : s->we[j],
                       s->k[j], s->axis + j);
    for (i = 0; i < nx; i++)                   /* row by row: contiguous writes */
        for (c = 0; c < nd; c++) {
            int lv = c + pz;
            double *r = rows + ((size_t)i * nl + lv) * L;
            for (j = 0; j < n; j++) {
                double ph_c = s->Ec[(size_t)i * n + j], ph_s = s->Es[(size_t)i * n + j];
                double v[NWC], fk, fr, fi;
                component_values(s, i, c, j, v);
                fk = v[WR_FK]; fr = v[WR_FDRE]; fi = v[WR_FDIM];
                if (lv == 0) fk = fr = fi = 0.0;
                r[j] = fk * ph_c;                          /* f_FK e^{-ikx} */
                r[n + j] = fk * ph_s;
                r[2 * n + j] = fr * ph_c - fi * ph_s;      /* h = f_D e^{-ikx} */
                r[3 * n + j] = fr * ph_s + fi * ph_c;
                if (complete) {                            /* i k m_FK e^{-ikx} */
                    double km = s->k[j] * (lv == 0 ? 0.0 : v[WR_FKM]);
                    r[4 * n + j] = -(km * ph_s);
                    r[5 * n + j] = km * ph_c;
                }
            }
        }
    {   /* _force_components: the components outside the axes have no force (columns 0) */
        double e_all = 0.0, e_out = 0.0, kept;
        int nb = L / n, b;
        for (j = 0; j < n; j++) {
            double e = sea->amplitude[j] * sea->amplitude[j];
            e_all += e;
            if (!cat_sea_outside(s, lo, hi, j)) continue;
            e_out += e;
            for (i = 0; i < nx * nl; i++)
                for (b = 0; b < nb; b++) rows[(size_t)i * L + (size_t)b * n + j] = 0.0;
        }
        kept = e_all > 0 ? 1.0 - e_out / e_all : 1.0;
        s->dropped = 1.0 - (1.0 - sea->dropped_energy_fraction) * kept;
    }
    for (i = 0; i < nx; i++) {                          /* Y_rest = wb @ rows(d_rest) */
        int jj;
        double t;
        const double *r;
        cat_sea_level_index(s, s->hull.d_rest[i], &jj, &t);
        r = rows + ((size_t)i * nl + jj) * L;           /* the next level's row: r + L */
        for (c = 0; c < 4; c++) {
            double wv = s->wb[c * nx + i];
            if (wv == 0.0) continue;
            for (j = 0; j < L; j++)
                s->Y_rest[(size_t)c * L + j] += wv * (r[j] + t * (r[L + j] - r[j]));
        }
    }
    {   /* linear mode: the rows of each force folded once (their signs and the FK moment),
         * cs rows f3k, f5k, f3d, f5d, then cq rows f3d, f5d (cat_sea_exciting_forces) */
        const double *Y = s->Y_rest;
        double *V = s->Y_lin;
        int n2 = 2 * n;
        for (j = 0; j < n2; j++) {
            V[j] = Y[j];
            V[n2 + j] = -Y[L + j] + (L > 2 * n2 ? Y[2 * n2 + j] : 0.0);
            V[2 * n2 + j] = Y[n2 + j];
            V[3 * n2 + j] = -Y[L + n2 + j];
            V[4 * n2 + j] = Y[2 * (size_t)L + n2 + j];
            V[5 * n2 + j] = Y[n2 + j] - Y[3 * (size_t)L + n2 + j];
        }
    }
    {   /* the peak: the component nearest the spectral peak frequency */
        int ipk = 0;
        for (j = 1; j < n; j++)
            if (fabs(sea->frequency[j] - sea->peak_frequency)
                < fabs(sea->frequency[ipk] - sea->peak_frequency)) ipk = j;
        s->peak_we = n ? s->we[ipk] : 1.0;
        s->k_peak = pow(sea->peak_frequency, 2.0) / g;
    }
    return 0;
}

void cat_sea_phase_reference(CatSea *s, double t_ref, const double *theta_ref) {
    int j, n = s->sea.n;
    s->cs_valid = 0;
    s->zb_valid = 0;                                 /* the bound of zeta (the phases) */
    s->st.t_ref = t_ref;
    if (theta_ref != s->theta_ref) memcpy(s->theta_ref, theta_ref, (size_t)n * sizeof(double));
    for (j = 0; j < n; j++) {
        s->phase0[j] = s->theta_ref[j];
        s->phase0[n + j] = s->theta_ref[j] - 0.5 * M_PI;
    }
}

void cat_sea_theta(const CatSea *s, double t, double *out) {      /* _theta */
    cat_waves_theta(s->sea.n, s->we, s->st.t_ref, s->theta_ref, t, out);
}

/* ------------------------------------------------------------------ time vectors, forces */
/* the rotation factors (cos, sin)(omega_e hh) of the mid-stage time vectors */
void cat_sea_phase_rotation(CatSea *s, double hh) {
    int n = s->sea.n, j;
    if (hh == s->rot_dt) return;
    for (j = 0; j < n; j++) {
        s->rot[j] = cos(s->we[j] * hh);
        s->rot[n + j] = sin(s->we[j] * hh);
    }
    s->rot_dt = hh;
}

/* _time_vectors: cs = R (a cos theta, a sin theta), cq = R (U/omega_e)(-a sin, a cos).  At the
 * mid-stage time t = t_a + hh of an exact evaluation at t_a (RK4 stages 2, 3) the unit phasors
 * (cos theta, cos(theta - pi/2)) of t_a are rotated by omega_e hh (issue 21: one complex
 * product per component instead of two cosines); no drift: every rotation starts from exact
 * cosines (stage 1's, at the sub-step start: exact there, cached or recomputed, so a restored
 * state replays to the bit), and the phase error of one rotation, omega_e (fl(t_a + hh) - t_a
 * - hh) <= omega_e ulp(t) / 2 plus a few ulp, is that of the exact cosine's argument
 * omega_e (t - t_ref) itself */
static void time_vectors_scale(CatSea *s, double R, int j, double c0, double c1) {
    int n = s->sea.n;
    if (R != 1.0) {
        s->cs[j] = c0 * (s->amp2[j] * R); s->cs[n + j] = c1 * (s->amp2[n + j] * R);
        s->cq[j] = c1 * (s->uq[j] * R); s->cq[n + j] = c0 * (s->uq[n + j] * R);
    } else {
        s->cs[j] = c0 * s->amp2[j]; s->cs[n + j] = c1 * s->amp2[n + j];
        s->cq[j] = c1 * s->uq[j]; s->cq[n + j] = c0 * s->uq[n + j];
    }
}

double cat_sea_time_vectors(CatSea *s, double t) {
    int n = s->sea.n, j;
    double R = sea_ramp(s, t), dt = t - s->st.t_ref;
    if (s->cs_valid && t == s->cs_t && s->st.t_ref == s->cs_tref) return R;  /* RK4 stages 2, 3 */
    if (s->cs_valid && s->cs_exact && s->rot_dt > 0.0 && s->st.t_ref == s->cs_tref
        && t == s->cs_t + s->rot_dt) {                  /* the rotation of the exact phasors */
        const double *u = s->unit, *cr = s->rot, *sr = s->rot + n;
        s->cs_t = t;
        s->cs_exact = 0;
        s->cs_gen++;
        for (j = 0; j < n; j++)
            time_vectors_scale(s, R, j, u[j] * cr[j] - u[n + j] * sr[j],
                               u[n + j] * cr[j] + u[j] * sr[j]);
        return R;
    }
    s->cs_valid = 1;
    s->cs_exact = 1;
    s->cs_gen++;
    s->cs_t = t;
    s->cs_tref = s->st.t_ref;
    for (j = 0; j < n; j++) {
        double c0 = cos(s->we[j] * dt + s->phase0[j]);
        double c1 = cos(s->we[j] * dt + s->phase0[n + j]);
        s->unit[j] = c0;
        s->unit[n + j] = c1;
        time_vectors_scale(s, R, j, c0, c1);
    }
    return R;
}

/* one station's exciting-force densities (irregular_excitation.exciting_forces before the
 * quadrature) at level fraction t between its rows G (level j) and G1 (j + 1): the dot products
 * of each row with the time vectors, o = FK . cs, h . cs, h . cq, (i k m_FK) . cs, are
 * a (row G) and b (row G1), the densities a + t (b - a) (issue 21: RK4 stages 2 and 3 share
 * the time vectors, so a station at the same level in both reuses a, b: station_excitation).
 * Partial sums in SSE2 lanes on x86-64 (4 AVX lanes where the CPU has AVX), plain C elsewhere
 * in the SSE2 lane order (the hot loop of the kernel: 8 flops per component and row) */
#if defined(__SSE2__) && !defined(CAT_NO_SIMD)     /* CAT_NO_SIMD: the portable loop (tested) */
#include <emmintrin.h>
static void station_dots(const double *G, const double *cs, const double *cq, int n2,
                         int complete, double o[4]) {
    const double *Gd = G + n2, *Gm = G + 2 * n2;
    __m128d f = _mm_setzero_pd(), d = f, q = f, m = f;
    double r[2];
    int j;
    for (j = 0; j < n2; j += 2) {                 /* n2 = 2 n is even */
        __m128d c = _mm_loadu_pd(cs + j), h = _mm_loadu_pd(Gd + j);
        f = _mm_add_pd(f, _mm_mul_pd(_mm_loadu_pd(G + j), c));
        d = _mm_add_pd(d, _mm_mul_pd(h, c));
        q = _mm_add_pd(q, _mm_mul_pd(h, _mm_loadu_pd(cq + j)));
    }
    if (complete)
        for (j = 0; j < n2; j += 2)
            m = _mm_add_pd(m, _mm_mul_pd(_mm_loadu_pd(Gm + j), _mm_loadu_pd(cs + j)));
    _mm_storeu_pd(r, f); o[0] = r[0] + r[1];
    _mm_storeu_pd(r, d); o[1] = r[0] + r[1];
    _mm_storeu_pd(r, q); o[2] = r[0] + r[1];
    _mm_storeu_pd(r, m); o[3] = r[0] + r[1];
}

/* issue 21: the same loop in 4 AVX lanes where the CPU has AVX (a runtime check, so that the one
 * binary runs on any x86-64; CAT_NO_AVX: the SSE2 loop, tested); lanes j mod 4, then (0 + 1) +
 * (2 + 3).  Not on Windows: mingw-w64 gcc does not align the stack to 32 bytes for spilled AVX
 * registers (GCC bug 54412), so the win64 DLL keeps the SSE2 loop */
#if defined(__GNUC__) && defined(__x86_64__) && !defined(_WIN32) && !defined(CAT_NO_AVX)
#include <immintrin.h>
#define CAT_HAVE_AVX_PATH 1
__attribute__((target("avx")))
static void station_dots_avx(const double *G, const double *cs, const double *cq, int n2,
                             int complete, double o[4]) {
    const double *Gd = G + n2, *Gm = G + 2 * n2;
    __m256d f = _mm256_setzero_pd(), d = f, q = f, m = f;
    double r[4], of = 0.0, od = 0.0, oq = 0.0, om = 0.0;
    int j, j4 = n2 & ~3;
    for (j = 0; j < j4; j += 4) {
        __m256d c = _mm256_loadu_pd(cs + j), h = _mm256_loadu_pd(Gd + j);
        f = _mm256_add_pd(f, _mm256_mul_pd(_mm256_loadu_pd(G + j), c));
        d = _mm256_add_pd(d, _mm256_mul_pd(h, c));
        q = _mm256_add_pd(q, _mm256_mul_pd(h, _mm256_loadu_pd(cq + j)));
    }
    if (complete)
        for (j = 0; j < j4; j += 4)
            m = _mm256_add_pd(m, _mm256_mul_pd(_mm256_loadu_pd(Gm + j),
                                               _mm256_loadu_pd(cs + j)));
    for (j = j4; j < n2; j++) {                   /* the last (n2 mod 4) terms */
        of += G[j] * cs[j]; od += Gd[j] * cs[j]; oq += Gd[j] * cq[j];
        if (complete) om += Gm[j] * cs[j];
    }
    _mm256_storeu_pd(r, f); o[0] = ((r[0] + r[1]) + (r[2] + r[3])) + of;
    _mm256_storeu_pd(r, d); o[1] = ((r[0] + r[1]) + (r[2] + r[3])) + od;
    _mm256_storeu_pd(r, q); o[2] = ((r[0] + r[1]) + (r[2] + r[3])) + oq;
    _mm256_storeu_pd(r, m); o[3] = ((r[0] + r[1]) + (r[2] + r[3])) + om;
}

static int cpu_has_avx(void) {           /* once (a benign race: every thread finds the same) */
    static int have = -1;
    if (have < 0) {
        __builtin_cpu_init();
        have = __builtin_cpu_supports("avx") ? 1 : 0;
    }
    return have;
}
#endif
#else
static void station_dots(const double *G, const double *cs, const double *cq, int n2,
                         int complete, double o[4]) {
    const double *Gd = G + n2, *Gm = G + 2 * n2;
    double f0 = 0, f1 = 0, d0 = 0, d1 = 0, q0 = 0, q1 = 0, m0 = 0, m1 = 0;
    int j;
    for (j = 0; j < n2; j += 2) {                 /* n2 = 2 n is even */
        f0 += G[j] * cs[j]; f1 += G[j + 1] * cs[j + 1];
        d0 += Gd[j] * cs[j]; d1 += Gd[j + 1] * cs[j + 1];
        q0 += Gd[j] * cq[j]; q1 += Gd[j + 1] * cq[j + 1];
    }
    if (complete)
        for (j = 0; j < n2; j += 2) {
            m0 += Gm[j] * cs[j];
            m1 += Gm[j + 1] * cs[j + 1];
        }
    o[0] = f0 + f1; o[1] = d0 + d1; o[2] = q0 + q1; o[3] = m0 + m1;
}
#endif

static void row_dots(const double *G, const double *cs, const double *cq, int n2, int complete,
                     double o[4]) {
#ifdef CAT_HAVE_AVX_PATH
    if (cpu_has_avx()) { station_dots_avx(G, cs, cq, n2, complete, o); return; }
#endif
    station_dots(G, cs, cq, n2, complete, o);
}

/* the stations' exciting-force densities (irregular_excitation.exciting_forces before the
 * quadrature) at the draught of eq. (3) (at rest: the at-rest draught) and their sums */
static void station_excitation(CatSea *s, double y3, double y5, int at_rest, CatSeaExcitation *e,
                               double *dens) {
    const double *x = s->hull.x, *wb = s->wb, *cs = s->cs, *cq = s->cq;
    int nx = s->hull.n_x, n = s->sea.n, n2 = 2 * n, L = s->L, nl = s->nlev, i;
    double sfk = 0, sfk_x = 0, sd = 0, sd_x = 0, sq = 0, sq_e = 0, sq_ex = 0, sm = 0, ncl = 0;
    double top = s->hull.levels[nl - 1];
    for (i = 0; i < nx; i++) {
        const double *Ec = s->Ec + (size_t)i * n, *Es = s->Es + (size_t)i * n, *G;
        double *ab = s->sta_ab + 9 * (size_t)i;     /* zeta, row dots a[4], b[4] (cached) */
        double zeta, d, tt, pfk, pd, pq, w = wb[i], of[4];
        int j, k, fresh = s->sta_gen != s->cs_gen;  /* the time vectors changed */
        if (fresh) ab[0] = cat_dot(Ec, cs, n) + cat_dot(Es, cs + n, n);
        zeta = ab[0];
        d = at_rest ? s->hull.d_rest[i] : s->hull.d_rest[i] + zeta - (y3 - x[i] * y5);
        ncl += (d < 0.0) || (d > top);
        cat_sea_level_index(s, d, &j, &tt);
        G = s->wave + ((size_t)i * nl + j) * L;
        if (fresh || s->sta_lev[i] != j) {           /* else: stage 3 at stage 2's level */
            row_dots(G, cs, cq, n2, L > 2 * n2, ab + 1);
            row_dots(G + L, cs, cq, n2, L > 2 * n2, ab + 5);
            s->sta_lev[i] = j;
        }
        for (k = 0; k < 4; k++) of[k] = ab[1 + k] + tt * (ab[5 + k] - ab[1 + k]);
        pfk = of[0];
        pd = of[1];
        pq = of[2];
        sfk += w * pfk; sfk_x += w * x[i] * pfk;
        sd += w * pd; sd_x += w * x[i] * pd;
        sq += w * pq;
        if (i == 0 || i == nx - 1) {
            double sg = i == 0 ? -1.0 : 1.0;
            sq_e += sg * pq; sq_ex += sg * x[i] * pq;
        }
        sm += w * of[3];
        s->lev_j[i] = j;                   /* the level of the memory read-out of the stage */
        s->lev_t[i] = tt;
        if (dens) { dens[4 * i] = of[0]; dens[4 * i + 1] = of[1]; dens[4 * i + 2] = of[2];
                    dens[4 * i + 3] = of[3]; }
    }
    s->sta_gen = s->cs_gen;
    e->f3k = sfk;
    e->f3d = sd + sq_e;
    e->f5k = -sfk_x + sm;
    e->f5d = -sd_x + sq - sq_ex;
    e->ncl = ncl;
}

void cat_sea_exciting_forces(CatSea *s, double y3, double y5, CatSeaExcitation *e) {
    if (s->p.mode == CAT_LINEAR) {        /* the rows at rest, summed once per speed (Y_rest) */
        /* and folded per force (Y_lin): one pass over cs with four sums, one over cq with two,
         * each in two interleaved halves (issue 21: 6 dot products of 2n instead of 8) */
        const double *V = s->Y_lin, *cs = s->cs, *cq = s->cq;
        int n2 = 2 * s->sea.n, j;
        double a[4][2] = {{0}}, b[2][2] = {{0}};
        for (j = 0; j < n2; j += 2) {             /* n2 = 2 n is even */
            int k;
            for (k = 0; k < 4; k++) {
                a[k][0] += V[k * n2 + j] * cs[j];
                a[k][1] += V[k * n2 + j + 1] * cs[j + 1];
            }
            for (k = 0; k < 2; k++) {
                b[k][0] += V[(4 + k) * n2 + j] * cq[j];
                b[k][1] += V[(4 + k) * n2 + j + 1] * cq[j + 1];
            }
        }
        e->f3k = a[0][0] + a[0][1];
        e->f5k = a[1][0] + a[1][1];
        e->f3d = (a[2][0] + a[2][1]) + (b[0][0] + b[0][1]);
        e->f5d = (a[3][0] + a[3][1]) + (b[1][0] + b[1][1]);
        e->ncl = 0.0;
        return;
    }
    station_excitation(s, y3, y5, 0, e, NULL);
}

void cat_sea_station_densities(CatSea *s, double t, double y3, double y5, double *dens) {
    CatSeaExcitation e;
    cat_sea_time_vectors(s, t);
    station_excitation(s, y3, y5, s->p.mode == CAT_LINEAR, &e, dens);
}

/* ------------------------------------------------------------------ outputs */
double cat_sea_elevation(CatSea *s, double xp) {       /* wave_elevation (cs of time_vectors) */
    return cat_waves_elevation(s->sea.n, s->k, s->cs, xp);
}

/* zeta at the stations at time zb_tv (the time vectors there: cat_sea_time_vectors is a cache
 * hit), max |zeta_i| kept as the start of the bound (sea_zeta_bound) */
static const double *sea_station_zeta(void *ctx) {
    CatSea *s = ctx;
    int nx = s->hull.n_x, n = s->sea.n, i;
    double zr = 0.0;
    cat_sea_time_vectors(s, s->zb_tv);
    for (i = 0; i < nx; i++) {        /* (d_rest + zeta) - d_rest as _time_terms gives it */
        double z = cat_waves_elevation_rows(n, s->Ec + (size_t)i * n, s->Es + (size_t)i * n,
                                            s->cs);
        s->zeta[i] = (s->hull.d_rest[i] + z) - s->hull.d_rest[i];
        if (fabs(s->zeta[i]) > zr) zr = fabs(s->zeta[i]);
    }
    if (s->zb_tv >= s->st.ks.ramp_duration) {         /* ramp 1: the bound may start here */
        int j;
        s->zb_valid = 1;
        s->zb_t = s->zb_tv;
        s->zb_max = zr;
        s->zb_rate = s->zb_asum = 0.0;
        for (j = 0; j < n; j++) {
            s->zb_rate += fabs(s->amp2[j] * s->we[j]);
            s->zb_asum += fabs(s->amp2[j]);
        }
    }
    return s->zeta;
}

/* an upper bound of max_i |zeta_i(t)| after the ramp: |zeta_i(t_b)| + |t - t_b| sum a_j |w_e,j|
 * (|d zeta_i / dt| <= sum a_j |w_e,j|), with a margin for the rounding of the computed zeta
 * (1e-9 sum a_j, >> n eps sum a_j + sum a_j w_e ulp(t)): the validity checks compare the
 * draughts with their limits through this bound first (validity.c largest_draught), so they
 * reach the stations only when the bound does not decide; -1: no bound (compute zeta) */
static double sea_zeta_bound(const CatSea *s, double t) {
    if (!s->zb_valid || t < s->st.ks.ramp_duration) return -1.0;
    return (s->zb_max + fabs(t - s->zb_t) * s->zb_rate) * (1.0 + 1e-12) + 1e-9 * s->zb_asum;
}

/* SeaSimulator.validity_wave(t): zeta at the stations (the summed, ramped components), its
 * largest |zeta| and the sea's steepness message */
void cat_sea_validity_wave(void *ctx, double t, double dt, CatValidityWave *w) {
    CatSea *s = ctx;
    int nx = s->hull.n_x, i;
    (void)dt;
    cat_sea_time_vectors(s, t);
    w->zeta = NULL;
    w->stations = NULL;
    w->ctx = NULL;
    if (s->sta_gen == s->cs_gen) {
        /* the station pass of the last stage had these time vectors (QNL: stage 4 ends the
         * step): its zeta, the same dot products (issue 21) */
        w->zr = 0.0;
        for (i = 0; i < nx; i++) {    /* (d_rest + zeta) - d_rest as _time_terms gives it */
            s->zeta[i] = (s->hull.d_rest[i] + s->sta_ab[9 * (size_t)i]) - s->hull.d_rest[i];
            if (fabs(s->zeta[i]) > w->zr) w->zr = fabs(s->zeta[i]);
        }
        w->zeta = s->zeta;
    } else {
        /* linear mode (no station pass): the bound of |zeta| first, zeta at the stations only
         * when a check needs them (issue 21: the same statuses and messages, fewer passes) */
        double b = sea_zeta_bound(s, t);
        s->zb_tv = t;
        if (b >= 0.0) {
            w->zr = b;
            w->stations = sea_station_zeta;
            w->ctx = s;
        } else {
            const double *z = sea_station_zeta(s);
            w->zr = 0.0;
            for (i = 0; i < nx; i++)
                if (fabs(z[i]) > w->zr) w->zr = fabs(z[i]);
            w->zeta = s->zeta;
        }
    }
    w->hull = &s->hull;
    w->linear = s->p.mode == CAT_LINEAR;
    w->steepness = s->steepness[0] ? s->steepness : NULL;
    w->encounter_period = 2.0 * M_PI / s->peak_we;
}
