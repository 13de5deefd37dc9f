/* Catamaran heave-pitch kernel: C99 port of fmu_src/model.py (see model.h).
 *
 * Function names follow model.py; each equation group keeps the paper's equation number.
 * The Python model stays the reference (tests/test_native_fmu.py compares the two FMUs).
 */
#include "model.h"
#include "physical_range.h"
#include "section_values.h"
#include "validity.h"
#include "viscous.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void cat_fail(char *err, const char *fmt, ...) {
    va_list ap;
    if (!err) return;
    va_start(ap, fmt);
    vsnprintf(err, CAT_ERRLEN, fmt, ap);
    va_end(ap);
}

/* ------------------------------------------------------------------------------------------
 * Python repr() of a float: the shortest digits that round-trip, fixed notation for
 * 1e-4 <= |v| < 1e16, else d.ddde[+-]XX (float_repr_style 'short')
 * ---------------------------------------------------------------------------------------- */
void cat_repr(double v, char *buf, size_t n) {
    char tmp[64], digits[32];
    int p, exp10, nd, i;
    if (isnan(v)) { snprintf(buf, n, "nan"); return; }
    if (isinf(v)) { snprintf(buf, n, v > 0 ? "inf" : "-inf"); return; }
    if (v == 0.0) { snprintf(buf, n, signbit(v) ? "-0.0" : "0.0"); return; }
    for (p = 1; p <= 17; p++) {
        snprintf(tmp, sizeof tmp, "%.*e", p - 1, v);
        if (strtod(tmp, NULL) == v) break;
    }
    /* tmp = [-]d.ddde[+-]XX */
    {
        const char *q = tmp;
        char *e = strchr(tmp, 'e');
        int neg = (*q == '-');
        if (neg) q++;
        nd = 0;
        for (; q < e; q++) if (*q != '.') digits[nd++] = *q;
        while (nd > 1 && digits[nd - 1] == '0') nd--;
        digits[nd] = 0;
        exp10 = atoi(e + 1);
        {
            char out[64];
            int k = 0;
            if (neg) out[k++] = '-';
            if (exp10 >= -4 && exp10 < 16) {
                if (exp10 < 0) {
                    out[k++] = '0'; out[k++] = '.';
                    for (i = 0; i < -exp10 - 1; i++) out[k++] = '0';
                    for (i = 0; i < nd; i++) out[k++] = digits[i];
                } else {
                    for (i = 0; i <= exp10; i++) out[k++] = i < nd ? digits[i] : '0';
                    out[k++] = '.';
                    if (nd > exp10 + 1) for (i = exp10 + 1; i < nd; i++) out[k++] = digits[i];
                    else out[k++] = '0';
                }
                out[k] = 0;
            } else {
                out[k++] = digits[0];
                if (nd > 1) { out[k++] = '.'; for (i = 1; i < nd; i++) out[k++] = digits[i]; }
                k += snprintf(out + k, sizeof out - k, "e%c%02d", exp10 < 0 ? '-' : '+',
                              exp10 < 0 ? -exp10 : exp10);
                out[k] = 0;
            }
            snprintf(buf, n, "%s", out);
        }
    }
}

/* ------------------------------------------------------------------------------------------
 * Database resource (docs/native_fmu.md "Database resource")
 * ---------------------------------------------------------------------------------------- */
#define DB_MAGIC "CATMDB\0\1"
#define DB_HEADER 32
#define DB_NATTR 12

int cat_database_load(CatDatabase *db, const char *path, char *err) {
    FILE *f;
    long size;
    unsigned char head[DB_HEADER];
    uint32_t u[6];
    size_t nx, nd, no, nk, count, expect;
    double *p;
    memset(db, 0, sizeof *db);
    f = fopen(path, "rb");
    if (!f) { cat_fail(err, "%s: database file not found", path); return -1; }
    if (fread(head, 1, DB_HEADER, f) != DB_HEADER || memcmp(head, DB_MAGIC, 8) != 0) {
        fclose(f);
        cat_fail(err, "%s: not a native catamaran database (bad magic)", path);
        return -1;
    }
    memcpy(u, head + 8, sizeof u);
    if (u[0] != 0x01020304u || u[1] != 6u) {
        fclose(f);
        cat_fail(err, "%s: unsupported byte order or layout version %u", path, (unsigned)u[1]);
        return -1;
    }
    nx = u[2]; nd = u[3]; no = u[4]; nk = u[5];
    if (nx < 2 || nd < 2 || no < 1 || nk < 1 || nx > 100000 || nd > 100000 || no > 100000
        || nk > 100000) {
        fclose(f);
        cat_fail(err, "%s: bad dimensions x=%u draught=%u omega=%u wavenumber=%u", path,
                 u[2], u[3], u[4], u[5]);
        return -1;
    }
    count = DB_NATTR + nx + nd + no + nk + 4 * nx * nd * no + 2 * nx * nd * nk
            + 4 * nx * nd * no * nk + 3 * nx * nd;
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    expect = DB_HEADER + 8 * (count + 2);
    {   /* layout 5: the memory fits (full, none), each [n_levels, n_states] then its arrays */
        int fi;
        for (fi = 0; fi < CAT_N_MEMORY_FITS; fi++) {
            double dims[2];
            expect = DB_HEADER + 8 * (count + 2);
            if (!(size >= 0 && (size_t)size >= expect)) break;
            fseek(f, (long)(DB_HEADER + 8 * count), SEEK_SET);
            if (fread(dims, 8, 2, f) == 2 && dims[0] >= 2 && dims[0] <= 100000 && dims[1] >= 1
                && dims[1] <= 100000 && dims[0] == floor(dims[0]) && dims[1] == floor(dims[1])) {
                size_t nl = (size_t)dims[0], ns = (size_t)dims[1];
                count += 2 + nl + 2 * nx * ns + nx * nl + 4 * nx * nl * ns;
                db->memory_fit[fi].levels = (int)nl;
                db->memory_fit[fi].states = (int)ns;
            } else {
                break;
            }
        }
        count += 1 + nx;                /* layout 6: the weight curve, flag then n_x values */
        expect = DB_HEADER + 8 * count;
    }
    if (size < 0 || (size_t)size != expect) {
        fclose(f);
        cat_fail(err, "%s: size %ld bytes, expected %lu for the dimensions in its header", path,
                 size, (unsigned long)expect);
        return -1;
    }
    fseek(f, DB_HEADER, SEEK_SET);
    db->block = malloc(8 * count);
    if (!db->block) { fclose(f); cat_fail(err, "out of memory"); return -1; }
    if (fread(db->block, 8, count, f) != count) {
        fclose(f); free(db->block); db->block = NULL;
        cat_fail(err, "%s: read error", path);
        return -1;
    }
    fclose(f);
    p = (double *)db->block;
    db->n_x = (int)nx; db->n_d = (int)nd; db->n_omega = (int)no; db->n_k = (int)nk;
    db->n_hulls = p[0]; db->mass = p[1]; db->vcg = p[2]; db->pitch_radius_of_gyration = p[3];
    db->rho = p[4]; db->g = p[5]; db->design_draught = p[6]; db->length = p[7];
    db->max_froude_number = p[8]; db->deck_height = p[9]; db->wetdeck_height = p[10];
    db->separation = p[11];
    p += DB_NATTR;
    db->x = p; p += nx;
    db->draught = p; p += nd;
    db->omega = p; p += no;
    db->wavenumber = p; p += nk;
    db->added_mass = p; p += nx * nd * no;
    db->radiation_damping = p; p += nx * nd * no;
    db->froude_krylov = p; p += nx * nd * nk;
    db->froude_krylov_moment = p; p += nx * nd * nk;
    db->diffraction_re = p; p += nx * nd * no * nk;
    db->diffraction_im = p; p += nx * nd * no * nk;
    db->added_mass_isolated = p; p += nx * nd * no;
    db->radiation_damping_isolated = p; p += nx * nd * no;
    db->diffraction_isolated_re = p; p += nx * nd * no * nk;
    db->diffraction_isolated_im = p; p += nx * nd * no * nk;
    db->waterline_beam = p; p += nx * nd;
    db->section_area = p; p += nx * nd;
    db->section_centroid_z = p; p += nx * nd;
    {   /* the memory fits */
        int fi;
        for (fi = 0; fi < CAT_N_MEMORY_FITS && db->memory_fit[fi].levels; fi++) {
            CatMemoryFit *mf = &db->memory_fit[fi];
            size_t nl = (size_t)mf->levels, ns = (size_t)mf->states;
            p += 2;
            mf->level = p; p += nl;
            mf->pole_re = p; p += nx * ns;
            mf->pole_im = p; p += nx * ns;
            mf->a_inf = p; p += nx * nl;
            mf->rho_re = p; p += nx * nl * ns;
            mf->rho_im = p; p += nx * nl * ns;
            mf->m_re = p; p += nx * nl * ns;
            mf->m_im = p; p += nx * nl * ns;
        }
    }
    db->has_mass_per_length = p[0] == 1.0;          /* layout 6: the weight curve */
    db->mass_per_length = p + 1;
    return 0;
}

void cat_database_free(CatDatabase *db) {
    free(db->block);
    memset(db, 0, sizeof *db);
}

/* ------------------------------------------------------------------------------------------
 * Ranges of the inputs (model.py wave_frequency_range, forward_speed_range)
 * ---------------------------------------------------------------------------------------- */
static double w0_of(double we, double U, double g) {   /* inverse of eq. (2) w_e = w0 + w0^2 U/g */
    if (U <= 0.0) return we;
    return (sqrt(1.0 + 4.0 * U * we / g) - 1.0) * g / (2.0 * U);
}

void cat_wave_frequency_range(const CatDatabase *db, double U, double *lo, double *hi) {
    double g = db->g, k0 = db->wavenumber[0] > 0.0 ? db->wavenumber[0] : 0.0;
    double a = w0_of(db->omega[0], U, g), b = sqrt(g * k0);
    double c = w0_of(db->omega[db->n_omega - 1], U, g);
    double d = sqrt(g * db->wavenumber[db->n_k - 1]);
    *lo = a > b ? a : b;
    *hi = c < d ? c : d;
}

double cat_forward_speed_max(const CatDatabase *db, double wave_frequency) {
    double hi = db->max_froude_number * sqrt(db->g * db->length);
    if (wave_frequency > 0) {
        double k = wave_frequency * wave_frequency / db->g;
        double h2 = (db->omega[db->n_omega - 1] - wave_frequency) / k;
        if (h2 < hi) hi = h2;
    }
    return hi;
}

/* ------------------------------------------------------------------------------------------
 * Equation groups (model.py, same names)
 * ---------------------------------------------------------------------------------------- */
/* sectional integrals of model.py INTEGRAL_KEYS */
typedef struct {
    double a_w, a_wx, a_wxx, a_e, a_ex, a_exx;
    double b_w, b_wx, b_wxx, b_e, b_ex, b_exx;
    double fk_wc, fk_ws, fk_wxc, fk_wxs;
    double fkm_wc, fkm_ws;
    double fr_wc, fr_ws, fr_wxc, fr_wxs, fr_ec, fr_es, fr_exc, fr_exs;
    double fi_wc, fi_ws, fi_wxc, fi_wxs, fi_ec, fi_es, fi_exc, fi_exs;
    double S_w, S_wx, M1_w, SP_w, SP_wx, M1P_w, M1P_wx;
} Integrals;

static void strip_theory_coefficients(const Integrals *I, double U, double omega,
                                      double y[NY]) {            /* eqs. (6)-(13) */
    double A0 = I->a_w, Ax = I->a_wx, Axx = I->a_wxx;
    double B0 = I->b_w, Bx = I->b_wx, Bxx = I->b_wxx;
    double aL = I->a_e, xaL = I->a_ex, xxaL = I->a_exx;
    double bL = I->b_e, xbL = I->b_ex, xxbL = I->b_exx;
    double s = U / (omega * omega), s2 = U * s;
    y[Y_A33] = A0 + s * bL;                                        /* (6) */
    y[Y_B33] = B0 - U * aL;                                        /* (7) */
    y[Y_A53] = -Ax + s * B0 - s * xbL;                             /* (8) */
    y[Y_B53] = -Bx - U * A0 + U * xaL;                             /* (9) */
    y[Y_A35] = -Ax - s * B0 + s2 * aL - s * xbL;                   /* (10) */
    y[Y_B35] = -Bx + U * A0 + U * xaL + s2 * bL;                   /* (11) */
    y[Y_A55] = Axx + s2 * A0 + s * xxbL - s2 * xaL;                /* (12) */
    y[Y_B55] = Bxx + s2 * B0 - U * xxaL - s2 * xbL;                /* (13) */
    y[Y_A33_0] = A0;                                               /* (6)-(12) at U = 0 */
    y[Y_A35_0] = -Ax;
    y[Y_A55_0] = Axx;
}

/* fmu_src/radiation_speed.py gerritsma_beukelman_coefficients: the modified strip theory's
 * forward-speed terms (radiation_speed_terms = "gerritsma_beukelman"); A(U = 0) as eqs. 6-12 */
static void gerritsma_beukelman_coefficients(const Integrals *I, double U, double omega,
                                             double y[NY]) {
    double A0 = I->a_w, Ax = I->a_wx, Axx = I->a_wxx;
    double B0 = I->b_w, Bx = I->b_wx, Bxx = I->b_wxx;
    double aL = I->a_e, xaL = I->a_ex, xxaL = I->a_exx;
    double s = U / (omega * omega);
    y[Y_A33] = A0;
    y[Y_B33] = B0 - U * aL;
    y[Y_A35] = -Ax - s * B0 + s * U * aL;
    y[Y_B35] = -Bx + U * A0 + U * xaL;
    y[Y_A53] = -Ax;
    y[Y_B53] = -Bx - U * A0 + U * xaL;
    y[Y_A55] = Axx + s * U * A0 - s * U * xaL + s * Bx;
    y[Y_B55] = Bxx - U * xxaL;
    y[Y_A33_0] = A0;
    y[Y_A35_0] = -Ax;
    y[Y_A55_0] = Axx;
}

static void exciting_force_coefficients(const Integrals *I, double U, double omega,
                                        double y[NY]) {          /* eqs. (14)-(20) */
    /* h = f_D e^{-ikx}: int (fr + i fi)(cos - i sin) = (fr_c + fi_s) + i (fi_c - fr_s) */
    double h0r = I->fr_wc + I->fi_ws, h0i = I->fi_wc - I->fr_ws;      /* int h dx */
    double h1r = I->fr_wxc + I->fi_wxs, h1i = I->fi_wxc - I->fr_wxs;  /* int x h dx */
    double hLr = I->fr_ec + I->fi_es, hLi = I->fi_ec - I->fr_es;      /* [h]_L */
    double hxr = I->fr_exc + I->fi_exs, hxi = I->fi_exc - I->fr_exs;  /* [x h]_L */
    double q = U / omega;                 /* U/(i w) = -i q: (-i q) z = q z_im - i q z_re */
    y[Y_F3FK_RE] = I->fk_wc;                                       /* (15), (17) */
    y[Y_F3FK_IM] = -I->fk_ws;
    y[Y_F5FK_RE] = -I->fk_wxc;                                     /* (16), (17) */
    y[Y_F5FK_IM] = I->fk_wxs;
    y[Y_F3D_RE] = h0r + q * hLi;                                   /* (18), (20) */
    y[Y_F3D_IM] = h0i - q * hLr;
    y[Y_F5D_RE] = -h1r + q * h0i - q * hxi;                        /* (19), (20) */
    y[Y_F5D_IM] = -h1i - q * h0r + q * hxr;
}

/* fmu_src/excitation.py diffraction_force_variant: the documented variants of eqs. (18)-(20)
 * (for "zero_speed" the integrals are of f_D at w0: cat_prepare) */
static void diffraction_force_variant(const Integrals *I, double U, double omega_e, double k,
                                      int form, double y[NY]) {
    double h0r = I->fr_wc + I->fi_ws, h0i = I->fi_wc - I->fr_ws;      /* int h dx */
    double h1r = I->fr_wxc + I->fi_wxs, h1i = I->fi_wxc - I->fr_wxs;  /* int x h dx */
    double r = form == CAT_EXC_WAVE_FREQUENCY ? (omega_e - k * U) / omega_e : 1.0;
    y[Y_F3D_RE] = r * h0r;
    y[Y_F3D_IM] = r * h0i;
    y[Y_F5D_RE] = -r * h1r;
    y[Y_F5D_IM] = -r * h1i;
}

/* beyond eq. (16): the pitch moment of the horizontal Froude-Krylov force (model.py
 * horizontal_froude_krylov_moment), F5_FKh = i k (int m_FK cos dx - i int m_FK sin dx) */
static void horizontal_froude_krylov_moment(const Integrals *I, double k, double y[NY]) {
    y[Y_F5FK_RE] += k * I->fkm_ws;
    y[Y_F5FK_IM] += k * I->fkm_wc;
}

static void hydrostatic_force_terms(const Integrals *I, double rho, double g, double n_hulls,
                                    double zg, double y[NY]) {   /* eqs. (21)-(23), exact form */
    double rgn = rho * g * n_hulls;
    y[Y_H3] = rgn * I->S_w;
    y[Y_H5] = -rgn * I->S_wx;
    y[Y_HL] = -rgn * (I->M1_w - zg * I->S_w);
    y[Y_HQ3] = 0.5 * rgn * (I->M1P_w - zg * I->SP_w);
    y[Y_HQ5] = -0.5 * rgn * (I->M1P_wx - zg * I->SP_wx);
}

/* ------------------------------------------------------------------------------------------
 * Hull (model.py HullModel.__init__)
 * ---------------------------------------------------------------------------------------- */
static int search_right(const double *a, int n, double v) {  /* searchsorted(a, v, 'right') */
    int lo = 0, hi = n;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (v < a[mid]) hi = mid; else lo = mid + 1;
    }
    return lo;
}

/* np.interp(x, xp, fp) with x clipped to [xp[0], xp[n-1]] */
static double interp1(double x, const double *xp, const double *fp, int n) {
    int j;
    if (x <= xp[0]) return fp[0];
    if (x >= xp[n - 1]) return fp[n - 1];
    j = search_right(xp, n, x) - 1;
    return (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]) * (x - xp[j]) + fp[j];
}

/* (n_x, n_d) database array -> (n_x, n_lv): d = 0 prepended (zero) or the d = 0 level zeroed */
static void pad(const CatHull *h, const double *src, int stride, int offset, double *dst) {
    int i, j, nd = h->db->n_d, p = h->prepended_zero;
    for (i = 0; i < h->n_x; i++) {
        for (j = 0; j < nd; j++)
            dst[i * h->n_lv + j + p] = src[(size_t)(i * nd + j) * stride + offset];
        dst[i * h->n_lv] = 0.0;
    }
}

static void hermite(const CatHull *h, const double *v, const double *dv, double *out) {
    int i, m;
    for (i = 0; i < h->n_x; i++)
        for (m = 0; m < h->n_fine; m++) {
            int j = h->fine_parent[m];
            const double *vi = v + i * h->n_lv, *di = dv + i * h->n_lv;
            double hh = h->levels[j + 1] - h->levels[j];
            double t = (h->fine[m] - h->levels[j]) / hh;
            double t2 = t * t, t3 = t2 * t;
            double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t;
            double h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
            out[i * h->n_fine + m] = h00 * vi[j] + h10 * hh * di[j] + h01 * vi[j + 1]
                                     + h11 * hh * di[j + 1];
        }
}

/* static tables S, M1 on the fine grid (model.py HullModel._static_tables) */
static int static_tables(CatHull *h) {
    const CatDatabase *db = h->db;
    int i, j, nl = h->n_lv, nd = db->n_d;
    size_t n = (size_t)h->n_x * nl;
    /* calloc, although pad() and the loops below set every entry: no -O3 false warnings */
    double *S = calloc(n, sizeof *S), *Bw = calloc(n, sizeof *Bw);
    double *M1 = calloc(n, sizeof *M1), *dM1 = calloc(n, sizeof *dM1);
    double *M1db = malloc((size_t)h->n_x * nd * sizeof *M1db);
    if (!S || !Bw || !M1 || !dM1 || !M1db) {
        free(S); free(Bw); free(M1); free(dM1); free(M1db);
        return -1;
    }
    for (i = 0; i < h->n_x * nd; i++) M1db[i] = db->section_area[i] * db->section_centroid_z[i];
    pad(h, db->section_area, 1, 0, S);
    pad(h, db->waterline_beam, 1, 0, Bw);
    pad(h, M1db, 1, 0, M1);
    for (i = 0; i < h->n_x; i++)
        for (j = 0; j < nl; j++) dM1[i * nl + j] = Bw[i * nl + j] * h->levels[j];
    memcpy(h->Bw_levels, Bw, n * sizeof *Bw);
    for (i = 0; i < h->n_x; i++) {
        if (h->prepended_zero) {
            /* first interval [0, d1]: quadratic through S(0) = 0, S(d1), S'(d1) -> S'(0) */
            double v = 2.0 * S[i * nl + 1] / h->levels[1] - Bw[i * nl + 1];
            Bw[i * nl] = v > 0.0 ? v : 0.0;
        } else {   /* keep the database's beam at d = 0 (e.g. a flat bottom) */
            h->Bw_levels[i * nl] = db->waterline_beam[i * nd];
            Bw[i * nl] = db->waterline_beam[i * nd];
        }
    }
    hermite(h, S, Bw, h->S_fine);
    hermite(h, M1, dM1, h->M1_fine);
    free(S); free(Bw); free(M1); free(dM1); free(M1db);
    return 0;
}

/* the static rows of the lookup table (HullModel.prepare, columns S, M1, SP, M1P, cl): value,
 * slope to the next node, the piecewise-constant S' and M1', the clamp flag of the top node */
static void static_rows(CatHull *h) {
    int i, m, nf = h->n_fine;
    for (i = 0; i < h->n_x; i++)
        for (m = 0; m < nf; m++) {
            const double *S = h->S_fine + (size_t)i * nf, *M1 = h->M1_fine + (size_t)i * nf;
            double *r = h->srow + ((size_t)i * nf + m) * NSR;
            int last = m == nf - 1;
            r[SR_S] = S[m];
            r[SR_M1] = M1[m];
            r[SR_DS] = last ? 0.0 : S[m + 1] - S[m];
            r[SR_DM1] = last ? 0.0 : M1[m + 1] - M1[m];
            r[SR_SP] = last ? 0.0 : (S[m + 1] - S[m]) / (h->fine[m + 1] - h->fine[m]);
            r[SR_M1P] = last ? 0.0 : (M1[m + 1] - M1[m]) / (h->fine[m + 1] - h->fine[m]);
            r[SR_CL] = last ? 1.0 : 0.0;
            r[7] = 0.0;
        }
}

/* level-keel offset s0 and trim t0 where buoyancy balances weight
 * (HullModel._static_equilibrium) */
static int static_equilibrium(CatHull *h, char *err) {
    const CatDatabase *db = h->db;
    double T = db->design_draught, rgn = db->rho * db->g * db->n_hulls, W = h->mass * db->g;
    double s0 = 0.0, t0 = 0.0;
    int it, i;
    for (it = 0; it < 50; it++) {
        double r1 = 0, r2 = 0, j11 = 0, j12 = 0, j22 = 0, ds, dt, det;
        for (i = 0; i < h->n_x; i++) {
            double x = h->x[i], w = h->w[i], d = T + s0 + t0 * x;
            double S = interp1(d, h->fine, h->S_fine + i * h->n_fine, h->n_fine);
            double Bw = interp1(d, h->levels, h->Bw_levels + i * h->n_lv, h->n_lv);
            r1 += w * S; r2 += w * x * S;
            j11 += w * Bw; j12 += w * x * Bw; j22 += w * x * x * Bw;
        }
        r1 = rgn * r1 - W; r2 = rgn * r2;
        j11 *= rgn; j12 *= rgn; j22 *= rgn;
        det = j11 * j22 - j12 * j12;
        if (det == 0.0 || !isfinite(det)) {
            cat_fail(err, "cannot find the static equilibrium (no waterplane at the design "
                     "draught)");
            return -1;
        }
        ds = (-r1 * j22 + r2 * j12) / det;
        dt = (-r2 * j11 + r1 * j12) / det;
        s0 += ds; t0 += dt;
        if (fabs(ds) < 1e-13 * (T > 1e-3 ? T : 1e-3) && fabs(dt) < 1e-13) {
            h->static_offset[0] = s0; h->static_offset[1] = t0;
            return 0;
        }
    }
    cat_fail(err, "static equilibrium did not converge (mass %.17g kg, design draught %.17g m)",
             h->mass, T);
    return -1;
}

/* C of eqs. (21)-(23) at the at-rest draught (HullModel.restoring_matrix) */
static void restoring_matrix(CatHull *h) {
    const CatDatabase *db = h->db;
    double rgn = db->rho * db->g * db->n_hulls, c33 = 0, c35 = 0, c55a = 0, c55b = 0;
    int i;
    for (i = 0; i < h->n_x; i++) {
        double x = h->x[i], w = h->w[i], d = h->d_rest[i];
        double Bw = interp1(d, h->levels, h->Bw_levels + i * h->n_lv, h->n_lv);
        double S = interp1(d, h->fine, h->S_fine + i * h->n_fine, h->n_fine);
        double M1 = interp1(d, h->fine, h->M1_fine + i * h->n_fine, h->n_fine);
        c33 += w * Bw; c35 += w * x * Bw; c55a += w * x * x * Bw; c55b += w * (M1 - db->vcg * S);
    }
    h->C[0] = rgn * c33;
    h->C[1] = h->C[2] = -rgn * c35;
    h->C[3] = rgn * c55a + rgn * c55b;
}

void cat_hull_free(CatHull *h) {
    free(h->x); free(h->w); free(h->levels); free(h->fine); free(h->fine_parent);
    free(h->S_fine); free(h->M1_fine); free(h->Bw_levels); free(h->d_rest); free(h->srow);
    memset(h, 0, sizeof *h);
}

/* model.py HullModel._attitude_message: why (sinkage, trim) is not allowed, with the allowed
 * range of each given the other (every at-rest draught below the top level, one above 0) */
static void attitude_message(const CatHull *h, double top, int imax, char *err) {
    const CatDatabase *db = h->db;
    double s = h->sinkage, t = h->trim, bt_max = -HUGE_VAL, t_hi = HUGE_VAL, t_lo = -HUGE_VAL;
    char rs[40], rt[40], where[256], trims[128];
    int i;
    for (i = 0; i < h->n_x; i++) {
        double x = h->x[i];
        double base = db->design_draught + h->static_offset[0] + h->static_offset[1] * x;
        double room = top - base - s;
        if (base + t * x > bt_max) bt_max = base + t * x;
        if (x > 0 && room / x < t_hi) t_hi = room / x;
        if (x < 0 && room / x > t_lo) t_lo = room / x;
    }
    cat_repr(s, rs, sizeof rs); cat_repr(t, rt, sizeof rt);
    if (h->d_rest[imax] >= top)
        snprintf(where, sizeof where, "station x = %.4g m at draught %.4g m, at or above the top "
                 "database level %.4g m", h->x[imax], h->d_rest[imax], top);
    else
        snprintf(where, sizeof where, "every section dry");
    if (t_lo < t_hi - 1e-12)
        snprintf(trims, sizeof trims, "trim in (%.8g, %.8g) rad", t_lo, t_hi);
    else
        snprintf(trims, sizeof trims, "no trim");
    cat_fail(err, "sinkage = %s m, trim = %s rad put %s; allowed: sinkage in (%.8g, %.8g) m at "
             "trim = %s rad, %s at sinkage = %s m", rs, rt, where, -bt_max, top - bt_max, rt,
             trims, rs);
}

int cat_hull_init(CatHull *h, const CatDatabase *db, double sinkage, double trim, char *err) {
    int i, nl, nx = db->n_x, nf, m = 8;      /* draught_refinement = 8 (the FMU's) */
    double hmin, top;
    memset(h, 0, sizeof *h);
    h->db = db;
    h->sinkage = sinkage; h->trim = trim;
    h->n_x = nx;
    h->prepended_zero = db->draught[0] > 0.0;
    nl = h->n_lv = db->n_d + h->prepended_zero;
    h->x = malloc(nx * sizeof(double));
    h->w = calloc(nx, sizeof(double));
    h->levels = malloc(nl * sizeof(double));
    h->d_rest = malloc(nx * sizeof(double));
    if (!h->x || !h->w || !h->levels || !h->d_rest) goto oom;
    memcpy(h->x, db->x, nx * sizeof(double));
    for (i = 0; i < nx - 1; i++) {                     /* trapezoidal rule */
        double dx = h->x[i + 1] - h->x[i];
        h->w[i] += 0.5 * dx;
        h->w[i + 1] += 0.5 * dx;
    }
    h->levels[0] = 0.0;
    memcpy(h->levels + h->prepended_zero, db->draught, db->n_d * sizeof(double));
    /* uniform fine grid 0..top, spacing <= the smallest database spacing / m (HullModel._levels) */
    hmin = h->levels[1] - h->levels[0];
    for (i = 1; i < nl - 1; i++)
        if (h->levels[i + 1] - h->levels[i] < hmin) hmin = h->levels[i + 1] - h->levels[i];
    hmin /= m;
    top = h->levels[nl - 1];
    nf = h->n_fine = (int)ceil((top - h->levels[0]) / hmin - 1e-9) + 1;
    h->fine = malloc(nf * sizeof(double));
    h->fine_parent = malloc(nf * sizeof(int));
    h->S_fine = malloc((size_t)nx * nf * sizeof(double));
    h->M1_fine = malloc((size_t)nx * nf * sizeof(double));
    h->Bw_levels = malloc((size_t)nx * nl * sizeof(double));
    h->srow = malloc((size_t)nx * nf * NSR * sizeof(double));
    if (!h->fine || !h->fine_parent || !h->S_fine || !h->M1_fine || !h->Bw_levels || !h->srow)
        goto oom;
    {
        double step = (top - h->levels[0]) / (nf - 1);      /* np.linspace */
        for (i = 0; i < nf; i++) h->fine[i] = i * step + h->levels[0];
        h->fine[nf - 1] = top;
        h->h_fine = h->fine[1] - h->fine[0];
    }
    for (i = 0; i < nf; i++) {
        int j = search_right(h->levels, nl, h->fine[i]) - 1;
        h->fine_parent[i] = j < 0 ? 0 : (j > nl - 2 ? nl - 2 : j);
    }
    h->mass = db->mass;
    h->inertia = db->mass * db->pitch_radius_of_gyration * db->pitch_radius_of_gyration;
    h->x_bow = h->x[nx - 1];
    if (static_tables(h) != 0) goto oom;
    static_rows(h);
    if (static_equilibrium(h, err) != 0) { cat_hull_free(h); return -1; }
    {
        int wet = 0, imax = 0;
        for (i = 0; i < nx; i++) {
            h->d_rest[i] = (db->design_draught + h->static_offset[0] + h->static_offset[1]
                            * h->x[i]) + sinkage + trim * h->x[i];
            if (h->d_rest[i] > h->d_rest[imax]) imax = i;
            if (h->d_rest[i] > 0) wet = 1;
        }
        if (h->d_rest[imax] >= top || !wet) {
            attitude_message(h, top, imax, err);
            cat_hull_free(h);
            return -1;
        }
    }
    restoring_matrix(h);
    return 0;
oom:
    cat_hull_free(h);
    cat_fail(err, "out of memory");
    return -1;
}

/* ------------------------------------------------------------------------------------------
 * Per-(w_e, k) tables (model.py HullModel.prepare)
 * ---------------------------------------------------------------------------------------- */
int cat_check_frequency_and_speed(const CatHull *h, double w0, double U, char *err) {
    const CatDatabase *db = h->db;
    double uhi = db->max_froude_number * sqrt(db->g * db->length), flo, fhi, tol = 1e-6;
    char a[40], b[40];
    if (!isfinite(U)) {
        cat_repr(U, a, sizeof a);
        cat_fail(err, "forward_speed = %s is not finite; forward_speed must be a finite number "
                 "in m/s", a);
        return -1;
    }
    if (!isfinite(w0)) {
        cat_repr(w0, a, sizeof a);
        cat_fail(err, "wave_frequency = %s is not finite; wave_frequency must be a finite "
                 "number in rad/s", a);
        return -1;
    }
    if (!(0.0 <= U && U <= uhi * (1 + tol))) {
        cat_fail(err, "forward_speed = %.6g m/s is outside the allowed range [%.6g, %.6g] m/s "
                 "(Froude number 0 to the database's max_froude_number = %.6g)", U, 0.0, uhi,
                 db->max_froude_number);
        return -1;
    }
    cat_wave_frequency_range(db, U, &flo, &fhi);
    (void)b;
    if (!(w0 > 0 && flo * (1 - tol) <= w0 && w0 <= fhi * (1 + tol))) {
        if (flo > fhi)
            cat_fail(err, "wave_frequency = %.6g rad/s: no wave frequency is within the database "
                     "range at forward_speed = %.6g m/s (omega axis [%.6g, %.6g] rad/s, "
                     "wavenumber axis [%.6g, %.6g] rad/m); lower forward_speed", w0, U,
                     db->omega[0], db->omega[db->n_omega - 1], db->wavenumber[0],
                     db->wavenumber[db->n_k - 1]);
        else
            cat_fail(err, "wave_frequency = %.6g rad/s is outside the allowed range [%.6g, %.6g] "
                     "rad/s at forward_speed = %.6g m/s: the encounter frequency w0 + w0^2 U/g "
                     "must lie in the database's omega axis [%.6g, %.6g] rad/s and the wave "
                     "number w0^2/g in its wavenumber axis [%.6g, %.6g] rad/m", w0, flo, fhi, U,
                     db->omega[0], db->omega[db->n_omega - 1], db->wavenumber[0],
                     db->wavenumber[db->n_k - 1]);
        return -1;
    }
    return 0;
}

static double sgn(double v) { return (v > 0) - (v < 0); }

static double pchip_edge(double h0, double h1, double m0, double m1) {  /* scipy _edge_case */
    double d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if (sgn(d) != sgn(m0)) return 0.0;
    if (sgn(m0) != sgn(m1) && fabs(d) > 3.0 * fabs(m0)) return 3.0 * m0;
    return d;
}

/* scipy.interpolate.PchipInterpolator(xp, v)(fine): Fritsch-Butland slopes (scipy's
 * _find_derivatives), cubic Hermite pieces evaluated as scipy's PPoly (power sum) */
static void pchip_onto(const CatHull *h, const double *v, double *out, int stride,
                       double *dk) {
    const double *xp = h->levels;
    int n = h->n_lv, k, m;
    for (k = 1; k < n - 1; k++) {
        double hk0 = xp[k] - xp[k - 1], hk1 = xp[k + 1] - xp[k];
        double m0 = (v[k] - v[k - 1]) / hk0, m1 = (v[k + 1] - v[k]) / hk1;
        if (sgn(m1) != sgn(m0) || m1 == 0.0 || m0 == 0.0) dk[k] = 0.0;
        else {
            double w1 = 2.0 * hk1 + hk0, w2 = hk1 + 2.0 * hk0;
            dk[k] = 1.0 / ((w1 / m0 + w2 / m1) / (w1 + w2));
        }
    }
    {
        double h0 = xp[1] - xp[0], h1 = xp[2] - xp[1];
        double hl = xp[n - 1] - xp[n - 2], hl2 = xp[n - 2] - xp[n - 3];
        dk[0] = pchip_edge(h0, h1, (v[1] - v[0]) / h0, (v[2] - v[1]) / h1);
        dk[n - 1] = pchip_edge(hl, hl2, (v[n - 1] - v[n - 2]) / hl, (v[n - 2] - v[n - 3]) / hl2);
    }
    for (m = 0; m < h->n_fine; m++) {
        int j = h->fine_parent[m];
        double dx = xp[j + 1] - xp[j], slope = (v[j + 1] - v[j]) / dx;
        double t = (dk[j] + dk[j + 1] - 2.0 * slope) / dx;
        double c0 = t / dx, c1 = (slope - dk[j]) / dx - t, c2 = dk[j], c3 = v[j];
        double s = h->fine[m] - xp[j], z = 1.0, r = 0.0;
        r = r + c3 * z; z *= s;
        r = r + c2 * z; z *= s;
        r = r + c1 * z; z *= s;
        r = r + c0 * z;
        out[(size_t)m * stride] = r;
    }
}

static void linear_onto(const CatHull *h, const double *v, double *out, int stride) {
    int m;
    for (m = 0; m < h->n_fine; m++) {
        int j = h->fine_parent[m];
        double tf = (h->fine[m] - h->levels[j]) / (h->levels[j + 1] - h->levels[j]);
        out[(size_t)m * stride] = (1 - tf) * v[j] + tf * v[j + 1];
    }
}

int cat_tables_alloc(CatTables *t, const CatHull *h) {
    memset(t, 0, sizeof *t);
    t->wrow = malloc((size_t)h->n_x * h->n_fine * NWR * sizeof(double));
    t->c = malloc(h->n_x * sizeof(double));
    t->s = malloc(h->n_x * sizeof(double));
    t->ws = malloc(h->n_x * NWS * sizeof(double));
    if (!t->wrow || !t->c || !t->s || !t->ws) { cat_tables_free(t); return -1; }
    return 0;
}

void cat_tables_free(CatTables *t) {
    free(t->wrow); free(t->c); free(t->s); free(t->ws);
    memset(t, 0, sizeof *t);
}

/* fmu_src/hull_interaction.py interaction_weight (2.5D arrival criterion): weight of the
 * twin-section coefficients at station i, 1 where the wave radiated by the other demi-hull has
 * had time to cross the gap since the bow passed */
static double interaction_weight(const CatHull *h, int i, double U, double omega_e) {
    const CatDatabase *db = h->db;
    double gap, tau, t_cross, r, t;
    if (db->n_hulls < 2 || U <= 0.0) return 1.0;
    gap = db->separation - interp1(h->d_rest[i], h->levels, h->Bw_levels + i * h->n_lv, h->n_lv);
    gap = gap > 0.0 ? gap : 0.0;
    tau = (h->x_bow - h->x[i] > 0.0 ? h->x_bow - h->x[i] : 0.0) / U;
    t_cross = gap * 2.0 * omega_e / db->g;
    r = t_cross > 0.0 ? tau / t_cross : HUGE_VAL;
    t = r - 0.5;                                                /* smoothstep */
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return t * t * (3.0 - 2.0 * t);
}

/* numpy.gradient(a, x) at station i (second order inside, first order at the ends) from the
 * values a3 = (a[i-1], a[i], a[i+1]) (the missing ones at the ends unused) */
double cat_gradient_x(const double *x, int nx, int i, const double a3[3]) {
    if (nx < 2) return 0.0;
    if (i == 0) return (a3[2] - a3[1]) / (x[1] - x[0]);
    if (i == nx - 1) return (a3[1] - a3[0]) / (x[i] - x[i - 1]);
    {
        double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
        return (h0 * h0 * a3[2] - h1 * h1 * a3[0] + (h1 * h1 - h0 * h0) * a3[1])
               / (h0 * h1 * (h0 + h1));
    }
}

/* fmu_src/excitation.py relative_motion_diffraction (Gerritsma & Beukelman 1967): per station
 * and database level f_D = (-w0^2 a33 - i w0 (b33 - U da33/dx)) zeta*, zeta* = f_FK / (rho g
 * n Bw); da33/dx as numpy.gradient along x (second order inside, first order at the ends);
 * sections of zero beam carry no force.  ``lv``: the padded level values of every station */
static void relative_motion_diffraction(const CatHull *h, double *lv, double U, double w0) {
    const CatDatabase *db = h->db;
    int i, j, c, nx = h->n_x, nd = db->n_d, nl = h->n_lv;
    size_t st = (size_t)NWC * nl;
    double bmax = cat_beam_max(db);
    for (i = 0; i < nx; i++) {
        for (j = 0; j < nd; j++) {
            int p = j + h->prepended_zero;
            const double *a = lv + WR_A * nl + p;           /* a33 at this level, station i */
            double *v = lv + (size_t)i * st, a3[3], vals[NWC];
            a3[0] = i > 0 ? a[(size_t)(i - 1) * st] : 0.0;
            a3[1] = a[(size_t)i * st];
            a3[2] = i < nx - 1 ? a[(size_t)(i + 1) * st] : 0.0;
            for (c = 0; c < NWC; c++) vals[c] = v[c * nl + p];
            cat_section_relative_motion(db, h->x, i, (size_t)i * nd + j, a3, bmax, w0, U, vals);
            v[WR_FDRE * nl + p] = vals[WR_FDRE];
            v[WR_FDIM * nl + p] = vals[WR_FDIM];
        }
    }
}

int cat_prepare(const CatHull *h, double w0, double U, CatTables *t, char *err) {
    const CatDatabase *db = h->db;
    int i, j, m, c, nx = h->n_x, nl = h->n_lv, nf = h->n_fine;
    int nd = db->n_d, no = db->n_omega, nk = db->n_k;
    double g = db->g, k, we, w_d;
    double *lvbuf, *station, dk[512];
    CatAxisPoint pt;
    if (cat_check_frequency_and_speed(h, w0, U, err) != 0) return -1;
    if (nl > 512) { cat_fail(err, "more than 511 draught levels"); return -1; }
    k = w0 * w0 / g;                                                   /* eq. (2) */
    we = w0 + w0 * w0 / g * U;
    if (we < db->omega[0]) we = db->omega[0];
    if (we > db->omega[no - 1]) we = db->omega[no - 1];
    if (k < db->wavenumber[0]) k = db->wavenumber[0];
    if (k > db->wavenumber[nk - 1]) k = db->wavenumber[nk - 1];
    /* the diffraction force at w_e, or at w0 for excitation_form "zero_speed" */
    w_d = h->excitation_form == CAT_EXC_ZERO_SPEED ? w0 : we;
    cat_axis_point(db, we, w_d, k, &pt);                  /* section_values.c */
    t->wave_frequency = w0; t->forward_speed = U; t->omega_e = we; t->k = k;
    /* the padded level values of every station (NWC columns of nl levels each): the
     * relative-motion hook needs d a33/dx across the stations before the fine tables */
    lvbuf = malloc((size_t)nx * NWC * nl * sizeof *lvbuf);
    if (!lvbuf) { cat_fail(err, "out of memory preparing the tables"); return -1; }
    for (i = 0; i < nx; i++) {
        double x = h->x[i], w = h->w[i], inv = 1.0 / h->h_fine, *ws = t->ws + i * NWS;
        station = lvbuf + (size_t)i * NWC * nl;
        t->c[i] = cos(k * x);
        t->s[i] = sin(k * x);
        ws[0] = w; ws[1] = w * x; ws[2] = w * x * x; ws[3] = w * t->c[i]; ws[4] = w * t->s[i];
        ws[5] = w * x * t->c[i]; ws[6] = w * x * t->s[i];
        ws[7] = h->d_rest[i] * inv; ws[8] = -inv; ws[9] = x * inv; ws[10] = t->c[i] * inv;
        ws[11] = -t->s[i] * inv;
        /* the sectional values at (w_e, k) on the padded levels (section_values.c) */
        double wi = h->hull_interaction == CAT_HI_FULL ? 1.0
                    : h->hull_interaction == CAT_HI_NONE ? 0.0 : interaction_weight(h, i, U, we);
        for (j = 0; j < nd; j++) {
            double v[NWC];
            cat_section_values(db, &pt, (size_t)i * nd + j, h->hull_interaction, wi, v);
            for (c = 0; c < NWC; c++) station[c * nl + j + h->prepended_zero] = v[c];
        }
        for (c = 0; c < NWC; c++) station[c * nl] = 0.0;     /* the d = 0 level is dry */
    }
    if (h->excitation_form == CAT_EXC_RELATIVE_MOTION)   /* hook: fmu_src/excitation.py */
        relative_motion_diffraction(h, lvbuf, U, w0);
    for (i = 0; i < nx; i++) {
        double *row_i = t->wrow + (size_t)i * nf * NWR;
        station = lvbuf + (size_t)i * NWC * nl;
        /* values at the fine nodes: PCHIP along the draught (linear for < 3 levels) */
        for (c = 0; c < NWC; c++) {
            if (nl < 3) linear_onto(h, station + c * nl, row_i + c, NWR);
            else pchip_onto(h, station + c * nl, row_i + c, NWR, dk);
        }
        for (m = 0; m < nf; m++) {   /* slopes to the next node; the top node: clamped */
            double *r = row_i + (size_t)m * NWR, *next = r + NWR;
            int last = m == nf - 1;
            for (c = WR_A; c < WR_SLOPE; c++) r[WR_SLOPE + c] = last ? 0.0 : next[c] - r[c];
            r[WR_CL] = last ? 1.0 : 0.0;
            r[NWR - 1] = 0.0;
        }
    }
    free(lvbuf);
    cat_lookup(h, t, 0.0, 0.0, 0.0, 0.0, t->y_rest);
    {   /* Simulator._lin_coeffs: A, B, C, F_FK, F_D at rest, A(U = 0) */
        const double *y = t->y_rest;
        double lin[23] = {y[Y_A33], y[Y_A35], y[Y_A53], y[Y_A55], y[Y_B33], y[Y_B35], y[Y_B53],
                          y[Y_B55], h->C[0], h->C[1], h->C[2], h->C[3], y[Y_F3FK_RE],
                          y[Y_F3FK_IM], y[Y_F5FK_RE], y[Y_F5FK_IM], y[Y_F3D_RE], y[Y_F3D_IM],
                          y[Y_F5D_RE], y[Y_F5D_IM], y[Y_A33_0], y[Y_A35_0], y[Y_A55_0]};
        memcpy(t->lin, lin, sizeof lin);
    }
    return 0;
}

/* the hydrostatic part of the lookup (eqs. 21-23), written once for both strategies: at the
 * calm-water draught of station i (us: its fractional fine-grid index before the clamp) the
 * static rows' S, M1, S', M1' and the clamp flag, their weighted sums, and the integrands in
 * o (CAT_SV_S..; o NULL: not kept) */
typedef struct { double S_w, S_wx, M1_w, SP_w, SP_wx, M1P_w, M1P_wx, ncs; } StaticSums;

static inline void static_station(const CatHull *h, const double *ws, int i, double us,
                                  double top, StaticSums *q, double *o) {
    int js;
    double ts, vS, vM1, vSP, vM1P;
    const double *rs;
    us = us > top ? top : us;             /* clamp to the table; NaN -> 0: never outside */
    if (!(us >= 0.0)) us = 0.0;
    js = (int)us; ts = us - js;
    rs = h->srow + ((size_t)i * h->n_fine + js) * NSR;
    vS = rs[SR_S] + ts * rs[SR_DS];
    vM1 = rs[SR_M1] + ts * rs[SR_DM1];
    vSP = rs[SR_SP];
    vM1P = rs[SR_M1P];
    q->ncs += rs[SR_CL];
    q->S_w += ws[0] * vS; q->S_wx += ws[1] * vS; q->M1_w += ws[0] * vM1;
    q->SP_w += ws[0] * vSP; q->SP_wx += ws[1] * vSP; q->M1P_w += ws[0] * vM1P;
    q->M1P_wx += ws[1] * vM1P;
    if (o) { o[CAT_SV_S] = vS; o[CAT_SV_M1] = vM1; o[CAT_SV_SP] = vSP; o[CAT_SV_M1P] = vM1P; }
}

static void static_sums_into(const StaticSums *q, Integrals *I) {
    I->S_w = q->S_w; I->S_wx = q->S_wx; I->M1_w = q->M1_w; I->SP_w = q->SP_w;
    I->SP_wx = q->SP_wx; I->M1P_w = q->M1P_w; I->M1P_wx = q->M1P_wx;
}

void cat_hydrostatic_lookup(const CatHull *h, const CatTables *t, double heave, double pitch,
                            double y[NY], double *station) {
    const CatDatabase *db = h->db;
    double top = (h->n_fine - 1) + 0.5;
    StaticSums q = {0, 0, 0, 0, 0, 0, 0, 0};
    Integrals I;
    int i;
    for (i = 0; i < h->n_x; i++) {
        const double *ws = t->ws + i * NWS;
        static_station(h, ws, i, ws[7] + ws[8] * heave + ws[9] * pitch, top, &q,
                       station ? station + (size_t)i * CAT_NSV : NULL);
    }
    static_sums_into(&q, &I);
    hydrostatic_force_terms(&I, db->rho, db->g, db->n_hulls, db->vcg, y);
    y[Y_NCLAMP_STATIC] = q.ncs;
}

/* the per-stage sectional lookup (model.py lookup): coefficients of eqs. 6-13, exciting-force
 * amplitudes of eqs. 14-20 at the instantaneous draught of eq. (3), hydrostatic terms at the
 * calm-water draught; a = R zeta0 cos(theta), b = R zeta0 sin(theta) */
static inline void lookup(const CatHull *h, const CatTables *t, double heave, double pitch,
                          double a, double b, double y[NY], double *station) {
    const CatDatabase *db = h->db;
    int i, nx = h->n_x, nf = h->n_fine;
    double top = (nf - 1) + 0.5, ncl = 0.0, end[2][5];
    StaticSums q = {0, 0, 0, 0, 0, 0, 0, 0};
    Integrals I;
    memset(&I, 0, sizeof I);
    /* the integrals of INTEGRAL_KEYS, accumulated in locals (registers) */
    double a_w = 0, a_wx = 0, a_wxx = 0, b_w = 0, b_wx = 0, b_wxx = 0;
    double fkm_wc = 0, fkm_ws = 0;
    double fk_wc = 0, fk_ws = 0, fk_wxc = 0, fk_wxs = 0, fr_wc = 0, fr_ws = 0, fr_wxc = 0;
    double fr_wxs = 0, fi_wc = 0, fi_ws = 0, fi_wxc = 0, fi_wxs = 0;
    for (i = 0; i < nx; i++) {
        const double *ws = t->ws + i * NWS;
        /* fractional fine-grid index of the calm-water and the instantaneous draught, eq. (3) */
        double us = ws[7] + ws[8] * heave + ws[9] * pitch;
        double uw = us + ws[10] * a + ws[11] * b;
        int jw;
        double tw, va, vb, vfk, vfkm, vfr, vfi;
        double *o = station ? station + (size_t)i * CAT_NSV : NULL;
        const double *rw;
        uw = uw > top ? top : uw;             /* clamp to the table; NaN -> 0: never outside */
        if (!(uw >= 0.0)) uw = 0.0;
        jw = (int)uw; tw = uw - jw;
        rw = t->wrow + ((size_t)i * nf + jw) * NWR;
        va = rw[WR_A] + tw * rw[WR_SLOPE + WR_A];
        vb = rw[WR_B] + tw * rw[WR_SLOPE + WR_B];
        vfk = rw[WR_FK] + tw * rw[WR_SLOPE + WR_FK];
        vfkm = rw[WR_FKM] + tw * rw[WR_SLOPE + WR_FKM];
        vfr = rw[WR_FDRE] + tw * rw[WR_SLOPE + WR_FDRE];
        vfi = rw[WR_FDIM] + tw * rw[WR_SLOPE + WR_FDIM];
        ncl += rw[WR_CL];
        static_station(h, ws, i, us, top, &q, o);            /* eqs. (21)-(23) */
        a_w += ws[0] * va; a_wx += ws[1] * va; a_wxx += ws[2] * va;
        b_w += ws[0] * vb; b_wx += ws[1] * vb; b_wxx += ws[2] * vb;
        fk_wc += ws[3] * vfk; fk_ws += ws[4] * vfk; fk_wxc += ws[5] * vfk;
        fk_wxs += ws[6] * vfk;
        fkm_wc += ws[3] * vfkm; fkm_ws += ws[4] * vfkm;
        fr_wc += ws[3] * vfr; fr_ws += ws[4] * vfr; fr_wxc += ws[5] * vfr;
        fr_wxs += ws[6] * vfr;
        fi_wc += ws[3] * vfi; fi_ws += ws[4] * vfi; fi_wxc += ws[5] * vfi;
        fi_wxs += ws[6] * vfi;
        if (o) {                  /* the integrands at this station (CAT_SV_*) */
            o[CAT_SV_A] = va; o[CAT_SV_B] = vb; o[CAT_SV_FK] = vfk; o[CAT_SV_FKM] = vfkm;
            o[CAT_SV_FDRE] = vfr; o[CAT_SV_FDIM] = vfi;
        }
        if (i == 0 || i == nx - 1) {
            double *e = end[i == 0 ? 0 : 1];
            e[0] = va; e[1] = vb; e[2] = vfr; e[3] = vfi; e[4] = 0.0;
        }
    }
    I.a_w = a_w; I.a_wx = a_wx; I.a_wxx = a_wxx; I.b_w = b_w; I.b_wx = b_wx; I.b_wxx = b_wxx;
    I.fkm_wc = fkm_wc; I.fkm_ws = fkm_ws;
    I.fk_wc = fk_wc; I.fk_ws = fk_ws; I.fk_wxc = fk_wxc; I.fk_wxs = fk_wxs; I.fr_wc = fr_wc;
    I.fr_ws = fr_ws; I.fr_wxc = fr_wxc; I.fr_wxs = fr_wxs; I.fi_wc = fi_wc; I.fi_ws = fi_ws;
    I.fi_wxc = fi_wxc; I.fi_wxs = fi_wxs;
    static_sums_into(&q, &I);
    {   /* end terms [f]_L = f(bow) - f(stern) */
        int k;
        for (k = 0; k < 2; k++) {
            int i2 = k == 0 ? 0 : nx - 1;
            double e = k == 0 ? -1.0 : 1.0, x = h->x[i2], ex = e * x;
            double c = t->c[i2], s = t->s[i2], va = end[k][0], vb = end[k][1];
            double vfr = end[k][2], vfi = end[k][3];
            I.a_e += e * va; I.a_ex += ex * va; I.a_exx += ex * x * va;
            I.b_e += e * vb; I.b_ex += ex * vb; I.b_exx += ex * x * vb;
            I.fr_ec += e * c * vfr; I.fr_es += e * s * vfr; I.fr_exc += ex * c * vfr;
            I.fr_exs += ex * s * vfr;
            I.fi_ec += e * c * vfi; I.fi_es += e * s * vfi; I.fi_exc += ex * c * vfi;
            I.fi_exs += ex * s * vfi;
        }
    }
    if (h->radiation_speed_terms == CAT_RS_GERRITSMA_BEUKELMAN)   /* hook: radiation_speed.py */
        gerritsma_beukelman_coefficients(&I, t->forward_speed, t->omega_e, y);
    else
        strip_theory_coefficients(&I, t->forward_speed, t->omega_e, y);
    exciting_force_coefficients(&I, t->forward_speed, t->omega_e, y);
    if (h->froude_krylov_form == CAT_FK_COMPLETE) horizontal_froude_krylov_moment(&I, t->k, y);
    if (h->excitation_form != CAT_EXC_PAPER)      /* hook: documented variants (excitation.py) */
        diffraction_force_variant(&I, t->forward_speed, t->omega_e, t->k, h->excitation_form, y);
    hydrostatic_force_terms(&I, db->rho, db->g, db->n_hulls, db->vcg, y);
    y[Y_NCLAMP] = ncl;
    y[Y_NCLAMP_STATIC] = q.ncs;
}

void cat_lookup(const CatHull *h, const CatTables *t, double heave, double pitch, double a,
                double b, double y[NY]) {
    lookup(h, t, heave, pitch, a, b, y, NULL);
}

void cat_lookup_stations(const CatHull *h, const CatTables *t, double heave, double pitch,
                         double a, double b, double y[NY], double *station) {
    lookup(h, t, heave, pitch, a, b, y, station);
}
