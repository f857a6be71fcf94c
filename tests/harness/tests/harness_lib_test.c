/* harness.lib: libfmurun's pieces on their own — resource URIs, modelDescription rules,
 * unit conversion, input interpolation and events, the time grid, CSV splitting and the
 * extractor's limits. Expected values come from the FMI rules and hand calculation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check_util.h"
#include "fr_archive.h"
#include "fr_csv.h"
#include "fr_input.h"
#include "fr_loader.h"
#include "fr_md.h"
#include "fr_run.h"
#include "fr_values.h"
#include "zipwrite.h"

#define PI 3.14159265358979323846

static const char *MD_HEAD =
    "<?xml version=\"1.0\"?>\n"
    "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"T\" guid=\"{1}\">\n"
    "<CoSimulation modelIdentifier=\"T\" canHandleVariableCommunicationStepSize=\"true\"\n"
    "   canInterpolateInputs=\"1\" maxOutputDerivativeOrder=\"2\"/>\n"
    "<UnitDefinitions>\n"
    " <Unit name=\"rad\"><BaseUnit rad=\"1\"/><DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/></Unit>\n"
    " <Unit name=\"K\"><DisplayUnit name=\"degC\" offset=\"-273.15\"/><DisplayUnit name=\"degF\" factor=\"1.8\" offset=\"-459.67\"/></Unit>\n"
    " <Unit name=\"N\"><DisplayUnit name=\"kN\" factor=\"0.001\"/></Unit>\n"
    "</UnitDefinitions>\n"
    "<TypeDefinitions>\n"
    " <SimpleType name=\"Angle\"><Real unit=\"rad\" displayUnit=\"deg\"/></SimpleType>\n"
    " <SimpleType name=\"Mode\"><Enumeration><Item name=\"a\" value=\"1\"/></Enumeration></SimpleType>\n"
    "</TypeDefinitions>\n"
    "<DefaultExperiment startTime=\"1\" stopTime=\"3\" stepSize=\"0.5\"/>\n"
    "<ModelVariables>\n";

static int parse(const char *vars, fr_model_description *md, fr_error *err)
{
    char buf[8192];
    snprintf(buf, sizeof buf, "%s%s</ModelVariables>\n</fmiModelDescription>\n", MD_HEAD, vars);
    return fr_md_load_memory(buf, strlen(buf), "md.xml", md, err);
}

static void expect_md_error(const char *vars, const char *what)
{
    fr_model_description md;
    fr_error err = {{0}};
    int rc = parse(vars, &md, &err);
    CHECK(rc != 0, "accepted, expected \"%s\"", what);
    CHECK(strstr(err.msg, what) != NULL, "message \"%s\" lacks \"%s\"", err.msg, what);
    if (rc == 0) fr_md_free(&md);
}

static const char *GOOD_VARS =
    " <ScalarVariable name=\"a\" valueReference=\"1\" causality=\"parameter\" variability=\"fixed\">"
    "<Real declaredType=\"Angle\" start=\"0\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"a_alias\" valueReference=\"1\" causality=\"parameter\" variability=\"fixed\">"
    "<Real declaredType=\"Angle\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"T\" valueReference=\"2\" causality=\"parameter\" variability=\"tunable\">"
    "<Real unit=\"K\" start=\"300\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"F\" valueReference=\"3\" causality=\"input\"><Real unit=\"N\" start=\"0\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"Fd\" valueReference=\"4\" causality=\"input\" variability=\"discrete\">"
    "<Real start=\"0\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"k\" valueReference=\"1\" causality=\"input\"><Integer start=\"0\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"b\" valueReference=\"1\" causality=\"input\"><Boolean start=\"false\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"s\" valueReference=\"1\" causality=\"input\"><String start=\"\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"mode\" valueReference=\"2\" causality=\"parameter\" variability=\"fixed\">"
    "<Enumeration declaredType=\"Mode\" start=\"1\"/></ScalarVariable>\n"
    " <ScalarVariable name=\"y\" valueReference=\"5\" causality=\"output\"><Real/></ScalarVariable>\n"
    " <ScalarVariable name=\"loc\" valueReference=\"6\"><Real/></ScalarVariable>\n"
    " <ScalarVariable\n     name=\"t\"\n     valueReference=\"7\" causality=\"independent\"><Real/></ScalarVariable>\n";

static void test_md(void)
{
    fr_model_description md;
    fr_error err = {{0}};
    int rc = parse(GOOD_VARS, &md, &err);
    CHECK(rc == 0, "good description rejected: %s", err.msg);
    if (rc != 0) return;
    CHECK(strcmp(md.model_identifier, "T") == 0, "modelIdentifier");
    CHECK(md.cs.can_handle_variable_step && md.cs.can_interpolate_inputs && md.cs.max_output_derivative_order == 2,
          "capabilities");
    CHECK(!md.cs.can_get_and_set_fmu_state, "absent capability must be false");
    CHECK(md.experiment.has_start && md.experiment.start == 1.0 && md.experiment.stop == 3.0 &&
              md.experiment.step == 0.5 && !md.experiment.has_tolerance, "DefaultExperiment");
    CHECK(md.n_vars == 12, "%zu variables", md.n_vars);
    const fr_variable *a = fr_md_find(&md, "a");
    CHECK(a && a->unit && strcmp(a->unit, "rad") == 0 && a->display_unit && strcmp(a->display_unit->name, "deg") == 0,
          "unit and displayUnit from declaredType");
    CHECK(a && a->initial == FR_INIT_EXACT && a->has_start, "parameter defaults to initial=exact");
    const fr_variable *y = fr_md_find(&md, "y");
    CHECK(y && y->variability == FR_VAR_CONTINUOUS && y->initial == FR_INIT_CALCULATED, "output defaults");
    const fr_variable *loc = fr_md_find(&md, "loc");
    CHECK(loc && loc->causality == FR_CAUS_LOCAL && loc->variability == FR_VAR_CONTINUOUS, "local defaults");
    const fr_variable *k = fr_md_find(&md, "k");
    CHECK(k && k->variability == FR_VAR_DISCRETE, "Integer without variability reads as discrete");
    const fr_variable *mode = fr_md_find(&md, "mode");
    CHECK(mode && mode->type == FR_ENUMERATION && mode->start_int == 1 && fr_base_type(mode->type) == FR_INTEGER,
          "enumeration");
    const fr_variable *t = fr_md_find(&md, "t");
    CHECK(t && t->line == 27, "multi-line start tag reported at line %d, expected 27 (where it begins; libxml2 says 29)", t ? t->line : -1);

    /* values and units */
    fr_value v;
    CHECK(fr_value_parse(a, "15deg", &v, &err) == 0 && fabs(v.real - 15.0 * PI / 180.0) <= 1e-16,
          "15deg -> %.17g", v.real);
    CHECK(fr_value_parse(a, " -90 deg ", &v, &err) == 0 && fabs(v.real + PI / 2) <= 4e-16, "-90 deg -> %.17g", v.real);
    CHECK(fr_value_parse(a, "0.5 rad", &v, &err) == 0 && v.real == 0.5, "own unit unchanged");
    CHECK(fr_value_parse(a, "0.5", &v, &err) == 0 && v.real == 0.5, "no unit means the variable's unit");
    const fr_variable *T = fr_md_find(&md, "T");
    CHECK(fr_value_parse(T, "20degC", &v, &err) == 0 && fabs(v.real - 293.15) < 1e-12, "20degC -> %.17g", v.real);
    CHECK(fr_value_parse(T, "-40degF", &v, &err) == 0 && fabs(v.real - 233.15) < 1e-12, "-40degF -> %.17g K", v.real);
    CHECK(fr_value_parse(T, "212 degF", &v, &err) == 0 && fabs(v.real - 373.15) < 1e-12, "212degF -> %.17g K", v.real);
    CHECK(fr_value_parse(T, "1 kN", &v, &err) != 0 && strstr(err.msg, "accepted: K, degC, degF"), "%s", err.msg);
    CHECK(fr_value_parse(y, "1m", &v, &err) != 0 && strstr(err.msg, "has no unit"), "%s", err.msg);
    CHECK(fr_value_parse(a, "1e999", &v, &err) != 0, "overflow accepted");
    CHECK(fr_value_parse(k, " 42 ", &v, &err) == 0 && v.integer == 42, "integer");
    CHECK(fr_value_parse(k, "42x", &v, &err) != 0, "42x accepted");
    CHECK(fr_value_parse(k, "99999999999", &v, &err) != 0, "int overflow accepted");
    const fr_variable *b = fr_md_find(&md, "b");
    CHECK(fr_value_parse(b, "TRUE", &v, &err) == 0 && v.boolean, "TRUE");
    CHECK(fr_value_parse(b, "0", &v, &err) == 0 && !v.boolean, "0");
    CHECK(fr_value_parse(b, "yes", &v, &err) != 0, "yes accepted");
    CHECK(fr_value_settable(y, &err) != 0 && fr_value_settable(a, &err) == 0 && fr_value_settable(k, &err) == 0 &&
              fr_value_settable(t, &err) != 0, "settable rules");
    char *name;
    const char *val;
    CHECK(fr_split_assignment(" n = 1500rpm", &name, &val) == 0 && strcmp(name, "n") == 0 && strcmp(val, " 1500rpm") == 0,
          "split");
    free(name);
    CHECK(fr_split_assignment("=1", &name, &val) != 0, "empty name accepted");
    fr_md_free(&md);
}

static void test_md_errors(void)
{
    expect_md_error(" <ScalarVariable name=\"y\" valueReference=\"1\" causality=\"output\" initial=\"calculated\">"
                    "<Real start=\"1\"/></ScalarVariable>\n",
                    "md.xml:16: variable \"y\" (causality=\"output\", initial=\"calculated\") must not have a start value");
    expect_md_error(" <ScalarVariable name=\"i\" valueReference=\"1\" variability=\"continuous\"><Integer/></ScalarVariable>\n",
                    "only Real variables can be continuous");
    expect_md_error(" <ScalarVariable name=\"p\" valueReference=\"1\" causality=\"parameter\" variability=\"fixed\" "
                    "initial=\"calculated\"><Real/></ScalarVariable>\n",
                    "initial=\"calculated\" is not allowed with causality=\"parameter\"");
    expect_md_error(" <ScalarVariable name=\"p\" valueReference=\"-1\"><Real/></ScalarVariable>\n",
                    "is not an unsigned 32-bit integer");
    expect_md_error(" <ScalarVariable name=\"p\" valueReference=\"4294967296\"><Real/></ScalarVariable>\n",
                    "is not an unsigned 32-bit integer");
    expect_md_error(" <ScalarVariable name=\"p\" valueReference=\"1\"><Real/><Integer/></ScalarVariable>\n",
                    "more than one type element");
    expect_md_error(" <ScalarVariable name=\"p\" valueReference=\"1\"></ScalarVariable>\n", "has no type element");
    expect_md_error(" <ScalarVariable valueReference=\"1\"><Real/></ScalarVariable>\n", "has no name attribute");
    expect_md_error(" <ScalarVariable name=\"e\" valueReference=\"1\" causality=\"parameter\" variability=\"fixed\">"
                    "<Enumeration start=\"1\"/></ScalarVariable>\n",
                    "Enumeration variable \"e\" has no declaredType");
    expect_md_error(" <ScalarVariable name=\"a\" valueReference=\"1\" causality=\"parameter\" variability=\"fixed\">"
                    "<Integer declaredType=\"Angle\" start=\"0\"/></ScalarVariable>\n",
                    "is Integer but its declaredType \"Angle\" is Real");
    expect_md_error(" <ScalarVariable name=\"t1\" valueReference=\"1\" causality=\"independent\"><Real/></ScalarVariable>\n"
                    " <ScalarVariable name=\"t2\" valueReference=\"2\" causality=\"independent\"><Real/></ScalarVariable>\n",
                    "more than one variable has causality=\"independent\"");
    expect_md_error(" <Foo/>\n", "unexpected <Foo> in <ModelVariables>");
    /* document level */
    fr_model_description md;
    fr_error err = {{0}};
    const char *doc1 = "<?xml version=\"1.0\"?><!DOCTYPE x [<!ENTITY a \"b\">]><fmiModelDescription/>";
    CHECK(fr_md_load_memory(doc1, strlen(doc1), "d.xml", &md, &err) != 0 && strstr(err.msg, "DOCTYPE"), "%s", err.msg);
    /* entity expansion bomb: refused (by libxml2's amplification guard or our DOCTYPE rule), quickly */
    char bomb[4096];
    int used = snprintf(bomb, sizeof bomb, "<?xml version=\"1.0\"?>\n<!DOCTYPE lol [\n<!ENTITY l0 \"lol\">\n");
    for (int i = 1; i < 10; i++)
        used += snprintf(bomb + used, sizeof bomb - (size_t)used,
                         "<!ENTITY l%d \"&l%d;&l%d;&l%d;&l%d;&l%d;&l%d;&l%d;&l%d;&l%d;&l%d;\">\n", i, i - 1, i - 1, i - 1,
                         i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1);
    snprintf(bomb + used, sizeof bomb - (size_t)used,
             "]>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"&l9;\" guid=\"g\">&l9;</fmiModelDescription>\n");
    CHECK(fr_md_load_memory(bomb, strlen(bomb), "bomb.xml", &md, &err) != 0, "entity bomb accepted");
    fprintf(stderr, "entity bomb: %s\n", err.msg);
    const char *doc2 = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\"><CoSimulation modelIdentifier=\"m\"/>"
                       "<ModelVariables/><ModelVariables/></fmiModelDescription>";
    CHECK(fr_md_load_memory(doc2, strlen(doc2), "d.xml", &md, &err) != 0 && strstr(err.msg, "appears twice"), "%s", err.msg);
    const char *doc3 = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\"><CoSimulation modelIdentifier=\"m\" "
                       "canInterpolateInputs=\"maybe\"/><ModelVariables/></fmiModelDescription>";
    CHECK(fr_md_load_memory(doc3, strlen(doc3), "d.xml", &md, &err) != 0 && strstr(err.msg, "is not a boolean"), "%s", err.msg);
    const char *doc4 = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\"><CoSimulation modelIdentifier=\"m\"/>"
                       "<DefaultExperiment startTime=\"2\" stopTime=\"1\"/><ModelVariables/></fmiModelDescription>";
    CHECK(fr_md_load_memory(doc4, strlen(doc4), "d.xml", &md, &err) != 0 && strstr(err.msg, "stopTime is before startTime"),
          "%s", err.msg);
    CHECK(fr_md_load_file("/nonexistent/modelDescription.xml", &md, &err) != 0 && strstr(err.msg, "cannot open"), "%s",
          err.msg);
}

static void test_uri(void)
{
    char *u = fr_file_uri("/tmp/a b%#\xc3\xbc/x", true);
    CHECK(u && strcmp(u, "file:///tmp/a%20b%25%23%C3%BC/x/") == 0, "uri '%s'", u);
    free(u);
    u = fr_file_uri("/r/", true);
    CHECK(u && strcmp(u, "file:///r/") == 0, "uri '%s'", u);
    free(u);
    u = fr_file_uri("/r/f.txt", false);
    CHECK(u && strcmp(u, "file:///r/f.txt") == 0, "uri '%s'", u);
    free(u);
}

static void test_input(const char *work)
{
    fr_model_description md;
    fr_error err = {{0}};
    if (parse(GOOD_VARS, &md, &err) != 0) return;
    char path[1024];
    snprintf(path, sizeof path, "%s/in.csv", work);
    FILE *f = fopen(path, "w");
    fprintf(f, "# comment line\n"
               "\"time\",\"F [kN]\",Fd,k,b,s,T [degC]\r\n"
               "0,0,1,1,false,\"a,\"\"b\"\"\",0\r\n"
               "\n"
               "1,2,2,2,true,c,10\r\n"
               "1,4,3,5,false,d,20\r\n"
               "3,0,4,6,1,e,30\r\n");
    fclose(f);
    fr_input *in = fr_input_load(path, &md, &err);
    CHECK(in != NULL, "input rejected: %s", err.msg);
    if (!in) {
        fr_md_free(&md);
        return;
    }
    CHECK(fr_input_columns(in) == 6 && fr_input_rows(in) == 4, "%zu columns %zu rows", fr_input_columns(in),
          fr_input_rows(in));
    CHECK(fr_input_interpolated(in, 0) && !fr_input_interpolated(in, 1) && !fr_input_interpolated(in, 5),
          "only the continuous Real input is interpolated (not discrete, not a tunable parameter)");
    fr_value v;
    double slope;
    /* F in kN: 0 -> 2 kN over [0,1], event to 4 kN at 1, 4 -> 0 kN over [1,3] */
    static const struct { double t, F, slope; } fc[] = {
        {-1, 0, 0}, {0, 0, 2000}, {0.25, 500, 2000}, {1 - 1e-3, 1998, 2000}, {1, 4000, -2000}, {2, 2000, -2000},
        {3, 0, 0}, {10, 0, 0}, {1 - 1e-15, 4000, -2000} /* within the time slack: the event has happened */};
    for (size_t i = 0; i < sizeof fc / sizeof fc[0]; i++) {
        fr_input_value(in, 0, fc[i].t, &v, &slope);
        CHECK(fabs(v.real - fc[i].F) < 1e-9 && fabs(slope - fc[i].slope) < 1e-9, "F(%.17g) = %.17g slope %.17g", fc[i].t,
              v.real, slope);
    }
    static const struct { double t; double Fd; int k; bool b; const char *s; double T; } hc[] = {
        {-1, 1, 1, false, "a,\"b\"", 273.15}, {0.999, 1, 1, false, "a,\"b\"", 273.15}, {1, 3, 5, false, "d", 293.15},
        {2.9, 3, 5, false, "d", 293.15}, {3, 4, 6, true, "e", 303.15}};
    for (size_t i = 0; i < sizeof hc / sizeof hc[0]; i++) {
        fr_input_value(in, 1, hc[i].t, &v, &slope);
        CHECK(v.real == hc[i].Fd && slope == 0.0, "Fd(%g) = %g", hc[i].t, v.real);
        fr_input_value(in, 2, hc[i].t, &v, NULL);
        CHECK(v.integer == hc[i].k, "k(%g) = %d", hc[i].t, v.integer);
        fr_input_value(in, 3, hc[i].t, &v, NULL);
        CHECK(v.boolean == hc[i].b, "b(%g) = %d", hc[i].t, v.boolean);
        fr_input_value(in, 4, hc[i].t, &v, NULL);
        CHECK(strcmp(v.string, hc[i].s) == 0, "s(%g) = '%s'", hc[i].t, v.string);
        fr_input_value(in, 5, hc[i].t, &v, NULL);
        CHECK(fabs(v.real - hc[i].T) < 1e-12, "T(%g) = %.17g", hc[i].t, v.real);
    }
    fr_input_free(in);
    f = fopen(path, "w");
    fprintf(f, "time,a\n0,1\n");
    fclose(f);
    in = fr_input_load(path, &md, &err);
    CHECK(!in && strstr(err.msg, "column 'a' is not an input (causality=parameter, variability=fixed)"), "%s", err.msg);
    f = fopen(path, "w");
    fprintf(f, "time,F,F [kN]\n0,1,2\n");
    fclose(f);
    in = fr_input_load(path, &md, &err);
    CHECK(!in && strstr(err.msg, "variable 'F' has two columns"), "%s", err.msg);
    f = fopen(path, "w");
    fprintf(f, "time,\"F\n0,1\n");
    fclose(f);
    in = fr_input_load(path, &md, &err);
    CHECK(!in && strstr(err.msg, ":1: malformed CSV line"), "%s", err.msg);
    fr_input_free(in);
    fr_md_free(&md);
}

static void test_grid(void)
{
    unsigned long long n;
    fr_error err;
    CHECK(fr_time_grid(0, 1, 0.1, false, &n, &err) == 0 && n == 10, "0..1 by 0.1: %llu", n);
    CHECK(fr_time_grid(0, 1.05, 0.1, true, &n, &err) == 0 && n == 11, "0..1.05 by 0.1: %llu", n);
    CHECK(fr_time_grid(0, 1.05, 0.1, false, &n, &err) != 0 && strstr(err.msg, "canHandleVariableCommunicationStepSize"),
          "%s", err.msg);
    CHECK(fr_time_grid(2, 2, 0.1, false, &n, &err) == 0 && n == 0, "empty interval");
    CHECK(fr_time_grid(0, 1, 0, false, &n, &err) != 0, "zero step accepted");
    CHECK(fr_time_grid(0, 1e20, 1e-6, true, &n, &err) != 0, "1e26 steps accepted");
    CHECK(fr_time_at(0, 1.05, 0.1, 11, 10) == 1.0 && fr_time_at(0, 1.05, 0.1, 11, 11) == 1.05, "t_k");
    CHECK(fr_time_at(0, 0.3, 0.1, 3, 3) == 0.3, "the last point is stop, not 3*0.1 = %.17g", 3 * 0.1);
}

static void test_csv_split(void)
{
    char line[] = "a,\"b,c\",\"d\"\"e\",,f";
    fr_csv_row row = {0};
    CHECK(fr_csv_split(line, &row) == 0 && row.n == 5, "n=%zu", row.n);
    if (row.n == 5)
        CHECK(!strcmp(row.fields[0], "a") && !strcmp(row.fields[1], "b,c") && !strcmp(row.fields[2], "d\"e") &&
                  !strcmp(row.fields[3], "") && !strcmp(row.fields[4], "f"), "fields");
    char bad[] = "\"abc";
    CHECK(fr_csv_split(bad, &row) != 0, "unterminated quote accepted");
    fr_csv_row_free(&row);
}

static int exists(const char *dir, const char *name, const char *content)
{
    char p[2048];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "rb");
    if (!f) return 0;
    char buf[256] = {0};
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    return n == strlen(content) && memcmp(buf, content, n) == 0;
}

static void test_extract(const char *work)
{
    char zip[1024], dest[1024];
    snprintf(zip, sizeof zip, "%s/t.zip", work);
    snprintf(dest, sizeof dest, "%s/dest", work);
    fr_error err = {{0}};
    zw *z = zw_open(zip);
    zw_add_bytes(z, "resources/", "", 0, ZW_MODE_DIR);
    zw_add_bytes(z, "resources/sub/", "", 0, ZW_MODE_DIR);
    zw_add_bytes(z, "resources/sub/a.txt", "hello", 5, ZW_MODE_FILE);
    zw_add_bytes(z, "deep/er/b.txt", "world", 5, ZW_MODE_FILE);
    zw_add_bytes(z, "empty.txt", "", 0, ZW_MODE_FILE);
    CHECK(zw_close(z) == 0, "zip");
    fr_remove_tree(dest);
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, NULL, &err) == 0, "%s", err.msg);
    CHECK(exists(dest, "resources/sub/a.txt", "hello") && exists(dest, "deep/er/b.txt", "world") &&
              exists(dest, "empty.txt", ""), "extracted contents");
    CHECK(fr_remove_tree(dest) == 0, "remove tree");
    struct stat st;
    CHECK(stat(dest, &st) != 0, "tree still there");

    /* limits, each while inflating */
    fr_zip_limits lim = fr_zip_default_limits();
    z = zw_open(zip);
    zw_add_zeros(z, "a.bin", 600 << 10, 600 << 10);
    zw_add_zeros(z, "b.bin", 600 << 10, 600 << 10);
    CHECK(zw_close(z) == 0, "zip");
    lim.max_total_bytes = 1 << 20;
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, &lim, &err) != 0 && strstr(err.msg, "more than the limit of 1048576 bytes in total"),
          "%s", err.msg);
    fr_remove_tree(dest);
    lim = fr_zip_default_limits();
    lim.max_entry_bytes = 500 << 10;
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, &lim, &err) != 0 && strstr(err.msg, "beyond the limit of 512000 bytes per entry"),
          "%s", err.msg);
    fr_remove_tree(dest);
    lim = fr_zip_default_limits();
    lim.ratio_min_bytes = 100 << 10;
    lim.max_ratio = 50;
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, &lim, &err) != 0 && strstr(err.msg, "compression ratio beyond 50:1"), "%s", err.msg);
    fr_remove_tree(dest);
    lim = fr_zip_default_limits();
    lim.max_entries = 1;
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, &lim, &err) != 0 && strstr(err.msg, "has 2 entries, more than the limit of 1"), "%s",
          err.msg);
    fr_remove_tree(dest);
    /* a lying header stops at the declared size + 1 byte, not at the stream's end */
    z = zw_open(zip);
    zw_add_zeros(z, "lie.bin", 10 << 20, 100);
    CHECK(zw_close(z) == 0, "zip");
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, NULL, &err) != 0 && strstr(err.msg, "inflates beyond its declared size of 100 bytes"),
          "%s", err.msg);
    char lie[1100];
    snprintf(lie, sizeof lie, "%s/lie.bin", dest);
    CHECK(stat(lie, &st) == 0 && st.st_size <= 100, "%lld bytes were written before refusing", (long long)st.st_size);
    fr_remove_tree(dest);
    /* the header declares more than the stream holds */
    z = zw_open(zip);
    zw_add_zeros(z, "short.bin", 1000, 5000);
    CHECK(zw_close(z) == 0, "zip");
    mkdir(dest, 0700);
    CHECK(fr_zip_extract(zip, dest, NULL, &err) != 0 && strstr(err.msg, "inflates to 1000 bytes but its header declares 5000"),
          "%s", err.msg);
    fr_remove_tree(dest);
    /* fr_unpack of a folder uses it in place */
    fr_unpacked u;
    mkdir(dest, 0700);
    CHECK(fr_unpack(dest, NULL, &u, &err) != 0 && strstr(err.msg, "no modelDescription.xml"), "%s", err.msg);
    fr_remove_tree(dest);
}

/* An FMI 3.0 description: its own element and attribute names land in the same fields. */
static const char *MD3 =
    "<?xml version=\"1.0\"?>\n"
    "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"T3\" instantiationToken=\"{3}\">\n"
    "<ModelExchange modelIdentifier=\"T3\" canGetAndSetFMUState=\"true\"/>\n"
    "<CoSimulation modelIdentifier=\"T3\" canHandleVariableCommunicationStepSize=\"true\"\n"
    "   canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"1\" canGetAndSetFMUState=\"true\"\n"
    "   canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"true\"/>\n"
    "<UnitDefinitions>\n"
    " <Unit name=\"rad\"><BaseUnit rad=\"1\"/><DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/></Unit>\n"
    "</UnitDefinitions>\n"
    "<TypeDefinitions><Float64Type name=\"Angle\" unit=\"rad\" displayUnit=\"deg\"/></TypeDefinitions>\n"
    "<DefaultExperiment stopTime=\"2\"/>\n"
    "<ModelVariables>\n"
    " <Float64 name=\"time\" valueReference=\"0\" causality=\"independent\"/>\n"
    " <Float64 name=\"phi\" valueReference=\"1\" declaredType=\"Angle\" initial=\"exact\" start=\"0.5\">\n"
    "  <Alias name=\"roll\" description=\"phi by another name\" displayUnit=\"deg\"/>\n"
    " </Float64>\n"
    " <Float64 name=\"der(phi)\" valueReference=\"2\" derivative=\"1\"/>\n"
    " <Float64 name=\"u\" valueReference=\"3\" causality=\"input\" initial=\"exact\" start=\"0\"/>\n"
    " <Int32 name=\"n\" valueReference=\"4\" causality=\"parameter\" variability=\"fixed\" start=\"-7\"/>\n"
    " <Boolean name=\"on\" valueReference=\"5\" causality=\"parameter\" variability=\"fixed\" start=\"true\"/>\n"
    " <String name=\"s\" valueReference=\"6\" causality=\"parameter\" variability=\"fixed\"><Start value=\"abc\"/></String>\n"
    "</ModelVariables>\n"
    "<ModelStructure>\n"
    " <ContinuousStateDerivative valueReference=\"2\"/>\n"
    " <InitialUnknown valueReference=\"2\"/>\n"
    " <EventIndicator valueReference=\"1\"/>\n"
    "</ModelStructure>\n"
    "</fmiModelDescription>\n";

/* MD3 with from replaced by to; it must contain from (checked). */
static int parse3(const char *from, const char *to, fr_model_description *md, fr_error *err)
{
    char buf[8192];
    const char *at = from ? strstr(MD3, from) : NULL;
    CHECK(!from || at, "'%s' is not in MD3", from);
    if (at)
        snprintf(buf, sizeof buf, "%.*s%s%s", (int)(at - MD3), MD3, to, at + strlen(from));
    else
        snprintf(buf, sizeof buf, "%s", MD3);
    return fr_md_load_memory(buf, strlen(buf), "md3.xml", md, err);
}

static void expect_md3_error(const char *from, const char *to, const char *what)
{
    fr_model_description md;
    fr_error err = {{0}};
    int rc = parse3(from, to, &md, &err);
    CHECK(rc != 0, "accepted, expected \"%s\"", what);
    CHECK(strstr(err.msg, what) != NULL, "message \"%s\" lacks \"%s\"", err.msg, what);
    if (rc == 0) fr_md_free(&md);
}

static void test_md3(void)
{
    fr_model_description md;
    fr_error err = {{0}};
    int rc = parse3(NULL, NULL, &md, &err);
    CHECK(rc == 0, "FMI 3.0 description rejected: %s", err.msg);
    if (rc != 0) return;
    CHECK(md.fmi_major == 3 && strcmp(md.guid, "{3}") == 0, "version %d, token %s", md.fmi_major, md.guid);
    CHECK(md.cs.present && md.cs.can_handle_variable_step && md.cs.max_output_derivative_order == 1 &&
              md.cs.can_get_and_set_fmu_state && md.cs.can_serialize_fmu_state &&
              md.cs.provides_directional_derivative,
          "co-simulation capabilities under their FMI 3.0 names");
    CHECK(!md.cs.can_interpolate_inputs, "canInterpolateInputs is no FMI 3.0 attribute");
    CHECK(md.me.present && md.me.can_get_and_set_fmu_state && md.me.completed_integrator_step_not_needed,
          "Model Exchange: needsCompletedIntegratorStep is false by default");
    CHECK(md.n_states == 1 && md.n_event_indicators == 1, "%zu states, %zu event indicators", md.n_states,
          md.n_event_indicators);
    CHECK(md.n_vars == 8, "%zu variables (7 and an alias)", md.n_vars);
    const fr_variable *phi = fr_md_find(&md, "phi"), *roll = fr_md_find(&md, "roll");
    CHECK(phi && phi->type == FR_REAL && phi->has_start && phi->start_real == 0.5 && phi->unit &&
              strcmp(phi->unit, "rad") == 0 && phi->display_unit && strcmp(phi->display_unit->name, "deg") == 0,
          "Float64 with a Float64Type");
    CHECK(roll && roll->vr == 1 && roll->type == FR_REAL && !roll->has_start && roll->display_unit &&
              roll->description && strcmp(roll->description, "phi by another name") == 0,
          "the alias");
    const fr_variable *u = fr_md_find(&md, "u"), *n = fr_md_find(&md, "n"), *on = fr_md_find(&md, "on"),
                      *str = fr_md_find(&md, "s");
    CHECK(u && u->causality == FR_CAUS_INPUT && u->has_start, "an input with initial=\"exact\"");
    CHECK(n && n->type == FR_INTEGER && n->start_int == -7, "Int32");
    CHECK(on && on->type == FR_BOOLEAN && on->start_bool, "Boolean");
    CHECK(str && str->type == FR_STRING && str->start_string && strcmp(str->start_string, "abc") == 0,
          "String with <Start value=...>");
    fr_md_free(&md);

    expect_md3_error("fmiVersion=\"3.0\"", "fmiVersion=\"3.1\"", "fmiVersion is \"3.1\"");
    expect_md3_error("instantiationToken=\"{3}\"", "guid=\"{3}\"", "has no instantiationToken attribute");
    expect_md3_error("<Float64Type name=\"Angle\"", "<Float32Type name=\"Angle\"",
                     "type definition <Float32Type>: fmurun runs FMI 3.0 FMUs with Float64, Int32, Boolean and String");
    expect_md3_error("<Int32 name=\"n\" valueReference=\"4\" causality=\"parameter\" variability=\"fixed\" start=\"-7\"/>",
                     "<Int8 name=\"n\" valueReference=\"4\" causality=\"parameter\" variability=\"fixed\" start=\"-7\"/>",
                     "variable \"n\" is a <Int8>");
    expect_md3_error("<Start value=\"abc\"/>", "<Start value=\"a\"/><Start value=\"b\"/>", "more than one <Start>");
    expect_md3_error("<Start value=\"abc\"/>", "<Start/>", "<Start> has no value attribute");
    expect_md3_error("<DefaultExperiment", "<VendorAnnotations/><DefaultExperiment",
                     "unexpected element <VendorAnnotations>");
    expect_md3_error("<ModelExchange modelIdentifier=\"T3\" canGetAndSetFMUState=\"true\"/>\n<CoSimulation",
                     "<ScheduledExecution modelIdentifier=\"T3\"/>\n<VendorAnnotations",
                     "unexpected element <VendorAnnotations>");
    expect_md3_error("<ModelExchange modelIdentifier=\"T3\" canGetAndSetFMUState=\"true\"/>\n<CoSimulation",
                     "<ScheduledExecution modelIdentifier=\"T3\"/>\n<Annotations", "only <ScheduledExecution>");
    expect_md3_error("<Float64 name=\"der(phi)\" valueReference=\"2\" derivative=\"1\"/>",
                     "<Float64 name=\"der(phi)\" valueReference=\"2\" derivative=\"1\"><Dimension start=\"2\"/></Float64>",
                     "variable \"der(phi)\" is an array");
    expect_md3_error("causality=\"input\"", "causality=\"structuralParameter\"", "is a structural parameter");
    expect_md3_error("<Alias name=\"roll\" description=\"phi by another name\" displayUnit=\"deg\"/>",
                     "<Alias name=\"n\"/>", "variable name \"n\" is used twice");
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: harness_lib_test WORKDIR\n");
        return 2;
    }
    mkdir(argv[1], 0755);
    test_md();
    test_md_errors();
    test_md3();
    test_uri();
    test_input(argv[1]);
    test_grid();
    test_csv_split();
    test_extract(argv[1]);
    fprintf(stderr, "harness.lib: %s (%d failed checks)\n", tu_failures ? "FAILED" : "passed", tu_failures);
    return tu_failures ? 1 : 0;
}
