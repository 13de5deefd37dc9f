/* Wave components of a long-crested irregular head sea (fmu_src/sea_state.py; sea.h).
 *
 * The numbers are those of the Python reference to the last bits: numpy's default_rng
 * (pcg64.c), np.linspace, np.trapezoid with numpy's pairwise summation, np.cumsum and np.interp
 * are reproduced operation for operation (tests/test_native_sea.py compares the components).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pcg64.h"
#include "pytext.h"
#include "sea.h"
#include "wave_table.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define N_SPECTRUM 20001      /* the spectrum's cumulative energy: np.linspace(lo, hi, 20001) */
#define N_M0 200001           /* _shape_m0: np.linspace(0.2 wp, 40 wp, 200001) (WHOLE_SPECTRUM) */

void cat_waves_free(CatWaves *w) {
    free(w->frequency);
    memset(w, 0, sizeof *w);
}

static int waves_alloc(CatWaves *w, int n) {
    memset(w, 0, sizeof *w);
    w->frequency = malloc(3 * (size_t)(n > 0 ? n : 1) * sizeof(double));
    if (!w->frequency) return -1;
    w->amplitude = w->frequency + n;
    w->phase = w->amplitude + n;
    w->n = n;
    return 0;
}

/* numpy's pairwise summation (add.reduce of a contiguous float64 array, initial 0) */
static double pairwise_sum(const double *a, size_t n) {
    if (n < 8) {
        double res = 0.0;
        size_t i;
        for (i = 0; i < n; i++) res += a[i];
        return res;
    }
    if (n <= 128) {
        double r[8], res;
        size_t i, j;
        for (j = 0; j < 8; j++) r[j] = a[j];
        for (i = 8; i < n - (n % 8); i += 8)
            for (j = 0; j < 8; j++) r[j] += a[i + j];
        res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) res += a[i];
        return res;
    }
    {
        size_t n2 = n / 2;
        n2 -= n2 % 8;
        return pairwise_sum(a, n2) + pairwise_sum(a + n2, n - n2);
    }
}

static void linspace(double a, double b, int n, double *out) {     /* np.linspace */
    double step = (b - a) / (n - 1);
    int i;
    for (i = 0; i < n; i++) out[i] = i * step + a;
    out[n - 1] = b;
}

/* un-normalised JONSWAP shape omega^-5 exp(-1.25 (wp/w)^4) gamma^r (_shape) */
static void jonswap_shape(const double *w, int n, double tp, double gamma, double *out) {
    double wp = 2.0 * M_PI / tp, wp2 = pow(wp, 2.0);
    int i;
    for (i = 0; i < n; i++) {
        double wv = w[i], sigma, r, dw;
        if (!(wv > 0)) { out[i] = 0.0; continue; }
        sigma = wv <= wp ? 0.07 : 0.09;
        dw = wv - wp;
        r = exp(-(dw * dw) / (2.0 * (sigma * sigma) * wp2));
        out[i] = pow(wv, -5.0) * exp(-1.25 * pow(wp / wv, 4.0)) * pow(gamma, r);
    }
}

static double jonswap_shape_m0(double tp, double gamma) {    /* _shape_m0: np.trapezoid */
    double wp = 2.0 * M_PI / tp, m0 = NAN;
    double *w = malloc(3 * (size_t)N_M0 * sizeof(double)), *S, *f;
    int i;
    if (!w) return NAN;
    S = w + N_M0;
    f = S + N_M0;
    linspace(CAT_WHOLE_SPECTRUM_LO * wp, CAT_WHOLE_SPECTRUM_HI * wp, N_M0, w);
    jonswap_shape(w, N_M0, tp, gamma, S);
    for (i = 0; i < N_M0 - 1; i++) f[i] = (w[i + 1] - w[i]) * (S[i + 1] + S[i]) / 2.0;
    m0 = pairwise_sum(f, N_M0 - 1);
    free(w);
    return m0;
}

/* np.interp(x, xp, fp) for increasing xp (repeated values allowed) */
static double interp(double x, const double *xp, const double *fp, int n) {
    int lo = 0, hi = n, j;
    if (x < xp[0]) return fp[0];
    if (x > xp[n - 1]) return fp[n - 1];
    while (lo < hi) {                /* j: the last index with xp[j] <= x */
        int mid = (lo + hi) / 2;
        if (x < xp[mid]) hi = mid; else lo = mid + 1;
    }
    j = lo - 1;
    if (j >= n - 1) return fp[n - 1];
    if (xp[j] == x) return fp[j];
    {
        double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
        double r = slope * (x - xp[j]) + fp[j];
        if (isnan(r)) {
            r = slope * (x - xp[j + 1]) + fp[j + 1];
            if (isnan(r) && fp[j] == fp[j + 1]) r = fp[j];
        }
        return r;
    }
}

/* _check: the Python message of a value outside [lo, hi] (or (lo, hi]) */
static int check_range(const char *name, double v, int is_int, double lo, double hi,
                       const char *unit, int lo_open, char *err) {
    int ok = isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
    char r[40];
    if (ok) return 0;
    if (is_int) snprintf(r, sizeof r, "%.0f", v); else cat_repr(v, r, sizeof r);
    cat_fail(err, "%s = %s is outside the allowed range %s%g, %g]%s%s", name, r,
             lo_open ? "(" : "[", lo, hi, unit[0] ? " " : "", unit);
    return -1;
}

/* how many components carry the energy fraction `dropped` outside the database when n carry
 * the rest (the same density of components), at most CAT_MAX_OUTSIDE_COMPONENTS, >= 0 */
static int outside_count(int n, double dropped) {
    double x = ceil((double)n * dropped / (1.0 - dropped) - 1e-3);
    return x > CAT_MAX_OUTSIDE_COMPONENTS ? CAT_MAX_OUTSIDE_COMPONENTS : (x > 0 ? (int)x : 0);
}

/* _outside_components: the energy outside (lo, hi) as m components after the n inside ones
 * (out has room for them), the draws continuing g; returns m (0: none), -1 out of memory */
static int outside_components(CatPcg64 *g, int n, double dropped, double m0, double tp,
                              double gamma, double lo, double hi, double alpha, CatWaves *out) {
    double wp = 2.0 * M_PI / tp, a = CAT_WHOLE_SPECTRUM_LO * wp, b = CAT_WHOLE_SPECTRUM_HI * wp;
    double *w, *S, *E, amp;
    int m = outside_count(n, dropped);
    int np_ = 0, i, p;
    if (m <= 0 || !(a < lo || hi < b)) return 0;
    w = malloc(3 * 2 * (size_t)N_SPECTRUM * sizeof(double));
    if (!w) return -1;
    S = w + 2 * N_SPECTRUM;
    E = S + 2 * N_SPECTRUM;
    for (p = 0; p < 2; p++) {         /* the grid below lo, then the grid above hi */
        double from = p ? hi : a, to = p ? b : lo;
        if (!(from < to)) continue;
        linspace(from, to, N_SPECTRUM, w + np_);
        jonswap_shape(w + np_, N_SPECTRUM, tp, gamma, S + np_);
        for (i = 0; i < N_SPECTRUM; i++) S[np_ + i] = alpha * S[np_ + i];
        for (i = 0; i < N_SPECTRUM; i++) {      /* E: trapezoids, 0 across the gap */
            int k = np_ + i;
            if (k == 0) E[0] = 0.0;
            else if (i == 0) E[k] = E[k - 1] + 0.0;
            else E[k] = E[k - 1] + 0.5 * (S[k] + S[k - 1]) * (w[k] - w[k - 1]);
        }
        np_ += N_SPECTRUM;
    }
    if (!(E[np_ - 1] > 0.0)) { free(w); return 0; }
    {
        double Eend = E[np_ - 1];
        double *f = out->frequency + n, *ph = out->phase + n;
        for (i = 0; i < np_; i++) S[i] = E[i] / Eend;               /* S reused: E / E[-1] */
        for (i = 0; i < m; i++) ph[i] = cat_pcg64_random(g);         /* u, then phases */
        for (i = 0; i < m; i++) f[i] = interp((i + ph[i]) / m, S, w, np_);
        for (i = 0; i < m; i++) ph[i] = 0.0 + (2.0 * M_PI - 0.0) * cat_pcg64_random(g);
    }
    amp = sqrt(2.0 * dropped * m0 / m);
    for (i = 0; i < m; i++) out->amplitude[n + i] = amp;
    free(w);
    return m;
}

/* _square_root_bins: n bins of equal int sqrt(S) dw over the grid w[N_SPECTRUM] (E the
 * cumulative energy), one component per bin at the median of the bin's energy; writes the
 * frequencies and the bins' energy fractions E_j / E[-1]; 0, or -1 out of memory */
static int square_root_bins(int n, const double *w, const double *S, const double *E,
                            double *freq, double *energy) {
    double *R = malloc((2 * (size_t)N_SPECTRUM + (size_t)n + 1) * sizeof(double)), *P, *p;
    double Rend, Eend = E[N_SPECTRUM - 1];
    int i;
    if (!R) return -1;
    P = R + N_SPECTRUM;
    p = P + N_SPECTRUM;
    R[0] = 0.0;                                   /* cumulative sqrt(S) (trapezoid, cumsum) */
    for (i = 1; i < N_SPECTRUM; i++)
        R[i] = R[i - 1] + 0.5 * (sqrt(S[i]) + sqrt(S[i - 1])) * (w[i] - w[i - 1]);
    Rend = R[N_SPECTRUM - 1];
    for (i = 0; i < N_SPECTRUM; i++) R[i] = R[i] / Rend;
    for (i = 0; i < N_SPECTRUM; i++) P[i] = E[i] / Eend;
    for (i = 0; i <= n; i++)                      /* the energy fraction below each edge */
        p[i] = interp(interp((double)i / n, R, w, N_SPECTRUM), w, P, N_SPECTRUM);
    for (i = 0; i < n; i++) {
        freq[i] = interp(0.5 * (p[i] + p[i + 1]), P, w, N_SPECTRUM);
        energy[i] = p[i + 1] - p[i];
    }
    free(R);
    return 0;
}

int cat_spectrum_components(double hs, double tp, double gamma, int n, long long seed,
                            double lo, double hi, int whole, CatWaves *out, char *err) {
    double wp, m0, frac_in, m0_in, dropped, *w, *S, *E, alpha = 0.0;
    CatPcg64 g;
    int i, m_max = 0;
    if (check_range("significant_wave_height", hs, 0, 0.0, 1e3, "m", 0, err)
        || check_range("peak_period", tp, 0, 0.0, 1e4, "s", 1, err)
        || check_range("peak_enhancement", gamma, 0, 1.0, 20.0, "", 0, err)
        || check_range("wave_components", n, 1, 1, 5000, "", 0, err))
        return -1;
    wp = 2.0 * M_PI / tp;
    if (!(lo < hi)) {
        cat_fail(err, "no wave frequency lies inside the database range at this forward_speed "
                 "(range [%.6g, %.6g] rad/s)", lo, hi);
        return -1;
    }
    w = malloc(3 * (size_t)N_SPECTRUM * sizeof(double));
    if (!w) { cat_fail(err, "out of memory"); return -1; }
    S = w + N_SPECTRUM;
    E = S + N_SPECTRUM;
    m0 = pow(hs / 4.0, 2.0);
    linspace(lo, hi, N_SPECTRUM, w);
    {   /* jonswap_spectrum(w, 1.0, tp, gamma): alpha = (1/4)^2 / m0 of the shape */
        alpha = pow(1.0 / 4.0, 2.0) / jonswap_shape_m0(tp, gamma);
        jonswap_shape(w, N_SPECTRUM, tp, gamma, S);
        for (i = 0; i < N_SPECTRUM; i++) S[i] = alpha * S[i];
    }
    E[0] = 0.0;                                   /* cumulative energy (trapezoid, cumsum) */
    for (i = 1; i < N_SPECTRUM; i++) E[i] = E[i - 1] + 0.5 * (S[i] + S[i - 1]) * (w[i] - w[i - 1]);
    frac_in = E[N_SPECTRUM - 1] * 16.0;
    if (!(frac_in > 1e-12)) {
        cat_fail(err, "the spectrum (peak_period = %g s, omega_p = %.4g rad/s) has no energy "
                 "inside the database range [%.6g, %.6g] rad/s", tp, wp, lo, hi);
        free(w);
        return -1;
    }
    dropped = 1.0 - frac_in > 0.0 ? 1.0 - frac_in : 0.0;
    m0_in = frac_in * m0;
    if (whole) m_max = outside_count(n, dropped);   /* room for the outside components */
    if (waves_alloc(out, n + m_max) != 0) { free(w); cat_fail(err, "out of memory"); return -1; }
    if (square_root_bins(n, w, S, E, out->frequency, out->amplitude) != 0) {
        cat_waves_free(out);
        free(w);
        cat_fail(err, "out of memory");
        return -1;
    }
    cat_pcg64_seed(&g, (unsigned long long)seed);
    for (i = 0; i < n; i++)                       /* rng.uniform(0, 2 pi): 0 + 2 pi u */
        out->phase[i] = 0.0 + (2.0 * M_PI - 0.0) * cat_pcg64_random(&g);
    for (i = 0; i < n; i++) out->amplitude[i] = sqrt(2.0 * m0_in * out->amplitude[i]);
    out->dropped_energy_fraction = dropped;
    out->peak_frequency = wp;
    free(w);
    if (whole) {
        int m = outside_components(&g, n, dropped, m0, tp, gamma, lo, hi, alpha, out);
        if (m < 0) { cat_waves_free(out); cat_fail(err, "out of memory"); return -1; }
        out->n = n + m;                   /* the arrays keep their room; n + m are used */
        out->dropped_energy_fraction = 0.0;
    }
    return 0;
}

int cat_regular_component(double amplitude, double frequency, CatWaves *w) {
    if (waves_alloc(w, 1) != 0) return -1;
    w->frequency[0] = frequency;
    w->amplitude[0] = amplitude;
    w->phase[0] = 0.0;
    w->peak_frequency = frequency;
    return 0;
}

void cat_waves_set_regular(CatWaves *w, double amplitude, double frequency) {
    int j;
    for (j = 0; j < w->n; j++) {
        w->amplitude[j] = amplitude;
        w->frequency[j] = frequency;
    }
    w->peak_frequency = frequency;
}

double cat_waves_elevation(int n, const double *k, const double *cs, double x) {
    int j;
    double z = 0.0;
    for (j = 0; j < n; j++) {
        double kx = x * k[j];
        z += cos(kx) * cs[j] + -sin(kx) * cs[n + j];
    }
    return z;
}

void cat_waves_steepness(const CatWaves *w, int sea_state, double k0, double hs, double g,
                         char *msg, size_t n) {
    double lam;
    msg[0] = 0;
    if (sea_state == CAT_SEA_REGULAR) {
        double H = 2.0 * w->amplitude[0], lw = 2.0 * M_PI / k0;
        if (H / lw > BREAKING_STEEPNESS) cat_steepness_message(H, lw, 0, msg, n);
        return;
    }
    if (sea_state == CAT_SEA_TABLE) {
        double m0 = 0.0;
        int j;
        for (j = 0; j < w->n; j++) m0 += w->amplitude[j] * w->amplitude[j];
        hs = 4.0 * sqrt(m0 / 2.0);
    }
    lam = w->peak_frequency > 0 ? 2.0 * M_PI * g / (w->peak_frequency * w->peak_frequency)
                                : 0.0;
    if (lam > 0 && hs / lam > SEA_STATE_STEEPNESS) cat_steepness_message(hs, lam, 1, msg, n);
}

/* the checks and the copy of table components (one place for the file's and the arrays'):
 * element i is (f[i*stride], a[i*stride], ph[i*stride]); `what` starts the messages, `item`
 * names an element in the listing of those outside the range ("line" of a file, 1-based) */
static int checked_components(const char *what, const char *item, const double *f,
                              const double *a, const double *ph, int rows, int stride,
                              double lo, double hi, CatWaves *out, char *err) {
    int bad = 0, i, imax = 0;
    for (i = 0; i < rows; i++)
        if (!isfinite(f[i * stride]) || !isfinite(a[i * stride]) || !isfinite(ph[i * stride])
            || a[i * stride] < 0) {
            cat_fail(err, "%s: values must be finite and amplitudes >= 0", what);
            return -1;
        }
    for (i = 0; i < rows; i++)
        bad += f[i * stride] < lo * (1 - 1e-9) || f[i * stride] > hi * (1 + 1e-9);
    if (bad) {
        size_t used = (size_t)snprintf(err, CAT_ERRLEN, "%s: %d component(s) outside the "
                                       "database range [%.6g, %.6g] rad/s at this "
                                       "forward_speed: ", what, bad, lo, hi);
        int listed = 0;
        for (i = 0; i < rows && listed < 20; i++)
            if (f[i * stride] < lo * (1 - 1e-9) || f[i * stride] > hi * (1 + 1e-9)) {
                used += (size_t)snprintf(err + (used < CAT_ERRLEN ? used : CAT_ERRLEN - 1),
                                         used < CAT_ERRLEN ? CAT_ERRLEN - used : 1,
                                         "%s%s %d: %.6g rad/s", listed ? ", " : "", item, i + 1,
                                         f[i * stride]);
                listed++;
            }
        return -1;
    }
    if (waves_alloc(out, rows) != 0) {
        cat_fail(err, "out of memory");
        return -1;
    }
    for (i = 0; i < rows; i++) {
        out->frequency[i] = f[i * stride];
        out->amplitude[i] = a[i * stride];
        out->phase[i] = ph[i * stride];
        if (a[i * stride] > a[imax * stride]) imax = i;
    }
    out->peak_frequency = f[imax * stride];
    out->dropped_energy_fraction = 0.0;
    return 0;
}

/* table_components: 'frequency amplitude phase' per line, '#' comments (wave_table.c reads) */
int cat_table_components(const char *path, double lo, double hi, CatWaves *out, char *err) {
    CatWaveTable table;
    int status;
    char rp[2 * 4096 + 8], what[2 * 4096 + 32];
    if (cat_read_wave_table(path, &table, err) != 0) return -1;
    cat_py_repr_utf8(path, rp, sizeof rp);       /* {str(path)!r} */
    if (table.cols != 3 || table.rows < 1) {
        cat_fail(err, "wave_table = %s: need 3 columns 'frequency amplitude phase' and at "
                 "least one line, got shape (%d, %d)", rp, table.rows,
                 table.rows ? table.cols : 1);
        cat_wave_table_free(&table);
        return -1;
    }
    snprintf(what, sizeof what, "wave_table = %s", rp);
    status = checked_components(what, "line", table.data, table.data + 1, table.data + 2,
                                table.rows, 3, lo, hi, out, err);
    cat_wave_table_free(&table);
    return status;
}

/* the table's components given in memory (the FMI 3.0 FMU's arrays wave_component_frequency,
 * _amplitude, _phase of n elements each): the file's checks and messages */
int cat_array_components(const double *frequency, const double *amplitude, const double *phase,
                         int n, double lo, double hi, CatWaves *out, char *err) {
    if (n < 1 || !frequency || !amplitude || !phase) {
        cat_fail(err, "wave_component_frequency, _amplitude, _phase: need at least one "
                 "component, got %d", n);
        return -1;
    }
    return checked_components("wave_component_frequency, _amplitude, _phase", "element",
                              frequency, amplitude, phase, n, 1, lo, hi, out, err);
}
