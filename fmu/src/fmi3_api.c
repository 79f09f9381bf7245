/* SPDX-License-Identifier: Apache-2.0 */
/* fmi3_api.c — the FMI 3.0 co-simulation interface of the controller FMU: each function
 * maps onto fmu_model.h (state machine, checks, messages). Types: each variable has its
 * C type (UInt16 counts, UInt32 b_sky, Int32 multipliers, UInt8, Boolean) and mode is an
 * Enumeration (fmi3GetInt64/fmi3SetInt64). No event mode, no FMU state, no model exchange
 * or scheduled execution: those functions log why and return fmi3Error. fmi3Error leaves
 * the instance in the error state (fmu_model.h): only get, reset and free until
 * fmi3Reset.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"
#include "fmu_model.h"

#define FMI3_NAME_MAX 64U

typedef struct {
    fmu_inst_t m;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log_message;
    char name[FMI3_NAME_MAX];              /* instanceName, truncated (for messages) */
} fmi3_inst_t;

#define FMI3_INST(i) ((fmi3_inst_t *)(i))

static void fmi3_log(void *env, bool error, const char *category, const char *message)
{
    const fmi3_inst_t *c = (const fmi3_inst_t *)env;
    if (c->log_message != NULL) {
        char text[600];
        (void)snprintf(text, sizeof text, "%s: %s", c->name, message);
        c->log_message(c->env, error ? fmi3Error : fmi3OK, category, text);
    }
}

static fmi3Status fmi3_status(fmu_status_t st)
{
    return (st == FMU_OK) ? fmi3OK : fmi3Error;
}

const char *fmi3GetVersion(void)
{
    return fmi3Version;
}

static void fmi3_no_instance(fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                             const char *fn, const char *why)
{
    if (log != NULL) {
        char text[300];
        (void)snprintf(text, sizeof text, "%s: %s", fn, why);
        log(env, fmi3Error, "logStatusError", text);
    }
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
                                          fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    fmi3_no_instance(instanceEnvironment, logMessage, "fmi3InstantiateModelExchange",
                     "this FMU is for co-simulation only (fmi3InstantiateCoSimulation)");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName,
                                               fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    fmi3_no_instance(instanceEnvironment, logMessage, "fmi3InstantiateScheduledExecution",
                     "this FMU is for co-simulation only (fmi3InstantiateCoSimulation)");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName,
                                         fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible,
                                         fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    static const char fn[] = "fmi3InstantiateCoSimulation";
    fmi3_inst_t early;
    fmi3_inst_t *c = NULL;
    (void)visible;
    (void)earlyReturnAllowed;             /* a step never returns early */
    (void)requiredIntermediateVariables;  /* there is no intermediate update */
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    memset(&early, 0, sizeof early);
    early.env = instanceEnvironment;
    early.log_message = logMessage;
    (void)snprintf(early.name, sizeof early.name, "%s",
                   (instanceName != NULL) ? instanceName : "(null)");
    if ((instanceName == NULL) || (instanceName[0] == '\0')) {
        (void)fmu_log_error(fmi3_log, &early, fn, "instanceName is NULL or empty");
    } else if (eventModeUsed) {
        (void)fmu_log_error(fmi3_log, &early, fn, "eventModeUsed: this FMU has no event mode "
                                                  "(hasEventMode=\"false\")");
    } else if (fmu_check_token(fn, instantiationToken, fmi3_log, &early) != FMU_OK) {
        /* logged */
    } else if (fmu_check_resources(fn, resourcePath, false, fmi3_log, &early) != FMU_OK) {
        /* logged */
    } else {
        c = (fmi3_inst_t *)calloc(1U, sizeof *c);
        if (c == NULL) {
            (void)fmu_log_error(fmi3_log, &early, fn, "out of memory");
        } else {
            *c = early;
            fmu_init(&c->m, fmi3_log, c, loggingOn);
        }
    }
    return (fmi3Instance)c;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    free(instance);
}

/* Every function below: NULL instance -> fmi3Error (nothing to log to). */
#define FMI3_NEED(i)                   \
    do {                               \
        if ((i) == NULL) {             \
            return fmi3Error;          \
        }                              \
    } while (0)

static fmi3Status fmi3_refuse(fmi3Instance instance, const char *fn, const char *why)
{
    FMI3_NEED(instance);
    return fmi3_status(fmu_refuse(&FMI3_INST(instance)->m, fn, why));
}

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    FMI3_NEED(instance);
    return fmi3_status(fmu_set_debug_logging(&FMI3_INST(instance)->m, "fmi3SetDebugLogging",
                                             loggingOn, nCategories, categories));
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    static const char fn[] = "fmi3EnterInitializationMode";
    fmu_status_t st;
    (void)toleranceDefined;   /* no solver inside: a tolerance means nothing here */
    (void)tolerance;
    (void)stopTimeDefined;    /* runs for any length */
    (void)stopTime;
    FMI3_NEED(instance);
    st = fmu_setup_experiment(&FMI3_INST(instance)->m, fn, startTime);
    if (st == FMU_OK) {
        st = fmu_enter_init(&FMI3_INST(instance)->m, fn);
    }
    return fmi3_status(st);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    FMI3_NEED(instance);
    return fmi3_status(fmu_exit_init(&FMI3_INST(instance)->m, "fmi3ExitInitializationMode"));
}

static const char fmi3_no_events[] = "this FMU has no event mode (hasEventMode=\"false\")";

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    return fmi3_refuse(instance, "fmi3EnterEventMode", fmi3_no_events);
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    FMI3_NEED(instance);
    return fmi3_status(fmu_terminate(&FMI3_INST(instance)->m, "fmi3Terminate"));
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    FMI3_NEED(instance);
    return fmi3_status(fmu_reset(&FMI3_INST(instance)->m, "fmi3Reset"));
}

/* The array arguments of a get or set: every variable is a scalar, so nValues must equal
 * nValueReferences, and both arrays must be there. */
static fmu_status_t fmi3_check_arrays(fmi3Instance instance, const char *fn, const void *vr,
                                      size_t nvr, const void *values, size_t n_values)
{
    fmu_status_t st = FMU_OK;
    if ((nvr > 0U) && ((vr == NULL) || (values == NULL))) {
        st = fmu_refuse(&FMI3_INST(instance)->m, fn, "valueReferences or values is NULL");
    } else if (n_values != nvr) {
        char why[120];
        (void)snprintf(why, sizeof why, "nValues %lu != nValueReferences %lu (every variable "
                                        "is a scalar)", (unsigned long)n_values,
                       (unsigned long)nvr);
        st = fmu_refuse(&FMI3_INST(instance)->m, fn, why);
    } else {
        /* fine */
    }
    return st;
}

/* The integer and Boolean getters and setters; types: the variables each may access. */
#define FMI3_ACCESS(Type, ctype, types)                                                      \
    fmi3Status fmi3Get##Type(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                             size_t nValueReferences, ctype values[], size_t nValues)        \
    {                                                                                        \
        fmu_status_t st;                                                                     \
        size_t i;                                                                            \
        FMI3_NEED(instance);                                                                 \
        st = fmi3_check_arrays(instance, "fmi3Get" #Type, valueReferences, nValueReferences, \
                               values, nValues);                                             \
        for (i = 0U; (i < nValueReferences) && (st == FMU_OK); i++) {                        \
            int64_t v = 0;                                                                   \
            st = fmu_get(&FMI3_INST(instance)->m, "fmi3Get" #Type, valueReferences[i],       \
                         (types), &v);                                                       \
            values[i] = (ctype)v;  /* the variable's own type: exact */                      \
        }                                                                                    \
        return fmi3_status(st);                                                              \
    }                                                                                        \
    fmi3Status fmi3Set##Type(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                             size_t nValueReferences, const ctype values[], size_t nValues)  \
    {                                                                                        \
        fmu_status_t st;                                                                     \
        size_t i;                                                                            \
        FMI3_NEED(instance);                                                                 \
        st = fmi3_check_arrays(instance, "fmi3Set" #Type, valueReferences, nValueReferences, \
                               values, nValues);                                             \
        for (i = 0U; (i < nValueReferences) && (st == FMU_OK); i++) {                        \
            st = fmu_set(&FMI3_INST(instance)->m, "fmi3Set" #Type, valueReferences[i],       \
                         (types), (int64_t)values[i]);                                       \
        }                                                                                    \
        return fmi3_status(st);                                                              \
    }

FMI3_ACCESS(Int8, fmi3Int8, FMU_TYPE_BIT(FMU_T_I8))
FMI3_ACCESS(UInt8, fmi3UInt8, FMU_TYPE_BIT(FMU_T_U8))
FMI3_ACCESS(Int16, fmi3Int16, FMU_TYPE_BIT(FMU_T_I16))
FMI3_ACCESS(UInt16, fmi3UInt16, FMU_TYPE_BIT(FMU_T_U16))
FMI3_ACCESS(Int32, fmi3Int32, FMU_TYPE_BIT(FMU_T_I32))
FMI3_ACCESS(UInt32, fmi3UInt32, FMU_TYPE_BIT(FMU_T_U32))
FMI3_ACCESS(Int64, fmi3Int64, FMU_TYPE_BIT(FMU_T_MODE))   /* the Enumeration "Mode" */
FMI3_ACCESS(Boolean, fmi3Boolean, FMU_TYPE_BIT(FMU_T_BOOL))

/* The types this FMU has no variable of: any value reference is refused (nothing to
 * convert, so no cast of a float or an out-of-range 64-bit value ever happens). */
#define FMI3_NONE(fn, nvr, why) \
    (((nvr) == 0U) ? fmi3OK : fmi3_refuse(instance, (fn), (why)))

static const char fmi3_no_float[] = "this FMU has no floating-point variable (the counts, "
                                    "parameters and outputs are integers)";
static const char fmi3_no_var[] = "this FMU has no variable of this type";

fmi3Status fmi3GetFloat32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float32 values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3GetFloat32", nValueReferences, fmi3_no_float);
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3GetFloat64", nValueReferences, fmi3_no_float);
}

fmi3Status fmi3SetFloat32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float32 values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3SetFloat32", nValueReferences, fmi3_no_float);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3SetFloat64", nValueReferences, fmi3_no_float);
}

fmi3Status fmi3GetUInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3UInt64 values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3GetUInt64", nValueReferences, fmi3_no_var);
}

fmi3Status fmi3SetUInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const fmi3UInt64 values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3SetUInt64", nValueReferences, fmi3_no_var);
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3String values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3GetString", nValueReferences, fmi3_no_var);
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const fmi3String values[], size_t nValues)
{
    (void)valueReferences;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3SetString", nValueReferences, fmi3_no_var);
}

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues)
{
    (void)valueReferences;
    (void)valueSizes;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3GetBinary", nValueReferences, fmi3_no_var);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues)
{
    (void)valueReferences;
    (void)valueSizes;
    (void)values;
    (void)nValues;
    return FMI3_NONE("fmi3SetBinary", nValueReferences, fmi3_no_var);
}

static const char fmi3_no_clock[] = "this FMU has no clock";

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[])
{
    (void)valueReferences;
    (void)values;
    return FMI3_NONE("fmi3GetClock", nValueReferences, fmi3_no_clock);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[])
{
    (void)valueReferences;
    (void)values;
    return FMI3_NONE("fmi3SetClock", nValueReferences, fmi3_no_clock);
}

static const char fmi3_no_deps[] = "no dependency information is provided (the model "
                                   "description lists the outputs' dependencies)";

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    (void)valueReference;
    (void)nDependencies;
    return fmi3_refuse(instance, "fmi3GetNumberOfVariableDependencies", fmi3_no_deps);
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    (void)nDependencies;
    return fmi3_refuse(instance, "fmi3GetVariableDependencies", fmi3_no_deps);
}

static const char fmi3_no_state[] = "this FMU does not support FMU state get/set/serialize "
                                    "(canGetAndSetFMUState=\"false\")";

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    (void)FMUState;
    return fmi3_refuse(instance, "fmi3GetFMUState", fmi3_no_state);
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    (void)FMUState;
    return fmi3_refuse(instance, "fmi3SetFMUState", fmi3_no_state);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    (void)FMUState;
    return fmi3_refuse(instance, "fmi3FreeFMUState", fmi3_no_state);
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size)
{
    (void)FMUState;
    (void)size;
    return fmi3_refuse(instance, "fmi3SerializedFMUStateSize", fmi3_no_state);
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    (void)FMUState;
    (void)serializedState;
    (void)size;
    return fmi3_refuse(instance, "fmi3SerializeFMUState", fmi3_no_state);
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    (void)serializedState;
    (void)size;
    (void)FMUState;
    return fmi3_refuse(instance, "fmi3DeserializeFMUState", fmi3_no_state);
}

static const char fmi3_no_derivatives[] = "this FMU has no floating-point variable, hence no "
                                          "derivatives";

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    return fmi3_refuse(instance, "fmi3GetDirectionalDerivative", fmi3_no_derivatives);
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    return fmi3_refuse(instance, "fmi3GetAdjointDerivative", fmi3_no_derivatives);
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues)
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)orders;
    (void)values;
    (void)nValues;
    return fmi3_refuse(instance, "fmi3GetOutputDerivatives", fmi3_no_derivatives);
}

static const char fmi3_no_structural[] = "this FMU has no structural parameter (no "
                                         "configuration mode)";

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    return fmi3_refuse(instance, "fmi3EnterConfigurationMode", fmi3_no_structural);
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    return fmi3_refuse(instance, "fmi3ExitConfigurationMode", fmi3_no_structural);
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    (void)qualifiers;
    return fmi3_refuse(instance, "fmi3GetIntervalDecimal", fmi3_no_clock);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    (void)qualifiers;
    return fmi3_refuse(instance, "fmi3GetIntervalFraction", fmi3_no_clock);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    return fmi3_refuse(instance, "fmi3GetShiftDecimal", fmi3_no_clock);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    return fmi3_refuse(instance, "fmi3GetShiftFraction", fmi3_no_clock);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    return fmi3_refuse(instance, "fmi3SetIntervalDecimal", fmi3_no_clock);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    return fmi3_refuse(instance, "fmi3SetIntervalFraction", fmi3_no_clock);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    return fmi3_refuse(instance, "fmi3SetShiftDecimal", fmi3_no_clock);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    return fmi3_refuse(instance, "fmi3SetShiftFraction", fmi3_no_clock);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    return fmi3_refuse(instance, "fmi3EvaluateDiscreteStates", fmi3_no_events);
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    (void)discreteStatesNeedUpdate;
    (void)terminateSimulation;
    (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged;
    (void)nextEventTimeDefined;
    (void)nextEventTime;
    return fmi3_refuse(instance, "fmi3UpdateDiscreteStates", fmi3_no_events);
}

static const char fmi3_no_me[] = "this FMU is for co-simulation only (no model exchange)";

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    return fmi3_refuse(instance, "fmi3EnterContinuousTimeMode", fmi3_no_me);
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    return fmi3_refuse(instance, "fmi3CompletedIntegratorStep", fmi3_no_me);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    (void)time;
    return fmi3_refuse(instance, "fmi3SetTime", fmi3_no_me);
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates;
    (void)nContinuousStates;
    return fmi3_refuse(instance, "fmi3SetContinuousStates", fmi3_no_me);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    (void)derivatives;
    (void)nContinuousStates;
    return fmi3_refuse(instance, "fmi3GetContinuousStateDerivatives", fmi3_no_me);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators)
{
    (void)eventIndicators;
    (void)nEventIndicators;
    return fmi3_refuse(instance, "fmi3GetEventIndicators", fmi3_no_me);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates;
    (void)nContinuousStates;
    return fmi3_refuse(instance, "fmi3GetContinuousStates", fmi3_no_me);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates)
{
    (void)nominals;
    (void)nContinuousStates;
    return fmi3_refuse(instance, "fmi3GetNominalsOfContinuousStates", fmi3_no_me);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    (void)nEventIndicators;
    return fmi3_refuse(instance, "fmi3GetNumberOfEventIndicators", fmi3_no_me);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    (void)nContinuousStates;
    return fmi3_refuse(instance, "fmi3GetNumberOfContinuousStates", fmi3_no_me);
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return fmi3_refuse(instance, "fmi3EnterStepMode", fmi3_no_events);
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    static const char fn[] = "fmi3DoStep";
    fmu_status_t st;
    (void)noSetFMUStatePriorToCurrentPoint;   /* no state is kept for a rollback anyway */
    FMI3_NEED(instance);
    if ((eventHandlingNeeded == NULL) || (terminateSimulation == NULL) ||
        (earlyReturn == NULL) || (lastSuccessfulTime == NULL)) {
        st = fmu_refuse(&FMI3_INST(instance)->m, fn, "an output argument (eventHandlingNeeded, "
                        "terminateSimulation, earlyReturn, lastSuccessfulTime) is NULL");
    } else {
        st = fmu_do_step(&FMI3_INST(instance)->m, fn, currentCommunicationPoint,
                         communicationStepSize);
        *eventHandlingNeeded = fmi3False;
        *terminateSimulation = fmi3False;
        *earlyReturn = fmi3False;
        *lastSuccessfulTime = fmu_time_s(&FMI3_INST(instance)->m);
    }
    return fmi3_status(st);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference;
    (void)activationTime;
    return fmi3_refuse(instance, "fmi3ActivateModelPartition",
                       "this FMU is for co-simulation only (no scheduled execution)");
}
