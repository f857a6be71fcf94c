/* The vehicle simulation object (src/sim) driven directly, without FMI:
 * - a rudder step from trim, stepped by vsim_step at 0.1 s, against this test's own
 *   classical RK4 of vehicle_derivatives at 1 ms (an independent integration);
 * - with ideal fins the integrator carries fewer states, and the fin states stay exactly
 *   at their values while the RHS sees them;
 * - inputs beyond their limits are clamped and logged once per excursion;
 * - bad settings are refused with the setting's name. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "model/trim.h"
#include "sim/vehicle_sim.h"
#include "testcheck.h"

/* Counts the clamp lines into *user. */
static void count_log(void *user, int kind, const char *fmt, va_list ap)
{
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (kind == VSIM_LOG_EVENTS && strstr(msg, "clamped"))
        ++*(int *)user;
}

static void rk4(const vehicle_params *p, const vehicle_inputs *in0, double t_end, double h,
                double x[VEH_NSTATE])
{
    vehicle_inputs in = *in0;
    const long n = (long)llround(t_end / h);
    for (long i = 0; i < n; i++) {
        double k1[VEH_NSTATE], k2[VEH_NSTATE], k3[VEH_NSTATE], k4[VEH_NSTATE], y[VEH_NSTATE];
        vehicle_derivatives(p, x, &in, k1);
        for (int j = 0; j < VEH_NSTATE; j++) y[j] = x[j] + 0.5 * h * k1[j];
        vehicle_derivatives(p, y, &in, k2);
        for (int j = 0; j < VEH_NSTATE; j++) y[j] = x[j] + 0.5 * h * k2[j];
        vehicle_derivatives(p, y, &in, k3);
        for (int j = 0; j < VEH_NSTATE; j++) y[j] = x[j] + h * k3[j];
        vehicle_derivatives(p, y, &in, k4);
        for (int j = 0; j < VEH_NSTATE; j++)
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

/* Builds S from the REMUS 100 set with fin time constant tc (0: ideal fins) and puts it in
 * trim at 1.54 m/s with the rudder 0.1 rad off its trim value. 0 or -1. */
static int setup(vehicle_sim *S, double tc, vehicle_inputs *cmd, int *nlog)
{
    char err[1024];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml", NULL, err, sizeof err);
    CHECK(cs != NULL, "load: %s", err);
    if (!cs)
        return -1;
    vehicle_params set;
    int rc = coeffset_to_params(cs, &set, err, sizeof err);
    coeffset_free(cs);
    CHECK(rc == 0, "params: %s", err);
    if (rc != 0 || vsim_init(S, count_log, nlog, err, sizeof err) != 0)
        return -1;
    vsim_settings st;
    vsim_settings_defaults(&set, &st);
    st.fin_time_constant = tc;
    st.fin_rate_limit = 0.0;
    rc = vsim_build(S, &set, &st, err, sizeof err);
    CHECK(rc == 0, "build: %s", err);
    rc = rc || vsim_configure(S, 1e-10, 1e-12, 0.0, INFINITY, err, sizeof err);
    CHECK(rc == 0, "configure: %s", err);
    vehicle_inputs zero;
    memset(&zero, 0, sizeof zero);
    veh_trim tr;
    if (rc != 0 || vehicle_trim(&S->params, 1.54, &zero, &tr, err, sizeof err) != 0)
        return -1;
    memset(cmd, 0, sizeof *cmd);
    cmd->n = tr.n;
    for (int c = 0; c < FIN_NCHAN; c++)
        cmd->delta_cmd[c] = tr.delta[c];
    cmd->delta_cmd[FIN_RUDDER] += 0.1;
    vsim_limit_inputs(S, cmd, NULL, 1, &S->in);
    memcpy(S->x, tr.x, sizeof S->x);
    S->x[S_Z] = 20.0;
    S->t = S->last_successful_time = 0.0;
    S->restart_pending = 1;
    return 0;
}

int main(void)
{
    vehicle_sim S;
    vehicle_inputs cmd;
    int nlog = 0;
    const double h = 0.1, t_end = 10.0;

    /* a first-order fin lag: every state is integrated */
    if (setup(&S, 0.1, &cmd, &nlog) == 0) {
        double ref[VEH_NSTATE];
        memcpy(ref, S.x, sizeof ref);
        int ok = 1;
        for (int k = 0; k < (int)llround(t_end / h) && ok; k++)
            ok = vsim_step(&S, h, 1e-12, 0) == VSIM_OK;
        CHECK(ok, "100 steps succeed");
        CHECK(S.n_active == VEH_NSTATE, "a fin lag: all %d states integrated (%d)", VEH_NSTATE,
              S.n_active);
        CHECK(fabs(S.t - t_end) < 1e-12, "t = %.17g", S.t);
        rk4(&S.params, &S.in, t_end, 1e-3, ref);
        double dpos = 0.0;
        for (int i = S_X; i <= S_Z; i++)
            dpos = fmax(dpos, fabs(S.x[i] - ref[i]));
        /* rtol 1e-10 against RK4 at 1 ms: both near 1e-10 m; 1e-8 leaves room for either */
        CHECK(dpos < 1e-8, "position agrees with RK4 at 1 ms: %.3g m", dpos);
        CHECK(fabs(S.x[S_R] - ref[S_R]) < 1e-8, "yaw rate agrees: %.3g", S.x[S_R] - ref[S_R]);
        CHECK(fabs(S.x[S_R]) > 1e-3, "the rudder step turns the vehicle (r = %g)", S.x[S_R]);
        CHECK(vsim_update_outputs(&S) == 0 && fabs(S.out.U - 1.54) < 0.5, "outputs: U = %g",
              S.out.U);
        vsim_free(&S);
    }

    /* ideal fins: fewer states integrated, the fin states unchanged to the bit */
    if (setup(&S, 0.0, &cmd, &nlog) == 0) {
        double fins[FIN_NCHAN];
        memcpy(fins, S.x + S_DR, sizeof fins);
        S.x[S_DR] = 0.03125; /* a value the RHS must keep, not one it would compute */
        fins[0] = S.x[S_DR];
        int ok = 1;
        for (int k = 0; k < 20 && ok; k++)
            ok = vsim_step(&S, h, 1e-12, 0) == VSIM_OK;
        CHECK(ok, "steps with ideal fins succeed");
        CHECK(S.n_active < VEH_NSTATE, "ideal fins: %d of %d states integrated", S.n_active,
              VEH_NSTATE);
        CHECK(memcmp(fins, S.x + S_DR, sizeof fins) == 0, "fin states kept exactly");

        /* limits: the rudder beyond fin_max is clamped, logged once while it stays beyond */
        nlog = 0;
        const double lim = S.params.act[FIN_RUDDER].max;
        vehicle_inputs c2 = cmd, in;
        c2.delta_cmd[FIN_RUDDER] = 2.0 * lim;
        vsim_limit_inputs(&S, &c2, NULL, 1, &in);
        vsim_limit_inputs(&S, &c2, NULL, 1, &in);
        CHECK(in.delta_cmd[FIN_RUDDER] == lim, "clamped to %g: %g", lim, in.delta_cmd[FIN_RUDDER]);
        CHECK(nlog == 1, "one log line for one excursion (%d)", nlog);
        c2.delta_cmd[FIN_RUDDER] = 0.0;
        vsim_limit_inputs(&S, &c2, NULL, 1, &in);
        c2.delta_cmd[FIN_RUDDER] = -2.0 * lim;
        vsim_limit_inputs(&S, &c2, NULL, 1, &in);
        CHECK(in.delta_cmd[FIN_RUDDER] == -lim && nlog == 2, "a new excursion is logged (%d)",
              nlog);
        vsim_free(&S);
    }

    /* a bad setting names itself */
    {
        char err[512];
        coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml", NULL, err, sizeof err);
        vehicle_params set;
        if (cs && coeffset_to_params(cs, &set, err, sizeof err) == 0 &&
            vsim_init(&S, NULL, NULL, err, sizeof err) == 0) {
            vsim_settings st;
            vsim_settings_defaults(&set, &st);
            st.wave_Tp = -1.0;
            CHECK(vsim_build(&S, &set, &st, err, sizeof err) != 0 && strstr(err, "wave_Tp"),
                  "wave_Tp = -1 refused: %s", err);
            vsim_settings_defaults(&set, &st);
            st.fin_max = 0.0;
            CHECK(vsim_build(&S, &set, &st, err, sizeof err) != 0 && strstr(err, "fin_max"),
                  "fin_max = 0 refused: %s", err);
            vsim_free(&S);
        } else {
            CHECK(0, "set up: %s", err);
        }
        coeffset_free(cs);
    }
    return tu_finish("test_vehicle_sim");
}
