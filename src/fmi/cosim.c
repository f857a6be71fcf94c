/* Vehicle FMU: co-simulation stepping and status functions.
 *
 * A step integrates from the last communication point (t, x) to t + h with the inputs held.
 * CVODE is re-initialised at (t, x) only when an input changed, after a restored or
 * captured FMU state, after a failed step, and when leaving initialization; otherwise it
 * continues its own history ("step past and interpolate", FMI-NOTES). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_instance.h"

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    fmu_instance *I = fmu_of(c);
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

fmi2Status fmi2CancelStep(fmi2Component c)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    /* steps are synchronous: there is never a step in progress to cancel */
    return fmic_error(&I->base, "fmi2CancelStep: illegal call in state %s (no asynchronous steps)",
                      fmic_state_name(I->base.state));
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetStatus"))
        return fmi2Error;
    if (!value)
        return fmic_error(&I->base, "fmi2GetStatus: value is NULL");
    if (s == fmi2DoStepStatus) {
        *value = I->base.state == FMIC_STEP_FAILED ? fmi2Discard : fmi2OK;
        return fmi2OK;
    }
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING, "fmi2GetStatus: status kind %d not available",
             (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetRealStatus"))
        return fmi2Error;
    if (!value)
        return fmic_error(&I->base, "fmi2GetRealStatus: value is NULL");
    if (s == fmi2LastSuccessfulTime) {
        *value = I->last_successful_time;
        return fmi2OK;
    }
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
             "fmi2GetRealStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    fmu_instance *I = fmu_of(c);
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
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetStatus, "fmi2GetBooleanStatus"))
        return fmi2Error;
    if (!value)
        return fmic_error(&I->base, "fmi2GetBooleanStatus: value is NULL");
    if (s == fmi2Terminated) {
        *value = fmi2False; /* the vehicle never asks to end the simulation */
        return fmi2OK;
    }
    fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
             "fmi2GetBooleanStatus: status kind %d not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    fmu_instance *I = fmu_of(c);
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
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    return fmic_error(&I->base, "fmi2SetRealInputDerivatives: not supported "
                      "(canInterpolateInputs=\"false\"): inputs are held over a step");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives"))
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
