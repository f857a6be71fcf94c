/* Vehicle FMU: the FMI 2.0 Model Exchange interface and fmi2GetDirectionalDerivative.
 *
 * The host integrates the 16 continuous states of the model (vehicle.h: position, attitude
 * quaternion, body velocities, fin actuator states) with the derivatives the same RHS gives
 * CVODE in co-simulation. The model has no events: the input limits and actuator limits are
 * continuous (kinks, not jumps), so numberOfEventIndicators is 0 and there are no time
 * events. The only reason to ask for an event is the quaternion norm: the RHS pulls |q|
 * back to 1 and uses q normalised, so a host's integrator never needs more; if |q|^2 still
 * drifts by more than QUAT_DRIFT (a broken or very coarse integration) the FMU asks for
 * event mode at fmi2CompletedIntegratorStep and renormalises the state in
 * fmi2NewDiscreteStates, reporting valuesOfContinuousStatesChanged as the standard
 * requires (the FMU never changes a state behind the host's back). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_instance.h"

/* |1 - |q|^2| beyond which the quaternion is renormalised at an event. */
#define QUAT_DRIFT 1e-3

/* Common checks of the Model Exchange functions: a valid instance of the right kind, in a
 * state that allows the call. */
static fmu_instance *me_instance(fmi2Component c, unsigned mask, const char *fn)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return NULL;
    if (!I->is_me) {
        fmic_error(&I->base, "%s: this instance was instantiated for co-simulation, not Model "
                   "Exchange", fn);
        return NULL;
    }
    return fmic_allowed(&I->base, mask, fn) ? I : NULL;
}

/* The model inputs follow the input values set since the last evaluation. */
static void sync_inputs(fmu_instance *I)
{
    if (I->inputs_dirty) {
        fmu_update_inputs(I);
        I->inputs_dirty = 0;
    }
}

static double quat_norm2(const double *x)
{
    return x[S_Q0] * x[S_Q0] + x[S_Q1] * x[S_Q1] + x[S_Q2] * x[S_Q2] + x[S_Q3] * x[S_Q3];
}

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_EnterEventMode, "fmi2EnterEventMode");
    if (!I)
        return fmi2Error;
    I->base.state = FMIC_EVENT_MODE;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "event mode at t = %.17g", I->t);
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_NewDiscreteStates, "fmi2NewDiscreteStates");
    if (!I)
        return fmi2Error;
    if (!info)
        return fmic_error(&I->base, "fmi2NewDiscreteStates: fmi2EventInfo is NULL");
    memset(info, 0, sizeof *info);
    if (I->renorm_pending) {
        const double n = sqrt(quat_norm2(I->x));
        if (n > 0.0 && isfinite(n))
            for (int i = S_Q0; i <= S_Q3; i++)
                I->x[i] /= n;
        I->renorm_pending = 0;
        I->outputs_stale = 1;
        info->valuesOfContinuousStatesChanged = fmi2True;
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "t = %.17g: attitude quaternion renormalised (|q| was %.17g)", I->t, n);
    }
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_EnterContinuousTimeMode,
                                  "fmi2EnterContinuousTimeMode");
    if (!I)
        return fmi2Error;
    I->base.state = FMIC_CT_MODE;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    fmu_instance *I = me_instance(c, FMIC_MASK_CompletedIntegratorStep,
                                  "fmi2CompletedIntegratorStep");
    if (!I)
        return fmi2Error;
    if (!enterEventMode || !terminateSimulation)
        return fmic_error(&I->base, "fmi2CompletedIntegratorStep: NULL result pointer");
    *terminateSimulation = fmi2False;
    I->renorm_pending = fabs(1.0 - quat_norm2(I->x)) > QUAT_DRIFT;
    *enterEventMode = I->renorm_pending ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_SetTime, "fmi2SetTime");
    if (!I)
        return fmi2Error;
    if (!isfinite(time))
        return fmic_error(&I->base, "fmi2SetTime: time is not finite");
    I->t = time;
    I->outputs_stale = 1;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_SetContinuousStates, "fmi2SetContinuousStates");
    if (!I)
        return fmi2Error;
    if (nx != VEH_NSTATE || !x)
        return fmic_error(&I->base, "fmi2SetContinuousStates: %zu states%s, the model has %d", nx,
                          x ? "" : " (NULL array)", VEH_NSTATE);
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i]))
            return fmic_error(&I->base, "fmi2SetContinuousStates: state %zu is not finite; "
                              "nothing was set", i);
    memcpy(I->x, x, sizeof I->x);
    I->outputs_stale = 1;
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_GetDerivatives, "fmi2GetDerivatives");
    if (!I)
        return fmi2Error;
    if (nx != VEH_NSTATE || !derivatives)
        return fmic_error(&I->base, "fmi2GetDerivatives: %zu derivatives%s, the model has %d", nx,
                          derivatives ? "" : " (NULL array)", VEH_NSTATE);
    sync_inputs(I);
    fmu_derivatives(I, derivatives);
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(derivatives[i])) {
            /* outside the model's domain: the host can retry with a smaller step */
            fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
                     "fmi2GetDerivatives: derivative %zu is not finite at t = %.17g", i, I->t);
            return fmi2Discard;
        }
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    fmu_instance *I = me_instance(c, FMIC_MASK_GetEventIndicators, "fmi2GetEventIndicators");
    if (!I)
        return fmi2Error;
    if (ni != 0)
        return fmic_error(&I->base, "fmi2GetEventIndicators: %zu requested, the model has none "
                          "(numberOfEventIndicators=\"0\")", ni);
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_GetContinuousStates, "fmi2GetContinuousStates");
    if (!I)
        return fmi2Error;
    if (nx != VEH_NSTATE || !x)
        return fmic_error(&I->base, "fmi2GetContinuousStates: %zu states%s, the model has %d", nx,
                          x ? "" : " (NULL array)", VEH_NSTATE);
    if (fmu_refresh_initial(I, "fmi2GetContinuousStates"))
        return fmi2Error;
    memcpy(x, I->x, sizeof I->x);
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    fmu_instance *I = me_instance(c, FMIC_MASK_GetNominalsOfContinuousStates,
                                  "fmi2GetNominalsOfContinuousStates");
    if (!I)
        return fmi2Error;
    if (nx != VEH_NSTATE || !x_nominal)
        return fmic_error(&I->base, "fmi2GetNominalsOfContinuousStates: %zu states%s, the model "
                          "has %d", nx, x_nominal ? "" : " (NULL array)", VEH_NSTATE);
    for (size_t i = 0; i < nx; i++)
        x_nominal[i] = 1.0; /* the modelDescription's default nominal: SI units of order 1 */
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_GetDirectionalDerivative,
                                                 "fmi2GetDirectionalDerivative");
    if (!I)
        return fmi2Error;
    if ((nUnknown && (!vUnknown_ref || !dvUnknown)) || (nKnown && (!vKnown_ref || !dvKnown)))
        return fmic_error(&I->base, "fmi2GetDirectionalDerivative: NULL array");
    char err[512];
    if (fmu_directional_derivative(I, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown,
                                   dvUnknown, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2GetDirectionalDerivative: %s", err);
    return fmi2OK;
}
