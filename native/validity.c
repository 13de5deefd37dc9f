/* Validity checks of the time-domain model: the port of fmu_src/validity.py (validity.h). */
#include "validity.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PITCH_LIMIT (10.0 * (M_PI / 180.0))     /* math.radians(10): the small-angle limit */
#define DEGREES(r) ((r) * (180.0 / M_PI))       /* math.degrees */

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ValidityMonitor.bind: deck and wet-deck heights of the database (inf where absent) */
static void deck_heights(const CatDatabase *db, double *deck, double *wetdeck) {
    *deck = db->deck_height > 0.0 ? db->deck_height : HUGE_VAL;
    *wetdeck = db->wetdeck_height > 0.0 && db->n_hulls > 1 ? db->wetdeck_height : HUGE_VAL;
}

/* the largest sectional draught (eq. 3) or calm-water draught at (heave, pitch) for the wave
 * w: first a bound over the sections, exactly only when the bound reaches a limit */
static double largest_draught(const CatValidityWave *w, double heave, double pitch,
                              double limit) {
    const CatHull *h = w->hull;
    double d_rest_max = h->d_rest[0], x_max = fabs(h->x[0]), d_max, calm_max;
    const double *zetas;
    int i;
    for (i = 1; i < h->n_x; i++) {
        if (h->d_rest[i] > d_rest_max) d_rest_max = h->d_rest[i];
        if (fabs(h->x[i]) > x_max) x_max = fabs(h->x[i]);
    }
    d_max = d_rest_max - heave + x_max * fabs(pitch) + w->zr;   /* >= every draught */
    if (!(d_max >= limit)) return d_max;
    zetas = w->zeta ? w->zeta : w->stations(w->ctx);
    for (i = 0; i < h->n_x; i++) {
        double x = h->x[i], motion = heave - x * pitch;
        double zeta = zetas[i];
        double d = (h->d_rest[i] + zeta) - motion;                          /* eq. (3) */
        double calm = h->d_rest[i] - motion;
        if (i == 0 || d > d_max) d_max = d;
        if (i == 0 || calm > calm_max) calm_max = calm;
    }
    return calm_max > d_max ? calm_max : d_max;
}

/* _above_top: what the model does above the top database level (linear mode clamps nothing) */
static void above_top(double top, int linear, char *out, size_t n) {
    if (linear)
        snprintf(out, n, "above the top database level %.4g m (linear mode: every coefficient "
                 "at the at-rest draught, nothing clamped)", top);
    else
        snprintf(out, n, "above the top database level %.4g m the coefficients are clamped", top);
}

/* ValidityMonitor.conditions: found[c] = 1 for the conditions that hold; the message of each */
static void conditions(const CatValidityWave *w, double heave, double pitch, double t,
                       int found[N_VC], char msg[N_VC][CAT_VALIDITY_MSGLEN]) {
    const CatHull *h = w->hull;
    double top = h->levels[h->n_lv - 1], deck, wetdeck, limit, d_max;
    deck_heights(h->db, &deck, &wetdeck);
    limit = top < deck ? top : deck;
    limit = limit < wetdeck ? limit : wetdeck;
    d_max = largest_draught(w, heave, pitch, limit);
    memset(found, 0, N_VC * sizeof found[0]);
    if (d_max >= wetdeck) found[VC_WETDECK] = 1;
    else if (d_max >= deck) found[VC_DECK] = 1;
    else if (d_max > top) found[VC_DATABASE] = 1;
    if (w->steepness) found[VC_STEEPNESS] = 1;
    if (fabs(pitch) > PITCH_LIMIT) found[VC_PITCH] = 1;
    if (found[VC_DECK] || found[VC_WETDECK]) {
        int wet = found[VC_WETDECK];
        char clamped[160] = "";
        if (d_max > top) {
            clamped[0] = ';';
            clamped[1] = ' ';
            above_top(top, w->linear, clamped + 2, sizeof clamped - 2);
        }
        snprintf(msg[wet ? VC_WETDECK : VC_DECK], CAT_VALIDITY_MSGLEN,
                 "the waterline reaches %s (%s = %.4g m) at t = %.6g s (largest draught %.4g m): "
                 "deck wetness is not modelled%s",
                 wet ? "the cross-deck underside" : "the deck edge",
                 wet ? "wetdeck_height" : "deck_height", wet ? wetdeck : deck, t, d_max, clamped);
    }
    if (found[VC_DATABASE]) {
        char above[160];
        above_top(top, w->linear, above, sizeof above);
        snprintf(msg[VC_DATABASE], CAT_VALIDITY_MSGLEN, "largest sectional draught %.4g m at "
                 "t = %.6g s; %s", d_max, t, above);
    }
    if (found[VC_STEEPNESS])
        snprintf(msg[VC_STEEPNESS], CAT_VALIDITY_MSGLEN, "at t = %.6g s %s", t, w->steepness);
    if (found[VC_PITCH])
        snprintf(msg[VC_PITCH], CAT_VALIDITY_MSGLEN, "|pitch| = %.4g deg at t = %.6g s exceeds "
                 "the small-angle limit %.4g deg", DEGREES(fabs(pitch)), t, DEGREES(PITCH_LIMIT));
}

void cat_steepness_message(double H, double lambda, int sea_state, char *msg, size_t n) {
    if (sea_state)        /* breaking_steepness_problem(Hs, lambda_p, SEA_STATE_STEEPNESS ...) */
        snprintf(msg, n, "the sea state is steeper than breaking: Hs/lambda_p = %.3g > 1/15 "
                 "(Hs = %.4g m, lambda_p = %.4g m); a sea state this steep breaks "
                 "(DNV-RP-C205 limit) and the model is not valid", H / lambda, H, lambda);
    else                  /* breaking_steepness_problem(2 zeta0, 2 pi / k) */
        snprintf(msg, n, "the wave is steeper than breaking: H/lambda = %.3g > 1/7 (H = %.4g m, "
                 "lambda = %.4g m); a wave this steep cannot exist and the model is not valid",
                 H / lambda, H, lambda);
}

/* ValidityMonitor.check_step */
int cat_validity_episodes(const CatValidityWave *w, int mode, int *active, double *last,
                          double heave, double pitch, double t,
                          char messages[N_VC][CAT_VALIDITY_MSGLEN], int *n_messages, char *err) {
    int found[N_VC], c, n_new = 0;
    char msg[N_VC][CAT_VALIDITY_MSGLEN];
    *n_messages = 0;
    if (mode == CAT_VALIDITY_IGNORE) return 0;
    conditions(w, heave, pitch, t, found, msg);
    for (c = 0; c < N_VC; c++) n_new += found[c] && !active[c];
    if (n_new && mode == CAT_VALIDITY_ERROR) {
        size_t used = (size_t)snprintf(err, CAT_ERRLEN, "outside the validity range of the "
                                       "model (validity = 'error'; step not taken): ");
        int first = 1;
        for (c = 0; c < N_VC; c++)
            if (found[c] && !active[c] && used < CAT_ERRLEN) {
                used += (size_t)snprintf(err + used, CAT_ERRLEN - used, "%s%s",
                                         first ? "" : "; ", msg[c]);
                first = 0;
            }
        return -1;
    }
    for (c = 0; c < N_VC; c++) {
        int is_new = found[c] && !active[c];
        if (active[c] && !(t - last[c] < w->encounter_period))
            active[c] = 0;                                  /* the episode has ended */
        if (found[c]) { active[c] = 1; last[c] = t; }
        if (is_new)
            snprintf(messages[(*n_messages)++], CAT_VALIDITY_MSGLEN,
                     "outside the validity range of the model: %s", msg[c]);
    }
    return 0;
}
