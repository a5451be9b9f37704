/* FMI 2.0 co-simulation layer over the PDNN circuit core (model.h).  Thin: state
 * machine, value references, status and logging; every computation is in model.c. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "guid.h"
#include "model.h"

typedef enum { S_INSTANTIATED, S_INIT, S_STEP, S_TERMINATED, S_ERROR } InstState;

typedef struct {
    PdnnModel m;
    InstState state;
    fmi2CallbackFunctions cb;
    char name[128];
    int log_all;
    double start_time;
} Instance;

typedef struct {
    unsigned magic;
    InstState state;
    PdnnModel m;
} SavedState;

#define STATE_MAGIC 0x50444e32u /* "PDN2": the model struct gained q_last and an 8th stage row */
#define MSG_LEN 512

static void logmsg(Instance *c, fmi2Status st, const char *cat, const char *fmt, ...)
{
    char buf[MSG_LEN];
    va_list ap;
    if (!c || !c->cb.logger) return;
    if (st == fmi2OK && !c->log_all) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof(buf), fmt, ap);
    va_end(ap);
    { /* the message is passed as the format (no varargs): loggers that do not format
         (ctypes, fmpy) print it as is, and those that do see '%%' for every '%' */
        char esc[2 * MSG_LEN];
        size_t i, j = 0;
        for (i = 0; buf[i] && j + 2 < sizeof(esc); i++) {
            if (buf[i] == '%') esc[j++] = '%';
            esc[j++] = buf[i];
        }
        esc[j] = '\0';
        c->cb.logger(c->cb.componentEnvironment, c->name, st, cat, esc);
    }
}

static fmi2Status fail(Instance *c, const char *fn, const char *msg)
{
    logmsg(c, fmi2Error, "logStatusError", "%s: %s", fn, msg);
    if (c) c->state = S_ERROR;
    return fmi2Error;
}

/* a usage error (wrong state, bad reference): reported, instance stays usable */
static fmi2Status refuse(Instance *c, const char *fn, const char *msg)
{
    logmsg(c, fmi2Error, "logStatusError", "%s: %s", fn, msg);
    return fmi2Error;
}

#define CHECK_INST(fn)                                  \
    Instance *c = (Instance *)comp;                     \
    if (!c) return fmi2Error;                           \
    (void)fn

static void *mem_alloc(Instance *c, size_t n)
{
    if (c && c->cb.allocateMemory) return c->cb.allocateMemory(1, n);
    return calloc(1, n);
}

static void mem_free(Instance *c, void *p)
{
    if (!p) return;
    if (c && c->cb.freeMemory) c->cb.freeMemory(p);
    else free(p);
}

/* ------------------------------------------------------------------ common */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t n, const fmi2String cats[])
{
    size_t i;
    CHECK_INST("fmi2SetDebugLogging");
    c->log_all = loggingOn ? 1 : 0;
    for (i = 0; i < n; i++)
        if (cats[i] && strcmp(cats[i], "logAll") != 0 && strcmp(cats[i], "logStatusError") != 0)
            return refuse(c, "fmi2SetDebugLogging", "unknown log category");
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    Instance tmp, *c;
    (void)fmuResourceLocation;
    (void)visible;
    memset(&tmp, 0, sizeof(tmp));
    if (functions) tmp.cb = *functions;
    snprintf(tmp.name, sizeof(tmp.name), "%s", instanceName ? instanceName : "pdnn");
    tmp.log_all = 1;
    if (fmuType != fmi2CoSimulation) {
        logmsg(&tmp, fmi2Error, "logStatusError", "fmi2Instantiate: only co-simulation is supported");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, PDNN_GUID) != 0) {
        logmsg(&tmp, fmi2Error, "logStatusError", "fmi2Instantiate: GUID %s does not match this binary (%s)",
               fmuGUID ? fmuGUID : "(null)", PDNN_GUID);
        return NULL;
    }
    c = (Instance *)mem_alloc(&tmp, sizeof(Instance));
    if (!c) {
        logmsg(&tmp, fmi2Error, "logStatusError", "fmi2Instantiate: out of memory");
        return NULL;
    }
    memcpy(c, &tmp, sizeof(tmp));
    c->log_all = loggingOn ? 1 : 0;
    pdnn_defaults(&c->m);
    c->state = S_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    fmi2CallbackFunctions cb;
    if (!c) return;
    cb = c->cb;
    if (cb.freeMemory) cb.freeMemory(c);
    else free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    CHECK_INST("fmi2SetupExperiment");
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (c->state != S_INSTANTIATED) return refuse(c, "fmi2SetupExperiment", "only allowed after fmi2Instantiate");
    if (!isfinite(startTime)) return refuse(c, "fmi2SetupExperiment", "startTime is not finite");
    c->start_time = startTime;
    c->m.t = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    CHECK_INST("fmi2EnterInitializationMode");
    if (c->state != S_INSTANTIATED) return refuse(c, "fmi2EnterInitializationMode", "wrong state");
    c->state = S_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    char msg[MSG_LEN];
    CHECK_INST("fmi2ExitInitializationMode");
    if (c->state != S_INIT) return refuse(c, "fmi2ExitInitializationMode", "not in initialization mode");
    if (pdnn_check_parameters(&c->m, msg, MSG_LEN) != PDNN_OK) return fail(c, "fmi2ExitInitializationMode", msg);
    c->state = S_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    CHECK_INST("fmi2Terminate");
    if (c->state != S_STEP && c->state != S_ERROR) return refuse(c, "fmi2Terminate", "wrong state");
    c->state = S_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    CHECK_INST("fmi2Reset");
    pdnn_defaults(&c->m);
    c->start_time = 0.0;
    c->state = S_INSTANTIATED;
    return fmi2OK;
}

/* ------------------------------------------------------------- get and set */
static int get_real(const Instance *c, fmi2ValueReference vr, double *v)
{
    const PdnnModel *m = &c->m;
    if (vr < VR_D) *v = pdnn_get_input(m, vr);
    else if (vr < VR_RESIDUAL) *v = pdnn_output_d(m, (int)(vr - VR_D));
    else if (vr == VR_RESIDUAL) *v = pdnn_residual(m);
    else if (vr == VR_SETTLE_TIME) *v = pdnn_settle_time(m);
    else if (vr < VR_SETTLED) *v = m->par[vr - VR_PAR];
    else if (vr == VR_RATE) *v = pdnn_convergence_rate(m);
    else return 0;
    return 1;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    size_t i;
    CHECK_INST("fmi2GetReal");
    if (nvr && (!vr || !value)) return refuse(c, "fmi2GetReal", "NULL argument");
    for (i = 0; i < nvr; i++)
        if (!get_real(c, vr[i], &value[i])) return refuse(c, "fmi2GetReal", "unknown Real value reference");
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    size_t i;
    CHECK_INST("fmi2GetInteger");
    if (nvr && (!vr || !value)) return refuse(c, "fmi2GetInteger", "NULL argument");
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_MAX_STEPS: value[i] = c->m.max_steps; break;
        case VR_SEED: value[i] = PDNN_SEED; break;
        case VR_KCONST: value[i] = PDNN_K; break;
        case VR_NCONST: value[i] = PDNN_N; break;
        case VR_STEPS: value[i] = c->m.steps > 2147483647L ? 2147483647 : (fmi2Integer)c->m.steps; break;
        default: return refuse(c, "fmi2GetInteger", "unknown Integer value reference");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    size_t i;
    CHECK_INST("fmi2GetBoolean");
    if (nvr && (!vr || !value)) return refuse(c, "fmi2GetBoolean", "NULL argument");
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_SETTLED) return refuse(c, "fmi2GetBoolean", "unknown Boolean value reference");
        value[i] = (c->m.started && c->m.settled) ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    CHECK_INST("fmi2GetString");
    (void)vr; (void)value;
    if (nvr) return refuse(c, "fmi2GetString", "the model has no String variables");
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    size_t i;
    char msg[MSG_LEN];
    CHECK_INST("fmi2SetReal");
    if (nvr && (!vr || !value)) return refuse(c, "fmi2SetReal", "NULL argument");
    if (c->state == S_ERROR || c->state == S_TERMINATED)
        return refuse(c, "fmi2SetReal", "not allowed after an error or fmi2Terminate (call fmi2Reset)");
    for (i = 0; i < nvr; i++) {
        fmi2ValueReference r = vr[i];
        double v = value[i];
        if (r < VR_D) { /* inputs M, p, lo, hi */
            if (pdnn_set_input(&c->m, r, v, msg, MSG_LEN) != PDNN_OK) return fail(c, "fmi2SetReal", msg);
        } else if (r >= VR_PAR && r < VR_SETTLED) {
            if (c->state != S_INSTANTIATED && c->state != S_INIT)
                return refuse(c, "fmi2SetReal", "parameters are fixed: set them before fmi2ExitInitializationMode");
            if (pdnn_set_parameter(&c->m, (int)(r - VR_PAR), v, msg, MSG_LEN) != PDNN_OK)
                return fail(c, "fmi2SetReal", msg);
        } else {
            return refuse(c, "fmi2SetReal", "value reference is not an input or parameter");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    size_t i;
    CHECK_INST("fmi2SetInteger");
    if (nvr && (!vr || !value)) return refuse(c, "fmi2SetInteger", "NULL argument");
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_MAX_STEPS) return refuse(c, "fmi2SetInteger", "only max_steps can be set");
        if (c->state != S_INSTANTIATED && c->state != S_INIT)
            return refuse(c, "fmi2SetInteger", "max_steps is fixed: set it before fmi2ExitInitializationMode");
        c->m.max_steps = value[i];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    CHECK_INST("fmi2SetBoolean");
    (void)vr; (void)value;
    if (nvr) return refuse(c, "fmi2SetBoolean", "the model has no settable Boolean variables");
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    CHECK_INST("fmi2SetString");
    (void)vr; (void)value;
    if (nvr) return refuse(c, "fmi2SetString", "the model has no String variables");
    return fmi2OK;
}

/* -------------------------------------------------------------- FMU state */
fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    SavedState *s;
    CHECK_INST("fmi2GetFMUstate");
    if (!FMUstate) return refuse(c, "fmi2GetFMUstate", "NULL argument");
    s = (SavedState *)*FMUstate;
    if (!s) {
        s = (SavedState *)mem_alloc(c, sizeof(SavedState));
        if (!s) return refuse(c, "fmi2GetFMUstate", "out of memory");
    }
    s->magic = STATE_MAGIC;
    s->state = c->state;
    memcpy(&s->m, &c->m, sizeof(PdnnModel));
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate FMUstate)
{
    const SavedState *s = (const SavedState *)FMUstate;
    CHECK_INST("fmi2SetFMUstate");
    if (!s || s->magic != STATE_MAGIC) return refuse(c, "fmi2SetFMUstate", "not an FMU state of this model");
    memcpy(&c->m, &s->m, sizeof(PdnnModel));
    c->state = s->state;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    CHECK_INST("fmi2FreeFMUstate");
    if (!FMUstate) return fmi2OK;
    mem_free(c, *FMUstate);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate FMUstate, size_t *size)
{
    CHECK_INST("fmi2SerializedFMUstateSize");
    (void)FMUstate;
    if (!size) return refuse(c, "fmi2SerializedFMUstateSize", "NULL argument");
    *size = sizeof(SavedState);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate FMUstate, fmi2Byte bytes[], size_t size)
{
    CHECK_INST("fmi2SerializeFMUstate");
    if (!FMUstate || !bytes || size < sizeof(SavedState)) return refuse(c, "fmi2SerializeFMUstate", "bad argument");
    memcpy(bytes, FMUstate, sizeof(SavedState));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *FMUstate)
{
    SavedState *s;
    CHECK_INST("fmi2DeSerializeFMUstate");
    if (!bytes || !FMUstate || size != sizeof(SavedState)) return refuse(c, "fmi2DeSerializeFMUstate", "bad size");
    if (((const SavedState *)(const void *)bytes)->magic != STATE_MAGIC)
        return refuse(c, "fmi2DeSerializeFMUstate", "not a serialized state of this model");
    s = (SavedState *)*FMUstate; /* reuse a previous state, as fmi2GetFMUstate does */
    if (!s) s = (SavedState *)mem_alloc(c, sizeof(SavedState));
    if (!s) return refuse(c, "fmi2DeSerializeFMUstate", "out of memory");
    memcpy(s, bytes, sizeof(SavedState));
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    CHECK_INST("fmi2GetDirectionalDerivative");
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    return refuse(c, "fmi2GetDirectionalDerivative", "not provided (providesDirectionalDerivative=false)");
}

/* ---------------------------------------------------------- co-simulation */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    CHECK_INST("fmi2SetRealInputDerivatives");
    (void)vr; (void)nvr; (void)order; (void)value;
    return refuse(c, "fmi2SetRealInputDerivatives", "not supported (canInterpolateInputs=false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    CHECK_INST("fmi2GetRealOutputDerivatives");
    (void)vr; (void)nvr; (void)order; (void)value;
    return refuse(c, "fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    char msg[MSG_LEN];
    CHECK_INST("fmi2DoStep");
    (void)noSetFMUStatePriorToCurrentPoint;
    if (c->state != S_STEP) return refuse(c, "fmi2DoStep", "not in step mode (after an error: fmi2Reset)");
    if (pdnn_check_step(&c->m, currentCommunicationPoint, communicationStepSize, msg, MSG_LEN) != PDNN_OK)
        return fail(c, "fmi2DoStep", msg);
    c->m.t = currentCommunicationPoint;
    if (pdnn_do_step(&c->m, communicationStepSize, msg, MSG_LEN) != PDNN_OK) return fail(c, "fmi2DoStep", msg);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    CHECK_INST("fmi2CancelStep");
    return refuse(c, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    CHECK_INST("fmi2GetStatus");
    (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    CHECK_INST("fmi2GetRealStatus");
    if (s == fmi2LastSuccessfulTime && value) {
        *value = c->m.t;
        return fmi2OK;
    }
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    CHECK_INST("fmi2GetIntegerStatus");
    (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    CHECK_INST("fmi2GetBooleanStatus");
    (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    CHECK_INST("fmi2GetStringStatus");
    (void)s; (void)value;
    return fmi2Discard;
}
