/* Autopilot FMU: the discrete-time step and the status functions.
 *
 * fmi2DoStep(t, h) takes one controller sample with the inputs as set before the call (the
 * vehicle's outputs at t) and sample time h; the outputs read after it are the commands
 * from that sample, held by the host over the following step. With a Gauss-Seidel master
 * that steps the autopilot first the vehicle sees them in the same step; with Jacobi one
 * communication step later. The status functions are the framework's: steps are
 * synchronous and never discarded. */
#include <math.h>
#include <stdio.h>

#include "ap_fmu.h"

fmi2Status ap_do_step(fmic_base *b, double tc, double h, double tol)
{
    ap_instance *I = (ap_instance *)b;
    if (fabs(tc - I->t) > tol)
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "%s: currentCommunicationPoint %.17g differs from the FMU time %.17g",
                 I->base.fn, tc, I->t);
    if (h == 0.0)
        return fmi2OK; /* some hosts send one; a sample needs a sample time */
    if (I->par_dirty) {
        char err[1024];
        if (ap_params_check(&I->d.par, err, sizeof err) != 0)
            return fmic_error(&I->base, "%s: parameters changed to an unusable set: %s",
                              I->base.fn, err);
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
