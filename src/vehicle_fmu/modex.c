/* Vehicle FMU: the Model Exchange callbacks and the directional derivative.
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

void fmu_new_discrete_states(fmic_base *b, fmi2EventInfo *info)
{
    fmu_instance *I = (fmu_instance *)b;
    if (I->renorm_pending) {
        const double n = sqrt(quat_norm2(I->sim.x));
        if (n > 0.0 && isfinite(n))
            for (int i = S_Q0; i <= S_Q3; i++)
                I->sim.x[i] /= n;
        I->renorm_pending = 0;
        I->outputs_stale = 1;
        info->valuesOfContinuousStatesChanged = fmi2True;
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "t = %.17g: attitude quaternion renormalised (|q| was %.17g)", I->sim.t, n);
    }
}

int fmu_completed_integrator_step(fmic_base *b)
{
    fmu_instance *I = (fmu_instance *)b;
    I->renorm_pending = fabs(1.0 - quat_norm2(I->sim.x)) > QUAT_DRIFT;
    return I->renorm_pending;
}

void fmu_set_time(fmic_base *b, double t)
{
    fmu_instance *I = (fmu_instance *)b;
    I->sim.t = t;
    I->outputs_stale = 1;
}

void fmu_set_states(fmic_base *b, const double x[])
{
    fmu_instance *I = (fmu_instance *)b;
    memcpy(I->sim.x, x, sizeof I->sim.x);
    I->outputs_stale = 1;
}

void fmu_get_derivatives(fmic_base *b, double dx[])
{
    fmu_instance *I = (fmu_instance *)b;
    sync_inputs(I);
    fmu_derivatives(I, dx);
}

int fmu_get_states(fmic_base *b, double x[])
{
    fmu_instance *I = (fmu_instance *)b;
    if (fmu_refresh_initial(I, I->base.fn))
        return -1;
    memcpy(x, I->sim.x, sizeof I->sim.x);
    return 0;
}

int fmu_dirder(fmic_base *b, const fmi2ValueReference unknown[], size_t nu,
               const fmi2ValueReference known[], size_t nk, const double dv_known[],
               double dv_unknown[], char *err, size_t errlen)
{
    return fmu_directional_derivative((fmu_instance *)b, unknown, nu, known, nk, dv_known,
                                      dv_unknown, err, errlen);
}
