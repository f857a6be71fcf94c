/* The entry-point bodies FMI 2.0 and FMI 3.0 share: see fmi_calls.h. */
#include <math.h>
#include <string.h>

#include "fmi_calls.h"

#define M (&fmic_this_model)

static const char *interfaces_name(unsigned i)
{
    return i == (FMIC_IF_COSIM | FMIC_IF_ME) ? "Model Exchange and Co-Simulation"
           : i == FMIC_IF_ME                 ? "Model Exchange"
                                             : "Co-Simulation";
}

int fmic_call_instantiate(fmic_base *b, const char *fn, unsigned want, const char *guid,
                          const char *resource)
{
    if (!(M->interfaces & want)) {
        fmic_log(b, fmi2Error, FMIC_LOG_ERROR, "%s: %s supports %s only", fn, M->name,
                 interfaces_name(M->interfaces));
        fmic_instance_delete(b);
        return 0;
    }
    b->is_me = want == FMIC_IF_ME;
    b->fn = fn;
    if (fmic_check_guid(b, fn, guid, M->guid) != 0 || M->instantiate(b, resource) != 0) {
        M->free_instance(b);
        fmic_instance_delete(b);
        return 0;
    }
    return 1;
}

void fmic_call_free(fmi2Component c)
{
    fmic_base *b = fmic_base_of(c);
    if (!b)
        return;
    M->free_instance(b);
    fmic_instance_delete(b); /* with the FMU states the host did not free */
}

fmi2Status fmic_call_experiment(fmic_base *b, const char *fn, int tol_defined, double tol,
                                double start, int stop_defined, double stop)
{
    if (M->checks_tolerance && tol_defined && !(tol > 0.0 && isfinite(tol)))
        return fmic_error(b, "%s: tolerance %g must be finite and > 0", fn, tol);
    if (stop_defined && stop == INFINITY)
        stop_defined = 0; /* a host without an end (Simulink's stop time "inf") */
    if (fmic_check_experiment(b, fn, start, stop_defined, stop) != 0)
        return fmi2Error;
    M->setup_experiment(b, tol_defined, tol, start, stop_defined, stop);
    return fmi2OK;
}

void fmic_call_enter_initialization(fmic_base *b)
{
    b->state = FMIC_INIT_MODE;
    if (M->enter_initialization)
        M->enter_initialization(b);
}

fmi2Status fmic_call_exit_initialization(fmi2Component c, const char *fn)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_ExitInitializationMode, fn);
    if (!b)
        return fmi2Error;
    char err[2048];
    if (M->exit_initialization(b, err, sizeof err) != 0)
        return fmic_error(b, "%s: %s", fn, err);
    /* Model Exchange starts in event mode: the host integrates; co-simulation steps */
    b->state = b->is_me ? FMIC_EVENT_MODE : FMIC_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmic_call_terminate(fmi2Component c, const char *fn)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_Terminate, fn);
    if (!b)
        return fmi2Error;
    if (M->terminate)
        M->terminate(b);
    b->state = FMIC_TERMINATED;
    return fmi2OK;
}

fmi2Status fmic_call_reset(fmi2Component c, const char *fn)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_Reset, fn);
    if (!b)
        return fmi2Error;
    if (!M->reset)
        return fmic_error(b, "%s: not supported", fn);
    char err[1024];
    if (M->reset(b, err, sizeof err) != 0)
        return fmic_error(b, "%s: %s", fn, err);
    b->state = FMIC_INSTANTIATED;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "reset");
    return fmi2OK;
}

fmi2Status fmic_call_do_step(fmi2Component c, const char *fn, double tc, double h)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_DoStep, fn);
    if (!b)
        return fmi2Error;
    double tol;
    if (fmic_do_step_begin(b, fn, tc, h, M->time(b), &tol) != 0)
        return fmi2Error;
    return M->do_step(b, tc, h, tol);
}

/* ---- Model Exchange ------------------------------------------------------------------ */

fmic_base *fmic_call_me_enter(fmi2Component c, unsigned mask, const char *fn)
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

fmi2Status fmic_call_enter_event_mode(fmi2Component c, const char *fn)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_EnterEventMode, fn);
    if (!b)
        return fmi2Error;
    b->state = FMIC_EVENT_MODE;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "event mode at t = %.17g", M->time(b));
    return fmi2OK;
}

fmi2Status fmic_call_new_discrete_states(fmi2Component c, const char *fn, fmi2EventInfo *info)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_NewDiscreteStates, fn);
    if (!b)
        return fmi2Error;
    memset(info, 0, sizeof *info);
    M->new_discrete_states(b, info);
    return fmi2OK;
}

fmi2Status fmic_call_enter_ct_mode(fmi2Component c, const char *fn)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_EnterContinuousTimeMode, fn);
    if (!b)
        return fmi2Error;
    b->state = FMIC_CT_MODE;
    return fmi2OK;
}

fmi2Status fmic_call_completed_step(fmi2Component c, const char *fn, int *enter_event)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_CompletedIntegratorStep, fn);
    if (!b)
        return fmi2Error;
    *enter_event = M->completed_integrator_step(b) != 0;
    return fmi2OK;
}

fmi2Status fmic_call_set_time(fmi2Component c, const char *fn, double t)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_SetTime, fn);
    if (!b)
        return fmi2Error;
    if (!isfinite(t))
        return fmic_error(b, "%s: time is not finite", fn);
    M->set_time(b, t);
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

fmi2Status fmic_call_set_states(fmi2Component c, const char *fn, const double x[], size_t nx)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_SetContinuousStates, fn);
    if (!b || check_nx(b, fn, "states", x, nx) != 0)
        return fmi2Error;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i]))
            return fmic_error(b, "%s: state %zu is not finite; nothing was set", fn, i);
    M->set_states(b, x);
    return fmi2OK;
}

fmi2Status fmic_call_get_derivatives(fmi2Component c, const char *fn, double dx[], size_t nx)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_GetDerivatives, fn);
    if (!b || check_nx(b, fn, "derivatives", dx, nx) != 0)
        return fmi2Error;
    M->get_derivatives(b, dx);
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(dx[i])) {
            /* outside the model's domain: the host can retry with a smaller step */
            fmic_log(b, fmi2Discard, FMIC_LOG_WARNING,
                     "%s: derivative %zu is not finite at t = %.17g", fn, i, M->time(b));
            return fmi2Discard;
        }
    return fmi2OK;
}

fmi2Status fmic_call_get_event_indicators(fmi2Component c, const char *fn, size_t ni)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_GetEventIndicators, fn);
    if (!b)
        return fmi2Error;
    if (ni != 0)
        return fmic_error(b, "%s: %zu requested, the model has no event indicators", fn, ni);
    return fmi2OK;
}

fmi2Status fmic_call_get_states(fmi2Component c, const char *fn, double x[], size_t nx)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_GetContinuousStates, fn);
    if (!b || check_nx(b, fn, "states", x, nx) != 0)
        return fmi2Error;
    return M->get_states(b, x) == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmic_call_get_nominals(fmi2Component c, const char *fn, double x[], size_t nx)
{
    fmic_base *b = fmic_call_me_enter(c, FMIC_MASK_GetNominalsOfContinuousStates, fn);
    if (!b || check_nx(b, fn, "states", x, nx) != 0)
        return fmi2Error;
    for (size_t i = 0; i < nx; i++)
        x[i] = 1.0; /* the modelDescription's default nominal: SI units of order 1 */
    return fmi2OK;
}

/* ---- FMU states ---------------------------------------------------------------------- */

fmi2Status fmic_call_absent(fmi2Component c, const char *fn, const char *why)
{
    fmic_base *b = fmic_base_of(c);
    return b ? fmic_error(b, "%s: not supported (%s)", fn, why) : fmi2Error;
}

fmi2Status fmic_call_get_fmu_state(fmi2Component c, const char *fn, const char *absent,
                                   fmi2FMUstate *st)
{
    if (!M->codec)
        return fmic_call_absent(c, fn, absent);
    fmi2Status s = M->raw_ops ? fmic_get_fmu_state_raw(c, fn, M->codec, M->raw_ops, st)
                              : fmic_get_fmu_state(c, fn, M->codec, st);
    if (s == fmi2OK && M->state_captured)
        M->state_captured(fmic_base_of(c));
    return s;
}

fmi2Status fmic_call_set_fmu_state(fmi2Component c, const char *fn, const char *absent,
                                   fmi2FMUstate st)
{
    if (!M->codec)
        return fmic_call_absent(c, fn, absent);
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    size_t len;
    char err[1024];
    const void *raw = M->raw_ops ? fmic_state_raw(M->codec, st, &len) : NULL;
    if (raw) {
        if (M->set_state_raw(b, raw, len, err, sizeof err) != 0)
            return fmic_error(b, "%s: %s", fn, err);
    } else {
        const void *buf = fmic_state_image(b, M->codec, st, fn, &len);
        if (!buf)
            return fmi2Error;
        if (M->set_state(b, buf, len, err, sizeof err) != 0)
            return fmic_error(b, "%s: %s", fn, err);
    }
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "FMU state restored at t = %.17g (%s)", M->time(b),
             fmic_state_name(b->state));
    return fmi2OK;
}
