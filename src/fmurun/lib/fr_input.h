/* Scripted inputs from a CSV file: the header names the variables (first column is time,
 * any name), one row per time point, times non-decreasing. Following the FMI cross-check
 * rules, continuous Real inputs are interpolated linearly between rows and held before
 * the first and after the last; discrete, Integer, Boolean and String inputs hold the
 * value of the last row at or before t. Two rows at the same time mark an event: the
 * later row applies from that time on. A header "NAME [UNIT]" gives the column in UNIT
 * (the variable's unit or one of its display units). */
#ifndef FR_INPUT_H
#define FR_INPUT_H

#include <stdbool.h>

#include "fr_error.h"
#include "fr_instance.h"
#include "fr_md.h"
#include "fr_values.h"

typedef struct fr_input fr_input;

/* Reads and checks the file; every column must be an input (or a tunable parameter) of md. */
fr_input *fr_input_load(const char *path, const fr_model_description *md, fr_error *err);

void fr_input_free(fr_input *in);

size_t fr_input_columns(const fr_input *in);
size_t fr_input_rows(const fr_input *in);
const fr_variable *fr_input_variable(const fr_input *in, size_t col);
/* True for a column that is interpolated (a continuous Real input). */
bool fr_input_interpolated(const fr_input *in, size_t col);

/* The value of a column at time t (the right limit at an event). For an interpolated
 * column *slope (if not NULL) is the slope of the segment that starts at t, else 0. */
void fr_input_value(const fr_input *in, size_t col, double t, fr_value *out, double *slope);

/* The first time after `after` where an input jumps (two rows at one time, or a held
 * column changing its value); false if there is none. A Model Exchange host enters event
 * mode there. */
bool fr_input_next_event(const fr_input *in, double after, double *te);

/* Sets every column's value at t in the FMU (one fmi2Set call per type); with
 * derivatives, also the first derivative of the interpolated columns
 * (fmi2SetRealInputDerivatives, for FMUs with canInterpolateInputs). */
fmi2Status fr_input_apply(fr_input *in, fr_instance *inst, double t, bool derivatives);

#endif
