/* The sectional values of the database at one point of its frequency and wavenumber axes,
 * written once for both radiation strategies (issue 19): the frequency strategy gathers them at
 * the (w_e, k) of its one regular wave and refines them onto its PCHIP draught grid (model.c
 * cat_prepare), the memory strategy gathers them per component of the sea on the database
 * draught levels (sea_excitation.c cat_sea_excitation_tables).  Linear along each axis, the point
 * clamped to the axes (model.py HullModel.prepare, irregular_excitation.py axis_weights).
 */
#ifndef CATAMARAN_SECTION_VALUES_H
#define CATAMARAN_SECTION_VALUES_H

#include <stddef.h>
#include "model.h"

/* indices and weight of v on an increasing axis (v clamped to it; one node: weight 0) */
void cat_axis_weights(const double *axis, int n, double v, int *i0, int *i1, double *w);

/* one point of the axes: the omega of the radiation coefficients (w_e), the omega of the
 * diffraction force (w_e, or w0 for excitation_form "zero_speed") and the wavenumber */
typedef struct {
    int o0, o1, d0, d1, k0, k1;
    double wo, wd, wk;
} CatAxisPoint;

void cat_axis_point(const CatDatabase *db, double omega_e, double omega_d, double k,
                    CatAxisPoint *p);

/* linear along the omega axis (at w_e), along the wavenumber axis, and bilinear in (omega_d,
 * k) of one database row (inline: the memory strategy gathers once per component) */
static inline double cat_along_omega(const double *r, const CatAxisPoint *p) {
    return (1 - p->wo) * r[p->o0] + p->wo * r[p->o1];
}

static inline double cat_along_k(const double *r, const CatAxisPoint *p) {
    return (1 - p->wk) * r[p->k0] + p->wk * r[p->k1];
}

static inline double cat_bilinear(const double *r, int nk, const CatAxisPoint *p) {
    double wd = p->wd, wk = p->wk;
    return (1 - wd) * ((1 - wk) * r[p->d0 * nk + p->k0] + wk * r[p->d0 * nk + p->k1])
           + wd * ((1 - wk) * r[p->d1 * nk + p->k0] + wk * r[p->d1 * nk + p->k1]);
}

/* blend_interaction (fmu_src/hull_interaction.py): the twin-hull value (CAT_HI_FULL), the
 * isolated demi-hull's (CAT_HI_NONE) or weight twin + (1 - weight) isolated
 * (CAT_HI_SPEED_DEPENDENT) */
static inline double cat_blend(int form, double weight, double twin, double iso) {
    return form == CAT_HI_NONE ? iso : weight * twin + (1.0 - weight) * iso;
}

/* the diffraction force f_D (re, im) of station-draught q = i n_d + c at the point (omega_d,
 * k), blended by hull_interaction */
static inline void cat_section_diffraction(const CatDatabase *db, const CatAxisPoint *p,
                                           size_t q, int hull_interaction, double weight,
                                           double *fr, double *fi) {
    size_t nk = db->n_k, r = q * db->n_omega * nk;
    *fr = cat_bilinear(db->diffraction_re + r, (int)nk, p);
    *fi = cat_bilinear(db->diffraction_im + r, (int)nk, p);
    if (hull_interaction != CAT_HI_FULL) {       /* hook: demi-hull interaction */
        *fr = cat_blend(hull_interaction, weight, *fr,
                        cat_bilinear(db->diffraction_isolated_re + r, (int)nk, p));
        *fi = cat_blend(hull_interaction, weight, *fi,
                        cat_bilinear(db->diffraction_isolated_im + r, (int)nk, p));
    }
}

/* the sectional values of station-draught q = i n_d + c of the database at the point, in the
 * column order WR_* of model.h: a33, b33 (at w_e), f_FK (at k), f_D re, im (at omega_d, k),
 * m_FK (at k); a33, b33 and f_D blended by hull_interaction (cat_blend) */
void cat_section_values(const CatDatabase *db, const CatAxisPoint *p, size_t q,
                        int hull_interaction, double weight, double v[NWC]);

/* a33 alone, blended (the relative-motion force's d a33/dx needs the neighbours') */
double cat_section_added_mass(const CatDatabase *db, const CatAxisPoint *p, size_t q,
                              int hull_interaction, double weight);

/* excitation_form "relative_motion" (fmu_src/excitation.py relative_motion_diffraction): f_D of
 * v (station i, database draught c: q = i n_d + c) replaced by the relative-motion force of the
 * wave frequency w0 at speed U from v's a33, b33, f_FK and a3 = the a33 of stations i-1, i, i+1
 * (d a33/dx as numpy.gradient); beam_max: the widest waterline beam of the database */
void cat_section_relative_motion(const CatDatabase *db, const double *x, int i, size_t q,
                                 const double a3[3], double beam_max, double w0, double U,
                                 double v[NWC]);

/* the widest waterline beam of the database (1e-300 if none is positive) */
double cat_beam_max(const CatDatabase *db);

/* np.interp(d, grid, row) with d clipped to the grid (HullModel._interp_rows) */
double cat_interp_clipped(const double *grid, const double *row, int n, double d);

#endif
