/* Opening an FMU: a .fmu zip is extracted into a private temporary folder (removed by
 * fr_unpack_close), an already unpacked folder is used in place. The extractor treats the
 * zip as hostile: no entry may leave the folder, no links or special files, and sizes are
 * bounded while inflating, never taken from the headers on trust. */
#ifndef FR_ARCHIVE_H
#define FR_ARCHIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "fr_error.h"

typedef struct fr_zip_limits {
    uint64_t max_entry_bytes;  /* inflated size of one entry */
    uint64_t max_total_bytes;  /* inflated size of all entries together */
    unsigned long max_entries; /* number of entries (files and folders) */
    double max_ratio;          /* inflated / compressed bytes of one entry ... */
    uint64_t ratio_min_bytes;  /* ... checked once the entry has inflated this much */
    unsigned max_name_length;  /* bytes of an entry name */
    unsigned max_depth;        /* path components of an entry name */
} fr_zip_limits;

/* The defaults: 512 MiB per entry, 2 GiB total, 10000 entries, ratio 200 beyond 4 MiB. */
fr_zip_limits fr_zip_default_limits(void);

/* Extracts zip_path into dest_dir (an existing, empty folder). On error the folder may hold
 * a partial extraction; the caller removes it. */
int fr_zip_extract(const char *zip_path, const char *dest_dir, const fr_zip_limits *limits,
                   fr_error *err);

/* An FMU on disk: root is an absolute, canonical folder path. */
typedef struct fr_unpacked {
    char *root;
    bool is_temporary; /* root was created by fr_unpack and is removed by fr_unpack_close */
} fr_unpacked;

/* Opens path: a folder is used in place; anything else is extracted as a zip into a fresh
 * private temporary folder ($TMPDIR or /tmp; %TEMP% on Windows). limits NULL means the
 * defaults. */
int fr_unpack(const char *path, const fr_zip_limits *limits, fr_unpacked *out, fr_error *err);

/* Removes the temporary folder (if any) and frees root. Safe on a zeroed struct. */
void fr_unpack_close(fr_unpacked *u);

/* Removes a folder tree without following links. Returns 0 on success. */
int fr_remove_tree(const char *path);

#endif
