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
    ap_instance *I = calloc(1, sizeof *I);
    if (!I)
        return NULL;
    if (fmic_base_init(&I->base, instanceName, "Autopilot", functions, loggingOn) != 0) {
        free(I);
        return NULL;
    }
    if (!functions)
        goto fail;
    if (fmuType != fmi2CoSimulation) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR,
                 "fmi2Instantiate: Autopilot supports co-simulation only (fmuType %d)",
                 (int)fmuType);
        goto fail;
    }
    if (!fmuGUID || strcmp(fmuGUID, ap_fmu_guid) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR,
                 "fmi2Instantiate: GUID mismatch: the host passed %s, this binary is %s "
                 "(modelDescription.xml and binary come from different builds)",
                 fmuGUID ? fmuGUID : "(null)", ap_fmu_guid);
        goto fail;
    }
    find_resources(I, fmuResourceLocation);
    reset_values(I);
    ap_fmu_describe(I->vars, &I->d);
    I->base.state = FMIC_INSTANTIATED;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "instantiated Autopilot, resources %s",
             I->resource_dir[0] ? I->resource_dir : "(none)");
    return I;
fail:
    fmic_base_free(&I->base);
    free(I);
    return NULL;
}

void fmi2FreeInstance(fmi2Component c)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return;
    fmic_base_free(&I->base);
    free(I);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_SetDebugLogging, "fmi2SetDebugLogging"))
        return fmi2Error;
    return fmic_set_debug_logging(&I->base, loggingOn, nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_SetupExperiment, "fmi2SetupExperiment"))
        return fmi2Error;
    (void)toleranceDefined;
    (void)tolerance; /* a discrete controller has nothing to integrate */
    if (!isfinite(startTime))
        return fmic_error(&I->base, "fmi2SetupExperiment: startTime is not finite");
    if (stopTimeDefined && !(stopTime >= startTime && isfinite(stopTime)))
        return fmic_error(&I->base, "fmi2SetupExperiment: stopTime %g before startTime %g",
                          stopTime, startTime);
    I->t_start = I->t = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_EnterInitializationMode, "fmi2EnterInitializationMode"))
        return fmi2Error;
    I->base.state = FMIC_INIT_MODE;
    I->init_dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_ExitInitializationMode, "fmi2ExitInitializationMode"))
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
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Terminate, "fmi2Terminate"))
        return fmi2Error;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "terminated at t = %g after %lld samples",
             I->t, I->d.st.samples);
    I->base.state = FMIC_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Reset, "fmi2Reset"))
        return fmi2Error;
    reset_values(I);
    I->base.state = FMIC_INSTANTIATED;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "reset");
    return fmi2OK;
}

/* ---- value access ---------------------------------------------------------------------- */

static int check_args(ap_instance *I, const char *fn, size_t nvr, const void *vr,
                      const void *value)
{
    if (nvr > 0 && (!vr || !value)) {
        fmic_error(&I->base, "%s: NULL array with nvr = %zu", fn, nvr);
        return -1;
    }
    return 0;
}

/* Looks a variable up for a Get; in initialization mode the calculated outputs follow the
 * parameters set so far (they depend on no input). */
static const fmic_var *gettable(ap_instance *I, const char *fn, fmic_type t,
                                fmi2ValueReference vr)
{
    const fmic_var *d = ap_fmu_find(I->vars, t, vr);
    if (!d) {
        fmic_error(&I->base, "%s: unknown value reference %u", fn, vr);
        return NULL;
    }
    if (d->causality == FMIC_OUTPUT && I->base.state == FMIC_INIT_MODE && I->init_dirty) {
        ap_reset(&I->d.par, &I->d.st);
        I->init_dirty = 0;
    }
    return d;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Get, "fmi2GetReal") ||
        check_args(I, "fmi2GetReal", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (!gettable(I, "fmi2GetReal", FMIC_REAL, vr[k]))
            return fmi2Error;
        value[k] = *ap_fmu_real(&I->d, vr[k]);
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Get, "fmi2GetInteger") ||
        check_args(I, "fmi2GetInteger", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (!gettable(I, "fmi2GetInteger", FMIC_INTEGER, vr[k]))
            return fmi2Error;
        value[k] = *ap_fmu_int(&I->d, vr[k]);
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Get, "fmi2GetBoolean") ||
        check_args(I, "fmi2GetBoolean", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (!gettable(I, "fmi2GetBoolean", FMIC_BOOLEAN, vr[k]))
            return fmi2Error;
        value[k] = *ap_fmu_bool(&I->d, vr[k]) ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Get, "fmi2GetString") ||
        check_args(I, "fmi2GetString", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (!gettable(I, "fmi2GetString", FMIC_STRING, vr[k]))
            return fmi2Error;
        value[k] = ap_fmu_string(&I->d, vr[k]);
    }
    return fmi2OK;
}

/* Common checks of a Set: the variable exists and may be set in this state. */
static const fmic_var *settable(ap_instance *I, const char *fn, fmic_type t,
                                fmi2ValueReference vr)
{
    const fmic_var *d = ap_fmu_find(I->vars, t, vr);
    if (!d) {
        fmic_error(&I->base, "%s: unknown value reference %u", fn, vr);
        return NULL;
    }
    if (!fmic_var_settable(d, I->base.state)) {
        fmic_error(&I->base, "%s: %s (%s, %s) cannot be set in state %s", fn, d->name,
                   fmic_causality_name(d->causality), fmic_variability_name(d->variability),
                   fmic_state_name(I->base.state));
        return NULL;
    }
    return d;
}

static void note_set(ap_instance *I, const fmic_var *d)
{
    if (I->base.state == FMIC_STEP_COMPLETE) {
        if (d->causality == FMIC_PARAMETER)
            I->par_dirty = 1;
    } else {
        I->init_dirty = 1;
    }
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Set, "fmi2SetReal") ||
        check_args(I, "fmi2SetReal", nvr, vr, value))
        return fmi2Error;
    /* validate everything first: a rejected call changes nothing */
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = settable(I, "fmi2SetReal", FMIC_REAL, vr[k]);
        if (!d)
            return fmi2Error;
        if (!isfinite(value[k]))
            return fmic_error(&I->base, "fmi2SetReal: %s = %g rejected (not finite); nothing "
                              "was set", d->name, value[k]);
    }
    for (size_t k = 0; k < nvr; k++) {
        *ap_fmu_real(&I->d, vr[k]) = value[k];
        note_set(I, ap_fmu_find(I->vars, FMIC_REAL, vr[k]));
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Set, "fmi2SetInteger") ||
        check_args(I, "fmi2SetInteger", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++)
        if (!settable(I, "fmi2SetInteger", FMIC_INTEGER, vr[k]))
            return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        *ap_fmu_int(&I->d, vr[k]) = value[k];
        note_set(I, ap_fmu_find(I->vars, FMIC_INTEGER, vr[k]));
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Set, "fmi2SetBoolean") ||
        check_args(I, "fmi2SetBoolean", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++)
        if (!settable(I, "fmi2SetBoolean", FMIC_BOOLEAN, vr[k]))
            return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        *ap_fmu_bool(&I->d, vr[k]) = value[k] != fmi2False;
        note_set(I, ap_fmu_find(I->vars, FMIC_BOOLEAN, vr[k]));
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    ap_instance *I = ap_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_Set, "fmi2SetString") ||
        check_args(I, "fmi2SetString", nvr, vr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = settable(I, "fmi2SetString", FMIC_STRING, vr[k]);
        if (!d)
            return fmi2Error;
        const char *s = value[k] ? value[k] : "";
        if (strlen(s) >= AP_FILE_MAX)
            return fmic_error(&I->base, "fmi2SetString: %s is too long (max %d bytes)", d->name,
                              AP_FILE_MAX - 1);
        if (s[0]) {
            /* read it now so that a bad file is reported where it is named */
            ap_waypoints w;
            char err[1024 + AP_FILE_MAX];
            if (ap_load_waypoint_file(I, s, &w, err, sizeof err) != 0)
                return fmic_error(&I->base, "fmi2SetString: %s: %s", d->name, err);
        }
    }
    for (size_t k = 0; k < nvr; k++) {
        snprintf(ap_fmu_string(&I->d, vr[k]), AP_FILE_MAX, "%s", value[k] ? value[k] : "");
        note_set(I, ap_fmu_find(I->vars, FMIC_STRING, vr[k]));
    }
    return fmi2OK;
}
