/* Result CSV: a header "time,<names...>" and one row per communication point, Reals at
 * full precision (%.17g, so a row reads back bit-exactly), Integers as integers,
 * Booleans as 1/0, Strings quoted when needed. Rows are flushed as written, so a run
 * that stops early leaves every row it computed. */
#ifndef FR_OUTPUT_H
#define FR_OUTPUT_H

#include "fr_error.h"
#include "fr_instance.h"
#include "fr_md.h"

typedef struct fr_output fr_output;

/* path NULL or "-" writes to stdout. vars is a comma-separated list of variable names,
 * or NULL for every variable with causality output (in modelDescription order). */
fr_output *fr_output_open(const char *path, const fr_model_description *md, const char *vars, fr_error *err);

/* Reads the variables from the FMU (one fmi2Get call per type) and writes the row for t.
 * Returns the worst fmi2 status, or fmi2Error (with err set) on a write error. */
fmi2Status fr_output_write(fr_output *out, fr_instance *inst, double t, fr_error *err);

/* Number of rows written so far. */
unsigned long fr_output_rows(const fr_output *out);

/* Flushes and closes; returns -1 (err set) if the data did not reach the file. */
int fr_output_close(fr_output *out, fr_error *err);

#endif
