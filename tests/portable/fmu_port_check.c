/* fmu_port_check: the platform-dependent parts of the vehicle FMU, checked the same way on
 * linux64 and (cross-built, under Wine) on win64:
 *   - resource-location spellings, first as strings (fmic_uri_to_dir, Windows forms and UNC
 *     shares included), then through fmi2Instantiate: every spelling of the unpacked tree's
 *     resources/ must be used as given (no fallback), an empty one must find resources/ from
 *     the binary's own path;
 *   - a coefficient set and schema with CRLF line ends give the same run as the shipped ones;
 *   - coefficient_file given as an absolute path of this system (C:\... on Windows) is used;
 *   - FMU states: get, serialize, deserialize into another instance, and the continued runs
 *     are bit-identical;
 *   - bad input: wrong GUID, unknown value reference, NaN input, negative step;
 *   - 8 instances run at once in threads of their own, each bit-identical to a lone run.
 * The linux64 and win64 results are not compared here (portable.wine does that).
 *
 *   fmu_port_check TREE WORKDIR
 *
 * TREE is the unpacked REMUS100.fmu (any path: spaces and non-ASCII letters are the point),
 * WORKDIR a writable folder. Exit 0 when every check holds. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"
#include "fmi_common.h"
#include "port.h"

enum { VR_TRIM_SPEED = 30, VR_DELTA_R = 1000, VR_X = 2000, VR_PSI = 2005, VR_U = 2012 };
enum { NOUT = 3, NSTEP = 100 };

static int failures;

static void check(int ok, const char *fmt, ...) PORT_PRINTF(2, 3);
static void check(int ok, const char *fmt, ...)
{
    if (ok)
        return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "CHECK failed: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    failures++;
}

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2DoStepTYPE *step;
    fmi2GetRealTYPE *get;
    fmi2SetRealTYPE *set;
    fmi2SetStringTYPE *set_string;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2GetFMUstateTYPE *get_state;
    fmi2FreeFMUstateTYPE *free_state;
    fmi2SerializedFMUstateSizeTYPE *state_size;
    fmi2SerializeFMUstateTYPE *serialize;
    fmi2DeSerializeFMUstateTYPE *deserialize;
    fmi2SetFMUstateTYPE *set_state;
    char guid[128];
} fmu_api;

/* The logger flags any fallback from the given resource location to the binary's own. */
typedef struct {
    int fell_back;
} log_env;

static void logger(fmi2ComponentEnvironment env, fmi2String inst, fmi2Status st,
                   fmi2String cat, fmi2String msg, ...)
{
    (void)inst;
    (void)cat;
    log_env *e = env;
    if (e && strstr(msg, "trying the shared object's directory"))
        e->fell_back = 1;
    if (st > fmi2Warning && getenv("FMU_PORT_CHECK_VERBOSE"))
        fprintf(stderr, "[log %d] %s\n", (int)st, msg);
}

static fmi2Component make(const fmu_api *F, const char *uri, log_env *env)
{
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, env};
    return F->instantiate("check", fmi2CoSimulation, F->guid, uri, &cb, fmi2False, fmi2True);
}

/* Initialises c at trim 1.54 m/s with delta_r = 0.1 and runs n steps of 0.05 s from t0,
 * outputs x, psi, U after each into out (NOUT per step); 0 when every call succeeded. */
static int init(const fmu_api *F, fmi2Component c)
{
    const fmi2ValueReference vr[] = {VR_TRIM_SPEED, VR_DELTA_R};
    const double v[] = {1.54, 0.1};
    return F->setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
                   F->set(c, vr, 2, v) == fmi2OK && F->enter(c) == fmi2OK &&
                   F->exit_init(c) == fmi2OK
               ? 0
               : -1;
}

static int run(const fmu_api *F, fmi2Component c, double t0, int n, double *out)
{
    const fmi2ValueReference vr[NOUT] = {VR_X, VR_PSI, VR_U};
    for (int k = 0; k < n; k++) {
        if (F->step(c, t0 + 0.05 * k, 0.05, fmi2True) != fmi2OK ||
            F->get(c, vr, NOUT, out + NOUT * k) != fmi2OK)
            return -1;
    }
    return 0;
}

/* ---- resource locations as strings ---------------------------------------------------- */

static void uri_case(const char *uri, const char *want)
{
    char out[512], err[512];
    int rc = fmic_uri_to_dir(uri, out, sizeof out, err, sizeof err);
    if (!want)
        check(rc != 0, "%s: accepted as %s, expected a refusal", uri, out);
    else
        check(rc == 0 && strcmp(out, want) == 0, "%s: gave %s, expected %s", uri,
              rc == 0 ? out : err, want);
}

static void check_uri_strings(void)
{
    uri_case("file:///C:/Users/a%20b/AppData/Local/Temp/x/resources",
             "C:/Users/a b/AppData/Local/Temp/x/resources/");
    uri_case("file:/C:/Users/x/resources", "C:/Users/x/resources/");
    uri_case("file://C:/Users/x/resources/", "C:/Users/x/resources/");
    uri_case("file:///C:\\Users\\x\\resources", "C:/Users/x/resources/");
    uri_case("file:///c:/Temp/%C3%A4%20%C3%B8", "c:/Temp/\xc3\xa4 \xc3\xb8/");
    uri_case("file://localhost/C:/x", "C:/x/");
    uri_case("C:\\Users\\x\\resources", "C:/Users/x/resources/");
    uri_case("file:///tmp/a%20b", "/tmp/a b/");
    uri_case("file:////tmp/x", "/tmp/x/");
    uri_case("file://localhost/tmp/x", "/tmp/x/");
    uri_case("file:relative/x", NULL);
    uri_case("http://host/x", NULL);
    /* UNC shares exist only on Windows; elsewhere a host name is refused */
    uri_case("file://server/share/x/resources", PORT_WINDOWS ? "//server/share/x/resources/" : NULL);
    uri_case("file://server\\share\\x", PORT_WINDOWS ? "//server/share/x/" : NULL);
}

/* ---- resource locations through fmi2Instantiate -------------------------------------- */

/* Percent-encodes what a URI may not hold raw: space, '%', non-ASCII bytes. */
static void encode(const char *in, char *out, size_t cap)
{
    size_t j = 0;
    for (const unsigned char *p = (const unsigned char *)in; *p && j + 4 < cap; p++) {
        if (*p == ' ' || *p == '%' || *p >= 0x80)
            j += (size_t)snprintf(out + j, cap - j, "%%%02X", *p);
        else
            out[j++] = (char)(*p == '\\' ? '/' : *p);
    }
    out[j] = '\0';
}

static void check_uri_instantiate(const fmu_api *F, const char *tree)
{
    char enc[2048], uris[7][2300];
    encode(tree, enc, sizeof enc);
    const char *lead = enc[0] == '/' ? "" : "/"; /* C:/x -> /C:/x */
    int n = 0;
    snprintf(uris[n++], sizeof uris[0], "file://%s%s/resources", lead, enc);
    snprintf(uris[n++], sizeof uris[0], "file:%s%s/resources/", lead, enc);
    snprintf(uris[n++], sizeof uris[0], "file://localhost%s%s/resources", lead, enc);
    snprintf(uris[n++], sizeof uris[0], "%s/resources", tree); /* a plain path */
    if (PORT_WINDOWS) {
        /* raw, as some Windows hosts write it: backslashes, nothing encoded */
        snprintf(uris[n++], sizeof uris[0], "file:///%s\\resources", tree);
        snprintf(uris[n++], sizeof uris[0], "file://%s\\resources", tree);
    }
    for (int i = 0; i < n; i++) {
        log_env env = {0};
        fmi2Component c = make(F, uris[i], &env);
        check(c != NULL, "instantiate with %s", uris[i]);
        check(!env.fell_back, "%s was not used (fell back to the binary's directory)", uris[i]);
        double out[NOUT];
        if (c) {
            check(init(F, c) == 0 && run(F, c, 0.0, 1, out) == 0, "run with %s", uris[i]);
            F->free_instance(c);
        }
    }
    /* no location: resources/ beside binaries/ of the binary's own path */
    fmi2Component c = make(F, "", NULL);
    check(c != NULL, "instantiate without a resource location (own path)");
    if (c)
        F->free_instance(c);
}

/* ---- CRLF ------------------------------------------------------------------------------ */

/* Copies src to dst with every LF as CRLF; 0 or -1. */
static int copy_crlf(const char *src, const char *dst)
{
    FILE *in = port_fopen(src, "rb"), *out = in ? port_fopen(dst, "wb") : NULL;
    int rc = in && out ? 0 : -1, ch;
    while (rc == 0 && (ch = fgetc(in)) != EOF)
        if ((ch == '\n' && fputc('\r', out) == EOF) || fputc(ch, out) == EOF)
            rc = -1;
    if (in && fclose(in) != 0)
        rc = -1;
    if (out && fclose(out) != 0)
        rc = -1;
    return rc;
}

static void check_crlf(const fmu_api *F, const char *tree, const char *work)
{
    char src[2048], dst[2048], enc[2048], uri[2200];
    snprintf(dst, sizeof dst, "%s/crlf resources \xc3\xa9", work);
    if (port_mkdir(dst) != 0) {
        check(0, "cannot make %s", dst);
        return;
    }
    const char *files[] = {"remus100.xml", "coeffset.xsd"};
    for (int i = 0; i < 2; i++) {
        snprintf(src, sizeof src, "%s/resources/%s", tree, files[i]);
        snprintf(dst, sizeof dst, "%s/crlf resources \xc3\xa9/%s", work, files[i]);
        check(copy_crlf(src, dst) == 0, "CRLF copy of %s", src);
    }
    snprintf(dst, sizeof dst, "%s/crlf resources \xc3\xa9", work);
    encode(dst, enc, sizeof enc);
    snprintf(uri, sizeof uri, "file://%s%s", enc[0] == '/' ? "" : "/", enc);
    double a[NOUT * NSTEP], b[NOUT * NSTEP];
    log_env env = {0};
    fmi2Component lf = make(F, "", NULL), crlf = make(F, uri, &env);
    check(crlf != NULL && !env.fell_back, "CRLF coefficient set at %s used", uri);
    if (lf && crlf) {
        check(init(F, lf) == 0 && run(F, lf, 0.0, NSTEP, a) == 0, "run (LF)");
        check(init(F, crlf) == 0 && run(F, crlf, 0.0, NSTEP, b) == 0, "run (CRLF)");
        check(memcmp(a, b, sizeof a) == 0, "CRLF set gives another run than the shipped one");
    }
    if (lf)
        F->free_instance(lf);
    if (crlf)
        F->free_instance(crlf);
}

/* coefficient_file as an absolute path of this system: WORKDIR as the host gave it (on
 * Windows a drive path with backslashes), to the CRLF copy check_crlf made there. */
static void check_coefficient_path(const fmu_api *F, const char *work)
{
    char file[2048];
    snprintf(file, sizeof file, "%s%ccrlf resources \xc3\xa9%cremus100.xml", work,
             PORT_WINDOWS ? '\\' : '/', PORT_WINDOWS ? '\\' : '/');
    check(port_path_is_absolute(file), "%s counts as absolute", file);
    check(!port_path_is_absolute("resources/x.xml") && !port_path_is_absolute("x.xml"),
          "relative paths count as relative");
    check(port_path_is_absolute("C:\\x.xml") == PORT_WINDOWS &&
              port_path_is_absolute("\\\\server\\share\\x.xml") == PORT_WINDOWS,
          "drive and UNC paths are absolute on Windows only");
    double a[NOUT * NSTEP], b[NOUT * NSTEP];
    fmi2Component lf = make(F, "", NULL), abs_set = make(F, "", NULL);
    const fmi2ValueReference vr_file = 1; /* coefficient_file */
    const fmi2String value = file;
    check(abs_set && F->set_string(abs_set, &vr_file, 1, &value) == fmi2OK,
          "coefficient_file = %s accepted", file);
    if (lf && abs_set) {
        check(init(F, lf) == 0 && run(F, lf, 0.0, NSTEP, a) == 0, "run (packaged set)");
        check(init(F, abs_set) == 0 && run(F, abs_set, 0.0, NSTEP, b) == 0,
              "run (coefficient_file %s)", file);
        check(memcmp(a, b, sizeof a) == 0, "the set at %s gives another run", file);
    }
    if (lf)
        F->free_instance(lf);
    if (abs_set)
        F->free_instance(abs_set);
}

/* ---- FMU states and serialization ------------------------------------------------------ */

static void check_states(const fmu_api *F)
{
    fmi2Component a = make(F, "", NULL), b = make(F, "", NULL);
    if (!a || !b) {
        check(0, "instantiate for the state checks");
        return;
    }
    double first[NOUT * NSTEP], again[NOUT * NSTEP], other[NOUT * NSTEP], warm[NOUT * 20];
    check(init(F, a) == 0 && run(F, a, 0.0, 20, warm) == 0, "warm-up run");
    fmi2FMUstate s = NULL, s2 = NULL;
    size_t size = 0;
    check(F->get_state(a, &s) == fmi2OK && F->state_size(a, s, &size) == fmi2OK && size > 0,
          "get and size a state");
    unsigned char *buf = malloc(size ? size : 1);
    check(buf && F->serialize(a, s, (fmi2Byte *)buf, size) == fmi2OK, "serialize");
    check(run(F, a, 1.0, NSTEP, first) == 0, "run after the state");
    check(F->set_state(a, s) == fmi2OK && run(F, a, 1.0, NSTEP, again) == 0, "run again from it");
    check(memcmp(first, again, sizeof first) == 0, "set state: the repeated run differs");
    check(init(F, b) == 0, "init the second instance");
    check(F->deserialize(b, (const fmi2Byte *)buf, size, &s2) == fmi2OK &&
              F->set_state(b, s2) == fmi2OK && run(F, b, 1.0, NSTEP, other) == 0,
          "deserialize into another instance and run");
    check(memcmp(first, other, sizeof first) == 0, "deserialized state: the run differs");
    /* a damaged blob is refused */
    fmi2FMUstate bad = NULL;
    if (buf && size > 16) {
        buf[size / 2] ^= 0x5a;
        check(F->deserialize(b, (const fmi2Byte *)buf, size, &bad) > fmi2Warning,
              "a damaged state blob was accepted");
        if (bad)
            F->free_state(b, &bad);
    }
    free(buf);
    if (s)
        F->free_state(a, &s);
    if (s2)
        F->free_state(b, &s2);
    F->free_instance(a);
    F->free_instance(b);
}

/* ---- bad input ------------------------------------------------------------------------- */

static void check_bad_input(const fmu_api *F)
{
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    check(F->instantiate("bad", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", "",
                         &cb, fmi2False, fmi2False) == NULL,
          "a wrong GUID was accepted");
    fmi2Component c = make(F, "", NULL);
    if (!c) {
        check(0, "instantiate for the bad-input checks");
        return;
    }
    const fmi2ValueReference unknown = 987654;
    double v = 1.0, nan_v = NAN;
    check(F->set(c, &unknown, 1, &v) > fmi2Warning, "an unknown value reference was accepted");
    F->free_instance(c);
    c = make(F, "", NULL);
    const fmi2ValueReference dr = VR_DELTA_R;
    check(c && init(F, c) == 0, "init after an error");
    if (c) {
        check(F->set(c, &dr, 1, &nan_v) > fmi2OK, "a NaN input was accepted");
        F->free_instance(c);
    }
    c = make(F, "", NULL);
    if (c) {
        check(init(F, c) == 0 && F->step(c, 0.0, -0.05, fmi2True) > fmi2Warning,
              "a negative step was accepted");
        F->free_instance(c);
    }
}

/* ---- threads --------------------------------------------------------------------------- */

enum { NTHREADS = 8 };

typedef struct {
    const fmu_api *F;
    double out[NOUT * NSTEP];
    int ok;
} thread_arg;

static void thread_run(void *p)
{
    thread_arg *a = p;
    fmi2Component c = make(a->F, "", NULL);
    a->ok = c && init(a->F, c) == 0 && run(a->F, c, 0.0, NSTEP, a->out) == 0;
    if (c)
        a->F->free_instance(c);
}

static void check_threads(const fmu_api *F)
{
    static thread_arg lone, args[NTHREADS];
    lone.F = F;
    /* the lone run in a thread too: on win64, mingw-w64's sin, cos, exp, pow, atan2 and expm1
     * use x87 instructions, whose last bits follow the calling thread's x87 precision, and a
     * mingw program's main thread runs at 64 bits while new threads get Windows' 53 */
    void *lone_ptr = &lone;
    check(port_run_threads(1, thread_run, &lone_ptr) == 0 && lone.ok, "lone run");
    void *ptrs[NTHREADS];
    for (int i = 0; i < NTHREADS; i++) {
        args[i].F = F;
        ptrs[i] = &args[i];
    }
    check(port_run_threads(NTHREADS, thread_run, ptrs) == 0, "start %d threads", NTHREADS);
    for (int i = 0; i < NTHREADS; i++) {
        int k = 0;
        while (k < NOUT * NSTEP && args[i].out[k] == lone.out[k])
            k++;
        check(args[i].ok, "thread %d: the run failed", i);
        check(k == NOUT * NSTEP, "thread %d: output %d of step %d is %.17g, alone %.17g", i,
              k % NOUT, k / NOUT, k < NOUT * NSTEP ? args[i].out[k] : 0.0,
              k < NOUT * NSTEP ? lone.out[k] : 0.0);
    }
}

/* ---- main ------------------------------------------------------------------------------ */

static int load(fmu_api *F, void *lib, const char *tree)
{
    void **slots[] = {(void **)&F->instantiate, (void **)&F->setup, (void **)&F->enter,
                      (void **)&F->exit_init, (void **)&F->step, (void **)&F->get,
                      (void **)&F->set, (void **)&F->set_string, (void **)&F->free_instance,
                      (void **)&F->get_state,
                      (void **)&F->free_state, (void **)&F->state_size, (void **)&F->serialize,
                      (void **)&F->deserialize, (void **)&F->set_state};
    const char *names[] = {"fmi2Instantiate", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
                           "fmi2ExitInitializationMode", "fmi2DoStep", "fmi2GetReal", "fmi2SetReal",
                           "fmi2SetString", "fmi2FreeInstance", "fmi2GetFMUstate", "fmi2FreeFMUstate",
                           "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                           "fmi2DeSerializeFMUstate", "fmi2SetFMUstate"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        *slots[i] = port_dlsym(lib, names[i]); /* POSIX: symbol addresses convert to functions */
        if (!*slots[i]) {
            fprintf(stderr, "fmu_port_check: %s missing\n", names[i]);
            return -1;
        }
    }
    char path[2048], xml[8192];
    snprintf(path, sizeof path, "%s/modelDescription.xml", tree);
    FILE *f = port_fopen(path, "rb");
    size_t n = f ? fread(xml, 1, sizeof xml - 1, f) : 0;
    if (f && fclose(f) != 0)
        n = 0;
    xml[n] = '\0';
    const char *g = strstr(xml, " guid=\"");
    const char *e = g ? strchr(g + 7, '"') : NULL;
    if (!e || (size_t)(e - g - 7) >= sizeof F->guid) {
        fprintf(stderr, "fmu_port_check: no guid in %s\n", path);
        return -1;
    }
    memcpy(F->guid, g + 7, (size_t)(e - g - 7));
    F->guid[e - g - 7] = '\0';
    return 0;
}

int main(int argc, char **argv)
{
    if (port_utf8_args(&argc, &argv) != 0 || argc != 3) {
        fprintf(stderr, "usage: fmu_port_check TREE WORKDIR\n");
        return 2;
    }
    const char *tree = argv[1], *work = argv[2];
    check_uri_strings();
    char path[2048], err[600];
    snprintf(path, sizeof path, "%s/binaries/" PORT_FMI_PLATFORM "/REMUS100" PORT_SHLIB_SUFFIX, tree);
    void *lib = port_dlopen(path, err, sizeof err);
    fmu_api F;
    if (!lib || load(&F, lib, tree) != 0) {
        fprintf(stderr, "fmu_port_check: %s\n", lib ? "cannot use the FMU" : err);
        return 1;
    }
    check_uri_instantiate(&F, tree);
    check_crlf(&F, tree, work);
    check_coefficient_path(&F, work);
    check_states(&F);
    check_bad_input(&F);
    check_threads(&F);
    check(port_dlclose(lib) == 0, "unload");
    printf("fmu_port_check (%s): %s, %d check(s) failed\n", PORT_FMI_PLATFORM,
           failures ? "FAILED" : "all passed", failures);
    return failures ? 1 : 0;
}
