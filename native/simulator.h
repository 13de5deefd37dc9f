/* The one time-domain kernel of the native FMU (issue 19): what the two radiation strategies
 * share, written once.
 *
 *   radiation_frequency.c  the paper's coefficients at the encounter frequency of one regular
 *                          wave (model.py Simulator; the lookup of model.c)
 *   radiation_memory.c     Cummins memory radiation in any sea (sea_simulator.py SeaSimulator),
 *                          its exciting forces from the sea's components (sea_excitation.c)
 *
 * The kernel (simulator.c) owns: the ramp (eq. 27), the equations of motion (eq. 1 / 25: the
 * 2x2 solve), the RK4 communication step (equal sub-steps, the physically possible range at every
 * sub-step end, the validity hook at the step end, the commit), the outputs (model.py
 * OUTPUT_NAMES) and the kernel's messages.  A strategy gives the right-hand side of each RK4
 * stage (it integrates its own extra states, if any, in the same calls), the wave of the validity
 * checks and the force terms of the outputs.
 */
#ifndef CATAMARAN_SIMULATOR_H
#define CATAMARAN_SIMULATOR_H

#include <stddef.h>
#include "model.h"
#include "physical_range.h"
#include "validity.h"

/* R(t) of eq. (27): (1 - cos(pi t / T_ramp)) / 2 for 0 < t < T_ramp = duration, 1 after it and
 * without a ramp (duration <= 0) */
double cat_ramp(double t, double duration);

/* eq. (1) / (25) solved for the accelerations: m (row-major 2x2, body and radiation inertia)
 * times (xi3'', xi5'') = (r3, r5); 0, or -1 if det m is not positive (det in *det) */
static inline int cat_accelerations(const double m[4], double r3, double r5, double *acc3,
                                    double *acc5, double *det) {
    *det = m[0] * m[3] - m[1] * m[2];
    if (!(*det > 0.0)) return -1;
    *acc3 = (m[3] * r3 - m[1] * r5) / *det;
    *acc5 = (m[0] * r5 - m[2] * r3) / *det;
    return 0;
}

/* the force terms of one right-hand side evaluation (the *_force_* / *_moment_* outputs) */
typedef struct {
    double acc3, acc5;                         /* xi3'', xi5'' */
    double fk3, fk5, fd3, fd5, h3, h5;         /* Froude-Krylov, diffraction, hydrostatic */
    double rad3, rad5;                         /* the whole radiation force (inertia included) */
    double fv3, fv5;                           /* viscous cross-flow drag */
    double ncl, ncs;                           /* clamped sections (wave, static lookup) */
    double ramp;                               /* R(t) */
} CatForces;

/* the wave at the output points and the sea's scalars */
typedef struct {
    double zeta_cg, zeta_bow, zeta_point;      /* elevation at x = 0, x_bow, point_x */
    double omega_e, k;                         /* encounter frequency, wavenumber (the peak's) */
    double dropped;                            /* dropped_wave_energy_fraction */
} CatWaveOutputs;

/* Simulator.outputs / SeaSimulator.outputs: every output of model.py OUTPUT_NAMES */
void cat_outputs(double o[N_OUTPUTS], double time, const double y[4], const CatForces *f,
                 double ext3, double ext5, double x_bow, double point_x,
                 const CatWaveOutputs *w);

/* a radiation strategy's part of the RK4 step (cat_step) */
typedef struct {
    /* before the sub-steps, with the sub-step h (e.g. the exponential RK4 coefficients) */
    void (*begin)(void *ctx, double h);
    /* the accelerations of stage k (0..3) of sub-step i at time t and motion y (xi3, xi5, xi3',
     * xi5'); a strategy with extra states advances them here; 0 or -1 with the message */
    int (*stage)(void *ctx, int k, int i, double h, double t, const double y[4], double acc[2],
                 char *err);
    /* the extra states at the end of a sub-step (NULL: none) */
    void (*substep_end)(void *ctx);
    /* after the sub-steps: 0, or -1 with the message (e.g. the extra states overflowed) */
    int (*states_check)(void *ctx, const CatPhysicalRange *r, double t, char *err);
    /* the wave of the validity checks at the step end t = t0 + dt */
    void (*validity_wave)(void *ctx, double t, double dt, CatValidityWave *w);
    /* the strategy's part of the commit (e.g. the wave phase) */
    void (*commit)(void *ctx, double dt);
    /* the sub-step ends: 0: t + h (Simulator.step), 1: t0 + (i + 1) h, the last t0 + dt
     * (SeaSimulator.step); kept so that both integrate to the bit as the Python simulators */
    int exact_end;
} CatStrategy;

/* the inputs of one step (held over it) */
typedef struct {
    const CatHull *hull;
    int memory;                                /* physical_range.c: the memory model's causes */
    const char *memory_speed_terms;
    double ext3, ext5, forward_speed, max_step_fraction;
    double hmax;                               /* the largest sub-step */
    double zeta_max;                           /* an upper bound of the wave elevation */
    int validity;                              /* CAT_VALIDITY_* */
    int *validity_active;                      /* the episode memory (FMU state) */
    double *validity_last;
    char (*validity_messages)[CAT_VALIDITY_MSGLEN];   /* validity = 'warn': the new episodes */
    int *n_validity_messages;
} CatStep;

/* a radiation strategy's part of a change of the host's parameters: the forward speed
 * (cat_set_forward_speed) and the regular wave (cat_set_wave) */
typedef struct {
    /* what the strategy refuses beyond the shared speed range (e.g. the regular wave's
     * frequency at the new speed): 0, or -1 with the message (NULL: nothing) */
    int (*speed_check)(void *ctx, double U, char *err);
    /* hold the wave phases continuous at the current time (NULL: the phase is a state) */
    void (*hold_phases)(void *ctx);
    /* prepare the tables at the speed and wave of the kernel state: 0, or -1 with the message */
    int (*prepare)(void *ctx, char *err);
    /* the strategy's part of a wave amplitude set (changed: it differs from the old one) */
    void (*amplitude_set)(void *ctx, int changed);
} CatParameterStrategy;

/* Simulator.set_forward_speed (fmu_src/simulator_base.py), written once for both strategies:
 * U finite, equal to the current speed a no-op, inside [0, U_max (1 + 1e-9)] of the database
 * (Froude number 0 to max_froude_number), the strategy's check, the phases held, the tables
 * prepared at U; a refused speed leaves ks->forward_speed and the tables as they were (0, or -1
 * with the message) */
int cat_set_forward_speed(const CatParameterStrategy *S, void *ctx, const CatHull *hull,
                          CatKernelState *ks, double U, char *err);

/* Simulator.set_wave for both strategies: the regular wave's amplitude and frequency (nothing
 * for an irregular sea, regular = 0) into the kernel state and the sea (sea_state.c); a new
 * frequency checked at the current speed (cat_check_frequency_and_speed), the phases held, the
 * tables prepared; a refused frequency leaves the old one and its tables (0, or -1 with the
 * message; the amplitude is set either way) */
int cat_set_wave(const CatParameterStrategy *S, void *ctx, const CatHull *hull,
                 CatKernelState *ks, CatWaves *sea, int regular, double amplitude,
                 double frequency, char *err);

/* the kernel's part of a stored state (CatKernelState) checked as values a host set: its layout
 * this build's, every value finite, time, speed, ramp and count not negative, the validity
 * episodes valid; 0, or 1 with the reason ("stored <who> state ...") */
int cat_kernel_state_problem(const CatKernelState *k, const char *who, char *why, size_t n);

/* one communication step of dt: n = ceil(dt / hmax) equal RK4 sub-steps (paper s. 2.5), the
 * physically possible range at every sub-step end, the validity checks at the end; y and *time
 * are committed only if every check passed (else -1 with the message; the strategy's extra
 * states may have moved: the caller restores them) */
int cat_step(const CatStrategy *S, void *ctx, const CatStep *p, double y[4], double *time,
             double dt, char *err);

#endif
