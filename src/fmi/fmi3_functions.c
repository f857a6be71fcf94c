/* Every FMI 3.0 entry point, defined once for all FMUs of the project over the same table of
 * callbacks as the FMI 2.0 ones (fmi_model.h), so both versions run the same core. Here:
 * what FMI 3.0 does differently (instantiation per interface, the experiment given with
 * initialization mode, Boolean as bool, value counts, adjoint derivatives, the functions of
 * features the FMUs declare absent: clocks, configuration mode, event mode in co-simulation,
 * intermediate update, scheduled execution). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi_model.h"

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
    return st3(fmic_set_debug_logging(c, loggingOn, nCategories, categories));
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
    if (!(M->interfaces & want)) {
        fmic_log(b, fmi2Error, FMIC_LOG_ERROR, "%s: %s does not provide %s", fn, M->name,
                 want == FMIC_IF_ME ? "Model Exchange" : "Co-Simulation");
        fmic_instance_delete(b);
        return NULL;
    }
    b->is_me = want == FMIC_IF_ME;
    /* resourcePath is a directory path; the URI parser takes absolute paths as they are */
    if (fmic_check_guid(b, fn, token, M->guid) != 0 || M->instantiate(b, resourcePath) != 0) {
        M->free_instance(b);
        fmic_instance_delete(b);
        return NULL;
    }
    return b;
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

void fmi3FreeInstance(fmi3Instance c)
{
    fmic_base *b = fmic_base_of(c);
    if (!b)
        return;
    M->free_instance(b);
    fmic_instance_delete(b);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    static const char fn[] = "fmi3EnterInitializationMode";
    fmic_base *b = fmic_enter(c, FMIC_MASK_EnterInitializationMode, fn);
    if (!b)
        return fmi3Error;
    if (M->checks_tolerance && toleranceDefined && !(tolerance > 0.0 && isfinite(tolerance)))
        return st3(fmic_error(b, "%s: tolerance %g must be finite and > 0", fn, tolerance));
    if (stopTimeDefined && stopTime == INFINITY)
        stopTimeDefined = fmi3False; /* a host without an end */
    if (fmic_check_experiment(b, fn, startTime, stopTimeDefined, stopTime) != 0)
        return fmi3Error;
    M->setup_experiment(b, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
    b->state = FMIC_INIT_MODE;
    if (M->enter_initialization)
        M->enter_initialization(b);
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_ExitInitializationMode, "fmi3ExitInitializationMode");
    if (!b)
        return fmi3Error;
    char err[2048];
    if (M->exit_initialization(b, err, sizeof err) != 0)
        return st3(fmic_error(b, "fmi3ExitInitializationMode: %s", err));
    /* Model Exchange starts in event mode; co-simulation (no event mode) in step mode */
    b->state = b->is_me ? FMIC_EVENT_MODE : FMIC_STEP_COMPLETE;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_Terminate, "fmi3Terminate");
    if (!b)
        return fmi3Error;
    if (M->terminate)
        M->terminate(b);
    b->state = FMIC_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_Reset, "fmi3Reset");
    if (!b)
        return fmi3Error;
    if (!M->reset)
        return st3(fmic_error(b, "fmi3Reset: not supported"));
    char err[1024];
    if (M->reset(b, err, sizeof err) != 0)
        return st3(fmic_error(b, "fmi3Reset: %s", err));
    b->state = FMIC_INSTANTIATED;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "reset");
    return fmi3OK;
}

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

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Get, "fmi3GetFloat64", vr, nvr, values, nValues);
    return b ? st3(M->get(b, "fmi3GetFloat64", FMIC_REAL, vr, nvr, values)) : fmi3Error;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Set, "fmi3SetFloat64", vr, nvr, values, nValues);
    return b ? st3(M->set(b, "fmi3SetFloat64", FMIC_REAL, vr, nvr, values)) : fmi3Error;
}

fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Int32 values[], size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Get, "fmi3GetInt32", vr, nvr, values, nValues);
    return b ? st3(M->get(b, "fmi3GetInt32", FMIC_INTEGER, vr, nvr, values)) : fmi3Error;
}

fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Int32 values[], size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Set, "fmi3SetInt32", vr, nvr, values, nValues);
    return b ? st3(M->set(b, "fmi3SetInt32", FMIC_INTEGER, vr, nvr, values)) : fmi3Error;
}

fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         fmi3String values[], size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Get, "fmi3GetString", vr, nvr, values, nValues);
    return b ? st3(M->get(b, "fmi3GetString", FMIC_STRING, vr, nvr, values)) : fmi3Error;
}

fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const fmi3String values[], size_t nValues)
{
    fmic_base *b = values_enter(c, FMIC_MASK_Set, "fmi3SetString", vr, nvr, values, nValues);
    return b ? st3(M->set(b, "fmi3SetString", FMIC_STRING, vr, nvr, values)) : fmi3Error;
}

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
    fmic_base *b = fmic_base_of(c);
    return b ? st3(fmic_error(b, "%s: not provided (%s)", fn, why)) : fmi3Error;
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
    fmic_base *b = fmic_enter(c, FMIC_MASK_DoStep, fn);
    if (!b)
        return fmi3Error;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return st3(fmic_error(b, "%s: NULL result pointer", fn));
    double tol;
    if (fmic_do_step_begin(b, fn, currentCommunicationPoint, communicationStepSize, M->time(b),
                           &tol) != 0)
        return fmi3Error;
    fmi2Status s = M->do_step(b, currentCommunicationPoint, communicationStepSize, tol);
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

/* The opening of a Model Exchange function: a valid Model Exchange instance in a state that
 * allows the call. */
static fmic_base *me_enter(fmi3Instance c, unsigned mask, const char *fn)
{
    fmic_base *b = fmic_base_of(c);
    if (!b)
        return NULL;
    if (!b->is_me) {
        fmic_error(b, "%s: this instance was instantiated for co-simulation, not Model "
                   "Exchange", fn);
        return NULL;
    }
    return fmic_allowed(b, mask, fn) ? b : NULL;
}

fmi3Status fmi3EnterEventMode(fmi3Instance c)
{
    fmic_base *b = me_enter(c, FMIC_MASK_EnterEventMode, "fmi3EnterEventMode");
    if (!b)
        return fmi3Error;
    b->state = FMIC_EVENT_MODE;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "event mode at t = %.17g", M->time(b));
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    fmic_base *b = me_enter(c, FMIC_MASK_NewDiscreteStates, "fmi3UpdateDiscreteStates");
    if (!b)
        return fmi3Error;
    fmi2EventInfo info;
    memset(&info, 0, sizeof info);
    M->new_discrete_states(b, &info);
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
    fmic_base *b = me_enter(c, FMIC_MASK_EnterContinuousTimeMode, "fmi3EnterContinuousTimeMode");
    if (!b)
        return fmi3Error;
    b->state = FMIC_CT_MODE;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    fmic_base *b = me_enter(c, FMIC_MASK_CompletedIntegratorStep, "fmi3CompletedIntegratorStep");
    if (!b)
        return fmi3Error;
    if (!enterEventMode || !terminateSimulation)
        return st3(fmic_error(b, "fmi3CompletedIntegratorStep: NULL result pointer"));
    *terminateSimulation = fmi3False;
    *enterEventMode = M->completed_integrator_step(b) != 0;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time)
{
    fmic_base *b = me_enter(c, FMIC_MASK_SetTime, "fmi3SetTime");
    if (!b)
        return fmi3Error;
    if (!isfinite(time))
        return st3(fmic_error(b, "fmi3SetTime: time is not finite"));
    M->set_time(b, time);
    return fmi3OK;
}

/* The size check of the state-vector functions: 0, or -1 (logged, error state). */
static int check_nx(fmic_base *b, const char *fn, const void *x, size_t nx)
{
    if (nx == M->n_states && x)
        return 0;
    fmic_error(b, "%s: %zu values%s, the model has %zu continuous states", fn, nx,
               x ? "" : " (NULL array)", M->n_states);
    return -1;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx)
{
    static const char fn[] = "fmi3SetContinuousStates";
    fmic_base *b = me_enter(c, FMIC_MASK_SetContinuousStates, fn);
    if (!b || check_nx(b, fn, x, nx) != 0)
        return fmi3Error;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i]))
            return st3(fmic_error(b, "%s: state %zu is not finite; nothing was set", fn, i));
    M->set_states(b, x);
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 derivatives[],
                                             size_t nx)
{
    static const char fn[] = "fmi3GetContinuousStateDerivatives";
    fmic_base *b = me_enter(c, FMIC_MASK_GetDerivatives, fn);
    if (!b || check_nx(b, fn, derivatives, nx) != 0)
        return fmi3Error;
    M->get_derivatives(b, derivatives);
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(derivatives[i])) {
            /* outside the model's domain: the host can retry with a smaller step */
            fmic_log(b, fmi2Discard, FMIC_LOG_WARNING, "%s: derivative %zu is not finite at "
                     "t = %.17g", fn, i, M->time(b));
            return fmi3Discard;
        }
    return fmi3OK;
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    fmic_base *b = me_enter(c, FMIC_MASK_GetEventIndicators, "fmi3GetEventIndicators");
    if (!b)
        return fmi3Error;
    if (ni != 0)
        return st3(fmic_error(b, "fmi3GetEventIndicators: %zu requested, the model has none",
                              ni));
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx)
{
    static const char fn[] = "fmi3GetContinuousStates";
    fmic_base *b = me_enter(c, FMIC_MASK_GetContinuousStates, fn);
    if (!b || check_nx(b, fn, x, nx) != 0)
        return fmi3Error;
    return M->get_states(b, x) == 0 ? fmi3OK : fmi3Error;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[], size_t nx)
{
    static const char fn[] = "fmi3GetNominalsOfContinuousStates";
    fmic_base *b = me_enter(c, FMIC_MASK_GetNominalsOfContinuousStates, fn);
    if (!b || check_nx(b, fn, nominals, nx) != 0)
        return fmi3Error;
    for (size_t i = 0; i < nx; i++)
        nominals[i] = 1.0; /* the modelDescription's default nominal: SI units of order 1 */
    return fmi3OK;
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
    if (!M->codec)
        return absent(c, "fmi3GetFMUState", NO_STATES);
    fmi2Status st = fmic_get_fmu_state(c, "fmi3GetFMUState", M->codec, FMUState);
    if (st == fmi2OK && M->state_captured)
        M->state_captured(fmic_base_of(c));
    return st3(st);
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState)
{
    static const char fn[] = "fmi3SetFMUState";
    if (!M->codec)
        return absent(c, fn, NO_STATES);
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi3Error;
    size_t len;
    const void *buf = fmic_state_image(b, M->codec, FMUState, fn, &len);
    if (!buf)
        return fmi3Error;
    char err[1024];
    if (M->set_state(b, buf, len, err, sizeof err) != 0)
        return st3(fmic_error(b, "%s: %s", fn, err));
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "FMU state restored at t = %.17g (%s)", M->time(b),
             fmic_state_name(b->state));
    return fmi3OK;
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
