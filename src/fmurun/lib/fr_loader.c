/* Shared-object loading (see fr_loader.h). */
#include "fr_loader.h"

#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "port.h"

_Static_assert(sizeof(void *) == sizeof(void (*)(void)), "dlsym results are stored as function pointers");

#define BIN_DIR "binaries/" PORT_FMI_PLATFORM "/"

typedef enum { REQ_ALWAYS, REQ_CS, REQ_STATE, REQ_SERIALIZE, REQ_DIRDER, REQ_INTERP, REQ_OUTDER, REQ_ASYNC, REQ_ME } requirement;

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

static bool required(requirement r, const fr_model_description *md, const char **why)
{
    const fr_cs_capabilities *cs = &md->cs;
    switch (r) {
    case REQ_ME: /* in the same binary only when both interfaces share the modelIdentifier */
        *why = "<ModelExchange> with the same modelIdentifier";
        return md->me.present && strcmp(md->me.model_identifier, md->model_identifier) == 0;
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

int fr_fmu_load(fr_fmu *fmu, const char *root, const fr_model_description *md, fr_error *err)
{
    memset(fmu, 0, sizeof *fmu);
    const char *id = md->model_identifier;
    size_t n = strlen(root) + strlen(id) + sizeof "/" BIN_DIR PORT_SHLIB_SUFFIX;
    fmu->binary_path = malloc(n);
    if (!fmu->binary_path) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    snprintf(fmu->binary_path, n, "%s/" BIN_DIR "%s" PORT_SHLIB_SUFFIX, root, id);
    if (port_file_kind(fmu->binary_path, 0) != PORT_FILE) {
        char platforms[256];
        list_platforms(root, platforms, sizeof platforms);
        fr_error_set(err, "the FMU has no binary for this platform, " BIN_DIR "%s" PORT_SHLIB_SUFFIX " (%s)", id,
                     platforms);
        fr_fmu_unload(fmu);
        return -1;
    }
    char why_not[512];
    fmu->handle = port_dlopen(fmu->binary_path, why_not, sizeof why_not);
    if (!fmu->handle) {
        fr_error_set(err, "cannot load " BIN_DIR "%s" PORT_SHLIB_SUFFIX ": %s", id, why_not);
        fr_fmu_unload(fmu);
        return -1;
    }
    for (size_t i = 0; i < sizeof SYMBOLS / sizeof SYMBOLS[0]; i++) {
        void *sym = port_dlsym(fmu->handle, SYMBOLS[i].name);
        const char *why;
        if (!sym && required(SYMBOLS[i].req, md, &why)) {
            fr_error_set(err, BIN_DIR "%s" PORT_SHLIB_SUFFIX " does not export %s (required for %s)", id,
                         SYMBOLS[i].name, why);
            fr_fmu_unload(fmu);
            return -1;
        }
        memcpy((char *)&fmu->api + SYMBOLS[i].offset, &sym, sizeof sym);
    }
    const char *version = fmu->api.GetVersion();
    if (!version || strcmp(version, fmi2Version) != 0) {
        fr_error_set(err, "fmi2GetVersion() returned \"%s\", expected \"%s\"", version ? version : "(null)", fmi2Version);
        fr_fmu_unload(fmu);
        return -1;
    }
    const char *platform = fmu->api.GetTypesPlatform();
    if (!platform || strcmp(platform, fmi2TypesPlatform) != 0) {
        fr_error_set(err, "fmi2GetTypesPlatform() returned \"%s\", expected \"%s\"", platform ? platform : "(null)",
                     fmi2TypesPlatform);
        fr_fmu_unload(fmu);
        return -1;
    }
    n = strlen(root) + sizeof "/resources";
    char *res = malloc(n);
    if (!res) {
        fr_error_set(err, "out of memory");
        fr_fmu_unload(fmu);
        return -1;
    }
    snprintf(res, n, "%s/resources", root);
    fmu->resource_uri = fr_file_uri(res, true);
    free(res);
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
    memset(fmu, 0, sizeof *fmu);
}
