/* Test driver of the per-station force densities (issue 19: the sectional loads of issue 20 sum
 * them over a part of the hull): runs the frequency-radiation Simulator and the memory
 * SeaSimulator, then prints per line "<label> <output> <sum of the densities>" for the heave and
 * pitch Froude-Krylov force of the outputs and the trapezoidal sums of the per-station values
 * (cat_sim_station_values, cat_sea_station_densities) as the kernel's quadratures write them.
 *
 *   native_densities_driver <database.bin> <mode 0|1> <amplitude> <frequency> <speed> <n_steps>
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "sea.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int main(int argc, char **argv) {
    CatDatabase db;
    CatSimulator s;
    CatSimState p = {0};
    CatSea sea;
    CatSeaParams q;
    char err[CAT_ERRLEN];
    double out[N_OUTPUTS], *dens, a, b, fc = 0, fs = 0, f5c = 0, f5s = 0, mc = 0, ms = 0;
    double dt = 0.01;
    int k, n, i, nx;
    if (argc != 7) { fprintf(stderr, "usage: see the source\n"); return 2; }
    if (cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    nx = db.n_x;
    dens = malloc((size_t)nx * (CAT_NSV > 4 ? CAT_NSV : 4) * sizeof(double));
    p.mode = atoi(argv[2]);
    p.ks.wave_amplitude = atof(argv[3]);
    p.ks.wave_frequency = atof(argv[4]);
    p.ks.forward_speed = atof(argv[5]);
    n = atoi(argv[6]);
    p.ramp_periods = 2.0;
    p.max_step_fraction = 0.01;
    p.validity = CAT_VALIDITY_IGNORE;
    p.froude_krylov_form = CAT_FK_COMPLETE;
    if (cat_sim_init(&s, &db, &p, err)) { printf("ERROR %s\n", err); return 1; }
    for (k = 0; k < n; k++)
        if (cat_sim_step(&s, dt, err)) { printf("ERROR %s\n", err); return 1; }
    if (cat_sim_outputs(&s, out, err)) { printf("ERROR %s\n", err); return 1; }
    cat_sim_station_values(&s, dens, &a, &b);
    for (i = 0; i < nx; i++) {     /* the quadratures of cat_lookup (ws = w, w x, w c, w s, ...) */
        double w = s.hull.w[i], x = s.hull.x[i], c = s.tab.c[i], sn = s.tab.s[i];
        const double *v = dens + (size_t)i * CAT_NSV;
        fc += w * c * v[CAT_SV_FK]; fs += w * sn * v[CAT_SV_FK];
        f5c += w * x * c * v[CAT_SV_FK]; f5s += w * x * sn * v[CAT_SV_FK];
        mc += w * c * v[CAT_SV_FKM]; ms += w * sn * v[CAT_SV_FKM];
    }
    /* eqs. (15)-(17) with the horizontal FK moment (froude_krylov_form = complete) */
    printf("frequency_heave_fk %.17g %.17g\n", out[O_HEAVE_FORCE_FROUDE_KRYLOV],
           fc * a + -fs * b);
    printf("frequency_pitch_fk %.17g %.17g\n", out[O_PITCH_MOMENT_FROUDE_KRYLOV],
           (-f5c + s.tab.k * ms) * a + (f5s + s.tab.k * mc) * b);
    cat_sim_free(&s);
    memset(&q, 0, sizeof q);
    q.memory_speed_terms = "stf";
    q.memory_input_speed = 1.0;
    q.convect_memory = 1;
    q.sea_state = CAT_SEA_JONSWAP;
    q.mode = p.mode;
    q.froude_krylov_form = CAT_FK_COMPLETE;
    q.significant_wave_height = 2.0 * p.ks.wave_amplitude;
    q.peak_period = 2.0 * M_PI / p.ks.wave_frequency;
    q.peak_enhancement = 3.3;
    q.wave_seed = 3;
    q.wave_components = 60;
    q.wave_table = "";
    q.forward_speed = p.ks.forward_speed;
    q.ramp_periods = 2.0;
    q.max_step_fraction = 0.02;
    q.validity = CAT_VALIDITY_IGNORE;
    if (cat_sea_init(&sea, &db, &q, err)) { printf("ERROR %s\n", err); return 1; }
    for (k = 0; k < n; k++)
        if (cat_sea_step(&sea, dt, err)) { printf("ERROR %s\n", err); return 1; }
    cat_sea_outputs(&sea, out);
    cat_sea_station_densities(&sea, sea.st.ks.time, sea.st.ks.y[0], sea.st.ks.y[1], dens);
    fc = fs = 0.0;
    for (i = 0; i < nx; i++) {     /* irregular_excitation.exciting_forces' quadratures */
        double w = sea.hull.w[i], x = sea.hull.x[i];
        fc += w * dens[4 * i];
        fs += w * x * dens[4 * i];
    }
    {
        double sm = 0.0;
        for (i = 0; i < nx; i++) sm += sea.hull.w[i] * dens[4 * i + 3];
        printf("memory_heave_fk %.17g %.17g\n", out[O_HEAVE_FORCE_FROUDE_KRYLOV], fc);
        printf("memory_pitch_fk %.17g %.17g\n", out[O_PITCH_MOMENT_FROUDE_KRYLOV], -fs + sm);
    }
    cat_sea_free(&sea);
    free(dens);
    cat_database_free(&db);
    return 0;
}
