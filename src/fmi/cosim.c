/* Vehicle FMU: co-simulation stepping and status functions.
 *
 * A step integrates from the last communication point (t, x) to t + h with the inputs held.
 * CVODE is re-initialised at (t, x) only when an input changed, after a restored or
 * captured FMU state, after a failed step, and when leaving initialization; otherwise it
 * continues its own history ("step past and interpolate", FMI-NOTES). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_instance.h"

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_DoStep, "fmi2DoStep");
    if (!I)
        return fmi2Error;
    const double tc = currentCommunicationPoint, h = communicationStepSize;
    double tol;
    if (fmic_do_step_begin(&I->base, tc, h, I->t, &tol) != 0)
        return fmi2Error;
    if (fabs(tc - I->t) > tol) {
        /* a host that restored a state and kept its own clock: step by h from the FMU's
           time; log once per distinct offset */
        const double offset = tc - I->t;
        if (!(fabs(offset - I->clock_offset) <= tol))
            fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                     "fmi2DoStep: currentCommunicationPoint %.17g differs from the FMU time "
                     "%.17g; stepping from the FMU time by %.17g", tc, I->t, h);
        I->clock_offset = offset;
    }
    if (h == 0.0)
        return fmi2OK;
    const double tend = I->t + h;
    if (!(tend > I->t))
        return fmic_error(&I->base, "fmi2DoStep: step %.17g is below the time resolution at %.17g",
                          h, I->t);
    if (I->inputs_dirty) {
        fmu_update_inputs(I);
        I->restart_pending = 1;
    }
    if (I->restart_pending) {
        if (tend - I->t <= tol) {
            /* below the solver's time resolution: the state cannot change measurably */
            I->t = I->last_successful_time = tend;
            fmu_compute_outputs(I);
            I->outputs_stale = 0;
            return fmi2OK;
        }
        if (integ_restart(I->integ, I->t, I->x) != 0) {
            I->base.state = FMIC_STEP_FAILED;
            fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING, "fmi2DoStep: restart at t = %g failed: %s",
                     I->t, integ_error(I->integ));
            return fmi2Discard;
        }
        fmic_log(&I->base, fmi2OK, FMIC_LOG_SOLVER, "solver restart at t = %.17g", I->t);
        I->restart_pending = 0;
        I->inputs_dirty = 0;
    }
    double xn[VEH_NSTATE];
    I->err[0] = '\0';
    int rc = integ_advance(I->integ, tend, xn);
    if (rc != 0) {
        I->restart_pending = 1; /* the next attempt starts fresh from the last good point */
        I->base.state = FMIC_STEP_FAILED;
        fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
                 "fmi2DoStep: integration from t = %.17g to %.17g failed (%s%s%s); the state "
                 "stays at t = %.17g", I->t, tend, integ_error(I->integ), I->err[0] ? "; " : "",
                 I->err, I->t);
        return fmi2Discard;
    }
    memcpy(I->x, xn, sizeof xn);
    I->t = I->last_successful_time = tend;
    fmu_compute_outputs(I);
    I->outputs_stale = 0;
    return fmi2OK;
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
    const fmu_instance *I = fmu_of(c);
    return fmic_get_real_status(fmic_base_of(c), s, value, I ? I->last_successful_time : 0.0);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    return fmic_get_integer_status(fmic_base_of(c), s, value);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    /* the vehicle never asks to end the simulation */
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
                             "(canInterpolateInputs=\"false\"): inputs are held over a step");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_GetRealOutputDerivatives,
                                                 "fmi2GetRealOutputDerivatives");
    if (!I)
        return fmi2Error;
    if (I->is_me)
        return fmic_error(&I->base, "fmi2GetRealOutputDerivatives: co-simulation only (this "
                          "instance is Model Exchange)");
    if (nvr > 0 && (!vr || !order || !value))
        return fmic_error(&I->base, "fmi2GetRealOutputDerivatives: NULL array");
    if (I->inputs_dirty)
        fmu_update_inputs(I); /* derivatives at the current point see the inputs just set */
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = fmu_varlist_find(&I->vars, FMIC_REAL, vr[k]);
        if (!d || d->causality != FMIC_OUTPUT)
            return fmic_error(&I->base, "fmi2GetRealOutputDerivatives: %u is not a Real output",
                              vr[k]);
        if (order[k] != 1)
            return fmic_error(&I->base, "fmi2GetRealOutputDerivatives: order %d of %s not "
                              "available (maxOutputDerivativeOrder=\"1\")", order[k], d->name);
        if (fmu_output_derivative(I, vr[k], &value[k]) != 0)
            return fmic_error(&I->base, "fmi2GetRealOutputDerivatives: no derivative for %s",
                              d->name);
    }
    return fmi2OK;
}
