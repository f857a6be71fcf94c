/* Vehicle FMU: instance lifecycle, state machine, and Get/Set dispatch by value reference
 * from the variable table (variables.def) and the generated variables (fmu_vars.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_identity.h"
#include "fmu_instance.h"
#include "port.h"

fmu_instance *fmu_of(fmi2Component c) { return (fmu_instance *)fmic_base_of(c); }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

/* CVODE's messages go to logSolver; the last one is kept for the Discard warning. */
static void solver_message(void *user, int code, const char *module, const char *function,
                           const char *msg)
{
    fmu_instance *I = user;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_SOLVER, "%s %s (%d): %s", module, function, code, msg);
    snprintf(I->err, sizeof I->err, "%s: %s", function, msg);
}

static void free_instance(fmu_instance *I)
{
    if (!I)
        return;
    integ_free(I->integ);
    coeffset_free(I->cs_work);
    coeffset_free(I->cs_base);
    coeffset_free(I->cs_pkg);
    free(I->coef_map);
    free(I->thr_map);
    free(I->coef_set);
    free(I->coef_val);
    fmu_varlist_free(&I->vars);
    fmic_instance_delete(&I->base); /* with the FMU states the host did not free */
}

/* Finds the resources directory from the host's URI, falling back to the shared object's
 * own location when the URI is missing or does not hold the packaged set. */
static int find_resources(fmu_instance *I, const char *uri)
{
    char err[512], path[PATH_MAX + 64];
    if (uri && uri[0]) {
        if (fmic_uri_to_dir(uri, I->resource_dir, sizeof I->resource_dir, err, sizeof err) == 0) {
            snprintf(path, sizeof path, "%s%s", I->resource_dir, fmu_default_coeffset);
            FILE *f = port_fopen(path, "rb");
            if (f) {
                fclose(f);
                return 0;
            }
            fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                     "no %s in the resource location %s; trying the shared object's directory",
                     fmu_default_coeffset, uri);
        } else {
            fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                     "%s; trying the shared object's directory", err);
        }
    }
    if (fmic_default_resource_dir((const void *)fmu_guid, I->resource_dir,
                                  sizeof I->resource_dir, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: resources not found "
                 "(location \"%s\"): %s", uri ? uri : "(null)", err);
        return -1;
    }
    return 0;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    (void)visible;
    fmu_instance *I = fmic_instance_new(sizeof *I, instanceName, fmu_model_identifier, functions,
                                        loggingOn);
    if (!I)
        return NULL;
    char err[1024];
    if (fmuType != fmi2CoSimulation && fmuType != fmi2ModelExchange) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR,
                 "fmi2Instantiate: unknown fmuType %d (%s supports fmi2ModelExchange and "
                 "fmi2CoSimulation)", (int)fmuType, fmu_model_identifier);
        goto fail;
    }
    I->is_me = fmuType == fmi2ModelExchange;
    if (fmic_check_guid(&I->base, fmuGUID, fmu_guid) != 0)
        goto fail;
    if (find_resources(I, fmuResourceLocation) != 0)
        goto fail;
    char path[PATH_MAX + 64], xsd[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s%s", I->resource_dir, fmu_default_coeffset);
    snprintf(xsd, sizeof xsd, "%scoeffset.xsd", I->resource_dir);
    I->cs_pkg = coeffset_load(path, xsd, err, sizeof err);
    if (!I->cs_pkg) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: packaged set: %s", err);
        goto fail;
    }
    if (coeffset_to_params(I->cs_pkg, &I->pkg_params, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: packaged set: %s", err);
        goto fail;
    }
    fmu_enable_defaults(&I->pkg_params, I->enable_default);
    I->ncoef = coeffset_count(I->cs_pkg);
    I->nthr = coeffset_thruster_count(I->cs_pkg);
    if (I->nthr > VEH_MAX_THRUSTERS) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: %zu thrusters, at most %d",
                 I->nthr, VEH_MAX_THRUSTERS);
        goto fail;
    }
    fmu_values defaults;
    fmu_values_defaults(&defaults, &I->pkg_params);
    if (fmu_varlist_build(&I->vars, I->cs_pkg, &defaults, I->enable_default, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: %s", err);
        goto fail;
    }
    I->coef_set = calloc(I->ncoef ? I->ncoef : 1, 1);
    I->coef_val = calloc(I->ncoef ? I->ncoef : 1, sizeof *I->coef_val);
    if (!I->coef_set || !I->coef_val)
        goto fail;
    I->integ = integ_create(VEH_NSTATE, fmu_rhs, I, solver_message, I, err, sizeof err);
    if (!I->integ) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: %s", err);
        goto fail;
    }
    if (fmu_reset_values(I, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "fmi2Instantiate: %s", err);
        goto fail;
    }
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
             "instantiated %s (%s) for %s, resources %s, %zu coefficients", fmu_model_identifier,
             coeffset_vehicle(I->cs_pkg), I->is_me ? "Model Exchange" : "co-simulation",
             I->resource_dir, I->ncoef);
    return I;
fail:
    free_instance(I);
    return NULL;
}

void fmi2FreeInstance(fmi2Component c)
{
    free_instance(fmu_of(c));
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return fmic_set_debug_logging(c, loggingOn, nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_SetupExperiment,
                                                 "fmi2SetupExperiment");
    if (!I)
        return fmi2Error;
    if (toleranceDefined && !(tolerance > 0.0 && isfinite(tolerance)))
        return fmic_error(&I->base, "fmi2SetupExperiment: tolerance %g must be finite and > 0",
                          tolerance);
    if (stopTimeDefined && stopTime == INFINITY)
        stopTimeDefined = fmi2False; /* a host without an end (Simulink's stop time "inf") */
    if (fmic_check_experiment(&I->base, startTime, stopTimeDefined, stopTime) != 0)
        return fmi2Error;
    I->tolerance_defined = toleranceDefined != 0;
    I->tolerance = toleranceDefined ? tolerance : 0.0;
    I->t_start = startTime;
    I->stop_defined = stopTimeDefined != 0;
    I->t_stop = stopTimeDefined ? stopTime : 0.0;
    I->init_dirty = 1;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_ALL, "fmi2SetupExperiment: tolerance %s%g, start %g, stop %s%g",
             toleranceDefined ? "" : "(undefined) ", tolerance, startTime,
             stopTimeDefined ? "" : "(undefined) ", stopTime);
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    fmu_instance *I = (fmu_instance *)fmic_enter_initialization_mode(c);
    if (!I)
        return fmi2Error;
    I->init_dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_ExitInitializationMode,
                                                 "fmi2ExitInitializationMode");
    if (!I)
        return fmi2Error;
    char err[1024];
    if (I->init_dirty && fmu_prepare_initial(I, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2ExitInitializationMode: %s", err);
    I->restart_pending = 1;
    I->renorm_pending = 0;
    /* Model Exchange starts in event mode: the host integrates */
    I->base.state = I->is_me ? FMIC_EVENT_MODE : FMIC_STEP_COMPLETE;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
             "initialized at t = %g: rtol %g, atol %g, max_step %g, depth %g m, u %g m/s", I->t,
             I->vals.rtol, I->vals.atol, I->vals.max_step, I->vals.z, I->vals.u);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_Terminate, "fmi2Terminate");
    if (!I)
        return fmi2Error;
    integ_stats s;
    integ_get_stats(I->integ, &s);
    fmic_log(&I->base, fmi2OK, FMIC_LOG_SOLVER,
             "terminated at t = %g: %ld steps, %ld RHS evaluations, %ld Jacobians, %ld error "
             "test failures, %ld convergence failures, %ld restarts, %ld switches to BDF", I->t,
             s.nsteps, s.nrhs, s.njac, s.nerrfails, s.nconvfails, s.nrestarts, s.nswitches);
    I->base.state = FMIC_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    fmu_instance *I = (fmu_instance *)fmic_enter(c, FMIC_MASK_Reset, "fmi2Reset");
    if (!I)
        return fmi2Error;
    char err[1024];
    if (fmu_reset_values(I, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2Reset: %s", err);
    I->base.state = FMIC_INSTANTIATED;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "reset");
    return fmi2OK;
}

/* ---- value access ---------------------------------------------------------------------- */

static double *table_real(fmu_instance *I, fmi2ValueReference vr)
{
    switch (vr) {
#define FMU_CASE_REAL(vref, field) case vref: return &I->vals.field;
#define FMU_CASE_INTEGER(vref, field)
#define FMU_CASE_BOOLEAN(vref, field)
#define FMU_CASE_STRING(vref, field)
#define FMU_VAR(nm, vref, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_CASE_##type(vref, field)
#include "variables.def"
#undef FMU_VAR
#undef FMU_CASE_REAL
#undef FMU_CASE_INTEGER
    default: return NULL;
    }
}

/* The Integer variables all live in the table. */
static int *table_integer(fmu_instance *I, fmi2ValueReference vr)
{
    switch (vr) {
#define FMU_CASE_REAL(vref, field)
#define FMU_CASE_INTEGER(vref, field) case vref: return &I->vals.field;
#define FMU_VAR(nm, vref, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_CASE_##type(vref, field)
#include "variables.def"
#undef FMU_VAR
#undef FMU_CASE_REAL
#undef FMU_CASE_INTEGER
#undef FMU_CASE_BOOLEAN
#undef FMU_CASE_STRING
    default: return NULL;
    }
}

/* Index in the table of a table variable's vr (any type), or -1. */
static int table_index(fmi2ValueReference vr)
{
    switch (vr) {
#define FMU_VAR(nm, vref, type, caus, var, init, start, unit, disp, descr, deps, field) \
    case vref: return FMU_IDX_##field;
#include "variables.def"
#undef FMU_VAR
    default: return -1;
    }
}

static double real_value(const fmu_instance *I, fmi2ValueReference vr)
{
    double *p = table_real((fmu_instance *)I, vr);
    if (p)
        return *p;
    if (vr >= FMU_VR_FORCE && vr < FMU_VR_FORCE + 6u * FMU_FORCE_ROWS)
        return I->forces[(vr - FMU_VR_FORCE) / 6][(vr - FMU_VR_FORCE) % 6];
    if (vr >= FMU_VR_THRUSTER && vr < FMU_VR_THRUSTER + I->nthr)
        return I->thr_n[vr - FMU_VR_THRUSTER];
    if (vr >= FMU_VR_THR_ACTUAL && vr < FMU_VR_THR_ACTUAL + I->nthr)
        return I->thr_actual[vr - FMU_VR_THR_ACTUAL];
    if (vr >= FMU_VR_COEFF && vr < FMU_VR_COEFF + I->ncoef) {
        size_t i = vr - FMU_VR_COEFF;
        long j = I->coef_map[i];
        return j >= 0 ? coeffset_value(I->cs_work, (size_t)j) : coeffset_value(I->cs_pkg, i);
    }
    const int s = fmu_state_index(vr); /* the local states (the others are table outputs) */
    if (s >= 0)
        return I->x[s];
    return NAN;
}

/* Value of a state derivative der(...) at the current point, computing dx once per call. */
static double derivative_value(const fmu_instance *I, fmi2ValueReference vr, double dx[VEH_NSTATE],
                               int *have)
{
    if (!*have)
        fmu_derivatives(I, dx);
    *have = 1;
    return dx[vr - FMU_VR_DER];
}

/* In initialization mode, calculated values follow the values set so far. */
int fmu_refresh_initial(fmu_instance *I, const char *fn)
{
    if (I->base.state != FMIC_INIT_MODE || !I->init_dirty)
        return 0;
    char err[1024];
    if (fmu_prepare_initial(I, err, sizeof err) != 0) {
        fmic_error(&I->base, "%s: %s", fn, err);
        return -1;
    }
    return 0;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Get, "fmi2GetReal", nvr, vr, value);
    if (!I)
        return fmi2Error;
    double dx[VEH_NSTATE];
    int have_dx = 0;
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = fmu_varlist_find(&I->vars, FMIC_REAL, vr[k]);
        if (!d)
            return fmic_unknown_vr(&I->base, "fmi2GetReal", vr[k]);
        /* locals: the continuous states and their derivatives, calculated like outputs */
        const int calculated = d->causality == FMIC_OUTPUT || d->causality == FMIC_LOCAL;
        if ((calculated || d->causality == FMIC_CALCULATED_PARAMETER) &&
            fmu_refresh_initial(I, "fmi2GetReal"))
            return fmi2Error;
        if (calculated && I->outputs_stale) {
            /* direct feedthrough: outputs at this point follow the inputs just set (and in
               Model Exchange the time and states just set) */
            fmu_update_inputs(I);
            (void)fmu_compute_outputs(I); /* a value that is not finite is reported as it is */
            I->outputs_stale = 0;
            if (I->is_me)
                I->inputs_dirty = 0; /* no solver restart to signal in Model Exchange */
            have_dx = 0;
        }
        value[k] = d->derivative ? derivative_value(I, vr[k], dx, &have_dx) : real_value(I, vr[k]);
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Get, "fmi2GetInteger", nvr, vr, value);
    if (!I)
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        const int *p = fmu_varlist_find(&I->vars, FMIC_INTEGER, vr[k]) ? table_integer(I, vr[k])
                                                                        : NULL;
        if (!p)
            return fmic_unknown_vr(&I->base, "fmi2GetInteger", vr[k]);
        value[k] = *p;
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Get, "fmi2GetBoolean", nvr, vr, value);
    if (!I)
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (!fmu_varlist_find(&I->vars, FMIC_BOOLEAN, vr[k]))
            return fmic_unknown_vr(&I->base, "fmi2GetBoolean", vr[k]);
        value[k] = I->enable[vr[k] - FMU_VR_ENABLE] ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Get, "fmi2GetString", nvr, vr, value);
    if (!I)
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] != VR_coefficient_file)
            return fmic_unknown_vr(&I->base, "fmi2GetString", vr[k]);
        value[k] = I->vals.coefficient_file.s;
    }
    return fmi2OK;
}

/* Common checks of a Set call: the variable exists and may be set now. */
static const fmic_var *settable(fmu_instance *I, const char *fn, fmic_type t,
                                fmi2ValueReference vr)
{
    return fmic_settable(&I->base, fmu_varlist_find(&I->vars, t, vr), fn, vr);
}

static void note_set(fmu_instance *I, int changed)
{
    if (I->base.state == FMIC_STEP_COMPLETE || (I->base.state & FMIC_ME_MODES)) {
        if (changed)
            I->inputs_dirty = I->outputs_stale = 1;
    } else {
        I->init_dirty = 1;
    }
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Set, "fmi2SetReal", nvr, vr, value);
    if (!I)
        return fmi2Error;
    /* validate everything first: a rejected call changes nothing */
    size_t ncoef_set = 0;
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = settable(I, "fmi2SetReal", FMIC_REAL, vr[k]);
        if (!d)
            return fmi2Error;
        if (!isfinite(value[k]))
            return fmic_error(&I->base, "fmi2SetReal: %s = %g rejected (not finite); nothing was set",
                              d->name, value[k]);
        ncoef_set += vr[k] >= FMU_VR_COEFF;
    }
    /* coefficients go through the set's range checks; undo on failure */
    double *old = NULL;
    if (ncoef_set) {
        old = calloc(nvr, sizeof *old);
        if (!old)
            return fmic_error(&I->base, "fmi2SetReal: out of memory");
    }
    for (size_t k = 0; k < nvr && ncoef_set; k++) {
        if (vr[k] < FMU_VR_COEFF)
            continue;
        size_t i = vr[k] - FMU_VR_COEFF;
        long j = I->coef_map[i];
        char e[512];
        if (j < 0)
            snprintf(e, sizeof e, "not in the loaded coefficient set");
        else
            old[k] = coeffset_value(I->cs_work, (size_t)j);
        if (j < 0 || coeffset_set(I->cs_work, (size_t)j, value[k], e, sizeof e) != 0) {
            for (size_t m = 0; m < k; m++)
                if (vr[m] >= FMU_VR_COEFF)
                    coeffset_set(I->cs_work, (size_t)I->coef_map[vr[m] - FMU_VR_COEFF], old[m],
                                 e, 0);
            free(old);
            return fmic_error(&I->base, "fmi2SetReal: coefficient %s = %g rejected: %s",
                              coeffset_name(I->cs_pkg, i), value[k], e);
        }
    }
    free(old);
    for (size_t k = 0; k < nvr; k++) {
        double *p = table_real(I, vr[k]);
        if (p) {
            int changed = memcmp(p, &value[k], sizeof *p) != 0;
            *p = value[k];
            I->host_set[table_index(vr[k])] = 1;
            note_set(I, changed);
        } else if (vr[k] >= FMU_VR_COEFF) {
            size_t i = vr[k] - FMU_VR_COEFF;
            I->coef_set[i] = 1;
            I->coef_val[i] = value[k];
            note_set(I, 1);
        } else if (vr[k] >= FMU_VR_THRUSTER) {
            double *t = &I->thr_n[vr[k] - FMU_VR_THRUSTER];
            int changed = memcmp(t, &value[k], sizeof *t) != 0;
            *t = value[k];
            note_set(I, changed);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Set, "fmi2SetInteger", nvr, vr, value);
    if (!I)
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++)
        if (!settable(I, "fmi2SetInteger", FMIC_INTEGER, vr[k]) || !table_integer(I, vr[k]))
            return fmi2Error;
    /* ranges are checked where the values are used (fmi2ExitInitializationMode), as for
       the Real parameters, so a host may set related values in any order */
    for (size_t k = 0; k < nvr; k++) {
        int *p = table_integer(I, vr[k]);
        const int changed = *p != value[k];
        *p = value[k];
        I->host_set[table_index(vr[k])] = 1;
        note_set(I, changed);
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Set, "fmi2SetBoolean", nvr, vr, value);
    if (!I)
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++)
        if (!settable(I, "fmi2SetBoolean", FMIC_BOOLEAN, vr[k]))
            return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        I->enable[vr[k] - FMU_VR_ENABLE] = value[k] != fmi2False;
        note_set(I, 1);
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    fmu_instance *I = (fmu_instance *)fmic_enter_vr(c, FMIC_MASK_Set, "fmi2SetString", nvr, vr, value);
    if (!I)
        return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        if (!settable(I, "fmi2SetString", FMIC_STRING, vr[k]))
            return fmi2Error;
        const char *s = value[k] ? value[k] : "";
        if (strlen(s) >= FMU_STRING_MAX)
            return fmic_error(&I->base, "fmi2SetString: coefficient_file is too long");
        if (strcmp(s, I->vals.coefficient_file.s) == 0)
            continue;
        char err[1024];
        coeffset *cs = fmu_load_coeffset(I, s, err, sizeof err);
        if (!cs || fmu_adopt_coeffset(I, cs, err, sizeof err) != 0)
            return fmic_error(&I->base, "fmi2SetString: %s", err);
        snprintf(I->vals.coefficient_file.s, FMU_STRING_MAX, "%s", s);
        I->host_set[FMU_IDX_coefficient_file] = 1;
        note_set(I, 1);
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "coefficient_file \"%s\": %s, %zu coefficients",
                 s, coeffset_vehicle(I->cs_work), coeffset_count(I->cs_work));
    }
    return fmi2OK;
}
