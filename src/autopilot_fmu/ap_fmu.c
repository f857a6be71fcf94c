/* Autopilot FMU: instance lifecycle and Get/Set by value reference from the variable table
 * (ap_variables.def), as callbacks of the framework (fmi_model.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ap_fmu.h"
#include "fmi_model.h"
#include "port.h"

ap_instance *ap_of(fmi2Component c) { return (ap_instance *)fmic_base_of(c); }

/* Resets every variable to its default (Instantiate and Reset). */
static void reset_values(ap_instance *I)
{
    ap_fmu_data_default(&I->d);
    I->t_start = 0.0;
    I->t = 0.0;
    I->init_dirty = 1;
    I->par_dirty = 0;
}

/* The resources directory from the host's URI, else next to the shared object. A missing
 * directory is not fatal: only a relative waypoint_file needs it. */
static void find_resources(ap_instance *I, const char *uri)
{
    char err[512];
    I->resource_dir[0] = '\0';
    if (uri && uri[0]) {
        if (fmic_uri_to_dir(uri, I->resource_dir, sizeof I->resource_dir, err, sizeof err) == 0)
            return;
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "%s; trying the shared object's directory",
                 err);
    }
    if (fmic_default_resource_dir((const void *)ap_fmu_guid, I->resource_dir,
                                  sizeof I->resource_dir, err, sizeof err) != 0) {
        I->resource_dir[0] = '\0';
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "no resources directory: %s", err);
    }
}

int ap_load_waypoint_file(const ap_instance *I, const char *file, ap_waypoints *w, char *err,
                          size_t errlen)
{
    char path[PATH_MAX + AP_FILE_MAX];
    if (port_path_is_absolute(file)) {
        snprintf(path, sizeof path, "%s", file);
    } else {
        if (!I->resource_dir[0]) {
            snprintf(err, errlen, "waypoint_file \"%s\" is relative but no resources "
                     "directory is known", file);
            return -1;
        }
        snprintf(path, sizeof path, "%s%s", I->resource_dir, file);
    }
    return ap_waypoints_read_csv(path, w, err, errlen);
}

/* The autopilot's part of fmi2Instantiate. */
static int ap_instantiate(fmic_base *b, const char *uri)
{
    ap_instance *I = (ap_instance *)b;
    find_resources(I, uri);
    reset_values(I);
    ap_fmu_describe(I->vars, &I->d);
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "instantiated Autopilot, resources %s",
             I->resource_dir[0] ? I->resource_dir : "(none)");
    return 0;
}

/* Everything the instance holds is inside it. */
static void ap_free_instance(fmic_base *b) { (void)b; }

static void ap_setup_experiment(fmic_base *b, int tolerance_defined, double tolerance,
                                double start, int stop_defined, double stop)
{
    /* a discrete controller has nothing to integrate */
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    ap_instance *I = (ap_instance *)b;
    I->t_start = I->t = start;
}

static void ap_enter_initialization(fmic_base *b) { ((ap_instance *)b)->init_dirty = 1; }

/* The waypoint file, when one is named, replaces wp_* (at exitInitializationMode, and for
 * the initial outputs read before it). 0, or -1 with err. */
static int load_waypoints(ap_instance *I, char *err, size_t errlen)
{
    if (!I->d.waypoint_file[0])
        return 0;
    ap_waypoints w;
    if (ap_load_waypoint_file(I, I->d.waypoint_file, &w, err, errlen) != 0)
        return -1;
    I->d.par.wp = w;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "%d waypoints from %s replace wp_*", w.count,
             I->d.waypoint_file);
    return 0;
}

static int ap_exit_initialization(fmic_base *b, char *err, size_t errlen)
{
    ap_instance *I = (ap_instance *)b;
    if (load_waypoints(I, err, errlen) != 0)
        return -1;
    if (ap_params_check(&I->d.par, err, errlen) != 0)
        return -1;
    ap_reset(&I->d.par, &I->d.st);
    I->t = I->t_start;
    I->init_dirty = 0;
    I->par_dirty = 0;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
             "initialized at t = %g: mode %d, depth %g m, heading %g rad, speed %g m/s, %d waypoints",
             I->t, I->d.par.mode, I->d.par.depth_cmd, I->d.par.heading_cmd, I->d.par.speed_cmd,
             I->d.par.wp.count);
    return 0;
}

static void ap_terminate(fmic_base *b)
{
    ap_instance *I = (ap_instance *)b;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "terminated at t = %g after %lld samples",
             I->t, I->d.st.samples);
}

static int ap_reset_instance(fmic_base *b, char *err, size_t errlen)
{
    (void)err; (void)errlen;
    reset_values((ap_instance *)b);
    return 0;
}

static double ap_time(const fmic_base *b) { return ((const ap_instance *)b)->t; }

/* ---- value access ----------------------------------------------------------------------
 * One Get and one Set for all four types: the table (ap_variables.def) says where each
 * variable lives, so the types differ only in how a value is stored and checked. */

/* Looks a variable up for a Get; in initialization mode the calculated outputs follow the
 * parameters set so far, the waypoint file's included (they depend on no input). */
static const fmic_var *gettable(ap_instance *I, const char *fn, fmic_type t,
                                fmi2ValueReference vr)
{
    const fmic_var *d = ap_fmu_find(I->vars, t, vr);
    if (!d) {
        fmic_unknown_vr(&I->base, fn, vr);
        return NULL;
    }
    if (d->causality == FMIC_OUTPUT && I->base.state == FMIC_INIT_MODE && I->init_dirty) {
        char err[AP_FILE_MAX + 512];
        if (load_waypoints(I, err, sizeof err) != 0) {
            fmic_error(&I->base, "%s: %s", fn, err);
            return NULL;
        }
        ap_reset(&I->d.par, &I->d.st);
        I->init_dirty = 0;
    }
    return d;
}

static fmi2Status ap_get(fmic_base *b, const char *fn, fmic_type t,
                         const fmi2ValueReference vr[], size_t nvr, void *value)
{
    ap_instance *I = (ap_instance *)b;
    for (size_t k = 0; k < nvr; k++) {
        if (!gettable(I, fn, t, vr[k]))
            return fmi2Error;
        switch (t) {
        case FMIC_REAL: ((fmi2Real *)value)[k] = *ap_fmu_real(&I->d, vr[k]); break;
        case FMIC_INTEGER: ((fmi2Integer *)value)[k] = *ap_fmu_int(&I->d, vr[k]); break;
        case FMIC_BOOLEAN:
            ((fmi2Boolean *)value)[k] = *ap_fmu_bool(&I->d, vr[k]) ? fmi2True : fmi2False;
            break;
        case FMIC_STRING: ((fmi2String *)value)[k] = ap_fmu_string(&I->d, vr[k]); break;
        }
    }
    return fmi2OK;
}

/* The value checks of a Set beyond the state machine: Reals must be finite, a waypoint
 * file must fit and be readable (so that a bad file is reported where it is named).
 * 0, or -1 (logged). */
static int check_value(ap_instance *I, const char *fn, const fmic_var *d, const void *value,
                       size_t k)
{
    if (d->type == FMIC_REAL) {
        const double v = ((const fmi2Real *)value)[k];
        if (!isfinite(v)) {
            fmic_error(&I->base, "%s: %s = %g rejected (not finite); nothing was set", fn,
                       d->name, v);
            return -1;
        }
    } else if (d->type == FMIC_STRING) {
        const char *s = ((const fmi2String *)value)[k];
        s = s ? s : "";
        if (strlen(s) >= AP_FILE_MAX) {
            fmic_error(&I->base, "%s: %s is too long (max %d bytes)", fn, d->name,
                       AP_FILE_MAX - 1);
            return -1;
        }
        if (s[0]) {
            ap_waypoints w;
            char err[1024 + AP_FILE_MAX];
            if (ap_load_waypoint_file(I, s, &w, err, sizeof err) != 0) {
                fmic_error(&I->base, "%s: %s: %s", fn, d->name, err);
                return -1;
            }
        }
    }
    return 0;
}

static void store_value(ap_instance *I, fmic_type t, fmi2ValueReference vr, const void *value,
                        size_t k)
{
    switch (t) {
    case FMIC_REAL: *ap_fmu_real(&I->d, vr) = ((const fmi2Real *)value)[k]; break;
    case FMIC_INTEGER: *ap_fmu_int(&I->d, vr) = ((const fmi2Integer *)value)[k]; break;
    case FMIC_BOOLEAN: *ap_fmu_bool(&I->d, vr) = ((const fmi2Boolean *)value)[k] != fmi2False; break;
    case FMIC_STRING: {
        const char *s = ((const fmi2String *)value)[k];
        snprintf(ap_fmu_string(&I->d, vr), AP_FILE_MAX, "%s", s ? s : "");
        break;
    }
    }
}

static fmi2Status ap_set(fmic_base *b, const char *fn, fmic_type t,
                         const fmi2ValueReference vr[], size_t nvr, const void *value)
{
    ap_instance *I = (ap_instance *)b;
    /* validate everything first: a rejected call changes nothing */
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = fmic_settable(&I->base, ap_fmu_find(I->vars, t, vr[k]), fn, vr[k]);
        if (!d || check_value(I, fn, d, value, k) != 0)
            return fmi2Error;
    }
    for (size_t k = 0; k < nvr; k++) {
        store_value(I, t, vr[k], value, k);
        /* a parameter changed between steps is re-checked before the next sample; any
           change in initialization mode recomputes the initial outputs */
        if (I->base.state != FMIC_STEP_COMPLETE)
            I->init_dirty = 1;
        else if (ap_fmu_find(I->vars, t, vr[k])->causality == FMIC_PARAMETER)
            I->par_dirty = 1;
    }
    return fmi2OK;
}

/* The Autopilot FMU's table for the framework (fmi2_functions.c). */
const fmic_model fmic_this_model = {
    .name = "Autopilot",
    .guid = ap_fmu_guid,
    .interfaces = FMIC_IF_COSIM,
    .instance_size = sizeof(ap_instance),
    .instantiate = ap_instantiate,
    .free_instance = ap_free_instance,
    .setup_experiment = ap_setup_experiment,
    .enter_initialization = ap_enter_initialization,
    .exit_initialization = ap_exit_initialization,
    .terminate = ap_terminate,
    .reset = ap_reset_instance,
    .time = ap_time,
    .get = ap_get,
    .set = ap_set,
    .do_step = ap_do_step,
    .last_successful_time = ap_time,
    .codec = &ap_state_codec,
    .set_state = ap_set_state,
};
