/* Validity checks of the time-domain model: the port of fmu_src/validity.py (ValidityMonitor).
 *
 * Once per step, before the new state is committed (the hook in simulator.c cat_step, the
 * wave from the radiation strategy: the regular wave of radiation_frequency.c, the sea of
 * sea_excitation.c), the conditions "database" (a section above the top database level), "deck",
 * "wetdeck" (the waterline reaches deck_height / wetdeck_height), "steepness" (H/lambda > 1/7)
 * and "pitch" (|pitch| > 10 deg) are evaluated.  Each is an episode: reported once when it
 * starts, ended when it has not held for one encounter period.  validity = warn: the messages
 * are left in the simulator's validity_messages for the FMU to log with fmi2Warning; error:
 * the step fails with the message (not committed); ignore: nothing.  The episode memory is part
 * of CatSimState / CatSeaState (FMU state).
 */
#ifndef CATAMARAN_VALIDITY_H
#define CATAMARAN_VALIDITY_H

#include "model.h"

#define BREAKING_STEEPNESS (1.0 / 7.0)         /* Michell 1893: H/lambda ~ 1/7 */
#define SEA_STATE_STEEPNESS (1.0 / 15.0)       /* DNV-RP-C205: Hs/lambda_p of a sea state */

/* the wave of the checks (ValidityMonitor._wave_terms / SeaSimulator.validity_wave) */
typedef struct {
    const CatHull *hull;
    double zr;                  /* an upper bound of |zeta| at every station */
    const double *zeta;         /* zeta at the stations (sea.h cat_waves_elevation_rows), or
                                 * NULL: stations(ctx) gives them when a check needs them */
    const double *(*stations)(void *ctx);
    void *ctx;
    const char *steepness;      /* NULL, or the steepness message (cat_steepness_message) */
    double encounter_period;    /* an episode ends when it has not held for this long */
    int linear;                 /* mode = linear: coefficients at the at-rest draught (the
                                 * messages say nothing is clamped, _above_top) */
} CatValidityWave;

#define CAT_VALIDITY_STATIONS 1     /* zeta or stations(ctx); the strategies' validity_wave
                                     * without a message buffer (drivers of older kernels) */

/* breaking_steepness_problem's text for a wave (sea_state 0: H/lambda > 1/7) or a sea state
 * (1: Hs/lambda_p > 1/15) */
void cat_steepness_message(double H, double lambda, int sea_state, char *msg, size_t n);
/* ValidityMonitor.check_step with the episode memory active/last[N_VC] (FMU state): 0 with the
 * new episodes' warnings in messages (validity = 'warn'), or -1 with the message of
 * ModelValidityError in err (validity = 'error': the step must not be committed) */
int cat_validity_episodes(const CatValidityWave *w, int mode, int *active, double *last,
                          double heave, double pitch, double t,
                          char messages[N_VC][CAT_VALIDITY_MSGLEN], int *n_messages, char *err);

#endif
