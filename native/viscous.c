/* Viscous cross-flow damping of the sections: the port of fmu_src/viscous_damping.py. */
#include "viscous.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* DNV-RP-C205 (2010) Table E-1 (Hoerner 1965): rows L/D, each (R/D, C_D) pairs */
static const double CD_ROWS[4] = {0.5, 1.0, 2.0, 6.0};
static const int CD_N[4] = {4, 4, 3, 2};
static const double CD_RD[4][4] = {{0.0, 0.021, 0.083, 0.250}, {0.0, 0.021, 0.167, 0.333},
                                   {0.0, 0.042, 0.167}, {0.0, 0.5}};
static const double CD_CD[4][4] = {{2.5, 2.2, 1.9, 1.6}, {2.2, 2.0, 1.2, 1.0},
                                   {1.5, 1.2, 0.7}, {0.9, 0.4}};

static double interp(double x, const double *xp, const double *fp, int n) {    /* np.interp */
    int j;
    if (x <= xp[0]) return fp[0];
    if (x >= xp[n - 1]) return fp[n - 1];
    for (j = 0; j < n - 2 && x >= xp[j + 1]; j++) {}
    return (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]) * (x - xp[j]) + fp[j];
}

/* equivalent_bilge_radius (Ikeda / Himeno 1981) */
static double bilge_radius(double beam, double draught, double area) {
    double r2 = 2.0 * fmax(beam * draught - area, 0.0) / (4.0 - M_PI);
    return fmin(sqrt(r2), fmin(0.5 * beam, draught));
}

/* section_drag_coefficient: C_D(L/D = d/Bw, R/D = R/Bw), 0 for a dry section */
static double section_drag_coefficient(double beam, double draught, double area) {
    double ld, rd, ldc, t, lo, hi;
    int j;
    if (!(beam > 0 && draught > 0)) return 0.0;
    ld = draught / beam;
    rd = bilge_radius(beam, draught, area) / beam;
    ldc = ld < CD_ROWS[0] ? CD_ROWS[0] : (ld > CD_ROWS[3] ? CD_ROWS[3] : ld);
    for (j = 0; j < 2 && ldc >= CD_ROWS[j + 1]; j++) {}     /* searchsorted right - 1, clipped */
    t = (ldc - CD_ROWS[j]) / (CD_ROWS[j + 1] - CD_ROWS[j]);
    lo = interp(rd, CD_RD[j], CD_CD[j], CD_N[j]);
    hi = interp(rd, CD_RD[j + 1], CD_CD[j + 1], CD_N[j + 1]);
    return (1.0 - t) * lo + t * hi;
}

int cat_viscous_alloc(CatSimulator *s) {
    int n = s->hull.n_x;
    s->visc_c = calloc((size_t)4 * n, sizeof(double));
    if (!s->visc_c) return -1;
    s->visc_cw = s->visc_c + n; s->visc_sw = s->visc_c + 2 * n; s->visc_beq = s->visc_c + 3 * n;
    return 0;
}

void cat_viscous_free(CatSimulator *s) {
    free(s->visc_c);
    s->visc_c = s->visc_cw = s->visc_sw = s->visc_beq = NULL;
}

/* ViscousDamping.linear_terms: B_V, C_V (2x2, row-major) and F_V (complex) of -beq v_r */
static void linear_terms(const CatSimulator *s, const double *beq, double B[4], double C[4],
                         double Fr[2], double Fi[2]) {
    const double *x = s->hull.x;
    double s0 = 0, s1 = 0, s2 = 0, f0r = 0, f0i = 0, f1r = 0, f1i = 0, U = s->st.ks.forward_speed;
    int i;
    for (i = 0; i < s->hull.n_x; i++) {
        s0 += beq[i]; s1 += beq[i] * x[i]; s2 += beq[i] * (x[i] * x[i]);
        f0r += beq[i] * s->visc_cw[i]; f0i += beq[i] * s->visc_sw[i];
        f1r += (beq[i] * x[i]) * s->visc_cw[i]; f1i += (beq[i] * x[i]) * s->visc_sw[i];
    }
    B[0] = s0; B[1] = -s1; B[2] = -s1; B[3] = s2;
    C[0] = 0.0; C[1] = U * s0; C[2] = 0.0; C[3] = -U * s1;
    Fr[0] = f0r; Fi[0] = f0i; Fr[1] = -f1r; Fi[1] = -f1i;
}

/* ViscousDamping.lorentz: fixed-point iteration on |V_r| with under-relaxation; beq out */
static void lorentz(CatSimulator *s, double amplitude, double *beq) {
    int n = s->hull.n_x, i, it, any = 0;
    const int max_iter = 200;
    const double tol = 1e-10, w = s->omega_e, U = s->st.ks.forward_speed;
    double z0r[4], z0i[4], f0r[2], f0i[2], *next;
    memset(beq, 0, n * sizeof *beq);
    for (i = 0; i < n; i++) any |= s->visc_c[i] > 0;
    if (amplitude <= 0.0 || !any) return;
    next = malloc(n * sizeof *next);
    if (!next) return;
    cat_linear_system(s, z0r, z0i, f0r, f0i);
    for (it = 1; it <= max_iter; it++) {
        double B[4], C[4], Fr[2], Fi[2], zr[4], zi[4], fr[2], fi[2], Hr[2], Hi[2];
        double dmax = 0.0, nmax = 0.0, change;
        int j;
        linear_terms(s, beq, B, C, Fr, Fi);
        for (j = 0; j < 4; j++) { zr[j] = z0r[j] + C[j]; zi[j] = z0i[j] - w * B[j]; }
        for (j = 0; j < 2; j++) { fr[j] = f0r[j] + Fr[j]; fi[j] = f0i[j] + Fi[j]; }
        cat_solve2(zr, zi, fr, fi, Hr, Hi);
        for (i = 0; i < n; i++) {    /* relative_velocity_amplitude: V_r(x) */
            double x = s->hull.x[i];
            double vr = (w * Hi[0] + (U * Hr[1] - w * x * Hi[1])) * amplitude
                        - amplitude * s->visc_cw[i];
            double vi = (-w * Hr[0] + (w * x * Hr[1] + U * Hi[1])) * amplitude
                        - amplitude * s->visc_sw[i];
            next[i] = s->visc_c[i] * (8.0 / (3.0 * M_PI) * hypot(vr, vi));
            if (fabs(next[i] - beq[i]) > dmax) dmax = fabs(next[i] - beq[i]);
            if (fabs(next[i]) > nmax) nmax = fabs(next[i]);
        }
        change = dmax / fmax(nmax, 1e-300);
        for (i = 0; i < n; i++) beq[i] = it < max_iter ? 0.5 * (beq[i] + next[i]) : next[i];
        if (change < tol) { memcpy(beq, next, n * sizeof *beq); break; }
    }
    free(next);
}

void cat_viscous_stations(const CatHull *h, double factor, double *c, double *ze) {
    const CatDatabase *db = h->db;
    int i, n = h->n_x, nf = h->n_fine;
    for (i = 0; i < n; i++) {
        double d = h->d_rest[i];
        const double *Srow = h->S_fine + (size_t)i * nf, *M1row = h->M1_fine + (size_t)i * nf;
        double Bw = interp(d, h->levels, h->Bw_levels + (size_t)i * h->n_lv, h->n_lv);
        double S = interp(d, h->fine, Srow, nf), M1 = interp(d, h->fine, M1row, nf);
        double zc = S > 0 ? M1 / S : 0.0, keel = 0.0, depth, cd;
        int m, lead = 0, any_dry = 0;
        for (m = 0; m < nf; m++) any_dry |= Srow[m] <= 0.0;
        while (lead < nf && Srow[lead] <= 0.0) lead++;
        if (any_dry) keel = h->fine[lead - 1 > 0 ? lead - 1 : 0];  /* highest dry level */
        depth = fmax(d - keel, 0.0);
        cd = factor * section_drag_coefficient(Bw, depth, S);
        c[i] = 0.5 * db->rho * db->n_hulls * cd * Bw * h->w[i];
        ze[i] = fmax(d - zc, 0.0);                            /* centroid depth */
    }
}

void cat_viscous_prepare(CatSimulator *s) {
    const CatHull *h = &s->hull;
    int i, n = h->n_x;
    double k = s->k;
    s->visc_linear = 0;
    if (!s->st.viscous_damping) return;
    cat_viscous_stations(h, s->st.viscous_damping_factor, s->visc_c, s->visc_cw);
    for (i = 0; i < n; i++) {          /* wave_velocity_rows: visc_cw held the centroid depth */
        double x = h->x[i], decay = s->sea.frequency[0] * exp(-k * s->visc_cw[i]);
        s->visc_cw[i] = -decay * sin(k * x);
        s->visc_sw[i] = -decay * cos(k * x);
    }
    if (s->st.mode == CAT_LINEAR) {      /* Lorentz at the wave amplitude */
        double B[4], C[4], Fr[2], Fi[2];
        int j;
        lorentz(s, s->sea.amplitude[0], s->visc_beq);
        linear_terms(s, s->visc_beq, B, C, Fr, Fi);
        for (j = 0; j < 4; j++) { s->visc_B[j] = B[j]; s->visc_C[j] = C[j]; }
        for (j = 0; j < 2; j++) { s->visc_Fr[j] = Fr[j]; s->visc_Fi[j] = Fi[j]; }
        s->visc_linear = 1;
    }
}

void cat_viscous_force(const CatSimulator *s, double y5, double v3, double v5, double a,
                       double b, double *f3, double *f5) {
    const double *x = s->hull.x;
    double u = v3 + s->st.ks.forward_speed * y5, F3 = 0.0, F5 = 0.0;
    int i;
    for (i = 0; i < s->hull.n_x; i++) {
        double vr = ((u - x[i] * v5) - s->visc_cw[i] * a) - s->visc_sw[i] * b;
        double g = s->visc_linear ? vr : fabs(vr) * vr;
        double c = s->visc_linear ? s->visc_beq[i] : s->visc_c[i];
        F3 += -c * g;
        F5 += (x[i] * c) * g;
    }
    *f3 = F3; *f5 = F5;
}

/* the per-station drag line load [N/m] of cat_viscous_force (ViscousDamping, for the sectional
 * loads: fmu_src.model.Simulator.station_forces): -(c / w) |v_r| v_r, or -(b_eq / w) v_r in
 * linear mode (c, b_eq carry the trapezoidal weight w) */
void cat_viscous_station_loads(const CatSimulator *s, double y5, double v3, double v5, double a,
                               double b, double *q) {
    const double *x = s->hull.x;
    double u = v3 + s->st.ks.forward_speed * y5;
    int i;
    for (i = 0; i < s->hull.n_x; i++) {
        double vr = ((u - x[i] * v5) - s->visc_cw[i] * a) - s->visc_sw[i] * b;
        q[i] = s->visc_linear ? -(s->visc_beq[i] * vr) / s->hull.w[i]
                              : -(s->visc_c[i] * fabs(vr) * vr) / s->hull.w[i];
    }
}
