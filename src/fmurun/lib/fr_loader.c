/* Shared-object loading (see fr_loader.h). */
#include "fr_loader.h"

#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "port.h"

_Static_assert(sizeof(void *) == sizeof(void (*)(void)), "dlsym results are stored as function pointers");

typedef enum {
    REQ_NONE,
    REQ_ALWAYS,
    REQ_CS,
    REQ_STATE,
    REQ_SERIALIZE,
    REQ_DIRDER,
    REQ_INTERP,
    REQ_OUTDER,
    REQ_ASYNC,
    REQ_ME
} requirement;

typedef struct sym_entry {
    const char *name;
    size_t offset;
    requirement req;
} sym_entry;

#define SYM(n, r) {"fmi2" #n, offsetof(fr_fmi2_api, n), r}
static const sym_entry SYMBOLS[] = {
    SYM(GetTypesPlatform, REQ_ALWAYS), SYM(GetVersion, REQ_ALWAYS), SYM(SetDebugLogging, REQ_ALWAYS),
    SYM(Instantiate, REQ_ALWAYS), SYM(FreeInstance, REQ_ALWAYS), SYM(SetupExperiment, REQ_ALWAYS),
    SYM(EnterInitializationMode, REQ_ALWAYS), SYM(ExitInitializationMode, REQ_ALWAYS), SYM(Terminate, REQ_ALWAYS),
    SYM(Reset, REQ_ALWAYS), SYM(GetReal, REQ_ALWAYS), SYM(GetInteger, REQ_ALWAYS), SYM(GetBoolean, REQ_ALWAYS),
    SYM(GetString, REQ_ALWAYS), SYM(SetReal, REQ_ALWAYS), SYM(SetInteger, REQ_ALWAYS), SYM(SetBoolean, REQ_ALWAYS),
    SYM(SetString, REQ_ALWAYS), SYM(GetFMUstate, REQ_STATE), SYM(SetFMUstate, REQ_STATE),
    SYM(FreeFMUstate, REQ_STATE), SYM(SerializedFMUstateSize, REQ_SERIALIZE), SYM(SerializeFMUstate, REQ_SERIALIZE),
    SYM(DeSerializeFMUstate, REQ_SERIALIZE), SYM(GetDirectionalDerivative, REQ_DIRDER),
    SYM(SetRealInputDerivatives, REQ_INTERP), SYM(GetRealOutputDerivatives, REQ_OUTDER), SYM(DoStep, REQ_CS),
    SYM(CancelStep, REQ_ASYNC), SYM(GetStatus, REQ_CS), SYM(GetRealStatus, REQ_CS),
    SYM(GetIntegerStatus, REQ_CS), SYM(GetBooleanStatus, REQ_CS), SYM(GetStringStatus, REQ_CS),
    SYM(EnterEventMode, REQ_ME), SYM(NewDiscreteStates, REQ_ME), SYM(EnterContinuousTimeMode, REQ_ME),
    SYM(CompletedIntegratorStep, REQ_ME), SYM(SetTime, REQ_ME), SYM(SetContinuousStates, REQ_ME),
    SYM(GetDerivatives, REQ_ME), SYM(GetEventIndicators, REQ_ME), SYM(GetContinuousStates, REQ_ME),
    SYM(GetNominalsOfContinuousStates, REQ_ME),
};
#undef SYM

/* Every fmi3 function is looked up; those fmurun calls are required as in FMI3_REQUIRED. */
#define SYM3(n) {"fmi3" #n, offsetof(fr_fmi3_api, n), REQ_NONE},
static const sym_entry SYMBOLS3[] = {FMI3_FUNCTIONS(SYM3)};
#undef SYM3

typedef struct req_entry {
    const char *name;
    requirement req;
} req_entry;

static const req_entry FMI3_REQUIRED[] = {
    {"fmi3GetVersion", REQ_ALWAYS}, {"fmi3SetDebugLogging", REQ_ALWAYS}, {"fmi3FreeInstance", REQ_ALWAYS},
    {"fmi3EnterInitializationMode", REQ_ALWAYS}, {"fmi3ExitInitializationMode", REQ_ALWAYS},
    {"fmi3Terminate", REQ_ALWAYS}, {"fmi3Reset", REQ_ALWAYS}, {"fmi3GetFloat64", REQ_ALWAYS},
    {"fmi3GetInt32", REQ_ALWAYS}, {"fmi3GetBoolean", REQ_ALWAYS}, {"fmi3GetString", REQ_ALWAYS},
    {"fmi3SetFloat64", REQ_ALWAYS}, {"fmi3SetInt32", REQ_ALWAYS}, {"fmi3SetBoolean", REQ_ALWAYS},
    {"fmi3SetString", REQ_ALWAYS}, {"fmi3InstantiateCoSimulation", REQ_CS}, {"fmi3DoStep", REQ_CS},
    {"fmi3InstantiateModelExchange", REQ_ME}, {"fmi3EnterEventMode", REQ_ME}, {"fmi3UpdateDiscreteStates", REQ_ME},
    {"fmi3EnterContinuousTimeMode", REQ_ME}, {"fmi3CompletedIntegratorStep", REQ_ME}, {"fmi3SetTime", REQ_ME},
    {"fmi3SetContinuousStates", REQ_ME}, {"fmi3GetContinuousStateDerivatives", REQ_ME},
    {"fmi3GetEventIndicators", REQ_ME}, {"fmi3GetContinuousStates", REQ_ME},
    {"fmi3GetNominalsOfContinuousStates", REQ_ME}, {"fmi3GetFMUState", REQ_STATE}, {"fmi3SetFMUState", REQ_STATE},
    {"fmi3FreeFMUState", REQ_STATE}, {"fmi3SerializedFMUStateSize", REQ_SERIALIZE},
    {"fmi3SerializeFMUState", REQ_SERIALIZE}, {"fmi3DeserializeFMUState", REQ_SERIALIZE},
    {"fmi3GetDirectionalDerivative", REQ_DIRDER}, {"fmi3GetOutputDerivatives", REQ_OUTDER},
};

static requirement requirement3(const char *name)
{
    for (size_t i = 0; i < sizeof FMI3_REQUIRED / sizeof FMI3_REQUIRED[0]; i++)
        if (strcmp(FMI3_REQUIRED[i].name, name) == 0) return FMI3_REQUIRED[i].req;
    return REQ_NONE;
}

static bool required(requirement r, const fr_model_description *md, const char **why)
{
    const fr_cs_capabilities *cs = &md->cs;
    switch (r) {
    case REQ_ME: /* in the same binary only when both interfaces share the modelIdentifier */
        *why = "<ModelExchange> with the same modelIdentifier";
        return md->me.present && strcmp(md->me.model_identifier, md->model_identifier) == 0;
    case REQ_NONE: *why = ""; return false;
    case REQ_ALWAYS: *why = "every FMU"; return true;
    case REQ_CS: *why = "every co-simulation FMU"; return cs->present;
    case REQ_STATE: *why = "canGetAndSetFMUstate=\"true\""; return cs->can_get_and_set_fmu_state;
    case REQ_SERIALIZE: *why = "canSerializeFMUstate=\"true\""; return cs->can_serialize_fmu_state;
    case REQ_DIRDER: *why = "providesDirectionalDerivative=\"true\""; return cs->provides_directional_derivative;
    case REQ_INTERP: *why = "canInterpolateInputs=\"true\""; return cs->can_interpolate_inputs;
    case REQ_OUTDER: *why = "maxOutputDerivativeOrder > 0"; return cs->max_output_derivative_order > 0;
    case REQ_ASYNC: *why = "canRunAsynchronuously=\"true\""; return cs->can_run_asynchronuously;
    }
    return false;
}

char *fr_file_uri(const char *abs_path, bool dir)
{
    static const char hex[] = "0123456789ABCDEF";
    size_t n = strlen(abs_path);
    char *out = malloc(n * 3 + sizeof "file://" + 2);
    if (!out) return NULL;
    char *p = out;
    memcpy(p, "file://", 7);
    p += 7;
    /* a Windows drive path C:/x is file:///C:/x */
    bool drive = n >= 2 && abs_path[1] == ':' && abs_path[0] != '/';
    if (drive) *p++ = '/';
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)abs_path[i];
        bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '.' || c == '_' || c == '~' || c == '/' || (drive && i == 1);
        if (keep) {
            *p++ = (char)c;
        } else {
            *p++ = '%';
            *p++ = hex[c >> 4];
            *p++ = hex[c & 15];
        }
    }
    if (dir && (p == out + 7 || p[-1] != '/')) *p++ = '/';
    *p = '\0';
    return out;
}

typedef struct platform_list {
    char *buf;
    size_t size, used;
    int count;
} platform_list;

static void add_platform(const char *name, void *ctx)
{
    platform_list *l = ctx;
    if (name[0] == '.') return;
    if (l->used < l->size) l->used += (size_t)snprintf(l->buf + l->used, l->size - l->used, " %s", name);
    l->count++;
}

/* Lists the platform folders an FMU does ship, for the "no binary for this platform" message. */
static void list_platforms(const char *root, char *buf, size_t size)
{
    buf[0] = '\0';
    size_t n = strlen(root) + sizeof "/binaries";
    char *path = malloc(n);
    if (!path) return;
    snprintf(path, n, "%s/binaries", root);
    platform_list l = {buf, size, (size_t)snprintf(buf, size, "it has binaries for:"), 0};
    int rc = port_list_dir(path, add_platform, &l);
    free(path);
    if (rc != 0) snprintf(buf, size, "it has no binaries/ folder");
    else if (l.count == 0) snprintf(buf, size, "its binaries/ folder is empty");
}

/* Resolves the symbols of table into api; -1 (err set) when a required one is missing. */
static int resolve(fr_fmu *fmu, const sym_entry *table, size_t n, bool fmi3, void *api, const fr_model_description *md,
                   const char *bin_dir, fr_error *err)
{
    for (size_t i = 0; i < n; i++) {
        void *sym = port_dlsym(fmu->handle, table[i].name);
        const char *why;
        if (!sym && required(fmi3 ? requirement3(table[i].name) : table[i].req, md, &why)) {
            fr_error_set(err, "%s%s" PORT_SHLIB_SUFFIX " does not export %s (required for %s)", bin_dir,
                         md->model_identifier, table[i].name, why);
            return -1;
        }
        memcpy((char *)api + table[i].offset, &sym, sizeof sym);
    }
    return 0;
}

/* FMI 3.0 has no types platform; fmi3GetVersion says "3.0" (a patch release may add ".N"). */
static int check_version3(const fr_fmu *fmu, fr_error *err)
{
    const char *version = fmu->api3.GetVersion();
    size_t n = strlen(fmi3Version);
    if (!version || strncmp(version, fmi3Version, n) != 0 || (version[n] != '\0' && version[n] != '.')) {
        fr_error_set(err, "fmi3GetVersion() returned \"%s\", expected \"%s\"", version ? version : "(null)", fmi3Version);
        return -1;
    }
    return 0;
}

static int check_version2(const fr_fmu *fmu, fr_error *err)
{
    const char *version = fmu->api.GetVersion();
    if (!version || strcmp(version, fmi2Version) != 0) {
        fr_error_set(err, "fmi2GetVersion() returned \"%s\", expected \"%s\"", version ? version : "(null)", fmi2Version);
        return -1;
    }
    const char *platform = fmu->api.GetTypesPlatform();
    if (!platform || strcmp(platform, fmi2TypesPlatform) != 0) {
        fr_error_set(err, "fmi2GetTypesPlatform() returned \"%s\", expected \"%s\"", platform ? platform : "(null)",
                     fmi2TypesPlatform);
        return -1;
    }
    return 0;
}

int fr_fmu_load(fr_fmu *fmu, const char *root, const fr_model_description *md, fr_error *err)
{
    memset(fmu, 0, sizeof *fmu);
    const bool fmi3 = md->fmi_major == 3;
    fmu->fmi_major = fmi3 ? 3 : 2;
    const char *bin_dir = fmi3 ? "binaries/" PORT_FMI3_PLATFORM "/" : "binaries/" PORT_FMI_PLATFORM "/";
    const char *id = md->model_identifier;
    size_t n = strlen(root) + strlen(bin_dir) + strlen(id) + sizeof "/" PORT_SHLIB_SUFFIX;
    fmu->binary_path = malloc(n);
    if (!fmu->binary_path) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    snprintf(fmu->binary_path, n, "%s/%s%s" PORT_SHLIB_SUFFIX, root, bin_dir, id);
    if (port_file_kind(fmu->binary_path, 0) != PORT_FILE) {
        char platforms[256];
        list_platforms(root, platforms, sizeof platforms);
        fr_error_set(err, "the FMU has no binary for this platform, %s%s" PORT_SHLIB_SUFFIX " (%s)", bin_dir, id,
                     platforms);
        fr_fmu_unload(fmu);
        return -1;
    }
    char why_not[512];
    fmu->handle = port_dlopen(fmu->binary_path, why_not, sizeof why_not);
    if (!fmu->handle) {
        fr_error_set(err, "cannot load %s%s" PORT_SHLIB_SUFFIX ": %s", bin_dir, id, why_not);
        fr_fmu_unload(fmu);
        return -1;
    }
    int rc = fmi3 ? resolve(fmu, SYMBOLS3, sizeof SYMBOLS3 / sizeof SYMBOLS3[0], true, &fmu->api3, md, bin_dir, err)
                  : resolve(fmu, SYMBOLS, sizeof SYMBOLS / sizeof SYMBOLS[0], false, &fmu->api, md, bin_dir, err);
    if (rc == 0) rc = fmi3 ? check_version3(fmu, err) : check_version2(fmu, err);
    if (rc != 0) {
        fr_fmu_unload(fmu);
        return -1;
    }
    n = strlen(root) + sizeof "/resources/";
    char *res = malloc(n);
    if (!res) {
        fr_error_set(err, "out of memory");
        fr_fmu_unload(fmu);
        return -1;
    }
    snprintf(res, n, "%s/resources", root);
    fmu->resource_uri = fr_file_uri(res, true);
    strcat(res, "/"); /* FMI 3.0: a path with a trailing separator */
    fmu->resource_path = res;
    if (!fmu->resource_uri) {
        fr_error_set(err, "out of memory");
        fr_fmu_unload(fmu);
        return -1;
    }
    return 0;
}

void fr_fmu_unload(fr_fmu *fmu)
{
    if (!fmu) return;
    if (fmu->handle) port_dlclose(fmu->handle);
    free(fmu->binary_path);
    free(fmu->resource_uri);
    free(fmu->resource_path);
    memset(fmu, 0, sizeof *fmu);
}
