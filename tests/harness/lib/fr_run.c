/* The single-FMU run loop (see fr_run.h). */
#include "fr_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fr_input.h"
#include "fr_instance.h"
#include "fr_output.h"
#include "fr_values.h"

fr_run_options fr_run_defaults(void)
{
    fr_run_options o;
    memset(&o, 0, sizeof o);
    return o;
}

int fr_time_grid(double start, double stop, double step, bool variable_step_ok, unsigned long long *n, fr_error *err)
{
    if (!isfinite(start) || !isfinite(stop)) {
        fr_error_set(err, "start and stop time must be finite");
        return -1;
    }
    if (!(step > 0.0) || !isfinite(step)) {
        fr_error_set(err, "the communication step must be > 0 (got %.17g)", step);
        return -1;
    }
    if (stop < start) {
        fr_error_set(err, "the stop time %.17g is before the start time %.17g", stop, start);
        return -1;
    }
    double r = (stop - start) / step;
    if (r > 1e12) {
        fr_error_set(err, "%.3g communication steps are too many", r);
        return -1;
    }
    double nr = nearbyint(r);
    if (stop == start) {
        *n = 0;
    } else if (nr >= 1.0 && fabs(r - nr) <= 1e-9 * nr) {
        *n = (unsigned long long)nr; /* a whole number of steps up to rounding: the last point is stop */
    } else {
        if (!variable_step_ok) {
            fr_error_set(err,
                         "stop - start = %.17g is not a whole number of steps of %.17g, and the FMU cannot handle "
                         "variable communication step sizes (canHandleVariableCommunicationStepSize is false)",
                         stop - start, step);
            return -1;
        }
        *n = (unsigned long long)floor(r) + 1; /* the last step is shorter and ends at stop */
    }
    return 0;
}

double fr_time_at(double start, double stop, double step, unsigned long long n, unsigned long long k)
{
    return k >= n ? stop : start + (double)k * step;
}

typedef struct assignment {
    const fr_variable *var;
    fr_value value;
} assignment;

static int apply_sets(fr_instance *inst, const assignment *a, size_t n, bool inputs, fr_error *err)
{
    for (size_t i = 0; i < n; i++) {
        if ((a[i].var->causality == FR_CAUS_INPUT) != inputs) continue;
        fmi2Status s = fr_value_set(inst, a[i].var, &a[i].value);
        if (s > fmi2Warning) {
            fr_error_set(err, "setting '%s' (--set) failed: fmi2Set%s returned %s", a[i].var->name,
                         fr_type_name(fr_base_type(a[i].var->type)), fr_status_name(s));
            return -1;
        }
    }
    return 0;
}

int fr_run_resolve_times(const fr_model_description *md, const fr_run_options *opt, fr_run_times *t, fr_error *err)
{
    const fr_default_experiment *de = &md->experiment;
    double start = opt->has_start ? opt->start : de->has_start ? de->start : 0.0;
    double stop = opt->has_stop ? opt->stop : de->has_stop && de->stop >= start ? de->stop : start + 1.0;
    double step = opt->has_step ? opt->step : de->has_step ? de->step : stop > start ? (stop - start) / 500.0 : 1.0;
    bool tol_defined = opt->has_tolerance || de->has_tolerance;
    double tol = opt->has_tolerance ? opt->tolerance : de->has_tolerance ? de->tolerance : 0.0;
    if (tol_defined && !(tol > 0.0 && isfinite(tol))) {
        fr_error_set(err, "the tolerance must be > 0 (got %.17g)", tol);
        return -1;
    }
    unsigned long long n_steps;
    if (fr_time_grid(start, stop, step, md->cs.can_handle_variable_step, &n_steps, err) != 0) return -1;
    t->start = start;
    t->stop = stop;
    t->step = step;
    t->tolerance_defined = tol_defined;
    t->tolerance = tol;
    t->n_steps = n_steps;
    return 0;
}

int fr_run_model(fr_model *m, const fr_run_options *opt, fr_run_result *res, fr_error *err)
{
    const fr_model_description *md = &m->md;
    FILE *log = opt->log ? opt->log : stderr;
    fr_run_result local;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);

    fr_run_times times;
    if (fr_run_resolve_times(md, opt, &times, err) != 0) return FR_EXIT_USAGE;
    const double start = times.start, stop = times.stop, step = times.step, tol = times.tolerance;
    const bool tol_defined = times.tolerance_defined;
    const unsigned long long n_steps = times.n_steps;
    res->start = start;
    res->stop = stop;
    res->step = step;
    res->end_time = start;

    int code = FR_EXIT_USAGE;
    assignment *sets = calloc(opt->n_sets ? opt->n_sets : 1, sizeof *sets);
    fr_input *input = NULL;
    fr_output *out = NULL;
    fr_instance *inst = NULL;
    bool stepping = false; /* in step mode and no call returned Error: fmi2Terminate is legal */
    if (!sets) {
        fr_error_set(err, "out of memory");
        return FR_EXIT_SIM_FAILED;
    }
    for (size_t i = 0; i < opt->n_sets; i++) {
        char *name;
        const char *text;
        if (fr_split_assignment(opt->sets[i], &name, &text) != 0) {
            fr_error_set(err, "--set '%s': expected NAME=VALUE", opt->sets[i]);
            goto done;
        }
        const fr_variable *v = fr_md_find(md, name);
        if (!v) {
            fr_error_set(err, "--set: the model has no variable '%s'", name);
            free(name);
            goto done;
        }
        free(name);
        if (fr_value_settable(v, err) != 0 || fr_value_parse(v, text, &sets[i].value, err) != 0) {
            fr_error_prefix(err, "--set %s: ", opt->sets[i]);
            goto done;
        }
        for (size_t k = 0; k < i; k++)
            if (sets[k].var == v) {
                fr_error_set(err, "--set: '%s' is set twice", v->name);
                goto done;
            }
        sets[i].var = v;
    }
    if (opt->input_path) {
        input = fr_input_load(opt->input_path, md, err);
        if (!input) {
            code = FR_EXIT_LOAD_FAILED;
            goto done;
        }
        for (size_t c = 0; c < fr_input_columns(input); c++)
            for (size_t i = 0; i < opt->n_sets; i++)
                if (sets[i].var == fr_input_variable(input, c)) {
                    fr_error_set(err, "'%s' is given both by --set and by the input file", sets[i].var->name);
                    goto done;
                }
    }
    out = fr_output_open(opt->output_path, md, opt->output_vars, err);
    if (!out) {
        code = opt->output_vars && strstr(err->msg, "--output-vars") ? FR_EXIT_USAGE : FR_EXIT_LOAD_FAILED;
        goto done;
    }

    code = FR_EXIT_SIM_FAILED;
    fr_instance_options io = {opt->instance_name, false, opt->fmu_logging, opt->log_fmi_calls, log};
    inst = fr_instance_new(&m->fmu, md, &io, err);
    if (!inst) goto done;
    if (apply_sets(inst, sets, opt->n_sets, false, err) != 0) goto done;
    fmi2Status s = fr_setup_experiment(inst, tol_defined, tol, start, fmi2True, stop);
    if (s > fmi2Warning) {
        fr_error_set(err, "fmi2SetupExperiment returned %s", fr_status_name(s));
        goto done;
    }
    s = fr_enter_initialization_mode(inst);
    if (s > fmi2Warning) {
        fr_error_set(err, "fmi2EnterInitializationMode returned %s", fr_status_name(s));
        goto done;
    }
    if (apply_sets(inst, sets, opt->n_sets, true, err) != 0) goto done;
    if (input && (s = fr_input_apply(input, inst, start, false)) > fmi2Warning) {
        fr_error_set(err, "setting the inputs at t=%.17g in initialization mode returned %s", start, fr_status_name(s));
        goto done;
    }
    s = fr_exit_initialization_mode(inst);
    if (s > fmi2Warning) {
        fr_error_set(err, "fmi2ExitInitializationMode returned %s", fr_status_name(s));
        goto done;
    }
    stepping = true;
    bool derivatives = false;
    for (size_t c = 0; input && c < fr_input_columns(input); c++)
        derivatives = derivatives || fr_input_interpolated(input, c);
    derivatives = derivatives && md->cs.can_interpolate_inputs;

    for (unsigned long long k = 0;; k++) {
        double t = fr_time_at(start, stop, step, n_steps, k);
        if (input && (k > 0 || derivatives) && (s = fr_input_apply(input, inst, t, derivatives)) > fmi2Warning) {
            fr_error_set(err, "setting the inputs at t=%.17g returned %s", t, fr_status_name(s));
            stepping = s == fmi2Discard;
            goto done;
        }
        if ((s = fr_output_write(out, inst, t, err)) > fmi2Warning) {
            stepping = s == fmi2Discard;
            goto done;
        }
        res->rows = fr_output_rows(out);
        if (k == n_steps) break;
        if (opt->interrupted && *opt->interrupted) {
            fr_error_set(err, "interrupted by a signal at t=%.17g", t);
            goto done; /* still in step mode: terminate cleanly, keep the rows */
        }
        double h = fr_time_at(start, stop, step, n_steps, k + 1) - t;
        s = fr_do_step(inst, t, h, fmi2True);
        if (s <= fmi2Warning) {
            res->steps_done++;
            res->end_time = t + h;
            continue;
        }
        if (s == fmi2Discard) {
            fmi2Real last = t;
            fmi2Boolean terminated = fmi2False;
            bool have_last = fr_get_real_status(inst, fmi2LastSuccessfulTime, &last) <= fmi2Warning;
            if (fr_get_boolean_status(inst, fmi2Terminated, &terminated) > fmi2Warning) terminated = fmi2False;
            char extra[160] = "";
            if (have_last && last > t && last <= t + h) {
                fr_error last_err;
                if (fr_output_write(out, inst, last, &last_err) <= fmi2Warning) {
                    res->rows = fr_output_rows(out);
                    snprintf(extra, sizeof extra, "; the output ends with a row at that time");
                } else {
                    snprintf(extra, sizeof extra, "; no output row at that time (%.100s)", last_err.msg);
                }
            }
            if (have_last) res->end_time = last;
            if (have_last)
                fr_error_set(err, "fmi2DoStep from t=%.17g to t=%.17g returned fmi2Discard%s; last successful time %.17g%s",
                             t, t + h, terminated ? " (the FMU asks to terminate)" : "", last, extra);
            else
                fr_error_set(err, "fmi2DoStep from t=%.17g to t=%.17g returned fmi2Discard%s; fmi2GetRealStatus("
                             "fmi2LastSuccessfulTime) failed", t, t + h, terminated ? " (the FMU asks to terminate)" : "");
            goto done; /* Terminate is allowed after a discarded step */
        }
        fr_error_set(err, "fmi2DoStep from t=%.17g to t=%.17g returned %s%s", t, t + h, fr_status_name(s),
                     s == fmi2Pending ? " (asynchronous steps are not supported)" : "");
        stepping = false; /* after Error/Fatal/Pending only fmi2FreeInstance is legal */
        goto done;
    }
    code = FR_EXIT_OK;
done:
    if (inst && stepping && !fr_instance_fatal(inst)) {
        s = fr_terminate(inst);
        if (s > fmi2Warning && code == FR_EXIT_OK) {
            fr_error_set(err, "fmi2Terminate returned %s", fr_status_name(s));
            code = FR_EXIT_SIM_FAILED;
        }
    }
    fr_instance_free(inst);
    if (out) {
        fr_error close_err;
        if (fr_output_close(out, &close_err) != 0 && code == FR_EXIT_OK) {
            *err = close_err;
            code = FR_EXIT_SIM_FAILED;
        }
    }
    fr_input_free(input);
    free(sets);
    return code;
}

int fr_run_path(const char *path, const fr_run_options *opt, fr_run_result *res, fr_error *err)
{
    fr_model m;
    if (res) memset(res, 0, sizeof *res);
    if (fr_model_open(&m, path, opt->limits, err) != 0) return FR_EXIT_LOAD_FAILED;
    int code = fr_run_model(&m, opt, res, err);
    fr_model_close(&m);
    return code;
}
