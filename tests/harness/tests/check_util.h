/* What the harness.* test programs (tests/harness/tests) share: they run fmurun as a user
 * would and read what it wrote, so they need the same few file and process helpers. The
 * checks are tests/unit's (testcheck.h, without the vehicle model), so that a failed check
 * reads the same in every test of the project: file:line and the failed expression. */
#ifndef CHECK_UTIL_H
#define CHECK_UTIL_H

#include <stddef.h>

#include "testcheck.h"

/* dir/name (malloc'd): every path of a test is built from the folders it was given. */
char *cu_path(const char *dir, const char *name);

/* FMUDIR/<id>.fmu (malloc'd): the test FMUs are packed there under their identifier. */
char *cu_fmu_path(const char *fmudir, const char *id);

/* The whole file as a NUL-terminated string (malloc'd) and, if len, its size; NULL if it
 * cannot be read, so that a missing output stays the calling check's to report. */
char *cu_read_text(const char *path, size_t *len);

/* Writes text to path, or exits 1: a fixture that cannot be written would make every later
 * check meaningless. */
void cu_write_text(const char *path, const char *text);

/* Copies from to to byte for byte; 0 or -1. */
int cu_copy_file(const char *from, const char *to);

/* Entries of dir other than . and .. (-1 if unreadable): fmurun must leave its TMPDIR empty. */
int cu_count_entries(const char *dir);

/* rm -rf that never follows a symbolic link: hostile zips plant links that must not lead
 * the clean-up out of the work folder. */
void cu_rm_tree(const char *path);

/* mkdir -p; 0 if dir is a folder afterwards, else -1 with errno from the last mkdir. */
int cu_make_dirs(const char *dir);

/* cu_rm_tree then cu_make_dirs: each case starts from an empty work folder, whatever an
 * earlier run of it left there. */
int cu_fresh_dir(const char *dir);

/* What one fmurun run left: exit status (-1 if it died from a signal), stdout, stderr. */
typedef struct cu_result {
    int code;
    char *out;
    char *err;
} cu_result;

/* Frees the captured output of r. */
void cu_free_result(cu_result *r);

/* How to run fmurun. */
typedef struct cu_fmurun {
    const char *fmurun;  /* the binary */
    const char *work;    /* tmp/ (the child's TMPDIR), stdout.txt and stderr.txt go here */
    const char *path_env; /* if not NULL, the child's PATH */
    int sigint_after_ms; /* > 0: SIGINT to fmurun after that long */
} cu_fmurun;

/* Runs fmurun with args (NULL-terminated, without argv[0]) by fork/exec as a user would,
 * under $HARNESS_WRAPPER (e.g. valgrind) when set and no SIGINT is asked for (the signal must
 * reach fmurun, not the wrapper). Echoes the command and stderr for the ctest log, and
 * checks that the private TMPDIR is empty afterwards (fmurun unpacks FMUs there). */
cu_result cu_run(const cu_fmurun *how, const char *const *args);

/* Checks that a refused run exited with code and named the problem (what) on stderr,
 * then frees r. */
void cu_expect_fail(cu_result r, int code, const char *what);

/* One named case of a check program (its ctest case is harness.<...>.<name>). */
typedef struct cu_case {
    const char *name;
    void (*fn)(void);
} cu_case;

/* main() of a check program `prog TEST FMURUN FMUDIR WORKDIR`: stores the three paths
 * (read-only afterwards), gives the case an empty WORKDIR, runs the case named TEST and
 * reports. Returns the exit status: 0 passed, 1 a check failed, 2 usage or setup error. */
int cu_main(int argc, char **argv, const char *prog, const cu_case *cases, size_t ncases,
            const char **fmurun, const char **fmudir, const char **work);

#endif
