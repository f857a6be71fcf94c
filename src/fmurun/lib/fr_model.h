/* One FMU opened from disk: its folder (a private extraction of a .fmu, or the folder
 * given), its checked modelDescription and its loaded binary. A single run uses one; a
 * master algorithm for a system of FMUs opens one per component. */
#ifndef FR_MODEL_H
#define FR_MODEL_H

#include "fr_archive.h"
#include "fr_error.h"
#include "fr_loader.h"
#include "fr_md.h"

typedef struct fr_model {
    fr_unpacked dir;
    fr_model_description md;
    fr_fmu fmu;
} fr_model;

/* Opens a .fmu or an unpacked FMU folder; limits NULL means fr_zip_default_limits().
 * m is zeroed first; on error nothing is left to close. */
int fr_model_open(fr_model *m, const char *path, const fr_zip_limits *limits, fr_error *err);

/* Unloads the binary, frees the description and removes a temporary folder. Free every
 * instance of the model first. Safe on a zeroed struct. */
void fr_model_close(fr_model *m);

#endif
