/* FMI 3.0 co-simulation layer over the PDNN circuit core (model.h).  Thin: state machine,
 * array value references, status and logging; every computation is in model.c, and the
 * semantics are those of fmi2.c (see docs/fmu.md).
 *
 * Arrays: M (k x k, row-major), p, lo, hi and d (k) are one variable each.  A get/set call
 * passes nValues = the total number of scalar values of all the references, in order. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "model.h"
#include "board.h"

typedef enum { S_INSTANTIATED, S_INIT, S_STEP, S_TERMINATED, S_ERROR } InstState;

typedef struct {
    PdnnBoard b;
    PdnnModel m;
    InstState state;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback logger;
    int log_all;
    char token[PDNN_TOKEN_MAX]; /* the GUID / instantiationToken it was instantiated with */
} Instance;

typedef PdnnState SavedState; /* model.h: header (token, sizes), the model's scalars and arrays; serialized
                               * with a checksum */

#define N_STATES ((int)S_ERROR + 1)
#define MSG_LEN 512

static void logmsg(const Instance *c, fmi3Status st, const char *cat, const char *fmt, ...)
{
    char buf[MSG_LEN];
    va_list ap;
    if (!c || !c->logger) return;
    if (st == fmi3OK && !c->log_all) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof(buf), fmt, ap);
    va_end(ap);
    c->logger(c->env, st, cat, buf); /* FMI 3 loggers take the message as is (no format) */
}

/* an error of the simulation (bad input, parameter, step): the instance goes to the error state */
static fmi3Status fail(Instance *c, const char *fn, const char *msg)
{
    logmsg(c, fmi3Error, "logStatusError", "%s: %s", fn, msg);
    c->state = S_ERROR;
    return fmi3Error;
}

/* a usage error (wrong state, bad reference or size): reported, the instance stays usable */
static fmi3Status refuse(const Instance *c, const char *fn, const char *msg)
{
    logmsg(c, fmi3Error, "logStatusError", "%s: %s", fn, msg);
    return fmi3Error;
}

#define CHECK_INST(fn)                                  \
    Instance *c = (Instance *)instance;                 \
    if (!c) return fmi3Error;                           \
    (void)fn

/* this FMU's state (a pointer handed out by fmi3GetFMUState / fmi3DeserializeFMUState);
 * PDNN_OK or PDNN_ERROR with a message */
static int own_state(const Instance *c, const SavedState *s, char *msg)
{
    if (!s) {
        snprintf(msg, MSG_LEN, "NULL FMU state");
        return PDNN_ERROR;
    }
    return pdnn_state_check_header(s, &c->m, c->token, 3, N_STATES, msg, MSG_LEN);
}

/* ------------------------------------------------------------------ common */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    size_t i;
    CHECK_INST("fmi3SetDebugLogging");
    c->log_all = loggingOn ? 1 : 0;
    for (i = 0; i < nCategories; i++)
        if (categories && categories[i] && strcmp(categories[i], "logAll") != 0
            && strcmp(categories[i], "logStatusError") != 0)
            return refuse(c, "fmi3SetDebugLogging", "unknown log category");
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "fmi3InstantiateModelExchange: only co-simulation is supported");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    Instance *c = (Instance *)calloc(1, sizeof(Instance));
    char msg[MSG_LEN];
    uint32_t crc = 0;
    (void)instanceName; (void)visible; (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables; (void)intermediateUpdate;
    if (!c) {
        if (logMessage)
            logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                       "fmi3InstantiateCoSimulation: out of memory");
        return NULL;
    }
    c->env = instanceEnvironment;
    c->logger = logMessage;
    c->log_all = 1;
    if (pdnn_token_check(instantiationToken, &crc, msg, MSG_LEN) != PDNN_OK) {
        logmsg(c, fmi3Error, "logStatusError", "fmi3InstantiateCoSimulation: instantiationToken: %s", msg);
        free(c);
        return NULL;
    }
    snprintf(c->token, sizeof(c->token), "%s", instantiationToken);
    if (eventModeUsed) {
        logmsg(c, fmi3Error, "logStatusError",
               "fmi3InstantiateCoSimulation: event mode is not supported (hasEventMode=false)");
        free(c);
        return NULL;
    }
    if (nRequiredIntermediateVariables) {
        logmsg(c, fmi3Error, "logStatusError",
               "fmi3InstantiateCoSimulation: intermediate update is not supported (providesIntermediateUpdate=false)");
        free(c);
        return NULL;
    }
    /* the board (sizes, structure, draws, start values), then the model's arrays on the heap */
    if (pdnn_board_load(&c->b, resourcePath, 0, crc, msg, MSG_LEN) != PDNN_OK
        || pdnn_model_init(&c->m, &c->b, msg, MSG_LEN) != PDNN_OK) {
        logmsg(c, fmi3Error, "logStatusError", "fmi3InstantiateCoSimulation: %s", msg);
        pdnn_board_free(&c->b);
        free(c);
        return NULL;
    }
    c->log_all = loggingOn ? 1 : 0;
    c->state = S_INSTANTIATED;
    return c;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "fmi3InstantiateScheduledExecution: only co-simulation is supported");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    Instance *c = (Instance *)instance;
    if (!c) return;
    pdnn_model_free(&c->m);
    pdnn_board_free(&c->b);
    free(c);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    CHECK_INST("fmi3EnterInitializationMode");
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (c->state != S_INSTANTIATED) return refuse(c, "fmi3EnterInitializationMode", "wrong state");
    if (!isfinite(startTime)) return refuse(c, "fmi3EnterInitializationMode", "startTime is not finite");
    c->m.t = startTime;
    c->state = S_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    char msg[MSG_LEN];
    CHECK_INST("fmi3ExitInitializationMode");
    if (c->state != S_INIT) return refuse(c, "fmi3ExitInitializationMode", "not in initialization mode");
    if (pdnn_check_parameters(&c->m, msg, MSG_LEN) != PDNN_OK) return fail(c, "fmi3ExitInitializationMode", msg);
    c->state = S_STEP;
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    CHECK_INST("fmi3EnterEventMode");
    return refuse(c, "fmi3EnterEventMode", "event mode is not supported (hasEventMode=false)");
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    CHECK_INST("fmi3Terminate");
    if (c->state != S_STEP && c->state != S_ERROR) return refuse(c, "fmi3Terminate", "wrong state");
    c->state = S_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    CHECK_INST("fmi3Reset");
    pdnn_defaults(&c->m);
    c->state = S_INSTANTIATED;
    return fmi3OK;
}

/* ------------------------------------------------------------- get and set */
/* number of scalar values of a Float64 variable, 0 if vr is not one */
static size_t float64_size(const Instance *c, fmi3ValueReference vr)
{
    if (vr == VR3_M) return (size_t)c->m.k * (size_t)c->m.k;
    if (vr >= VR3_P && vr <= VR3_D) return (size_t)c->m.k;
    if (vr == VR3_TIME || vr == VR3_RESIDUAL || vr == VR3_SETTLE_TIME || vr == VR3_RATE) return 1;
    if (vr >= VR3_PAR && vr < VR3_PAR + P_NPAR) return 1;
    return 0;
}

/* flat input index (model.h) of element j of the input array vr */
static unsigned input_index(const Instance *c, fmi3ValueReference vr, size_t j)
{
    const int k = c->m.k;
    switch (vr) {
    case VR3_M: return VR_M(k) + (unsigned)j;
    case VR3_P: return VR_P(k) + (unsigned)j;
    case VR3_LO: return VR_LO(k) + (unsigned)j;
    default: return VR_HI(k) + (unsigned)j;
    }
}

/* sum of the sizes of the references, or 0 with a message for an unknown one */
static size_t total_size(const Instance *c, const fmi3ValueReference vr[], size_t nvr,
                         size_t (*size)(const Instance *, fmi3ValueReference))
{
    size_t i, n = 0, s;
    for (i = 0; i < nvr; i++) {
        s = size(c, vr[i]);
        if (!s) return 0;
        n += s;
    }
    return n;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues)
{
    size_t i, j, pos = 0;
    CHECK_INST("fmi3GetFloat64");
    if (nvr && (!vr || !values)) return refuse(c, "fmi3GetFloat64", "NULL argument");
    if (nvr && !total_size(c, vr, nvr, float64_size)) return refuse(c, "fmi3GetFloat64", "unknown Float64 value reference");
    if (total_size(c, vr, nvr, float64_size) != nValues)
        return refuse(c, "fmi3GetFloat64", "nValues does not match the sizes of the variables");
    for (i = 0; i < nvr; i++) {
        const PdnnModel *m = &c->m;
        fmi3ValueReference r = vr[i];
        switch (r) {
        case VR3_TIME: values[pos++] = m->t; break;
        case VR3_M: case VR3_P: case VR3_LO: case VR3_HI:
            for (j = 0; j < float64_size(c, r); j++) values[pos++] = pdnn_get_input(m, input_index(c, r, j));
            break;
        case VR3_D:
            for (j = 0; j < (size_t)m->k; j++) values[pos++] = pdnn_output_d(m, (int)j);
            break;
        case VR3_RESIDUAL: values[pos++] = pdnn_residual(m); break;
        case VR3_SETTLE_TIME: values[pos++] = pdnn_settle_time(m); break;
        case VR3_RATE: values[pos++] = pdnn_convergence_rate(m); break;
        default: values[pos++] = m->par[r - VR3_PAR];
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    size_t i, j, pos = 0;
    char msg[MSG_LEN];
    CHECK_INST("fmi3SetFloat64");
    if (nvr && (!vr || !values)) return refuse(c, "fmi3SetFloat64", "NULL argument");
    if (c->state == S_ERROR || c->state == S_TERMINATED)
        return refuse(c, "fmi3SetFloat64", "not allowed after an error or fmi3Terminate (call fmi3Reset)");
    for (i = 0; i < nvr; i++) {
        fmi3ValueReference r = vr[i];
        int input = r >= VR3_M && r <= VR3_HI, par = r >= VR3_PAR && r < VR3_PAR + P_NPAR;
        if (!input && !par) return refuse(c, "fmi3SetFloat64", "value reference is not an input or parameter");
        if (par && c->state != S_INSTANTIATED && c->state != S_INIT)
            return refuse(c, "fmi3SetFloat64", "parameters are fixed: set them before fmi3ExitInitializationMode");
    }
    if (total_size(c, vr, nvr, float64_size) != nValues)
        return refuse(c, "fmi3SetFloat64", "nValues does not match the sizes of the variables");
    for (i = 0; i < nvr; i++) {
        fmi3ValueReference r = vr[i];
        if (r <= VR3_HI) {
            for (j = 0; j < float64_size(c, r); j++)
                if (pdnn_set_input(&c->m, input_index(c, r, j), values[pos++], msg, MSG_LEN) != PDNN_OK)
                    return fail(c, "fmi3SetFloat64", msg);
        } else if (pdnn_set_parameter(&c->m, (int)(r - VR3_PAR), values[pos++], msg, MSG_LEN) != PDNN_OK) {
            return fail(c, "fmi3SetFloat64", msg);
        }
    }
    return fmi3OK;
}

static size_t int32_size(const Instance *c, fmi3ValueReference vr)
{
    (void)c;
    return (vr == VR3_MAX_STEPS || vr == VR3_SEED || vr == VR3_KCONST || vr == VR3_NCONST) ? 1 : 0;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[],
                        size_t nValues)
{
    size_t i;
    CHECK_INST("fmi3GetInt32");
    if (nvr && (!vr || !values)) return refuse(c, "fmi3GetInt32", "NULL argument");
    if (nValues != nvr) return refuse(c, "fmi3GetInt32", "nValues does not match the sizes of the variables");
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR3_MAX_STEPS: values[i] = c->m.max_steps; break;
        case VR3_SEED: values[i] = c->b.seed; break;
        case VR3_KCONST: values[i] = c->m.k; break;
        case VR3_NCONST: values[i] = c->m.n; break;
        default: return refuse(c, "fmi3GetInt32", "unknown Int32 value reference");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues)
{
    size_t i;
    CHECK_INST("fmi3SetInt32");
    if (nvr && (!vr || !values)) return refuse(c, "fmi3SetInt32", "NULL argument");
    if (nValues != nvr || total_size(c, vr, nvr, int32_size) != nvr)
        return refuse(c, "fmi3SetInt32", "unknown Int32 value reference or wrong nValues");
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR3_MAX_STEPS) return refuse(c, "fmi3SetInt32", "only max_steps can be set");
        if (c->state != S_INSTANTIATED && c->state != S_INIT)
            return refuse(c, "fmi3SetInt32", "max_steps is fixed: set it before fmi3ExitInitializationMode");
        c->m.max_steps = values[i];
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int64 values[],
                        size_t nValues)
{
    size_t i;
    CHECK_INST("fmi3GetInt64");
    if (nvr && (!vr || !values)) return refuse(c, "fmi3GetInt64", "NULL argument");
    if (nValues != nvr) return refuse(c, "fmi3GetInt64", "nValues does not match the sizes of the variables");
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR3_STEPS) return refuse(c, "fmi3GetInt64", "unknown Int64 value reference");
        values[i] = (fmi3Int64)c->m.steps;
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Boolean values[],
                          size_t nValues)
{
    size_t i;
    CHECK_INST("fmi3GetBoolean");
    if (nvr && (!vr || !values)) return refuse(c, "fmi3GetBoolean", "NULL argument");
    if (nValues != nvr) return refuse(c, "fmi3GetBoolean", "nValues does not match the sizes of the variables");
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR3_SETTLED) return refuse(c, "fmi3GetBoolean", "unknown Boolean value reference");
        values[i] = (c->m.started && c->m.settled) ? fmi3True : fmi3False;
    }
    return fmi3OK;
}

/* the types the model has no variables of: any non-empty call is refused */
#define NO_VARIABLES(GET, SET, T)                                                                          \
    fmi3Status GET(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, T values[], size_t nv) \
    {                                                                                                      \
        CHECK_INST(#GET);                                                                                  \
        (void)vr; (void)values; (void)nv;                                                                  \
        return nvr ? refuse(c, #GET, "the model has no variables of this type") : fmi3OK;                 \
    }                                                                                                      \
    fmi3Status SET(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const T values[],      \
                   size_t nv)                                                                              \
    {                                                                                                      \
        CHECK_INST(#SET);                                                                                  \
        (void)vr; (void)values; (void)nv;                                                                  \
        return nvr ? refuse(c, #SET, "the model has no settable variables of this type") : fmi3OK;        \
    }

NO_VARIABLES(fmi3GetFloat32, fmi3SetFloat32, fmi3Float32)
NO_VARIABLES(fmi3GetInt8, fmi3SetInt8, fmi3Int8)
NO_VARIABLES(fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8)
NO_VARIABLES(fmi3GetInt16, fmi3SetInt16, fmi3Int16)
NO_VARIABLES(fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16)
NO_VARIABLES(fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32)
NO_VARIABLES(fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64)
NO_VARIABLES(fmi3GetString, fmi3SetString, fmi3String)

fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int64 values[],
                        size_t nValues)
{
    CHECK_INST("fmi3SetInt64");
    (void)vr; (void)values; (void)nValues;
    return nvr ? refuse(c, "fmi3SetInt64", "steps is not settable") : fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues)
{
    CHECK_INST("fmi3SetBoolean");
    (void)vr; (void)values; (void)nValues;
    return nvr ? refuse(c, "fmi3SetBoolean", "the model has no settable Boolean variables") : fmi3OK;
}

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues)
{
    CHECK_INST("fmi3GetBinary");
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    return nvr ? refuse(c, "fmi3GetBinary", "the model has no Binary variables") : fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues)
{
    CHECK_INST("fmi3SetBinary");
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    return nvr ? refuse(c, "fmi3SetBinary", "the model has no Binary variables") : fmi3OK;
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
{
    CHECK_INST("fmi3GetClock");
    (void)vr; (void)values;
    return nvr ? refuse(c, "fmi3GetClock", "the model has no clocks") : fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[])
{
    CHECK_INST("fmi3SetClock");
    (void)vr; (void)values;
    return nvr ? refuse(c, "fmi3SetClock", "the model has no clocks") : fmi3OK;
}

/* ---------------------------------------------------- variable dependencies */
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    CHECK_INST("fmi3GetNumberOfVariableDependencies");
    (void)valueReference; (void)nDependencies;
    return refuse(c, "fmi3GetNumberOfVariableDependencies", "not provided (providesPerElementDependencies=false)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    CHECK_INST("fmi3GetVariableDependencies");
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    return refuse(c, "fmi3GetVariableDependencies", "not provided (providesPerElementDependencies=false)");
}

/* -------------------------------------------------------------- FMU state */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    SavedState *s;
    char msg[MSG_LEN];
    CHECK_INST("fmi3GetFMUState");
    if (!FMUState) return refuse(c, "fmi3GetFMUState", "NULL argument");
    s = (SavedState *)*FMUState;
    if (!s) {
        s = (SavedState *)calloc(1, pdnn_state_size(&c->m));
        if (!s) return refuse(c, "fmi3GetFMUState", "out of memory");
    } else if (own_state(c, s, msg) != PDNN_OK) { /* overwritten only if it is one of ours */
        return refuse(c, "fmi3GetFMUState", msg);
    }
    pdnn_state_save(s, &c->m, c->token, 3, (int)c->state);
    *FMUState = s;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    const SavedState *s = (const SavedState *)FMUState;
    char msg[MSG_LEN];
    CHECK_INST("fmi3SetFMUState");
    if (own_state(c, s, msg) != PDNN_OK) return refuse(c, "fmi3SetFMUState", msg);
    pdnn_state_restore(&c->m, s);
    c->state = (InstState)s->h.fmi_state;
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    CHECK_INST("fmi3FreeFMUState");
    if (!FMUState) return fmi3OK;
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    CHECK_INST("fmi3SerializedFMUStateSize");
    (void)FMUState;
    if (!size) return refuse(c, "fmi3SerializedFMUStateSize", "NULL argument");
    *size = pdnn_state_bytes(&c->m);
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size)
{
    char msg[MSG_LEN];
    CHECK_INST("fmi3SerializeFMUState");
    if (!serializedState || size < pdnn_state_bytes(&c->m)) return refuse(c, "fmi3SerializeFMUState", "bad argument");
    if (own_state(c, (const SavedState *)FMUState, msg) != PDNN_OK) return refuse(c, "fmi3SerializeFMUState", msg);
    pdnn_state_serialize((const SavedState *)FMUState, (unsigned char *)serializedState);
    return fmi3OK;
}

/* Every byte is checked (size, checksum, token, sizes, the model's indices) before the
 * state is accepted; a refused state leaves *FMUState as it was. */
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState)
{
    SavedState *s, *into;
    char msg[MSG_LEN];
    CHECK_INST("fmi3DeserializeFMUState");
    if (!serializedState || !FMUState) return refuse(c, "fmi3DeserializeFMUState", "NULL argument");
    into = (SavedState *)*FMUState; /* reuse a previous state, as fmi3GetFMUState does */
    if (into && own_state(c, into, msg) != PDNN_OK) return refuse(c, "fmi3DeserializeFMUState", msg);
    if (size != pdnn_state_bytes(&c->m)) { /* before allocating: the size may be anything */
        snprintf(msg, MSG_LEN, "size %lu bytes is not that of a state of this FMU (%lu)", (unsigned long)size,
                 (unsigned long)pdnn_state_bytes(&c->m));
        return refuse(c, "fmi3DeserializeFMUState", msg);
    }
    s = (SavedState *)calloc(1, pdnn_state_size(&c->m));
    if (!s) return refuse(c, "fmi3DeserializeFMUState", "out of memory");
    if (pdnn_state_deserialize((const unsigned char *)serializedState, size, s, &c->m, c->token, 3, N_STATES, msg,
                               MSG_LEN) != PDNN_OK) {
        free(s);
        return refuse(c, "fmi3DeserializeFMUState", msg);
    }
    if (into) {
        memcpy(into, s, pdnn_state_size(&c->m));
        free(s);
        s = into;
    }
    *FMUState = s;
    return fmi3OK;
}

/* ---------------------------------------------------------- not provided */
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    CHECK_INST("fmi3GetDirectionalDerivative");
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return refuse(c, "fmi3GetDirectionalDerivative", "not provided (providesDirectionalDerivatives=false)");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    CHECK_INST("fmi3GetAdjointDerivative");
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return refuse(c, "fmi3GetAdjointDerivative", "not provided (providesAdjointDerivatives=false)");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    CHECK_INST("fmi3EnterConfigurationMode");
    return refuse(c, "fmi3EnterConfigurationMode", "the model has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    CHECK_INST("fmi3ExitConfigurationMode");
    return refuse(c, "fmi3ExitConfigurationMode", "the model has no structural parameters");
}

#define NO_CLOCKS(fn) return refuse(c, fn, "the model has no clocks")

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{
    CHECK_INST("fmi3GetIntervalDecimal");
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    NO_CLOCKS("fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
{
    CHECK_INST("fmi3GetIntervalFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    NO_CLOCKS("fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[])
{
    CHECK_INST("fmi3GetShiftDecimal");
    (void)vr; (void)nvr; (void)shifts;
    NO_CLOCKS("fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    CHECK_INST("fmi3GetShiftFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    NO_CLOCKS("fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[])
{
    CHECK_INST("fmi3SetIntervalDecimal");
    (void)vr; (void)nvr; (void)intervals;
    NO_CLOCKS("fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    CHECK_INST("fmi3SetIntervalFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    NO_CLOCKS("fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[])
{
    CHECK_INST("fmi3SetShiftDecimal");
    (void)vr; (void)nvr; (void)shifts;
    NO_CLOCKS("fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    CHECK_INST("fmi3SetShiftFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    NO_CLOCKS("fmi3SetShiftFraction");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    CHECK_INST("fmi3EvaluateDiscreteStates");
    return refuse(c, "fmi3EvaluateDiscreteStates", "not provided (providesEvaluateDiscreteStates=false)");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    CHECK_INST("fmi3UpdateDiscreteStates");
    (void)discreteStatesNeedUpdate; (void)terminateSimulation; (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged; (void)nextEventTimeDefined; (void)nextEventTime;
    return refuse(c, "fmi3UpdateDiscreteStates", "event mode is not supported (hasEventMode=false)");
}

/* Model Exchange: not an interface of this FMU */
#define NOT_ME(fn) return refuse(c, fn, "Model Exchange is not supported")

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    CHECK_INST("fmi3EnterContinuousTimeMode");
    NOT_ME("fmi3EnterContinuousTimeMode");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    CHECK_INST("fmi3CompletedIntegratorStep");
    (void)noSetFMUStatePriorToCurrentPoint; (void)enterEventMode; (void)terminateSimulation;
    NOT_ME("fmi3CompletedIntegratorStep");
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    CHECK_INST("fmi3SetTime");
    (void)time;
    NOT_ME("fmi3SetTime");
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx)
{
    CHECK_INST("fmi3SetContinuousStates");
    (void)x; (void)nx;
    NOT_ME("fmi3SetContinuousStates");
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[], size_t nx)
{
    CHECK_INST("fmi3GetContinuousStateDerivatives");
    (void)derivatives; (void)nx;
    NOT_ME("fmi3GetContinuousStateDerivatives");
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t ni)
{
    CHECK_INST("fmi3GetEventIndicators");
    (void)eventIndicators; (void)ni;
    NOT_ME("fmi3GetEventIndicators");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx)
{
    CHECK_INST("fmi3GetContinuousStates");
    (void)x; (void)nx;
    NOT_ME("fmi3GetContinuousStates");
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nx)
{
    CHECK_INST("fmi3GetNominalsOfContinuousStates");
    (void)nominals; (void)nx;
    NOT_ME("fmi3GetNominalsOfContinuousStates");
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    CHECK_INST("fmi3GetNumberOfEventIndicators");
    (void)nEventIndicators;
    NOT_ME("fmi3GetNumberOfEventIndicators");
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    CHECK_INST("fmi3GetNumberOfContinuousStates");
    (void)nContinuousStates;
    NOT_ME("fmi3GetNumberOfContinuousStates");
}

/* ---------------------------------------------------------- co-simulation */
fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    CHECK_INST("fmi3EnterStepMode");
    return refuse(c, "fmi3EnterStepMode", "event mode is not supported: fmi3ExitInitializationMode enters step mode");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues)
{
    CHECK_INST("fmi3GetOutputDerivatives");
    (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues;
    return refuse(c, "fmi3GetOutputDerivatives", "not supported (maxOutputDerivativeOrder=0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime)
{
    char msg[MSG_LEN];
    fmi3Status st = fmi3OK;
    CHECK_INST("fmi3DoStep");
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return refuse(c, "fmi3DoStep", "NULL argument");
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = c->m.t;
    if (c->state != S_STEP) return refuse(c, "fmi3DoStep", "not in step mode (after an error: fmi3Reset)");
    if (pdnn_check_step(&c->m, currentCommunicationPoint, communicationStepSize, msg, MSG_LEN) != PDNN_OK)
        return fail(c, "fmi3DoStep", msg);
    c->m.t = currentCommunicationPoint;
    if (pdnn_do_step(&c->m, communicationStepSize, msg, MSG_LEN) != PDNN_OK) st = fail(c, "fmi3DoStep", msg);
    *lastSuccessfulTime = c->m.t;
    return st;
}

/* Scheduled Execution: not an interface of this FMU */
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    CHECK_INST("fmi3ActivateModelPartition");
    (void)clockReference; (void)activationTime;
    return refuse(c, "fmi3ActivateModelPartition", "Scheduled Execution is not supported");
}
