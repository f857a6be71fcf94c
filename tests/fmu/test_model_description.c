/* modelDescription.xml as a validator reads it: well-formed, unique names, value references
 * unique per type, legal causality/variability/initial, start values where required, both
 * interfaces with the same modelIdentifier, ModelStructure Outputs = exactly the outputs in
 * order with dependencies on inputs and states only, Derivatives = exactly the derivative
 * variables (one per state of the state vector), InitialUnknowns = exactly the outputs,
 * states and derivatives with initial calculated/approx and the calculated parameters in
 * index order; every declared variable is gettable with its type; parameter start values
 * are the values the FMU reports; and the .fmu archive holds what it must. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unzip.h>

#include "fmu_driver.h"
#include "testutil.h"

static int is(const char *a, const char *b) { return strcmp(a, b) == 0; }

static void check_fmu(const char *id, char *guid_out)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/%s", AUV_FMU_ROOT, id);
    fmud_fmu F;
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return;
    }
    snprintf(guid_out, 64, "%s", F.guid);
    CHECK(is(F.id, id), "modelIdentifier %s", F.id);
    CHECK(is(F.me_id, id), "ModelExchange modelIdentifier %s", F.me_id);
    CHECK(F.n_event_indicators == 0, "numberOfEventIndicators %d", F.n_event_indicators);
    /* the states: the variables some derivative names */
    int *is_state = calloc(F.nvars + 1, sizeof *is_state);
    size_t nder = 0;
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        if (!v->derivative)
            continue;
        CHECK(v->derivative >= 1 && (size_t)v->derivative <= F.nvars, "%s: derivative index", v->name);
        if (v->derivative < 1 || (size_t)v->derivative > F.nvars)
            continue;
        const fmud_var *st = &F.vars[v->derivative - 1];
        char want[160];
        snprintf(want, sizeof want, "der(%s)", st->name);
        CHECK(is(v->name, want) && is(v->type, "Real") && is(st->type, "Real") &&
              is(st->variability, "continuous") && !is_state[v->derivative],
              "%s is the derivative of %s", v->name, st->name);
        is_state[v->derivative] = 1;
        CHECK(nder < F.nderivatives && F.derivatives[nder].index == v->index,
              "Derivatives[%zu] is %s", nder, v->name);
        if (nder < F.nderivatives)
            CHECK(F.derivatives[nder].has_dependencies, "%s: dependencies attribute", v->name);
        nder++;
    }
    CHECK(nder == 16 && F.nderivatives == 16, "16 states: %zu derivatives, %zu listed", nder,
          F.nderivatives);
    static const char *const states[16] = {"x", "y", "z", "quat0", "quat1", "quat2", "quat3",
        "u", "v", "w", "p", "q", "r", "delta_r_state", "delta_s_state", "delta_b_state"};
    for (size_t k = 0; k < 16 && k < F.nderivatives; k++) {
        const int di = F.derivatives[k].index;
        const int si = di >= 1 && (size_t)di <= F.nvars ? F.vars[di - 1].derivative : 0;
        CHECK(si >= 1 && is(F.vars[si - 1].name, states[k]), "state %zu is %s", k, states[k]);
        /* dependencies: ascending indices of inputs and states */
        char buf[1024];
        snprintf(buf, sizeof buf, "%s", F.derivatives[k].dependencies);
        int last = 0;
        for (char *t = strtok(buf, " "); t; t = strtok(NULL, " ")) {
            int j = atoi(t);
            CHECK(j > last && j >= 1 && (size_t)j <= F.nvars &&
                  (is(F.vars[j - 1].causality, "input") || is_state[j]),
                  "der %zu depends on index %d", k, j);
            last = j;
        }
    }
    size_t nout = 0, nexpect_init = 0;
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        for (size_t j = 0; j < i; j++) {
            CHECK(!is(F.vars[j].name, v->name), "duplicate name %s", v->name);
            CHECK(!(F.vars[j].vr == v->vr && is(F.vars[j].type, v->type)), "duplicate %s vr %u (%s, %s)",
                  v->type, v->vr, v->name, F.vars[j].name);
        }
        const int param = is(v->causality, "parameter"), calc = is(v->causality, "calculatedParameter"),
                  in = is(v->causality, "input"), out = is(v->causality, "output");
        const int local = is(v->causality, "local");
        CHECK(param || calc || in || out || local, "%s: causality %s", v->name, v->causality);
        if (local) CHECK(is(v->variability, "continuous") && is(v->initial, "calculated") &&
                         (v->derivative || is_state[v->index]), "%s: local = state or derivative",
                         v->name);
        if (param) CHECK((is(v->variability, "fixed") || is(v->variability, "tunable")) &&
                         is(v->initial, "exact") && v->has_start, "%s: parameter attributes", v->name);
        if (calc) CHECK(is(v->initial, "calculated") && !v->has_start, "%s: calculated parameter", v->name);
        if (in) CHECK(is(v->variability, "continuous") && !v->initial[0] && v->has_start,
                      "%s: input attributes", v->name);
        if (out) CHECK(is(v->variability, "continuous") && is(v->initial, "calculated") && !v->has_start,
                       "%s: output attributes", v->name);
        if (!is(v->type, "Real")) CHECK(!is(v->variability, "continuous"), "%s: continuous non-Real", v->name);
        if (out) {
            CHECK(nout < F.noutputs && F.outputs[nout].index == v->index,
                  "Outputs[%zu] is %s (index %d)", nout, v->name, v->index);
            if (nout < F.noutputs) {
                const fmud_unknown *u = &F.outputs[nout];
                CHECK(u->has_dependencies, "%s: dependencies attribute present", v->name);
                char buf[1024];
                snprintf(buf, sizeof buf, "%s", u->dependencies);
                int last = 0;
                for (char *t = strtok(buf, " "); t; t = strtok(NULL, " ")) {
                    int k = atoi(t);
                    CHECK(k > last && k >= 1 && (size_t)k <= F.nvars &&
                          (is(F.vars[k - 1].causality, "input") || is_state[k]),
                          "%s depends on index %d", v->name, k);
                    last = k;
                }
            }
            nout++;
        }
        if (((out || local) && (is(v->initial, "calculated") || is(v->initial, "approx"))) || calc) {
            CHECK(nexpect_init < F.ninitial && F.initial_unknowns[nexpect_init].index == v->index,
                  "InitialUnknowns[%zu] is %s", nexpect_init, v->name);
            nexpect_init++;
        }
    }
    CHECK(nout == F.noutputs, "%zu outputs, %zu Outputs entries", nout, F.noutputs);
    CHECK(nexpect_init == F.ninitial, "%zu initial unknowns expected, %zu listed", nexpect_init, F.ninitial);
    /* a state output depends on that state only (no input) */
    const fmud_var *x = fmud_var_by_name(&F, "x");
    for (size_t k = 0; x && k < F.noutputs; k++)
        if (F.outputs[k].index == x->index)
            CHECK(atoi(F.outputs[k].dependencies) == x->index && !strchr(F.outputs[k].dependencies, ' '),
                  "x depends on itself only: \"%s\"", F.outputs[k].dependencies);
    free(is_state);

    /* every variable gettable; parameters and inputs read back their start values */
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(&F, "md", &cb, 0);
    CHECK(c != NULL, "instantiate");
    if (c) {
        F.SetupExperiment(c, 0, 0, 0, 0, 0);
        F.EnterInitializationMode(c);
        for (size_t i = 0; i < F.nvars; i++) {
            const fmud_var *v = &F.vars[i];
            fmi2ValueReference vr = v->vr;
            fmi2Status st;
            double value = NAN;
            if (is(v->type, "Real")) {
                st = F.GetReal(c, &vr, 1, &value);
            } else if (is(v->type, "Boolean")) {
                fmi2Boolean b = 0;
                st = F.GetBoolean(c, &vr, 1, &b);
                value = b ? 1.0 : 0.0;
            } else if (is(v->type, "String")) {
                fmi2String s = NULL;
                st = F.GetString(c, &vr, 1, &s);
                CHECK(s && is(s, v->start_string), "%s: string start", v->name);
                value = 0;
            } else {
                fmi2Integer n = 0;
                st = F.GetInteger(c, &vr, 1, &n);
                value = n;
            }
            CHECK(st == fmi2OK, "%s gettable in initialization mode: %s", v->name, log.text);
            CHECK(isfinite(value), "%s finite", v->name);
            if (v->has_start && !is(v->type, "String"))
                CHECK(value == v->start || fabs(value - v->start) <= 1e-15 * fabs(v->start),
                      "%s: start %.17g, FMU says %.17g", v->name, v->start, value);
        }
        CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit");
        F.FreeInstance(c);
    }
    fmud_close(&F);

    /* the archive */
    char path[1100];
    snprintf(path, sizeof path, "%s/%s.fmu", AUV_FMU_ROOT, id);
    unzFile z = unzOpen(path);
    CHECK(z != NULL, "open %s", path);
    if (!z)
        return;
    char so[256], set[256], dll[256];
    snprintf(so, sizeof so, "binaries/linux64/%s.so", id);
    snprintf(dll, sizeof dll, "binaries/win64/%s.dll", id);
    snprintf(set, sizeof set, "resources/%s", is(id, "REMUS100") ? "remus100.xml" : "npsauv2.xml");
    const char *need[] = {"modelDescription.xml", so, set, "resources/coeffset.xsd",
                          "documentation/index.html", "documentation/dependencies.txt", dll};
    /* the win64 DLL beside the linux64 shared object when the build has mingw-w64 */
    const int nneed = AUV_WIN64_FMUS ? 7 : 6;
    for (int i = 0; i < nneed; i++)
        CHECK(unzLocateFile(z, need[i], 1) == UNZ_OK, "%s contains %s", path, need[i]);
    int n = 0, rc;
    for (rc = unzGoToFirstFile(z); rc == UNZ_OK; rc = unzGoToNextFile(z)) {
        char name[512];
        unz_file_info info;
        CHECK(unzGetCurrentFileInfo(z, &info, name, sizeof name, NULL, 0, NULL, 0) == UNZ_OK, "entry");
        CHECK(!strchr(name, '\\') && name[0] != '/', "entry path %s", name);
        /* besides: the licences of the libraries built in, whatever their number */
        if (strncmp(name, "documentation/licenses/", 23) != 0)
            n++;
    }
    CHECK(n == nneed, "%s holds exactly the %d files and the licences (%d)", path, nneed, n);
    unzClose(z);
}

int main(void)
{
    char g1[64] = "", g2[64] = "";
    check_fmu("REMUS100", g1);
    check_fmu("NPSAUV2", g2);
    CHECK(g1[0] && g2[0] && !is(g1, g2), "GUIDs differ between vehicles: %s %s", g1, g2);
    return tu_finish("fmu.model_description");
}
