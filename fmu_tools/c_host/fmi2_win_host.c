/*
 * Minimal FMI 2.0 co-simulation host for the win64 DLL of the native FMU (run under wine in
 * tests/test_native_fmu.py; also builds on Linux with -ldl for a like-for-like comparison).
 *
 *   x86_64-w64-mingw32-gcc -std=c99 -O1 -I <fmpy>/c-code fmi2_win_host.c -o host.exe
 *   host.exe <library> <resource-uri> <guid> <n_steps> <step> vr=value ... -- vr vr ...
 *
 * Sets the Real parameters/inputs vr=value (Integer: i:vr=value, String: s:vr=value) in
 * initialization mode, runs n_steps steps, prints
 * the listed Real variables after each step (%.17g), then restores the FMU state saved at
 * n_steps/2 from its serialized bytes, re-runs the second half and prints "REPLAY OK" when the
 * replay is bitwise identical.  Exit status 0 only if every call returned fmi2OK.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifdef _WIN32
#include <windows.h>
#define LOAD(p) ((void *)LoadLibraryA(p))
#define SYM(l, n) ((void *)GetProcAddress((HMODULE)(l), n))
#else
#include <dlfcn.h>
#define LOAD(p) dlopen(p, RTLD_NOW | RTLD_LOCAL)
#define SYM(l, n) dlsym(l, n)
#endif

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list ap;
    (void)env;
    va_start(ap, message);
    fprintf(stderr, "[%s|%d|%s] ", name, (int)status, category);
    vfprintf(stderr, message, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

#define CHECK(call) do { if ((call) != fmi2OK) { \
    fprintf(stdout, "FAIL %s\n", #call); return 1; } } while (0)

int main(int argc, char **argv) {
    void *lib;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c;
    fmi2FMUstate state = NULL, state2 = NULL;
    fmi2ValueReference set_vr[64], get_vr[64], int_vr[64], str_vr[64];
    double set_val[64], got[64], *rows;
    fmi2Integer int_val[64];
    fmi2String str_val[64];
    size_t n_set = 0, n_get = 0, n_int = 0, n_str = 0, size, i, k;
    int a, n, half, sep = 0;
    double dt;
    fmi2Byte *bytes;
    if (argc < 7) { fprintf(stdout, "usage: see the source\n"); return 2; }
    n = atoi(argv[4]);
    dt = atof(argv[5]);
    for (a = 6; a < argc; a++) {
        if (strcmp(argv[a], "--") == 0) { sep = 1; continue; }
        if (!sep && strncmp(argv[a], "i:", 2) == 0) {
            int_vr[n_int] = (fmi2ValueReference)strtoul(argv[a] + 2, NULL, 10);
            int_val[n_int++] = atoi(strchr(argv[a], '=') + 1);
        } else if (!sep && strncmp(argv[a], "s:", 2) == 0) {
            str_vr[n_str] = (fmi2ValueReference)strtoul(argv[a] + 2, NULL, 10);
            str_val[n_str++] = strchr(argv[a], '=') + 1;
        } else if (!sep) {
            set_vr[n_set] = (fmi2ValueReference)strtoul(argv[a], NULL, 10);
            set_val[n_set++] = atof(strchr(argv[a], '=') + 1);
        } else {
            get_vr[n_get++] = (fmi2ValueReference)strtoul(argv[a], NULL, 10);
        }
    }
    lib = LOAD(argv[1]);
    if (!lib) { fprintf(stdout, "FAIL load %s\n", argv[1]); return 1; }
#define F(name) fmi2##name##TYPE *name = (fmi2##name##TYPE *)SYM(lib, "fmi2" #name); \
    if (!name) { fprintf(stdout, "FAIL symbol fmi2" #name "\n"); return 1; }
    F(Instantiate) F(SetupExperiment) F(EnterInitializationMode) F(ExitInitializationMode)
    F(SetReal) F(SetInteger) F(SetString) F(GetReal) F(DoStep) F(GetFMUstate) F(SetFMUstate) F(FreeFMUstate)
    F(SerializedFMUstateSize) F(SerializeFMUstate) F(DeSerializeFMUstate) F(Terminate)
    F(FreeInstance)
    c = Instantiate("win", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2True);
    if (!c) { fprintf(stdout, "FAIL instantiate\n"); return 1; }
    CHECK(SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CHECK(EnterInitializationMode(c));
    CHECK(SetReal(c, set_vr, n_set, set_val));
    CHECK(SetInteger(c, int_vr, n_int, int_val));
    CHECK(SetString(c, str_vr, n_str, str_val));
    CHECK(ExitInitializationMode(c));
    half = n / 2;
    rows = malloc(sizeof(double) * (size_t)n * n_get);
    for (k = 0; k < (size_t)n; k++) {
        if ((int)k == half) CHECK(GetFMUstate(c, &state));
        CHECK(DoStep(c, k * dt, dt, fmi2True));
        CHECK(GetReal(c, get_vr, n_get, rows + k * n_get));
        for (i = 0; i < n_get; i++) fprintf(stdout, "%s%.17g", i ? " " : "", rows[k * n_get + i]);
        fprintf(stdout, "\n");
    }
    CHECK(SerializedFMUstateSize(c, state, &size));
    bytes = malloc(size);
    CHECK(SerializeFMUstate(c, state, bytes, size));
    CHECK(DeSerializeFMUstate(c, bytes, size, &state2));
    CHECK(SetFMUstate(c, state2));
    for (k = (size_t)half; k < (size_t)n; k++) {
        CHECK(DoStep(c, k * dt, dt, fmi2True));
        CHECK(GetReal(c, get_vr, n_get, got));
        if (memcmp(got, rows + k * n_get, n_get * sizeof(double)) != 0) {
            fprintf(stdout, "FAIL replay differs at step %lu\n", (unsigned long)k);
            return 1;
        }
    }
    fprintf(stdout, "REPLAY OK\n");
    CHECK(FreeFMUstate(c, &state));
    CHECK(FreeFMUstate(c, &state2));
    CHECK(Terminate(c));
    FreeInstance(c);
    free(bytes);
    free(rows);
    return 0;
}
