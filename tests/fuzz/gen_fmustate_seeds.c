/* Writes the fuzz_fmustate seed corpus: serialized states of the fuzzer's REMUS 100
 * identity in each FMI state, with and without host overrides, each prefixed by a flag
 * byte (fuzz_fmustate.h). Run by hand when the state format changes:
 *   fuzz_fmustate_seeds tests/fuzz/corpus/fmustate */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"
#include "fmu_identity.h"
#include "fuzz_fmustate.h"

static void quiet(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                  fmi2String category, fmi2String message, ...)
{
    (void)env;
    (void)name;
    (void)status;
    (void)category;
    (void)message;
}

static const fmi2CallbackFunctions callbacks = {quiet, calloc, free, NULL, NULL};

/* Serializes the instance's current state into DIR/NAME, once per flag byte in flags. */
static int dump(fmi2Component c, const char *dir, const char *name, const unsigned char *flags, int nflags)
{
    fmi2FMUstate st = NULL;
    size_t n = 0;
    if (fmi2GetFMUstate(c, &st) != fmi2OK || fmi2SerializedFMUstateSize(c, st, &n) != fmi2OK) return -1;
    fmi2Byte *buf = malloc(n);
    if (!buf || fmi2SerializeFMUstate(c, st, buf, n) != fmi2OK) return -1;
    fmi2FreeFMUstate(c, &st);
    for (int i = 0; i < nflags; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s_%02x", dir, name, flags[i]);
        FILE *f = fopen(path, "wb");
        if (!f || fputc(flags[i], f) == EOF || fwrite(buf, 1, n, f) != n || fclose(f) != 0) {
            fprintf(stderr, "cannot write %s\n", path);
            free(buf);
            return -1;
        }
    }
    free(buf);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1];
    const unsigned char all[] = {0x00, FUZZ_STATE_FIX_ENVELOPE | FUZZ_STATE_STEP,
                                 FUZZ_STATE_REPLACE | FUZZ_STATE_STEP};
    const unsigned char one[] = {FUZZ_STATE_FIX_ENVELOPE | FUZZ_STATE_STEP};
    fmi2Component c = fmi2Instantiate("seed", fmi2CoSimulation, fmu_guid, "file://" AUV_RESOURCES_DIR "/",
                                      &callbacks, fmi2False, fmi2False);
    if (!c) return 1;
    int rc = 0;
    rc |= dump(c, dir, "instantiated", one, 1);
    fmi2ValueReference vr_u0 = 16, vr_z0 = 12;
    const fmi2Real v[] = {1.2, 4.0};
    const fmi2ValueReference vrs[] = {vr_u0, vr_z0};
    rc |= fmi2SetReal(c, vrs, 2, v) != fmi2OK;
    rc |= fmi2SetupExperiment(c, fmi2True, 1e-6, 0.0, fmi2True, 20.0) != fmi2OK;
    rc |= fmi2EnterInitializationMode(c) != fmi2OK;
    rc |= dump(c, dir, "init_mode", one, 1);
    rc |= fmi2ExitInitializationMode(c) != fmi2OK;
    rc |= dump(c, dir, "step0", all, 3);
    for (int k = 0; k < 10; k++) rc |= fmi2DoStep(c, 0.1 * k, 0.1, fmi2True) != fmi2OK;
    rc |= dump(c, dir, "step10", all, 3);
    rc |= fmi2Terminate(c) != fmi2OK;
    rc |= dump(c, dir, "terminated", one, 1);
    fmi2FreeInstance(c);
    if (rc) fprintf(stderr, "seed generation failed\n");
    return rc ? 1 : 0;
}
