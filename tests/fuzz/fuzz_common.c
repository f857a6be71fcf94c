/* Scratch files for the fuzz targets whose code under test reads from a path. A fuzz entry
 * point has no context argument, so the scratch folder is the one piece of process state
 * here: created on first use, removed at exit. */
#define _XOPEN_SOURCE 700 /* nftw */
#include "fuzz_common.h"

#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static char scratch[4096];

static int remove_cb(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path) == 0 ? 0 : -1;
}

static void remove_scratch(void)
{
    if (scratch[0]) nftw(scratch, remove_cb, 16, FTW_DEPTH | FTW_PHYS);
}

const char *fuzz_scratch_dir(void)
{
    if (scratch[0]) return scratch;
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp) tmp = "/tmp";
    int n = snprintf(scratch, sizeof scratch, "%s/auvfuzz-XXXXXX", tmp);
    if (n < 0 || (size_t)n >= sizeof scratch || !mkdtemp(scratch)) {
        fprintf(stderr, "fuzz: cannot create a scratch folder in %s: %s\n", tmp, strerror(errno));
        abort();
    }
    atexit(remove_scratch);
    return scratch;
}

void fuzz_write_file(const char *path, const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0) {
        fprintf(stderr, "fuzz: cannot write %s: %s\n", path, strerror(errno));
        abort();
    }
}
