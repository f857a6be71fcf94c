/* The project's one zip writer, on minizip's zip.h: fmuzip packs FMU and SSP folders with
 * it, and the host's tests craft hostile archives (traversal names, links, entries whose
 * header lies about their size) at run time instead of committing large or dangerous
 * files. */
#ifndef FR_ZIPWRITE_H
#define FR_ZIPWRITE_H

#include <stddef.h>
#include <stdint.h>

typedef struct zw zw;

#define ZW_MODE_FILE 0100644u
#define ZW_MODE_DIR 0040755u
#define ZW_MODE_LINK 0120777u

/* Creates (truncates) a zip file; NULL on error. */
zw *zw_open(const char *path);

/* Adds an entry with these bytes, deflated, with Unix mode bits in its external
 * attributes (ZW_MODE_LINK makes a symbolic link whose target is the data). */
int zw_add_bytes(zw *z, const char *name, const void *data, size_t n, unsigned mode);

/* Adds a file from disk under name. */
int zw_add_file(zw *z, const char *name, const char *path);

/* Adds real_size zero bytes, deflated by us, with a header that declares declared_size
 * (the CRC is that of declared_size zeros, so only the size lies when they differ). */
int zw_add_zeros(zw *z, const char *name, uint64_t real_size, uint64_t declared_size);

/* Adds every regular file below dir (sorted, relative names), e.g. an FMU folder. */
int zw_add_tree(zw *z, const char *dir);

/* Writes the central directory and closes; 0 on success. */
int zw_close(zw *z);

#endif
