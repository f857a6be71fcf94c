/* Autopilot FMU: instance lifecycle, state machine and Get/Set dispatch by value reference
 * from the variable table (ap_variables.def). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ap_fmu.h"

ap_instance *ap_of(fmi2Component c) { return (ap_instance *)fmic_base_of(c); }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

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
    if (file[0] == '/') {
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

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    (void)visible;
    ap_instance *I = fmic_instance_new(sizeof *I, instanceName, "Autopilot", functions, loggingOn);
    if (!I)
        return NULL;
    if (fmuType != fmi2CoSimulation) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR,
                 "fmi2Instantiate: Autopilot supports co-simulation only (fmuType %d)",
                 (int)fmuType);
        fmic_instance_delete(&I->base);
        return NULL;
    }
    if (fmic_check_guid(&I->base, fmuGUID, ap_fmu_guid) != 0) {
        fmic_instance_delete(&I->base);
        return NULL;
    }
    find_resources(I, fmuResourceLocation);
    reset_values(I);
    ap_fmu_describe(I->vars, &I->d);
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "instantiated Autopilot, resources %s",
             I->resource_dir[0] ? I->resource_dir : "(none)");
    return I;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmic_instance_delete(fmic_base_of(c));
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return fmic_set_debug_logging(c, loggingOn, nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    ap_instance *I = (ap_instance *)fmic_enter(c, FMIC_MASK_SetupExperiment, "fmi2SetupExperiment");
    if (!I)
        return fmi2Error;
    (void)toleranceDefined;
    (void)tolerance; /* a discrete controller has nothing to integrate */
    if (fmic_check_experiment(&I->base, startTime, stopTimeDefined, stopTime) != 0)
        return fmi2Error;
    I->t_start = I->t = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    ap_instance *I = (ap_instance *)fmic_enter_initialization_mode(c);
    if (!I)
        return fmi2Error;
    I->init_dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    ap_instance *I = (ap_instance *)fmic_enter(c, FMIC_MASK_ExitInitializationMode,
                                               "fmi2ExitInitializationMode");
    if (!I)
        return fmi2Error;
    char err[1024 + AP_FILE_MAX];
    if (I->d.waypoint_file[0]) {
        ap_waypoints w;
        if (ap_load_waypoint_file(I, I->d.waypoint_file, &w, err, sizeof err) != 0)
            return fmic_error(&I->base, "fmi2ExitInitializationMode: %s", err);
        I->d.par.wp = w;
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "%d waypoints from %s replace wp_*",
                 w.count, I->d.waypoint_file);
    }
    if (ap_params_check(&I->d.par, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2ExitInitializationMode: %s", err);
    ap_reset(&I->d.par, &I->d.st);
    I->t = I->t_start;
    I->init_dirty = 0;
    I->par_dirty = 0;
    I->base.state = FMIC_STEP_COMPLETE;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
             "initialized at t = %g: mode %d, depth %g m, heading %g rad, speed %g m/s, %d waypoints",
             I->t, I->d.par.mode, I->d.par.depth_cmd, I->d.par.heading_cmd, I->d.par.speed_cmd,
             I->d.par.wp.count);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    ap_instance *I = (ap_instance *)fmic_enter(c, FMIC_MASK_Terminate, "fmi2Terminate");
    if (!I)
        return fmi2Error;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "terminated at t = %g after %lld samples",
             I->t, I->d.st.samples);
    I->base.state = FMIC_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    ap_instance *I = (ap_instance *)fmic_enter(c, FMIC_MASK_Reset, "fmi2Reset");
    if (!I)
        return fmi2Error;
    reset_values(I);
    I->base.state = FMIC_INSTANTIATED;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "reset");
    return fmi2OK;
}

/* ---- value access ----------------------------------------------------------------------
 * One Get and one Set for all four types: the table (ap_variables.def) says where each
 * variable lives, so the types differ only in how a value is stored and checked. */

/* Looks a variable up for a Get; in initialization mode the calculated outputs follow the
 * parameters set so far (they depend on no input). */
static const fmic_var *gettable(ap_instance *I, const char *fn, fmic_type t,
                                fmi2ValueReference vr)
{
    const fmic_var *d = ap_fmu_find(I->vars, t, vr);
    if (!d) {
        fmic_unknown_vr(&I->base, fn, vr);
        return NULL;
    }
    if (d->causality == FMIC_OUTPUT && I->base.state == FMIC_INIT_MODE && I->init_dirty) {
        ap_reset(&I->d.par, &I->d.st);
        I->init_dirty = 0;
    }
    return d;
}

static fmi2Status get_values(fmi2Component c, const char *fn, fmic_type t,
                             const fmi2ValueReference vr[], size_t nvr, void *value)
{
    ap_instance *I = (ap_instance *)fmic_enter_vr(c, FMIC_MASK_Get, fn, nvr, vr, value);
    if (!I)
        return fmi2Error;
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

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    return get_values(c, "fmi2GetReal", FMIC_REAL, vr, nvr, value);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    return get_values(c, "fmi2GetInteger", FMIC_INTEGER, vr, nvr, value);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    return get_values(c, "fmi2GetBoolean", FMIC_BOOLEAN, vr, nvr, value);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    return get_values(c, "fmi2GetString", FMIC_STRING, vr, nvr, value);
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

static fmi2Status set_values(fmi2Component c, const char *fn, fmic_type t,
                             const fmi2ValueReference vr[], size_t nvr, const void *value)
{
    ap_instance *I = (ap_instance *)fmic_enter_vr(c, FMIC_MASK_Set, fn, nvr, vr, value);
    if (!I)
        return fmi2Error;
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

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    return set_values(c, "fmi2SetReal", FMIC_REAL, vr, nvr, value);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    return set_values(c, "fmi2SetInteger", FMIC_INTEGER, vr, nvr, value);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    return set_values(c, "fmi2SetBoolean", FMIC_BOOLEAN, vr, nvr, value);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    return set_values(c, "fmi2SetString", FMIC_STRING, vr, nvr, value);
}
