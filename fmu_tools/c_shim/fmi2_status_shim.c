/*
 * fmu_tools status shim: binaries/linux64/<modelIdentifier>.so of FMUs built by fmu_tools.build.
 *
 * It forwards every FMI 2.0 function to pythonfmu's binary (moved to
 * binaries/linux64/pythonfmu-export.so) and adds two things pythonfmu 0.7.0 cannot do:
 *
 * 1. Status bridge.  pythonfmu's C++ layer can only return fmi2OK, fmi2Discard (do_step returned
 *    False) or fmi2Fatal (a Python exception, which also leaves a dangling pointer to the slave).
 *    The Python slave (fmu_tools.slave_support) never raises; it calls
 *    fmu_tools_shim_report_status(status) through ctypes while the FMI call is in progress, on the
 *    same thread; the shim returns max(pythonfmu's status, reported status), so errors reach the
 *    host as fmi2Error (or fmi2Warning) with the message already logged.
 *
 * 2. Python runtime for non-Python hosts.  If the process has no Python C API loaded (no
 *    Py_IsInitialized in the global scope), the shim loads libpython with RTLD_GLOBAL before
 *    loading pythonfmu's binary (which needs it: "undefined symbol: _Py_NoneStruct"), and, if
 *    neither PYTHONHOME nor PYTHONPATH is set, sets PYTHONPATH to the build environment's
 *    site-packages so that the embedded interpreter finds numpy/scipy.  Paths come from
 *    resources/fmu_tools_shim.txt (written at build time); environment variables
 *    FMU_TOOLS_LIBPYTHON / PYTHONHOME / PYTHONPATH override them.
 *
 * Build: gcc -shared -fPIC -O2 -std=gnu99 -I <fmpy>/c-code fmi2_status_shim.c -o <model>.so
 *        -ldl -lpthread -Wl,-z,nodelete
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define PATHLEN 4096

static __thread int tls_status = 0;
static pthread_once_t load_once = PTHREAD_ONCE_INIT;
static void* real_lib = NULL;
static char load_error[PATHLEN + 256] = "";

/* called from Python (ctypes) during an FMI call */
FMI2_Export void fmu_tools_shim_report_status(int status)
{
    if (status > tls_status && status <= fmi2Fatal) tls_status = status;
}

/* 1 if the FMU status shim is this library (lets tools detect it) */
FMI2_Export int fmu_tools_shim_version(void) { return 1; }

#define FUNCS(X)                                                                               \
    X(fmi2SetDebugLogging) X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetupExperiment)       \
    X(fmi2EnterInitializationMode) X(fmi2ExitInitializationMode) X(fmi2Terminate) X(fmi2Reset) \
    X(fmi2GetReal) X(fmi2GetInteger) X(fmi2GetBoolean) X(fmi2GetString) X(fmi2SetReal)        \
    X(fmi2SetInteger) X(fmi2SetBoolean) X(fmi2SetString) X(fmi2GetFMUstate)                   \
    X(fmi2SetFMUstate) X(fmi2FreeFMUstate) X(fmi2SerializedFMUstateSize)                      \
    X(fmi2SerializeFMUstate) X(fmi2DeSerializeFMUstate) X(fmi2GetDirectionalDerivative)       \
    X(fmi2SetRealInputDerivatives) X(fmi2GetRealOutputDerivatives) X(fmi2DoStep)              \
    X(fmi2CancelStep) X(fmi2GetStatus) X(fmi2GetRealStatus) X(fmi2GetIntegerStatus)           \
    X(fmi2GetBooleanStatus) X(fmi2GetStringStatus)

#define DECLARE(name) static name##TYPE* p_##name = NULL;
FUNCS(DECLARE)

static void dirname_of_self(char* out, size_t n)
{
    Dl_info info;
    out[0] = '\0';
    if (dladdr((void*)&fmu_tools_shim_report_status, &info) && info.dli_fname) {
        snprintf(out, n, "%s", info.dli_fname);
        char* slash = strrchr(out, '/');
        if (slash) *slash = '\0'; else snprintf(out, n, ".");
    }
}

/* read "key=value" from resources/fmu_tools_shim.txt */
static int config_value(const char* bindir, const char* key, char* out, size_t n)
{
    char path[PATHLEN];
    snprintf(path, sizeof path, "%s/../../resources/fmu_tools_shim.txt", bindir);
    FILE* f = fopen(path, "r");
    if (!f) return 0;
    char line[PATHLEN * 4];
    size_t klen = strlen(key);
    int found = 0;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, key, klen) == 0 && line[klen] == '=') {
            char* v = line + klen + 1;
            v[strcspn(v, "\r\n")] = '\0';
            snprintf(out, n, "%s", v);
            found = 1;
            break;
        }
    }
    fclose(f);
    return found;
}

static void load_real_library(void)
{
    char bindir[PATHLEN], value[PATHLEN * 4], path[PATHLEN + 64];
    dirname_of_self(bindir, sizeof bindir);

    if (!dlsym(RTLD_DEFAULT, "Py_IsInitialized")) {
        const char* libpython = getenv("FMU_TOOLS_LIBPYTHON");
        if (!libpython || !*libpython) {
            if (config_value(bindir, "libpython", value, sizeof value)) libpython = value;
        }
        if (libpython && *libpython) {
            if (!dlopen(libpython, RTLD_NOW | RTLD_GLOBAL)) {
                snprintf(load_error, sizeof load_error, "cannot load the Python library %s: %s",
                         libpython, dlerror());
                return;
            }
        }
        if (!getenv("PYTHONHOME") && !getenv("PYTHONPATH") &&
            config_value(bindir, "pythonpath", value, sizeof value) && *value) {
            setenv("PYTHONPATH", value, 0);
        }
    }
    const char* name = "pythonfmu-export.so";
    char libname[PATHLEN];
    if (config_value(bindir, "library", libname, sizeof libname) && *libname) name = libname;
    snprintf(path, sizeof path, "%s/%s", bindir, name);
    real_lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!real_lib) {
        snprintf(load_error, sizeof load_error, "cannot load %s: %s", path, dlerror());
        return;
    }
#define RESOLVE(fn)                                                                          \
    p_##fn = (fn##TYPE*)dlsym(real_lib, #fn);                                                \
    if (!p_##fn) {                                                                           \
        snprintf(load_error, sizeof load_error, "symbol %s missing in %s", #fn, path);     \
        real_lib = NULL;                                                                     \
        return;                                                                              \
    }
    FUNCS(RESOLVE)
}

static int ensure_loaded(void)
{
    pthread_once(&load_once, load_real_library);
    return real_lib != NULL;
}

static fmi2Status merge(fmi2Status s)
{
    if (s == fmi2Fatal || s == fmi2Pending) return s;
    return (fmi2Status)(tls_status > (int)s ? tls_status : (int)s);
}

/* ------------------------------------------------------------------ FMI 2.0 functions */
FMI2_Export const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
FMI2_Export const char* fmi2GetVersion(void) { return fmi2Version; }

FMI2_Export fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                          fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                          const fmi2CallbackFunctions* functions,
                                          fmi2Boolean visible, fmi2Boolean loggingOn)
{
    if (!ensure_loaded()) {
        if (functions && functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Fatal,
                              "logStatusFatal", "%s", load_error);
        return NULL;
    }
    tls_status = fmi2OK;
    fmi2Component c = p_fmi2Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation,
                                        functions, visible, loggingOn);
    if (tls_status >= fmi2Error && c) {  /* the slave could not be constructed */
        p_fmi2FreeInstance(c);
        return NULL;
    }
    return c;
}

FMI2_Export void fmi2FreeInstance(fmi2Component c)
{
    if (ensure_loaded() && c) p_fmi2FreeInstance(c);
}

#define FORWARD(name, params, args)                                                          \
    FMI2_Export fmi2Status name params                                                       \
    {                                                                                        \
        if (!ensure_loaded()) return fmi2Fatal;                                              \
        tls_status = fmi2OK;                                                                 \
        fmi2Status status_ = p_##name args;                                                  \
        return merge(status_);                                                               \
    }

FORWARD(fmi2SetDebugLogging,
        (fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]), (c, on, n, cat))
FORWARD(fmi2SetupExperiment,
        (fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd, fmi2Real t1),
        (c, td, tol, t0, sd, t1))
FORWARD(fmi2EnterInitializationMode, (fmi2Component c), (c))
FORWARD(fmi2ExitInitializationMode, (fmi2Component c), (c))
FORWARD(fmi2Terminate, (fmi2Component c), (c))
FORWARD(fmi2Reset, (fmi2Component c), (c))
FORWARD(fmi2GetReal, (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]),
        (c, vr, n, v))
FORWARD(fmi2GetInteger,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]),
        (c, vr, n, v))
FORWARD(fmi2GetBoolean,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]),
        (c, vr, n, v))
FORWARD(fmi2GetString,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]),
        (c, vr, n, v))
FORWARD(fmi2SetReal,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]),
        (c, vr, n, v))
FORWARD(fmi2SetInteger,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]),
        (c, vr, n, v))
FORWARD(fmi2SetBoolean,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]),
        (c, vr, n, v))
FORWARD(fmi2SetString,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]),
        (c, vr, n, v))
FORWARD(fmi2GetFMUstate, (fmi2Component c, fmi2FMUstate* s), (c, s))
FORWARD(fmi2SetFMUstate, (fmi2Component c, fmi2FMUstate s), (c, s))
FORWARD(fmi2FreeFMUstate, (fmi2Component c, fmi2FMUstate* s), (c, s))
FORWARD(fmi2SerializedFMUstateSize, (fmi2Component c, fmi2FMUstate s, size_t* n), (c, s, n))
FORWARD(fmi2SerializeFMUstate, (fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n),
        (c, s, b, n))
FORWARD(fmi2DeSerializeFMUstate,
        (fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate* s), (c, b, n, s))
FORWARD(fmi2GetDirectionalDerivative,
        (fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference k[],
         size_t nk, const fmi2Real dk[], fmi2Real du[]),
        (c, u, nu, k, nk, dk, du))
FORWARD(fmi2SetRealInputDerivatives,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[],
         const fmi2Real v[]),
        (c, vr, n, o, v))
FORWARD(fmi2GetRealOutputDerivatives,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[],
         fmi2Real v[]),
        (c, vr, n, o, v))
FORWARD(fmi2DoStep, (fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSet), (c, t, h, noSet))
FORWARD(fmi2CancelStep, (fmi2Component c), (c))
FORWARD(fmi2GetStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Status* v), (c, k, v))
FORWARD(fmi2GetRealStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Real* v), (c, k, v))
FORWARD(fmi2GetIntegerStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Integer* v),
        (c, k, v))
FORWARD(fmi2GetBooleanStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Boolean* v),
        (c, k, v))
FORWARD(fmi2GetStringStatus, (fmi2Component c, const fmi2StatusKind k, fmi2String* v),
        (c, k, v))
