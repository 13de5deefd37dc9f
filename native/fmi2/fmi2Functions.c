/* Generic FMI 2.0 co-simulation layer (modelled on the Modelica Reference FMUs'
 * fmi2Functions.c): instance, callbacks, logging, status of the call, FMU state copies and
 * their serialization.  The model is behind fmu_model.h.  No global state.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"

struct FmuInstance {
    fmi2CallbackFunctions cb;
    char *name;
    char *resources;
    int logging_on;
    fmi2Status status;            /* status of the FMI call in progress */
    void *model;
};

#define STATE_MAGIC "CATMST02"

typedef struct {
    char magic[8];
    unsigned long long size;      /* the state's size (model_state_size() at the save) */
} StateHeader;

void fmu_log(FmuInstance *inst, fmi2Status status, const char *fmt, ...) {
    char buf[4096];
    va_list ap;
    const char *category;
    if (status > inst->status) inst->status = status;
    if (status == fmi2OK && !inst->logging_on) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    switch (status) {
    case fmi2Warning: category = "logStatusWarning"; break;
    case fmi2Discard: category = "logStatusDiscard"; break;
    case fmi2Error: category = "logStatusError"; break;
    case fmi2Fatal: category = "logStatusFatal"; break;
    default: category = "logAll";
    }
    if (inst->cb.logger) {   /* the message is the format string: '%' doubled */
        char esc[2 * sizeof buf];
        size_t i, k = 0;
        for (i = 0; buf[i] && k < sizeof esc - 2; i++) {
            if (buf[i] == '%') esc[k++] = '%';
            esc[k++] = buf[i];
        }
        esc[k] = 0;
        inst->cb.logger(inst->cb.componentEnvironment, inst->name, status, category, esc);
    }
}

static char *dup_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p) memcpy(p, s, n);
    return p;
}

static int hexval(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* "file:///dir/resources", "file:/dir", "file://localhost/dir" -> "/dir/resources" (decoded);
 * on Windows "file:///C:/dir" -> "C:/dir" */
static char *uri_to_path(const char *uri) {
    const char *p = uri;
    char *out, *q;
    if (!uri) return NULL;
    if (strncmp(p, "file://localhost/", 17) == 0) p += 16;
    else if (strncmp(p, "file:///", 8) == 0) p += 7;
    else if (strncmp(p, "file:/", 6) == 0) p += 5;
#ifdef _WIN32
    if (p[0] == '/' && p[1] && p[2] == ':') p++;
#endif
    out = malloc(strlen(p) + 1);
    if (!out) return NULL;
    for (q = out; *p; p++) {
        if (*p == '%' && hexval(p[1]) >= 0 && hexval(p[2]) >= 0) {
            *q++ = (char)(hexval(p[1]) * 16 + hexval(p[2]));
            p += 2;
        } else {
            *q++ = *p;
        }
    }
    *q = 0;
    return out;
}

#define BEGIN(c) FmuInstance *inst = (FmuInstance *)(c); \
    if (!inst) return fmi2Error; \
    inst->status = fmi2OK
#define END return inst->status

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n,
                               const fmi2String categories[]) {
    BEGIN(c);
    (void)n; (void)categories;
    inst->logging_on = loggingOn ? 1 : 0;
    END;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    FmuInstance *inst;
    (void)visible;
    if (!functions || !instanceName) return NULL;
    inst = calloc(1, sizeof *inst);
    if (!inst) return NULL;
    inst->cb = *functions;
    inst->name = dup_string(instanceName);
    inst->logging_on = loggingOn ? 1 : 0;
    if (!inst->name) { free(inst); return NULL; }
    if (fmuType != fmi2CoSimulation) {
        fmu_log(inst, fmi2Error, "fmi2Instantiate: this FMU supports co-simulation only");
        goto fail;
    }
    if (!fmuGUID || strcmp(fmuGUID, MODEL_GUID) != 0) {
        fmu_log(inst, fmi2Error, "fmi2Instantiate: GUID %s does not match the FMU's %s",
                fmuGUID ? fmuGUID : "(null)", MODEL_GUID);
        goto fail;
    }
    inst->resources = uri_to_path(fmuResourceLocation);
    if (!inst->resources) {
        fmu_log(inst, fmi2Error, "no resources folder: the FMU's database cannot be found");
        goto fail;
    }
    inst->model = calloc(1, model_size());
    if (!inst->model || model_instantiate(inst, inst->model, inst->resources) != 0) goto fail;
    return inst;
fail:
    free(inst->model);
    free(inst->resources);
    free(inst->name);
    free(inst);
    return NULL;
}

void fmi2FreeInstance(fmi2Component c) {
    FmuInstance *inst = (FmuInstance *)c;
    if (!inst) return;
    model_free(inst->model);
    free(inst->model);
    free(inst->resources);
    free(inst->name);
    free(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    BEGIN(c);
    model_setup_experiment(inst->model, startTime, stopTimeDefined ? 1 : 0, stopTime,
                           toleranceDefined ? 1 : 0, tolerance);
    END;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    BEGIN(c);
    model_enter_initialization_mode(inst->model);
    END;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    BEGIN(c);
    model_exit_initialization_mode(inst->model);
    END;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    BEGIN(c);
    model_terminate(inst->model);
    END;
}

fmi2Status fmi2Reset(fmi2Component c) {
    BEGIN(c);
    model_reset(inst->model);
    END;
}

#define GETSET(Name, Type, fn) \
fmi2Status fmi2Get##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n, Type v[]) { \
    BEGIN(c); \
    if (n > 0 && (!vr || !v)) { \
        fmu_log(inst, fmi2Error, "fmi2Get" #Name ": NULL argument"); \
        END; \
    } \
    model_get_##fn(inst->model, vr, n, v); \
    END; \
} \
fmi2Status fmi2Set##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n, \
                         const Type v[]) { \
    BEGIN(c); \
    if (n > 0 && (!vr || !v)) { \
        fmu_log(inst, fmi2Error, "fmi2Set" #Name ": NULL argument"); \
        END; \
    } \
    model_set_##fn(inst->model, vr, n, v); \
    END; \
}
GETSET(Real, fmi2Real, real)
GETSET(Integer, fmi2Integer, integer)
GETSET(Boolean, fmi2Boolean, boolean)
GETSET(String, fmi2String, string)

/* ------------------------------------------------------------------ FMU state */
/* an FMU state is a box: its size, then model_state_size() bytes of the model at the save */
#define BOX_HEADER 16                     /* keeps the model's bytes 16-byte aligned */

static size_t box_size(const void *box) { return *(const size_t *)box; }
static unsigned char *box_data(void *box) { return (unsigned char *)box + BOX_HEADER; }

static void *box_alloc(void *box, size_t size) {     /* reuse a box of the right size */
    if (box && box_size(box) == size) return box;
    free(box);
    box = malloc(BOX_HEADER + size);
    if (box) *(size_t *)box = size;
    return box;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    size_t size;
    BEGIN(c);
    if (!state) { fmu_log(inst, fmi2Error, "fmi2GetFMUstate: NULL argument"); END; }
    size = model_state_size(inst->model);
    *state = box_alloc(*state, size);
    if (!*state) { fmu_log(inst, fmi2Error, "fmi2GetFMUstate: out of memory"); END; }
    model_state_save(inst->model, box_data(*state));
    END;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    BEGIN(c);
    if (!state) { fmu_log(inst, fmi2Error, "fmi2SetFMUstate: invalid FMU state (NULL)"); END; }
    model_state_restore(inst->model, box_data(state), box_size(state));
    END;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    BEGIN(c);
    if (state) { free(*state); *state = NULL; }
    END;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    BEGIN(c);
    if (!size || !state) {
        fmu_log(inst, fmi2Error, "fmi2SerializedFMUstateSize: NULL argument");
        END;
    }
    *size = sizeof(StateHeader) + box_size(state);
    END;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte data[],
                                 size_t size) {
    StateHeader h;
    BEGIN(c);
    if (!state || !data || size < sizeof h + box_size(state)) {
        fmu_log(inst, fmi2Error, "fmi2SerializeFMUstate: invalid state or buffer too small "
                "(%lu bytes, %lu needed)", (unsigned long)size,
                (unsigned long)(state ? sizeof h + box_size(state) : sizeof h));
        END;
    }
    memset(&h, 0, sizeof h);
    memcpy(h.magic, STATE_MAGIC, 8);
    h.size = box_size(state);
    memcpy(data, &h, sizeof h);
    memcpy(data + sizeof h, box_data(state), box_size(state));
    END;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte data[], size_t size,
                                   fmi2FMUstate *state) {
    StateHeader h;
    BEGIN(c);
    if (data && size >= sizeof h) memcpy(&h, data, sizeof h);
    if (!data || !state || size < sizeof h || memcmp(h.magic, STATE_MAGIC, 8) != 0
        || h.size != size - sizeof h) {
        fmu_log(inst, fmi2Error, "fmi2DeSerializeFMUstate: not a serialized FMU state of this "
                "FMU (%lu bytes, bad header)", (unsigned long)size);
        END;
    }
    *state = box_alloc(*state, (size_t)h.size);
    if (!*state) { fmu_log(inst, fmi2Error, "fmi2DeSerializeFMUstate: out of memory"); END; }
    memcpy(box_data(*state), data + sizeof h, (size_t)h.size);
    END;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[],
                                        size_t nu, const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dv[], fmi2Real dz[]) {
    BEGIN(c);
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    fmu_log(inst, fmi2Error, "fmi2GetDirectionalDerivative is not supported");
    END;
}

/* ------------------------------------------------------------------ co-simulation */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t n, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    BEGIN(c);
    (void)vr; (void)n; (void)order; (void)value;
    fmu_log(inst, fmi2Error, "fmi2SetRealInputDerivatives: canInterpolateInputs is false");
    END;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t n, const fmi2Integer order[],
                                        fmi2Real value[]) {
    BEGIN(c);
    (void)vr; (void)n; (void)order; (void)value;
    fmu_log(inst, fmi2Error, "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0");
    END;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    BEGIN(c);
    (void)noSetFMUStatePriorToCurrentPoint;
    model_do_step(inst->model, currentCommunicationPoint, communicationStepSize);
    END;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    BEGIN(c);
    fmu_log(inst, fmi2Error, "fmi2CancelStep: doStep is synchronous");
    END;
}

/* fmi2Get*Status: doStep never returns fmi2Pending, so there is no status to ask for */
#define GET_STATUS(Name, Type) \
fmi2Status fmi2Get##Name(fmi2Component c, const fmi2StatusKind s, Type *value) { \
    BEGIN(c); \
    (void)s; (void)value; \
    fmu_log(inst, fmi2Discard, "fmi2Get" #Name ": doStep is synchronous"); \
    END; \
}
GET_STATUS(Status, fmi2Status)
GET_STATUS(RealStatus, fmi2Real)
GET_STATUS(IntegerStatus, fmi2Integer)
GET_STATUS(BooleanStatus, fmi2Boolean)
GET_STATUS(StringStatus, fmi2String)
