/* Every FMI 2.0 entry point, defined once for all FMUs of the project over the table of
 * callbacks the FMU being linked supplies (fmi_model.h). Here: handle and state checks (the
 * masks of fmi_common.h), argument checks, the status functions, the FMU-state envelopes
 * and the log lines common to every FMU. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmi_model.h"

#define M (&fmic_this_model)

/* The version fmi2GetVersion reports: a test FMU builds with another to exercise the check
 * a host makes. */
#ifndef FMIC_FMI_VERSION
#define FMIC_FMI_VERSION fmi2Version
#endif

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return FMIC_FMI_VERSION; }

/* A function the FMU's capability flags say it lacks: an error on a valid instance. */
static fmi2Status absent(fmi2Component c, const char *fn, const char *flag)
{
    fmic_base *b = fmic_base_of(c);
    return b ? fmic_error(b, "%s: not supported (%s)", fn, flag) : fmi2Error;
}

/* ---- lifecycle ----------------------------------------------------------------------- */

static const char *interfaces_name(unsigned i)
{
    return i == (FMIC_IF_COSIM | FMIC_IF_ME) ? "fmi2ModelExchange and fmi2CoSimulation"
           : i == FMIC_IF_ME                 ? "fmi2ModelExchange"
                                             : "fmi2CoSimulation";
}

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
        fmic_log(b, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: unknown fmuType %d (%s "
                 "supports %s)", (int)fmuType, M->name, interfaces_name(M->interfaces));
        fmic_instance_delete(b);
        return NULL;
    }
    if (!(M->interfaces & want)) {
        fmic_log(b, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: %s supports %s only (fmuType %d)",
                 M->name, interfaces_name(M->interfaces), (int)fmuType);
        fmic_instance_delete(b);
        return NULL;
    }
    b->is_me = want == FMIC_IF_ME;
    if (fmic_check_guid(b, "fmi2Instantiate", fmuGUID, M->guid) != 0 ||
        M->instantiate(b, fmuResourceLocation) != 0) {
        M->free_instance(b);
        fmic_instance_delete(b);
        return NULL;
    }
    return b;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmic_base *b = fmic_base_of(c);
    if (!b)
        return;
    M->free_instance(b);
    fmic_instance_delete(b); /* with the FMU states the host did not free */
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return fmic_set_debug_logging(c, loggingOn, nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_SetupExperiment, "fmi2SetupExperiment");
    if (!b)
        return fmi2Error;
    if (M->checks_tolerance && toleranceDefined && !(tolerance > 0.0 && isfinite(tolerance)))
        return fmic_error(b, "fmi2SetupExperiment: tolerance %g must be finite and > 0",
                          tolerance);
    if (stopTimeDefined && stopTime == INFINITY)
        stopTimeDefined = fmi2False; /* a host without an end (Simulink's stop time "inf") */
    if (fmic_check_experiment(b, "fmi2SetupExperiment", startTime, stopTimeDefined,
                              stopTime) != 0)
        return fmi2Error;
    M->setup_experiment(b, toleranceDefined != 0, tolerance, startTime, stopTimeDefined != 0,
                        stopTime);
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    fmic_base *b = fmic_enter_initialization_mode(c);
    if (!b)
        return fmi2Error;
    if (M->enter_initialization)
        M->enter_initialization(b);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_ExitInitializationMode, "fmi2ExitInitializationMode");
    if (!b)
        return fmi2Error;
    char err[2048];
    if (M->exit_initialization(b, err, sizeof err) != 0)
        return fmic_error(b, "fmi2ExitInitializationMode: %s", err);
    /* Model Exchange starts in event mode: the host integrates */
    b->state = b->is_me ? FMIC_EVENT_MODE : FMIC_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_Terminate, "fmi2Terminate");
    if (!b)
        return fmi2Error;
    if (M->terminate)
        M->terminate(b);
    b->state = FMIC_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_Reset, "fmi2Reset");
    if (!b)
        return fmi2Error;
    if (!M->reset)
        return fmic_error(b, "fmi2Reset: not supported");
    char err[1024];
    if (M->reset(b, err, sizeof err) != 0)
        return fmic_error(b, "fmi2Reset: %s", err);
    b->state = FMIC_INSTANTIATED;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "reset");
    return fmi2OK;
}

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
    fmic_base *b = fmic_enter(c, FMIC_MASK_DoStep, "fmi2DoStep");
    if (!b)
        return fmi2Error;
    double tol;
    if (fmic_do_step_begin(b, "fmi2DoStep", currentCommunicationPoint, communicationStepSize,
                           M->time(b), &tol) != 0)
        return fmi2Error;
    return M->do_step(b, currentCommunicationPoint, communicationStepSize, tol);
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

/* The opening of a Model Exchange function: a valid instance of that kind, in a state that
 * allows the call. */
static fmic_base *me_enter(fmi2Component c, unsigned mask, const char *fn)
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

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    fmic_base *b = me_enter(c, FMIC_MASK_EnterEventMode, "fmi2EnterEventMode");
    if (!b)
        return fmi2Error;
    b->state = FMIC_EVENT_MODE;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "event mode at t = %.17g", M->time(b));
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    fmic_base *b = me_enter(c, FMIC_MASK_NewDiscreteStates, "fmi2NewDiscreteStates");
    if (!b)
        return fmi2Error;
    if (!info)
        return fmic_error(b, "fmi2NewDiscreteStates: fmi2EventInfo is NULL");
    memset(info, 0, sizeof *info);
    M->new_discrete_states(b, info);
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    fmic_base *b = me_enter(c, FMIC_MASK_EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode");
    if (!b)
        return fmi2Error;
    b->state = FMIC_CT_MODE;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    fmic_base *b = me_enter(c, FMIC_MASK_CompletedIntegratorStep, "fmi2CompletedIntegratorStep");
    if (!b)
        return fmi2Error;
    if (!enterEventMode || !terminateSimulation)
        return fmic_error(b, "fmi2CompletedIntegratorStep: NULL result pointer");
    *terminateSimulation = fmi2False;
    *enterEventMode = M->completed_integrator_step(b) ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    fmic_base *b = me_enter(c, FMIC_MASK_SetTime, "fmi2SetTime");
    if (!b)
        return fmi2Error;
    if (!isfinite(time))
        return fmic_error(b, "fmi2SetTime: time is not finite");
    M->set_time(b, time);
    return fmi2OK;
}

/* The size check of the state-vector functions: 0, or -1 (logged, error state). */
static int check_nx(fmic_base *b, const char *fn, const char *what, const void *x, size_t nx)
{
    if (nx == M->n_states && x)
        return 0;
    fmic_error(b, "%s: %zu %s%s, the model has %zu", fn, nx, what, x ? "" : " (NULL array)",
               M->n_states);
    return -1;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    fmic_base *b = me_enter(c, FMIC_MASK_SetContinuousStates, "fmi2SetContinuousStates");
    if (!b || check_nx(b, "fmi2SetContinuousStates", "states", x, nx) != 0)
        return fmi2Error;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i]))
            return fmic_error(b, "fmi2SetContinuousStates: state %zu is not finite; "
                              "nothing was set", i);
    M->set_states(b, x);
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    fmic_base *b = me_enter(c, FMIC_MASK_GetDerivatives, "fmi2GetDerivatives");
    if (!b || check_nx(b, "fmi2GetDerivatives", "derivatives", derivatives, nx) != 0)
        return fmi2Error;
    M->get_derivatives(b, derivatives);
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(derivatives[i])) {
            /* outside the model's domain: the host can retry with a smaller step */
            fmic_log(b, fmi2Discard, FMIC_LOG_WARNING,
                     "fmi2GetDerivatives: derivative %zu is not finite at t = %.17g", i,
                     M->time(b));
            return fmi2Discard;
        }
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    fmic_base *b = me_enter(c, FMIC_MASK_GetEventIndicators, "fmi2GetEventIndicators");
    if (!b)
        return fmi2Error;
    if (ni != 0)
        return fmic_error(b, "fmi2GetEventIndicators: %zu requested, the model has none "
                          "(numberOfEventIndicators=\"0\")", ni);
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    fmic_base *b = me_enter(c, FMIC_MASK_GetContinuousStates, "fmi2GetContinuousStates");
    if (!b || check_nx(b, "fmi2GetContinuousStates", "states", x, nx) != 0)
        return fmi2Error;
    return M->get_states(b, x) == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    fmic_base *b = me_enter(c, FMIC_MASK_GetNominalsOfContinuousStates,
                            "fmi2GetNominalsOfContinuousStates");
    if (!b || check_nx(b, "fmi2GetNominalsOfContinuousStates", "states", x_nominal, nx) != 0)
        return fmi2Error;
    for (size_t i = 0; i < nx; i++)
        x_nominal[i] = 1.0; /* the modelDescription's default nominal: SI units of order 1 */
    return fmi2OK;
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
    if (!M->codec)
        return absent(c, "fmi2GetFMUstate", FMIC_NO_STATES);
    fmi2Status st = fmic_get_fmu_state(c, "fmi2GetFMUstate", M->codec, FMUstate);
    if (st == fmi2OK && M->state_captured)
        M->state_captured(fmic_base_of(c));
    return st;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    if (!M->codec)
        return absent(c, "fmi2SetFMUstate", FMIC_NO_STATES);
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, "fmi2SetFMUstate");
    if (!b)
        return fmi2Error;
    size_t len;
    const void *buf = fmic_state_image(b, M->codec, FMUstate, "fmi2SetFMUstate", &len);
    if (!buf)
        return fmi2Error;
    char err[1024];
    if (M->set_state(b, buf, len, err, sizeof err) != 0)
        return fmic_error(b, "fmi2SetFMUstate: %s", err);
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "FMU state restored at t = %.17g (%s)", M->time(b),
             fmic_state_name(b->state));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    if (!M->codec)
        return absent(c, "fmi2FreeFMUstate", FMIC_NO_STATES);
    return fmic_free_fmu_state(c, "fmi2FreeFMUstate", M->codec, FMUstate);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    if (!M->codec)
        return absent(c, "fmi2SerializedFMUstateSize", FMIC_NO_STATES);
    return fmic_serialized_fmu_state_size(c, "fmi2SerializedFMUstateSize", M->codec, FMUstate, size);
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    if (!M->codec)
        return absent(c, "fmi2SerializeFMUstate", FMIC_NO_STATES);
    return fmic_serialize_fmu_state(c, "fmi2SerializeFMUstate", M->codec, FMUstate, serializedState, size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    if (!M->codec)
        return absent(c, "fmi2DeSerializeFMUstate", FMIC_NO_STATES);
    return fmic_deserialize_fmu_state(c, "fmi2DeSerializeFMUstate", M->codec, serializedState, size, FMUstate);
}
