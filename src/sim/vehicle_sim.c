/* One vehicle in time (vehicle_sim.h).
 *
 * A step integrates from the last communication point (t, x) to t + h with the inputs held.
 * CVODE is re-initialised at (t, x) whenever restart_pending is set (after a failed step,
 * leaving initialization): the run from there depends only on (t, x) and the calls that
 * follow. An FMU state carries CVODE's exact snapshot and this object's stepping state
 * (src/vehicle_fmu/fmu_state.c), so taking or restoring one changes nothing; only builds
 * without exact snapshots restart at a restored or captured state.
 *
 * An input change makes the right-hand side jump at t. CVODE must be re-initialised at
 * (t, x) when
 *  - it has stepped past t ("step past and interpolate"): its history beyond t was computed
 *    with the old inputs; or
 *  - the jump is large: h |df| > VSIM_JUMP_RESTART in CVODE's error norm (h the
 *    communication step). CVODE's error estimate assumes a smooth solution, so it would
 *    accept steps across such a jump whose real error is far above the tolerance, or run out
 *    of error-test failures.
 * Otherwise it continues without a restart (integrator.h). A restart begins again at order 1
 * with a tiny step: with a controller in the loop, whose commands move a little at every
 * point, restarts cost ~11 internal steps per communication step instead of ~3. To be at t
 * when an input changes, CVODE must stop there, which costs speed when nothing changes; so
 * it stops at every point only while the inputs change often: for VSIM_STOP_STEPS steps
 * after an input change that came less than VSIM_STOP_STEPS steps after the previous one.
 * Isolated changes (a manoeuvre schedule) are handled as before: a restart each, stepping
 * past points in between. The counters are reset by every restart_pending restart (whatever
 * the inputs did), and so is the integrator's choice of method (Adams until it finds the
 * problem stiff), so a replay from a state repeats the original's stop points and steps. */
#include "vehicle_sim.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Communication steps in which CVODE stops at every point after a repeated input change,
 * and the largest distance between two changes that counts as repeated. A restart costs
 * about as much as ten stopped steps. */
#define VSIM_STOP_STEPS 20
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
#define VSIM_JUMP_RESTART 100.0

static void say(const vehicle_sim *S, int kind, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void say(const vehicle_sim *S, int kind, const char *fmt, ...)
{
    if (!S->log)
        return;
    va_list ap;
    va_start(ap, fmt);
    S->log(S->log_user, kind, fmt, ap);
    va_end(ap);
}

/* CVODE's messages go to the solver log; the last one is kept for the failure message. */
static void solver_message(void *user, int code, const char *module, const char *function,
                           const char *msg)
{
    vehicle_sim *S = user;
    say(S, VSIM_LOG_SOLVER, "%s %s (%d): %s", module, function, code, msg);
    snprintf(S->err, sizeof S->err, "%s: %s", function, msg);
}

int vsim_init(vehicle_sim *S, vsim_log_fn log, void *log_user, char *err, size_t errlen)
{
    memset(S, 0, sizeof *S);
    S->log = log;
    S->log_user = log_user;
    S->n_active = VEH_NSTATE;
    S->restart_pending = 1;
    S->integ = integ_create(VEH_NSTATE, vsim_rhs, S, solver_message, S, err, errlen);
    return S->integ ? 0 : -1;
}

void vsim_free(vehicle_sim *S)
{
    integ_free(S->integ);
    S->integ = NULL;
    free(S->sea);
    S->sea = NULL;
}

/* The sea kinds by their wave_spectrum numbers (the documented public values). */
_Static_assert(SEA_REGULAR == 0 && SEA_JONSWAP == 1 && SEA_PM == 2, "wave_spectrum values");
_Static_assert(WAVES_AT_CB == 0 && WAVES_ALONG_HULL == 1, "wave_mode values");

/* Checks the wave settings under their parameter names (sea_build knows only its own field
 * names) and builds S->sea with gravity g when the waves are on (*sea: it, or NULL). */
static int build_sea(vehicle_sim *S, const vsim_settings *v, double g, const veh_sea **sea, char *err,
                     size_t errlen)
{
    *sea = NULL;
#define WAVE_CHECK(ok, name, ...)                                                          \
    do {                                                                                   \
        if (!(ok)) {                                                                       \
            int n_ = snprintf(err, errlen, "wave parameter %s = ", name);                  \
            if (n_ >= 0 && (size_t)n_ < errlen)                                            \
                snprintf(err + n_, errlen - (size_t)n_, __VA_ARGS__);                      \
            return -1;                                                                     \
        }                                                                                  \
    } while (0)
    WAVE_CHECK(v->wave_Hs >= 0.0 && v->wave_Hs <= SEA_HS_MAX, "wave_Hs", "%g m: must be in "
               "[0, %g]", v->wave_Hs, SEA_HS_MAX);
    WAVE_CHECK(v->wave_Tp > 0.0, "wave_Tp", "%g s: must be > 0", v->wave_Tp);
    WAVE_CHECK(v->wave_gamma >= 1.0 && v->wave_gamma <= 20.0, "wave_gamma",
               "%g: must be in [1, 20]", v->wave_gamma);
    WAVE_CHECK(v->wave_spreading >= 0.0, "wave_spreading", "%g: must be >= 0",
               v->wave_spreading);
    WAVE_CHECK(v->water_depth >= 0.0, "water_depth", "%g m: must be >= 0 (0 = deep water)",
               v->water_depth);
    WAVE_CHECK(v->wave_components >= 1 && v->wave_components <= SEA_MAX_COMPONENTS,
               "wave_components", "%d: must be in [1, %d]", v->wave_components,
               SEA_MAX_COMPONENTS);
    WAVE_CHECK(v->wave_spectrum >= SEA_REGULAR && v->wave_spectrum <= SEA_PM, "wave_spectrum",
               "%d: must be 0 (regular), 1 (JONSWAP) or 2 (Pierson-Moskowitz)",
               v->wave_spectrum);
    WAVE_CHECK(v->wave_mode == WAVES_AT_CB || v->wave_mode == WAVES_ALONG_HULL, "wave_mode",
               "%d: must be 0 (at the centre of buoyancy) or 1 (along the hull)", v->wave_mode);
#undef WAVE_CHECK
    if (!v->enable[VF_WAVES])
        return 0; /* calm: no sea, never evaluated */
    if (!S->sea && !(S->sea = calloc(1, sizeof *S->sea))) {
        snprintf(err, errlen, "wave parameters: out of memory for the sea state");
        return -1;
    }
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = v->wave_spectrum;
    sp.Hs = v->wave_Hs;
    sp.Tp = v->wave_Tp;
    sp.gamma = v->wave_gamma;
    sp.direction = v->wave_direction;
    sp.spreading = v->wave_spreading;
    sp.ncomponents = v->wave_components;
    sp.seed = (uint64_t)(uint32_t)v->wave_seed; /* the Integer's 32 bits, sign included */
    sp.water_depth = v->water_depth;
    sp.g = g;
    char e[512];
    if (sea_build(S->sea, &sp, e, sizeof e) != 0) {
        snprintf(err, errlen, "wave parameters (wave_*, water_depth): %s", e);
        return -1;
    }
    *sea = S->sea;
    return 0;
}

void vsim_settings_defaults(const vehicle_params *set, vsim_settings *st)
{
    memset(st, 0, sizeof *st);
    for (int f = 0; f < VF_COUNT; f++)
        st->enable[f] = set->enable[f] ? 1 : 0;
    st->enable[VF_WAVES] = 0;
    int ch = FIN_RUDDER;
    for (int c = 0; c < FIN_NCHAN; c++)
        if (set->fin_channel_present[c]) {
            ch = c;
            break;
        }
    st->fin_time_constant = set->act[ch].time_constant;
    st->fin_rate_limit = set->act[ch].rate_limit;
    st->fin_max = set->act[ch].max;
    sea_spec sp;
    sea_spec_init(&sp);
    st->wave_spectrum = sp.kind;
    st->wave_Hs = sp.Hs;
    st->wave_Tp = sp.Tp;
    st->wave_gamma = sp.gamma;
    st->wave_direction = sp.direction;
    st->wave_spreading = sp.spreading;
    st->water_depth = sp.water_depth;
    st->wave_components = sp.ncomponents;
    st->wave_seed = (int)sp.seed;
    st->wave_mode = WAVES_AT_CB;
}

int vsim_build(vehicle_sim *S, const vehicle_params *set, const vsim_settings *st, char *err,
               size_t errlen)
{
    vehicle_params p = *set;
    char e[512];
    for (int f = 0; f < VF_COUNT; f++)
        p.enable[f] = st->enable[f] ? 1 : 0;
    if (build_sea(S, st, p.g, &p.sea, err, errlen) != 0)
        return -1;
    p.wave_mode = st->wave_mode;
    if (!(st->fin_time_constant >= 0.0) || !(st->fin_rate_limit >= 0.0) || !(st->fin_max > 0.0)) {
        snprintf(err, errlen,
                 "fin actuator parameters need fin_time_constant >= 0, fin_rate_limit >= 0, "
                 "fin_max > 0 (got %g, %g, %g)", st->fin_time_constant, st->fin_rate_limit,
                 st->fin_max);
        return -1;
    }
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p.act[ch].time_constant = st->fin_time_constant;
        p.act[ch].rate_limit = st->fin_rate_limit;
        p.act[ch].max = st->fin_max;
    }
    if (vehicle_prepare(&p, e, sizeof e) != 0) {
        snprintf(err, errlen, "vehicle parameters: %s", e);
        return -1;
    }
    S->params = p;
    return 0;
}

int vsim_configure(vehicle_sim *S, double rtol, double atol, double max_step, double horizon,
                   char *err, size_t errlen)
{
    if (integ_set_tolerances(S->integ, rtol, atol) != 0 ||
        integ_set_max_step(S->integ, max_step) != 0 ||
        integ_set_horizon(S->integ, horizon) != 0) {
        snprintf(err, errlen, "solver settings: %s", integ_error(S->integ));
        return -1;
    }
    return 0;
}

/* The silent limit: the same value for the same arguments. */
static double clamp_silent(double value, double lim)
{
    return (lim > 0.0 && fabs(value) > lim) ? copysign(lim, value) : value;
}

/* Clamps value to +-lim (lim <= 0: no limit) and logs once when a channel starts clamping. */
static double limit(vehicle_sim *S, int chan, const char *name, double value, double lim,
                    const char *unit)
{
    if (lim > 0.0 && fabs(value) > lim) {
        if (!S->clamped[chan])
            say(S, VSIM_LOG_EVENTS, "%s = %g %s exceeds its limit %g %s: clamped", name, value,
                unit, lim, unit);
        S->clamped[chan] = 1;
        return copysign(lim, value);
    }
    S->clamped[chan] = 0;
    return value;
}

_Static_assert(VSIM_CL_STERN == VSIM_CL_RUDDER + FIN_STERN &&
               VSIM_CL_BOW == VSIM_CL_RUDDER + FIN_BOW, "clamp channels follow the fin channels");

void vsim_limit_inputs(vehicle_sim *S, const vehicle_inputs *cmd,
                       const char *const thr_name[], int log, vehicle_inputs *in)
{
    memset(in, 0, sizeof *in);
    const veh_actuator *act = S->params.act;
    static const char *const fin_name[FIN_NCHAN] = {"delta_r", "delta_s", "delta_b"};
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        in->delta_cmd[ch] = log ? limit(S, VSIM_CL_RUDDER + ch, fin_name[ch], cmd->delta_cmd[ch],
                                        act[ch].max, "rad")
                                : clamp_silent(cmd->delta_cmd[ch], act[ch].max);
    const double nmax = S->params.has_propeller ? S->params.prop.n_max : 0.0;
    in->n = log ? limit(S, VSIM_CL_PROP, "n", cmd->n, nmax, "1/s") : clamp_silent(cmd->n, nmax);
    for (int j = 0; j < S->params.nthrusters && j < VEH_MAX_THRUSTERS; j++) {
        const double lim = S->params.thr[j].n_max;
        if (log) {
            char name[96];
            snprintf(name, sizeof name, "n_%s", thr_name && thr_name[j] ? thr_name[j] : "?");
            in->thr_n[j] = limit(S, VSIM_CL_THR0 + j, name, cmd->thr_n[j], lim, "1/s");
        } else {
            in->thr_n[j] = clamp_silent(cmd->thr_n[j], lim);
        }
    }
    for (int i = 0; i < 3; i++)
        in->current_ned[i] = cmd->current_ned[i];
}

void vsim_derivatives(const vehicle_sim *S, double t, const double x[VEH_NSTATE],
                      double dx[VEH_NSTATE])
{
    vehicle_inputs in = S->in;
    in.t = t;
    vehicle_derivatives(&S->params, x, &in, dx);
}

int vsim_update_motion(vehicle_sim *S)
{
    vehicle_state_euler(S->x, &S->euler[0], &S->euler[1], &S->euler[2]);
    S->eval_fresh = 0;
    int finite = 1;
    for (int i = 0; i < VEH_NSTATE; i++)
        finite &= isfinite(S->x[i]) != 0;
    for (int i = 0; i < 3; i++)
        finite &= isfinite(S->euler[i]) != 0;
    return finite ? 0 : -1;
}

/* S->out and S->forces at (S->t, S->x); 0, or -1 when one of them is not finite. */
static int evaluate(vehicle_sim *S)
{
    vehicle_inputs in = S->in;
    in.t = S->t;
    vehicle_evaluate(&S->params, S->x, &in, &S->forces, &S->out);
    S->eval_fresh = 1;
    int finite = isfinite(S->out.U) && isfinite(S->out.n) && isfinite(S->out.zeta) &&
              isfinite(S->out.wet) && isfinite(S->out.draft);
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        finite &= isfinite(S->out.delta[ch]) != 0;
    for (int j = 0; j < S->params.nthrusters && j < VEH_MAX_THRUSTERS; j++)
        finite &= isfinite(S->out.thr_n[j]) != 0;
    for (int f = 0; f < VF_COUNT; f++)
        for (int d = 0; d < 6; d++)
            finite &= isfinite(S->forces.tau[f][d]) != 0;
    for (int d = 0; d < 6; d++)
        finite &= isfinite(S->forces.total[d]) != 0;
    return finite ? 0 : -1;
}

int vsim_update_outputs(vehicle_sim *S)
{
    const int motion = vsim_update_motion(S);
    return evaluate(S) == 0 && motion == 0 ? 0 : -1;
}

int vsim_refresh_evaluation(vehicle_sim *S)
{
    return S->eval_fresh ? 0 : evaluate(S);
}

/* The outputs at the end of a step: the whole evaluation, or the motion alone when no one
 * has asked for the rest (S->eval_at_step). 0, or -1 when one is not finite. */
static int step_outputs(vehicle_sim *S)
{
    return S->eval_at_step ? vsim_update_outputs(S) : vsim_update_motion(S);
}

int vsim_rhs(double t, const double *x, double *dx, void *user)
{
    const vehicle_sim *S = user;
    vehicle_inputs in = S->in;
    in.t = t;
    const int n = S->n_active;
    if (n < VEH_NSTATE) {
        /* the constant trailing states (ideal fins) are those of the last point */
        double xf[VEH_NSTATE], df[VEH_NSTATE];
        memcpy(xf, x, (size_t)n * sizeof *xf);
        memcpy(xf + n, S->x + n, (size_t)(VEH_NSTATE - n) * sizeof *xf);
        vehicle_derivatives(&S->params, xf, &in, df);
        memcpy(dx, df, (size_t)n * sizeof *dx);
    } else {
        vehicle_derivatives(&S->params, x, &in, dx);
    }
    for (int i = 0; i < n; i++)
        if (!isfinite(dx[i]))
            return 1; /* recoverable: CVODE retries with a smaller step */
    return 0;
}

/* 1 when CVODE, stopped at the current point, can continue through the change from the
 * inputs of the last step to the current ones over the step h. */
static int can_continue(const vehicle_sim *S, double h)
{
    if (!integ_at_output(S->integ))
        return 0;
    vehicle_inputs a = S->in_step, b = S->in;
    a.t = b.t = S->t;
    double fa[VEH_NSTATE], fb[VEH_NSTATE];
    vehicle_derivatives_pair(&S->params, S->x, &a, &b, fa, fb);
    for (int i = 0; i < VEH_NSTATE; i++)
        fb[i] = h * (fb[i] - fa[i]);
    return integ_error_norm(S->integ, S->x, fb) <= VSIM_JUMP_RESTART;
}

int vsim_step(vehicle_sim *S, double h, double tol, int inputs_changed)
{
    const double tend = S->t + h;
    const int forced = S->restart_pending;
    int changed = 0; /* the inputs changed at t without a forced restart */
    if (inputs_changed && !forced) {
        changed = 1;
        if (S->steps_since_input < VSIM_STOP_STEPS)
            S->stop_steps = VSIM_STOP_STEPS;
        S->steps_since_input = 0;
        if (!can_continue(S, h))
            S->restart_pending = 1;
    }
    if (forced) {
        S->steps_since_input = VSIM_STOP_STEPS;
        S->stop_steps = 0;
        integ_reset_method(S->integ); /* Adams again, as in any instance given this state */
    }
    if (S->restart_pending) {
        if (tend - S->t <= tol) {
            /* below the solver's time resolution: the state cannot change measurably */
            S->t = S->last_successful_time = tend;
            (void)step_outputs(S);
            return VSIM_OK;
        }
        /* ideal fins: their states never change, and CVODE need not carry them */
        S->n_active = vehicle_active_states(&S->params);
        if (integ_set_dimension(S->integ, (size_t)S->n_active) != 0 ||
            integ_restart(S->integ, S->t, S->x) != 0)
            return VSIM_RESTART_FAILED;
        say(S, VSIM_LOG_SOLVER, "solver restart at t = %.17g", S->t);
        S->restart_pending = 0;
        changed = 0;
    }
    double xn[VEH_NSTATE];
    memcpy(xn, S->x, sizeof xn); /* the states CVODE does not integrate stay */
    S->err[0] = '\0';
    integ_set_stop_at_output(S->integ, S->stop_steps > 0);
    int rc = integ_advance(S->integ, tend, xn);
    if (rc != 0 && changed && integ_restart(S->integ, S->t, S->x) == 0) {
        /* CVODE cuts its step by a bounded factor per failed error test, so a large input
           jump at a tight tolerance can exhaust its attempts while continuing: start afresh
           at (t, x), as after a step past t */
        say(S, VSIM_LOG_SOLVER, "solver restart at t = %.17g (continuing through the input "
            "change failed)", S->t);
        S->err[0] = '\0';
        integ_set_stop_at_output(S->integ, 1);
        rc = integ_advance(S->integ, tend, xn);
    }
    if (rc != 0) {
        S->restart_pending = 1; /* the next attempt starts fresh from the last good point */
        return VSIM_FAILED;
    }
    double x_prev[VEH_NSTATE];
    const double t_prev = S->t;
    memcpy(x_prev, S->x, sizeof x_prev);
    memcpy(S->x, xn, sizeof xn);
    S->t = tend;
    if (step_outputs(S) != 0) {
        /* CVODE followed a solution that left every physical range (a restored state or
           coefficients far out: velocities of 1e170 within a millisecond); its outputs
           overflow, so the step has failed like any other */
        memcpy(S->x, x_prev, sizeof x_prev);
        S->t = t_prev;
        (void)step_outputs(S);
        S->restart_pending = 1;
        return VSIM_NOT_FINITE;
    }
    S->last_successful_time = tend;
    S->in_step = S->in;
    if (S->steps_since_input < VSIM_STOP_STEPS)
        S->steps_since_input++;
    if (S->stop_steps > 0)
        S->stop_steps--;
    return VSIM_OK;
}
