/* Every FMI 3.0 entry point, defined once for all FMUs of the project over the same table of
 * callbacks as the FMI 2.0 ones (fmi_model.h), so both versions run the same core. Here:
 * what FMI 3.0 does differently (instantiation per interface, the experiment given with
 * initialization mode, Boolean as bool, value counts, adjoint derivatives, the functions of
 * features the FMUs declare absent: clocks, configuration mode, event mode in co-simulation,
 * intermediate update, scheduled execution). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi_calls.h"

#define M (&fmic_this_model)

/* The callbacks take FMI 2.0's value references and integers: the same 32-bit words. */
_Static_assert(sizeof(fmi3ValueReference) == sizeof(fmi2ValueReference), "value reference");
_Static_assert(sizeof(fmi3Int32) == sizeof(fmi2Integer), "Int32");
_Static_assert((int)fmi3Fatal == (int)fmi2Fatal && (int)fmi3Discard == (int)fmi2Discard,
               "status codes");

/* FMI 2.0 and 3.0 statuses share their codes up to fatal (pending is never returned). */
static fmi3Status st3(fmi2Status s) { return (fmi3Status)s; }

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    return st3(fmic_set_debug_logging(c, "fmi3SetDebugLogging", loggingOn, nCategories,
                                      categories));
}

/* ---- lifecycle ----------------------------------------------------------------------- */

/* What both instantiation functions do: a fresh instance of the wanted interface, token and
 * resources checked. NULL (logged when a logger was given) on failure. */
static fmic_base *instantiate(const char *fn, unsigned want, fmi3String instanceName,
                              fmi3String token, fmi3String resourcePath, fmi3Boolean loggingOn,
                              fmi3InstanceEnvironment env, fmi3LogMessageCallback log)
{
    const fmi2CallbackFunctions cb = {.componentEnvironment = env};
    fmic_base *b = fmic_instance_new(M->instance_size, instanceName, M->name, &cb, loggingOn);
    if (!b)
        return NULL;
    b->log3 = log;
    /* resourcePath is a directory path; the URI parser takes absolute paths as they are */
    return fmic_call_instantiate(b, fn, want, token, resourcePath) ? b : NULL;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)visible;
    return instantiate("fmi3InstantiateModelExchange", FMIC_IF_ME, instanceName,
                       instantiationToken, resourcePath, loggingOn, instanceEnvironment,
                       logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)visible;
    (void)earlyReturnAllowed; /* steps never return early: allowing it changes nothing */
    (void)requiredIntermediateVariables;
    (void)intermediateUpdate;
    static const char fn[] = "fmi3InstantiateCoSimulation";
    fmic_base *b = instantiate(fn, FMIC_IF_COSIM, instanceName, instantiationToken,
                               resourcePath, loggingOn, instanceEnvironment, logMessage);
    if (!b)
        return NULL;
    const char *why = eventModeUsed ? "eventModeUsed is true, but hasEventMode=\"false\""
                      : nRequiredIntermediateVariables
                          ? "intermediate variables required, but "
                            "providesIntermediateUpdate=\"false\""
                          : NULL;
    if (why) {
        fmic_log(b, fmi2Error, FMIC_LOG_ERROR, "%s: %s", fn, why);
        M->free_instance(b);
        fmic_instance_delete(b);
        return NULL;
    }
    return b;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible;
    (void)loggingOn, (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, fmic_log_category_name(FMIC_LOG_ERROR),
                   "fmi3InstantiateScheduledExecution: this FMU provides Co-Simulation and "
                   "Model Exchange only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance c) { fmic_call_free(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    static const char fn[] = "fmi3EnterInitializationMode";
    fmic_base *b = fmic_enter(c, FMIC_MASK_EnterInitializationMode, fn);
    if (!b || fmic_call_experiment(b, fn, toleranceDefined, tolerance, startTime,
                                   stopTimeDefined, stopTime) != fmi2OK)
        return fmi3Error;
    fmic_call_enter_initialization(b);
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c)
{
    /* co-simulation has no event mode here: it goes to step mode */
    return st3(fmic_call_exit_initialization(c, "fmi3ExitInitializationMode"));
}

fmi3Status fmi3Terminate(fmi3Instance c) { return st3(fmic_call_terminate(c, "fmi3Terminate")); }

fmi3Status fmi3Reset(fmi3Instance c) { return st3(fmic_call_reset(c, "fmi3Reset")); }

/* ---- values -------------------------------------------------------------------------- */

/* The opening of a Get/Set: valid instance, legal state, arrays, and one value per value
 * reference (every variable is a scalar). */
static fmic_base *values_enter(fmi3Instance c, unsigned mask, const char *fn,
                               const fmi3ValueReference vr[], size_t nvr, const void *values,
                               size_t nValues)
{
    fmic_base *b = fmic_enter_vr(c, mask, fn, nvr, vr, values);
    if (b && nValues != nvr) {
        fmic_error(b, "%s: %zu values for %zu value references (every variable of this FMU "
                   "is a scalar)", fn, nValues, nvr);
        return NULL;
    }
    return b;
}

/* Get and Set of the types the callbacks take as they are (Float64, Int32, String). */
static fmi3Status get3(fmi3Instance c, const char *fn, fmic_type t, const fmi3ValueReference vr[],
                       size_t nvr, void *values, size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Get, fn, vr, nvr, values, nValues);
    return b ? st3(M->get(b, fn, t, vr, nvr, values)) : fmi3Error;
}

static fmi3Status set3(fmi3Instance c, const char *fn, fmic_type t, const fmi3ValueReference vr[],
                       size_t nvr, const void *values, size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Set, fn, vr, nvr, values, nValues);
    return b ? st3(M->set(b, fn, t, vr, nvr, values)) : fmi3Error;
}

#define GETSET(T, N, FT)                                                                    \
    fmi3Status fmi3Get##N(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,       \
                          T values[], size_t nValues)                                       \
    {                                                                                       \
        return get3(c, "fmi3Get" #N, FT, vr, nvr, values, nValues);                         \
    }                                                                                       \
    fmi3Status fmi3Set##N(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,       \
                          const T values[], size_t nValues)                                 \
    {                                                                                       \
        return set3(c, "fmi3Set" #N, FT, vr, nvr, values, nValues);                         \
    }
GETSET(fmi3Float64, Float64, FMIC_REAL)
GETSET(fmi3Int32, Int32, FMIC_INTEGER)
GETSET(fmi3String, String, FMIC_STRING)
#undef GETSET

/* Booleans: the callbacks read and write FMI 2.0's int, FMI 3.0 passes bool. A buffer of
 * ints for n values (small on the stack, else malloc'ed into *heap), or NULL. */
#define BOOL_STACK 64
static fmi2Boolean *bool_buffer(fmic_base *b, const char *fn, size_t n,
                                fmi2Boolean stack[BOOL_STACK], fmi2Boolean **heap)
{
    *heap = NULL;
    if (n <= BOOL_STACK)
        return stack;
    *heap = malloc(n * sizeof **heap);
    if (!*heap)
        fmic_error(b, "%s: out of memory", fn);
    return *heap;
}

fmi3Status fmi3GetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Boolean values[], size_t nValues)
{
    static const char fn[] = "fmi3GetBoolean";
    fmic_base *b = values_enter(c, FMIC_MASK_Get, fn, vr, nvr, values, nValues);
    fmi2Boolean stack[BOOL_STACK], *heap, *v;
    if (!b || !(v = bool_buffer(b, fn, nvr, stack, &heap)))
        return fmi3Error;
    fmi2Status s = M->get(b, fn, FMIC_BOOLEAN, vr, nvr, v);
    if (s <= fmi2Warning)
        for (size_t i = 0; i < nvr; i++)
            values[i] = v[i] != fmi2False;
    free(heap);
    return st3(s);
}

fmi3Status fmi3SetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues)
{
    static const char fn[] = "fmi3SetBoolean";
    fmic_base *b = values_enter(c, FMIC_MASK_Set, fn, vr, nvr, values, nValues);
    fmi2Boolean stack[BOOL_STACK], *heap, *v;
    if (!b || !(v = bool_buffer(b, fn, nvr, stack, &heap)))
        return fmi3Error;
    for (size_t i = 0; i < nvr; i++)
        v[i] = values[i] ? fmi2True : fmi2False;
    fmi2Status s = M->set(b, fn, FMIC_BOOLEAN, vr, nvr, v);
    free(heap);
    return st3(s);
}

/* A type the FMU has no variable of: an empty call is fine, any value reference unknown. */
static fmi3Status no_such_type(fmi3Instance c, unsigned mask, const char *fn,
                               const fmi3ValueReference vr[], size_t nvr, const void *values)
{
    fmic_base *b = fmic_enter_vr(c, mask, fn, nvr, vr, values);
    if (!b)
        return fmi3Error;
    if (nvr == 0)
        return fmi3OK;
    return st3(fmic_error(b, "%s: value reference %u is not a variable of this type (the FMU "
                          "has Float64, Int32, Boolean and String variables only)", fn, vr[0]));
}

#define NO_SUCH_TYPE(T, N)                                                                  \
    fmi3Status fmi3Get##N(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,       \
                          T values[], size_t nValues)                                       \
    {                                                                                       \
        (void)nValues;                                                                      \
        return no_such_type(c, FMIC_MASK_Get, "fmi3Get" #N, vr, nvr, values);               \
    }                                                                                       \
    fmi3Status fmi3Set##N(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,       \
                          const T values[], size_t nValues)                                 \
    {                                                                                       \
        (void)nValues;                                                                      \
        return no_such_type(c, FMIC_MASK_Set, "fmi3Set" #N, vr, nvr, values);               \
    }
NO_SUCH_TYPE(fmi3Float32, Float32)
NO_SUCH_TYPE(fmi3Int8, Int8)
NO_SUCH_TYPE(fmi3UInt8, UInt8)
NO_SUCH_TYPE(fmi3Int16, Int16)
NO_SUCH_TYPE(fmi3UInt16, UInt16)
NO_SUCH_TYPE(fmi3UInt32, UInt32)
NO_SUCH_TYPE(fmi3Int64, Int64)
NO_SUCH_TYPE(fmi3UInt64, UInt64)
#undef NO_SUCH_TYPE

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)nValues;
    return no_such_type(c, FMIC_MASK_Get, "fmi3GetBinary", vr, nvr, values);
}

fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)nValues;
    return no_such_type(c, FMIC_MASK_Set, "fmi3SetBinary", vr, nvr, values);
}

fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Clock values[])
{
    return no_such_type(c, FMIC_MASK_Get, "fmi3GetClock", vr, nvr, values);
}

fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Clock values[])
{
    return no_such_type(c, FMIC_MASK_Set, "fmi3SetClock", vr, nvr, values);
}

/* ---- features declared absent -------------------------------------------------------- */

/* An error on a valid instance, saying what the modelDescription declares. */
static fmi3Status absent(fmi3Instance c, const char *fn, const char *why)
{
    return st3(fmic_call_absent(c, fn, why));
}

#define NO_DEPS "the dependencies are in modelDescription.xml: every variable is a scalar"
#define NO_CLOCKS "the FMU has no clocks"

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference vr,
                                               size_t *nDependencies)
{
    (void)vr, (void)nDependencies;
    return absent(c, "fmi3GetNumberOfVariableDependencies", NO_DEPS);
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent, (void)elementIndicesOfDependent, (void)independents;
    (void)elementIndicesOfIndependents, (void)dependencyKinds, (void)nDependencies;
    return absent(c, "fmi3GetVariableDependencies", NO_DEPS);
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance c)
{
    return absent(c, "fmi3EnterConfigurationMode", "the FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance c)
{
    return absent(c, "fmi3ExitConfigurationMode", "the FMU has no structural parameters");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)intervals, (void)qualifiers;
    return absent(c, "fmi3GetIntervalDecimal", NO_CLOCKS);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers;
    return absent(c, "fmi3GetIntervalFraction", NO_CLOCKS);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                               fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    return absent(c, "fmi3GetShiftDecimal", NO_CLOCKS);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return absent(c, "fmi3GetShiftFraction", NO_CLOCKS);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[])
{
    (void)vr, (void)nvr, (void)intervals;
    return absent(c, "fmi3SetIntervalDecimal", NO_CLOCKS);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return absent(c, "fmi3SetIntervalFraction", NO_CLOCKS);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    return absent(c, "fmi3SetShiftDecimal", NO_CLOCKS);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return absent(c, "fmi3SetShiftFraction", NO_CLOCKS);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference, (void)activationTime;
    return absent(c, "fmi3ActivateModelPartition", "no Scheduled Execution");
}

fmi3Status fmi3EnterStepMode(fmi3Instance c)
{
    /* co-simulation goes from initialization straight to step mode: never in event mode */
    return absent(c, "fmi3EnterStepMode", "hasEventMode=\"false\"");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c)
{
    /* no clocks, no discrete states: nothing to evaluate */
    return fmic_base_of(c) ? fmi3OK : fmi3Error;
}

/* ---- co-simulation ------------------------------------------------------------------- */

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    static const char fn[] = "fmi3DoStep";
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        fmic_base *b = fmic_base_of(c);
        return b ? st3(fmic_error(b, "%s: NULL result pointer", fn)) : fmi3Error;
    }
    fmi2Status s = fmic_call_do_step(c, fn, currentCommunicationPoint, communicationStepSize);
    if (s == fmi2Error)
        return fmi3Error;
    fmic_base *b = fmic_base_of(c);
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False; /* after a discard the host may restore a state */
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = M->last_successful_time(b);
    return st3(s);
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    static const char fn[] = "fmi3GetOutputDerivatives";
    fmic_base *b = fmic_enter(c, FMIC_MASK_GetRealOutputDerivatives, fn);
    if (!b)
        return fmi3Error;
    if (b->is_me)
        return st3(fmic_error(b, "%s: co-simulation only (this instance is Model Exchange)", fn));
    if (nvr > 0 && (!vr || !orders || !values))
        return st3(fmic_error(b, "%s: NULL array", fn));
    if (nValues != nvr)
        return st3(fmic_error(b, "%s: %zu values for %zu value references", fn, nValues, nvr));
    if (!M->output_derivatives)
        return nvr == 0 ? fmi3OK
                        : st3(fmic_error(b, "%s: not provided (maxOutputDerivativeOrder=\"0\")",
                                         fn));
    return st3(M->output_derivatives(b, vr, nvr, orders, values));
}

/* ---- Model Exchange ------------------------------------------------------------------ */

fmi3Status fmi3EnterEventMode(fmi3Instance c)
{
    return st3(fmic_call_enter_event_mode(c, "fmi3EnterEventMode"));
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    fmi2EventInfo info;
    if (fmic_call_new_discrete_states(c, "fmi3UpdateDiscreteStates", &info) != fmi2OK)
        return fmi3Error;
    /* the standard lets a host pass NULL for what it does not want to know */
    if (discreteStatesNeedUpdate)
        *discreteStatesNeedUpdate = info.newDiscreteStatesNeeded != fmi2False;
    if (terminateSimulation)
        *terminateSimulation = info.terminateSimulation != fmi2False;
    if (nominalsOfContinuousStatesChanged)
        *nominalsOfContinuousStatesChanged = info.nominalsOfContinuousStatesChanged != fmi2False;
    if (valuesOfContinuousStatesChanged)
        *valuesOfContinuousStatesChanged = info.valuesOfContinuousStatesChanged != fmi2False;
    if (nextEventTimeDefined)
        *nextEventTimeDefined = info.nextEventTimeDefined != fmi2False;
    if (nextEventTime)
        *nextEventTime = info.nextEventTime;
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c)
{
    return st3(fmic_call_enter_ct_mode(c, "fmi3EnterContinuousTimeMode"));
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation) {
        fmic_base *b = fmic_base_of(c);
        return b ? st3(fmic_error(b, "fmi3CompletedIntegratorStep: NULL result pointer"))
                 : fmi3Error;
    }
    int enter = 0;
    fmi2Status s = fmic_call_completed_step(c, "fmi3CompletedIntegratorStep", &enter);
    if (s == fmi2OK) {
        *terminateSimulation = fmi3False;
        *enterEventMode = enter != 0;
    }
    return st3(s);
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time)
{
    return st3(fmic_call_set_time(c, "fmi3SetTime", time));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx)
{
    return st3(fmic_call_set_states(c, "fmi3SetContinuousStates", x, nx));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 derivatives[],
                                             size_t nx)
{
    return st3(fmic_call_get_derivatives(c, "fmi3GetContinuousStateDerivatives", derivatives,
                                         nx));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    return st3(fmic_call_get_event_indicators(c, "fmi3GetEventIndicators", ni));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx)
{
    return st3(fmic_call_get_states(c, "fmi3GetContinuousStates", x, nx));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[], size_t nx)
{
    return st3(fmic_call_get_nominals(c, "fmi3GetNominalsOfContinuousStates", nominals, nx));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *nEventIndicators)
{
    fmic_base *b = fmic_enter(c, FMIC_ANY_LIVE, "fmi3GetNumberOfEventIndicators");
    if (!b)
        return fmi3Error;
    if (!nEventIndicators)
        return st3(fmic_error(b, "fmi3GetNumberOfEventIndicators: NULL result pointer"));
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *nContinuousStates)
{
    fmic_base *b = fmic_enter(c, FMIC_ANY_LIVE, "fmi3GetNumberOfContinuousStates");
    if (!b)
        return fmi3Error;
    if (!nContinuousStates)
        return st3(fmic_error(b, "fmi3GetNumberOfContinuousStates: NULL result pointer"));
    *nContinuousStates = M->n_states;
    return fmi3OK;
}

/* ---- directional and adjoint derivatives --------------------------------------------- */

/* The opening of both derivative functions: the capability, the arrays, and seed and
 * sensitivity as long as the variables they belong to (every variable is a scalar). */
static fmic_base *derivative_enter(fmi3Instance c, const char *fn,
                                   const fmi3ValueReference unknowns[], size_t nu,
                                   const fmi3ValueReference knowns[], size_t nk,
                                   const double seed[], size_t nseed, size_t nseed_want,
                                   const double sens[], size_t nsens, size_t nsens_want)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_GetDirectionalDerivative, fn);
    if (!b)
        return NULL;
    if (!M->directional_derivative)
        fmic_error(b, "%s: not provided (providesDirectionalDerivatives=\"false\")", fn);
    else if ((nu && !unknowns) || (nk && !knowns) || (nseed && !seed) || (nsens && !sens))
        fmic_error(b, "%s: NULL array", fn);
    else if (nseed != nseed_want || nsens != nsens_want)
        fmic_error(b, "%s: %zu seeds and %zu sensitivities for %zu unknowns and %zu knowns",
                   fn, nseed, nsens, nu, nk);
    else
        return b;
    return NULL;
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity)
{
    static const char fn[] = "fmi3GetDirectionalDerivative";
    fmic_base *b = derivative_enter(c, fn, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed,
                                    nKnowns, sensitivity, nSensitivity, nUnknowns);
    if (!b)
        return fmi3Error;
    char err[512];
    if (M->directional_derivative(b, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity,
                                  err, sizeof err) != 0)
        return st3(fmic_error(b, "%s: %s", fn, err));
    return fmi3OK;
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity)
{
    static const char fn[] = "fmi3GetAdjointDerivative";
    fmic_base *b = derivative_enter(c, fn, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed,
                                    nUnknowns, sensitivity, nSensitivity, nKnowns);
    if (!b)
        return fmi3Error;
    /* seed^T J, one column of J (one known) at a time */
    double *col = malloc((nUnknowns ? nUnknowns : 1) * sizeof *col);
    if (!col)
        return st3(fmic_error(b, "%s: out of memory", fn));
    const double one = 1.0;
    char err[512];
    for (size_t j = 0; j < nKnowns; j++) {
        if (M->directional_derivative(b, unknowns, nUnknowns, knowns + j, 1, &one, col, err,
                                      sizeof err) != 0) {
            free(col);
            return st3(fmic_error(b, "%s: %s", fn, err));
        }
        double s = 0.0;
        for (size_t i = 0; i < nUnknowns; i++)
            s += seed[i] * col[i];
        sensitivity[j] = s;
    }
    free(col);
    return fmi3OK;
}

/* ---- FMU states ---------------------------------------------------------------------- */

#define NO_STATES "canGetAndSetFMUState=\"false\""

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *FMUState)
{
    return st3(fmic_call_get_fmu_state(c, "fmi3GetFMUState", NO_STATES, FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState)
{
    return st3(fmic_call_set_fmu_state(c, "fmi3SetFMUState", NO_STATES, FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *FMUState)
{
    if (!M->codec)
        return absent(c, "fmi3FreeFMUState", NO_STATES);
    return st3(fmic_free_fmu_state(c, "fmi3FreeFMUState", M->codec, FMUState));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState FMUState, size_t *size)
{
    if (!M->codec)
        return absent(c, "fmi3SerializedFMUStateSize", NO_STATES);
    return st3(fmic_serialized_fmu_state_size(c, "fmi3SerializedFMUStateSize", M->codec,
                                              FMUState, size));
}

fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    if (!M->codec)
        return absent(c, "fmi3SerializeFMUState", NO_STATES);
    return st3(fmic_serialize_fmu_state(c, "fmi3SerializeFMUState", M->codec, FMUState,
                                        (fmi2Byte *)serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    if (!M->codec)
        return absent(c, "fmi3DeserializeFMUState", NO_STATES);
    return st3(fmic_deserialize_fmu_state(c, "fmi3DeserializeFMUState", M->codec,
                                          (const fmi2Byte *)serializedState, size, FMUState));
}
