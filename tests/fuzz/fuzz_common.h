/* Shared by every fuzz target: the libFuzzer entry points and an invariant check that
 * aborts (so both libFuzzer and the replay runner see a failed invariant as a crash). */
#ifndef AUV_FUZZ_COMMON_H
#define AUV_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* Called once per input; returns 0 (libFuzzer's convention). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
/* Optional one-time setup before the first input. */
int LLVMFuzzerInitialize(int *argc, char ***argv);

#define FUZZ_CHECK(cond)                                                                     \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond); \
            abort();                                                                         \
        }                                                                                    \
    } while (0)

/* Creates a private scratch folder (mkdtemp under $TMPDIR or /tmp) and returns its path
 * (static storage for the process); aborts when that is impossible. */
const char *fuzz_scratch_dir(void);

/* Writes data to path (truncating); aborts on an I/O error. */
void fuzz_write_file(const char *path, const uint8_t *data, size_t size);

#endif
