/* The single-FMU run loop (see fr_run.h). */
#include "fr_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fr_input.h"
#include "fr_instance.h"
#include "fr_output.h"
#include "fr_values.h"

/* The FMU's own names of a call and a status, for messages. */
#define FN(inst, fn) fr_instance_fn_name(inst, fn)
#define ST(inst, s) fr_instance_status_name(inst, s)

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
            fr_error_set(err, "setting '%s' (--set) failed: %s returned %s", a[i].var->name,
                         FN(inst, fr_value_set_fn(a[i].var->type)), ST(inst, s));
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
    /* a Model Exchange host chooses its own steps: a shorter last step is always fine */
    if (fr_time_grid(start, stop, step, md->cs.can_handle_variable_step || opt->model_exchange, &n_steps, err) != 0)
        return -1;
    t->start = start;
    t->stop = stop;
    t->step = step;
    t->tolerance_defined = tol_defined;
    t->tolerance = tol;
    t->n_steps = n_steps;
    return 0;
}

/* ---- Model Exchange ---- */

/* fmi2NewDiscreteStates until the FMU needs no more; *changed accumulates
 * valuesOfContinuousStatesChanged. */
static int event_iteration(fr_instance *inst, fmi2EventInfo *info, bool *changed, fr_error *err)
{
    for (int k = 0; k < 1000; k++) {
        memset(info, 0, sizeof *info);
        fmi2Status s = fr_new_discrete_states(inst, info);
        if (s > fmi2Warning) {
            fr_error_set(err, "%s returned %s", FN(inst, FR_FN_NEW_DISCRETE_STATES), ST(inst, s));
            return -1;
        }
        *changed = *changed || info->valuesOfContinuousStatesChanged;
        if (!info->newDiscreteStatesNeeded || info->terminateSimulation) return 0;
    }
    fr_error_set(err, "%s still needs new discrete states after 1000 iterations", FN(inst, FR_FN_NEW_DISCRETE_STATES));
    return -1;
}

typedef struct me_ctx {
    fr_instance *inst;
    fr_input *input;
    size_t n;
    double *x, *k[4], *y;
    fr_error *err;
} me_ctx;

/* Derivatives at (t, y); the inputs at t_in (the left limit at a step's end). */
static int me_rhs(me_ctx *c, double t, double t_in, const double *y, double *dy)
{
    fmi2Status s = fr_set_time(c->inst, t);
    if (s <= fmi2Warning && c->input) s = fr_input_apply(c->input, c->inst, t_in, false);
    if (s <= fmi2Warning && c->n) s = fr_set_continuous_states(c->inst, y, c->n);
    if (s <= fmi2Warning && c->n) s = fr_get_derivatives(c->inst, dy, c->n);
    if (s > fmi2Warning) {
        fr_error_set(c->err, "evaluating the derivatives at t=%.17g failed (%s)", t, ST(c->inst, s));
        return -1;
    }
    return 0;
}

/* One explicit step from t to t1 of c->x; at an input jump at t1 (jump) the last stage
 * sees the inputs' left limit (fr_input treats times within 1e-12 relative as equal). */
static int me_step(me_ctx *c, double t, double t1, bool euler, bool jump)
{
    const double h = t1 - t, t1_in = jump ? fmax(t, t1 - 4e-12 * fmax(1.0, fabs(t1))) : t1;
    const size_t n = c->n;
    double **k = c->k;
    if (me_rhs(c, t, t, c->x, k[0])) return -1;
    if (euler) {
        for (size_t i = 0; i < n; i++) c->x[i] += h * k[0][i];
    } else {
        for (size_t i = 0; i < n; i++) c->y[i] = c->x[i] + 0.5 * h * k[0][i];
        if (me_rhs(c, t + 0.5 * h, t + 0.5 * h, c->y, k[1])) return -1;
        for (size_t i = 0; i < n; i++) c->y[i] = c->x[i] + 0.5 * h * k[1][i];
        if (me_rhs(c, t + 0.5 * h, t + 0.5 * h, c->y, k[2])) return -1;
        for (size_t i = 0; i < n; i++) c->y[i] = c->x[i] + h * k[2][i];
        if (me_rhs(c, t1, t1_in, c->y, k[3])) return -1;
        for (size_t i = 0; i < n; i++) c->x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
    fmi2Status s = fr_set_time(c->inst, t1);
    if (s <= fmi2Warning && c->input) s = fr_input_apply(c->input, c->inst, t1_in, false);
    if (s <= fmi2Warning && n) s = fr_set_continuous_states(c->inst, c->x, n);
    if (s > fmi2Warning) {
        fr_error_set(c->err, "setting the state at t=%.17g failed (%s)", t1, ST(c->inst, s));
        return -1;
    }
    return 0;
}

/* Event mode at t: the inputs' right limit, the event iteration, back to continuous time.
 * Returns 1 if the FMU asks to terminate, -1 on failure. */
static int me_event(me_ctx *c, double t, fmi2EventInfo *info, bool first)
{
    fmi2Status s = first ? fmi2OK : fr_enter_event_mode(c->inst);
    if (s <= fmi2Warning && c->input && !first) s = fr_input_apply(c->input, c->inst, t, false);
    if (s > fmi2Warning) {
        fr_error_set(c->err, "entering event mode at t=%.17g failed (%s)", t, ST(c->inst, s));
        return -1;
    }
    bool changed = false;
    if (event_iteration(c->inst, info, &changed, c->err)) return -1;
    if (info->terminateSimulation) return 1;
    s = fr_enter_continuous_time_mode(c->inst);
    if (s <= fmi2Warning && (changed || first) && c->n) s = fr_get_continuous_states(c->inst, c->x, c->n);
    if (s > fmi2Warning) {
        fr_error_set(c->err, "leaving event mode at t=%.17g failed (%s)", t, ST(c->inst, s));
        return -1;
    }
    return 0;
}

static int me_loop(fr_instance *inst, const fr_model_description *md, const fr_run_options *opt, fr_input *input,
                   fr_output *out, const fr_run_times *tm, fr_run_result *res, fr_error *err, bool *stepping)
{
    const size_t n = md->n_states, nz = md->n_event_indicators;
    double *mem = calloc(6 * n + 2 * nz + 1, sizeof *mem);
    if (!mem) {
        fr_error_set(err, "out of memory");
        return FR_EXIT_SIM_FAILED;
    }
    me_ctx c = {inst, input, n, mem, {mem + n, mem + 2 * n, mem + 3 * n, mem + 4 * n}, mem + 5 * n, err};
    double *z = mem + 6 * n, *z_prev = z + nz;
    int code = FR_EXIT_SIM_FAILED, r;
    fmi2EventInfo info;
    double t = tm->start;
    if ((r = me_event(&c, t, &info, true)) < 0) goto fail;
    if (r == 0 && nz && fr_get_event_indicators(inst, z_prev, nz) > fmi2Warning) {
        fr_error_set(err, "%s failed at t=%.17g", FN(inst, FR_FN_GET_EVENT_INDICATORS), t);
        goto fail;
    }
    for (unsigned long long k = 0;; k++) {
        const double tk = fr_time_at(tm->start, tm->stop, tm->step, tm->n_steps, k);
        while (r == 0 && t < tk) {
            double t1 = tk, te;
            const bool time_event = info.nextEventTimeDefined && info.nextEventTime > t && info.nextEventTime <= t1;
            if (time_event) t1 = info.nextEventTime;
            const bool input_event = input && fr_input_next_event(input, t, &te) && te <= t1;
            if (input_event) t1 = te;
            if (me_step(&c, t, t1, opt->euler, input_event && t1 == te)) goto fail;
            t = t1;
            res->steps_done++;
            res->end_time = t;
            fmi2Boolean enter = fmi2False, terminate = fmi2False;
            fmi2Status s = fr_completed_integrator_step(inst, fmi2True, &enter, &terminate);
            if (s > fmi2Warning) {
                fr_error_set(err, "%s at t=%.17g returned %s", FN(inst, FR_FN_COMPLETED_INTEGRATOR_STEP), t, ST(inst, s));
                goto fail;
            }
            if (terminate) {
                r = 1;
                break;
            }
            bool state_event = false;
            if (nz) {
                if (fr_get_event_indicators(inst, z, nz) > fmi2Warning) {
                    fr_error_set(err, "%s failed at t=%.17g", FN(inst, FR_FN_GET_EVENT_INDICATORS), t);
                    goto fail;
                }
                for (size_t i = 0; i < nz; i++)
                    state_event = state_event || (z_prev[i] > 0.0) != (z[i] > 0.0);
                memcpy(z_prev, z, nz * sizeof *z);
            }
            if (enter || state_event || (time_event && t == info.nextEventTime) || (input_event && t == te)) {
                if ((r = me_event(&c, t, &info, false)) < 0) goto fail;
                if (r == 0 && nz && fr_get_event_indicators(inst, z_prev, nz) > fmi2Warning) {
                    fr_error_set(err, "%s failed at t=%.17g", FN(inst, FR_FN_GET_EVENT_INDICATORS), t);
                    goto fail;
                }
            }
        }
        if (fr_output_write(out, inst, t, err) > fmi2Warning) goto fail;
        res->rows = fr_output_rows(out);
        if (r == 1) {
            fr_error_set(err, "the FMU asked to terminate the simulation at t=%.17g", t);
            goto fail;
        }
        if (k == tm->n_steps) break;
        if (opt->interrupted && *opt->interrupted) {
            fr_error_set(err, "interrupted by a signal at t=%.17g", t);
            goto fail;
        }
    }
    code = FR_EXIT_OK;
fail:
    /* fmi2Terminate is legal after a completed run or the FMU's own request; after a failed
       call only fmi2FreeInstance is */
    *stepping = (code == FR_EXIT_OK || r == 1) && !fr_instance_fatal(inst);
    free(mem);
    return code;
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
    if (!opt->model_exchange && !md->cs.present) {
        fr_error_set(err, "the FMU has no <CoSimulation> interface (it is Model Exchange only: run it with --me)");
        code = FR_EXIT_USAGE;
        goto done;
    }
    if (opt->model_exchange && (!md->me.present || strcmp(md->me.model_identifier, md->model_identifier) != 0)) {
        fr_error_set(err, md->me.present ? "the Model Exchange interface has its own modelIdentifier \"%s\" (a second "
                                           "binary), which fmurun does not load"
                                         : "the FMU has no Model Exchange interface (no <ModelExchange>)%s",
                     md->me.present ? md->me.model_identifier : "");
        code = FR_EXIT_USAGE;
        goto done;
    }
    fr_instance_options io = {opt->instance_name, false, opt->fmu_logging, opt->log_fmi_calls, log,
                              opt->model_exchange};
    inst = fr_instance_new(&m->fmu, md, &io, err);
    if (!inst) goto done;
    if (apply_sets(inst, sets, opt->n_sets, false, err) != 0) goto done;
    fmi2Status s = fr_setup_experiment(inst, tol_defined, tol, start, fmi2True, stop);
    if (s > fmi2Warning) {
        fr_error_set(err, "%s returned %s", FN(inst, FR_FN_SETUP_EXPERIMENT), ST(inst, s));
        goto done;
    }
    s = fr_enter_initialization_mode(inst);
    if (s > fmi2Warning) {
        fr_error_set(err, "%s returned %s", FN(inst, FR_FN_ENTER_INITIALIZATION_MODE), ST(inst, s));
        goto done;
    }
    if (apply_sets(inst, sets, opt->n_sets, true, err) != 0) goto done;
    if (input && (s = fr_input_apply(input, inst, start, false)) > fmi2Warning) {
        fr_error_set(err, "setting the inputs at t=%.17g in initialization mode returned %s", start, ST(inst, s));
        goto done;
    }
    s = fr_exit_initialization_mode(inst);
    if (s > fmi2Warning) {
        fr_error_set(err, "%s returned %s", FN(inst, FR_FN_EXIT_INITIALIZATION_MODE), ST(inst, s));
        goto done;
    }
    stepping = true;
    if (opt->model_exchange) {
        code = me_loop(inst, md, opt, input, out, &times, res, err, &stepping);
        goto done;
    }
    bool derivatives = false;
    for (size_t c = 0; input && c < fr_input_columns(input); c++)
        derivatives = derivatives || fr_input_interpolated(input, c);
    derivatives = derivatives && md->cs.can_interpolate_inputs;

    for (unsigned long long k = 0;; k++) {
        double t = fr_time_at(start, stop, step, n_steps, k);
        if (input && (k > 0 || derivatives) && (s = fr_input_apply(input, inst, t, derivatives)) > fmi2Warning) {
            fr_error_set(err, "setting the inputs at t=%.17g returned %s", t, ST(inst, s));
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
                fr_error_set(err, "%s from t=%.17g to t=%.17g returned %s%s; last successful time %.17g%s",
                             FN(inst, FR_FN_DO_STEP), t, t + h, ST(inst, s), terminated ? " (the FMU asks to terminate)" : "", last, extra);
            else
                fr_error_set(err, "%s from t=%.17g to t=%.17g returned %s%s; fmi2GetRealStatus("
                             "fmi2LastSuccessfulTime) failed", FN(inst, FR_FN_DO_STEP), t, t + h, ST(inst, s),
                             terminated ? " (the FMU asks to terminate)" : "");
            goto done; /* Terminate is allowed after a discarded step */
        }
        fr_error_set(err, "%s from t=%.17g to t=%.17g returned %s%s", FN(inst, FR_FN_DO_STEP), t, t + h, ST(inst, s),
                     s == fmi2Pending ? " (asynchronous steps are not supported)" : "");
        stepping = false; /* after Error/Fatal/Pending only fmi2FreeInstance is legal */
        goto done;
    }
    code = FR_EXIT_OK;
done:
    if (inst && stepping && !fr_instance_fatal(inst)) {
        s = fr_terminate(inst);
        if (s > fmi2Warning && code == FR_EXIT_OK) {
            fr_error_set(err, "%s returned %s", FN(inst, FR_FN_TERMINATE), ST(inst, s));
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
