/* The Model Exchange interface of the vehicle FMU, driven the way an ME host drives it:
 * - a manoeuvre integrated by this test's own classical RK4 over fmi2GetDerivatives agrees
 *   with the co-simulation run (CVODE, rtol 1e-10) at every point, within twice the RK4
 *   error estimated by step halving (Richardson: |x_h/2 - x_h/4| / 15), and the error falls by
 *   about 16 when the step is halved (the FMU's derivatives are those of one smooth RHS);
 * - the kinematic derivatives equal an independent calculation from the states (position
 *   rate = R(q) v, quaternion rate = q (x) [0, w] / 2 + the norm pull);
 * - the ME state machine: every ME function refused in the wrong state or on a
 *   co-simulation instance, co-simulation functions refused on an ME instance;
 * - the quaternion drift event: CompletedIntegratorStep asks for event mode, and
 *   NewDiscreteStates renormalises the state and says so (valuesOfContinuousStatesChanged);
 * - FMU states in Model Exchange: restoring a state replays bit-identically; a co-simulation
 *   state is refused by an ME instance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

#define NX 16
static fmud_fmu F;
static fmud_log LOG;
static fmi2CallbackFunctions CB = FMUD_CALLBACKS(&LOG);

static fmi2Component me_start(const char *const *names, const double *values, size_t n)
{
    fmi2Component c = F.Instantiate("me", fmi2ModelExchange, F.guid, F.resource_uri, &CB,
                                    fmi2False, fmi2False);
    if (!c)
        return NULL;
    int ok = F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK;
    for (size_t i = 0; ok && i < n; i++)
        ok = fmud_set(&F, c, names[i], values[i]) == fmi2OK;
    ok = ok && F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK;
    fmi2EventInfo ev;
    ok = ok && F.NewDiscreteStates(c, &ev) == fmi2OK && !ev.newDiscreteStatesNeeded &&
         !ev.terminateSimulation && !ev.nextEventTimeDefined;
    ok = ok && F.EnterContinuousTimeMode(c) == fmi2OK;
    if (!ok) {
        fprintf(stderr, "%s", LOG.text);
        F.FreeInstance(c);
        return NULL;
    }
    return c;
}

static int deriv(fmi2Component c, double t, const double *x, double *dx)
{
    return F.SetTime(c, t) == fmi2OK && F.SetContinuousStates(c, x, NX) == fmi2OK &&
           F.GetDerivatives(c, dx, NX) == fmi2OK ? 0 : -1;
}

/* One RK4 step as a host does it, with fmi2CompletedIntegratorStep at its end. */
static int rk4_step(fmi2Component c, double t, double h, double *x)
{
    double k1[NX], k2[NX], k3[NX], k4[NX], y[NX];
    if (deriv(c, t, x, k1)) return -1;
    for (int i = 0; i < NX; i++) y[i] = x[i] + 0.5 * h * k1[i];
    if (deriv(c, t + 0.5 * h, y, k2)) return -1;
    for (int i = 0; i < NX; i++) y[i] = x[i] + 0.5 * h * k2[i];
    if (deriv(c, t + 0.5 * h, y, k3)) return -1;
    for (int i = 0; i < NX; i++) y[i] = x[i] + h * k3[i];
    if (deriv(c, t + h, y, k4)) return -1;
    for (int i = 0; i < NX; i++) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    fmi2Boolean enter = fmi2True, term = fmi2True;
    if (F.SetTime(c, t + h) != fmi2OK || F.SetContinuousStates(c, x, NX) != fmi2OK ||
        F.CompletedIntegratorStep(c, fmi2True, &enter, &term) != fmi2OK || enter || term)
        return -1;
    return 0;
}

/* The manoeuvre: trimmed at 1.54 m/s, rudder 10 deg and stern plane -5 deg from t = 0,
 * actuators with a 0.1 s lag (so the fin states move). */
static const char *const P_NAMES[] = {"trim_speed", "fin_time_constant", "delta_r", "rtol", "atol"};
static const double P_VALUES[] = {1.54, 0.1, 0.17453292519943295, 1e-10, 1e-12};
#define T_END 20.0
#define N_OUT 40 /* compared every 0.5 s */
static const char *const OUTS[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
                                   "delta_r_actual", "U"};
#define N_OUTS (sizeof OUTS / sizeof OUTS[0])

static int run_me(double h, double res[N_OUT + 1][N_OUTS])
{
    fmi2Component c = me_start(P_NAMES, P_VALUES, 5);
    CHECK(c != NULL, "ME instance starts");
    if (!c) return -1;
    double x[NX];
    CHECK(F.GetContinuousStates(c, x, NX) == fmi2OK, "GetContinuousStates");
    const int per = (int)lround(T_END / N_OUT / h);
    int rc = 0;
    for (int k = 0; k <= N_OUT && rc == 0; k++) {
        for (size_t j = 0; j < N_OUTS; j++)
            res[k][j] = fmud_get(&F, c, OUTS[j]);
        for (int s = 0; s < per && k < N_OUT && rc == 0; s++)
            rc = rk4_step(c, (k * per + s) * h, h, x);
    }
    CHECK(rc == 0, "RK4 run with step %g: %s", h, LOG.text);
    CHECK(F.Terminate(c) == fmi2OK, "terminate from continuous-time mode");
    F.FreeInstance(c);
    return rc;
}

static void test_against_cs(void)
{
    static double cs[N_OUT + 1][N_OUTS], me1[N_OUT + 1][N_OUTS], me2[N_OUT + 1][N_OUTS],
        me4[N_OUT + 1][N_OUTS];
    fmi2Component c = fmud_start(&F, "cs", &CB, 0, P_NAMES, P_VALUES, 5);
    CHECK(c != NULL, "CS instance");
    if (!c) return;
    for (int k = 0; k <= N_OUT; k++) {
        for (size_t j = 0; j < N_OUTS; j++)
            cs[k][j] = fmud_get(&F, c, OUTS[j]);
        if (k < N_OUT)
            CHECK(F.DoStep(c, k * (T_END / N_OUT), T_END / N_OUT, fmi2True) == fmi2OK, "DoStep");
    }
    F.FreeInstance(c);
    if (run_me(0.02, me1) || run_me(0.01, me2) || run_me(0.005, me4))
        return;
    double worst = 0.0, worst_ratio = 1e300;
    for (size_t j = 0; j < N_OUTS; j++) {
        double e1 = 0.0, e2 = 0.0, dev = 0.0, est = 0.0, scale = 0.0;
        for (int k = 0; k <= N_OUT; k++) {
            e1 = fmax(e1, fabs(me1[k][j] - me4[k][j]));
            e2 = fmax(e2, fabs(me2[k][j] - me4[k][j]));
            /* Richardson: the error of the h/4 run is about |x_h/2 - x_h/4| / 15 */
            est = fmax(est, fabs(me2[k][j] - me4[k][j]) / 15.0);
            dev = fmax(dev, fabs(me4[k][j] - cs[k][j]));
            scale = fmax(scale, fabs(cs[k][j]));
        }
        /* the ME result at h/4 is within its own RK4 error plus CVODE's (rtol 1e-10) */
        const double tol = 2.0 * est + 1e-8 * fmax(scale, 1.0);
        CHECK(dev <= tol, "%s: ME (RK4 h=0.005) vs CS differ by %.3g, RK4 error estimate %.3g",
              OUTS[j], dev, est);
        worst = fmax(worst, dev / fmax(scale, 1.0));
        if (e2 > 1e-9 * fmax(scale, 1.0))
            worst_ratio = fmin(worst_ratio, e1 / e2);
    }
    /* halving the step: the error against h/4 falls as (h^4 - (h/4)^4) / ((h/2)^4 - (h/4)^4) = 17 */
    CHECK(worst_ratio > 12.0 && worst_ratio < 22.0, "RK4 convergence ratio %.2f (4th order: 17)",
          worst_ratio);
    printf("ME (RK4 h = 0.005 s) vs CS (CVODE rtol 1e-10) over %g s: largest difference %.2e "
           "(relative to max(|value|, 1)); RK4 step-halving ratio %.1f\n", T_END, worst, worst_ratio);
}

/* der(x..z) and der(quat) from the states by an independent calculation. */
static void test_kinematics(void)
{
    fmi2Component c = me_start(P_NAMES, P_VALUES, 5);
    CHECK(c != NULL, "ME instance");
    if (!c) return;
    const double x[NX] = {10, -5, 3, 0.9, 0.1, -0.3, 0.2, 1.2, 0.1, -0.05, 0.02, -0.1, 0.3, 0.05,
                          -0.02, 0.0};
    double dx[NX];
    CHECK(deriv(c, 1.0, x, dx) == 0, "derivatives");
    const double *q = x + 3;
    const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    const double a = q[0] / sqrt(n2), b = q[1] / sqrt(n2), cc = q[2] / sqrt(n2), d = q[3] / sqrt(n2);
    const double R[3][3] = {
        {a * a + b * b - cc * cc - d * d, 2 * (b * cc - a * d), 2 * (b * d + a * cc)},
        {2 * (b * cc + a * d), a * a - b * b + cc * cc - d * d, 2 * (cc * d - a * b)},
        {2 * (b * d - a * cc), 2 * (cc * d + a * b), a * a - b * b - cc * cc + d * d}};
    for (int i = 0; i < 3; i++) {
        const double want = R[i][0] * x[7] + R[i][1] * x[8] + R[i][2] * x[9];
        CHECK_NEAR(dx[i], want, 1e-14, "position rate = R(q) v");
    }
    const double w[3] = {x[10], x[11], x[12]}, pull = 1.0 * (1.0 - n2);
    const double qd[4] = {0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]) + pull * q[0],
                          0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]) + pull * q[1],
                          0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]) + pull * q[2],
                          0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]) + pull * q[3]};
    for (int i = 0; i < 4; i++)
        CHECK_NEAR(dx[3 + i], qd[i], 1e-15, "quaternion rate");
    /* the fin actuator: first-order lag 0.1 s toward the clamped command (10 deg rudder) */
    CHECK_NEAR(dx[13], (0.17453292519943295 - x[13]) / 0.1, 1e-12, "rudder actuator rate");
    /* the derivative variables der(...) read the same values */
    CHECK(fmud_get(&F, c, "der(u)") == dx[7] && fmud_get(&F, c, "der(quat2)") == dx[5],
          "der(...) variables equal fmi2GetDerivatives");
    CHECK(fmud_get(&F, c, "quat1") == x[4] && fmud_get(&F, c, "delta_r_state") == x[13],
          "state variables read the state vector");
    double nom[NX];
    CHECK(F.GetNominalsOfContinuousStates(c, nom, NX) == fmi2OK && nom[0] == 1.0, "nominals");
    CHECK(F.GetEventIndicators(c, NULL, 0) == fmi2OK, "no event indicators");
    F.FreeInstance(c);
}

static void expect_refused(fmi2Status st, const char *what, const char *needle)
{
    CHECK(st == fmi2Error, "%s: status %d, expected fmi2Error", what, (int)st);
    CHECK(fmud_log_has(&LOG, needle), "%s: log lacks \"%s\": %s", what, needle, LOG.text);
    fmud_log_clear(&LOG);
}

static void test_state_machine(void)
{
    double x[NX] = {0}, dx[NX];
    fmi2EventInfo ev;
    fmi2Boolean b1, b2;
    /* in event mode */
    fmi2Component c = F.Instantiate("sm", fmi2ModelExchange, F.guid, F.resource_uri, &CB, 0, 0);
    CHECK(c != NULL, "instantiate ME");
    if (!c) return;
    fmud_log_clear(&LOG);
    expect_refused(F.SetTime(c, 0), "SetTime when instantiated", "illegal call");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    expect_refused(F.GetDerivatives(c, dx, NX), "GetDerivatives in initialization mode", "illegal call");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    CHECK(F.GetContinuousStates(c, x, NX) == fmi2OK, "initial states in initialization mode");
    CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit to event mode");
    expect_refused(F.SetContinuousStates(c, x, NX), "SetContinuousStates in event mode", "illegal call");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    F.ExitInitializationMode(c);
    expect_refused(F.CompletedIntegratorStep(c, 1, &b1, &b2), "CompletedIntegratorStep in event mode",
                   "illegal call");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    F.ExitInitializationMode(c);
    expect_refused(F.DoStep(c, 0, 0.1, fmi2True), "DoStep on an ME instance", "illegal call");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    F.ExitInitializationMode(c);
    CHECK(F.EnterContinuousTimeMode(c) == fmi2OK, "continuous-time mode");
    expect_refused(F.NewDiscreteStates(c, &ev), "NewDiscreteStates in continuous-time mode",
                   "illegal call");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    F.ExitInitializationMode(c);
    F.EnterContinuousTimeMode(c);
    expect_refused(F.SetContinuousStates(c, x, 13), "wrong state count", "16");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    F.ExitInitializationMode(c);
    F.EnterContinuousTimeMode(c);
    x[3] = NAN;
    expect_refused(F.SetContinuousStates(c, x, NX), "NaN state", "not finite");
    F.Reset(c);
    F.SetupExperiment(c, 0, 0, 0, 0, 0);
    F.EnterInitializationMode(c);
    F.ExitInitializationMode(c);
    F.EnterContinuousTimeMode(c);
    CHECK(F.EnterEventMode(c) == fmi2OK && F.EnterEventMode(c) == fmi2OK, "event mode twice");
    CHECK(F.Terminate(c) == fmi2OK, "terminate from event mode");
    CHECK(F.GetDerivatives(c, dx, NX) == fmi2OK, "derivatives after terminate");
    expect_refused(F.EnterEventMode(c), "EnterEventMode after terminate", "illegal call");
    F.FreeInstance(c);
    /* ME functions on a co-simulation instance */
    c = fmud_start(&F, "cs", &CB, 0, NULL, NULL, 0);
    CHECK(c != NULL, "CS instance");
    if (!c) return;
    fmud_log_clear(&LOG);
    expect_refused(F.GetContinuousStates(c, x, NX), "GetContinuousStates on CS", "not Model Exchange");
    F.FreeInstance(c);
}

static void test_renormalisation_and_state(void)
{
    fmi2Component c = me_start(P_NAMES, P_VALUES, 5);
    CHECK(c != NULL, "ME instance");
    if (!c) return;
    double x[NX];
    F.GetContinuousStates(c, x, NX);
    for (int i = 3; i < 7; i++)
        x[i] *= 1.01; /* |q|^2 = 1.0201 */
    fmi2Boolean enter = 0, term = 1;
    CHECK(F.SetContinuousStates(c, x, NX) == fmi2OK &&
          F.CompletedIntegratorStep(c, fmi2True, &enter, &term) == fmi2OK && enter && !term,
          "a drifted quaternion asks for an event");
    fmi2EventInfo ev;
    CHECK(F.EnterEventMode(c) == fmi2OK && F.NewDiscreteStates(c, &ev) == fmi2OK &&
          ev.valuesOfContinuousStatesChanged && !ev.newDiscreteStatesNeeded,
          "NewDiscreteStates reports the changed states");
    double y[NX];
    F.GetContinuousStates(c, y, NX);
    const double n2 = y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6];
    CHECK_NEAR(n2, 1.0, 1e-15, "renormalised quaternion");
    const double nx2 = x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6];
    for (int i = 3; i < 7; i++)
        CHECK_NEAR(y[i] * sqrt(nx2), x[i], 1e-14, "same attitude");
    CHECK(F.NewDiscreteStates(c, &ev) == fmi2OK && !ev.valuesOfContinuousStatesChanged,
          "no change the second time");
    CHECK(F.EnterContinuousTimeMode(c) == fmi2OK, "back to continuous time");
    /* FMU state: replay is bit-identical */
    fmi2FMUstate st = NULL;
    CHECK(F.GetFMUstate(c, &st) == fmi2OK, "GetFMUstate in continuous-time mode");
    double a[NX], b[NX];
    memcpy(a, y, sizeof a);
    for (int k = 0; k < 50; k++)
        rk4_step(c, 0.01 * k, 0.01, a);
    CHECK(F.SetFMUstate(c, st) == fmi2OK, "SetFMUstate");
    F.GetContinuousStates(c, b, NX);
    CHECK(memcmp(b, y, sizeof b) == 0, "restored states");
    for (int k = 0; k < 50; k++)
        rk4_step(c, 0.01 * k, 0.01, b);
    CHECK(memcmp(a, b, sizeof a) == 0, "replay from the state is bit-identical");
    F.FreeFMUstate(c, &st);
    /* a co-simulation state is refused */
    fmi2Component cs = fmud_start(&F, "cs", &CB, 0, NULL, NULL, 0);
    fmi2FMUstate cst = NULL;
    CHECK(cs && F.GetFMUstate(cs, &cst) == fmi2OK, "CS state");
    size_t n = 0;
    F.SerializedFMUstateSize(cs, cst, &n);
    char *buf = malloc(n);
    F.SerializeFMUstate(cs, cst, buf, n);
    fmi2FMUstate mine = NULL;
    fmud_log_clear(&LOG);
    expect_refused(F.DeSerializeFMUstate(c, buf, n, &mine), "CS state into an ME instance",
                   "co-simulation instance");
    free(buf);
    F.FreeFMUstate(cs, &cst);
    F.FreeInstance(cs);
    F.FreeInstance(c);
}

int main(void)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.model_exchange");
    }
    test_kinematics();
    test_state_machine();
    test_renormalisation_and_state();
    test_against_cs();
    fmud_close(&F);
    return tu_finish("fmu.model_exchange");
}
