/* Autopilot FMU: the discrete-time step and the status functions.
 *
 * fmi2DoStep(t, h) takes one controller sample with the inputs as set before the call (the
 * vehicle's outputs at t) and sample time h; the outputs read after it are the commands
 * from that sample, held by the host over the following step. With a Gauss-Seidel master
 * that steps the autopilot first the vehicle sees them in the same step; with Jacobi one
 * communication step later. */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "ap_fmu.h"

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_DoStep, "fmi2DoStep"))
        return fmi2Error;
    const double tc = currentCommunicationPoint, h = communicationStepSize;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_ALL, "fmi2DoStep(%.17g, %.17g)", tc, h);
    if (!isfinite(tc) || !isfinite(h))
        return fmic_error(&I->base, "fmi2DoStep: non-finite time %g or step %g", tc, h);
    if (h < 0.0)
        return fmic_error(&I->base, "fmi2DoStep: negative communication step %g", h);
    const double tol = 1e3 * DBL_EPSILON * fmax(1.0, fabs(I->t));
    if (fabs(tc - I->t) > tol)
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "fmi2DoStep: currentCommunicationPoint %.17g differs from the FMU time %.17g",
                 tc, I->t);
    if (h == 0.0)
        return fmi2OK; /* some hosts send one; a sample needs a sample time */
    if (I->par_dirty) {
        char err[1024];
        if (ap_params_check(&I->d.par, err, sizeof err) != 0)
            return fmic_error(&I->base, "fmi2DoStep: parameters changed to an unusable set: %s",
                              err);
        I->par_dirty = 0;
    }
    const int wp_before = I->d.st.out.active_waypoint;
    const int done_before = I->d.st.out.mission_complete;
    ap_step(&I->d.par, &I->d.st, &I->d.in, h);
    I->t = tc + h;
    const ap_outputs *o = &I->d.st.out;
    if (I->d.par.mode == AP_MODE_WAYPOINT && o->active_waypoint != wp_before && !o->mission_complete)
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "t = %g: waypoint %d active", I->t,
                 o->active_waypoint);
    if (o->mission_complete && !done_before)
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "t = %g: mission complete (waypoint %d reached); holding course and depth",
                 I->t, o->active_waypoint);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    return fmic_error(&I->base, "fmi2CancelStep: illegal call in state %s (no asynchronous steps)",
                      fmic_state_name(I->base.state));
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetStatus"))
        return fmi2Error;
    if (!value)
        return fmic_error(&I->base, "fmi2GetStatus: value is NULL");
    if (s == fmi2DoStepStatus) {
        *value = fmi2OK; /* steps are synchronous and never discarded */
        return fmi2OK;
    }
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING, "fmi2GetStatus: status kind %d not available",
             (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetRealStatus"))
        return fmi2Error;
    if (!value)
        return fmic_error(&I->base, "fmi2GetRealStatus: value is NULL");
    if (s == fmi2LastSuccessfulTime) {
        *value = I->t;
        return fmi2OK;
    }
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
             "fmi2GetRealStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetIntegerStatus"))
        return fmi2Error;
    (void)value;
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
             "fmi2GetIntegerStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetBooleanStatus"))
        return fmi2Error;
    if (!value)
        return fmic_error(&I->base, "fmi2GetBooleanStatus: value is NULL");
    if (s == fmi2Terminated) {
        /* mission_complete does not end the simulation: the host decides */
        *value = fmi2False;
        return fmi2OK;
    }
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
             "fmi2GetBooleanStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetStringStatus"))
        return fmi2Error;
    (void)value;
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
             "fmi2GetStringStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    return fmic_error(&I->base, "fmi2SetRealInputDerivatives: not supported "
                      "(canInterpolateInputs=\"false\"): inputs are sampled at the step start");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    return fmic_error(&I->base, "fmi2GetRealOutputDerivatives: not provided "
                      "(maxOutputDerivativeOrder=\"0\"; the outputs are held constant)");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown;
    (void)dvUnknown;
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    return fmic_error(&I->base, "fmi2GetDirectionalDerivative: not provided "
                      "(providesDirectionalDerivative=\"false\")");
}
