/* mdgen: build tool that writes a vehicle FMU's modelDescription.xml and its identity
 * source (GUID, model identifier, packaged set) from modelDescription.xml.in, the variable
 * table and the packaged coefficient set.
 *
 *   mdgen --template T --coeffset SET.xml --xsd coeffset.xsd --id NAME
 *         --hash-list FILES.txt --flags "compiler and flags" --version V
 *         --out-xml modelDescription.xml --out-identity NAME_identity.c
 *         [--template3 T3 --out-xml3 modelDescription.xml]
 *
 * With --template3 it also writes the FMI 3.0 description of the same binary (same
 * variables, same GUID as its instantiationToken).
 *
 * GUID: a 128-bit hash of the template, the set, its schema, the contents of every file
 * named in FILES.txt (the sources of the FMU), the model identifier and the compiler flags, so a change of any of them gives a new GUID (libcosim caches FMUs by GUID). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "fmi_mdgen.h"
#include "fmu_vars.h"

static int die(const char *msg)
{
    fprintf(stderr, "mdgen: %s\n", msg);
    return 1;
}

/* The project's unit table (fmic_units) and the set's coefficient units, for the generator.
 * *n receives the count; the array is malloc'ed (names point into the set or static text
 * or *strings). */
static fmic_unit *units_build(const coeffset *pkg, size_t *n, char **strings, char *err,
                              size_t errlen)
{
    const size_t ncoef = coeffset_count(pkg);
    size_t ntable;
    const fmic_unit *table = fmic_units(&ntable);
    fmic_unit *u = calloc(ntable + ncoef, sizeof *u);
    char *pool = calloc(ncoef ? ncoef : 1, 192);
    if (!u || !pool) {
        free(u);
        free(pool);
        snprintf(err, errlen, "out of memory building units");
        return NULL;
    }
    memcpy(u, table, ntable * sizeof *table);
    size_t k = ntable;
    for (size_t i = 0; i < ncoef; i++) {
        char *name = pool + 192 * i, *disp = name + 128;
        if (fmu_coef_unit(pkg, i, &u[k], name, 128, disp, 64) == 0) {
            u[k].name = name;
            if (u[k].ndisplay)
                u[k].display[0].name = disp;
            k++;
        }
    }
    *n = k;
    *strings = pool;
    return u;
}

int main(int argc, char **argv)
{
    const char *tpl_path = fmic_arg(argc, argv, "--template"),
               *set = fmic_arg(argc, argv, "--coeffset"), *xsd = fmic_arg(argc, argv, "--xsd"),
               *id = fmic_arg(argc, argv, "--id"), *list = fmic_arg(argc, argv, "--hash-list"),
               *flags = fmic_arg(argc, argv, "--flags"), *version = fmic_arg(argc, argv, "--version"),
               *out_xml = fmic_arg(argc, argv, "--out-xml"),
               *out_id = fmic_arg(argc, argv, "--out-identity"),
               *tpl3_path = fmic_arg(argc, argv, "--template3"),
               *out_xml3 = fmic_arg(argc, argv, "--out-xml3");
    if (!tpl_path || !set || !xsd || !id || !out_xml || !out_id || !tpl3_path != !out_xml3)
        return die("usage: mdgen --template T --coeffset SET --xsd XSD --id NAME "
                   "[--hash-list FILE] [--flags F] [--version V] --out-xml X --out-identity C "
                   "[--template3 T3 --out-xml3 X3]");
    char err[1024];
    coeffset *cs = coeffset_load(set, xsd, err, sizeof err);
    if (!cs)
        return die(err);
    vehicle_params p;
    if (coeffset_to_params(cs, &p, err, sizeof err) != 0)
        return die(err);
    fmu_values defaults;
    fmu_values_defaults(&defaults, &p);
    int enable[VF_COUNT];
    fmu_enable_defaults(&p, enable);
    fmu_varlist L;
    if (fmu_varlist_build(&L, cs, &defaults, enable, err, sizeof err) != 0 ||
        fmu_varlist_add_init_deps(&L, cs, err, sizeof err) != 0)
        return die(err);
    size_t nunits;
    char *unit_strings;
    fmic_unit *units = units_build(cs, &nunits, &unit_strings, err, sizeof err);
    if (!units)
        return die(err);
    size_t tlen;
    char *tpl = fmic_read_file(tpl_path, &tlen, err, sizeof err);
    if (!tpl)
        return die(err);

    fmic_hash h;
    fmic_hash_start(&h, id, flags, tpl, tlen);
    /* the set and its schema always count, whatever the list holds */
    const char *own[] = {set, xsd};
    for (int i = 0; i < 2; i++) {
        size_t n;
        char *data = fmic_read_file(own[i], &n, err, sizeof err);
        if (!data)
            return die(err);
        fmic_hash_add(&h, data, n);
        free(data);
    }
    if (list && fmic_hash_file_list(&h, list, err, sizeof err) != 0)
        return die(err);
    char guid[39];
    fmic_hash_guid(&h, guid);

    const char *slash = strrchr(set, '/');
    const char *set_name = slash ? slash + 1 : set;
    char descr[1024], cosim[1024];
    snprintf(descr, sizeof descr,
             "6-DOF AUV %s (coefficient set %s: %s). NED/SNAME conventions, SI units; CVODE inside.",
             coeffset_vehicle(cs), set_name, coeffset_source(cs));
    char *descr_x = fmic_xml_escape(descr), *name_x = fmic_xml_escape(id);
    if (!descr_x || !name_x)
        return die("out of memory");
    fmic_cosim_capabilities(cosim, sizeof cosim, name_x, 1, 1);
    char me[1024];
    snprintf(me, sizeof me,
             "modelIdentifier=\"%s\"\n    needsExecutionTool=\"false\"\n"
             "    completedIntegratorStepNotNeeded=\"false\"\n"
             "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
             "    canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\n"
             "    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"true\"",
             name_x);
    const fmic_subst subst[] = {
        {"MODEL_NAME", name_x},
        {"MODEL_IDENTIFIER", name_x},
        {"GUID", guid},
        {"DESCRIPTION", descr_x},
        {"VERSION", version ? version : "0"},
        {"GENERATION_TOOL", "auv_fmu mdgen"},
        {"COSIM_CAPABILITIES", cosim},
        {"ME_CAPABILITIES", me},
        {"DEFAULT_EXPERIMENT",
         "<DefaultExperiment startTime=\"0\" stopTime=\"100\" tolerance=\"1e-06\" stepSize=\"0.05\"/>"},
    };
    if (fmic_mdgen_write_file(out_xml, 2, tpl, subst, sizeof subst / sizeof subst[0], L.v, L.n,
                              units, nunits, err, sizeof err) != 0)
        return die(err);
    if (tpl3_path) {
        char *tpl3 = fmic_read_file(tpl3_path, NULL, err, sizeof err);
        if (!tpl3)
            return die(err);
        char cosim3[2048], me3[1024];
        fmic_cosim_capabilities3(cosim3, sizeof cosim3, name_x, 1, 1);
        snprintf(me3, sizeof me3,
                 "modelIdentifier=\"%s\"\n    needsExecutionTool=\"false\"\n"
                 "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
                 "    canGetAndSetFMUState=\"true\"\n    canSerializeFMUState=\"true\"\n"
                 "    providesDirectionalDerivatives=\"true\"\n"
                 "    providesAdjointDerivatives=\"true\"\n"
                 "    providesPerElementDependencies=\"false\"\n"
                 "    needsCompletedIntegratorStep=\"true\"\n"
                 "    providesEvaluateDiscreteStates=\"false\"", name_x);
        fmic_subst subst3[sizeof subst / sizeof subst[0]];
        memcpy(subst3, subst, sizeof subst);
        fmic_subst_set(subst3, sizeof subst3 / sizeof subst3[0], "COSIM_CAPABILITIES", cosim3);
        fmic_subst_set(subst3, sizeof subst3 / sizeof subst3[0], "ME_CAPABILITIES", me3);
        if (fmic_mdgen_write_file(out_xml3, 3, tpl3, subst3, sizeof subst3 / sizeof subst3[0],
                                  L.v, L.n, units, nunits, err, sizeof err) != 0)
            return die(err);
        free(tpl3);
    }
    char identity[4096];
    snprintf(identity, sizeof identity,
             "/* Generated by mdgen from %s; do not edit. */\n#include \"fmu_identity.h\"\n\n"
             "const char fmu_guid[] = \"%s\";\nconst char fmu_model_identifier[] = \"%s\";\n"
             "const char fmu_default_coeffset[] = \"%s\";\n", set_name, guid, id, set_name);
    if (fmic_write_text_file(out_id, identity, "identity source", err, sizeof err) != 0)
        return die(err);
    free(descr_x);
    free(name_x);
    free(tpl);
    free(units);
    free(unit_strings);
    fmu_varlist_free(&L);
    coeffset_free(cs);
    return 0;
}
