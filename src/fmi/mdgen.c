/* mdgen: build tool that writes a vehicle FMU's modelDescription.xml and its identity
 * source (GUID, model identifier, packaged set) from modelDescription.xml.in, the variable
 * table and the packaged coefficient set.
 *
 *   mdgen --template T --coeffset SET.xml --xsd coeffset.xsd --id NAME
 *         --hash-list FILES.txt --flags "compiler and flags" --version V
 *         --out-xml modelDescription.xml --out-identity NAME_identity.c
 *
 * GUID: a 128-bit hash of the template, the set, its schema, the contents of every file
 * named in FILES.txt (the sources of the FMU), the model identifier and the compiler flags, so a change of any of them gives a new GUID (libcosim caches FMUs by GUID). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "fmi_mdgen.h"
#include "fmu_vars.h"

static const char *arg(int argc, char **argv, const char *name)
{
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return argv[i + 1];
    return NULL;
}

static int die(const char *msg)
{
    fprintf(stderr, "mdgen: %s\n", msg);
    return 1;
}

/* Hashes every listed file (content and base name). */
static int hash_files(fmic_hash *h, const char *list, char *err, size_t errlen)
{
    size_t len;
    char *names = fmic_read_file(list, &len, err, errlen);
    if (!names)
        return -1;
    for (char *line = strtok(names, "\n;"); line; line = strtok(NULL, "\n;")) {
        if (!line[0])
            continue;
        size_t n;
        char *data = fmic_read_file(line, &n, err, errlen);
        if (!data) {
            free(names);
            return -1;
        }
        const char *base = strrchr(line, '/');
        base = base ? base + 1 : line;
        fmic_hash_add(h, base, strlen(base) + 1);
        fmic_hash_add(h, data, n);
        free(data);
    }
    free(names);
    return 0;
}

int main(int argc, char **argv)
{
    const char *tpl_path = arg(argc, argv, "--template"), *set = arg(argc, argv, "--coeffset"),
               *xsd = arg(argc, argv, "--xsd"), *id = arg(argc, argv, "--id"),
               *list = arg(argc, argv, "--hash-list"), *flags = arg(argc, argv, "--flags"),
               *version = arg(argc, argv, "--version"), *out_xml = arg(argc, argv, "--out-xml"),
               *out_id = arg(argc, argv, "--out-identity");
    if (!tpl_path || !set || !xsd || !id || !out_xml || !out_id)
        return die("usage: mdgen --template T --coeffset SET --xsd XSD --id NAME "
                   "[--hash-list FILE] [--flags F] [--version V] --out-xml X --out-identity C");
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
    if (fmu_varlist_build(&L, cs, &defaults, enable, err, sizeof err) != 0)
        return die(err);
    size_t nunits;
    char *unit_strings;
    fmic_unit *units = fmu_units_build(cs, &nunits, &unit_strings, err, sizeof err);
    if (!units)
        return die(err);
    size_t tlen;
    char *tpl = fmic_read_file(tpl_path, &tlen, err, sizeof err);
    if (!tpl)
        return die(err);

    fmic_hash h;
    fmic_hash_init(&h);
    fmic_hash_add(&h, id, strlen(id) + 1);
    if (flags)
        fmic_hash_add(&h, flags, strlen(flags) + 1);
    fmic_hash_add(&h, tpl, tlen);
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
    if (list && hash_files(&h, list, err, sizeof err) != 0)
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
    snprintf(cosim, sizeof cosim,
             "modelIdentifier=\"%s\"\n    needsExecutionTool=\"false\"\n"
             "    canHandleVariableCommunicationStepSize=\"true\"\n"
             "    canInterpolateInputs=\"false\"\n    maxOutputDerivativeOrder=\"1\"\n"
             "    canRunAsynchronuously=\"false\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
             "    canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\n"
             "    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"true\"",
             name_x);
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
    FILE *out = fopen(out_xml, "w");
    if (!out)
        return die("cannot write the modelDescription");
    int rc = fmic_mdgen_write(out, tpl, subst, sizeof subst / sizeof subst[0], L.v, L.n, units,
                              nunits, err, sizeof err);
    if (fclose(out) != 0 && rc == 0)
        return die("write error on the modelDescription");
    if (rc != 0) {
        remove(out_xml);
        return die(err);
    }
    out = fopen(out_id, "w");
    if (!out)
        return die("cannot write the identity source");
    fprintf(out, "/* Generated by mdgen from %s; do not edit. */\n#include \"fmu_identity.h\"\n\n"
                 "const char fmu_guid[] = \"%s\";\nconst char fmu_model_identifier[] = \"%s\";\n"
                 "const char fmu_default_coeffset[] = \"%s\";\n", set_name, guid, id, set_name);
    if (fclose(out) != 0)
        return die("write error on the identity source");
    free(descr_x);
    free(name_x);
    free(tpl);
    free(units);
    free(unit_strings);
    fmu_varlist_free(&L);
    coeffset_free(cs);
    return 0;
}
