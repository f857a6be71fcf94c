/* A parameter table for a sweep: a CSV whose header names variables of the model (a
 * column "NAME [UNIT]" gives its values in UNIT, the variable's unit or one of its display
 * units) and whose every further row is one run. Cells are checked against the model when
 * the table is read, so a bad table is refused before anything runs. Each row becomes a
 * list of "NAME=VALUE" assignments in the --set syntax: cells as written, or for a column
 * with a unit the value converted to the variable's unit and printed with %.17g (which
 * reads back as the same double, so a row equals the --set of the same values). */
#ifndef FR_TABLE_H
#define FR_TABLE_H

#include <stddef.h>

#include "fr_error.h"
#include "fr_md.h"

typedef struct fr_table {
    size_t n_cols, n_rows;
    const fr_variable **vars; /* the variable of each column */
    char **cells;             /* n_rows * n_cols "NAME=VALUE" strings, row by row */
    size_t *line;             /* the file line of each row (for messages) */
} fr_table;

/* Reads and checks path against md; t is zeroed first and empty again on error. A blank
 * line is skipped; a UTF-8 byte order mark before the header is ignored. Refused: no
 * header or no row, an unknown, unsettable or repeated column, a unit on a variable
 * without one, a row with the wrong number of cells, a cell its variable does not accept
 * (a Real must be finite). */
int fr_table_load(const char *path, const fr_model_description *md, fr_table *t, fr_error *err);

/* The n_cols assignments of row r (0-based). */
const char *const *fr_table_row(const fr_table *t, size_t r);

/* Frees everything; safe on a zeroed table. */
void fr_table_free(fr_table *t);

#endif
