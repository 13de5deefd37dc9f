/* Test driver of the memory model's per-station force densities (native/radiation_memory.c
 * cat_sea_station_forces, the twin of fmu_src/sea_simulator.py SeaSimulator.station_forces) and
 * of the sectional loads built on them (native/loads.c): runs the SeaSimulator (or, with model
 * "frequency", the frequency-radiation Simulator: radiation_frequency.c cat_sim_station_forces),
 * then prints
 *   acc <xi3''> <xi5''>
 *   <q|m|P> <part> <n_x values>          (loads.h CAT_PART_* order, fmu_src station_forces PARTS)
 *   r <n_x values> / mu <n_x values>     (cat_sea_memory_station_forces)
 *   out <heave_force_<part>, pitch_moment_<part> of the outputs, per part>
 *   loads <Q, M at the cuts stern - 0.1, stern, 0, bow, bow + 0.1>: the whole-body loads of
 *         every part, the rest buoyancy n rho g S(d_rest), the weight and inertia of the
 *         database's weight curve and the external force at the CG (the closure check)
 *   scale <m g> <m g L>
 *
 *   native_station_forces_driver <database.bin> <mode 0|1> <sea_state 0|1> <amplitude|Hs>
 *       <frequency|Tp> <speed> <n_steps> <dt> <viscous 0|1> <memory_speed_terms> <F3> <F5>
 *   native_station_forces_driver <database.bin> <mode 0|1> frequency <radiation_form 0|1>
 *       <amplitude> <frequency> <speed> <n_steps> <dt> <viscous 0|1> <radiation_speed_terms
 *       0|1> <excitation_form 0..4> <F3> <F5>
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "loads.h"
#include "sea.h"

static const char *PART[CAT_N_PARTS] = {"hydrostatic", "froude_krylov", "diffraction",
                                        "radiation", "viscous"};

static void row(const char *a, const char *b, const double *v, int n) {
    int i;
    printf("%s%s%s", a, b ? " " : "", b ? b : "");
    for (i = 0; i < n; i++) printf(" %.17g", v[i]);
    printf("\n");
}

/* the rows of the station forces f at the outputs out, and the loads at the five cuts */
static int report(const CatDatabase *db, const CatHull *hull, const CatTables *tab,
                  const CatStationForces *f, const double *out, double ext3, double ext5) {
    const int o3[CAT_N_PARTS] = {O_HEAVE_FORCE_HYDROSTATIC, O_HEAVE_FORCE_FROUDE_KRYLOV,
                                 O_HEAVE_FORCE_DIFFRACTION, O_HEAVE_FORCE_RADIATION,
                                 O_HEAVE_FORCE_VISCOUS};
    const int o5[CAT_N_PARTS] = {O_PITCH_MOMENT_HYDROSTATIC, O_PITCH_MOMENT_FROUDE_KRYLOV,
                                 O_PITCH_MOMENT_DIFFRACTION, O_PITCH_MOMENT_RADIATION,
                                 O_PITCH_MOMENT_VISCOUS};
    int nx = hull->n_x, k, i;
    double v[2 * CAT_N_PARTS], cuts[5], Q[5], Mo[5], yl[NY], *F, *G, *M, *sv;
    char err[CAT_ERRLEN];
    CatLoads L;
    printf("acc %.17g %.17g\n", f->a3, f->a5);
    for (k = 0; k < CAT_N_PARTS; k++) {
        row("q", PART[k], f->q + (size_t)k * nx, nx);
        row("m", PART[k], f->m + (size_t)k * nx, nx);
        row("P", PART[k], f->P + (size_t)k * nx, nx);
        row("G", PART[k], f->G + (size_t)k * nx, nx);
    }
    for (k = 0; k < CAT_N_PARTS; k++) { v[2 * k] = out[o3[k]]; v[2 * k + 1] = out[o5[k]]; }
    row("out", NULL, v, 2 * CAT_N_PARTS);
    for (k = 0; k < CAT_N_PARTS; k++)
        cat_station_forces_resultant(f, k, hull->x, hull->w, v + 2 * k, v + 2 * k + 1);
    row("resultant", NULL, v, 2 * CAT_N_PARTS);
    if (!db->has_mass_per_length) { printf("ERROR no mass_per_length\n"); return 1; }
    cuts[0] = hull->x[0] - 0.1; cuts[1] = hull->x[0]; cuts[2] = 0.0;
    cuts[3] = hull->x[nx - 1]; cuts[4] = hull->x[nx - 1] + 0.1;
    if (cat_loads_init(&L, hull->x, nx, cuts, 5, db->mass_per_length, 0.0, err)) {
        printf("ERROR %s\n", err);
        return 1;
    }
    F = malloc((size_t)nx * (3 + CAT_NSV) * sizeof(double));
    G = F + nx; M = G + nx; sv = M + nx;
    cat_station_forces_load_densities(f, F, G, M);
    cat_lookup_stations(hull, tab, 0.0, 0.0, 0.0, 0.0, yl, sv);
    for (i = 0; i < nx; i++)          /* with the rest buoyancy n rho g S(d_rest) */
        F[i] += db->rho * db->g * db->n_hulls * sv[(size_t)i * CAT_NSV + CAT_SV_S];
    cat_loads_evaluate(&L, F, G, M, f->a3, f->a5, db->g, ext3, ext5, Q, Mo);
    for (k = 0; k < 5; k++) { v[k] = Q[k]; v[5 + k] = Mo[k]; }
    row("loads", NULL, v, 10);
    printf("scale %.17g %.17g\n", db->mass * db->g, db->mass * db->g * db->length);
    free(F);
    cat_loads_free(&L);
    return 0;
}

static int frequency_model(char **argv) {
    CatDatabase db;
    CatSimulator s;
    CatSimState p;
    CatStationForces f;
    char err[CAT_ERRLEN];
    double out[N_OUTPUTS], dt;
    int k, n, r;
    if (cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    memset(&p, 0, sizeof p);
    p.mode = atoi(argv[2]);
    p.radiation_form = atoi(argv[4]) ? CAT_PAPER : CAT_STABILISED;
    p.ks.wave_amplitude = atof(argv[5]);
    p.ks.wave_frequency = atof(argv[6]);
    p.ks.forward_speed = atof(argv[7]);
    n = atoi(argv[8]);
    dt = atof(argv[9]);
    p.viscous_damping = atoi(argv[10]);
    p.viscous_damping_factor = 1.0;
    p.radiation_speed_terms = atoi(argv[11]) ? CAT_RS_GERRITSMA_BEUKELMAN : CAT_RS_STF;
    p.excitation_form = atoi(argv[12]);
    p.froude_krylov_form = CAT_FK_COMPLETE;
    p.hull_interaction = CAT_HI_FULL;
    p.ramp_periods = 1.0;
    p.max_step_fraction = 0.01;
    p.validity = CAT_VALIDITY_IGNORE;
    if (cat_sim_init(&s, &db, &p, err)) { printf("ERROR %s\n", err); return 1; }
    s.st.ks.ext3 = atof(argv[13]);
    s.st.ks.ext5 = atof(argv[14]);
    for (k = 0; k < n; k++)
        if (cat_sim_step(&s, dt, err)) { printf("ERROR %s\n", err); return 1; }
    if (cat_station_forces_alloc(&f, s.hull.n_x)) return 1;
    if (cat_sim_station_forces(&s, NULL, &f, err)) { printf("ERROR %s\n", err); return 1; }
    if (cat_sim_outputs(&s, out, err)) { printf("ERROR %s\n", err); return 1; }
    {   /* the FMU's order: the outputs, then the densities reusing their lookup */
        CatStationForces g;
        size_t j, nv = 4 * (size_t)CAT_N_PARTS * s.hull.n_x;
        double worst = 0.0;
        if (cat_station_forces_alloc(&g, s.hull.n_x)) return 1;
        if (cat_sim_station_forces(&s, out + O_HEAVE_ACCELERATION, &g, err)) {
            printf("ERROR %s\n", err);
            return 1;
        }
        for (j = 0; j < nv; j++) worst = fmax(worst, fabs(g.q[j] - f.q[j]));
        worst = fmax(worst, fmax(fabs(g.a3 - f.a3), fabs(g.a5 - f.a5)));
        printf("reuse %.17g\n", worst);
        cat_station_forces_free(&g);
    }
    r = report(&db, &s.hull, &s.tab, &f, out, s.st.ks.ext3, s.st.ks.ext5);
    cat_station_forces_free(&f);
    cat_sim_free(&s);
    cat_database_free(&db);
    return r;
}

int main(int argc, char **argv) {
    CatDatabase db;
    CatSea s;
    CatSeaParams p;
    CatStationForces f;
    char err[CAT_ERRLEN];
    double out[N_OUTPUTS], dt;
    int k, n, nx;
    if (argc == 15 && strcmp(argv[3], "frequency") == 0) return frequency_model(argv);
    if (argc != 13) { fprintf(stderr, "usage: see the source\n"); return 2; }
    if (cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    memset(&p, 0, sizeof p);
    p.memory_speed_terms = argv[10];
    p.memory_input_speed = strcmp(argv[10], "stf") == 0 ? 1.0 : 0.0;
    p.convect_memory = strcmp(argv[10], "infinite_frequency") != 0;
    p.mode = atoi(argv[2]);
    p.sea_state = atoi(argv[3]) ? CAT_SEA_JONSWAP : CAT_SEA_REGULAR;
    p.froude_krylov_form = CAT_FK_COMPLETE;
    if (p.sea_state == CAT_SEA_REGULAR) {
        p.wave_amplitude = atof(argv[4]);
        p.wave_frequency = atof(argv[5]);
    } else {
        p.wave_amplitude = 0.03;                       /* SeaSimulator's defaults */
        p.wave_frequency = 5.0;
        p.significant_wave_height = atof(argv[4]);
        p.peak_period = atof(argv[5]);
        p.peak_enhancement = 3.3;
        p.wave_seed = 1;
        p.wave_components = 40;
    }
    p.wave_table = "";
    p.forward_speed = atof(argv[6]);
    n = atoi(argv[7]);
    dt = atof(argv[8]);
    p.viscous_damping = atoi(argv[9]);
    p.viscous_damping_factor = 1.0;
    p.ramp_periods = 1.0;
    p.max_step_fraction = 0.02;
    p.validity = CAT_VALIDITY_IGNORE;
    if (cat_sea_init(&s, &db, &p, err)) { printf("ERROR %s\n", err); return 1; }
    s.st.ks.ext3 = atof(argv[11]);
    s.st.ks.ext5 = atof(argv[12]);
    for (k = 0; k < n; k++)
        if (cat_sea_step(&s, dt, err)) { printf("ERROR %s\n", err); return 1; }
    nx = s.hull.n_x;
    if (cat_station_forces_alloc(&f, nx)) return 1;
    if (cat_sea_station_forces(&s, NULL, &f, err)) { printf("ERROR %s\n", err); return 1; }
    cat_sea_outputs(&s, out);
    {   /* the FMU's order: the outputs, then the densities with their accelerations */
        CatStationForces g;
        size_t j, nv = 4 * (size_t)CAT_N_PARTS * nx;
        double worst = 0.0;
        if (cat_station_forces_alloc(&g, nx)) return 1;
        if (cat_sea_station_forces(&s, out + O_HEAVE_ACCELERATION, &g, err)) {
            printf("ERROR %s\n", err);
            return 1;
        }
        for (j = 0; j < nv; j++) worst = fmax(worst, fabs(g.q[j] - f.q[j]));
        worst = fmax(worst, fmax(fabs(g.a3 - f.a3), fabs(g.a5 - f.a5)));
        printf("reuse %.17g\n", worst);
        cat_station_forces_free(&g);
    }
    {
        double *r = malloc(2 * (size_t)nx * sizeof(double));
        cat_sea_memory_station_forces(&s, r, r + nx);
        row("r", NULL, r, nx);
        row("mu", NULL, r + nx, nx);
        free(r);
    }
    if (report(&db, &s.hull, &s.stat, &f, out, s.st.ks.ext3, s.st.ks.ext5)) return 1;
    cat_station_forces_free(&f);
    cat_sea_free(&s);
    cat_database_free(&db);
    return 0;
}
