/* Batch runs of one FMU (fmurun --sweep): one simulation per row of a parameter table
 * (fr_table.h), spread over N worker threads that take rows from a shared queue. The FMU
 * is opened once (one unpacked folder, one dlopen handle) and every row gets its own
 * instance, so a sweep with N > 1 also shows that the FMU's instances are independent
 * and thread-safe. Each row writes DIR/run_<row>.csv (rows numbered from 1, the first
 * line after the header) exactly as a single fmurun run with the same --set values would;
 * at the end DIR/summary.csv holds one line per row: row, status, exit_code, end_time,
 * wall_time_s (left out with no_timing), the final value of every output column, message.
 * A range of rows can be run alone with their numbers in the whole table, so that parts
 * of one table run on different machines give the files of one sweep. */
#ifndef FR_SWEEP_H
#define FR_SWEEP_H

#include <stdbool.h>
#include <stddef.h>

#include "fr_error.h"
#include "fr_model.h"
#include "fr_run.h"

#define FR_SWEEP_MAX_JOBS 64

typedef struct fr_sweep_options {
    /* Shared by every row: times, tolerance, input file, output_vars, logging. sets apply
     * to every row; a table column replaces a --set of the same variable. instance_name
     * (NULL: the modelIdentifier) becomes "<name>#<row>". output_path must be NULL. log
     * (NULL: stderr) receives every run's lines prefixed "[run_<row>] ", whole lines only. */
    fr_run_options run;
    const char *table_path;
    const char *output_dir; /* NULL: "sweep_out"; created if missing */
    unsigned jobs;          /* worker threads, 1..FR_SWEEP_MAX_JOBS (fewer if there are fewer rows) */
    size_t first_row, last_row; /* run rows first..last (1-based, inclusive) only; 0, 0: every row */
    bool no_timing;             /* summary without the wall_time_s column: the same bytes every time */
} fr_sweep_options;

typedef struct fr_sweep_result {
    size_t rows;    /* rows of the table in the range run */
    size_t ok;      /* rows that reached the stop time */
    size_t failed;  /* rows that ran and did not */
    size_t not_run; /* rows left when a signal stopped the sweep */
    unsigned jobs;  /* threads used */
    double wall;    /* seconds for the whole sweep */
} fr_sweep_result;

/* Zeroed options with jobs = 1. */
fr_sweep_options fr_sweep_defaults(void);

/* One worker per online processor, at most FR_SWEEP_MAX_JOBS. */
unsigned fr_sweep_default_jobs(void);

/* Opens path once, sweeps it, closes it. FR_EXIT_OK if every row completed;
 * FR_EXIT_SIM_FAILED if any row failed or did not run (the summary says which);
 * FR_EXIT_USAGE for bad options or a bad table, FR_EXIT_LOAD_FAILED if the FMU, the input
 * file or the output folder is not usable; nothing runs then. err says why. */
int fr_sweep_path(const char *path, const fr_sweep_options *opt, fr_sweep_result *res, fr_error *err);

/* The same on an opened model. */
int fr_sweep_model(fr_model *m, const fr_sweep_options *opt, fr_sweep_result *res, fr_error *err);

#endif
