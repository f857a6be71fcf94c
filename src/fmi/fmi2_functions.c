/* Every FMI 2.0 entry point, defined once for all FMUs of the project over the table of
 * callbacks the FMU being linked supplies (fmi_model.h). Here: handle and state checks (the
 * masks of fmi_common.h), argument checks, the status functions, the FMU-state envelopes
 * and the log lines common to every FMU. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmi_calls.h"

#define M (&fmic_this_model)

/* The version fmi2GetVersion reports: a test FMU builds with another to exercise the check
 * a host makes. */
#ifndef FMIC_FMI_VERSION
#define FMIC_FMI_VERSION fmi2Version
#endif

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return FMIC_FMI_VERSION; }

/* ---- lifecycle ----------------------------------------------------------------------- */

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    (void)visible;
    fmic_base *b = fmic_instance_new(M->instance_size, instanceName, M->name, functions,
                                     loggingOn);
    if (!b)
        return NULL;
    const unsigned want = fmuType == fmi2CoSimulation    ? FMIC_IF_COSIM
                          : fmuType == fmi2ModelExchange ? FMIC_IF_ME
                                                         : 0u;
    if (!want) {
        fmic_log(b, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: unknown fmuType %d",
                 (int)fmuType);
        fmic_instance_delete(b);
        return NULL;
    }
    return fmic_call_instantiate(b, "fmi2Instantiate", want, fmuGUID, fmuResourceLocation)
               ? b
               : NULL;
}

void fmi2FreeInstance(fmi2Component c) { fmic_call_free(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return fmic_set_debug_logging(c, "fmi2SetDebugLogging", loggingOn, nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_SetupExperiment, "fmi2SetupExperiment");
    return b ? fmic_call_experiment(b, "fmi2SetupExperiment", toleranceDefined, tolerance,
                                    startTime, stopTimeDefined, stopTime)
             : fmi2Error;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_EnterInitializationMode, "fmi2EnterInitializationMode");
    if (!b)
        return fmi2Error;
    fmic_call_enter_initialization(b);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    return fmic_call_exit_initialization(c, "fmi2ExitInitializationMode");
}

fmi2Status fmi2Terminate(fmi2Component c) { return fmic_call_terminate(c, "fmi2Terminate"); }

fmi2Status fmi2Reset(fmi2Component c) { return fmic_call_reset(c, "fmi2Reset"); }

/* ---- values -------------------------------------------------------------------------- */

static fmi2Status get(fmi2Component c, const char *fn, fmic_type t, const fmi2ValueReference vr[],
                      size_t nvr, void *value)
{
    fmic_base *b = fmic_enter_vr(c, FMIC_MASK_Get, fn, nvr, vr, value);
    return b ? M->get(b, fn, t, vr, nvr, value) : fmi2Error;
}

static fmi2Status set(fmi2Component c, const char *fn, fmic_type t, const fmi2ValueReference vr[],
                      size_t nvr, const void *value)
{
    fmic_base *b = fmic_enter_vr(c, FMIC_MASK_Set, fn, nvr, vr, value);
    return b ? M->set(b, fn, t, vr, nvr, value) : fmi2Error;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    return get(c, "fmi2GetReal", FMIC_REAL, vr, nvr, value);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    return get(c, "fmi2GetInteger", FMIC_INTEGER, vr, nvr, value);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    return get(c, "fmi2GetBoolean", FMIC_BOOLEAN, vr, nvr, value);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    return get(c, "fmi2GetString", FMIC_STRING, vr, nvr, value);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    return set(c, "fmi2SetReal", FMIC_REAL, vr, nvr, value);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    return set(c, "fmi2SetInteger", FMIC_INTEGER, vr, nvr, value);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    return set(c, "fmi2SetBoolean", FMIC_BOOLEAN, vr, nvr, value);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    return set(c, "fmi2SetString", FMIC_STRING, vr, nvr, value);
}

/* ---- co-simulation ------------------------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    return fmic_call_do_step(c, "fmi2DoStep", currentCommunicationPoint, communicationStepSize);
}

/* steps are synchronous: there is never a step in progress to cancel */
fmi2Status fmi2CancelStep(fmi2Component c) { return fmic_cancel_step(c); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    fmic_base *b = fmic_base_of(c);
    return fmic_get_status(b, s, value, b && b->state == FMIC_STEP_FAILED ? fmi2Discard : fmi2OK);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    fmic_base *b = fmic_base_of(c);
    return fmic_get_real_status(b, s, value, b ? M->last_successful_time(b) : 0.0);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    return fmic_get_integer_status(fmic_base_of(c), s, value);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    /* no FMU of the project asks to end the simulation: the host decides */
    return fmic_get_boolean_status(fmic_base_of(c), s, value);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    return fmic_get_string_status(fmic_base_of(c), s, value);
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_SetRealInputDerivatives,
                              "fmi2SetRealInputDerivatives");
    if (!b)
        return fmi2Error;
    if (nvr > 0 && (!vr || !order || !value))
        return fmic_error(b, "fmi2SetRealInputDerivatives: NULL array");
    if (M->input_derivatives)
        return M->input_derivatives(b, vr, nvr, order, value);
    /* an empty call asks for nothing the FMU lacks */
    if (nvr == 0)
        return fmi2OK;
    return fmic_error(b, "fmi2SetRealInputDerivatives: not supported "
                      "(canInterpolateInputs=\"false\"): inputs are held over a step");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_GetRealOutputDerivatives,
                              "fmi2GetRealOutputDerivatives");
    if (!b)
        return fmi2Error;
    if (b->is_me)
        return fmic_error(b, "fmi2GetRealOutputDerivatives: co-simulation only (this "
                          "instance is Model Exchange)");
    if (nvr > 0 && (!vr || !order || !value))
        return fmic_error(b, "fmi2GetRealOutputDerivatives: NULL array");
    if (!M->output_derivatives)
        return nvr == 0 ? fmi2OK
                        : fmic_error(b, "fmi2GetRealOutputDerivatives: not provided "
                                     "(maxOutputDerivativeOrder=\"0\"; the outputs are held "
                                     "constant)");
    return M->output_derivatives(b, vr, nvr, order, value);
}

/* ---- Model Exchange ------------------------------------------------------------------ */

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    return fmic_call_enter_event_mode(c, "fmi2EnterEventMode");
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    if (!info) {
        fmic_base *b = fmic_base_of(c);
        return b ? fmic_error(b, "fmi2NewDiscreteStates: fmi2EventInfo is NULL") : fmi2Error;
    }
    return fmic_call_new_discrete_states(c, "fmi2NewDiscreteStates", info);
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    return fmic_call_enter_ct_mode(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation) {
        fmic_base *b = fmic_base_of(c);
        return b ? fmic_error(b, "fmi2CompletedIntegratorStep: NULL result pointer") : fmi2Error;
    }
    int enter = 0;
    fmi2Status s = fmic_call_completed_step(c, "fmi2CompletedIntegratorStep", &enter);
    if (s == fmi2OK) {
        *terminateSimulation = fmi2False;
        *enterEventMode = enter ? fmi2True : fmi2False;
    }
    return s;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    return fmic_call_set_time(c, "fmi2SetTime", time);
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    return fmic_call_set_states(c, "fmi2SetContinuousStates", x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    return fmic_call_get_derivatives(c, "fmi2GetDerivatives", derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    return fmic_call_get_event_indicators(c, "fmi2GetEventIndicators", ni);
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    return fmic_call_get_states(c, "fmi2GetContinuousStates", x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    return fmic_call_get_nominals(c, "fmi2GetNominalsOfContinuousStates", x_nominal, nx);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_GetDirectionalDerivative,
                              "fmi2GetDirectionalDerivative");
    if (!b)
        return fmi2Error;
    /* always an error without the capability, even for an empty call: the flag says absent */
    if (!M->directional_derivative)
        return fmic_error(b, "fmi2GetDirectionalDerivative: not provided "
                          "(providesDirectionalDerivative=\"false\")");
    if ((nUnknown && (!vUnknown_ref || !dvUnknown)) || (nKnown && (!vKnown_ref || !dvKnown)))
        return fmic_error(b, "fmi2GetDirectionalDerivative: NULL array");
    char err[512];
    if (M->directional_derivative(b, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown,
                                  dvUnknown, err, sizeof err) != 0)
        return fmic_error(b, "fmi2GetDirectionalDerivative: %s", err);
    return fmi2OK;
}

/* ---- FMU states ---------------------------------------------------------------------- */

#define FMIC_NO_STATES "canGetAndSetFMUstate=\"false\""

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    return fmic_call_get_fmu_state(c, "fmi2GetFMUstate", FMIC_NO_STATES, FMUstate);
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    return fmic_call_set_fmu_state(c, "fmi2SetFMUstate", FMIC_NO_STATES, FMUstate);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    if (!M->codec)
        return fmic_call_absent(c, "fmi2FreeFMUstate", FMIC_NO_STATES);
    return fmic_free_fmu_state(c, "fmi2FreeFMUstate", M->codec, FMUstate);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    if (!M->codec)
        return fmic_call_absent(c, "fmi2SerializedFMUstateSize", FMIC_NO_STATES);
    return fmic_serialized_fmu_state_size(c, "fmi2SerializedFMUstateSize", M->codec, FMUstate, size);
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    if (!M->codec)
        return fmic_call_absent(c, "fmi2SerializeFMUstate", FMIC_NO_STATES);
    return fmic_serialize_fmu_state(c, "fmi2SerializeFMUstate", M->codec, FMUstate, serializedState, size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    if (!M->codec)
        return fmic_call_absent(c, "fmi2DeSerializeFMUstate", FMIC_NO_STATES);
    return fmic_deserialize_fmu_state(c, "fmi2DeSerializeFMUstate", M->codec, serializedState, size, FMUstate);
}
