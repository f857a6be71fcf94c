/* Vehicle FMU: the co-simulation step (the framework, fmi2_functions.c, owns the entry points).
 * The integration policy is the sim's (src/sim/vehicle_sim.c); here are the FMI side of a
 * step: the host's clock, the inputs set since the last step, the outputs and the status. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_instance.h"

fmi2Status fmu_do_step(fmic_base *b, double tc, double h, double tol)
{
    fmu_instance *I = (fmu_instance *)b;
    vehicle_sim *S = &I->sim;
    if (fabs(tc - S->t) > tol) {
        /* a host that restored a state and kept its own clock: step by h from the FMU's
           time; log once per distinct offset */
        const double offset = tc - S->t;
        if (!(fabs(offset - I->clock_offset) <= tol))
            fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                     "%s: currentCommunicationPoint %.17g differs from the FMU time "
                     "%.17g; stepping from the FMU time by %.17g", I->base.fn, tc, S->t, h);
        I->clock_offset = offset;
    }
    if (h == 0.0)
        return fmi2OK;
    const double t0 = S->t, tend = S->t + h;
    if (!(tend > t0))
        return fmic_error(&I->base, "%s: step %.17g is below the time resolution at %.17g",
                          I->base.fn, h, t0);
    int changed = 0;
    if (I->inputs_dirty) {
        fmu_update_inputs(I);
        I->inputs_dirty = 0;
        changed = 1;
    }
    switch (vsim_step(S, h, tol, changed)) {
    case VSIM_OK:
        fmu_copy_outputs(I);
        I->outputs_stale = 0;
        return fmi2OK;
    case VSIM_RESTART_FAILED:
        I->base.state = FMIC_STEP_FAILED;
        fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING, "%s: restart at t = %g failed: %s",
                 I->base.fn, t0, integ_error(S->integ));
        return fmi2Discard;
    case VSIM_FAILED:
        I->base.state = FMIC_STEP_FAILED;
        fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
                 "%s: integration from t = %.17g to %.17g failed (%s%s%s); the state "
                 "stays at t = %.17g", I->base.fn, t0, tend, integ_error(S->integ),
                 S->err[0] ? "; " : "", S->err, t0);
        return fmi2Discard;
    default: /* VSIM_NOT_FINITE */
        fmu_copy_outputs(I);
        I->outputs_stale = 0;
        I->base.state = FMIC_STEP_FAILED;
        fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
                 "%s: the outputs at t = %.17g are not finite (the state there is "
                 "outside any physical range); the state stays at t = %.17g", I->base.fn, tend,
                 t0);
        return fmi2Discard;
    }
}

double fmu_last_successful_time(const fmic_base *b)
{
    return ((const fmu_instance *)b)->sim.last_successful_time;
}

fmi2Status fmu_output_derivatives(fmic_base *b, const fmi2ValueReference vr[], size_t nvr,
                                  const fmi2Integer order[], fmi2Real value[])
{
    fmu_instance *I = (fmu_instance *)b;
    if (I->inputs_dirty)
        fmu_update_inputs(I); /* derivatives at the current point see the inputs just set */
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = fmu_varlist_find(&I->vars, FMIC_REAL, vr[k]);
        if (!d || d->causality != FMIC_OUTPUT)
            return fmic_error(&I->base, "%s: %u is not a Real output", I->base.fn, vr[k]);
        if (order[k] != 1)
            return fmic_error(&I->base, "%s: order %d of %s not available "
                              "(maxOutputDerivativeOrder=\"1\")", I->base.fn, order[k], d->name);
        if (fmu_output_derivative(I, vr[k], &value[k]) != 0)
            return fmic_error(&I->base, "%s: no derivative for %s", I->base.fn, d->name);
    }
    return fmi2OK;
}
