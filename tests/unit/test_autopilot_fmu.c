/* The Autopilot FMU's FMI layer, linked statically: the generated modelDescription.xml
 * agrees with the runtime variable by variable (one table), the state machine, set/get
 * rules, the step against the pure-C controller (bit-identical), FMU states (replay,
 * serialization round trip, corruption), the waypoint file and tunable-parameter checks. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include "testutil.h"
#include "ap_fmu.h"

#define MD_PATH AUV_BINARY_DIR "/fmu/Autopilot/modelDescription.xml"

typedef struct { int errors; char last[1024]; } logsink;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st, fmi2String cat,
                   fmi2String msg, ...)
{
    logsink *L = env;
    (void)name; (void)cat;
    if (st >= fmi2Error && L) {
        L->errors++;
        snprintf(L->last, sizeof L->last, "%s", msg);
    }
}

static logsink sink_of(void) { logsink s = {0, ""}; return s; }

static fmi2Component make(logsink *L, const char *resources)
{
    const fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, L};
    return fmi2Instantiate("ap", fmi2CoSimulation, ap_fmu_guid, resources, &cb, fmi2False,
                           fmi2False);
}

static const char *xattr(xmlNode *n, const char *a, char *buf, size_t len)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)a);
    if (!v) return NULL;
    snprintf(buf, len, "%s", (const char *)v);
    xmlFree(v);
    return buf;
}

/* Every ScalarVariable of the generated description is known to the runtime with the same
 * type, causality and variability, and its start equals the value the FMU reports. */
static void test_description_matches_runtime(void)
{
    xmlDoc *doc = xmlReadFile(MD_PATH, NULL, XML_PARSE_NONET);
    CHECK(doc != NULL, "read %s", MD_PATH);
    if (!doc) return;
    logsink L = sink_of();
    fmi2Component c = make(&L, NULL);
    CHECK(c != NULL, "instantiate");
    if (!c) { xmlFreeDoc(doc); return; }
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK, "enter init");
    ap_instance *I = ap_of(c);
    int nvars = 0, nstart = 0, nout = 0;
    char guid[64];
    xmlNode *root = xmlDocGetRootElement(doc);
    CHECK(xattr(root, "guid", guid, sizeof guid) && strcmp(guid, ap_fmu_guid) == 0,
          "GUID of the description is the binary's");
    for (xmlNode *mv = root->children; mv; mv = mv->next) {
        if (mv->type != XML_ELEMENT_NODE) continue;
        if (!xmlStrcmp(mv->name, (const xmlChar *)"ModelStructure")) {
            for (xmlNode *o = mv->children; o; o = o->next)
                if (o->type == XML_ELEMENT_NODE && !xmlStrcmp(o->name, (const xmlChar *)"Outputs"))
                    for (xmlNode *u = o->children; u; u = u->next)
                        if (u->type == XML_ELEMENT_NODE) {
                            char dep[64];
                            nout++;
                            CHECK(xattr(u, "dependencies", dep, sizeof dep) && dep[0] == '\0',
                                  "outputs have no direct feedthrough");
                        }
        }
        if (xmlStrcmp(mv->name, (const xmlChar *)"ModelVariables")) continue;
        for (xmlNode *sv = mv->children; sv; sv = sv->next) {
            if (sv->type != XML_ELEMENT_NODE) continue;
            nvars++;
            char name[128], vrs[32], caus[32], var[32], st[256];
            xattr(sv, "name", name, sizeof name);
            xattr(sv, "valueReference", vrs, sizeof vrs);
            xattr(sv, "causality", caus, sizeof caus);
            xattr(sv, "variability", var, sizeof var);
            unsigned vr = (unsigned)strtoul(vrs, NULL, 10);
            xmlNode *t = sv->children;
            while (t && t->type != XML_ELEMENT_NODE) t = t->next;
            if (!t) { CHECK(0, "%s has no type element", name); continue; }
            fmic_type ty = !xmlStrcmp(t->name, (const xmlChar *)"Real") ? FMIC_REAL
                         : !xmlStrcmp(t->name, (const xmlChar *)"Integer") ? FMIC_INTEGER
                         : !xmlStrcmp(t->name, (const xmlChar *)"Boolean") ? FMIC_BOOLEAN : FMIC_STRING;
            const fmic_var *d = ap_fmu_find(I->vars, ty, vr);
            CHECK(d != NULL, "%s (vr %u) known to the runtime", name, vr);
            if (!d) continue;
            CHECK(strcmp(d->name, name) == 0, "name %s vs %s", d->name, name);
            CHECK(strcmp(fmic_causality_name(d->causality), caus) == 0, "%s causality", name);
            CHECK(strcmp(fmic_variability_name(d->variability), var) == 0, "%s variability", name);
            if (!xattr(t, "start", st, sizeof st)) continue;
            nstart++;
            fmi2ValueReference v = vr;
            if (ty == FMIC_REAL) {
                double x = NAN;
                CHECK(fmi2GetReal(c, &v, 1, &x) == fmi2OK, "get %s", name);
                CHECK_NEAR(x, strtod(st, NULL), 0, name);
            } else if (ty == FMIC_INTEGER) {
                int x = -99;
                CHECK(fmi2GetInteger(c, &v, 1, &x) == fmi2OK, "get %s", name);
                CHECK(x == atoi(st), "%s start %s vs %d", name, st, x);
            } else if (ty == FMIC_STRING) {
                fmi2String x = NULL;
                CHECK(fmi2GetString(c, &v, 1, &x) == fmi2OK && x && strcmp(x, st) == 0,
                      "%s start", name);
            }
        }
    }
    printf("modelDescription: %d variables (%d with start), %d outputs; table has %d\n", nvars,
           nstart, nout, (int)AP_NVARS);
    CHECK(nvars == AP_NVARS, "description lists the whole table (%d vs %d)", nvars, (int)AP_NVARS);
    CHECK(nout == 11, "11 outputs (%d)", nout);
    fmi2FreeInstance(c);
    xmlFreeDoc(doc);
}

static void test_instantiate_and_states(void)
{
    logsink L = sink_of();
    const fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, &L};
    CHECK(fmi2Instantiate("a", fmi2CoSimulation, "{wrong}", NULL, &cb, 0, 0) == NULL, "bad GUID");
    CHECK(fmi2Instantiate("a", fmi2ModelExchange, ap_fmu_guid, NULL, &cb, 0, 0) == NULL, "ME refused");
    CHECK(strcmp(fmi2GetVersion(), "2.0") == 0 && strcmp(fmi2GetTypesPlatform(), "default") == 0,
          "version and platform");
    fmi2Component c = make(&L, "file:///nonexistent/dir/");
    CHECK(c != NULL, "instantiate with an odd resource URI");
    if (!c) return;
    CHECK(fmi2DoStep(c, 0, 0.1, 1) == fmi2Error, "DoStep before initialization is illegal");
    fmi2FreeInstance(c);

    c = make(&L, NULL);
    CHECK(fmi2SetupExperiment(c, 0, 0, 10.0, 0, 0) == fmi2OK, "setup, start 10 s");
    const fmi2ValueReference vr_mode = 1, vr_depth = 10, vr_wp1 = 100, vr_x = 1000, vr_dr = 2000;
    int mode = 0;
    CHECK(fmi2SetInteger(c, &vr_mode, 1, &mode) == fmi2OK, "set fixed parameter when instantiated");
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK, "enter init");
    double nan = NAN;
    L.errors = 0;
    CHECK(fmi2SetReal(c, &vr_x, 1, &nan) == fmi2Error && L.errors == 1, "NaN input rejected");
    fmi2Reset(c);
    CHECK(fmi2SetupExperiment(c, 0, 0, 10.0, 0, 0) == fmi2OK, "setup again after reset");
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK, "enter init after reset");
    double dr0;
    CHECK(fmi2GetReal(c, &vr_dr, 1, &dr0) == fmi2OK && dr0 == 0.0, "initial rudder 0");
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK, "exit init");
    double v = 3.0;
    CHECK(fmi2SetReal(c, &vr_depth, 1, &v) == fmi2OK, "tunable parameter in step mode");
    CHECK(fmi2SetReal(c, &vr_wp1, 1, &v) == fmi2Error, "fixed parameter in step mode refused");
    fmi2Reset(c);
    fmi2SetupExperiment(c, 0, 0, 10.0, 0, 0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    CHECK(fmi2DoStep(c, 10.0, 0.0, 1) == fmi2OK, "zero step is a no-op");
    CHECK(fmi2DoStep(c, 10.0, -0.1, 1) == fmi2Error, "negative step refused");
    fmi2Reset(c);
    fmi2SetupExperiment(c, 0, 0, 10.0, 0, 0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    const fmi2ValueReference vr_nmin = 54;
    v = 100.0;
    CHECK(fmi2SetReal(c, &vr_nmin, 1, &v) == fmi2OK, "n_min tunable");
    L.errors = 0;
    CHECK(fmi2DoStep(c, 10.0, 0.1, 1) == fmi2Error, "n_min > n_max caught at the next step");
    CHECK(strstr(L.last, "n_min") != NULL, "message names n_min: %s", L.last);
    fmi2FreeInstance(c);

    c = make(&L, NULL);
    fmi2EnterInitializationMode(c);
    mode = 5;
    fmi2Reset(c);
    CHECK(fmi2SetInteger(c, &vr_mode, 1, &mode) == fmi2OK, "mode 5 can be set");
    fmi2EnterInitializationMode(c);
    CHECK(fmi2ExitInitializationMode(c) == fmi2Error, "but mode 5 is rejected at exit");
    fmi2FreeInstance(c);
    fmi2FreeInstance(NULL);
}

/* Inputs at step k of a made-up but deterministic trajectory. */
static void inputs_at(int k, double in[8])
{
    const double t = 0.05 * k;
    in[0] = 1.5 * t;
    in[1] = 3.0 * sin(0.05 * t);
    in[2] = 2.0 * (1.0 - exp(-t / 20.0));
    in[3] = -0.03 * sin(0.3 * t);
    in[4] = 0.2 * sin(0.1 * t) + (k > 200 ? 6.0 : 0.0);   /* a wrap jump */
    in[5] = 1.4 + 0.1 * sin(0.2 * t);
    in[6] = -0.009 * cos(0.3 * t);
    in[7] = 0.02 * cos(0.1 * t);
}

static const fmi2ValueReference VR_IN[8] = {1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007};
static const fmi2ValueReference VR_OUT[8] = {2000, 2001, 2002, 2003, 2004, 2005, 2006, 2007};

static fmi2Component init_waypoint_instance(logsink *L)
{
    fmi2Component c = make(L, NULL);
    const fmi2ValueReference vrs[] = {1, 63};
    const int iv[] = {1, 3};
    fmi2SetInteger(c, vrs, 2, iv);
    const fmi2ValueReference wvr[] = {100, 101, 102, 200, 201, 202, 300, 301, 302};
    const double wv[] = {40, 40, 0, 0, 30, 30, 3, 6, 2};
    fmi2SetReal(c, wvr, 9, wv);
    fmi2SetupExperiment(c, 0, 0, 0.0, 0, 0);
    fmi2EnterInitializationMode(c);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK, "waypoint instance initialised");
    return c;
}

/* The FMU's step is exactly ap_step of the pure-C controller with the same values. */
static void test_step_equals_core(void)
{
    logsink L = sink_of();
    fmi2Component c = init_waypoint_instance(&L);
    ap_params p;
    ap_params_default(&p);
    p.mode = 1;
    p.wp.count = 3;
    const double wx[] = {40, 40, 0}, wy[] = {0, 30, 30}, wz[] = {3, 6, 2};
    for (int i = 0; i < 3; i++) { p.wp.x[i] = wx[i]; p.wp.y[i] = wy[i]; p.wp.z[i] = wz[i]; }
    ap_state s;
    ap_reset(&p, &s);
    int same = 1, k;
    for (k = 0; k < 600; k++) {
        double in[8], out[8];
        inputs_at(k, in);
        fmi2SetReal(c, VR_IN, 8, in);
        if (fmi2DoStep(c, 0.05 * k, 0.05, 1) != fmi2OK) { same = 0; break; }
        fmi2GetReal(c, VR_OUT, 8, out);
        const ap_inputs ai = {in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7]};
        ap_step(&p, &s, &ai, 0.05);
        const double ref[8] = {s.out.delta_r, s.out.delta_s, s.out.n, s.out.theta_cmd,
                               s.out.psi_cmd, s.out.z_cmd, s.out.U_cmd, s.out.cross_track};
        if (memcmp(out, ref, sizeof ref) != 0) same = 0;
        int aw;
        const fmi2ValueReference vaw = 2008;
        fmi2GetInteger(c, &vaw, 1, &aw);
        if (aw != s.out.active_waypoint) same = 0;
    }
    CHECK(same, "FMU outputs bit-identical to ap_step over %d steps", k);
    double t;
    CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK, "last successful time");
    CHECK_NEAR(t, 0.05 * 600, 1e-9, "time advanced");
    CHECK(fmi2Terminate(c) == fmi2OK, "terminate");
    fmi2FreeInstance(c);
}

/* Runs steps k0..k1-1, storing the 8 Real outputs of each step in out. */
static void run_steps(fmi2Component c, int k0, int k1, double *out)
{
    for (int k = k0; k < k1; k++) {
        double in[8];
        inputs_at(k, in);
        fmi2SetReal(c, VR_IN, 8, in);
        fmi2DoStep(c, 0.05 * k, 0.05, 0);
        fmi2GetReal(c, VR_OUT, 8, out + 8 * (k - k0));
    }
}

static void test_fmu_state(void)
{
    logsink L = sink_of();
    fmi2Component c = init_waypoint_instance(&L);
    enum { K = 150, N = 300 };
    double *a = calloc(8 * N, sizeof *a), *b = calloc(8 * N, sizeof *b), *d = calloc(8 * N, sizeof *d);
    run_steps(c, 0, K, a);
    fmi2FMUstate st = NULL;
    CHECK(fmi2GetFMUstate(c, &st) == fmi2OK && st, "get state");
    run_steps(c, K, N, a);
    CHECK(fmi2SetFMUstate(c, st) == fmi2OK, "set state");
    run_steps(c, K, N, b);
    CHECK(memcmp(a, b, 8 * (N - K) * sizeof *a) == 0, "replay from the state is bit-identical");
    size_t size = 0;
    CHECK(fmi2SerializedFMUstateSize(c, st, &size) == fmi2OK && size > 0, "size %zu", size);
    fmi2Byte *buf = malloc(size);
    CHECK(fmi2SerializeFMUstate(c, st, buf, size) == fmi2OK, "serialize");
    CHECK(fmi2SerializeFMUstate(c, st, buf, size - 1) == fmi2Error, "short buffer refused");

    /* a fresh instance continues from the deserialized state exactly */
    fmi2Component c2 = make(&L, NULL);
    fmi2FMUstate st2 = NULL;
    CHECK(fmi2DeSerializeFMUstate(c2, buf, size, &st2) == fmi2OK, "deserialize");
    CHECK(fmi2SetFMUstate(c2, st2) == fmi2OK, "set deserialized state in a new instance");
    run_steps(c2, K, N, d);
    CHECK(memcmp(a, d, 8 * (N - K) * sizeof *a) == 0, "deserialized state continues bit-identically");

    /* corruption anywhere is detected, never applied */
    int detected = 0, tried = 0;
    for (size_t i = 0; i < size; i += size / 37 + 1) {
        fmi2Byte *bad = malloc(size);
        memcpy(bad, buf, size);
        bad[i] ^= 0x5a;
        fmi2FMUstate s3 = NULL;
        L.errors = 0;
        fmi2Component c3 = make(&L, NULL);
        tried++;
        if (fmi2DeSerializeFMUstate(c3, bad, size, &s3) == fmi2Error) detected++;
        fmi2FreeFMUstate(c3, &s3);
        fmi2FreeInstance(c3);
        free(bad);
    }
    CHECK(detected == tried, "corrupted states rejected (%d of %d)", detected, tried);
    fmi2FMUstate s4 = NULL;
    fmi2Component c4 = make(&L, NULL);
    CHECK(fmi2DeSerializeFMUstate(c4, buf, size / 2, &s4) == fmi2Error, "truncated state rejected");
    fmi2FreeInstance(c4);
    printf("FMU state: %zu bytes; replay and deserialized continuation bit-identical; %d/%d "
           "corruptions detected\n", size, detected, tried);
    CHECK(fmi2FreeFMUstate(c, &st) == fmi2OK && st == NULL, "free state");
    fmi2FreeFMUstate(c2, &st2);
    fmi2FreeInstance(c2);
    fmi2FreeInstance(c);
    free(buf);
    free(a);
    free(b);
    free(d);
}

static void test_waypoint_file(void)
{
    logsink L = sink_of();
    char uri[512];
    snprintf(uri, sizeof uri, "file://%s/fmu/Autopilot/resources/", AUV_BINARY_DIR);
    fmi2Component c = make(&L, uri);
    const fmi2ValueReference vr_file = 62, vr_count = 63, vr_x1 = 100, vr_x7 = 106;
    fmi2String f = "survey_lawnmower.csv";
    CHECK(fmi2SetString(c, &vr_file, 1, &f) == fmi2OK, "packaged waypoint file accepted: %s", L.last);
    fmi2String bad = "no_such_file.csv";
    CHECK(fmi2SetString(c, &vr_file, 1, &bad) == fmi2Error, "missing file refused at SetString");
    fmi2FreeInstance(c);
    c = make(&L, uri);
    CHECK(fmi2SetString(c, &vr_file, 1, &f) == fmi2OK, "set again");
    fmi2EnterInitializationMode(c);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK, "exit init with the file");
    int n = 0;
    double x1 = 0, x7 = 1;
    fmi2GetInteger(c, &vr_count, 1, &n);
    fmi2GetReal(c, &vr_x1, 1, &x1);
    fmi2GetReal(c, &vr_x7, 1, &x7);
    CHECK(n == 7, "7 waypoints from the file (%d)", n);
    CHECK_NEAR(x1, 100.0, 0, "first waypoint north 100 m");
    CHECK_NEAR(x7, 0.0, 0, "seventh waypoint north 0 m");
    fmi2String got = NULL;
    CHECK(fmi2GetString(c, &vr_file, 1, &got) == fmi2OK && got && strcmp(got, f) == 0, "get string");
    fmi2FreeInstance(c);
}

/* Host habits with FMU states: fmusim 0.0.39 hands fmi2FreeFMUstate the state itself
 * instead of its address, and libcosim leaves states for fmi2FreeInstance to release (the
 * sanitizer and valgrind builds of this test fail on a leak or a double free). */
static void test_fmu_state_host_habits(void)
{
    logsink L = sink_of();
    fmi2Component c = init_waypoint_instance(&L);
    double out[8 * 10];
    run_steps(c, 0, 10, out);
    fmi2FMUstate a = NULL, b = NULL, kept = NULL;
    CHECK(fmi2GetFMUstate(c, &a) == fmi2OK && a, "get state a");
    CHECK(fmi2GetFMUstate(c, &b) == fmi2OK && b && b != a, "get state b");
    CHECK(fmi2FreeFMUstate(c, (fmi2FMUstate *)a) == fmi2OK, "free given the state itself");
    CHECK(fmi2SetFMUstate(c, b) == fmi2OK, "the other state is still usable");
    CHECK(fmi2FreeFMUstate(c, &b) == fmi2OK && b == NULL, "free given its address");
    CHECK(fmi2GetFMUstate(c, &kept) == fmi2OK && kept, "a state the host never frees");
    fmi2FreeInstance(c); /* releases kept */
}

int main(void)
{
    test_description_matches_runtime();
    test_instantiate_and_states();
    test_step_equals_core();
    test_fmu_state();
    test_fmu_state_host_habits();
    test_waypoint_file();
    xmlCleanupParser();
    return tu_finish("test_autopilot_fmu");
}
