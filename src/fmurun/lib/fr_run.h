/* Running one FMU from start to stop: the fmurun command without its command line.
 * Communication points are t_k = start + k*step (k < N) and t_N = stop, each computed
 * from k, never by adding steps up. At every point the inputs are set, the output row is
 * written, then fmi2DoStep advances to the next point.
 *
 * Model Exchange (model_exchange): the same grid is the integration grid of a fixed-step
 * explicit integrator (classical RK4, or Euler) over fmi2GetDerivatives. Continuous inputs
 * are evaluated at every stage time; a step is cut short at a time event
 * (nextEventTime), at an input jump, and a state event (a sign change of an event
 * indicator over a step) is handled at the end of that step (no root finding: the step is
 * the resolution). At every event and when fmi2CompletedIntegratorStep asks for it, the
 * FMU goes through event mode (fmi2NewDiscreteStates until it needs no more) and the host
 * re-reads the states when valuesOfContinuousStatesChanged. */
#ifndef FR_RUN_H
#define FR_RUN_H

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

#include "fr_archive.h"
#include "fr_error.h"
#include "fr_model.h"

/* Exit codes of fmurun, also returned by fr_run_*. */
enum {
    FR_EXIT_OK = 0,          /* the run reached the stop time */
    FR_EXIT_SIM_FAILED = 1,  /* the FMU failed or stopped during the run (Discard, Error, Fatal) */
    FR_EXIT_USAGE = 2,       /* bad options, or a feature not available */
    FR_EXIT_LOAD_FAILED = 3  /* the FMU, its description or an input file was rejected */
};

typedef struct fr_run_options {
    bool has_start, has_stop, has_step, has_tolerance; /* unset: DefaultExperiment, then built-in defaults */
    double start, stop, step, tolerance;
    const char *const *sets; /* "NAME=VALUE" strings */
    size_t n_sets;
    const char *input_path;  /* NULL: no input file */
    const char *output_path; /* NULL or "-": stdout */
    const char *output_vars; /* NULL: all outputs */
    bool log_fmi_calls;
    bool fmu_logging;        /* loggingOn for fmi2Instantiate */
    const char *instance_name;
    const fr_zip_limits *limits; /* NULL: defaults */
    FILE *log;                   /* logger, call log and notes; NULL: stderr */
    volatile sig_atomic_t *interrupted; /* if set and non-zero, stop at the next point (exit 1) */
    bool model_exchange;         /* run the FMU's Model Exchange interface with our integrator */
    bool euler;                  /* Model Exchange: explicit Euler instead of classical RK4 */
} fr_run_options;

typedef struct fr_run_result {
    double start, stop, step;  /* what was used */
    unsigned long steps_done;  /* successful fmi2DoStep calls */
    double end_time;           /* last time the FMU reached */
    unsigned long rows;        /* output rows written */
} fr_run_result;

/* The times and tolerance a run uses: the options, else the DefaultExperiment, else the
 * built-in defaults (start 0, stop start + 1, 500 steps); n_steps as fr_time_grid. */
typedef struct fr_run_times {
    double start, stop, step;
    bool tolerance_defined;
    double tolerance;
    unsigned long long n_steps;
} fr_run_times;

/* Zeroed options (every default). */
fr_run_options fr_run_defaults(void);

/* Opens path, runs it, closes it. Returns an FR_EXIT_* code; err says why if not OK. */
int fr_run_path(const char *path, const fr_run_options *opt, fr_run_result *res, fr_error *err);

/* Runs an already opened model (a new instance, freed at the end). */
int fr_run_model(fr_model *m, const fr_run_options *opt, fr_run_result *res, fr_error *err);

/* Resolves and checks the times of a run of md with opt (a sweep checks them once for
 * all its rows). Returns -1 (err set) on a bad tolerance or time grid. */
int fr_run_resolve_times(const fr_model_description *md, const fr_run_options *opt, fr_run_times *t, fr_error *err);

/* The communication grid for [start, stop] with step: N intervals, t_k as above.
 * Returns -1 (err set) if stop-start is not a whole number of steps and variable steps
 * are not allowed. */
int fr_time_grid(double start, double stop, double step, bool variable_step_ok, unsigned long long *n, fr_error *err);
double fr_time_at(double start, double stop, double step, unsigned long long n, unsigned long long k);

#endif
