/* Running a system of FMUs (an SSP SystemStructure.ssd, or an .ssp holding it and the
 * FMUs) with a fixed-step master: one fr_model and fr_instance per component, every
 * connection's value moved at each communication point t_k = start + k*step, and one CSV
 * with time and every connected signal ("component.connector").
 *
 * Jacobi: every component's inputs at t_k come from the outputs at t_k, then all step.
 * Gauss-Seidel: components step one after another in connection order (sources before the
 * components they feed; a loop is entered at the component listed first in the .ssd), and
 * an input whose source has already stepped gets the source's output at t_{k+1}.
 *
 * The row at t_k holds, per component, the inputs it was given for the step that starts
 * at t_k and its outputs read after setting them (so a direct feedthrough shows). */
#ifndef FR_SYSTEM_H
#define FR_SYSTEM_H

#include "fr_run.h"

typedef enum { FR_MASTER_JACOBI, FR_MASTER_GAUSS_SEIDEL } fr_master;

typedef struct fr_system_options {
    /* start/stop/step/tolerance override the .ssd's DefaultExperiment and OSP step;
     * sets are "COMPONENT.VARIABLE=VALUE" (over the .ssd's parameter bindings);
     * output_vars is a list of COMPONENT.VARIABLE (default: every connected connector);
     * log_fmi_calls, fmu_logging, limits, log, interrupted as for one FMU.
     * input_path and instance_name must be NULL (FR_EXIT_USAGE otherwise). */
    fr_run_options run;
    fr_master master;
} fr_system_options;

/* Defaults: fr_run_defaults() and Jacobi. */
fr_system_options fr_system_defaults(void);

/* Parses "jacobi" or "gauss-seidel" (also "gs"); -1 if neither. */
int fr_master_parse(const char *s, fr_master *out);

const char *fr_master_name(fr_master m);

/* Opens path (.ssp, .ssd or an unpacked .ssp folder), runs the system, closes it.
 * Returns an FR_EXIT_* code; err says why if not OK. res->end_time is the last time all
 * components reached together, res->steps_done the number of completed master steps. */
int fr_system_run_path(const char *path, const fr_system_options *opt, fr_run_result *res, fr_error *err);

#endif
