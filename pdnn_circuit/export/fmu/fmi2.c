/* FMI 2.0 co-simulation layer over the PDNN circuit core (model.h).  Thin: state
 * machine, value references, status and logging; every computation is in model.c. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model.h"
#include "board.h"

typedef enum { S_INSTANTIATED, S_INIT, S_STEP, S_TERMINATED, S_ERROR } InstState;

typedef struct {
    PdnnBoard b;
    PdnnModel m;
    InstState state;
    fmi2CallbackFunctions cb;
    char name[128];
    int log_all;
    char token[PDNN_TOKEN_MAX]; /* the GUID / instantiationToken it was instantiated with */
    double start_time;
} Instance;

typedef PdnnState SavedState; /* model.h: header (token, sizes), the model's scalars and arrays; serialized
                               * with a checksum */

#define N_STATES ((int)S_ERROR + 1)
#define MSG_LEN 512

static void vlog_to(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st, const char *cat,
                    const char *fmt, va_list ap)
{
    char buf[MSG_LEN];
    if (!cb || !cb->logger) return;
    vsnprintf(buf, sizeof(buf), fmt, ap);
    { /* the message is passed as the format (no varargs): loggers that do not format
         (ctypes, fmpy) print it as is, and those that do see '%%' for every '%' */
        char esc[2 * MSG_LEN];
        size_t i, j = 0;
        for (i = 0; buf[i] && j + 2 < sizeof(esc); i++) {
            if (buf[i] == '%') esc[j++] = '%';
            esc[j++] = buf[i];
        }
        esc[j] = '\0';
        cb->logger(cb->componentEnvironment, name, st, cat, esc);
    }
}

/* a message of fmi2Instantiate, before there is an instance */
static void log_to(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog_to(cb, name, st, "logStatusError", fmt, ap);
    va_end(ap);
}

static void logmsg(Instance *c, fmi2Status st, const char *cat, const char *fmt, ...)
{
    va_list ap;
    if (!c) return;
    if (st == fmi2OK && !c->log_all) return;
    va_start(ap, fmt);
    vlog_to(&c->cb, c->name, st, cat, fmt, ap);
    va_end(ap);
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

/* this FMU's state (a pointer handed out by fmi2GetFMUstate / fmi2DeSerializeFMUstate);
 * PDNN_OK or PDNN_ERROR with a message */
static int own_state(const Instance *c, const SavedState *s, char *msg)
{
    if (!s) {
        snprintf(msg, MSG_LEN, "NULL FMU state");
        return PDNN_ERROR;
    }
    return pdnn_state_check_header(s, &c->m, c->token, 2, N_STATES, msg, MSG_LEN);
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
    Instance *c;
    const char *name = instanceName ? instanceName : "pdnn";
    char msg[MSG_LEN];
    uint32_t crc = 0;
    (void)visible;
    if (fmuType != fmi2CoSimulation) {
        log_to(functions, name, fmi2Error, "fmi2Instantiate: only co-simulation is supported");
        return NULL;
    }
    if (pdnn_token_check(fmuGUID, &crc, msg, MSG_LEN) != PDNN_OK) {
        log_to(functions, name, fmi2Error, "fmi2Instantiate: GUID: %s", msg);
        return NULL;
    }
    c = (Instance *)((functions && functions->allocateMemory) ? functions->allocateMemory(1, sizeof(Instance))
                                                              : calloc(1, sizeof(Instance)));
    if (!c) {
        log_to(functions, name, fmi2Error, "fmi2Instantiate: out of memory (%lu bytes)",
               (unsigned long)sizeof(Instance));
        return NULL;
    }
    memset(c, 0, sizeof(Instance));
    if (functions) c->cb = *functions;
    snprintf(c->name, sizeof(c->name), "%s", name);
    snprintf(c->token, sizeof(c->token), "%s", fmuGUID);
    c->log_all = loggingOn ? 1 : 0;
    /* the board (sizes, structure, draws, start values), then the model's arrays on the heap */
    if (pdnn_board_load(&c->b, fmuResourceLocation, 1, crc, msg, MSG_LEN) != PDNN_OK
        || pdnn_model_init(&c->m, &c->b, msg, MSG_LEN) != PDNN_OK) {
        log_to(functions, name, fmi2Error, "fmi2Instantiate: %s", msg);
        pdnn_board_free(&c->b);
        if (functions && functions->freeMemory) functions->freeMemory(c);
        else free(c);
        return NULL;
    }
    c->state = S_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    fmi2CallbackFunctions cb;
    if (!c) return;
    pdnn_model_free(&c->m);
    pdnn_board_free(&c->b);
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
    const int k = m->k;
    if (vr < VR_D(k)) *v = pdnn_get_input(m, vr);
    else if (vr < VR_RESIDUAL(k)) *v = pdnn_output_d(m, (int)(vr - VR_D(k)));
    else if (vr == VR_RESIDUAL(k)) *v = pdnn_residual(m);
    else if (vr == VR_SETTLE_TIME(k)) *v = pdnn_settle_time(m);
    else if (vr < VR_SETTLED(k)) *v = m->par[vr - VR_PAR(k)];
    else if (vr == VR_RATE(k)) *v = pdnn_convergence_rate(m);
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
        const fmi2ValueReference r = vr[i];
        const int k = c->m.k;
        if (r == VR_MAX_STEPS(k)) value[i] = c->m.max_steps;
        else if (r == VR_SEED(k)) value[i] = c->b.seed;
        else if (r == VR_KCONST(k)) value[i] = c->m.k;
        else if (r == VR_NCONST(k)) value[i] = c->m.n;
        else if (r == VR_STEPS(k)) value[i] = c->m.steps > 2147483647L ? 2147483647 : (fmi2Integer)c->m.steps;
        else return refuse(c, "fmi2GetInteger", "unknown Integer value reference");
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    size_t i;
    CHECK_INST("fmi2GetBoolean");
    if (nvr && (!vr || !value)) return refuse(c, "fmi2GetBoolean", "NULL argument");
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_SETTLED(c->m.k)) return refuse(c, "fmi2GetBoolean", "unknown Boolean value reference");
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
        if (r < VR_D(c->m.k)) { /* inputs M, p, lo, hi */
            if (pdnn_set_input(&c->m, r, v, msg, MSG_LEN) != PDNN_OK) return fail(c, "fmi2SetReal", msg);
        } else if (r >= VR_PAR(c->m.k) && r < VR_SETTLED(c->m.k)) {
            if (c->state != S_INSTANTIATED && c->state != S_INIT)
                return refuse(c, "fmi2SetReal", "parameters are fixed: set them before fmi2ExitInitializationMode");
            if (pdnn_set_parameter(&c->m, (int)(r - VR_PAR(c->m.k)), v, msg, MSG_LEN) != PDNN_OK)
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
        if (vr[i] != VR_MAX_STEPS(c->m.k)) return refuse(c, "fmi2SetInteger", "only max_steps can be set");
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
    char msg[MSG_LEN];
    CHECK_INST("fmi2GetFMUstate");
    if (!FMUstate) return refuse(c, "fmi2GetFMUstate", "NULL argument");
    s = (SavedState *)*FMUstate;
    if (!s) {
        s = (SavedState *)mem_alloc(c, pdnn_state_size(&c->m));
        if (!s) return refuse(c, "fmi2GetFMUstate", "out of memory");
    } else if (own_state(c, s, msg) != PDNN_OK) { /* overwritten only if it is one of ours */
        return refuse(c, "fmi2GetFMUstate", msg);
    }
    pdnn_state_save(s, &c->m, c->token, 2, (int)c->state);
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate FMUstate)
{
    const SavedState *s = (const SavedState *)FMUstate;
    char msg[MSG_LEN];
    CHECK_INST("fmi2SetFMUstate");
    if (own_state(c, s, msg) != PDNN_OK) return refuse(c, "fmi2SetFMUstate", msg);
    pdnn_state_restore(&c->m, s);
    c->state = (InstState)s->h.fmi_state;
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
    *size = pdnn_state_bytes(&c->m);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate FMUstate, fmi2Byte bytes[], size_t size)
{
    char msg[MSG_LEN];
    CHECK_INST("fmi2SerializeFMUstate");
    if (!bytes || size < pdnn_state_bytes(&c->m)) return refuse(c, "fmi2SerializeFMUstate", "bad argument");
    if (own_state(c, (const SavedState *)FMUstate, msg) != PDNN_OK) return refuse(c, "fmi2SerializeFMUstate", msg);
    pdnn_state_serialize((const SavedState *)FMUstate, (unsigned char *)bytes);
    return fmi2OK;
}

/* Every byte is checked (size, checksum, token, sizes, the model's indices) before the
 * state is accepted; a refused state leaves *FMUstate as it was. */
fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *FMUstate)
{
    SavedState *s, *into;
    char msg[MSG_LEN];
    CHECK_INST("fmi2DeSerializeFMUstate");
    if (!bytes || !FMUstate) return refuse(c, "fmi2DeSerializeFMUstate", "NULL argument");
    into = (SavedState *)*FMUstate; /* reuse a previous state, as fmi2GetFMUstate does */
    if (into && own_state(c, into, msg) != PDNN_OK) return refuse(c, "fmi2DeSerializeFMUstate", msg);
    if (size != pdnn_state_bytes(&c->m)) { /* before allocating: the size may be anything */
        snprintf(msg, MSG_LEN, "size %lu bytes is not that of a state of this FMU (%lu)", (unsigned long)size,
                 (unsigned long)pdnn_state_bytes(&c->m));
        return refuse(c, "fmi2DeSerializeFMUstate", msg);
    }
    s = (SavedState *)mem_alloc(c, pdnn_state_size(&c->m));
    if (!s) return refuse(c, "fmi2DeSerializeFMUstate", "out of memory");
    if (pdnn_state_deserialize((const unsigned char *)bytes, size, s, &c->m, c->token, 2, N_STATES, msg, MSG_LEN)
        != PDNN_OK) {
        mem_free(c, s);
        return refuse(c, "fmi2DeSerializeFMUstate", msg);
    }
    if (into) {
        memcpy(into, s, pdnn_state_size(&c->m));
        mem_free(c, s);
        s = into;
    }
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
