/* ap_mdgen: build tool that writes the Autopilot FMU's modelDescription.xml and its
 * identity source (the GUID compiled into the binary) from modelDescription.xml.in and the
 * variable table, with start values from the C defaults.
 *
 *   ap_mdgen --template T --hash-list FILES.txt --flags "compiler and flags" --version V
 *            --out-xml modelDescription.xml --out-identity Autopilot_identity.c
 *
 * GUID: a 128-bit hash of every file named in FILES.txt (the FMU's sources and the
 * template), the model identifier and the compiler flags: any change gives a new GUID
 * (libcosim caches unpacked FMUs by GUID). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ap_fmu_vars.h"

static const char *arg(int argc, char **argv, const char *name)
{
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return argv[i + 1];
    return NULL;
}

static int die(const char *msg)
{
    fprintf(stderr, "ap_mdgen: %s\n", msg);
    return 1;
}

/* Hashes every listed file (base name and content). */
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
    const char *tpl_path = arg(argc, argv, "--template"), *list = arg(argc, argv, "--hash-list"),
               *flags = arg(argc, argv, "--flags"), *version = arg(argc, argv, "--version"),
               *out_xml = arg(argc, argv, "--out-xml"), *out_id = arg(argc, argv, "--out-identity");
    if (!tpl_path || !out_xml || !out_id)
        return die("usage: ap_mdgen --template T [--hash-list FILE] [--flags F] [--version V] "
                   "--out-xml X --out-identity C");
    ap_fmu_data *defaults = calloc(1, sizeof *defaults);
    fmic_var *vars = calloc(AP_NVARS, sizeof *vars);
    if (!defaults || !vars)
        return die("out of memory");
    ap_fmu_data_default(defaults);
    char err[1024];
    if (ap_params_check(&defaults->par, err, sizeof err) != 0)
        return die(err);
    ap_fmu_describe(vars, defaults);
    size_t nunits;
    const fmic_unit *units = ap_fmu_units(&nunits);
    size_t tlen;
    char *tpl = fmic_read_file(tpl_path, &tlen, err, sizeof err);
    if (!tpl)
        return die(err);

    const char *id = "Autopilot";
    fmic_hash h;
    fmic_hash_init(&h);
    fmic_hash_add(&h, id, strlen(id) + 1);
    if (flags)
        fmic_hash_add(&h, flags, strlen(flags) + 1);
    fmic_hash_add(&h, tpl, tlen);
    if (list && hash_files(&h, list, err, sizeof err) != 0)
        return die(err);
    char guid[39];
    fmic_hash_guid(&h, guid);

    const char *cosim =
        "modelIdentifier=\"Autopilot\"\n    needsExecutionTool=\"false\"\n"
        "    canHandleVariableCommunicationStepSize=\"true\"\n"
        "    canInterpolateInputs=\"false\"\n    maxOutputDerivativeOrder=\"0\"\n"
        "    canRunAsynchronuously=\"false\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
        "    canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\n"
        "    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"false\"";
    const fmic_subst subst[] = {
        {"MODEL_NAME", "Autopilot"},
        {"GUID", guid},
        {"DESCRIPTION",
         "AUV autopilot: depth through pitch, heading and speed PID loops (derivative on "
         "measurement, conditional-integration anti-windup, output limits) and line-of-sight "
         "waypoint guidance; discrete time, one sample per communication step. Signs: "
         "positive rudder turns to port, positive stern plane dives (Prestero, Healey)."},
        {"VERSION", version ? version : "0"},
        {"GENERATION_TOOL", "auv_fmu ap_mdgen"},
        {"COSIM_CAPABILITIES", cosim},
        {"DEFAULT_EXPERIMENT",
         "<DefaultExperiment startTime=\"0\" stopTime=\"100\" stepSize=\"0.05\"/>"},
    };
    FILE *out = fopen(out_xml, "w");
    if (!out)
        return die("cannot write the modelDescription");
    int rc = fmic_mdgen_write(out, tpl, subst, sizeof subst / sizeof subst[0], vars, AP_NVARS,
                              units, nunits, err, sizeof err);
    if (fclose(out) != 0 && rc == 0)
        return die("write error on the modelDescription");
    if (rc != 0) {
        remove(out_xml);
        return die(err);
    }
    out = fopen(out_id, "w");
    if (!out)
        return die("cannot write the identity source");
    fprintf(out, "/* Generated by ap_mdgen; do not edit. */\n#include \"ap_fmu.h\"\n\n"
                 "const char ap_fmu_guid[] = \"%s\";\n", guid);
    if (fclose(out) != 0)
        return die("write error on the identity source");
    free(tpl);
    free(vars);
    free(defaults);
    return 0;
}
