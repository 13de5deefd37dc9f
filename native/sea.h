/* Any head sea with memory-effect radiation: the C99 port of fmu_src/sea_state.py (wave
 * components: spectra, square-root bins, numpy's default_rng; sea_state.c),
 * irregular_excitation.py (per-speed excitation tables, summed exciting forces;
 * sea_excitation.c), memory_radiation.py (state read-out of the passive fit, which the build
 * computes and writes into the database resource, docs/native_fmu.md) and sea_simulator.py
 * (SeaSimulator: the memory radiation strategy of the kernel, radiation_memory.c; the step and
 * the outputs are simulator.c's).  Conventions and messages as there; from model.c only the hull
 * (CatHull: at-rest draught, restoring matrix) and the static lookup tables. */
#ifndef CATAMARAN_SEA_H
#define CATAMARAN_SEA_H

#include <stddef.h>
#include "loads.h"
#include "model.h"
#include "section_values.h"
#include "validity.h"

/* sea_state (fmu_src/sea_state.py SEA_STATES, in that order) */
enum { CAT_SEA_REGULAR = 0, CAT_SEA_JONSWAP, CAT_SEA_PIERSON_MOSKOWITZ, CAT_SEA_TABLE };
#define CAT_DROPPED_ENERGY_WARNING 0.01     /* sea_state.DROPPED_ENERGY_WARNING */
#define CAT_WHOLE_SPECTRUM_LO 0.2           /* sea_state.WHOLE_SPECTRUM, x omega_p */
#define CAT_WHOLE_SPECTRUM_HI 40.0
#define CAT_MAX_OUTSIDE_COMPONENTS 5000     /* sea_state.MAX_OUTSIDE_COMPONENTS */

/* WaveComponents (CatWaves: model.h) and what both radiation strategies take from them */
void cat_waves_free(CatWaves *w);
/* make_sea: a spectrum's n components over the database range (lo, hi) and, with whole, the
 * energy outside it as components after them (the whole spectrum, WHOLE_SPECTRUM); a table's
 * components inside (lo, hi); 0 or -1 with the message */
int cat_spectrum_components(double hs, double tp, double gamma, int n, long long seed,
                            double lo, double hi, int whole, CatWaves *w, char *err);
int cat_table_components(const char *path, double lo, double hi, CatWaves *w, char *err);
/* the same table given in memory (n components: frequency [rad/s], amplitude [m], phase [rad];
 * the file's checks, messages naming the arrays wave_component_*) */
int cat_array_components(const double *frequency, const double *amplitude, const double *phase,
                         int n, double lo, double hi, CatWaves *w, char *err);
int cat_regular_component(double amplitude, double frequency, CatWaves *w);
/* a regular wave's new amplitude and frequency (SeaSimulator.set_wave: every component, the
 * peak) */
void cat_waves_set_regular(CatWaves *w, double amplitude, double frequency);
/* the phases theta_j(t) = omega_e,j (t - t_ref) + theta_ref_j of n components (_theta; inline:
 * the frequency strategy's every RK4 stage) */
static inline void cat_waves_theta(int n, const double *we, double t_ref,
                                   const double *theta_ref, double t, double *out) {
    int j;
    for (j = 0; j < n; j++) out[j] = we[j] * (t - t_ref) + theta_ref[j];
}
/* the elevation at x of n components (wave_elevation): sum_j cos(k_j x) cs_j - sin(k_j x)
 * cs_{n+j} = sum_j R a_j cos(theta_j + k_j x), cs = R a (cos theta, sin theta) the time vector */
double cat_waves_elevation(int n, const double *k, const double *cs, double x);
/* the steepness message of the sea ("" if none; validity.c): a regular wave H/lambda > 1/7
 * (H = 2 a, lambda = 2 pi / k0), a sea state Hs/lambda_p > 1/15 (a table: Hs of its
 * components, else hs) */
void cat_waves_steepness(const CatWaves *w, int sea_state, double k0, double hs, double g,
                         char *msg, size_t n);

/* SeaSimulator parameters (its keyword arguments) */
typedef struct {
    int sea_state, mode, froude_krylov_form;
    int excitation_form;            /* CAT_EXC_* (fmu_src/sea_options.py component_diffraction) */
    int hull_interaction;           /* CAT_HI_FULL or CAT_HI_NONE: the memory fit and f_D */
    int viscous_damping;            /* 1: quadratic cross-flow drag (sea_options.CrossFlowDrag) */
    double viscous_damping_factor;
    int validity;                   /* CAT_VALIDITY_* (fmu_src/validity.py, validity.c) */
    double wave_amplitude, wave_frequency, significant_wave_height, peak_period;
    double peak_enhancement;
    long long wave_seed;
    int wave_components;
    const char *wave_table;
    /* sea_state = 'table' with wave_table = "": the components from memory when
     * table_frequency is not NULL (the FMI 3.0 FMU's arrays; read at cat_sea_init only) */
    const double *table_frequency, *table_amplitude, *table_phase;
    int table_n;
    double forward_speed, ramp_periods, sinkage, trim, max_step_fraction, point_x;
    /* memory_speed_terms (fmu_src/memory_speed.py MemorySpeedForm): the memory input is
     * W + memory_input_speed U xi5; the memory momentum is convected when convect_memory */
    const char *memory_speed_terms;
    double memory_input_speed;
    int convect_memory;
} CatSeaParams;

#define CAT_SEA_PHASE_ROTATION 1           /* the kernel rotates the mid-stage phasors */
#define CAT_SEA_STAGE_SHARING 1            /* stage 3 reuses stage 2's station row dots */

/* the plain-data part of the FMU state (SeaSimulator.get_state): the kernel's part (model.h,
 * its layout CAT_STATE_LAYOUT), then theta_ref[n_components] and the memory states (re,
 * im)[n_memory] follow it in a state buffer: n_memory = 2 P complex states Y_a[P], Y_b[P] per
 * distinct pole and input signal (issue 21) */
typedef struct {
    CatKernelState ks;
    double t_ref;
    int n_components, n_memory;
} CatSeaState;

typedef struct {
    const CatDatabase *db;
    CatHull hull;
    CatTables stat;                 /* HullModel.prepare at mid frequency: static lookup */
    int have_hull, have_stat;
    CatSeaParams p;
    char wave_table[4096];
    CatWaves sea;
    /* memory fit (database resource), per distinct pole (issue 21): ns = P, the union of the
     * stations' poles whose read-out is not zero (pole_re, pole_im: (P)); the states
     * Y_a' = p Y_a + (xi3' + s U xi5), Y_b' = p Y_b + xi5' per pole, a station's states
     * X = Y_a - x Y_b; read-out rows (n_x * n_lv, 2 nr) of (a_inf, rho[P], m[P]) as (re, im)
     * value then slope to the next level (0 at a pole the station's fit does not have) */
    int ns, nr, nlev;
    double *pole_re, *pole_im, *rad, *rad_rest;     /* rad_rest: (n_x, nr) (re, im) at rest */
    /* linear mode: the at-rest rows summed over the stations (re, im per pole): w rho,
     * w x rho, w x^2 rho, w m, w x m (10 P), and sum w a_inf, w x a_inf, w x^2 a_inf */
    double *lin, A_rest[3];
    double *wb;                     /* (4, n_x): w, w x, e, e x */
    double *wxx;                    /* w x^2 */
    /* per forward speed (_prepare_speed) */
    int L;                          /* row length 4 n or 6 n */
    double *k, *we, *amp2, *uq, *Ec, *Es;           /* Ec, Es: (n_x, n) cos kx, -sin kx */
    double *wave;                   /* (n_x * n_lv, L) rows (excitation_tables) */
    double *Y_rest;                 /* (4, L) */
    double *Y_lin;                  /* (6, 2n) linear mode: Y_rest folded per force (issue 21) */
    CatAxisPoint *axis;             /* per component: its point of the database axes */
    double beam_max;                /* largest waterline beam (relative_motion) */
    double peak_we, k_peak, h3_rest, h5_rest, hmax, omega_force, C[4];
    double dropped;                 /* SeaSimulator.dropped_energy_fraction: the energy share of
                                     * the components the forces leave out */
    /* viscous_damping = 'on' (CrossFlowDrag): per station c = 1/2 rho C_D n Bw w and the
     * centroid depth; the wave velocity rows W (n_x, 2n): w = W @ cs at the stations */
    double *drag_c, *drag_ze, *drag_W;
    /* state */
    CatSeaState st;
    double *theta_ref, *Xre, *Xim;  /* Xre, Xim: the states Y_a[P], Y_b[P] (re, im) */
    /* work */
    double *phase0, *cs, *cq, *work;
    int *lev_j;                     /* per station: the draught level of the stage (QNL) */
    double *lev_t;                  /* and its fraction between the two levels */
    double *Sre, *Sim;              /* the third and fourth stages' states (exponential RK4) */
    double *Tre, *Tim;              /* the second stage buffer of the exponential RK4 */
    double *etd, etd_h;             /* its coefficients per pole (step_rule.c), sub-step etd_h */
    double *Nst;                    /* (4, 2) the two signals' forcing of the stages */
    double *xs;                     /* (2 P) one station's states X = Y_a - x Y_b (re, im) */
    int cs_valid;                   /* cs, cq hold the time vectors at cs_t (and cs_tref) */
    double cs_t, cs_tref;
    /* the phasor rotation of the mid-stage time vectors (issue 21): cs_exact: cs, cq at cs_t are
     * of exact cosines, whose unit values (cos theta, cos(theta - pi/2)) unit[2n] holds; rot[2n]:
     * (cos, sin)(omega_e rot_dt) per component for the half sub-step rot_dt (0: none yet) */
    int cs_exact;
    double *unit, *rot, rot_dt;
    /* per station: zeta and the dot products of its two level rows with the time vectors of
     * generation sta_gen (cs_gen counts the time vectors computed), at level sta_lev */
    unsigned long cs_gen, sta_gen;
    double *sta_ab;                 /* (n_x, 9) */
    int *sta_lev;
    void *snapshot;                 /* cat_sea_state_size bytes: rollback of a failed step */
    /* validity (SeaSimulator.validity_wave): the steepness message of the sea ("" if none),
     * zeta at the stations, the new episodes' warnings of the last step (validity = 'warn') */
    char steepness[CAT_VALIDITY_MSGLEN];
    double *zeta;
    /* the bound of |zeta| at the stations without them (issue 21, linear mode: no station pass
     * to take zeta from): zb_max = max |zeta_i| computed at zb_t (zb_valid), grown by
     * |t - zb_t| zb_rate (zb_rate = sum a_j |omega_e,j| >= |d zeta_i/dt| after the ramp) */
    int zb_valid;
    double zb_t, zb_max, zb_rate, zb_asum, zb_tv;
    int n_validity_messages;
    char validity_messages[N_VC][CAT_VALIDITY_MSGLEN];
} CatSea;

/* radiation_memory.c: the memory radiation strategy (SeaSimulator) */
int cat_sea_init(CatSea *s, const CatDatabase *db, const CatSeaParams *p, char *err);
void cat_sea_free(CatSea *s);
int cat_sea_set_forward_speed(CatSea *s, double U, char *err);
/* SeaSimulator.static_stiffness_problem: 0, or 1 with the message (the form's static pitch
 * stiffness C55 - U^2 int c dx <= 0 at the current speed; fmu_src/memory_speed.py) */
int cat_sea_static_problem(const CatSea *s, char *msg, size_t n);
int cat_sea_set_wave(CatSea *s, double amplitude, double frequency, char *err);
int cat_sea_step(CatSea *s, double dt, char *err);
void cat_sea_outputs(CatSea *s, double out[N_OUTPUTS]);
/* per-station memory force r[i] [N/m] and memory momentum mu[i] [N s/m] at the current state
 * (fmu_src/sea_simulator.py SeaSimulator.station_forces: r and mu of memory_readout),
 * i = 0..n_x-1 */
void cat_sea_memory_station_forces(CatSea *s, double *r, double *mu);
/* SeaSimulator.station_forces: every part's per-station densities at the current state (loads.h;
 * f allocated for n_x stations; accelerations: (xi3'', xi5'') of the outputs at this state, or
 * NULL: computed); 0, or -1 with the message */
int cat_sea_station_forces(CatSea *s, const double *accelerations, CatStationForces *f,
                           char *err);
size_t cat_sea_state_size(const CatSea *s);
void cat_sea_get_state(const CatSea *s, void *buffer);
int cat_sea_set_state(CatSea *s, const void *buffer, size_t size, char *err);


/* sea_excitation.c: the sea's exciting forces (irregular_excitation.py) */
/* four partial sums (the summation order of the Python tables' contraction) */
static inline double cat_dot(const double *a, const double *b, int n) {
    double r0 = 0.0, r1 = 0.0, r2 = 0.0, r3 = 0.0;
    int i;
    for (i = 0; i + 3 < n; i += 4) {
        r0 += a[i] * b[i]; r1 += a[i + 1] * b[i + 1];
        r2 += a[i + 2] * b[i + 2]; r3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; i++) r0 += a[i] * b[i];
    return (r0 + r1) + (r2 + r3);
}
/* the elevation of n components at a point whose rows Ec = cos(k_j x), Es = -sin(k_j x) are
 * tabulated: cat_waves_elevation with the tables (the stations of the validity checks) */
static inline double cat_waves_elevation_rows(int n, const double *Ec, const double *Es,
                                              const double *cs) {
    return cat_dot(Ec, cs, n) + cat_dot(Es, cs + n, n);
}
/* np.interp(d, levels, arange(n)) -> level j, fraction t (SeaSimulator._level_index) */
void cat_sea_level_index(const CatSea *s, double d, int *j, double *t);
/* a component outside the database range [lo, hi] of the wave frequency at this speed */
int cat_sea_outside(const CatSea *s, double lo, double hi, int j);
/* excitation_tables at the current forward speed (components inside [lo, hi]) */
int cat_sea_excitation_tables(CatSea *s, double lo, double hi, char *err);
void cat_sea_speed_terms(CatSea *s);           /* the diffraction speed-term vector */
void cat_sea_steepness(CatSea *s);             /* the steepness message of the sea, "" if none */
void cat_sea_phase_reference(CatSea *s, double t_ref, const double *theta_ref);
void cat_sea_theta(const CatSea *s, double t, double *out);     /* the phases at t */
/* the rotation factors of the half sub-step hh (a no-op when they are those of hh already) */
void cat_sea_phase_rotation(CatSea *s, double hh);
/* the time vectors cs, cq at t (cached; at t = cs_t + rot_dt of an exact cs_t: the exact
 * vectors rotated by omega_e rot_dt, else exact cosines); returns R(t) */
double cat_sea_time_vectors(CatSea *s, double t);
/* the summed exciting forces at the motion, with the time vectors of the stage */
typedef struct { double f3k, f3d, f5k, f5d, ncl; } CatSeaExcitation;
void cat_sea_exciting_forces(CatSea *s, double y3, double y5, CatSeaExcitation *e);
/* the per-station exciting-force densities before the quadrature at time t and motion (y3,
 * y5), 4 per station: p = f_FK . cs, d = h . cs, q = h . cq, m = (i k m_FK) . cs (h = f_D
 * e^{-ikx}); the forces are (w the trapezoidal weights, [.]_L = bow - stern)
 * F3_FK = sum w p, F3_D = sum w d + [q]_L, F5_FK = -sum w x p + sum w m,
 * F5_D = -sum w x d + sum w q - [x q]_L (irregular_excitation.exciting_forces); linear mode: at
 * the at-rest draught.  The sectional loads (issue 20) sum them over a part of the hull */
void cat_sea_station_densities(CatSea *s, double t, double y3, double y5, double *dens);
double cat_sea_elevation(CatSea *s, double xp);  /* the elevation at x (time vectors' t) */
/* the wave of the validity checks (a CatStrategy callback: ctx is the CatSea) */
void cat_sea_validity_wave(void *ctx, double t, double dt, CatValidityWave *w);

#endif
