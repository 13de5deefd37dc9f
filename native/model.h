/* Catamaran heave-pitch kernel: the C99 port of fmu_src/model.py (Fang, Chan & Incecik 1997).
 *
 * No global state: a Database (raw arrays of the resource file, docs/native_fmu.md), a Hull
 * (at-rest draught, static tables: HullModel.__init__), Tables (the per-(w_e, k) lookup table:
 * HullModel.prepare) and the frequency-radiation Simulator (radiation_frequency.c, a strategy
 * of the kernel simulator.c: RK4 with exact sub-stepping, Simulator.step).  Every
 * function returns 0 on success or -1 with a message in the caller's buffer (the messages are
 * those of the Python model).  Conventions as model.py: heave up, pitch BOW DOWN, incident wave
 * zeta(x, t) = zeta0 cos(theta + k x), exp(-i w_e t) for the complex amplitudes.
 */
#ifndef CATAMARAN_MODEL_H
#define CATAMARAN_MODEL_H

#include <stddef.h>

#define CAT_ERRLEN 1024

/* one memory-radiation fit of the resource (layout 4/5; fmu_tools/native.py memory_fit_arrays);
 * levels = 0: absent */
#define CAT_N_MEMORY_FITS 2
typedef struct {
    int levels, states;
    double *level, *pole_re, *pole_im;         /* (lv), (x, states) */
    double *a_inf;                             /* (x, lv) */
    double *rho_re, *rho_im, *m_re, *m_im;     /* (x, lv, states) */
} CatMemoryFit;

typedef struct {
    int n_x, n_d, n_omega, n_k;
    double n_hulls, mass, vcg, pitch_radius_of_gyration, rho, g, design_draught;
    double length, max_froude_number;          /* resolved as SectionDatabase.length etc. */
    double *x, *draught, *omega, *wavenumber;
    double *added_mass, *radiation_damping;    /* (x, draught, omega) */
    double deck_height, wetdeck_height;        /* database attributes (-1 where absent) */
    double separation;                         /* demi-hull separation (0 where absent) */
    double *froude_krylov;                     /* (x, draught, wavenumber) */
    double *froude_krylov_moment;              /* (x, draught, wavenumber) */
    double *diffraction_re, *diffraction_im;   /* (x, draught, omega, wavenumber) */
    double *added_mass_isolated, *radiation_damping_isolated;            /* hull_interaction */
    double *diffraction_isolated_re, *diffraction_isolated_im;
    double *waterline_beam, *section_area, *section_centroid_z;   /* (x, draught) */
    /* layout 4: the memory-radiation fit (sea.h; fmu_tools/native.py memory_fit_arrays) */
    CatMemoryFit memory_fit[CAT_N_MEMORY_FITS];   /* per hull_interaction CAT_HI_FULL, _NONE */
    /* layout 6: the weight curve of the whole craft (x) [kg/m] of the sectional loads (issue
     * 20; zeros with has_mass_per_length = 0 for a database built without it) */
    int has_mass_per_length;
    double *mass_per_length;
    void *block;                               /* one allocation holding every array */
} CatDatabase;

int cat_database_load(CatDatabase *db, const char *path, char *err);
void cat_database_free(CatDatabase *db);

/* ranges of the inputs allowed by the database (model.py wave_frequency_range etc.) */
void cat_wave_frequency_range(const CatDatabase *db, double U, double *lo, double *hi);
double cat_forward_speed_max(const CatDatabase *db, double wave_frequency); /* <= 0: none */

/* the lookup tables of model.py (COLUMNS), one row per (station, fine draught node), in two
 * compact parts: the wave columns looked up at the draught of eq. (3) (value, then slope to the
 * next node, clamp flag) and the static columns looked up at the calm-water draught */
/* NWC wave columns, their slopes, the clamp flag, one pad */
enum { WR_A, WR_B, WR_FK, WR_FDRE, WR_FDIM, WR_FKM, NWC, WR_SLOPE = NWC, WR_CL = 2 * WR_SLOPE,
       NWR = 14 };
enum { SR_S, SR_M1, SR_DS, SR_DM1, SR_SP, SR_M1P, SR_CL, NSR = 8 };

typedef struct {
    const CatDatabase *db;
    double sinkage, trim;
    int n_x, n_lv, n_fine, prepended_zero;
    double *x, *w;            /* stations, trapezoidal weights */
    double *levels;           /* database draughts (with d = 0 prepended if needed) */
    double *fine;             /* uniform fine draught grid 0..top, step h_fine */
    int *fine_parent;
    double h_fine;
    double *S_fine, *M1_fine; /* (n_x, n_fine) */
    double *srow;             /* (n_x, n_fine, NSR): static rows S, M1, slopes, S', M1', clamp */
    double *Bw_levels;        /* (n_x, n_lv) */
    double *d_rest;           /* at-rest draught per station */
    double static_offset[2];  /* s0, t0 */
    double C[4];              /* restoring matrix at rest (eqs. 21-23) */
    double mass, inertia, x_bow;
    int froude_krylov_form;   /* CAT_FK_COMPLETE / CAT_FK_PAPER (set by the simulator) */
    int excitation_form;      /* CAT_EXC_* (set by the simulator) */
    int hull_interaction;     /* CAT_HI_* (set by the simulator) */
    int radiation_speed_terms;  /* CAT_RS_* (set by the simulator) */
} CatHull;

int cat_hull_init(CatHull *h, const CatDatabase *db, double sinkage, double trim, char *err);
void cat_hull_free(CatHull *h);
int cat_check_frequency_and_speed(const CatHull *h, double w0, double U, char *err);

/* outputs of one lookup (model.py Y_NAMES) */
enum { Y_A33, Y_A35, Y_A53, Y_A55, Y_B33, Y_B35, Y_B53, Y_B55,
       Y_F3FK_RE, Y_F3FK_IM, Y_F5FK_RE, Y_F5FK_IM, Y_F3D_RE, Y_F3D_IM, Y_F5D_RE, Y_F5D_IM,
       Y_H3, Y_H5, Y_HL, Y_HQ3, Y_HQ5, Y_NCLAMP, Y_NCLAMP_STATIC, Y_A33_0, Y_A35_0, Y_A55_0,
       NY };

typedef struct {
    double wave_frequency, forward_speed, omega_e, k;
    double *wrow;             /* (n_x, n_fine, NWR): wave rows */
    double *c, *s;            /* cos(k x), sin(k x) */
    double *ws;               /* per station (NWS): quadrature weights w, w x, w x^2, w c, w s,
                                 w x c, w x s and the draught operator d_rest, -1, x, c, -s
                                 divided by the fine-grid step (model.py P) */
    double y_rest[NY];
    double lin[23];           /* model.py Simulator._lin_coeffs */
} CatTables;

int cat_tables_alloc(CatTables *t, const CatHull *h);
void cat_tables_free(CatTables *t);
int cat_prepare(const CatHull *h, double w0, double U, CatTables *t, char *err);
void cat_lookup(const CatHull *h, const CatTables *t, double heave, double pitch, double a,
                double b, double y[NY]);
/* the same lookup, with the interpolated sectional values of every station before the
 * quadrature in station[n_x * CAT_NSV] (the integrands of eqs. 6-23: a33, b33, f_FK, m_FK and
 * f_D (re, im) at the instantaneous draught of eq. (3); S, M1, S', M1' at the calm-water
 * draught): the per-station densities the sectional loads (issue 20) sum over a part */
enum { CAT_SV_A, CAT_SV_B, CAT_SV_FK, CAT_SV_FKM, CAT_SV_FDRE, CAT_SV_FDIM, CAT_SV_S, CAT_SV_M1,
       CAT_SV_SP, CAT_SV_M1P, CAT_NSV };
void cat_lookup_stations(const CatHull *h, const CatTables *t, double heave, double pitch,
                         double a, double b, double y[NY], double *station);

/* the hydrostatic part of the lookup alone (the same function the lookup calls per station):
 * y[Y_H3], y[Y_H5], y[Y_HL], y[Y_HQ3], y[Y_HQ5] and y[Y_NCLAMP_STATIC] at the calm-water
 * draught (the other entries untouched); station: CAT_SV_S, _M1, _SP, _M1P per station (or
 * NULL).  The memory strategy's hydrostatics (it needs no wave columns) */
void cat_hydrostatic_lookup(const CatHull *h, const CatTables *t, double heave, double pitch,
                            double y[NY], double *station);
#define CAT_HYDROSTATIC_LOOKUP 1    /* for drivers built against older kernels too */

/* eqs. (21)-(23): the hydrostatic force and bow-down moment about the at-rest equilibrium:
 * linear, -C xi (yl NULL, C the restoring matrix), or the exact form from a lookup yl at the
 * instantaneous calm-water draught less its at-rest values (h3_rest, h5_rest) */
static inline void cat_hydrostatic_force(const double C[4], const double *yl, double h3_rest,
                                         double h5_rest, double y3, double y5, double *h3,
                                         double *h5) {
    if (!yl) {
        *h3 = -C[0] * y3 - C[1] * y5;
        *h5 = -C[2] * y3 - C[3] * y5;
        return;
    }
    *h3 = yl[Y_H3] - h3_rest + yl[Y_HQ3] * y5 * y5;
    *h5 = yl[Y_H5] - h5_rest + (yl[Y_HL] + yl[Y_HQ5] * y5) * y5;
}

enum { NWS = 12 };

enum { CAT_LINEAR = 0, CAT_QUASI_NONLINEAR = 1 };
enum { CAT_STABILISED = 0, CAT_PAPER = 1 };
/* froude_krylov_form (model.py FROUDE_KRYLOV_FORMS): 0 = the default */
enum { CAT_FK_COMPLETE = 0, CAT_FK_PAPER = 1 };
/* excitation_form (fmu_src/excitation.py EXCITATION_FORMS, in that order): 0 = the default */
enum { CAT_EXC_PAPER = 0, CAT_EXC_WAVE_FREQUENCY, CAT_EXC_NO_SPEED_TERMS, CAT_EXC_ZERO_SPEED,
       CAT_EXC_RELATIVE_MOTION };
/* radiation_speed_terms (fmu_src/radiation_speed.py RADIATION_SPEED_TERMS, in that order) */
enum { CAT_RS_STF = 0, CAT_RS_GERRITSMA_BEUKELMAN };
/* hull_interaction (fmu_src/hull_interaction.py HULL_INTERACTION, in that order) */
enum { CAT_HI_FULL = 0, CAT_HI_NONE, CAT_HI_SPEED_DEPENDENT };

/* validity (fmu_src/validity.py VALIDITY_MODES) and its conditions, in sorted order of their
 * Python names (the order of the messages) */
enum { CAT_VALIDITY_WARN = 0, CAT_VALIDITY_ERROR = 1, CAT_VALIDITY_IGNORE = 2 };
enum { VC_DATABASE, VC_DECK, VC_PITCH, VC_STEEPNESS, VC_WETDECK, N_VC };
#define CAT_VALIDITY_MSGLEN 512

/* the kernel's part of the state of either radiation strategy, written once (issue 19): the
 * motion, the time, the host's inputs held over a step, the wave and speed they were prepared
 * for, the validity episodes; each strategy's state adds its own after it (the frequency one
 * its parameters and the wave phase, the memory one the phases and memory states, sea.h) */
#define CAT_STATE_LAYOUT 3      /* 3: this kernel part (issue 19); 2, 1: the memory states only */
typedef struct {
    int layout;                          /* CAT_STATE_LAYOUT */
    double time, y[4], ext3, ext5, ramp_duration;
    double forward_speed, wave_amplitude, wave_frequency;
    long clamp_events;
    int validity_active[N_VC];           /* ValidityMonitor.active: condition -> last time */
    double validity_last[N_VC];
} CatKernelState;

/* the sea of either radiation strategy (fmu_src/sea_state.py WaveComponents; sea_state.c, its
 * functions in sea.h): components omega0 [rad/s], a [m], phi [rad]; a regular wave is a sea of
 * one component (cat_regular_component), the only sea of the frequency strategy */
typedef struct {
    int n;
    double *frequency, *amplitude, *phase;    /* omega0 [rad/s], a [m], phi [rad] */
    double dropped_energy_fraction, peak_frequency;
} CatWaves;

/* everything that evolves in time or is set by the host: plain data (FMU state) */
typedef struct {
    CatKernelState ks;
    int mode, radiation_form, start_from_linear, froude_krylov_form, excitation_form;
    int hull_interaction, radiation_speed_terms;
    int viscous_damping;                 /* 0 off, 1 on */
    double viscous_damping_factor;
    double ramp_periods, sinkage, trim, max_step_fraction, point_x;
    double phase;                        /* the regular wave's phase theta at time (its
                                          * reference: sea.h cat_waves_theta, t_ref = time) */
    int validity;                        /* CAT_VALIDITY_* */
} CatSimState;

typedef struct {
    CatHull hull;
    CatTables tab;
    int have_hull;
    CatSimState st;
    CatWaves sea;             /* the regular wave: one component (amplitude, frequency of st) */
    double *zeta;             /* the wave elevation at the stations (the validity checks) */
    double zeta_t, zeta_phase;              /* at this time and phase (made when needed) */
    char steepness[CAT_VALIDITY_MSGLEN];    /* the wave's steepness message, "" if none */
    double omega_e, k, encounter_period, ramp_end;
    /* viscous cross-flow drag (viscous.c): per station c, the wave velocity factors, the
     * Lorentz coefficient (linear mode) and the linear-system terms B_V, C_V, F_V */
    double *visc_c, *visc_cw, *visc_sw, *visc_beq;
    int visc_linear;
    /* the sectional values at rest of the prepared tables (n_x * CAT_NSV, cat_lookup_stations
     * at zero motion and wave: radiation_frequency.c, for the loads' station forces) */
    double *rest_station;
    double *out_station;      /* the same at the state of the last cat_sim_outputs (QNL) */
    double out_y[NY];         /* and that lookup's sums (QNL) */
    double visc_B[4], visc_C[4], visc_Fr[2], visc_Fi[2];
    /* validity = 'warn': the episodes that started in the last step (validity.c) */
    int n_validity_messages;
    char validity_messages[N_VC][CAT_VALIDITY_MSGLEN];
} CatSimulator;

/* outputs (model.py OUTPUT_NAMES) */
enum { O_TIME, O_HEAVE, O_PITCH, O_HEAVE_VELOCITY, O_PITCH_VELOCITY, O_HEAVE_ACCELERATION,
       O_PITCH_ACCELERATION, O_WAVE_ELEVATION_CG, O_BOW_VERTICAL_DISPLACEMENT,
       O_BOW_VERTICAL_VELOCITY, O_BOW_VERTICAL_ACCELERATION, O_BOW_RELATIVE_MOTION,
       O_POINT_VERTICAL_DISPLACEMENT, O_POINT_VERTICAL_VELOCITY, O_POINT_VERTICAL_ACCELERATION,
       O_POINT_RELATIVE_MOTION, O_POINT_WAVE_ELEVATION, O_ENCOUNTER_FREQUENCY, O_WAVENUMBER,
       O_RAMP, O_HEAVE_FORCE_FROUDE_KRYLOV, O_HEAVE_FORCE_DIFFRACTION, O_HEAVE_FORCE_RADIATION,
       O_HEAVE_FORCE_HYDROSTATIC, O_HEAVE_FORCE_EXTERNAL, O_PITCH_MOMENT_FROUDE_KRYLOV,
       O_PITCH_MOMENT_DIFFRACTION, O_PITCH_MOMENT_RADIATION, O_PITCH_MOMENT_HYDROSTATIC,
       O_PITCH_MOMENT_EXTERNAL, O_HEAVE_FORCE_VISCOUS, O_PITCH_MOMENT_VISCOUS,
       O_CLAMPED_SECTIONS, O_CLAMPED_SECTIONS_STATIC, O_DROPPED_WAVE_ENERGY_FRACTION,
       /* issue 20 (fmu_src/time_domain_loads.py LOAD_OUTPUTS; loads.c) */
       O_VERTICAL_SHEAR_FORCE, O_VERTICAL_BENDING_MOMENT, O_STILL_WATER_SHEAR_FORCE,
       O_STILL_WATER_BENDING_MOMENT, O_WAVE_INDUCED_SHEAR_FORCE, O_WAVE_INDUCED_BENDING_MOMENT,
       O_WET_DECK_CLEARANCE_BOW, O_WET_DECK_CLEARANCE_POINT, N_OUTPUTS };

/* Simulator.__init__ (state st holds the parameters; time, phase, motion are reset) */
int cat_sim_init(CatSimulator *s, const CatDatabase *db, const CatSimState *params, char *err);
void cat_sim_free(CatSimulator *s);
int cat_sim_set_forward_speed(CatSimulator *s, double U, char *err);
int cat_sim_set_wave(CatSimulator *s, double amplitude, double frequency, char *err);
int cat_sim_step(CatSimulator *s, double dt, char *err);
int cat_sim_outputs(CatSimulator *s, double out[N_OUTPUTS], char *err);
/* Simulator.set_state: restore a state (hull and tables re-derived when needed) */
int cat_sim_set_state(CatSimulator *s, const CatDatabase *db, const CatSimState *st, char *err);
/* the frequency strategy's sea: 0 for one component, or 1 with the reason (a sea of more
 * components needs the memory strategy) */
int cat_sim_sea_problem(const CatWaves *sea, char *err);

/* the linear system at rest without the viscous drag (Z, F of LinearSystem.response) and a
 * complex 2x2 solve */
void cat_linear_system(const CatSimulator *s, double zr[4], double zi[4], double fr[2],
                       double fi[2]);
void cat_solve2(const double zr[4], const double zi[4], const double fr[2], const double fi[2],
                double Hr[2], double Hi[2]);

/* the per-station sectional values at the current state (radiation_frequency.c; CAT_SV_*) and
 * the wave's a = R zeta0 cos(theta), b = R zeta0 sin(theta) */
void cat_sim_station_values(CatSimulator *s, double *station, double *a, double *b);


/* the message into err (CAT_ERRLEN bytes; err may be NULL) */
void cat_fail(char *err, const char *fmt, ...);

/* Python repr() of a float (shortest round-trip digits), for messages identical to Python's */
void cat_repr(double v, char *buf, size_t n);

/* numpy.gradient(a, x) at station i from a3 = (a[i-1], a[i], a[i+1]) (model.c) */
double cat_gradient_x(const double *x, int nx, int i, const double a3[3]);

/* fmu_src/excitation.py relative_motion_diffraction (Gerritsma & Beukelman 1967) at station-level
 * q of the database: f_D = (-w0^2 a33 - i w0 (b33 - U da33/dx)) zeta*, zeta* = f_FK / (rho g n
 * Bw); a section of beam below 1e-9 of the widest (beam_max > 0) carries no force */
static inline void cat_relative_motion_force(const CatDatabase *db, size_t q, double beam_max,
                                             double w0, double U, double a33, double b33,
                                             double da33dx, double fk, double *fr, double *fi) {
    double bw = db->waterline_beam[q];
    double zeta = bw > 1e-9 * beam_max ? fk / (db->rho * db->g * (db->n_hulls * bw)) : 0.0;
    *fr = -w0 * w0 * a33 * zeta;
    *fi = -w0 * (b33 - U * da33dx) * zeta;
}

#endif
