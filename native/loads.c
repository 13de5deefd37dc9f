/* The sectional loads (loads.h): the C twin of fmu_src/section_loads.py cut_rule and
 * LoadOperator (docs/loads.md s. 2), and the StationForces container of
 * fmu_src/station_forces.py. */
#include "loads.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "section_values.h"

int cat_station_forces_alloc(CatStationForces *f, int n_x) {
    memset(f, 0, sizeof *f);
    f->q = calloc(4 * (size_t)CAT_N_PARTS * (size_t)(n_x > 0 ? n_x : 1), sizeof(double));
    if (!f->q) return -1;
    f->n_x = n_x;
    f->m = f->q + (size_t)CAT_N_PARTS * n_x;
    f->P = f->m + (size_t)CAT_N_PARTS * n_x;
    f->G = f->P + (size_t)CAT_N_PARTS * n_x;
    return 0;
}

void cat_station_forces_free(CatStationForces *f) {
    free(f->q);
    memset(f, 0, sizeof *f);
}

void cat_station_forces_resultant(const CatStationForces *f, int p, const double *x,
                                  const double *w, double *f3, double *f5) {
    const double *q = f->q + (size_t)p * f->n_x, *m = f->m + (size_t)p * f->n_x;
    const double *P = f->P + (size_t)p * f->n_x;
    double a = 0.0, b = 0.0;
    int i;
    for (i = 0; i < f->n_x; i++) {
        a += w[i] * q[i] + P[i];
        b += -(w[i] * x[i]) * q[i] - x[i] * P[i] + w[i] * m[i];
    }
    *f3 = a;
    *f5 = b;
}

void cat_station_forces_load_densities(const CatStationForces *f, double *F, double *G,
                                       double *mu) {
    int n = f->n_x, i, p;
    for (i = 0; i < n; i++) {          /* the sums over the parts in PARTS order, as Python */
        double a = 0.0, g = 0.0, m = 0.0;
        for (p = 0; p < CAT_N_PARTS; p++) {
            a += f->q[(size_t)p * n + i];
            g += f->G[(size_t)p * n + i];
            m += f->m[(size_t)p * n + i];
        }
        F[i] = a;
        G[i] = g;
        mu[i] = m - g;
    }
}

/* numpy.searchsorted(x, v, side="right") - 1: the last station at or aft of v (-1: none) */
static int segment_of(const double *x, int n, double v) {
    int lo = 0, hi = n;              /* the first index with x[i] > v */
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (x[mid] <= v) lo = mid + 1; else hi = mid;
    }
    return lo - 1;
}

/* cut_rule (L1), (L2): the rows shear S, moment Mo, at_cut A (n_x each) of one cut x0 and its
 * clip offset x0c - x0 */
static void cut_rows(const double *x, int n, double x0, double *S, double *Mo, double *A,
                     double *clip_offset) {
    int j = segment_of(x, n, x0), s, jc;
    double xc, tc;
    memset(S, 0, (size_t)n * sizeof(double));
    memset(A, 0, (size_t)n * sizeof(double));
    for (s = 0; s < n - 1; s++)
        if (s > j) {                                 /* segment s wholly forward of the cut */
            double half = 0.5 * (x[s + 1] - x[s]);
            S[s] += half;
            S[s + 1] += half;
        }
    for (s = 0; s < n; s++) Mo[s] = S[s] * (x[s] - x0);
    if (j >= 0 && j <= n - 2) {                      /* the cut splits segment j */
        double L1 = x[j + 1] - x0, t = (x0 - x[j]) / (x[j + 1] - x[j]);
        S[j] += 0.5 * L1 * (1.0 - t);
        S[j + 1] += 0.5 * L1 * (1.0 + t);
        Mo[j + 1] += 0.5 * L1 * L1;
    }
    xc = x0 < x[0] ? x[0] : (x0 > x[n - 1] ? x[n - 1] : x0);
    jc = segment_of(x, n, xc);
    if (jc < 0) jc = 0;
    if (jc > n - 2) jc = n - 2;
    tc = (xc - x[jc]) / (x[jc + 1] - x[jc]);
    A[jc] = 1.0 - tc;
    A[jc + 1] += tc;
    *clip_offset = xc - x0;
}

int cat_loads_init(CatLoads *L, const double *x, int n_x, const double *x0, int n_cut,
                   const double *mass_per_length, double x_cg, char *err) {
    int n = n_x, nr = 3 * n_x + 4, c, i;
    double *S, *Mo, *A;
    memset(L, 0, sizeof *L);
    if (n < 2) {
        cat_fail(err, "station positions x must be a 1-D array of at least 2 values (got %d)",
                 n);
        return -1;
    }
    for (i = 0; i < n; i++)
        if (!isfinite(x[i]) || (i > 0 && !(x[i] > x[i - 1]))) {
            cat_fail(err, "station positions x must be finite and strictly increasing (aft to "
                     "forward)");
            return -1;
        }
    for (c = 0; c < n_cut; c++)
        if (!isfinite(x0[c])) {
            cat_fail(err, "cut positions x0 must be finite numbers (got %.17g)", x0[c]);
            return -1;
        }
    for (i = 0; i < n; i++)
        if (!isfinite(mass_per_length[i])) {
            cat_fail(err, "mass_per_length has non-finite values");
            return -1;
        }
    L->W = calloc((size_t)nr * 2 * (n_cut > 0 ? n_cut : 1) + 3 * (size_t)n, sizeof(double));
    if (!L->W) { cat_fail(err, "out of memory"); return -1; }
    L->n_x = n;
    L->n_cut = n_cut;
    S = L->W + (size_t)nr * 2 * (n_cut > 0 ? n_cut : 1);
    Mo = S + n;
    A = Mo + n;
    for (c = 0; c < n_cut; c++) {
        /* the columns Q_c (row c of the transposed matrix) and M_c (row n_cut + c) */
        double *wq = L->W + (size_t)c * nr, *wm = L->W + (size_t)(n_cut + c) * nr, off;
        double sm = 0.0, mm = 0.0, smx = 0.0, mmx = 0.0;
        int fwd = x_cg >= x0[c];                   /* a load at the cut belongs forward */
        cut_rows(x, n, x0[c], S, Mo, A, &off);
        for (i = 0; i < n; i++) {
            double m = mass_per_length[i];
            wq[i] = S[i];                          /* f */
            wm[i] = -Mo[i];
            wq[n + i] = -A[i];                     /* G (L3): G(bow) - G(x0c) */
            wm[n + i] = S[i] + off * A[i];         /* -(bow - x0) G(bow) + (x0c - x0) G(x0c) */
            wm[2 * n + i] = S[i];                  /* mu */
            sm += S[i] * m; mm += Mo[i] * m;
            smx += S[i] * (m * x[i]); mmx += Mo[i] * (m * x[i]);
        }
        wq[n + n - 1] += 1.0;
        wm[n + n - 1] -= x[n - 1] - x0[c];
        wq[3 * n] = -sm;                            /* -m (g + a3) */
        wm[3 * n] = mm;
        wq[3 * n + 1] = smx;                        /* + m x a5 */
        wm[3 * n + 1] = -mmx;
        wq[3 * n + 2] = fwd ? 1.0 : 0.0;            /* F3 at x_cg */
        wm[3 * n + 2] = fwd ? -(x_cg - x0[c]) : 0.0;
        wm[3 * n + 3] = fwd ? 1.0 : 0.0;            /* F5 */
    }
    return 0;
}

void cat_loads_free(CatLoads *L) {
    free(L->W);
    memset(L, 0, sizeof *L);
}

void cat_loads_evaluate(const CatLoads *L, const double *f, const double *G, const double *mu,
                        double a3, double a5, double g, double F3, double F5, double *Q,
                        double *M) {
    int n = L->n_x, nr = 3 * n + 4, k, i;
    for (k = 0; k < 2 * L->n_cut; k++) {
        const double *w = L->W + (size_t)k * nr;
        double s = 0.0;
        for (i = 0; i < n; i++) s += f[i] * w[i] + G[i] * w[n + i] + mu[i] * w[2 * n + i];
        s += (g + a3) * w[3 * n] + a5 * w[3 * n + 1] + F3 * w[3 * n + 2] + F5 * w[3 * n + 3];
        if (k < L->n_cut) Q[k] = s; else M[k - L->n_cut] = s;
    }
}

/* still_water_density: b (1 + c0 + c1 x), b = n rho g S(d_rest), (c0, c1) such that the whole
 * has the weight's force and moment (trapezoidal rule) */
static void still_water_density(const CatHull *h, const double *m, double *out) {
    const CatDatabase *db = h->db;
    const double *x = h->x, *w = h->w;
    int n = h->n_x, i;
    double rgn = db->rho * db->g * db->n_hulls, j00 = 0, j01 = 0, j11 = 0, r0 = 0, r1 = 0, det;
    double c0, c1;
    for (i = 0; i < n; i++) {
        double b = rgn * cat_interp_clipped(h->fine, h->S_fine + (size_t)i * h->n_fine,
                                            h->n_fine, h->d_rest[i]);
        double r = m[i] * db->g - b;
        out[i] = b;
        j00 += w[i] * b; j01 += w[i] * (b * x[i]); j11 += w[i] * (b * x[i] * x[i]);
        r0 += w[i] * r; r1 += w[i] * (r * x[i]);
    }
    det = j00 * j11 - j01 * j01;
    c0 = (j11 * r0 - j01 * r1) / det;
    c1 = (j00 * r1 - j01 * r0) / det;
    for (i = 0; i < n; i++) out[i] = out[i] * (1.0 + c0 + c1 * x[i]);
}

int cat_time_loads_init(CatTimeLoads *T, const CatHull *h, double load_x, double point_x,
                        int enabled, char *err) {
    const CatDatabase *db = h->db;
    int n = h->n_x, k;
    double hw = db->wetdeck_height;
    memset(T, 0, sizeof *T);
    T->n_x = n;
    T->load_x = load_x;
    T->point_x = point_x;
    T->enabled = enabled;
    T->wet_deck = db->n_hulls > 1 && isfinite(hw) && hw > 0.0;     /* wet_deck_height */
    T->wetdeck_height = hw;
    T->x_pt[0] = h->x_bow;
    T->x_pt[1] = point_x;
    for (k = 0; k < 2; k++)         /* rest_draught_at: d(x, 0) = T + s0 + sinkage + (t0 + trim) x */
        T->d_rest_pt[k] = db->design_draught + h->static_offset[0] + h->sinkage
                          + (h->static_offset[1] + h->trim) * T->x_pt[k];
    T->have_loads = db->has_mass_per_length;
    if (!T->have_loads) return 0;
    if (cat_station_forces_alloc(&T->sf, n)) { cat_fail(err, "out of memory"); return -1; }
    T->F = malloc(3 * (size_t)n * sizeof(double));
    if (!T->F) { cat_time_loads_free(T); cat_fail(err, "out of memory"); return -1; }
    T->G = T->F + n;
    T->mu = T->G + n;
    if (cat_loads_init(&T->op, h->x, n, &T->load_x, 1, db->mass_per_length, 0.0, err)) {
        cat_time_loads_free(T);
        return -1;
    }
    still_water_density(h, db->mass_per_length, T->F);
    memset(T->G, 0, 2 * (size_t)n * sizeof(double));
    cat_loads_evaluate(&T->op, T->F, T->G, T->mu, 0.0, 0.0, db->g, 0.0, 0.0, &T->still_q,
                       &T->still_m);
    return 0;
}

void cat_time_loads_free(CatTimeLoads *T) {
    cat_loads_free(&T->op);
    if (T->sf.q) cat_station_forces_free(&T->sf);
    free(T->F);
    memset(T, 0, sizeof *T);
}

void cat_time_loads_outputs(const CatTimeLoads *T, double ext3, double ext5,
                            double out[N_OUTPUTS]) {
    const double r[2] = {out[O_BOW_RELATIVE_MOTION], out[O_POINT_RELATIVE_MOTION]};
    double q, m;
    int k;
    for (k = 0; k < 2; k++)         /* (W1) with eq. (3): h_wd - (d(x,0) + zeta - (xi3 - x xi5)) */
        out[O_WET_DECK_CLEARANCE_BOW + k] =
            T->wet_deck ? T->wetdeck_height - (T->d_rest_pt[k] + r[k]) : NAN;
    if (!T->have_loads || !T->enabled) {      /* no weight curve: NaN; loads = false: 0 */
        for (k = O_VERTICAL_SHEAR_FORCE; k <= O_WAVE_INDUCED_BENDING_MOMENT; k++)
            out[k] = T->have_loads ? 0.0 : NAN;
        return;
    }
    cat_station_forces_load_densities(&T->sf, T->F, T->G, T->mu);
    cat_loads_evaluate(&T->op, T->F, T->G, T->mu, T->sf.a3, T->sf.a5, 0.0, ext3, ext5, &q, &m);
    out[O_VERTICAL_SHEAR_FORCE] = T->still_q + q;
    out[O_VERTICAL_BENDING_MOMENT] = T->still_m + m;
    out[O_STILL_WATER_SHEAR_FORCE] = T->still_q;
    out[O_STILL_WATER_BENDING_MOMENT] = T->still_m;
    out[O_WAVE_INDUCED_SHEAR_FORCE] = q;
    out[O_WAVE_INDUCED_BENDING_MOMENT] = m;
}
