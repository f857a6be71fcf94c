/* Vehicle FMU: co-simulation stepping and status functions.
 *
 * A step integrates from the last communication point (t, x) to t + h with the inputs held.
 * CVODE is re-initialised at (t, x) after a failed step and when leaving initialization
 * (restart_pending): the run from there depends only on (t, x) and the calls that follow.
 * An FMU state carries CVODE's exact snapshot and this file's stepping state (fmu_state.c),
 * so taking or restoring one changes nothing; only builds without exact snapshots restart
 * at a restored or captured state.
 *
 * An input change makes the right-hand side jump at t. CVODE must be re-initialised at
 * (t, x) when
 *  - it has stepped past t ("step past and interpolate", FMI-NOTES): its history beyond t
 *    was computed with the old inputs; or
 *  - the jump is large: h |df| > FMU_JUMP_RESTART in CVODE's error norm (h the
 *    communication step). CVODE's error estimate assumes a smooth solution, so it would
 *    accept steps across such a jump whose real error is far above the tolerance, or run out
 *    of error-test failures.
 * Otherwise it continues without a restart (integrator.h). A restart begins again at order 1
 * with a tiny step: with a controller in the loop, whose commands move a little at every
 * point, restarts cost ~11 internal steps per communication step instead of ~3. To be at t
 * when an input changes, CVODE must stop there, which costs speed when nothing changes; so
 * it stops at every point only while the inputs change often: for FMU_STOP_STEPS steps after
 * an input change that came less than FMU_STOP_STEPS steps after the previous one. Isolated
 * changes (a manoeuvre schedule) are handled as before: a restart each, stepping past points
 * in between. The counters are reset by every restart_pending restart (whatever the inputs
 * did), and so is the integrator's choice of method (Adams until it finds the problem
 * stiff), so a replay from an FMU state repeats the original's stop points and steps. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_instance.h"

/* Communication steps in which CVODE stops at every point after a repeated input change,
 * and the largest distance between two changes that counts as repeated. A restart costs
 * about as much as ten stopped steps. */
#define FMU_STOP_STEPS 20
/* Largest jump of the right-hand side, h |df| over a communication step h in CVODE's error
 * norm (1 = the tolerance), that CVODE continues through. It depends only on the state, the
 * inputs and h, not on CVODE's step history (which differs, within the tolerance, between
 * runs that should agree, such as mirror-image manoeuvres). Measured (tests/bench manoeuvre,
 * fins set at every point, rtol 1e-6): the wiggles of 2e-6 rad are 0.3..4 and continuing
 * through them is as accurate as restarting; the schedule's fin steps are 1e4..5e4 and
 * continuing through them makes the end point 100 times worse; limits from 10 to 3000 give
 * the same end point. The autopilot's commands (REMUS 100 SSP, 600 s): median 0.06, 90 %
 * below 40, the largest 8e3 (in the first turn), so about 8 % of its steps restart.
 * Those measurements were with BDF. Adams (the integrator's method unless the problem is
 * stiff) weighs the new derivative only at the end of its first step past the jump, so
 * continuing costs up to about 0.7 times the jump in tolerances locally (tests/fmu:
 * fmu.integrator), against BDF's fraction of one. Measured again with Adams: the REMUS 100
 * SSP autopilot run (300 s) ends within 1.3e-5 m of a 1e-11 reference for limits of 10, 100
 * and 1000 alike (BDF: 2.1e-5 m), so the limit stays at 100. */
#define FMU_JUMP_RESTART 100.0

/* 1 when CVODE, stopped at the current point, can continue through the change from the
 * inputs of the last step to the current ones over the step h. */
static int can_continue(fmu_instance *I, double h)
{
    if (!integ_at_output(I->integ))
        return 0;
    vehicle_inputs a = I->in_step, b = I->in;
    a.t = b.t = I->t;
    double fa[VEH_NSTATE], fb[VEH_NSTATE];
    vehicle_derivatives(&I->params, I->x, &a, fa);
    vehicle_derivatives(&I->params, I->x, &b, fb);
    for (int i = 0; i < VEH_NSTATE; i++)
        fb[i] = h * (fb[i] - fa[i]);
    return integ_error_norm(I->integ, I->x, fb) <= FMU_JUMP_RESTART;
}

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
    const int forced = I->restart_pending;
    int changed = 0; /* the inputs changed at t without a forced restart */
    if (I->inputs_dirty) {
        fmu_update_inputs(I);
        I->inputs_dirty = 0;
        if (!forced) {
            changed = 1;
            if (I->steps_since_input < FMU_STOP_STEPS)
                I->stop_steps = FMU_STOP_STEPS;
            I->steps_since_input = 0;
            if (!can_continue(I, h))
                I->restart_pending = 1;
        }
    }
    if (forced) {
        I->steps_since_input = FMU_STOP_STEPS;
        I->stop_steps = 0;
        integ_reset_method(I->integ); /* Adams again, as in any instance given this state */
    }
    if (I->restart_pending) {
        if (tend - I->t <= tol) {
            /* below the solver's time resolution: the state cannot change measurably */
            I->t = I->last_successful_time = tend;
            (void)fmu_compute_outputs(I);
            I->outputs_stale = 0;
            return fmi2OK;
        }
        /* ideal fins: their states never change, and CVODE need not carry them */
        if (integ_set_dimension(I->integ, (size_t)vehicle_active_states(&I->params)) != 0 ||
            integ_restart(I->integ, I->t, I->x) != 0) {
            I->base.state = FMIC_STEP_FAILED;
            fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING, "fmi2DoStep: restart at t = %g failed: %s",
                     I->t, integ_error(I->integ));
            return fmi2Discard;
        }
        fmic_log(&I->base, fmi2OK, FMIC_LOG_SOLVER, "solver restart at t = %.17g", I->t);
        I->restart_pending = 0;
        changed = 0;
    }
    double xn[VEH_NSTATE];
    memcpy(xn, I->x, sizeof xn); /* the states CVODE does not integrate stay */
    I->err[0] = '\0';
    integ_set_stop_at_output(I->integ, I->stop_steps > 0);
    int rc = integ_advance(I->integ, tend, xn);
    if (rc != 0 && changed && integ_restart(I->integ, I->t, I->x) == 0) {
        /* CVODE cuts its step by a bounded factor per failed error test, so a large input
           jump at a tight tolerance can exhaust its attempts while continuing: start afresh
           at (t, x), as after a step past t */
        fmic_log(&I->base, fmi2OK, FMIC_LOG_SOLVER, "solver restart at t = %.17g (continuing "
                 "through the input change failed)", I->t);
        I->err[0] = '\0';
        integ_set_stop_at_output(I->integ, 1);
        rc = integ_advance(I->integ, tend, xn);
    }
    if (rc != 0) {
        I->restart_pending = 1; /* the next attempt starts fresh from the last good point */
        I->base.state = FMIC_STEP_FAILED;
        fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
                 "fmi2DoStep: integration from t = %.17g to %.17g failed (%s%s%s); the state "
                 "stays at t = %.17g", I->t, tend, integ_error(I->integ), I->err[0] ? "; " : "",
                 I->err, I->t);
        return fmi2Discard;
    }
    double x_prev[VEH_NSTATE];
    const double t_prev = I->t;
    memcpy(x_prev, I->x, sizeof x_prev);
    memcpy(I->x, xn, sizeof xn);
    I->t = tend;
    if (fmu_compute_outputs(I) != 0) {
        /* CVODE followed a solution that left every physical range (a restored state or
           coefficients far out: velocities of 1e170 within a millisecond); its outputs
           overflow, so the step has failed like any other */
        memcpy(I->x, x_prev, sizeof x_prev);
        I->t = t_prev;
        (void)fmu_compute_outputs(I);
        I->outputs_stale = 0;
        I->restart_pending = 1;
        I->base.state = FMIC_STEP_FAILED;
        fmic_log(&I->base, fmi2Discard, FMIC_LOG_WARNING,
                 "fmi2DoStep: the outputs at t = %.17g are not finite (the state there is "
                 "outside any physical range); the state stays at t = %.17g", tend, I->t);
        return fmi2Discard;
    }
    I->last_successful_time = tend;
    I->in_step = I->in;
    if (I->steps_since_input < FMU_STOP_STEPS)
        I->steps_since_input++;
    if (I->stop_steps > 0)
        I->stop_steps--;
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
