/* Fuzz target: the vehicle FMU's state deserializer. One REMUS 100 instance (the FMU's own
 * objects, linked in) serves every input: the input is deserialized; a state that is
 * accepted must serialize back to the same bytes and be applied by fmi2SetFMUstate or
 * refused with fmi2Error; either way the instance must then take back a known good state
 * and step from it. Input format: see fuzz_fmustate.h. */
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "fmi2_api.h"
#include "fmi_common.h"
#include "fmu_identity.h"
#include "fmu_instance.h"
#include "fuzz_common.h"
#include "fuzz_fmustate.h"

#ifndef AUV_RESOURCES_DIR
#error "AUV_RESOURCES_DIR must name the resources/ folder"
#endif

/* The fuzzer's one instance and its known good state (process state by necessity: the
 * entry point has no context argument). */
static struct {
    fmi2Component c;
    fmi2FMUstate good;
    fmi2ValueReference *out; /* every Real output, from the instance's own variable list */
    size_t nout;
    int verbose;
} fz;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    if (!fz.verbose) return;
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%s] %d %s: ", name ? name : "?", (int)status, category ? category : "?");
    vfprintf(stderr, message ? message : "", ap);
    fputc('\n', stderr);
    va_end(ap);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fz.verbose = getenv("FUZZ_VERBOSE") != NULL;
    fz.c = fmi2Instantiate("fuzz", fmi2CoSimulation, fmu_guid, "file://" AUV_RESOURCES_DIR "/",
                           &callbacks, fmi2False, fmi2False);
    FUZZ_CHECK(fz.c != NULL);
    FUZZ_CHECK(fmi2SetupExperiment(fz.c, fmi2True, 1e-6, 0.0, fmi2False, 0.0) == fmi2OK);
    FUZZ_CHECK(fmi2EnterInitializationMode(fz.c) == fmi2OK);
    FUZZ_CHECK(fmi2ExitInitializationMode(fz.c) == fmi2OK);
    FUZZ_CHECK(fmi2DoStep(fz.c, 0.0, 0.1, fmi2True) == fmi2OK);
    FUZZ_CHECK(fmi2GetFMUstate(fz.c, &fz.good) == fmi2OK && fz.good != NULL);
    const fmu_varlist *L = &((const fmu_instance *)fz.c)->vars;
    fz.out = calloc(L->n ? L->n : 1, sizeof *fz.out);
    FUZZ_CHECK(fz.out != NULL);
    for (size_t i = 0; i < L->n; i++)
        if (L->v[i].type == FMIC_REAL && L->v[i].causality == FMIC_OUTPUT) fz.out[fz.nout++] = L->v[i].vr;
    FUZZ_CHECK(fz.nout > 0);
    return 0;
}

/* Steps from the restored point and reads the outputs: a completed step gives finite values. */
static void step_and_read(void)
{
    fmi2Real t = 0.0;
    fmi2Real *y = calloc(fz.nout, sizeof *y);
    FUZZ_CHECK(y != NULL);
    if (fmi2GetRealStatus(fz.c, fmi2LastSuccessfulTime, &t) != fmi2OK || !isfinite(t)) {
        free(y);
        return;
    }
    fmi2Status s = fmi2DoStep(fz.c, t, FUZZ_STATE_STEP_H, fmi2True);
    fmi2Status g = fmi2GetReal(fz.c, fz.out, fz.nout, y);
    if (s == fmi2OK && g == fmi2OK)
        for (size_t i = 0; i < fz.nout; i++)
            if (!isfinite(y[i])) {
                fprintf(stderr, "output vr %u = %g after a successful step\n", fz.out[i], y[i]);
                abort();
            }
    free(y);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!fz.c) LLVMFuzzerInitialize(NULL, NULL);
    if (size < 1) return 0;
    unsigned flags = data[0];
    size_t len = size - 1;
    fmi2Byte *buf = malloc(len ? len : 1);
    FUZZ_CHECK(buf != NULL);
    if (len) memcpy(buf, data + 1, len);
    if ((flags & FUZZ_STATE_FIX_ENVELOPE) && len >= FMIC_ENVELOPE_HEAD + FMIC_ENVELOPE_TAIL) {
        uint64_t total = len;
        memcpy(buf + 16, &total, sizeof total);
        uint64_t sum = fmic_fnv1a64(buf, len - FMIC_ENVELOPE_TAIL);
        memcpy(buf + len - FMIC_ENVELOPE_TAIL, &sum, sizeof sum);
    }

    fmi2FMUstate st = NULL;
    if (flags & FUZZ_STATE_REPLACE) FUZZ_CHECK(fmi2GetFMUstate(fz.c, &st) == fmi2OK && st);
    fmi2FMUstate before = st;
    fmi2Status s = fmi2DeSerializeFMUstate(fz.c, buf, len, &st);
    FUZZ_CHECK(s == fmi2OK || s == fmi2Error);
    if (s != fmi2OK) {
        FUZZ_CHECK(st == before);
    } else {
        FUZZ_CHECK(st != NULL);
        size_t n = 0;
        FUZZ_CHECK(fmi2SerializedFMUstateSize(fz.c, st, &n) == fmi2OK);
        FUZZ_CHECK(n >= FMIC_ENVELOPE_HEAD + FMIC_ENVELOPE_TAIL && n <= len);
        fmi2Byte *back = malloc(n);
        FUZZ_CHECK(back != NULL);
        FUZZ_CHECK(fmi2SerializeFMUstate(fz.c, st, back, n) == fmi2OK);
        FUZZ_CHECK(memcmp(back, buf, n) == 0);
        free(back);
        s = fmi2SetFMUstate(fz.c, st);
        FUZZ_CHECK(s == fmi2OK || s == fmi2Error);
        if (s == fmi2OK && (flags & FUZZ_STATE_STEP)) step_and_read();
    }
    if (st) FUZZ_CHECK(fmi2FreeFMUstate(fz.c, &st) == fmi2OK && st == NULL);
    free(buf);

    /* whatever happened, the instance takes the good state back and steps on */
    FUZZ_CHECK(fmi2SetFMUstate(fz.c, fz.good) == fmi2OK);
    if (flags & FUZZ_STATE_STEP) FUZZ_CHECK(fmi2DoStep(fz.c, 0.1, FUZZ_STATE_STEP_H, fmi2True) == fmi2OK);
    return 0;
}
