/* Autopilot FMU: the discrete-time step and the status functions.
 *
 * fmi2DoStep(t, h) takes one controller sample with the inputs as set before the call (the
 * vehicle's outputs at t) and sample time h; the outputs read after it are the commands
 * from that sample, held by the host over the following step. With a Gauss-Seidel master
 * that steps the autopilot first the vehicle sees them in the same step; with Jacobi one
 * communication step later. */
#include <math.h>
#include <stdio.h>

#include "ap_fmu.h"

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    ap_instance *I = (ap_instance *)fmic_enter(c, FMIC_MASK_DoStep, "fmi2DoStep");
    if (!I)
        return fmi2Error;
    const double tc = currentCommunicationPoint, h = communicationStepSize;
    double tol;
    if (fmic_do_step_begin(&I->base, tc, h, I->t, &tol) != 0)
        return fmi2Error;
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

fmi2Status fmi2CancelStep(fmi2Component c) { return fmic_cancel_step(c); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    /* steps are synchronous and never discarded */
    return fmic_get_status(fmic_base_of(c), s, value, fmi2OK);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    const ap_instance *I = ap_of(c);
    return fmic_get_real_status(fmic_base_of(c), s, value, I ? I->t : 0.0);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    return fmic_get_integer_status(fmic_base_of(c), s, value);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    /* mission_complete does not end the simulation: the host decides */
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
    (void)vr; (void)order; (void)value;
    return fmic_not_provided(c, nvr, "fmi2SetRealInputDerivatives: not supported "
                             "(canInterpolateInputs=\"false\"): inputs are sampled at the step start");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    return fmic_not_provided(c, nvr, "fmi2GetRealOutputDerivatives: not provided "
                             "(maxOutputDerivativeOrder=\"0\"; the outputs are held constant)");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown;
    (void)dvUnknown;
    /* always an error, even for an empty call: the capability flag says it is absent */
    return fmic_not_provided(c, 1, "fmi2GetDirectionalDerivative: not provided "
                             "(providesDirectionalDerivative=\"false\")");
}
