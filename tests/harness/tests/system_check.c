/* system_check TEST FMURUN FMUDIR WORKDIR: one harness.system.* ctest case. Runs
 * `fmurun --system` as a user would (fork/exec, private TMPDIR that must be empty again
 * afterwards) on systems of the Integrator test FMU (x' = g*u, exact for a held input)
 * written here at run time, and checks the CSV against closed-form solutions of the
 * discrete recurrences each master algorithm must produce:
 *   loop a' = b, b' = -a (a(0) = 1, b(0) = 0), step h:
 *     Jacobi       = explicit Euler:   a_k = r^k cos(k th), b_k = -r^k sin(k th),
 *                                      r = sqrt(1 + h^2), th = atan(h)
 *     Gauss-Seidel = symplectic Euler: a_k = (sin(k ph) - sin((k-1) ph)) / sin(ph),
 *                  (a first)           b_k = -h sin(k ph) / sin(ph), cos(ph) = 1 - h^2/2
 *   chain a' = 1 (a(0) = 0.25 m) -> b' = a in km:
 *     Jacobi b_k = h/1000 (0.25 k + h k(k-1)/2), Gauss-Seidel b_k = h/1000 (0.25 k + h k(k+1)/2)
 * never against numbers fmurun printed. Malformed systems must fail with their message. */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "check_util.h"
#include "zipwrite.h"

static const char *g_fmurun, *g_fmudir, *g_work; /* set once in main, read-only after */
static char *wpath(const char *name) { return cu_path(g_work, name); }

/* ---- running fmurun ---- */

static cu_result run_args(const char *const *args)
{
    const cu_fmurun how = {g_fmurun, g_work, NULL, 0};
    return cu_run(&how, args);
}

#define RUN(...) run_args((const char *const[]){__VA_ARGS__, NULL})

/* ---- the result CSV ---- */

typedef struct csv {
    size_t ncols, nrows;
    char **names;
    double *v; /* nrows x ncols */
} csv;

static void csv_free(csv *c)
{
    for (size_t i = 0; i < c->ncols; i++) free(c->names[i]);
    free(c->names);
    free(c->v);
    memset(c, 0, sizeof *c);
}

static int csv_read(const char *path, csv *c)
{
    memset(c, 0, sizeof *c);
    char *text = cu_read_text(path, NULL);
    if (!text) return -1;
    int rc = 0;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line && rc == 0; line = strtok_r(NULL, "\n", &save)) {
        size_t n = 1;
        for (char *p = line; *p; p++) n += *p == ',';
        if (!c->names) {
            c->ncols = n;
            c->names = calloc(n, sizeof *c->names);
            char *s2 = NULL;
            size_t i = 0;
            for (char *tok = strtok_r(line, ",", &s2); tok && i < n; tok = strtok_r(NULL, ",", &s2))
                c->names[i++] = strdup(tok);
            continue;
        }
        if (n != c->ncols) {
            rc = -1;
            break;
        }
        c->v = realloc(c->v, (c->nrows + 1) * c->ncols * sizeof *c->v);
        char *p = line;
        for (size_t i = 0; i < n; i++) {
            char *end;
            c->v[c->nrows * c->ncols + i] = strtod(p, &end);
            if (end == p || (*end != ',' && *end != '\0')) rc = -1;
            p = *end ? end + 1 : end;
        }
        c->nrows++;
    }
    free(text);
    return c->names ? rc : -1;
}

static double cv(const csv *c, size_t row, const char *name)
{
    for (size_t i = 0; i < c->ncols; i++)
        if (strcmp(c->names[i], name) == 0 && row < c->nrows) return c->v[row * c->ncols + i];
    return NAN;
}

static bool has_col(const csv *c, const char *name)
{
    for (size_t i = 0; i < c->ncols; i++)
        if (strcmp(c->names[i], name) == 0) return true;
    return false;
}

static bool near(double a, double b, double tol) { return fabs(a - b) <= tol * (1.0 + fabs(b)); }

/* ---- writing systems ---- */

#define NS                                                                                  \
    "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" "                \
    "xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" "                     \
    "xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" "            \
    "xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\""

/* The Integrator's x and u as connectors (unit m, or km for IntegratorKm). */
#define XU(unit)                                                                                   \
    "<ssd:Connector name=\"x\" kind=\"output\"><ssc:Real unit=\"" unit "\"/></ssd:Connector>\n"   \
    "<ssd:Connector name=\"u\" kind=\"input\"><ssc:Real unit=\"" unit "\"/></ssd:Connector>\n"

#define PARAMS(body)                                                                                        \
    "<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>"                                    \
    "<ssv:ParameterSet version=\"1.0\" name=\"p\"><ssv:Parameters>\n" body                                  \
    "</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n"

#define REAL(name, value) "<ssv:Parameter name=\"" name "\"><ssv:Real value=\"" value "\"/></ssv:Parameter>\n"

#define EXPERIMENT(stop, step)                                                                         \
    "<ssd:DefaultExperiment startTime=\"0\" stopTime=\"" stop "\"><ssd:Annotations>"                   \
    "<ssc:Annotation type=\"com.opensimulationplatform\"><osp:Algorithm>"                               \
    "<osp:FixedStepAlgorithm baseStepSize=\"" step "\"/></osp:Algorithm></ssc:Annotation>"              \
    "</ssd:Annotations></ssd:DefaultExperiment>\n"

/* Writes WORK/name from a printf template whose %1$s... are FMU sources. */
static char *write_ssd(const char *name, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static char *write_ssd(const char *name, const char *fmt, ...)
{
    char buf[32768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char *p = wpath(name);
    cu_write_text(p, buf);
    return p;
}

static char *fmu(const char *id) { return cu_fmu_path(g_fmudir, id); }

/* The loop a' = b, b' = -a: a.x -> b.u through factor -1, b.x -> a.u. first names the
 * component listed first. */
static const char LOOP[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<ssd:SystemStructureDescription version=\"1.0\" name=\"loop\" " NS ">\n"
    "<ssd:System name=\"loop\"><ssd:Elements>\n"
    "<ssd:Component name=\"%s\" source=\"%s\"><ssd:Connectors>\n" XU("m") "</ssd:Connectors>\n%s</ssd:Component>\n"
    "<ssd:Component name=\"%s\" source=\"%s\"><ssd:Connectors>\n" XU("m") "</ssd:Connectors>\n%s</ssd:Component>\n"
    "</ssd:Elements><ssd:Connections>\n"
    "<ssd:Connection startElement=\"a\" startConnector=\"x\" endElement=\"b\" endConnector=\"u\">"
    "<ssc:LinearTransformation factor=\"-1\" offset=\"0\"/></ssd:Connection>\n"
    "<ssd:Connection startElement=\"b\" startConnector=\"x\" endElement=\"a\" endConnector=\"u\"/>\n"
    "</ssd:Connections></ssd:System>\n"
    "<ssd:Units><ssc:Unit name=\"m\"><ssc:BaseUnit m=\"1\"/></ssc:Unit></ssd:Units>\n" EXPERIMENT("2", "0.1")
    "</ssd:SystemStructureDescription>\n";

static const char A_START[] = PARAMS(REAL("x", "1"));

static char *loop_ssd(const char *name, bool b_first, const char *src)
{
    if (b_first) return write_ssd(name, LOOP, "b", src, "", "a", src, A_START);
    return write_ssd(name, LOOP, "a", src, A_START, "b", src, "");
}

/* Jacobi (explicit Euler) and Gauss-Seidel (symplectic Euler, a first) in closed form. */
static void loop_exact(bool gs, double h, unsigned k, double *a, double *b)
{
    if (!gs) {
        double r = pow(sqrt(1.0 + h * h), k), th = atan(h);
        *a = r * cos(k * th);
        *b = -r * sin(k * th);
        return;
    }
    double ph = acos(1.0 - h * h / 2.0), s = sin(ph);
    *a = (sin(k * ph) - sin(((double)k - 1.0) * ph)) / s;
    *b = -h * sin(k * ph) / s;
}

/* Checks a run of the loop with step h over [0, 2]: states against the closed forms,
 * inputs against the row semantics (b.u = -a at the same t for Jacobi, -a one step
 * later for Gauss-Seidel with a first; a.u = b always). */
static void check_loop(const char *csvpath, bool gs, double h, unsigned n)
{
    csv d;
    CHECK(csv_read(csvpath, &d) == 0, "cannot read %s", csvpath);
    CHECK(d.nrows == n + 1, "%zu rows, expected %u", d.nrows, n + 1);
    static const char *const want[] = {"time", "a.x", "a.u", "b.x", "b.u"};
    for (size_t i = 0; i < 5; i++) CHECK(has_col(&d, want[i]), "no column %s", want[i]);
    CHECK(d.ncols == 5, "%zu columns, expected time + the 4 connected connectors", d.ncols);
    double worst = 0.0;
    size_t bad = 0;
    for (unsigned k = 0; k < d.nrows; k++) {
        double a, b, a1, b1;
        loop_exact(gs, h, k, &a, &b);
        loop_exact(gs, h, k + 1, &a1, &b1);
        if (cv(&d, k, "time") != (double)k * h) bad++;
        double ea = fabs(cv(&d, k, "a.x") - a), eb = fabs(cv(&d, k, "b.x") - b);
        worst = fmax(worst, fmax(ea, eb));
        if (!near(cv(&d, k, "a.u"), cv(&d, k, "b.x"), 0.0)) bad++;
        double bu = cv(&d, k, "b.u");
        double want_bu = gs && k < n ? -a1 : -a;
        if (!near(bu, want_bu, 1e-12)) {
            if (bad < 3) fprintf(stderr, "row %u: b.u = %.17g, expected %.17g\n", k, bu, want_bu);
            bad++;
        }
    }
    fprintf(stderr, "%s, h=%g: worst |state - closed form| = %.3g over %zu rows\n", gs ? "Gauss-Seidel" : "Jacobi", h,
            worst, d.nrows);
    CHECK(worst < 1e-12, "states differ from the closed form by %.3g", worst);
    CHECK(bad == 0, "%zu bad times or inputs", bad);
    /* the two algorithms are far apart at the end: the test can tell them apart */
    double aj, bj, ag, bg;
    loop_exact(false, h, n, &aj, &bj);
    loop_exact(true, h, n, &ag, &bg);
    CHECK(fabs(aj - ag) + fabs(bj - bg) > 0.05, "Jacobi and Gauss-Seidel closed forms too close to tell apart");
    csv_free(&d);
}

static void t_loop_jacobi(void)
{
    char *f = fmu("Integrator"), *ssd = loop_ssd("loop.ssd", false, f), *o = wpath("out.csv");
    /* defaults: stop and step from the .ssd's DefaultExperiment and OSP annotation; Jacobi */
    cu_result r = RUN("--system", ssd, "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    check_loop(o, false, 0.1, 20);
    r = RUN("--system", ssd, "--master", "jacobi", "--step", "0.05", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    check_loop(o, false, 0.05, 40);
    free(f);
    free(ssd);
    free(o);
}

static void t_loop_gauss_seidel(void)
{
    char *f = fmu("Integrator"), *ssd = loop_ssd("loop.ssd", false, f), *o = wpath("out.csv");
    cu_result r = RUN("--system", ssd, "--master", "gauss-seidel", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    CHECK(strstr(r.err, "Gauss-Seidel order: a, b") != NULL, "no note of the order a, b");
    cu_free_result(&r);
    check_loop(o, true, 0.1, 20);
    free(f);
    free(ssd);
    free(o);
}

/* A loop is entered at the component listed first: b, then a. Recurrence computed here:
 * b_{k+1} = b_k - h a_k, a_{k+1} = a_k + h b_{k+1}. */
static void t_loop_order(void)
{
    char *f = fmu("Integrator"), *ssd = loop_ssd("loop_b_first.ssd", true, f), *o = wpath("out.csv");
    cu_result r = RUN("--system", ssd, "--master", "gs", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    CHECK(strstr(r.err, "Gauss-Seidel order: b, a") != NULL, "no note of the order b, a");
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "cannot read %s", o);
    CHECK(d.nrows == 21, "%zu rows", d.nrows);
    double a = 1.0, b = 0.0, h = 0.1, worst = 0.0;
    for (size_t k = 0; k < d.nrows; k++) {
        worst = fmax(worst, fmax(fabs(cv(&d, k, "a.x") - a), fabs(cv(&d, k, "b.x") - b)));
        b = b - h * a;
        a = a + h * b;
    }
    CHECK(worst < 1e-13, "differs from b-first Gauss-Seidel by %.3g", worst);
    double ag, bg;
    loop_exact(true, h, 20, &ag, &bg);
    CHECK(fabs(cv(&d, 20, "a.x") - ag) > 1e-3, "b-first order gives the a-first result");
    csv_free(&d);
    free(f);
    free(ssd);
    free(o);
}

/* ---- the chain: unit conversion m -> km, Integer and Boolean links, topological order ---- */

static const char CHAIN[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<ssd:SystemStructureDescription version=\"1.0\" name=\"chain\" " NS ">\n"
    "<ssd:System name=\"chain\"><ssd:Elements>\n"
    /* b is listed first: Gauss-Seidel must still step a first (a feeds b) */
    "<ssd:Component name=\"b\" source=\"%s\"><ssd:Connectors>\n" XU("km")
    "<ssd:Connector name=\"ticks_in\" kind=\"input\"><ssc:Integer/></ssd:Connector>\n"
    "<ssd:Connector name=\"flag_in\" kind=\"input\"><ssc:Boolean/></ssd:Connector>\n"
    "</ssd:Connectors></ssd:Component>\n"
    "<ssd:Component name=\"a\" source=\"%s\"><ssd:Connectors>\n" XU("m")
    "<ssd:Connector name=\"steps\" kind=\"output\"><ssc:Integer/></ssd:Connector>\n"
    "<ssd:Connector name=\"odd\" kind=\"output\"><ssc:Boolean/></ssd:Connector>\n"
    "</ssd:Connectors>\n"
    PARAMS("<ssv:Parameter name=\"u\"><ssv:Real value=\"1000\" unit=\"mm\"/></ssv:Parameter>\n"
           "<ssv:Parameter name=\"x\"><ssv:Real value=\"250\" unit=\"mm\"/></ssv:Parameter>\n" REAL("g", "3"))
    "</ssd:Component>\n"
    "</ssd:Elements><ssd:Connections>\n"
    "<ssd:Connection startElement=\"a\" startConnector=\"x\" endElement=\"b\" endConnector=\"u\"/>\n"
    "<ssd:Connection startElement=\"a\" startConnector=\"steps\" endElement=\"b\" endConnector=\"ticks_in\"/>\n"
    "<ssd:Connection startElement=\"a\" startConnector=\"odd\" endElement=\"b\" endConnector=\"flag_in\"/>\n"
    "</ssd:Connections></ssd:System>\n"
    "<ssd:Units>%s</ssd:Units>\n" EXPERIMENT("1", "0.1") "</ssd:SystemStructureDescription>\n";

static const char CHAIN_UNITS[] = "<ssc:Unit name=\"m\"><ssc:BaseUnit m=\"1\"/></ssc:Unit>"
                                  "<ssc:Unit name=\"km\"><ssc:BaseUnit m=\"1\" factor=\"1000\"/></ssc:Unit>";

static const char CHAIN_VARS[] = "a.x,b.x,b.u,a.steps,b.ticks_in,b.ticks_seen,a.odd,b.flag_seen,a.time_out,b.time_out";

static void check_chain(const char *path, bool gs, double h, unsigned n)
{
    csv d;
    CHECK(csv_read(path, &d) == 0, "cannot read %s", path);
    CHECK(d.nrows == n + 1, "%zu rows, expected %u", d.nrows, n + 1);
    CHECK(d.ncols == 11, "%zu columns, expected time + 10", d.ncols);
    size_t bad = 0;
    double worst = 0.0;
    for (unsigned k = 0; k < d.nrows; k++) {
        double t = (double)k * h, kk = k;
        double a = 0.25 + kk * h;
        double b = h / 1000.0 * (0.25 * kk + h * kk * (gs ? kk + 1.0 : kk - 1.0) / 2.0);
        worst = fmax(worst, fmax(fabs(cv(&d, k, "a.x") - a), fabs(cv(&d, k, "b.x") - b) * 1000.0));
        /* the input b was given for the step from t_k, in km */
        double bu = (gs && k < n ? 0.25 + (kk + 1.0) * h : a) / 1000.0;
        if (!near(cv(&d, k, "b.u"), bu, 1e-12)) bad++;
        double seen = gs ? kk : (k ? kk - 1.0 : 0.0);
        double ticks_in = gs && k < n ? kk + 1.0 : kk;
        if (cv(&d, k, "a.steps") != kk || cv(&d, k, "b.ticks_in") != ticks_in || cv(&d, k, "b.ticks_seen") != seen) {
            if (bad < 3)
                fprintf(stderr, "row %u: steps %g ticks_in %g ticks_seen %g, expected %g %g %g\n", k,
                        cv(&d, k, "a.steps"), cv(&d, k, "b.ticks_in"), cv(&d, k, "b.ticks_seen"), kk, ticks_in, seen);
            bad++;
        }
        double odd = k % 2 == 1, flag = gs ? odd : (k ? (k - 1) % 2 == 1 : 0.0);
        if (cv(&d, k, "a.odd") != odd || cv(&d, k, "b.flag_seen") != flag) bad++;
        if (!near(cv(&d, k, "a.time_out"), t, 1e-14) || !near(cv(&d, k, "b.time_out"), t, 1e-14)) bad++;
    }
    fprintf(stderr, "chain %s h=%g: worst state error %.3g (b in m)\n", gs ? "Gauss-Seidel" : "Jacobi", h, worst);
    CHECK(worst < 1e-12, "states differ from the closed form by %.3g", worst);
    CHECK(bad == 0, "%zu bad values", bad);
    csv_free(&d);
}

static void t_chain(void)
{
    char *fa = fmu("Integrator"), *fb = fmu("IntegratorKm"), *o = wpath("out.csv");
    char *ssd = write_ssd("chain.ssd", CHAIN, fb, fa, CHAIN_UNITS);
    /* the .ssd binds a.g = 3; --set overrides it */
    cu_result r = RUN("--system", ssd, "--set", "a.g=1", "--output-vars", CHAIN_VARS, "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    check_chain(o, false, 0.1, 10);
    r = RUN("--system", ssd, "--set", "a.g=1", "--master", "gauss-seidel", "--output-vars", CHAIN_VARS, "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    CHECK(strstr(r.err, "Gauss-Seidel order: a, b") != NULL, "a feeds b, so a goes first");
    cu_free_result(&r);
    check_chain(o, true, 0.1, 10);
    r = RUN("--system", ssd, "--set", "a.g=1", "--master", "gauss-seidel", "--step", "0.25", "--output-vars",
            CHAIN_VARS, "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    check_chain(o, true, 0.25, 4);
    /* without --set the binding g = 3 holds: a_k = 0.25 + 3 k h */
    r = RUN("--system", ssd, "--output-vars", "a.x", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0 && d.nrows == 11 && d.ncols == 2, "a.x only, 11 rows");
    CHECK(near(cv(&d, 10, "a.x"), 0.25 + 3.0, 1e-13), "a.x(1) = %.17g, expected 3.25 (g bound to 3)", cv(&d, 10, "a.x"));
    csv_free(&d);
    free(fa);
    free(fb);
    free(o);
    free(ssd);
}

/* The default columns: every connected connector, in .ssd order, named COMPONENT.CONNECTOR. */
static void t_default_columns(void)
{
    char *fa = fmu("Integrator"), *fb = fmu("IntegratorKm"), *o = wpath("out.csv");
    char *ssd = write_ssd("chain.ssd", CHAIN, fb, fa, CHAIN_UNITS);
    cu_result r = RUN("--system", ssd, "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    char *text = cu_read_text(o, NULL);
    CHECK(text && strncmp(text, "time,b.u,b.ticks_in,b.flag_in,a.x,a.steps,a.odd\n", 48) == 0, "header: %.80s",
          text ? text : "(none)");
    free(text);
    /* to stdout when no --output */
    r = RUN("--system", ssd, "--stop", "0.2");
    CHECK(r.code == 0 && strncmp(r.out, "time,b.u,", 9) == 0, "stdout: %.60s", r.out);
    size_t lines = 0;
    for (const char *p = r.out; *p; p++) lines += *p == '\n';
    CHECK(lines == 4, "%zu lines on stdout, expected header + 3 rows", lines);
    cu_free_result(&r);
    free(fa);
    free(fb);
    free(o);
    free(ssd);
}

/* The loop packed as an .ssp (and as an unpacked folder) gives the very same CSV. */
static void t_ssp(void)
{
    char *f = fmu("Integrator"), *o1 = wpath("ssd.csv"), *o2 = wpath("ssp.csv"), *o3 = wpath("dir.csv");
    char *ssd = loop_ssd("loop.ssd", false, f);
    cu_result r = RUN("--system", ssd, "--master", "gauss-seidel", "--output", o1);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    char *dir = wpath("loop_ssp");
    cu_rm_tree(dir);
    mkdir(dir, 0755);
    char *res = cu_path(dir, "resources");
    mkdir(res, 0755);
    char *inner = cu_path(res, "Integrator.fmu");
    CHECK(cu_copy_file(f, inner) == 0, "copy %s to %s", f, inner);
    char *inner_ssd = cu_path(dir, "SystemStructure.ssd");
    free(loop_ssd("loop_ssp/SystemStructure.ssd", false, "resources/Integrator.fmu"));
    char *ssp = wpath("loop.ssp");
    zw *z = zw_open(ssp);
    CHECK(z && zw_add_file(z, "SystemStructure.ssd", inner_ssd) == 0 &&
              zw_add_file(z, "resources/Integrator.fmu", inner) == 0 && zw_close(z) == 0,
          "cannot write %s", ssp);
    r = RUN("--system", ssp, "--master", "gauss-seidel", "--output", o2);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    r = RUN("--system", dir, "--master", "gauss-seidel", "--output", o3);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    char *t1 = cu_read_text(o1, NULL), *t2 = cu_read_text(o2, NULL), *t3 = cu_read_text(o3, NULL);
    CHECK(t1 && t2 && strcmp(t1, t2) == 0, ".ssp and .ssd runs differ");
    CHECK(t1 && t3 && strcmp(t1, t3) == 0, "folder and .ssd runs differ");
    check_loop(o2, true, 0.1, 20);
    free(t1);
    free(t2);
    free(t3);
    free(f);
    free(o1);
    free(o2);
    free(o3);
    free(ssd);
    free(dir);
    free(res);
    free(inner);
    free(inner_ssd);
    free(ssp);
}

/* A component that discards a step stops the system with exit 1; every complete row is kept. */
static void t_discard(void)
{
    char *f = fmu("Integrator"), *ssd = loop_ssd("loop.ssd", false, f), *o = wpath("out.csv");
    for (int gs = 0; gs < 2; gs++) {
        cu_result r = RUN("--system", ssd, "--master", gs ? "gauss-seidel" : "jacobi", "--set", "b.fail_at=0.35",
                           "--output", o);
        CHECK(r.code == 1, "exit %d, expected 1", r.code);
        CHECK(strstr(r.err, "component 'b': fmi2DoStep from t=0.30000000000000004") && strstr(r.err, "fmi2Discard"),
              "message names the component, the step and the status");
        cu_free_result(&r);
        csv d;
        CHECK(csv_read(o, &d) == 0, "cannot read %s", o);
        /* Jacobi writes the row at t before stepping; Gauss-Seidel after all stepped */
        size_t want = gs ? 3 : 4;
        CHECK(d.nrows == want, "%zu rows, expected %zu", d.nrows, want);
        for (unsigned k = 0; k < d.nrows; k++) {
            double a, b;
            loop_exact(gs, 0.1, k, &a, &b);
            CHECK(near(cv(&d, k, "a.x"), a, 1e-12) && near(cv(&d, k, "b.x"), b, 1e-12), "row %u", k);
        }
        csv_free(&d);
    }
    free(f);
    free(ssd);
    free(o);
}

/* ---- malformed systems and usage ---- */

/* Writes a two-component system around body (components a, b of the Integrator) and
 * expects fmurun to refuse it. */
static void expect_bad(const char *connectors_a, const char *connections, int code, const char *what)
{
    char *f = fmu("Integrator");
    char *ssd = write_ssd("bad.ssd",
                          "<?xml version=\"1.0\"?>\n<ssd:SystemStructureDescription version=\"1.0\" name=\"bad\" " NS ">\n"
                          "<ssd:System name=\"bad\"><ssd:Elements>\n"
                          "<ssd:Component name=\"a\" source=\"%s\"><ssd:Connectors>\n%s</ssd:Connectors></ssd:Component>\n"
                          "<ssd:Component name=\"b\" source=\"%s\"><ssd:Connectors>\n" XU("m")
                          "</ssd:Connectors></ssd:Component>\n"
                          "</ssd:Elements><ssd:Connections>\n%s</ssd:Connections></ssd:System>\n"
                          "</ssd:SystemStructureDescription>\n",
                          f, connectors_a, f, connections);
    cu_expect_fail(RUN("--system", ssd), code, what);
    free(ssd);
    free(f);
}

#define CONN(se, sc, ee, ec) \
    "<ssd:Connection startElement=\"" se "\" startConnector=\"" sc "\" endElement=\"" ee "\" endConnector=\"" ec "\"/>\n"

static void t_bad_xml(void)
{
    char *p = wpath("bad.ssd");
    cu_write_text(p, "<?xml version=\"1.0\"?>\n<ssd:SystemStructureDescription version=\"1.0\" " NS ">\n<ssd:System>\n");
    cu_expect_fail(RUN("--system", p), 3, "not a valid XML document");
    cu_write_text(p, "<?xml version=\"1.0\"?>\n<SystemStructureDescription version=\"1.0\" name=\"x\"/>\n");
    cu_expect_fail(RUN("--system", p), 3, "not an SSP system structure");
    cu_write_text(p, "<?xml version=\"1.0\"?>\n<!DOCTYPE x [<!ENTITY e \"e\">]>\n"
                  "<ssd:SystemStructureDescription version=\"1.0\" name=\"x\" " NS "/>\n");
    cu_expect_fail(RUN("--system", p), 3, "<!DOCTYPE> is not allowed");
    char *missing = wpath("nosuch.ssd");
    cu_expect_fail(RUN("--system", missing), 3, "cannot open");
    free(missing);
    free(p);
}

static void t_missing_component(void)
{
    /* a connection naming a component the system does not have */
    expect_bad(XU("m"), CONN("a", "x", "c", "u"), 3, "bad.ssd:13: connection a.x -> c.u: the system has no component 'c'");
    /* a component whose FMU is not there */
    char *p = write_ssd("bad.ssd", "<?xml version=\"1.0\"?>\n<ssd:SystemStructureDescription version=\"1.0\" "
                                   "name=\"bad\" " NS ">\n<ssd:System name=\"bad\"><ssd:Elements>\n"
                                   "<ssd:Component name=\"a\" source=\"resources/nosuch.fmu\"/>\n"
                                   "</ssd:Elements></ssd:System></ssd:SystemStructureDescription>\n");
    cu_expect_fail(RUN("--system", p), 3, "component 'a' (source \"resources/nosuch.fmu\"): cannot open");
    free(p);
}

static void t_unknown_connector(void)
{
    /* not declared in the .ssd */
    expect_bad(XU("m"), CONN("a", "x", "b", "v"), 3, "component 'b' declares no connector 'v'");
    /* declared, but the FMU has no such variable */
    expect_bad(XU("m") "<ssd:Connector name=\"y\" kind=\"output\"/>\n", CONN("a", "y", "b", "u"), 3,
               "connector 'y' of component 'a'");
    expect_bad(XU("m") "<ssd:Connector name=\"y\" kind=\"output\"/>\n", CONN("a", "y", "b", "u"), 3,
               "has no variable 'y'");
}

static void t_causality_mismatch(void)
{
    /* input to input */
    expect_bad(XU("m"), CONN("a", "u", "b", "u"), 3, "'a.u' is declared kind=\"input\" (line 6); a connection must "
                                                    "start at an output");
    /* output to output */
    expect_bad(XU("m"), CONN("a", "x", "b", "x"), 3, "a connection must end at an input");
    /* the .ssd's kind contradicts the FMU */
    expect_bad("<ssd:Connector name=\"u\" kind=\"output\"/>\n", CONN("a", "u", "b", "u"), 3,
               "connector 'u' of component 'a' is declared kind=\"output\" but the FMU's variable 'u' has "
               "causality=\"input\" (causality mismatch)");
}

static void t_type_mismatch(void)
{
    /* declared types disagree */
    expect_bad("<ssd:Connector name=\"steps\" kind=\"output\"><ssc:Integer/></ssd:Connector>\n",
               CONN("a", "steps", "b", "u"), 3, "type mismatch: the output is Integer, the input is Real");
    /* undeclared types: found from the FMUs */
    expect_bad("<ssd:Connector name=\"steps\" kind=\"output\"/>\n", CONN("a", "steps", "b", "u"), 3,
               "connection a.steps -> b.u: type mismatch: the output is Integer, the input is Real");
    /* declared type contradicts the FMU */
    expect_bad("<ssd:Connector name=\"steps\" kind=\"output\"><ssc:Real/></ssd:Connector>\n",
               CONN("a", "steps", "b", "u"), 3, "is declared Real but the FMU's variable is Integer");
    /* declared unit contradicts the FMU */
    expect_bad(XU("km"), CONN("a", "x", "b", "u"), 3, "is declared in unit 'km' but the FMU's variable is in 'm'");
}

static void t_structure_errors(void)
{
    expect_bad(XU("m"), CONN("a", "x", "b", "u") CONN("b", "x", "b", "u"), 3, "input 'b.u' is already connected");
    expect_bad(XU("m"), "<ssd:Connection startConnector=\"x\" endElement=\"b\" endConnector=\"u\"/>\n", 3,
               "connections to the system's own connectors (no startElement) are not supported");
    expect_bad(XU("m") XU("m"), "", 3, "component 'a' declares connector 'x' twice");
    /* units that differ need definitions */
    char *fa = fmu("Integrator"), *fb = fmu("IntegratorKm");
    char *ssd = write_ssd("chain.ssd", CHAIN, fb, fa, "<ssc:Unit name=\"m\"><ssc:BaseUnit m=\"1\"/></ssc:Unit>");
    cu_expect_fail(RUN("--system", ssd), 3, "does not define 'km'");
    free(ssd);
    ssd = write_ssd("chain.ssd", CHAIN, fb, fa,
                    "<ssc:Unit name=\"m\"><ssc:BaseUnit m=\"1\"/></ssc:Unit><ssc:Unit name=\"km\"><ssc:BaseUnit "
                    "s=\"1\"/></ssc:Unit>");
    cu_expect_fail(RUN("--system", ssd), 3, "not of the same kind");
    free(ssd);
    free(fa);
    free(fb);
}

static void t_binding_errors(void)
{
    char *f = fmu("Integrator");
    static const char T[] = "<?xml version=\"1.0\"?>\n<ssd:SystemStructureDescription version=\"1.0\" name=\"p\" " NS ">\n"
                            "<ssd:System name=\"p\"><ssd:Elements>\n<ssd:Component name=\"a\" source=\"%s\">\n%s"
                            "</ssd:Component>\n</ssd:Elements></ssd:System></ssd:SystemStructureDescription>\n";
    char *p = write_ssd("p.ssd", T, f, PARAMS(REAL("nosuch", "1")));
    cu_expect_fail(RUN("--system", p), 3, "p.ssd:6: parameter binding of component 'a': ");
    cu_expect_fail(RUN("--system", p), 3, "Integrator.fmu has no variable 'nosuch'");
    free(p);
    p = write_ssd("p.ssd", T, f, PARAMS("<ssv:Parameter name=\"g\"><ssv:Real value=\"2\" unit=\"deg\"/></ssv:Parameter>\n"));
    cu_expect_fail(RUN("--system", p), 3, "'deg' is neither that unit nor one of its display units");
    free(p);
    p = write_ssd("p.ssd", T, f, PARAMS("<ssv:Parameter name=\"g\"><ssv:Integer value=\"2\"/></ssv:Parameter>\n"));
    cu_expect_fail(RUN("--system", p), 3, "is given as Integer but the FMU's variable is Real");
    free(p);
    p = write_ssd("p.ssd", T, f, PARAMS("<ssv:Parameter name=\"time_out\"><ssv:Real value=\"2\"/></ssv:Parameter>\n"));
    cu_expect_fail(RUN("--system", p), 3, "is computed by the FMU and cannot be set");
    free(p);
    p = write_ssd("p.ssd", T, f,
                  PARAMS("<ssv:Parameter name=\"g\"><ssv:Real value=\"2\"/><ssv:Real value=\"3\"/></ssv:Parameter>\n"));
    cu_expect_fail(RUN("--system", p), 3, "parameter 'g' has more than one value element");
    free(p);
    /* an external .ssv file, and one that is missing */
    char *ssv = wpath("values.ssv");
    cu_write_text(ssv, "<?xml version=\"1.0\"?>\n<ssv:ParameterSet version=\"1.0\" name=\"v\" " NS ">\n<ssv:Parameters>\n"
                    "<ssv:Parameter name=\"x\"><ssv:Real value=\"0.5\"/></ssv:Parameter>\n"
                    "<ssv:Parameter name=\"u\"><ssv:Real value=\"2\"/></ssv:Parameter>\n"
                    "</ssv:Parameters></ssv:ParameterSet>\n");
    p = write_ssd("p.ssd", T, f,
                  "<ssd:ParameterBindings><ssd:ParameterBinding source=\"values.ssv\"/></ssd:ParameterBindings>\n");
    char *o = wpath("out.csv");
    cu_result r = RUN("--system", p, "--output-vars", "a.x", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0 && d.nrows == 11, "11 rows (the FMU's own DefaultExperiment: 1 s in 0.1 s)");
    CHECK(near(cv(&d, 10, "a.x"), 0.5 + 2.0, 1e-13), "x(1) = %.17g, expected 0.5 + 1 s * 2", cv(&d, 10, "a.x"));
    csv_free(&d);
    free(p);
    p = write_ssd("p.ssd", T, f,
                  "<ssd:ParameterBindings><ssd:ParameterBinding source=\"nosuch.ssv\"/></ssd:ParameterBindings>\n");
    cu_expect_fail(RUN("--system", p), 3, "parameter binding of component 'a': cannot open 'nosuch.ssv'");
    free(p);
    free(o);
    free(ssv);
    free(f);
}

static void t_ssp_hostile(void)
{
    char *f = fmu("Integrator"), *ssp = wpath("bad.ssp"), *ssd = wpath("SystemStructure.ssd");
    /* a source that climbs out of the archive */
    free(loop_ssd("SystemStructure.ssd", false, "../Integrator.fmu"));
    zw *z = zw_open(ssp);
    CHECK(z && zw_add_file(z, "SystemStructure.ssd", ssd) == 0 && zw_close(z) == 0, "zip");
    cu_expect_fail(RUN("--system", ssp), 3, "leaves the .ssp archive");
    /* an absolute source */
    free(loop_ssd("SystemStructure.ssd", false, f));
    z = zw_open(ssp);
    CHECK(z && zw_add_file(z, "SystemStructure.ssd", ssd) == 0 && zw_close(z) == 0, "zip");
    cu_expect_fail(RUN("--system", ssp), 3, "is an absolute path; inside an .ssp");
    /* a zip-slip entry: the same reader as for FMUs refuses it */
    z = zw_open(ssp);
    CHECK(z && zw_add_bytes(z, "../evil.txt", "x", 1, ZW_MODE_FILE) == 0 && zw_close(z) == 0, "zip");
    cu_expect_fail(RUN("--system", ssp), 3, "path traversal refused");
    z = zw_open(ssp);
    CHECK(z && zw_add_bytes(z, "resources/link", "/etc/passwd", 11, ZW_MODE_LINK) == 0 && zw_close(z) == 0, "zip");
    cu_expect_fail(RUN("--system", ssp), 3, "symbolic link");
    /* no SystemStructure.ssd */
    z = zw_open(ssp);
    CHECK(z && zw_add_file(z, "resources/Integrator.fmu", f) == 0 && zw_close(z) == 0, "zip");
    cu_expect_fail(RUN("--system", ssp), 3, "no SystemStructure.ssd at its top level");
    free(f);
    free(ssp);
    free(ssd);
}

static void t_usage(void)
{
    char *f = fmu("Integrator"), *ssd = loop_ssd("loop.ssd", false, f);
    cu_expect_fail(RUN(f, "--master", "jacobi"), 2, "--master needs --system");
    cu_expect_fail(RUN("--system", ssd, "--master", "newton"), 2, "expected jacobi or gauss-seidel");
    cu_expect_fail(RUN("--system", ssd, f), 2, "cannot be combined with an FMU argument");
    cu_expect_fail(RUN("--system", ssd, "--plot", "x.png"), 2, "--plot needs --output");
    cu_expect_fail(RUN("--system", ssd, "--input", "in.csv"), 2, "--input is not supported with --system");
    cu_expect_fail(RUN("--system", ssd, "--instance-name", "n"), 2, "--instance-name is not used with --system");
    cu_expect_fail(RUN("--system", ssd, "--set", "g=2"), 2, "name a variable as COMPONENT.NAME");
    cu_expect_fail(RUN("--system", ssd, "--set", "a.nosuch=2"), 2, "component 'a' has no variable 'nosuch'");
    cu_expect_fail(RUN("--system", ssd, "--set", "a.g=fast"), 2, "is not a number");
    cu_expect_fail(RUN("--system", ssd, "--output-vars", "a.x,c.x"), 2, "'c.x': with --system, name variables");
    cu_expect_fail(RUN("--system", ssd, "--output-vars", "a.x,a.x"), 2, "'a.x' is listed twice");
    cu_expect_fail(RUN("--system", ssd, "--output-vars", "a.label"), 2, "is a String");
    /* a step that does not divide the interval: the last one is shorter and ends at stop */
    char *o = wpath("out.csv");
    cu_result s = RUN("--system", ssd, "--step", "0.3", "--output", o);
    CHECK(s.code == 0, "exit %d", s.code);
    cu_free_result(&s);
    csv d;
    CHECK(csv_read(o, &d) == 0 && d.nrows == 8, "8 rows for 0, 0.3, ..., 1.8, 2");
    CHECK(cv(&d, 6, "time") == 6 * 0.3 && cv(&d, 7, "time") == 2.0, "times %.17g %.17g", cv(&d, 6, "time"),
          cv(&d, 7, "time"));
    csv_free(&d);
    free(o);
    cu_result r = RUN("--help");
    CHECK(r.code == 0 && strstr(r.out, "--master ALGORITHM") && strstr(r.out, "gauss-seidel") &&
              strstr(r.out, "COMPONENT.NAME"),
          "--help documents --system and --master");
    cu_free_result(&r);
    free(f);
    free(ssd);
}

/* The project's own system (REMUS 100 + Autopilot .ssp, path in $SYSTEM_CHECK_SSP): both
 * masters complete, and every connected pair in the CSV obeys the master's data flow
 * (Jacobi: input at t = output at t; Gauss-Seidel, vehicle first: the autopilot's inputs
 * at t are the vehicle's outputs at t + h, the vehicle's inputs the autopilot's at t). */
static void t_remus_autopilot(void)
{
    const char *ssp = getenv("SYSTEM_CHECK_SSP");
    CHECK(ssp && access(ssp, R_OK) == 0, "SYSTEM_CHECK_SSP (%s) is not a readable file", ssp ? ssp : "unset");
    if (!ssp) return;
    static const char *const sig[] = {"x", "y", "z", "theta", "psi", "U", "q", "r"};
    static const char *const cmd[] = {"delta_r", "delta_s", "n"};
    char *o = wpath("out.csv");
    double zend[2] = {NAN, NAN};
    for (int gs = 0; gs < 2; gs++) {
        cu_result r = RUN("--system", ssp, "--master", gs ? "gauss-seidel" : "jacobi", "--output", o);
        CHECK(r.code == 0, "exit %d", r.code);
        CHECK(!gs || strstr(r.err, "Gauss-Seidel order: vehicle, autopilot"), "order note");
        cu_free_result(&r);
        csv d;
        CHECK(csv_read(o, &d) == 0, "cannot read %s", o);
        CHECK(d.nrows == 2401 && d.ncols == 23, "%zu rows x %zu columns, expected 2401 x 23 (120 s in 0.05 s)",
              d.nrows, d.ncols);
        size_t bad = 0;
        for (size_t k = 0; k < d.nrows; k++) {
            size_t kn = gs && k + 1 < d.nrows ? k + 1 : k;
            for (size_t i = 0; i < 8; i++) {
                char a[64], b[64];
                snprintf(a, sizeof a, "vehicle.%s", sig[i]);
                snprintf(b, sizeof b, "autopilot.%s", sig[i]);
                if (!(cv(&d, kn, a) == cv(&d, k, b))) bad++;
            }
            for (size_t i = 0; i < 3; i++) {
                char a[64], b[64];
                snprintf(a, sizeof a, "autopilot.%s", cmd[i]);
                snprintf(b, sizeof b, "vehicle.%s", cmd[i]);
                if (!(cv(&d, k, a) == cv(&d, k, b))) bad++;
            }
        }
        CHECK(bad == 0, "%zu connected values do not follow the %s data flow", bad, gs ? "Gauss-Seidel" : "Jacobi");
        zend[gs] = cv(&d, d.nrows - 1, "vehicle.z");
        fprintf(stderr, "%s: z(120 s) = %.6f m, psi(120 s) = %.4f deg\n", gs ? "Gauss-Seidel" : "Jacobi", zend[gs],
                cv(&d, d.nrows - 1, "vehicle.psi") * 180.0 / 3.14159265358979323846);
        csv_free(&d);
    }
    /* two consistent masters of one closed loop end up at the same state */
    CHECK(fabs(zend[0] - zend[1]) < 0.01, "z(120 s): Jacobi %.6f, Gauss-Seidel %.6f", zend[0], zend[1]);
    free(o);
}

static const cu_case TESTS[] = {
    {"loop_jacobi", t_loop_jacobi},
    {"loop_gauss_seidel", t_loop_gauss_seidel},
    {"loop_order", t_loop_order},
    {"chain", t_chain},
    {"default_columns", t_default_columns},
    {"ssp", t_ssp},
    {"discard", t_discard},
    {"bad_xml", t_bad_xml},
    {"missing_component", t_missing_component},
    {"unknown_connector", t_unknown_connector},
    {"causality_mismatch", t_causality_mismatch},
    {"type_mismatch", t_type_mismatch},
    {"structure_errors", t_structure_errors},
    {"binding_errors", t_binding_errors},
    {"ssp_hostile", t_ssp_hostile},
    {"usage", t_usage},
    {"remus_autopilot", t_remus_autopilot},
};

int main(int argc, char **argv)
{
    return cu_main(argc, argv, "system_check", TESTS, sizeof TESTS / sizeof TESTS[0], &g_fmurun,
                   &g_fmudir, &g_work);
}
