/* A run's CSV (fmurun --output or fmurun --system --output) as columns of doubles, with
 * lookup by variable name that accepts the single-FMU names ("psi") and the system names
 * ("vehicle.psi"; "autopilot.NAME" also answers to "ap_NAME"). */
#ifndef MF_CSV_H
#define MF_CSV_H

#include <stddef.h>

#define MF_MAX_COLS 256
#define MF_MAX_NAME 96

typedef struct {
    int ncols;
    char names[MF_MAX_COLS][MF_MAX_NAME];
    size_t nrows;
    double *data;   /* row-major, nrows x ncols */
} mf_csv;

/* Reads path (header of names, numeric rows); 0, or -1 with a message on stderr. */
int mf_csv_read(const char *path, mf_csv *c);
/* Frees the data; safe on a zeroed struct. */
void mf_csv_free(mf_csv *c);
/* Column of name: exact, else "vehicle." name, else for "ap_X" the column "autopilot.X";
 * -1 if absent. */
int mf_csv_col(const mf_csv *c, const char *name);
/* Value at row i of column j. */
double mf_csv_at(const mf_csv *c, size_t i, int j);
/* Copies column j into a new array (caller frees); NULL on allocation failure. */
double *mf_csv_column(const mf_csv *c, int j);
/* Column by name into a new array; NULL (with a message naming the column) if absent. */
double *mf_csv_need(const mf_csv *c, const char *name);

#endif
