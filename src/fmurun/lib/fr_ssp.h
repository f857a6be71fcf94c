/* Opening a system: an .ssp archive (a zip holding SystemStructure.ssd and, by
 * convention, the FMUs under resources/), extracted into a private temporary folder with
 * the same hostile-zip rules as an FMU; a bare .ssd file; or an unpacked .ssp folder.
 * Sources inside an .ssp must stay inside it. */
#ifndef FR_SSP_H
#define FR_SSP_H

#include "fr_archive.h"
#include "fr_error.h"
#include "fr_ssd.h"

typedef struct fr_ssp {
    char *tmp_root; /* the extraction folder of an .ssp (removed by fr_ssp_close), or NULL */
    fr_ssd ssd;
} fr_ssp;

/* Opens path (.ssp zip, .ssd file, or a folder with SystemStructure.ssd) and parses the
 * description; limits NULL means the defaults. p is zeroed first; on error nothing is
 * left to close. */
int fr_ssp_open(fr_ssp *p, const char *path, const fr_zip_limits *limits, fr_error *err);

/* Frees the description and removes the temporary folder. Safe on a zeroed struct. */
void fr_ssp_close(fr_ssp *p);

#endif
