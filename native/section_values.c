/* The sectional values of the database at one point of its axes (section_values.h). */
#include "section_values.h"

void cat_axis_weights(const double *axis, int n, double v, int *i0, int *i1, double *w) {
    int lo = 0, hi = n, i;
    if (n == 1) { *i0 = *i1 = 0; *w = 0.0; return; }
    v = v < axis[0] ? axis[0] : (v > axis[n - 1] ? axis[n - 1] : v);
    while (lo < hi) {                          /* searchsorted(axis, v, 'right') */
        int mid = (lo + hi) / 2;
        if (v < axis[mid]) hi = mid; else lo = mid + 1;
    }
    i = lo - 1;
    i = i < 0 ? 0 : (i > n - 2 ? n - 2 : i);
    *i0 = i; *i1 = i + 1;
    *w = (v - axis[i]) / (axis[i + 1] - axis[i]);
}

void cat_axis_point(const CatDatabase *db, double omega_e, double omega_d, double k,
                    CatAxisPoint *p) {
    cat_axis_weights(db->omega, db->n_omega, omega_e, &p->o0, &p->o1, &p->wo);
    cat_axis_weights(db->omega, db->n_omega, omega_d, &p->d0, &p->d1, &p->wd);
    cat_axis_weights(db->wavenumber, db->n_k, k, &p->k0, &p->k1, &p->wk);
}

double cat_section_added_mass(const CatDatabase *db, const CatAxisPoint *p, size_t q,
                              int hull_interaction, double weight) {
    size_t no = db->n_omega;
    double a = cat_along_omega(db->added_mass + q * no, p);
    if (hull_interaction == CAT_HI_FULL) return a;
    return cat_blend(hull_interaction, weight, a,
                     cat_along_omega(db->added_mass_isolated + q * no, p));
}

void cat_section_values(const CatDatabase *db, const CatAxisPoint *p, size_t q,
                        int hull_interaction, double weight, double v[NWC]) {
    size_t no = db->n_omega, nk = db->n_k;
    v[WR_A] = cat_section_added_mass(db, p, q, hull_interaction, weight);
    v[WR_B] = cat_along_omega(db->radiation_damping + q * no, p);
    if (hull_interaction != CAT_HI_FULL)
        v[WR_B] = cat_blend(hull_interaction, weight, v[WR_B],
                            cat_along_omega(db->radiation_damping_isolated + q * no, p));
    v[WR_FK] = cat_along_k(db->froude_krylov + q * nk, p);
    v[WR_FKM] = cat_along_k(db->froude_krylov_moment + q * nk, p);
    cat_section_diffraction(db, p, q, hull_interaction, weight, &v[WR_FDRE], &v[WR_FDIM]);
}

void cat_section_relative_motion(const CatDatabase *db, const double *x, int i, size_t q,
                                 const double a3[3], double beam_max, double w0, double U,
                                 double v[NWC]) {
    cat_relative_motion_force(db, q, beam_max, w0, U, v[WR_A], v[WR_B],
                              cat_gradient_x(x, db->n_x, i, a3), v[WR_FK], &v[WR_FDRE],
                              &v[WR_FDIM]);
}

double cat_beam_max(const CatDatabase *db) {
    double b = 0.0;
    int i;
    for (i = 0; i < db->n_x * db->n_d; i++)
        if (db->waterline_beam[i] > b) b = db->waterline_beam[i];
    return b > 0 ? b : 1e-300;
}

double cat_interp_clipped(const double *grid, const double *row, int n, double d) {
    int j;
    if (!(d > grid[0])) return row[0];
    if (d >= grid[n - 1]) return row[n - 1];
    for (j = 0; j < n - 2 && grid[j + 1] < d; j++) {}
    return row[j] + (d - grid[j]) / (grid[j + 1] - grid[j]) * (row[j + 1] - row[j]);
}
