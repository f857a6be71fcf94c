/* Fuzz target: the harness's hostile-zip extractor (fr_zip_extract). Each input is written
 * to a scratch file and extracted into a fresh folder. Small limits make every bound
 * reachable from a small input (the code paths are the ones the defaults use). Whether or
 * not the extraction succeeds, the folder must hold only regular files and folders, within
 * the limits. */
#define _XOPEN_SOURCE 700 /* nftw */
#include <ftw.h>
#include <stdbool.h>
#include <string.h>
#include <sys/stat.h>

#include "fr_archive.h"
#include "fuzz_common.h"

static const fr_zip_limits fuzz_limits = {
    .max_entry_bytes = 1u << 20,
    .max_total_bytes = 4u << 20,
    .max_entries = 64,
    .max_ratio = 200.0,
    .ratio_min_bytes = 64u << 10,
    .max_name_length = 255,
    .max_depth = 16,
};

/* nftw has no user pointer: the walk's tally is a file-scope variable, reset per input. */
static struct {
    unsigned long entries;
    unsigned long long bytes;
    bool bad;
} tally;

static int visit(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)path;
    if (ftw->level == 0) return 0;
    if (flag == FTW_F && S_ISREG(sb->st_mode)) {
        tally.bytes += (unsigned long long)sb->st_size;
        if ((unsigned long long)sb->st_size > fuzz_limits.max_entry_bytes) tally.bad = true;
    } else if (flag != FTW_D && flag != FTW_DP) {
        fprintf(stderr, "extracted something that is neither file nor folder: %s\n", path);
        tally.bad = true;
    }
    tally.entries++;
    if (ftw->level > (int)fuzz_limits.max_depth) tally.bad = true;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *dir = fuzz_scratch_dir();
    char zip[4200], out[4200];
    snprintf(zip, sizeof zip, "%s/in.zip", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    fuzz_write_file(zip, data, size);
    if (mkdir(out, 0700) != 0) {
        perror("fuzz_zip: mkdir");
        abort();
    }
    fr_error err;
    memset(&err, 'x', sizeof err);
    int rc = fr_zip_extract(zip, out, &fuzz_limits, &err);
    if (rc != 0) FUZZ_CHECK(memchr(err.msg, '\0', sizeof err.msg) != NULL && err.msg[0] != '\0');
    memset(&tally, 0, sizeof tally);
    FUZZ_CHECK(nftw(out, visit, 16, FTW_PHYS) == 0);
    FUZZ_CHECK(!tally.bad);
    /* folders implied by names count too, so entries can exceed the archive's own count */
    FUZZ_CHECK(tally.bytes <= fuzz_limits.max_total_bytes);
    if (rc == 0) FUZZ_CHECK(tally.entries <= fuzz_limits.max_entries * (fuzz_limits.max_depth + 1));
    FUZZ_CHECK(fr_remove_tree(out) == 0);
    return 0;
}
