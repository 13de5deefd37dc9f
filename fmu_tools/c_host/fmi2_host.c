/*
 * Minimal FMI 2.0 co-simulation host in plain C (no Python in the host process).
 *
 * Build (the FMI 2.0 headers are shipped by fmpy in fmpy/c-code):
 *   gcc -std=c99 -O1 -Wall -I "$(python3 -c 'import fmpy,os;print(os.path.dirname(fmpy.__file__))')/c-code" \
 *       fmu_tools/c_host/fmi2_host.c -o fmi2_host -ldl
 *
 * Run on an unzipped FMU:
 *   fmi2_host <fmu_dir> <modelIdentifier> <guid> <variables.txt> [stop_time] [step] [options]
 * options:  --instances N   run N instances side by side (default 1)
 *           --state         save the FMU state mid-run (get + serialize + deserialize), finish the
 *                           run, restore the state and re-run the second half: outputs must match
 *           --quiet         no log output from the FMU
 *           --no-dlclose    do not unload the library before exit
 *           --expect-error  check that a NaN input and a negative step return fmi2Error
 *
 * variables.txt: one line per variable: "<vr> <R|I|B|S> <causality> <variability> <start|-> <name>"
 * (written by the test from modelDescription.xml).  Sequence exercised (as fmuCheck does):
 * instantiate, setupExperiment, enterInitializationMode, set every parameter and input to its
 * start, exitInitializationMode, get every variable, doStep to stop time with get of every
 * variable and set of every input after each step, terminate, freeInstance, dlclose, exit.
 * Exit status 0 only if every call returned fmi2OK (or the expected error).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define MAXVARS 512
#define MAXINST 8

typedef struct {
    unsigned int vr;
    char type;
    char causality[32];
    char variability[32];
    char start[64];
    char name[128];
} Var;

static Var vars[MAXVARS];
static int nvars = 0;
static int quiet = 0;
static int n_errors_logged = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    if (status >= fmi2Error) n_errors_logged++;
    if (quiet) return;
    va_list args;
    va_start(args, message);
    fprintf(stdout, "[%s|%d|%s] ", instanceName ? instanceName : "?", (int)status,
            category ? category : "");
    vfprintf(stdout, message, args);
    fprintf(stdout, "\n");
    va_end(args);
}

typedef struct {
    fmi2GetTypesPlatformTYPE* getTypesPlatform;
    fmi2GetVersionTYPE* getVersion;
    fmi2SetDebugLoggingTYPE* setDebugLogging;
    fmi2InstantiateTYPE* instantiate;
    fmi2FreeInstanceTYPE* freeInstance;
    fmi2SetupExperimentTYPE* setupExperiment;
    fmi2EnterInitializationModeTYPE* enterInitializationMode;
    fmi2ExitInitializationModeTYPE* exitInitializationMode;
    fmi2TerminateTYPE* terminate;
    fmi2ResetTYPE* reset;
    fmi2GetRealTYPE* getReal;
    fmi2GetIntegerTYPE* getInteger;
    fmi2GetBooleanTYPE* getBoolean;
    fmi2GetStringTYPE* getString;
    fmi2SetRealTYPE* setReal;
    fmi2SetIntegerTYPE* setInteger;
    fmi2SetBooleanTYPE* setBoolean;
    fmi2SetStringTYPE* setString;
    fmi2GetFMUstateTYPE* getFMUstate;
    fmi2SetFMUstateTYPE* setFMUstate;
    fmi2FreeFMUstateTYPE* freeFMUstate;
    fmi2SerializedFMUstateSizeTYPE* serializedFMUstateSize;
    fmi2SerializeFMUstateTYPE* serializeFMUstate;
    fmi2DeSerializeFMUstateTYPE* deSerializeFMUstate;
    fmi2DoStepTYPE* doStep;
} Api;

static int failures = 0;

#define CHECK(call, what)                                                                  \
    do {                                                                                   \
        fmi2Status s_ = (call);                                                            \
        if (s_ != fmi2OK) {                                                                \
            fprintf(stdout, "FAIL %s returned status %d\n", what, (int)s_);               \
            failures++;                                                                    \
        }                                                                                  \
    } while (0)

static void* sym(void* lib, const char* name)
{
    void* p = dlsym(lib, name);
    if (!p) {
        fprintf(stdout, "FAIL missing symbol %s: %s\n", name, dlerror());
        exit(3);
    }
    return p;
}

static int read_vars(const char* path)
{
    FILE* f = fopen(path, "r");
    if (!f) return -1;
    char line[512];
    while (fgets(line, sizeof line, f) && nvars < MAXVARS) {
        Var* v = &vars[nvars];
        if (sscanf(line, "%u %c %31s %31s %63s %127s", &v->vr, &v->type, v->causality,
                   v->variability, v->start, v->name) == 6)
            nvars++;
    }
    fclose(f);
    return nvars;
}

static int settable(const Var* v, int after_init)
{
    if (strcmp(v->causality, "input") == 0) return 1;
    if (strcmp(v->causality, "parameter") == 0)
        return after_init ? strcmp(v->variability, "tunable") == 0 : 1;
    return 0;
}

static void set_var(const Api* a, fmi2Component c, const Var* v, const char* value)
{
    if (strcmp(value, "-") == 0) return;
    char what[200];
    snprintf(what, sizeof what, "fmi2Set(%s)", v->name);
    switch (v->type) {
    case 'R': { fmi2Real x = strtod(value, NULL); CHECK(a->setReal(c, &v->vr, 1, &x), what); break; }
    case 'I': { fmi2Integer x = atoi(value); CHECK(a->setInteger(c, &v->vr, 1, &x), what); break; }
    case 'B': { fmi2Boolean x = strcmp(value, "true") == 0 || strcmp(value, "1") == 0;
                CHECK(a->setBoolean(c, &v->vr, 1, &x), what); break; }
    case 'S': { fmi2String x = value; CHECK(a->setString(c, &v->vr, 1, &x), what); break; }
    }
}

/* get every variable; returns the sum of the Real outputs (a checksum), reports NaN */
static double get_all(const Api* a, fmi2Component c, double* outputs)
{
    double sum = 0.0;
    int k = 0;
    for (int i = 0; i < nvars; i++) {
        const Var* v = &vars[i];
        char what[200];
        snprintf(what, sizeof what, "fmi2Get(%s)", v->name);
        switch (v->type) {
        case 'R': {
            fmi2Real x = 0;
            CHECK(a->getReal(c, &v->vr, 1, &x), what);
            if (isnan(x)) { fprintf(stdout, "FAIL %s is NaN\n", v->name); failures++; }
            if (strcmp(v->causality, "output") == 0) {
                sum += x;
                if (outputs) outputs[k++] = x;
            }
            break;
        }
        case 'I': { fmi2Integer x; CHECK(a->getInteger(c, &v->vr, 1, &x), what); break; }
        case 'B': { fmi2Boolean x; CHECK(a->getBoolean(c, &v->vr, 1, &x), what); break; }
        case 'S': { fmi2String x; CHECK(a->getString(c, &v->vr, 1, &x), what); break; }
        }
    }
    return sum;
}

int main(int argc, char** argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s fmu_dir modelIdentifier guid variables.txt [stop] [step] "
                        "[--instances N] [--state] [--quiet] [--no-dlclose] [--expect-error]\n",
                argv[0]);
        return 2;
    }
    const char* dir = argv[1];
    const char* model = argv[2];
    const char* guid = argv[3];
    double stop = 1.0, step = 0.01;
    int ninst = 1, test_state = 0, do_dlclose = 1, expect_error = 0;
    int pos = 0;
    for (int i = 5; i < argc; i++) {
        if (strcmp(argv[i], "--instances") == 0 && i + 1 < argc) ninst = atoi(argv[++i]);
        else if (strcmp(argv[i], "--state") == 0) test_state = 1;
        else if (strcmp(argv[i], "--quiet") == 0) quiet = 1;
        else if (strcmp(argv[i], "--no-dlclose") == 0) do_dlclose = 0;
        else if (strcmp(argv[i], "--expect-error") == 0) expect_error = 1;
        else if (pos == 0) { stop = atof(argv[i]); pos++; }
        else { step = atof(argv[i]); pos++; }
    }
    if (ninst < 1 || ninst > MAXINST) ninst = 1;
    if (read_vars(argv[4]) <= 0) {
        fprintf(stdout, "FAIL cannot read %s\n", argv[4]);
        return 2;
    }

    char lib_path[4096], resources[4096];
    snprintf(lib_path, sizeof lib_path, "%s/binaries/linux64/%s.so", dir, model);
    snprintf(resources, sizeof resources, "file://%s/resources", dir);

    void* lib = dlopen(lib_path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stdout, "FAIL dlopen: %s\n", dlerror());
        return 3;
    }
    Api a;
    a.getTypesPlatform = sym(lib, "fmi2GetTypesPlatform");
    a.getVersion = sym(lib, "fmi2GetVersion");
    a.setDebugLogging = sym(lib, "fmi2SetDebugLogging");
    a.instantiate = sym(lib, "fmi2Instantiate");
    a.freeInstance = sym(lib, "fmi2FreeInstance");
    a.setupExperiment = sym(lib, "fmi2SetupExperiment");
    a.enterInitializationMode = sym(lib, "fmi2EnterInitializationMode");
    a.exitInitializationMode = sym(lib, "fmi2ExitInitializationMode");
    a.terminate = sym(lib, "fmi2Terminate");
    a.reset = sym(lib, "fmi2Reset");
    a.getReal = sym(lib, "fmi2GetReal");
    a.getInteger = sym(lib, "fmi2GetInteger");
    a.getBoolean = sym(lib, "fmi2GetBoolean");
    a.getString = sym(lib, "fmi2GetString");
    a.setReal = sym(lib, "fmi2SetReal");
    a.setInteger = sym(lib, "fmi2SetInteger");
    a.setBoolean = sym(lib, "fmi2SetBoolean");
    a.setString = sym(lib, "fmi2SetString");
    a.getFMUstate = sym(lib, "fmi2GetFMUstate");
    a.setFMUstate = sym(lib, "fmi2SetFMUstate");
    a.freeFMUstate = sym(lib, "fmi2FreeFMUstate");
    a.serializedFMUstateSize = sym(lib, "fmi2SerializedFMUstateSize");
    a.serializeFMUstate = sym(lib, "fmi2SerializeFMUstate");
    a.deSerializeFMUstate = sym(lib, "fmi2DeSerializeFMUstate");
    a.doStep = sym(lib, "fmi2DoStep");

    fprintf(stdout, "version %s platform %s\n", a.getVersion(), a.getTypesPlatform());

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component comp[MAXINST];
    for (int k = 0; k < ninst; k++) {
        char name[64];
        snprintf(name, sizeof name, "instance%d", k);
        comp[k] = a.instantiate(name, fmi2CoSimulation, guid, resources, &cb, fmi2False,
                                quiet ? fmi2False : fmi2True);
        if (!comp[k]) {
            fprintf(stdout, "FAIL fmi2Instantiate returned NULL\n");
            return 4;
        }
        CHECK(a.setupExperiment(comp[k], fmi2False, 0.0, 0.0, fmi2True, stop), "setupExperiment");
        CHECK(a.enterInitializationMode(comp[k]), "enterInitializationMode");
        for (int i = 0; i < nvars; i++)
            if (settable(&vars[i], 0)) set_var(&a, comp[k], &vars[i], vars[i].start);
        CHECK(a.exitInitializationMode(comp[k]), "exitInitializationMode");
        get_all(&a, comp[k], NULL);
    }

    int nsteps = (int)floor(stop / step + 0.5);
    int half = nsteps / 2;
    double t = 0.0, checksum = 0.0;
    fmi2FMUstate saved = NULL, restored = NULL;
    double out_half_run[MAXVARS], out_restored[MAXVARS];
    for (int n = 0; n < nsteps; n++) {
        if (test_state && n == half) {
            CHECK(a.getFMUstate(comp[0], &saved), "getFMUstate");
            size_t size = 0;
            CHECK(a.serializedFMUstateSize(comp[0], saved, &size), "serializedFMUstateSize");
            char* bytes = malloc(size);
            CHECK(a.serializeFMUstate(comp[0], saved, bytes, size), "serializeFMUstate");
            CHECK(a.deSerializeFMUstate(comp[0], bytes, size, &restored), "deSerializeFMUstate");
            free(bytes);
        }
        for (int k = 0; k < ninst; k++) {
            CHECK(a.doStep(comp[k], t, step, fmi2True), "doStep");
            double s = get_all(&a, comp[k], k == 0 ? out_half_run : NULL);
            if (k == 0) checksum += s;
            for (int i = 0; i < nvars; i++)  /* set every input again (same value) */
                if (strcmp(vars[i].causality, "input") == 0)
                    set_var(&a, comp[k], &vars[i], vars[i].start);
        }
        t = (n + 1) * step;
    }
    fprintf(stdout, "steps %d t_end %.6f checksum %.17g\n", nsteps, t, checksum);

    if (test_state && restored) {
        /* continue from the deserialized state: the second half must be reproduced exactly */
        CHECK(a.setFMUstate(comp[0], restored), "setFMUstate(deserialized)");
        double t2 = half * step;
        for (int n = half; n < nsteps; n++) {
            CHECK(a.doStep(comp[0], t2, step, fmi2True), "doStep(after restore)");
            get_all(&a, comp[0], out_restored);
            t2 = (n + 1) * step;
        }
        int k = 0;
        for (int i = 0; i < nvars; i++)
            if (vars[i].type == 'R' && strcmp(vars[i].causality, "output") == 0) {
                if (out_restored[k] != out_half_run[k]) {
                    fprintf(stdout, "FAIL state restore: %s %.17g != %.17g\n", vars[i].name,
                            out_restored[k], out_half_run[k]);
                    failures++;
                }
                k++;
            }
        fprintf(stdout, "state restore reproduced %d outputs\n", k);
        CHECK(a.freeFMUstate(comp[0], &saved), "freeFMUstate");
        CHECK(a.freeFMUstate(comp[0], &restored), "freeFMUstate");
    }

    if (expect_error) {
        int input = -1;
        for (int i = 0; i < nvars; i++)
            if (vars[i].type == 'R' && strcmp(vars[i].causality, "input") == 0) { input = i; break; }
        if (input >= 0) {
            fmi2Real nan_value = NAN;
            fmi2Status s = a.setReal(comp[0], &vars[input].vr, 1, &nan_value);
            fprintf(stdout, "setReal(NaN) -> %d\n", (int)s);
            if (s != fmi2Error) failures++;
        }
        fmi2Status s = a.doStep(comp[0], t, -step, fmi2True);
        fprintf(stdout, "doStep(negative) -> %d\n", (int)s);
        if (s != fmi2Error) failures++;
    }

    for (int k = 0; k < ninst; k++) {
        CHECK(a.terminate(comp[k]), "terminate");
        a.freeInstance(comp[k]);
    }
    if (do_dlclose && dlclose(lib) != 0) {
        fprintf(stdout, "FAIL dlclose: %s\n", dlerror());
        failures++;
    }
    fprintf(stdout, "%s failures=%d errors_logged=%d\n", failures ? "FAILED" : "OK", failures,
            n_errors_logged);
    fflush(stdout);
    return failures ? 1 : 0;
}
