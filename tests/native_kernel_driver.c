/* Test driver of the native kernel (native/model.c) without the FMI layer: runs the
 * Simulator with the given parameters and prints the state after every step (%.17g).
 *
 *   native_kernel_driver <database.bin> <radiation_form 0|1> <mode 0|1> <amplitude>
 *                        <wave_frequency> <forward_speed> <n_steps> <dt>
 * (radiation_form 0 = stabilised, 1 = paper; mode 0 = linear, 1 = quasi_nonlinear)
 */
#include <stdio.h>
#include <stdlib.h>

#include "model.h"

int main(int argc, char **argv) {
    CatDatabase db;
    CatSimulator s;
    CatSimState p = {0};
    char err[CAT_ERRLEN];
    int k, n;
    double dt;
    if (argc != 9) { fprintf(stderr, "usage: see the source\n"); return 2; }
    if (cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    p.radiation_form = atoi(argv[2]);
    p.mode = atoi(argv[3]);
    p.ks.wave_amplitude = atof(argv[4]);
    p.ks.wave_frequency = atof(argv[5]);
    p.ks.forward_speed = atof(argv[6]);
    n = atoi(argv[7]);
    dt = atof(argv[8]);
    p.ramp_periods = 5.0;
    p.max_step_fraction = 0.01;
    if (cat_sim_init(&s, &db, &p, err)) { printf("ERROR %s\n", err); return 1; }
    for (k = 0; k < n; k++) {
        if (cat_sim_step(&s, dt, err)) { printf("ERROR %s\n", err); return 1; }
        printf("%.17g %.17g %.17g %.17g\n", s.st.ks.y[0], s.st.ks.y[1], s.st.ks.y[2], s.st.ks.y[3]);
    }
    cat_sim_free(&s);
    cat_database_free(&db);
    return 0;
}
