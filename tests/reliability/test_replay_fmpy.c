/* Replay of FMPy's simulate_fmu for an FMI 2.0 co-simulation FMU (FMPy 0.3.x:
 * src/fmpy/simulation.py simulate_fmu / instantiate_fmu / simulateCS, src/fmpy/fmi2.py
 * FMU2Slave, native/src/logging/logging.c), running `simulate_fmu('REMUS100.fmu',
 * start_values={'trim_speed': 1.54, 'z0': 5})`:
 *
 *  - resource URI: pathlib.Path(unzipdir, "resources").as_uri(): "file://" + the path
 *    percent-encoded byte-wise (UTF-8; only letters, digits, "_.-~" and "/" kept), no
 *    trailing slash; unzipdir is a tempfile.mkdtemp() folder;
 *  - instance name = the model identifier; visible = False; loggingOn = debug_logging;
 *    callbacks {logger proxy, calloc, free, stepFinished = NULL, componentEnvironment = NULL};
 *    the proxy formats with vsnprintf into 2048 bytes and hands the text to Python, which
 *    decodes it as UTF-8 and indexes a label table with the status;
 *  - fmi2SetupExperiment(toleranceDefined = 1, the default experiment's tolerance, start,
 *    stopTimeDefined = 1 (set_stop_time), the default experiment's stop time), THEN the start
 *    values settable in the instantiated state, enter initialization, the rest, inputs,
 *    exit initialization (no fmi2SetDebugLogging call);
 *  - output_interval = the default experiment's step size, doubled until at most 1000 steps;
 *    steps: next = start + (n + 1) * interval, fmi2DoStep(time, next - time) with the inputs
 *    applied (fmi2SetReal, interpolated) before each, the outputs read after each;
 *  - on fmi2Discard: fmi2GetBooleanStatus(fmi2Terminated); if false, the loop goes on with
 *    the same step, whose fmi2DoStep fails and raises FMICallException out of simulate_fmu,
 *    which then never calls fmi2FreeInstance (the instance is abandoned, its library kept).
 *
 * Correctness: the trimmed run is the exact straight level run over the 100 s experiment
 * (independent kinematics), with the inputs re-applied at every step too; the coefficients
 * come from the URI (a marked copy in a folder with a space, '+' and a non-ASCII name); the
 * tolerance reaches rtol; an abandoned instance leaves a later simulate_fmu in the same
 * process unaffected (bit-identical to a run before it). */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;

/* What Python's printLogMessage sees. */
static struct {
    int messages, bad, not_utf8, errors;
    char last[2048];
} PY;

/* logging.c logMessage: MAX_MESSAGE_LENGTH 2048, vsnprintf, then the Python callback, which
 * gets componentEnvironment (None) and decodes the message. */
static void fmpy_logger_proxy(fmi2ComponentEnvironment env, fmi2String instanceName,
                              fmi2Status status, fmi2String category, fmi2String message, ...)
{
    char buffer[2048];
    va_list args;
    va_start(args, message);
    vsnprintf(buffer, sizeof buffer, message, args);
    va_end(args);
    PY.messages++;
    if (env != NULL || !instanceName || strcmp(instanceName, "REMUS100") != 0 || !category ||
        (int)status < 0 || (int)status > 5)
        PY.bad++;
    if (!rel_utf8_valid(buffer) || !rel_utf8_valid(instanceName ? instanceName : "") ||
        !rel_utf8_valid(category ? category : ""))
        PY.not_utf8++;
    if (status >= fmi2Error)
        PY.errors++;
    snprintf(PY.last, sizeof PY.last, "%s", buffer);
}

static bool isclose(double a, double b) { return fabs(a - b) <= fmax(1e-9 * fmax(fabs(a), fabs(b)), 0.0); }

typedef struct {
    double tolerance, stop_time, interval;
    bool debug_logging, with_inputs;
    const char *bad_coef; /* start value that makes every step fail */
} fmpy_opts;

typedef struct {
    rel_snap first, last;
    double U, rtol;
    fmi2Component abandoned; /* set when simulate_fmu raised */
    int steps, raised, terminated;
} fmpy_result;

/* simulate_fmu(...) with start values trim_speed and z0 (or bad_coef). */
static void simulate_fmu(const char *uri, const fmpy_opts *o, fmpy_result *r)
{
    memset(r, 0, sizeof *r);
    memset(&PY, 0, sizeof PY);
    fmi2CallbackFunctions cb = {fmpy_logger_proxy, calloc, free, NULL, NULL};
    fmi2Component c = F.Instantiate("REMUS100", fmi2CoSimulation, F.guid, uri, &cb, fmi2False,
                                    o->debug_logging ? fmi2True : fmi2False);
    CHECK(c != NULL, "fmi2Instantiate(%s): %s", uri, PY.last);
    if (!c)
        return;
    const double start_time = 0.0;
    CHECK(F.SetupExperiment(c, fmi2True, o->tolerance, start_time, fmi2True, o->stop_time) == fmi2OK,
          "setupExperiment(tolerance, start, stop)");
    /* apply_start_values(settable_in_instantiated): parameters with initial="exact" */
    const char *names[2] = {"trim_speed", "z0"};
    double values[2] = {1.54, 5.0};
    if (o->bad_coef) {
        names[0] = o->bad_coef;
        values[0] = -1e308;
        names[1] = "u0";
        values[1] = 2.0;
    }
    for (int i = 0; i < 2; i++)
        CHECK(fmud_set(&F, c, names[i], values[i]) == fmi2OK, "start value %s", names[i]);
    CHECK(F.EnterInitializationMode(c) == fmi2OK, "enterInitializationMode");
    /* input.apply(time): the current inputs (held at zero, as a constant signal) */
    const fmi2ValueReference vin[3] = {fmud_vr(&F, "current_north"), fmud_vr(&F, "current_east"),
                                       fmud_vr(&F, "current_down")};
    const double zero[3] = {0, 0, 0};
    if (o->with_inputs)
        CHECK(F.SetReal(c, vin, 3, zero) == fmi2OK, "inputs in initialization mode");
    CHECK(F.ExitInitializationMode(c) == fmi2OK, "exitInitializationMode: %s", PY.last);
    r->U = fmud_get(&F, c, "U");
    r->rtol = fmud_get(&F, c, "rtol");
    if (!o->bad_coef)
        CHECK(fmud_get(&F, c, "Xuu") == REL_REPLAY_XUU,
              "the coefficient set came through the URI");
    /* recorder.sample(time, force=True): the outputs */
    CHECK(rel_snap_get(&F, c, start_time, &r->first) == 0, "first sample");
    double time = start_time;
    int n_steps = 0;
    for (int guard = 0; guard < 100000; guard++) {
        if (time > o->stop_time || isclose(time, o->stop_time))
            break;
        const double next_regular_point = start_time + (n_steps + 1) * o->interval;
        double next_communication_point = next_regular_point;
        if (next_communication_point > o->stop_time && !isclose(next_communication_point, o->stop_time))
            next_communication_point = o->stop_time;
        const double step_size = next_communication_point - time;
        if (o->with_inputs)
            CHECK(F.SetReal(c, vin, 3, zero) == fmi2OK, "input.apply before the step");
        const fmi2Status s = F.DoStep(c, time, step_size, fmi2True);
        if (s == fmi2OK) {
            time = next_communication_point;
        } else if (s == fmi2Discard) {
            fmi2Boolean terminate_simulation = fmi2False;
            CHECK(F.GetBooleanStatus(c, fmi2Terminated, &terminate_simulation) == fmi2OK,
                  "getBooleanStatus(fmi2Terminated)");
            if (terminate_simulation) {
                CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &time) == fmi2OK, "last time");
                r->terminated = 1;
                break;
            }
        } else {
            r->raised = 1; /* FMICallException: simulate_fmu never reaches freeInstance */
            r->abandoned = c;
            return;
        }
        CHECK(rel_snap_get(&F, c, time, &r->last) == 0, "recorder.sample");
        if (isclose(time, next_regular_point))
            n_steps++;
        r->steps++;
    }
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    F.FreeInstance(c); /* freeInstance(): fmi2FreeInstance, then the library is unloaded */
}

int main(void)
{
    char tree[4096], uri[13000], res[4200];
    if (rel_replay_open(&F, "tmp fmpy+9x\xc3\xb8q", tree, sizeof tree) != 0)
        return tu_finish("reliability.replay_fmpy");
    snprintf(res, sizeof res, "%s/resources", tree);
    rel_encode_uri("file://", res, "", uri, sizeof uri); /* Path.as_uri() */
    CHECK(strstr(uri, "%20") && strstr(uri, "%2B") && strstr(uri, "%C3%B8") &&
          uri[strlen(uri) - 1] != '/', "as_uri spelling: %s", uri);

    /* the default experiment: tolerance 1e-6, stop 100 s, step 0.05 s doubled to 0.1 s */
    double interval = 0.05;
    while ((100.0 - 0.0) / interval > 1000)
        interval *= 2;
    CHECK(interval == 0.1, "FMPy's output interval %g", interval);
    const fmpy_opts base = {1e-6, 100.0, interval, false, false, NULL};
    fmpy_result r0, r1, r2, r3;
    simulate_fmu(uri, &base, &r0);
    CHECK(!r0.raised && r0.steps == 1000, "1000 steps (%d)", r0.steps);
    CHECK(r0.rtol == 1e-6, "the experiment's tolerance became rtol (%g)", r0.rtol);
    rel_check_steady(&r0.first, &r0.last, 1.54, "FMPy default run");
    CHECK(PY.messages == 0 && PY.bad == 0, "debug_logging off: silent (%d): %s", PY.messages, PY.last);

    /* debug_logging=True and an input signal held at zero, re-applied before every step */
    fmpy_opts o = base;
    o.debug_logging = true;
    o.with_inputs = true;
    simulate_fmu(uri, &o, &r1);
    CHECK(!r1.raised && r1.steps == 1000, "1000 steps with inputs (%d)", r1.steps);
    rel_check_steady(&r1.first, &r1.last, 1.54, "FMPy run with inputs");
    CHECK(PY.messages > 0 && PY.bad == 0 && PY.not_utf8 == 0 && PY.errors == 0,
          "debug logging: %d messages, %d bad, %d not UTF-8, %d errors: %s", PY.messages, PY.bad,
          PY.not_utf8, PY.errors, PY.last);

    /* a failing run: simulate_fmu raises and abandons the instance ... */
    o = base;
    o.debug_logging = true;
    o.bad_coef = "Xuu";
    simulate_fmu(uri, &o, &r2);
    /* the FMU does not ask to terminate (fmi2Terminated false), so FMPy retries the step in
       the failed-step state, which is illegal: fmi2Error, FMICallException */
    CHECK((r2.raised && r2.steps == 1) || (r2.terminated && r2.steps == 0),
          "the failed run ends: raised %d / terminated %d after %d steps", r2.raised,
          r2.terminated, r2.steps);
    CHECK(PY.errors >= 1 && PY.not_utf8 == 0 && PY.bad == 0, "the error reached Python: %s", PY.last);
    /* ... and the next simulate_fmu in the same process is unaffected */
    simulate_fmu(uri, &base, &r3);
    CHECK(!r3.raised && memcmp(&r3.last, &r0.last, sizeof r0.last) == 0,
          "a run after an abandoned instance is bit-identical to the first run");
    if (r2.abandoned)
        F.FreeInstance(r2.abandoned); /* FMPy never does; freed here only for the leak checkers */
    rel_replay_close(&F, tree);
    return tu_finish("reliability.replay_fmpy");
}
