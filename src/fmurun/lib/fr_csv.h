/* A minimal RFC 4180 CSV line splitter shared by the input reader: comma separated,
 * fields optionally in double quotes with "" for a quote, CR LF or LF line ends. */
#ifndef FR_CSV_H
#define FR_CSV_H

#include <stddef.h>
#include <stdio.h>

typedef struct fr_csv_row {
    char **fields; /* point into the line buffer, which is modified in place */
    size_t n;
    size_t cap;
} fr_csv_row;

/* Splits one line (without its line end) in place. Returns 0, or -1 on an unterminated
 * quote or out of memory. */
int fr_csv_split(char *line, fr_csv_row *row);

void fr_csv_row_free(fr_csv_row *row);

/* Writes s to a CSV field, quoting it if it holds a comma, quote, line end or blank edge. */
void fr_csv_write_field(FILE *f, const char *s);

/* The same field into out (room for 2 * strlen(s) + 2 bytes), without a NUL; its length. */
size_t fr_csv_format_field(char *out, const char *s);

#endif
