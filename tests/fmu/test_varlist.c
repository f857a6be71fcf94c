/* The variable list machinery (fmu_vars.c, linked directly) on a set with what the shipped
 * sets lack: two through-body thrusters (tests/unit/data/thruster_profile.xml). Each
 * thruster gives an input n_<name> and an output n_<name>_actual depending on that input
 * only; the Integer table rows come out as Integer parameters with their starts; the wave
 * force outputs have no direct dependency; enable_waves starts false whatever the set says. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "fmu_vars.h"
#include "testutil.h"

static const fmic_var *by_name(const fmu_varlist *L, const char *name)
{
    for (size_t i = 0; i < L->n; i++)
        if (strcmp(L->v[i].name, name) == 0)
            return &L->v[i];
    return NULL;
}

static int deps_are(const fmic_var *v, const char *want)
{
    return v && v->depends && strcmp(v->depends, want) == 0;
}

int main(void)
{
    char err[512];
    coeffset *cs = coeffset_load(AUV_SOURCE_DIR "/tests/unit/data/thruster_profile.xml",
                                 AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
    CHECK(cs != NULL, "%s", err);
    if (!cs)
        return tu_finish("fmu.varlist");
    vehicle_params p;
    CHECK(coeffset_to_params(cs, &p, err, sizeof err) == 0, "%s", err);
    CHECK(coeffset_thruster_count(cs) == 2, "two thrusters");
    p.enable[VF_WAVES] = 1; /* whatever the set says */
    int enable[VF_COUNT];
    fmu_enable_defaults(&p, enable);
    CHECK(enable[VF_WAVES] == 0 && enable[VF_HYDROSTATICS] == (p.enable[VF_HYDROSTATICS] != 0),
          "enable_waves defaults to false, the others follow the set");
    fmu_values d;
    fmu_values_defaults(&d, &p);
    CHECK(d.wave_components == 100 && d.wave_seed == 1 && d.wave_spectrum == 1 &&
          d.wave_mode == 0 && d.wave_gamma == 3.3, "wave defaults");
    fmu_varlist L;
    CHECK(fmu_varlist_build(&L, cs, &d, enable, err, sizeof err) == 0 &&
              fmu_varlist_add_init_deps(&L, cs, err, sizeof err) == 0, "%s", err);

    for (size_t t = 0; t < 2; t++) {
        char in[128], out[128];
        snprintf(in, sizeof in, "n_%s", coeffset_thruster_name(cs, t));
        snprintf(out, sizeof out, "n_%s_actual", coeffset_thruster_name(cs, t));
        const fmic_var *vi = by_name(&L, in), *vo = by_name(&L, out);
        CHECK(vi && vi->causality == FMIC_INPUT && vi->vr == FMU_VR_THRUSTER + t, "%s input", in);
        CHECK(vo && vo->causality == FMIC_OUTPUT && vo->type == FMIC_REAL &&
              vo->vr == FMU_VR_THR_ACTUAL + t && strcmp(vo->unit, "1/s") == 0 &&
              strcmp(vo->display_unit, "rpm") == 0, "%s output", out);
        CHECK(vo && vo->depends && strcmp(vo->depends, in) == 0, "%s depends on %s only: %s",
              out, in, vo && vo->depends ? vo->depends : "(none)");
        CHECK(fmu_varlist_find(&L, FMIC_REAL, FMU_VR_THR_ACTUAL + (unsigned)t) == vo, "lookup");
    }
    const char *ints[] = {"wave_components", "wave_seed", "wave_spectrum", "wave_mode"};
    const double starts[] = {100, 1, 1, 0};
    for (int i = 0; i < 4; i++) {
        const fmic_var *v = by_name(&L, ints[i]);
        CHECK(v && v->type == FMIC_INTEGER && v->causality == FMIC_PARAMETER &&
              v->variability == FMIC_FIXED && v->initial == FMIC_EXACT && v->start == starts[i] &&
              (!v->unit || !v->unit[0]), "%s: Integer parameter, start %g", ints[i], starts[i]);
        CHECK(v && fmu_varlist_find(&L, FMIC_INTEGER, v->vr) == v, "%s found as Integer", ints[i]);
        CHECK(v && !fmu_varlist_find(&L, FMIC_REAL, v->vr), "%s not a Real", ints[i]);
    }
    const fmic_var *ew = by_name(&L, "enable_waves");
    CHECK(ew && ew->type == FMIC_BOOLEAN && ew->start == 0.0 &&
          ew->vr == FMU_VR_ENABLE + VF_WAVES, "enable_waves Boolean, start false");
    const char dofs[] = "XYZKMN";
    for (int k = 0; k < 6; k++) {
        char nm[32];
        snprintf(nm, sizeof nm, "F%c_waves", dofs[k]);
        const fmic_var *v = by_name(&L, nm);
        /* no input: the sea where the vehicle is (position, attitude) */
        CHECK(deps_are(v, "x y z quat0 quat1 quat2 quat3") &&
              v->vr == FMU_VR_FORCE + 6u * VF_WAVES + (unsigned)k,
              "%s: depends on position and attitude only, vr %u", nm, v ? v->vr : 0);
    }
    CHECK(deps_are(by_name(&L, "wave_elevation"), "x y quat0 quat1 quat2 quat3"),
          "wave_elevation: depends on the horizontal position and attitude only");
    const fmic_var *na = by_name(&L, "n_actual");
    CHECK(na && na->depends && strcmp(na->depends, "n") == 0, "n_actual depends on n");
    const fmic_var *tot = by_name(&L, "FX_total");
    CHECK(tot && tot->depends && strstr(tot->depends, "n_bow_tunnel"),
          "the total depends on the thrusters: %s", tot && tot->depends ? tot->depends : "");
    /* initial dependencies: each thruster's speed its own input and the set's limits; the
       initial position its parameter, as a constant factor; the thrusters' forces the
       inputs, the switch, and not the solver's tolerances */
    for (size_t t = 0; t < 2; t++) {
        char out[128], own[128], other[128];
        snprintf(out, sizeof out, "n_%s_actual", coeffset_thruster_name(cs, t));
        snprintf(own, sizeof own, "n_%s", coeffset_thruster_name(cs, t));
        snprintf(other, sizeof other, "n_%s", coeffset_thruster_name(cs, 1 - t));
        const fmic_var *vo = by_name(&L, out);
        CHECK(vo && vo->init_depends && strstr(vo->init_depends, own) &&
              !strstr(vo->init_depends, other) && strstr(vo->init_depends, "coefficient_file"),
              "%s: initial dependencies %s", out, vo && vo->init_depends ? vo->init_depends : "");
    }
    const fmic_var *x = by_name(&L, "x");
    CHECK(x && x->init_depends && !strcmp(x->init_depends, "x0") && x->init_constant &&
          !strcmp(x->init_constant, "x0"), "x: x0, constant");
    const fmic_var *ft = by_name(&L, "FX_thrusters");
    CHECK(ft && ft->init_depends && strstr(ft->init_depends, "n_bow_tunnel") &&
          strstr(ft->init_depends, "enable_thrusters") && !strstr(ft->init_depends, "rtol"),
          "FX_thrusters: initial dependencies %s", ft && ft->init_depends ? ft->init_depends : "");
    /* the generator refuses an initial dependency that is not a known of Initialization
       Mode (an output here) */
    fmic_var *bad = (fmic_var *)by_name(&L, "y");
    size_t nu;
    const fmic_unit *units = fmic_units(&nu);
    const char *keep = bad ? bad->init_depends : NULL;
    if (bad)
        bad->init_depends = "x";
    FILE *sink = tmpfile();
    CHECK(sink && bad && fmic_mdgen_write(sink, 3, "@MODEL_STRUCTURE@", NULL, 0, L.v, L.n, units,
                                          nu, err, sizeof err) != 0 &&
          strstr(err, "is not a known of Initialization Mode"),
          "an output as initial dependency refused: %s", err);
    if (bad)
        bad->init_depends = keep;
    if (sink)
        fclose(sink);
    fmu_varlist_free(&L);
    coeffset_free(cs);
    return tu_finish("fmu.varlist");
}
