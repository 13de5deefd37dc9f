/* Test driver of cat_sea_memory_station_forces (native/radiation_memory.c, the memory states
 * per pole and input signal of issue 21; the per-station memory force r and momentum mu that
 * the sectional loads of issue 20 need): runs the SeaSimulator, then prints the outputs (one
 * line "outputs" + model.py OUTPUT_NAMES order) and per station i one line
 * "station x w q_rad m_rad P_rad" of the radiation densities built from r and mu as
 * fmu_src/sea_simulator.py SeaSimulator.station_forces builds them:
 *   q = -a_inf (xi3'' - x xi5'' + U xi5') - r,  m = U P_c,  P = U e P_c,
 *   P_c = a_inf V + mu (memory_speed_terms 'stf', 'convected') or a_inf V ('infinite_frequency'),
 *   V = xi3' - x xi5' + U xi5, e = -1 at the stern, +1 at the bow, else 0
 * (a_inf at the station's level, read from the kernel's read-out table as the kernel reads it).
 *
 *   native_memory_forces_driver <database.bin> <sea_state 0..2> <mode 0|1> <wave_amplitude>
 *       <wave_frequency> <Hs> <Tp> <seed> <components> <forward_speed> <n_steps> <dt>
 *       <memory_speed_terms stf|convected|infinite_frequency> <hull_interaction 0 full|1 none>
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sea.h"

int main(int argc, char **argv) {
    CatDatabase db;
    CatSea s;
    CatSeaParams p;
    char err[CAT_ERRLEN];
    double out[N_OUTPUTS], dt, *r, *mu, U;
    int k, j, n, i, nx;
    if (argc != 15) { fprintf(stderr, "usage: see the source\n"); return 2; }
    if (cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    memset(&p, 0, sizeof p);
    p.memory_speed_terms = argv[13];
    p.memory_input_speed = strcmp(argv[13], "stf") == 0 ? 1.0 : 0.0;
    p.convect_memory = strcmp(argv[13], "infinite_frequency") != 0;
    p.hull_interaction = atoi(argv[14]) ? CAT_HI_NONE : CAT_HI_FULL;
    p.sea_state = atoi(argv[2]);
    p.mode = atoi(argv[3]);
    p.froude_krylov_form = CAT_FK_COMPLETE;
    p.excitation_form = CAT_EXC_PAPER;
    p.validity = CAT_VALIDITY_WARN;
    p.viscous_damping_factor = 1.0;
    p.wave_amplitude = atof(argv[4]);
    p.wave_frequency = atof(argv[5]);
    p.significant_wave_height = atof(argv[6]);
    p.peak_period = atof(argv[7]);
    p.peak_enhancement = 3.3;
    p.wave_seed = atoll(argv[8]);
    p.wave_components = atoi(argv[9]);
    p.wave_table = "";
    p.forward_speed = U = atof(argv[10]);
    n = atoi(argv[11]);
    dt = atof(argv[12]);
    p.ramp_periods = 1.0;
    p.max_step_fraction = 0.02;
    if (cat_sea_init(&s, &db, &p, err)) { printf("ERROR %s\n", err); return 1; }
    for (k = 0; k < n; k++)
        if (cat_sea_step(&s, dt, err)) { printf("ERROR %s\n", err); return 1; }
    cat_sea_outputs(&s, out);
    printf("outputs");
    for (j = 0; j < N_OUTPUTS; j++) printf(" %.17g", out[j]);
    printf("\n");
    nx = s.hull.n_x;
    r = malloc(2 * (size_t)nx * sizeof(double));
    mu = r + nx;
    cat_sea_memory_station_forces(&s, r, mu);
    for (i = 0; i < nx; i++) {
        const double *y = s.st.ks.y, x = s.hull.x[i];
        int nr2 = 2 * s.nr;
        double ainf, V = (y[2] - x * y[3]) + U * y[1], Pc, e = i == 0 ? -1.0 : i == nx - 1;
        if (p.mode == CAT_LINEAR) ainf = s.rad_rest[(size_t)i * nr2];
        else {
            const double *q = s.rad + ((size_t)i * s.nlev + s.lev_j[i]) * 2 * nr2;
            ainf = q[0] + s.lev_t[i] * q[nr2];
        }
        Pc = p.convect_memory ? ainf * V + mu[i] : ainf * V;
        printf("station %.17g %.17g %.17g %.17g %.17g\n", x, s.hull.w[i],
               -ainf * (out[O_HEAVE_ACCELERATION] - x * out[O_PITCH_ACCELERATION] + U * y[3])
               - r[i], U * Pc, U * e * Pc);
    }
    free(r);
    cat_sea_free(&s);
    cat_database_free(&db);
    return 0;
}
