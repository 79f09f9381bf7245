/* SPDX-License-Identifier: Apache-2.0 */
/* fmi2_api.c — the FMI 2.0 co-simulation interface of the controller FMU: each function
 * maps onto fmu_model.h (state machine, checks, messages). Types: Integer for every
 * integer variable (the counts, the parameters, the outputs; diag_control_step is a
 * uint32_t and wraps to negative after 2^31 control steps, 124 days), Enumeration for
 * mode, Boolean for the flags. fmi2Error leaves the instance in the error state
 * (fmu_model.h): only get, reset and free are accepted until fmi2Reset.
 */
#include <stdio.h>
#include <string.h>
#include "fmi2Functions.h"
#include "fmu_model.h"

#define FMI2_NAME_MAX 64U

typedef struct {
    fmu_inst_t m;
    fmi2CallbackFunctions cb;              /* the importer's, copied at instantiate */
    char name[FMI2_NAME_MAX];              /* instanceName, truncated               */
} fmi2_inst_t;

static const uint32_t fmi2_integer_types =
    FMU_TYPE_BIT(FMU_T_U8) | FMU_TYPE_BIT(FMU_T_U16) | FMU_TYPE_BIT(FMU_T_U32) |
    FMU_TYPE_BIT(FMU_T_I8) | FMU_TYPE_BIT(FMU_T_I16) | FMU_TYPE_BIT(FMU_T_I32) |
    FMU_TYPE_BIT(FMU_T_MODE);
static const uint32_t fmi2_boolean_types = FMU_TYPE_BIT(FMU_T_BOOL);

/* The model's messages carry no '%' (fmu_model.c blanks them): safe as a format. */
static void fmi2_log(void *env, bool error, const char *category, const char *message)
{
    const fmi2_inst_t *c = (const fmi2_inst_t *)env;
    if (c->cb.logger != NULL) {
        c->cb.logger(c->cb.componentEnvironment, c->name, error ? fmi2Error : fmi2OK,
                     category, message);
    }
}

static fmi2Status fmi2_status(fmu_status_t st)
{
    return (st == FMU_OK) ? fmi2OK : fmi2Error;
}

const char *fmi2GetTypesPlatform(void)
{
    return fmi2TypesPlatform;
}

const char *fmi2GetVersion(void)
{
    return fmi2Version;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                              fmi2String fmuGUID, fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    static const char fn[] = "fmi2Instantiate";
    fmi2_inst_t early;
    fmi2_inst_t *c = NULL;
    (void)visible;
    if ((functions == NULL) || (functions->allocateMemory == NULL) ||
        (functions->freeMemory == NULL)) {
        return NULL;   /* no logger and no memory: nothing can be reported */
    }
    memset(&early, 0, sizeof early);
    early.cb = *functions;
    (void)snprintf(early.name, sizeof early.name, "%s",
                   (instanceName != NULL) ? instanceName : "(null)");
    if ((instanceName == NULL) || (instanceName[0] == '\0')) {
        (void)fmu_log_error(fmi2_log, &early, fn, "instanceName is NULL or empty");
    } else if (fmuType != fmi2CoSimulation) {
        (void)fmu_log_error(fmi2_log, &early, fn,
                            "this FMU is for co-simulation only (fmuType fmi2CoSimulation)");
    } else if (fmu_check_token(fn, fmuGUID, fmi2_log, &early) != FMU_OK) {
        /* logged */
    } else if (fmu_check_resources(fn, fmuResourceLocation, true, fmi2_log, &early) !=
               FMU_OK) {
        /* logged */
    } else {
        c = (fmi2_inst_t *)functions->allocateMemory(1U, sizeof *c);
        if (c == NULL) {
            (void)fmu_log_error(fmi2_log, &early, fn, "allocateMemory returned NULL");
        } else {
            *c = early;
            fmu_init(&c->m, fmi2_log, c, loggingOn != fmi2False);
        }
    }
    return (fmi2Component)c;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmi2_inst_t *inst = (fmi2_inst_t *)c;
    if (inst != NULL) {
        inst->cb.freeMemory(inst);
    }
}

/* Every function below: NULL component -> fmi2Error (nothing to log to). */
#define FMI2_INST(c) ((fmi2_inst_t *)(c))
#define FMI2_NEED(c)                   \
    do {                               \
        if ((c) == NULL) {             \
            return fmi2Error;          \
        }                              \
    } while (0)

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    FMI2_NEED(c);
    return fmi2_status(fmu_set_debug_logging(&FMI2_INST(c)->m, "fmi2SetDebugLogging",
                                             loggingOn != fmi2False, nCategories, categories));
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)toleranceDefined;   /* no solver inside: a tolerance means nothing here */
    (void)tolerance;
    (void)stopTimeDefined;    /* runs for any length */
    (void)stopTime;
    FMI2_NEED(c);
    return fmi2_status(fmu_setup_experiment(&FMI2_INST(c)->m, "fmi2SetupExperiment",
                                            startTime));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    FMI2_NEED(c);
    return fmi2_status(fmu_enter_init(&FMI2_INST(c)->m, "fmi2EnterInitializationMode"));
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    FMI2_NEED(c);
    return fmi2_status(fmu_exit_init(&FMI2_INST(c)->m, "fmi2ExitInitializationMode"));
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    FMI2_NEED(c);
    return fmi2_status(fmu_terminate(&FMI2_INST(c)->m, "fmi2Terminate"));
}

fmi2Status fmi2Reset(fmi2Component c)
{
    FMI2_NEED(c);
    return fmi2_status(fmu_reset(&FMI2_INST(c)->m, "fmi2Reset"));
}

static fmi2Status fmi2_refuse(fmi2Component c, const char *fn, const char *why)
{
    FMI2_NEED(c);
    return fmi2_status(fmu_refuse(&FMI2_INST(c)->m, fn, why));
}

static const char fmi2_no_real[] = "this FMU has no Real variable (every variable is an "
                                   "Integer, an Enumeration or a Boolean)";
static const char fmi2_no_string[] = "this FMU has no String variable";

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    (void)vr;
    (void)value;
    return (nvr == 0U) ? fmi2OK : fmi2_refuse(c, "fmi2GetReal", fmi2_no_real);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    (void)vr;
    (void)value;
    return (nvr == 0U) ? fmi2OK : fmi2_refuse(c, "fmi2SetReal", fmi2_no_real);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    (void)vr;
    (void)value;
    return (nvr == 0U) ? fmi2OK : fmi2_refuse(c, "fmi2GetString", fmi2_no_string);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    (void)vr;
    (void)value;
    return (nvr == 0U) ? fmi2OK : fmi2_refuse(c, "fmi2SetString", fmi2_no_string);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    fmu_status_t st = FMU_OK;
    size_t i;
    FMI2_NEED(c);
    if ((nvr > 0U) && ((vr == NULL) || (value == NULL))) {
        return fmi2_refuse(c, "fmi2GetInteger", "vr or value is NULL");
    }
    for (i = 0U; (i < nvr) && (st == FMU_OK); i++) {
        int64_t v = 0;
        st = fmu_get(&FMI2_INST(c)->m, "fmi2GetInteger", vr[i], fmi2_integer_types, &v);
        /* every variable fits in 32 bits; a uint32_t above INT32_MAX wraps (see top) */
        value[i] = (fmi2Integer)(int32_t)(uint32_t)(v & 0xFFFFFFFF);
    }
    return fmi2_status(st);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    fmu_status_t st = FMU_OK;
    size_t i;
    FMI2_NEED(c);
    if ((nvr > 0U) && ((vr == NULL) || (value == NULL))) {
        return fmi2_refuse(c, "fmi2SetInteger", "vr or value is NULL");
    }
    for (i = 0U; (i < nvr) && (st == FMU_OK); i++) {
        st = fmu_set(&FMI2_INST(c)->m, "fmi2SetInteger", vr[i], fmi2_integer_types,
                     (int64_t)value[i]);
    }
    return fmi2_status(st);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    fmu_status_t st = FMU_OK;
    size_t i;
    FMI2_NEED(c);
    if ((nvr > 0U) && ((vr == NULL) || (value == NULL))) {
        return fmi2_refuse(c, "fmi2GetBoolean", "vr or value is NULL");
    }
    for (i = 0U; (i < nvr) && (st == FMU_OK); i++) {
        int64_t v = 0;
        st = fmu_get(&FMI2_INST(c)->m, "fmi2GetBoolean", vr[i], fmi2_boolean_types, &v);
        value[i] = (v != 0) ? fmi2True : fmi2False;
    }
    return fmi2_status(st);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    fmu_status_t st = FMU_OK;
    size_t i;
    FMI2_NEED(c);
    if ((nvr > 0U) && ((vr == NULL) || (value == NULL))) {
        return fmi2_refuse(c, "fmi2SetBoolean", "vr or value is NULL");
    }
    for (i = 0U; (i < nvr) && (st == FMU_OK); i++) {
        st = fmu_set(&FMI2_INST(c)->m, "fmi2SetBoolean", vr[i], fmi2_boolean_types,
                     (value[i] != fmi2False) ? 1 : 0);
    }
    return fmi2_status(st);
}

static const char fmi2_no_state[] = "this FMU does not support FMU state get/set/serialize "
                                    "(canGetAndSetFMUstate=\"false\")";

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    (void)FMUstate;
    return fmi2_refuse(c, "fmi2GetFMUstate", fmi2_no_state);
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    (void)FMUstate;
    return fmi2_refuse(c, "fmi2SetFMUstate", fmi2_no_state);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    (void)FMUstate;
    return fmi2_refuse(c, "fmi2FreeFMUstate", fmi2_no_state);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    (void)FMUstate;
    (void)size;
    return fmi2_refuse(c, "fmi2SerializedFMUstateSize", fmi2_no_state);
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    (void)FMUstate;
    (void)serializedState;
    (void)size;
    return fmi2_refuse(c, "fmi2SerializeFMUstate", fmi2_no_state);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate)
{
    (void)serializedState;
    (void)size;
    (void)FMUstate;
    return fmi2_refuse(c, "fmi2DeSerializeFMUstate", fmi2_no_state);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    return fmi2_refuse(c, "fmi2GetDirectionalDerivative",
                       "this FMU has no Real variable, hence no directional derivative");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return fmi2_refuse(c, "fmi2SetRealInputDerivatives", fmi2_no_real);
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return fmi2_refuse(c, "fmi2GetRealOutputDerivatives", fmi2_no_real);
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;   /* no state is kept for a rollback anyway */
    FMI2_NEED(c);
    return fmi2_status(fmu_do_step(&FMI2_INST(c)->m, "fmi2DoStep", currentCommunicationPoint,
                                   communicationStepSize));
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return fmi2_refuse(c, "fmi2CancelStep",
                       "fmi2DoStep never returns fmi2Pending here: there is nothing to cancel");
}

/* The status functions are for an asynchronous or discarded step, which this FMU never
 * has: they answer what is known (terminated: never; last successful time: the end of the
 * last step) and fmi2Discard for the rest, without entering the error state. */
static fmi2Status fmi2_no_status(fmi2Component c, const char *why)
{
    (void)why;   /* names the case for the reader; a discard here is not worth a log line */
    FMI2_NEED(c);
    return fmi2Discard;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s;
    (void)value;
    return fmi2_no_status(c, "fmi2GetStatus: no asynchronous step, no status to report");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    FMI2_NEED(c);
    if ((s == fmi2LastSuccessfulTime) && (value != NULL)) {
        *value = fmu_time_s(&FMI2_INST(c)->m);
        return fmi2OK;
    }
    return fmi2_no_status(c, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is known");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s;
    (void)value;
    return fmi2_no_status(c, "fmi2GetIntegerStatus: no integer status is defined");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    FMI2_NEED(c);
    if ((s == fmi2Terminated) && (value != NULL)) {
        *value = fmi2False;   /* the FMU never asks to end the simulation */
        return fmi2OK;
    }
    return fmi2_no_status(c, "fmi2GetBooleanStatus: only fmi2Terminated is known");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s;
    (void)value;
    return fmi2_no_status(c, "fmi2GetStringStatus: no asynchronous step, no status to report");
}
