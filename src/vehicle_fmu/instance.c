/* Vehicle FMU: the instance lifecycle and Get/Set by value reference from the variable table
 * (variables.def) and the generated variables (fmu_vars.h), as callbacks of the framework
 * (fmi_model.h), which owns the entry points and the state machine. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_identity.h"
#include "fmi_model.h"
#include "fmu_instance.h"
#include "port.h"

/* The sim's messages: events to logEvents, the solver's to logSolver. */
static void sim_log(void *user, int kind, const char *fmt, va_list ap)
{
    fmu_instance *I = user;
    fmic_vlog(&I->base, fmi2OK, kind == VSIM_LOG_SOLVER ? FMIC_LOG_SOLVER : FMIC_LOG_EVENTS, fmt,
              ap);
}

static void vf_free_instance(fmic_base *b)
{
    fmu_instance *I = (fmu_instance *)b;
    vsim_free(&I->sim);
    coeffset_free(I->cs_work);
    coeffset_free(I->cs_base);
    coeffset_free(I->cs_pkg);
    free(I->coef_map);
    free(I->thr_map);
    free(I->coef_set);
    free(I->coef_val);
    fmu_varlist_free(&I->vars);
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
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: resources not found "
                 "(location \"%s\"): %s", I->base.fn, uri ? uri : "(null)", err);
        return -1;
    }
    return 0;
}

/* The vehicle's part of fmi2Instantiate: resources, the packaged set, the variable list
 * and the integrator. */
static int vf_instantiate(fmic_base *b, const char *uri)
{
    fmu_instance *I = (fmu_instance *)b;
    char err[1024];
    if (find_resources(I, uri) != 0)
        return -1;
    char path[PATH_MAX + 64], xsd[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s%s", I->resource_dir, fmu_default_coeffset);
    snprintf(xsd, sizeof xsd, "%scoeffset.xsd", I->resource_dir);
    /* the packaged set as built was validated by the build: only a changed one is again */
    I->cs_pkg = coeffset_load_known(path, xsd, fmu_default_coeffset_bytes,
                                    fmu_default_coeffset_size, err, sizeof err);
    if (!I->cs_pkg) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: packaged set: %s", I->base.fn,
                 err);
        return -1;
    }
    if (coeffset_to_params(I->cs_pkg, &I->pkg_params, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: packaged set: %s", I->base.fn,
                 err);
        return -1;
    }
    fmu_enable_defaults(&I->pkg_params, I->enable_default);
    I->ncoef = coeffset_count(I->cs_pkg);
    I->nthr = coeffset_thruster_count(I->cs_pkg);
    if (I->nthr > VEH_MAX_THRUSTERS) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: %zu thrusters, at most %d",
                 I->base.fn, I->nthr, VEH_MAX_THRUSTERS);
        return -1;
    }
    fmu_values defaults;
    fmu_values_defaults(&defaults, &I->pkg_params);
    if (fmu_varlist_build(&I->vars, I->cs_pkg, &defaults, I->enable_default, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: %s", I->base.fn, err);
        return -1;
    }
    I->coef_set = calloc(I->ncoef ? I->ncoef : 1, 1);
    I->coef_val = calloc(I->ncoef ? I->ncoef : 1, sizeof *I->coef_val);
    if (!I->coef_set || !I->coef_val)
        return -1;
    if (vsim_init(&I->sim, sim_log, I, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: %s", I->base.fn, err);
        return -1;
    }
    if (fmu_reset_values(I, err, sizeof err) != 0) {
        fmic_log(&I->base, fmi2Error, FMIC_LOG_ERROR, "%s: %s", I->base.fn, err);
        return -1;
    }
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
             "instantiated %s (%s) for %s, resources %s, %zu coefficients", fmu_model_identifier,
             coeffset_vehicle(I->cs_pkg), I->base.is_me ? "Model Exchange" : "co-simulation",
             I->resource_dir, I->ncoef);
    return 0;
}

static void vf_setup_experiment(fmic_base *b, int tolerance_defined, double tolerance,
                                double start, int stop_defined, double stop)
{
    fmu_instance *I = (fmu_instance *)b;
    I->host_gen++;
    I->tolerance_defined = tolerance_defined;
    I->tolerance = tolerance_defined ? tolerance : 0.0;
    I->t_start = start;
    I->stop_defined = stop_defined;
    I->t_stop = stop_defined ? stop : 0.0;
    I->init_dirty = 1;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_ALL, "%s: tolerance %s%g, start %g, stop %s%g",
             I->base.fn, tolerance_defined ? "" : "(undefined) ", tolerance, start,
             stop_defined ? "" : "(undefined) ", stop);
}

static void vf_enter_initialization(fmic_base *b)
{
    fmu_instance *I = (fmu_instance *)b;
    I->init_dirty = 1;
    I->host_gen++;
}

static int vf_exit_initialization(fmic_base *b, char *err, size_t errlen)
{
    fmu_instance *I = (fmu_instance *)b;
    if (I->init_dirty && fmu_prepare_initial(I, err, errlen) != 0)
        return -1;
    I->sim.restart_pending = 1;
    I->renorm_pending = 0;
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
             "initialized at t = %g: rtol %g, atol %g, max_step %g, depth %g m, u %g m/s", I->sim.t,
             I->vals.rtol, I->vals.atol, I->vals.max_step, I->vals.z, I->vals.u);
    return 0;
}

static void vf_terminate(fmic_base *b)
{
    fmu_instance *I = (fmu_instance *)b;
    integ_stats s;
    integ_get_stats(I->sim.integ, &s);
    fmic_log(&I->base, fmi2OK, FMIC_LOG_SOLVER,
             "terminated at t = %g: %ld steps, %ld RHS evaluations, %ld Jacobians, %ld error "
             "test failures, %ld convergence failures, %ld restarts, %ld switches to BDF", I->sim.t,
             s.nsteps, s.nrhs, s.njac, s.nerrfails, s.nconvfails, s.nrestarts, s.nswitches);
}

static int vf_reset(fmic_base *b, char *err, size_t errlen)
{
    return fmu_reset_values((fmu_instance *)b, err, errlen);
}

static double vf_time(const fmic_base *b) { return ((const fmu_instance *)b)->sim.t; }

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

/* Value of a Real that is not in the table (get_real reads those through table_real_of). */
static double real_value(const fmu_instance *I, fmi2ValueReference vr)
{
    if (vr >= FMU_VR_FORCE && vr < FMU_VR_FORCE + 6u * FMU_FORCE_ROWS) {
        const unsigned row = (vr - FMU_VR_FORCE) / 6, dof = (vr - FMU_VR_FORCE) % 6;
        return row < VF_COUNT ? I->sim.forces.tau[row][dof] : I->sim.forces.total[dof];
    }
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
        return I->sim.x[s];
    return NAN;
}

/* Where each Real of the table lives in fmu_values, + 1 (0: not a Real), by table index
 * (the first FMU_NTABLE entries of the variable list are the table, in its order). */
static const size_t REAL_AT[FMU_NTABLE] = {
#define FMU_AT_REAL(field) offsetof(fmu_values, field) + 1,
#define FMU_AT_INTEGER(field) 0,
#define FMU_AT_BOOLEAN(field) 0,
#define FMU_AT_STRING(field) 0,
#define FMU_VAR(nm, vref, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_AT_##type(field)
#include "variables.def"
#undef FMU_VAR
#undef FMU_AT_REAL
#undef FMU_AT_INTEGER
#undef FMU_AT_BOOLEAN
#undef FMU_AT_STRING
};

/* The table Real of the variable d of I's list, or NULL (not a table Real). */
static double *table_real_of(fmu_instance *I, const fmic_var *d)
{
    const size_t i = (size_t)(d - I->vars.v);
    return i < FMU_NTABLE && REAL_AT[i] ? (double *)(void *)((unsigned char *)&I->vals + REAL_AT[i] - 1)
                                        : NULL;
}

/* The motion outputs are the table's x .. r, in this order: copied from the state and its
 * angles, never from the force evaluation. */
_Static_assert(offsetof(fmu_values, r) - offsetof(fmu_values, x) == 11 * sizeof(double),
               "x, y, z, phi, theta, psi, u, v, w, p, q, r lie in one run");

/* 1 when the output d, whose table Real is p (NULL: none), comes from the force evaluation
 * at the current point (every output but the motion ones). */
static int from_evaluation(const fmu_instance *I, const fmic_var *d, const double *p)
{
    if (d->causality != FMIC_OUTPUT)
        return 0;
    const uintptr_t a = (uintptr_t)p;
    return !(a >= (uintptr_t)&I->vals.x && a <= (uintptr_t)&I->vals.r);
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

static fmi2Status get_real(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                           size_t nvr, fmi2Real value[])
{
    double dx[VEH_NSTATE];
    int have_dx = 0;
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = fmu_varlist_find(&I->vars, FMIC_REAL, vr[k]);
        if (!d)
            return fmic_unknown_vr(&I->base, fn, vr[k]);
        /* locals: the continuous states and their derivatives, calculated like outputs */
        const int calculated = d->causality == FMIC_OUTPUT || d->causality == FMIC_LOCAL;
        if ((calculated || d->causality == FMIC_CALCULATED_PARAMETER) &&
            fmu_refresh_initial(I, fn))
            return fmi2Error;
        if (calculated && I->outputs_stale) {
            /* direct feedthrough: outputs at this point follow the inputs just set (and in
               Model Exchange the time and states just set) */
            fmu_update_inputs(I);
            (void)fmu_compute_outputs(I); /* a value that is not finite is reported as it is */
            I->outputs_stale = 0;
            if (I->base.is_me)
                I->inputs_dirty = 0; /* no solver restart to signal in Model Exchange */
            have_dx = 0;
        }
        const double *p = table_real_of(I, d);
        if (!I->sim.eval_fresh && from_evaluation(I, d, p)) {
            /* the step ended with the motion only: evaluate now, and at the end of every
               later step, as a host that reads these values expects */
            (void)vsim_refresh_evaluation(&I->sim); /* not finite: reported as it is */
            fmu_copy_outputs(I);
            I->sim.eval_at_step = 1;
        }
        value[k] = p ? *p : d->derivative ? derivative_value(I, vr[k], dx, &have_dx)
                                          : real_value(I, vr[k]);
    }
    return fmi2OK;
}

static fmi2Status get_integer(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                              size_t nvr, fmi2Integer value[])
{
    for (size_t k = 0; k < nvr; k++) {
        const int *p = fmu_varlist_find(&I->vars, FMIC_INTEGER, vr[k]) ? table_integer(I, vr[k])
                                                                        : NULL;
        if (!p)
            return fmic_unknown_vr(&I->base, fn, vr[k]);
        value[k] = *p;
    }
    return fmi2OK;
}

static fmi2Status get_boolean(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                              size_t nvr, fmi2Boolean value[])
{
    for (size_t k = 0; k < nvr; k++) {
        if (!fmu_varlist_find(&I->vars, FMIC_BOOLEAN, vr[k]))
            return fmic_unknown_vr(&I->base, fn, vr[k]);
        value[k] = I->enable[vr[k] - FMU_VR_ENABLE] ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

static fmi2Status get_string(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                             size_t nvr, fmi2String value[])
{
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] != VR_coefficient_file)
            return fmic_unknown_vr(&I->base, fn, vr[k]);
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

/* After every value a host sets. */
static void note_set(fmu_instance *I, int changed)
{
    I->host_gen++;
    if (I->base.state == FMIC_STEP_COMPLETE || (I->base.state & FMIC_ME_MODES)) {
        if (changed)
            I->inputs_dirty = I->outputs_stale = 1;
    } else {
        I->init_dirty = 1;
    }
}

static fmi2Status set_real(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                           size_t nvr, const fmi2Real value[])
{
    /* validate everything first: a rejected call changes nothing */
    size_t ncoef_set = 0;
    for (size_t k = 0; k < nvr; k++) {
        const fmic_var *d = settable(I, fn, FMIC_REAL, vr[k]);
        if (!d)
            return fmi2Error;
        if (!isfinite(value[k]))
            return fmic_error(&I->base, "%s: %s = %g rejected (not finite); nothing was set", fn,
                              d->name, value[k]);
        ncoef_set += vr[k] >= FMU_VR_COEFF;
    }
    /* coefficients go through the set's range checks; undo on failure */
    double *old = NULL;
    if (ncoef_set) {
        old = calloc(nvr, sizeof *old);
        if (!old)
            return fmic_error(&I->base, "%s: out of memory", fn);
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
            return fmic_error(&I->base, "%s: coefficient %s = %g rejected: %s", fn,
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
            I->coef_gen++;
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

static fmi2Status set_integer(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                              size_t nvr, const fmi2Integer value[])
{
    for (size_t k = 0; k < nvr; k++)
        if (!settable(I, fn, FMIC_INTEGER, vr[k]) || !table_integer(I, vr[k]))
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

static fmi2Status set_boolean(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                              size_t nvr, const fmi2Boolean value[])
{
    for (size_t k = 0; k < nvr; k++)
        if (!settable(I, fn, FMIC_BOOLEAN, vr[k]))
            return fmi2Error;
    for (size_t k = 0; k < nvr; k++) {
        I->enable[vr[k] - FMU_VR_ENABLE] = value[k] != fmi2False;
        note_set(I, 1);
    }
    return fmi2OK;
}

static fmi2Status set_string(fmu_instance *I, const char *fn, const fmi2ValueReference vr[],
                             size_t nvr, const fmi2String value[])
{
    for (size_t k = 0; k < nvr; k++) {
        if (!settable(I, fn, FMIC_STRING, vr[k]))
            return fmi2Error;
        const char *s = value[k] ? value[k] : "";
        if (strlen(s) >= FMU_STRING_MAX)
            return fmic_error(&I->base, "%s: coefficient_file is too long", fn);
        if (strcmp(s, I->vals.coefficient_file.s) == 0)
            continue;
        char err[1024];
        coeffset *cs = fmu_load_coeffset(I, s, err, sizeof err);
        if (!cs || fmu_adopt_coeffset(I, cs, err, sizeof err) != 0)
            return fmic_error(&I->base, "%s: %s", fn, err);
        snprintf(I->vals.coefficient_file.s, FMU_STRING_MAX, "%s", s);
        I->host_set[FMU_IDX_coefficient_file] = 1;
        note_set(I, 1);
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "coefficient_file \"%s\": %s, %zu coefficients",
                 s, coeffset_vehicle(I->cs_work), coeffset_count(I->cs_work));
    }
    return fmi2OK;
}

static fmi2Status vf_get(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[],
                         size_t nvr, void *value)
{
    fmu_instance *I = (fmu_instance *)b;
    switch (t) {
    case FMIC_REAL: return get_real(I, fn, vr, nvr, value);
    case FMIC_INTEGER: return get_integer(I, fn, vr, nvr, value);
    case FMIC_BOOLEAN: return get_boolean(I, fn, vr, nvr, value);
    case FMIC_STRING: return get_string(I, fn, vr, nvr, value);
    }
    return fmi2Error;
}

static fmi2Status vf_set(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[],
                         size_t nvr, const void *value)
{
    fmu_instance *I = (fmu_instance *)b;
    switch (t) {
    case FMIC_REAL: return set_real(I, fn, vr, nvr, value);
    case FMIC_INTEGER: return set_integer(I, fn, vr, nvr, value);
    case FMIC_BOOLEAN: return set_boolean(I, fn, vr, nvr, value);
    case FMIC_STRING: return set_string(I, fn, vr, nvr, value);
    }
    return fmi2Error;
}

/* The vehicle FMU's table for the framework (fmi2_functions.c). */
const fmic_model fmic_this_model = {
    .name = fmu_model_identifier,
    .guid = fmu_guid,
    .interfaces = FMIC_IF_COSIM | FMIC_IF_ME,
    .instance_size = sizeof(fmu_instance),
    .checks_tolerance = 1,
    .instantiate = vf_instantiate,
    .free_instance = vf_free_instance,
    .setup_experiment = vf_setup_experiment,
    .enter_initialization = vf_enter_initialization,
    .exit_initialization = vf_exit_initialization,
    .terminate = vf_terminate,
    .reset = vf_reset,
    .time = vf_time,
    .get = vf_get,
    .set = vf_set,
    .do_step = fmu_do_step,
    .last_successful_time = fmu_last_successful_time,
    .output_derivatives = fmu_output_derivatives,
    .n_states = VEH_NSTATE,
    .new_discrete_states = fmu_new_discrete_states,
    .completed_integrator_step = fmu_completed_integrator_step,
    .set_time = fmu_set_time,
    .set_states = fmu_set_states,
    .get_states = fmu_get_states,
    .get_derivatives = fmu_get_derivatives,
    .directional_derivative = fmu_dirder,
    .codec = &fmu_state_codec,
    .set_state = fmu_set_state,
    .state_captured = fmu_state_captured,
    .raw_ops = &fmu_state_raw_ops,
    .set_state_raw = fmu_set_state_raw,
};
