/* Model behaviour of the vehicle FMU: coefficient sets, parameters, trim, initial state,
 * inputs with limits, outputs and their derivatives, and the integrator's right-hand side.
 * Everything here is plain C on the instance; the FMI entry points live in instance.c,
 * cosim.c and fmu_state.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_identity.h"
#include "fmu_instance.h"

coeffset *fmu_load_coeffset(fmu_instance *I, const char *file, char *err, size_t errlen)
{
    if (!file || !file[0]) {
        coeffset *cs = coeffset_clone(I->cs_pkg);
        if (!cs)
            snprintf(err, errlen, "out of memory copying the packaged coefficient set");
        return cs;
    }
    char path[PATH_MAX + FMU_STRING_MAX], xsd[PATH_MAX + 32];
    if (file[0] == '/')
        snprintf(path, sizeof path, "%s", file);
    else
        snprintf(path, sizeof path, "%s%s", I->resource_dir, file);
    snprintf(xsd, sizeof xsd, "%scoeffset.xsd", I->resource_dir);
    char e[768];
    coeffset *cs = coeffset_load(path, xsd, e, sizeof e);
    if (!cs)
        snprintf(err, errlen, "coefficient_file \"%s\": %s", file, e);
    return cs;
}

int fmu_adopt_coeffset(fmu_instance *I, coeffset *cs, char *err, size_t errlen)
{
    long *cmap = calloc(I->ncoef ? I->ncoef : 1, sizeof *cmap);
    long *tmap = calloc(I->nthr ? I->nthr : 1, sizeof *tmap);
    coeffset *work = coeffset_clone(cs);
    if (!cmap || !tmap || !work) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    for (size_t i = 0; i < I->ncoef; i++) {
        cmap[i] = coeffset_find(work, coeffset_name(I->cs_pkg, i));
        if (!I->coef_set[i])
            continue;
        if (cmap[i] < 0) {
            snprintf(err, errlen, "coefficient %s was set by the host but is not in the new set",
                     coeffset_name(I->cs_pkg, i));
            goto fail;
        }
        char e[512];
        if (coeffset_set(work, (size_t)cmap[i], I->coef_val[i], e, sizeof e) != 0) {
            snprintf(err, errlen, "coefficient %s = %g: %s", coeffset_name(I->cs_pkg, i),
                     I->coef_val[i], e);
            goto fail;
        }
    }
    for (size_t t = 0; t < I->nthr; t++) {
        tmap[t] = -1;
        for (size_t j = 0; j < coeffset_thruster_count(work); j++)
            if (strcmp(coeffset_thruster_name(work, j), coeffset_thruster_name(I->cs_pkg, t)) == 0)
                tmap[t] = (long)j;
    }
    if (I->cs_base != cs)
        coeffset_free(I->cs_base);
    coeffset_free(I->cs_work);
    free(I->coef_map);
    free(I->thr_map);
    I->cs_base = cs;
    I->cs_work = work;
    I->coef_map = cmap;
    I->thr_map = tmap;
    return 0;
fail:
    free(cmap);
    free(tmap);
    coeffset_free(work);
    if (cs != I->cs_base)
        coeffset_free(cs);
    return -1;
}

int fmu_reset_values(fmu_instance *I, char *err, size_t errlen)
{
    fmu_values_defaults(&I->vals, &I->pkg_params);
    memset(I->host_set, 0, sizeof I->host_set);
    memcpy(I->enable, I->enable_default, sizeof I->enable);
    memset(I->thr_n, 0, sizeof I->thr_n);
    memset(I->forces, 0, sizeof I->forces);
    memset(I->coef_set, 0, I->ncoef ? I->ncoef : 1);
    memset(I->clamped, 0, sizeof I->clamped);
    memset(I->x, 0, sizeof I->x);
    I->t_start = I->t = I->last_successful_time = 0.0;
    I->t_stop = 0.0;
    I->clock_offset = 0.0;
    I->stop_defined = 0;
    I->tolerance = 0.0;
    I->tolerance_defined = 0;
    I->restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    I->init_dirty = 1;
    coeffset *cs = fmu_load_coeffset(I, "", err, errlen);
    if (!cs)
        return -1;
    return fmu_adopt_coeffset(I, cs, err, errlen);
}

/* The sea kinds by their wave_spectrum numbers (the documented public values). */
_Static_assert(SEA_REGULAR == 0 && SEA_JONSWAP == 1 && SEA_PM == 2, "wave_spectrum values");
_Static_assert(WAVES_AT_CB == 0 && WAVES_ALONG_HULL == 1, "wave_mode values");

/* Checks the wave parameters under their FMU names (sea_build knows only its own field
 * names) and builds I->sea with gravity g when enable_waves is set. The names are checked
 * whether or not it is set, so a bad value never waits silently for the switch. */
static int build_sea(fmu_instance *I, double g, char *err, size_t errlen)
{
    const fmu_values *v = &I->vals;
#define WAVE_CHECK(ok, name, ...)                                                          \
    do {                                                                                   \
        if (!(ok)) {                                                                       \
            int n_ = snprintf(err, errlen, "wave parameter %s = ", name);                  \
            if (n_ >= 0 && (size_t)n_ < errlen)                                            \
                snprintf(err + n_, errlen - (size_t)n_, __VA_ARGS__);                      \
            return -1;                                                                     \
        }                                                                                  \
    } while (0)
    WAVE_CHECK(v->wave_Hs >= 0.0 && v->wave_Hs <= SEA_HS_MAX, "wave_Hs", "%g m: must be in "
               "[0, %g]", v->wave_Hs, SEA_HS_MAX);
    WAVE_CHECK(v->wave_Tp > 0.0, "wave_Tp", "%g s: must be > 0", v->wave_Tp);
    WAVE_CHECK(v->wave_gamma >= 1.0 && v->wave_gamma <= 20.0, "wave_gamma",
               "%g: must be in [1, 20]", v->wave_gamma);
    WAVE_CHECK(v->wave_spreading >= 0.0, "wave_spreading", "%g: must be >= 0",
               v->wave_spreading);
    WAVE_CHECK(v->water_depth >= 0.0, "water_depth", "%g m: must be >= 0 (0 = deep water)",
               v->water_depth);
    WAVE_CHECK(v->wave_components >= 1 && v->wave_components <= SEA_MAX_COMPONENTS,
               "wave_components", "%d: must be in [1, %d]", v->wave_components,
               SEA_MAX_COMPONENTS);
    WAVE_CHECK(v->wave_spectrum >= SEA_REGULAR && v->wave_spectrum <= SEA_PM, "wave_spectrum",
               "%d: must be 0 (regular), 1 (JONSWAP) or 2 (Pierson-Moskowitz)",
               v->wave_spectrum);
    WAVE_CHECK(v->wave_mode == WAVES_AT_CB || v->wave_mode == WAVES_ALONG_HULL, "wave_mode",
               "%d: must be 0 (at the centre of buoyancy) or 1 (along the hull)", v->wave_mode);
#undef WAVE_CHECK
    if (!I->enable[VF_WAVES]) {
        memset(&I->sea, 0, sizeof I->sea); /* calm: n = 0, never evaluated */
        return 0;
    }
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = v->wave_spectrum;
    sp.Hs = v->wave_Hs;
    sp.Tp = v->wave_Tp;
    sp.gamma = v->wave_gamma;
    sp.direction = v->wave_direction;
    sp.spreading = v->wave_spreading;
    sp.ncomponents = v->wave_components;
    sp.seed = (uint64_t)(uint32_t)v->wave_seed; /* the Integer's 32 bits, sign included */
    sp.water_depth = v->water_depth;
    sp.g = g;
    char e[512];
    if (sea_build(&I->sea, &sp, e, sizeof e) != 0) {
        snprintf(err, errlen, "wave parameters (wave_*, water_depth): %s", e);
        return -1;
    }
    return 0;
}

int fmu_build_params(fmu_instance *I, char *err, size_t errlen)
{
    vehicle_params p;
    char e[512];
    if (coeffset_to_params(I->cs_work, &p, e, sizeof e) != 0) {
        snprintf(err, errlen, "coefficient set: %s", e);
        return -1;
    }
    for (int f = 0; f < VF_COUNT; f++)
        p.enable[f] = I->enable[f] ? 1 : 0;
    const fmu_values *v = &I->vals;
    if (build_sea(I, p.g, err, errlen) != 0)
        return -1;
    p.sea = &I->sea;
    p.wave_mode = v->wave_mode;
    if (!(v->fin_time_constant >= 0.0) || !(v->fin_rate_limit >= 0.0) || !(v->fin_max > 0.0)) {
        snprintf(err, errlen,
                 "fin actuator parameters need fin_time_constant >= 0, fin_rate_limit >= 0, "
                 "fin_max > 0 (got %g, %g, %g)", v->fin_time_constant, v->fin_rate_limit,
                 v->fin_max);
        return -1;
    }
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p.act[ch].time_constant = v->fin_time_constant;
        p.act[ch].rate_limit = v->fin_rate_limit;
        p.act[ch].max = v->fin_max;
    }
    if (vehicle_prepare(&p, e, sizeof e) != 0) {
        snprintf(err, errlen, "vehicle parameters: %s", e);
        return -1;
    }
    I->params = p;
    return 0;
}

/* limit() without the log: the same value for the same arguments. */
static double clamp_silent(double value, double lim)
{
    return (lim > 0.0 && fabs(value) > lim) ? copysign(lim, value) : value;
}

/* Clamps value to +-lim (lim <= 0: no limit) and logs once when a channel starts clamping. */
static double limit(fmu_instance *I, int chan, const char *name, double value, double lim,
                    const char *unit)
{
    if (lim > 0.0 && fabs(value) > lim) {
        if (!I->clamped[chan])
            fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                     "%s = %g %s exceeds its limit %g %s: clamped", name, value, unit, lim, unit);
        I->clamped[chan] = 1;
        return copysign(lim, value);
    }
    I->clamped[chan] = 0;
    return value;
}

/* The model's Real input values in a fixed order: the table's inputs, then one per
 * thruster of the packaged set (the knowns of directional derivatives). */
enum { KI_DELTA_R, KI_DELTA_S, KI_DELTA_B, KI_N, KI_CUR_N, KI_CUR_E, KI_CUR_D, KI_THR0,
       KI_COUNT = KI_THR0 + VEH_MAX_THRUSTERS };

static void input_values(const fmu_instance *I, double u[KI_COUNT])
{
    const fmu_values *v = &I->vals;
    u[KI_DELTA_R] = v->delta_r;
    u[KI_DELTA_S] = v->delta_s;
    u[KI_DELTA_B] = v->delta_b;
    u[KI_N] = v->n;
    u[KI_CUR_N] = v->current_north;
    u[KI_CUR_E] = v->current_east;
    u[KI_CUR_D] = v->current_down;
    for (int t = 0; t < VEH_MAX_THRUSTERS; t++)
        u[KI_THR0 + t] = I->thr_n[t];
}

/* The model's inputs from input values u: the limits applied, logged through I when log is
 * set (once per excursion), silently otherwise (perturbed evaluations). */
static void inputs_from(fmu_instance *I, const double u[KI_COUNT], int log, vehicle_inputs *in)
{
    memset(in, 0, sizeof *in);
    const veh_actuator *act = I->params.act;
    static const char *const fin_name[FIN_NCHAN] = {"delta_r", "delta_s", "delta_b"};
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        in->delta_cmd[ch] = log ? limit(I, CL_RUDDER + ch, fin_name[ch], u[KI_DELTA_R + ch],
                                        act[ch].max, "rad")
                                : clamp_silent(u[KI_DELTA_R + ch], act[ch].max);
    const double nmax = I->params.has_propeller ? I->params.prop.n_max : 0.0;
    in->n = log ? limit(I, CL_PROP, "n", u[KI_N], nmax, "1/s") : clamp_silent(u[KI_N], nmax);
    for (size_t t = 0; t < I->nthr && t < VEH_MAX_THRUSTERS; t++) {
        long j = I->thr_map[t];
        if (j < 0 || j >= I->params.nthrusters)
            continue;
        const double lim = I->params.thr[j].n_max;
        if (log) {
            char name[96];
            snprintf(name, sizeof name, "n_%s", coeffset_thruster_name(I->cs_pkg, t));
            in->thr_n[j] = limit(I, CL_THR0 + (int)t, name, u[KI_THR0 + t], lim, "1/s");
        } else {
            in->thr_n[j] = clamp_silent(u[KI_THR0 + t], lim);
        }
    }
    in->current_ned[0] = u[KI_CUR_N];
    in->current_ned[1] = u[KI_CUR_E];
    in->current_ned[2] = u[KI_CUR_D];
}

_Static_assert(CL_STERN == CL_RUDDER + FIN_STERN && CL_BOW == CL_RUDDER + FIN_BOW,
               "clamp channels follow the fin channels");

void fmu_update_inputs(fmu_instance *I)
{
    double u[KI_COUNT];
    input_values(I, u);
    inputs_from(I, u, 1, &I->in);
}

/* The model's inputs at time t (the sea is time-dependent; everything else is held). */
static vehicle_inputs inputs_at(const fmu_instance *I, double t)
{
    vehicle_inputs in = I->in;
    in.t = t;
    return in;
}

/* 1 when the waves act on the vehicle (the RHS then depends on time). */
static int waves_on(const fmu_instance *I)
{
    return I->params.enable[VF_WAVES] && sea_active(&I->sea);
}

int fmu_compute_outputs(fmu_instance *I)
{
    const vehicle_inputs in = inputs_at(I, I->t);
    fmu_values *v = &I->vals;
    const double *x = I->x;
    v->x = x[S_X];
    v->y = x[S_Y];
    v->z = x[S_Z];
    vehicle_state_euler(x, &v->phi, &v->theta, &v->psi);
    v->u = x[S_U];
    v->v = x[S_V];
    v->w = x[S_W];
    v->p = x[S_P];
    v->q = x[S_Q];
    v->r = x[S_R];
    vehicle_output_values o;
    vehicle_forces F;
    vehicle_evaluate(&I->params, x, &in, &F, &o);
    v->U = o.U;
    v->delta_r_actual = o.delta[FIN_RUDDER];
    v->delta_s_actual = o.delta[FIN_STERN];
    v->delta_b_actual = o.delta[FIN_BOW];
    v->n_actual = o.n;
    v->wave_elevation = o.zeta;
    v->submerged_fraction = o.wet;
    v->draft = o.draft;
    for (size_t t = 0; t < I->nthr && t < VEH_MAX_THRUSTERS; t++) {
        const long j = I->thr_map[t];
        I->thr_actual[t] = (j >= 0 && j < I->params.nthrusters) ? o.thr_n[j] : 0.0;
    }
    for (int f = 0; f < VF_COUNT; f++)
        memcpy(I->forces[f], F.tau[f], sizeof F.tau[f]);
    memcpy(I->forces[VF_COUNT], F.total, sizeof F.total);
    /* every Real output: the table's (from variables.def, so a new output is checked too),
       the force breakdown, the thrusters' */
    enum { OUT_OUTPUT = 1, OUT_INPUT = 0, OUT_PARAMETER = 0, OUT_CALCULATED_PARAMETER = 0 };
    int finite = 1;
#define FMU_OUT_REAL(field, caus) if (OUT_##caus) finite &= isfinite(v->field) != 0;
#define FMU_OUT_INTEGER(field, caus)
#define FMU_OUT_BOOLEAN(field, caus)
#define FMU_OUT_STRING(field, caus)
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_OUT_##type(field, caus)
#include "variables.def"
#undef FMU_VAR
#undef FMU_OUT_REAL
#undef FMU_OUT_INTEGER
#undef FMU_OUT_BOOLEAN
#undef FMU_OUT_STRING
    for (int f = 0; f < FMU_FORCE_ROWS; f++)
        for (int d = 0; d < 6; d++)
            finite &= isfinite(I->forces[f][d]) != 0;
    for (size_t t = 0; t < I->nthr && t < VEH_MAX_THRUSTERS; t++)
        finite &= isfinite(I->thr_actual[t]) != 0;
    return finite ? 0 : -1;
}

int fmu_configure_solver(fmu_instance *I, char *err, size_t errlen)
{
    if (integ_set_tolerances(I->integ, I->vals.rtol, I->vals.atol) != 0 ||
        integ_set_max_step(I->integ, I->vals.max_step) != 0 ||
        integ_set_horizon(I->integ, I->stop_defined ? I->t_stop : INFINITY) != 0) {
        snprintf(err, errlen, "solver settings: %s", integ_error(I->integ));
        return -1;
    }
    return 0;
}

int fmu_prepare_initial(fmu_instance *I, char *err, size_t errlen)
{
    fmu_values *v = &I->vals;
    if (fmu_build_params(I, err, errlen) != 0)
        return -1;
    if (I->tolerance_defined && !I->host_set[FMU_IDX_rtol])
        v->rtol = I->tolerance;
    if (fmu_configure_solver(I, err, errlen) != 0)
        return -1;
    fmu_update_inputs(I);
    const double pos[3] = {v->x0, v->y0, v->z0};
    v->trim_n = v->trim_phi = v->trim_theta = 0.0;
    v->trim_delta_r = v->trim_delta_s = v->trim_delta_b = v->trim_residual = 0.0;
    if (v->trim_speed > 0.0) {
        veh_trim tr;
        char e[512];
        /* the steady run of calm water: the mean state the waves then perturb */
        vehicle_params calm = I->params;
        calm.sea = NULL;
        if (vehicle_trim(&calm, v->trim_speed, &I->in, &tr, e, sizeof e) != 0) {
            snprintf(err, errlen, "trim at trim_speed = %g m/s failed: %s", v->trim_speed, e);
            return -1;
        }
        /* the trim values stand in for the inputs the host has not set */
        if (!I->host_set[FMU_IDX_n]) v->n = tr.n;
        if (!I->host_set[FMU_IDX_delta_r]) v->delta_r = tr.delta[FIN_RUDDER];
        if (!I->host_set[FMU_IDX_delta_s]) v->delta_s = tr.delta[FIN_STERN];
        if (!I->host_set[FMU_IDX_delta_b]) v->delta_b = tr.delta[FIN_BOW];
        fmu_update_inputs(I);
        double phi, theta, psi;
        vehicle_state_euler(tr.x, &phi, &theta, &psi);
        vehicle_state_from_euler(I->x, pos, phi, theta, psi + v->psi0, tr.x + S_U);
        for (int ch = 0; ch < FIN_NCHAN; ch++)
            I->x[S_DR + ch] = tr.x[S_DR + ch];
        v->trim_n = tr.n;
        v->trim_phi = tr.phi;
        v->trim_theta = tr.theta;
        v->trim_delta_r = tr.delta[FIN_RUDDER];
        v->trim_delta_s = tr.delta[FIN_STERN];
        v->trim_delta_b = tr.delta[FIN_BOW];
        v->trim_residual = tr.residual;
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "trim at %g m/s: n = %g 1/s, theta = %g rad, phi = %g rad, residual %g (%d iterations)",
                 v->trim_speed, tr.n, tr.theta, tr.phi, tr.residual, tr.iterations);
    } else {
        const double nu[6] = {v->u0, v->v0, v->w0, v->p0, v->q0, v->r0};
        vehicle_state_from_euler(I->x, pos, v->phi0, v->theta0, v->psi0, nu);
        for (int ch = 0; ch < FIN_NCHAN; ch++)  /* actuators start at rest at the command */
            I->x[S_DR + ch] = I->in.delta_cmd[ch];
    }
    for (int i = 0; i < VEH_NSTATE; i++)
        if (!isfinite(I->x[i])) {
            snprintf(err, errlen, "initial state component %d is not finite", i);
            return -1;
        }
    I->t = I->last_successful_time = I->t_start;
    (void)fmu_compute_outputs(I);
    I->init_dirty = 0;
    I->restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    return 0;
}

void fmu_derivatives(const fmu_instance *I, double dx[VEH_NSTATE])
{
    const vehicle_inputs in = inputs_at(I, I->t);
    vehicle_derivatives(&I->params, I->x, &in, dx);
}

int fmu_rhs(double t, const double *x, double *dx, void *user)
{
    const fmu_instance *I = user;
    const vehicle_inputs in = inputs_at(I, t);
    const int n = (int)integ_dimension(I->integ);
    if (n < VEH_NSTATE) {
        /* the constant trailing states (ideal fins) are those of the last point */
        double xf[VEH_NSTATE], df[VEH_NSTATE];
        memcpy(xf, x, (size_t)n * sizeof *xf);
        memcpy(xf + n, I->x + n, (size_t)(VEH_NSTATE - n) * sizeof *xf);
        vehicle_derivatives(&I->params, xf, &in, df);
        memcpy(dx, df, (size_t)n * sizeof *dx);
    } else {
        vehicle_derivatives(&I->params, x, &in, dx);
    }
    for (int i = 0; i < n; i++)
        if (!isfinite(dx[i]))
            return 1; /* recoverable: CVODE retries with a smaller step */
    return 0;
}

/* 1 for the value references of the F<dof>_<family|total> outputs. */
static int is_force_vr(fmi2ValueReference vr)
{
    return vr >= FMU_VR_FORCE && vr < FMU_VR_FORCE + 6u * FMU_FORCE_ROWS;
}

/* Value of the output vr (a force-breakdown output, U or wave_elevation) at (t, x) with the
 * inputs held. */
static double output_at(const fmu_instance *I, const double x[VEH_NSTATE], double t,
                        fmi2ValueReference vr)
{
    const vehicle_inputs in = inputs_at(I, t);
    if (is_force_vr(vr)) {
        vehicle_forces F;
        vehicle_forces_eval(&I->params, x, &in, &F);
        const unsigned row = (vr - FMU_VR_FORCE) / 6, dof = (vr - FMU_VR_FORCE) % 6;
        return row < VF_COUNT ? F.tau[row][dof] : F.total[dof];
    }
    vehicle_output_values o;
    vehicle_outputs(&I->params, x, &in, &o);
    return vr == VR_U ? o.U : vr == VR_submerged_fraction ? o.wet : vr == VR_draft ? o.draft : o.zeta;
}

/* d/dt of output_at along the trajectory (inputs held): central difference in time, the
 * state stepped with its derivative dx and the time with it. */
static double along_trajectory(const fmu_instance *I, const double dx[VEH_NSTATE],
                               fmi2ValueReference vr)
{
    const double h = 1e-6;
    double xp[VEH_NSTATE], xm[VEH_NSTATE];
    for (int i = 0; i < VEH_NSTATE; i++) {
        xp[i] = I->x[i] + h * dx[i];
        xm[i] = I->x[i] - h * dx[i];
    }
    return (output_at(I, xp, I->t + h, vr) - output_at(I, xm, I->t - h, vr)) / (2 * h);
}

/* fmu_output_derivative maps value references to state indices by offset */
_Static_assert(VR_r - VR_u == S_R - S_U, "u..r outputs follow the state layout");
_Static_assert(VR_delta_b_actual - VR_delta_r_actual == FIN_BOW - FIN_RUDDER &&
               VR_delta_s_actual - VR_delta_r_actual == FIN_STERN - FIN_RUDDER,
               "fin outputs follow the channel order");

int fmu_output_derivative(fmu_instance *I, fmi2ValueReference vr, double *value)
{
    double dx[VEH_NSTATE];
    const vehicle_inputs in = inputs_at(I, I->t);
    vehicle_derivatives(&I->params, I->x, &in, dx);
    const fmu_values *v = &I->vals;
    const double cph = cos(v->phi), sph = sin(v->phi), cth = cos(v->theta);
    if (is_force_vr(vr) || vr == VR_wave_elevation || vr == VR_submerged_fraction ||
        vr == VR_draft || (vr == VR_U && waves_on(I))) {
        *value = along_trajectory(I, dx, vr);
        return 0;
    }
    if (vr >= FMU_VR_THR_ACTUAL && vr < FMU_VR_THR_ACTUAL + I->nthr) {
        *value = 0.0; /* a limited input, held over the step */
        return 0;
    }
    switch (vr) {
    case VR_x: *value = dx[S_X]; return 0;
    case VR_y: *value = dx[S_Y]; return 0;
    case VR_z: *value = dx[S_Z]; return 0;
    case VR_phi: *value = v->p + (v->q * sph + v->r * cph) * tan(v->theta); return 0;
    case VR_theta: *value = v->q * cph - v->r * sph; return 0;
    case VR_psi: *value = (v->q * sph + v->r * cph) / cth; return 0;
    case VR_u: case VR_v: case VR_w: case VR_p: case VR_q: case VR_r:
        *value = dx[S_U + (int)(vr - VR_u)];
        return 0;
    case VR_n_actual: *value = 0.0; return 0; /* a limited input, held over the step */
    case VR_U: {
        /* calm water: d|v_r|/dt with dv_r/dt = dv/dt + omega x v_c,b for a current fixed in
           NED (with waves the central difference above) */
        vehicle_output_values o;
        vehicle_outputs(&I->params, I->x, &in, &o);
        const double *vrel = o.v_rel, *vcb = o.v_water;
        const double *om = I->x + S_P;
        const double cr[3] = {om[1] * vcb[2] - om[2] * vcb[1], om[2] * vcb[0] - om[0] * vcb[2],
                              om[0] * vcb[1] - om[1] * vcb[0]};
        double dot = 0.0;
        for (int i = 0; i < 3; i++)
            dot += vrel[i] * (dx[S_U + i] + cr[i]);
        *value = v->U > 0.0 ? dot / v->U : 0.0;
        return 0;
    }
    case VR_delta_r_actual: case VR_delta_s_actual: case VR_delta_b_actual: {
        const int ch = (int)(vr - VR_delta_r_actual);
        const veh_actuator *a = &I->params.act[ch];
        const int ideal = !(a->time_constant > 0.0) && !(a->rate_limit > 0.0);
        const double s = I->x[S_DR + ch];
        *value = (ideal || (a->max > 0.0 && fabs(s) > a->max)) ? 0.0 : dx[S_DR + ch];
        return 0;
    }
    default:
        return -1;
    }
}

/* ---- directional derivatives ------------------------------------------------------------ */

/* Relative step of the central differences. The RHS is smooth except where a velocity
 * crosses zero (|v|, v|v| terms, also inside the cross-flow integral), a fin reaches its
 * limit or a fin's flow reverses: within one step of such a kink the difference is off by
 * O(step * coefficient); elsewhere the truncation error is O(step^2) and the rounding error
 * O(eps / step). test_dirder measures agreement with a 4-point difference to 2.3e-7
 * relative at random states (absolute rounding about 1e-10 on cancelling force terms). */
#define DD_STEP 1e-6

/* What an unknown is: a state (its own derivative is the seed), a state derivative, or an
 * output computed from (x, inputs). */
typedef struct {
    int state;       /* >= 0: the unknown is this state variable */
    int der;         /* >= 0: the unknown is der(state der) */
    fmi2ValueReference vr;
} dd_unknown;

/* Values of the unknowns at (t, x, in). */
static void dd_eval(const fmu_instance *I, double t, const double x[VEH_NSTATE],
                    const vehicle_inputs *in0, const dd_unknown *u, size_t nu, int need_dx,
                    int need_out, int need_forces, double *val)
{
    vehicle_inputs in = *in0;
    in.t = t;
    double dx[VEH_NSTATE];
    vehicle_output_values o;
    vehicle_forces F;
    if (need_dx)
        vehicle_derivatives(&I->params, x, &in, dx);
    if (need_out)
        vehicle_outputs(&I->params, x, &in, &o);
    if (need_forces)
        vehicle_forces_eval(&I->params, x, &in, &F);
    double phi = 0, theta = 0, psi = 0;
    for (size_t k = 0; k < nu; k++) {
        const fmi2ValueReference vr = u[k].vr;
        if (u[k].der >= 0) {
            val[k] = dx[u[k].der];
        } else if (is_force_vr(vr)) {
            const unsigned row = (vr - FMU_VR_FORCE) / 6, dof = (vr - FMU_VR_FORCE) % 6;
            val[k] = row < VF_COUNT ? F.tau[row][dof] : F.total[dof];
        } else if (vr >= FMU_VR_THR_ACTUAL && vr < FMU_VR_THR_ACTUAL + I->nthr) {
            const long j = I->thr_map[vr - FMU_VR_THR_ACTUAL];
            val[k] = (j >= 0 && j < I->params.nthrusters) ? o.thr_n[j] : 0.0;
        } else {
            switch (vr) {
            case VR_phi: case VR_theta: case VR_psi:
                vehicle_state_euler(x, &phi, &theta, &psi);
                val[k] = vr == VR_phi ? phi : vr == VR_theta ? theta : psi;
                break;
            case VR_U: val[k] = o.U; break;
            case VR_delta_r_actual: val[k] = o.delta[FIN_RUDDER]; break;
            case VR_delta_s_actual: val[k] = o.delta[FIN_STERN]; break;
            case VR_delta_b_actual: val[k] = o.delta[FIN_BOW]; break;
            case VR_n_actual: val[k] = o.n; break;
            case VR_wave_elevation: val[k] = o.zeta; break;
            case VR_submerged_fraction: val[k] = o.wet; break;
            case VR_draft: val[k] = o.draft; break;
            default: val[k] = NAN; break;
            }
        }
    }
}

int fmu_directional_derivative(fmu_instance *I, const fmi2ValueReference unknown[], size_t nu,
                               const fmi2ValueReference known[], size_t nk, const double dv_known[],
                               double dv_unknown[], char *err, size_t errlen)
{
    /* the seed split into states and input values */
    double dxs[VEH_NSTATE] = {0}, du[KI_COUNT] = {0};
    for (size_t j = 0; j < nk; j++) {
        const fmi2ValueReference vr = known[j];
        const int s = fmu_state_index(vr);
        int ki = -1;
        if (vr >= VR_delta_r && vr <= VR_current_down)
            ki = KI_DELTA_R + (int)(vr - VR_delta_r);
        else if (vr >= FMU_VR_THRUSTER && vr < FMU_VR_THRUSTER + I->nthr)
            ki = KI_THR0 + (int)(vr - FMU_VR_THRUSTER);
        if (s < 0 && ki < 0) {
            const fmic_var *d = fmu_varlist_find(&I->vars, FMIC_REAL, vr);
            snprintf(err, errlen, "known %u (%s) is neither a Real input nor a continuous state",
                     vr, d ? d->name : "unknown value reference");
            return -1;
        }
        if (!isfinite(dv_known[j])) {
            snprintf(err, errlen, "dvKnown[%zu] is not finite", j);
            return -1;
        }
        if (s >= 0)
            dxs[s] += dv_known[j];
        else
            du[ki] += dv_known[j];
    }
    _Static_assert(VR_current_down - VR_delta_r == KI_CUR_D - KI_DELTA_R, "input order");
    dd_unknown stack[64], *u = nu <= 64 ? stack : calloc(nu, sizeof *u);
    double vstack[128], *vp = nu <= 64 ? vstack : calloc(2 * nu, sizeof *vp);
    if (!u || !vp) {
        if (u != stack) free(u);
        if (vp != vstack) free(vp);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int need_dx = 0, need_out = 0, need_forces = 0, rc = 0;
    for (size_t k = 0; k < nu && rc == 0; k++) {
        const fmi2ValueReference vr = unknown[k];
        const fmic_var *d = fmu_varlist_find(&I->vars, FMIC_REAL, vr);
        u[k] = (dd_unknown){fmu_state_index(vr), -1, vr};
        if (d && d->derivative) {
            u[k].der = (int)(vr - FMU_VR_DER);
            need_dx = 1;
        } else if (d && d->causality == FMIC_OUTPUT && u[k].state < 0) {
            need_forces |= is_force_vr(vr);
            need_out |= !is_force_vr(vr);
        } else if (!d || u[k].state < 0) {
            snprintf(err, errlen, "unknown %u (%s) is neither a Real output nor a state derivative",
                     vr, d ? d->name : "unknown value reference");
            rc = -1;
        }
    }
    if (rc == 0) {
        /* one central difference along the whole seed, its step scaled so that no
           component moves by more than DD_STEP relative to max(|value|, 1) */
        double u0[KI_COUNT], nu_max = 0.0;
        input_values(I, u0);
        for (int i = 0; i < VEH_NSTATE; i++)
            nu_max = fmax(nu_max, fabs(dxs[i]) / fmax(fabs(I->x[i]), 1.0));
        for (int i = 0; i < KI_COUNT; i++)
            nu_max = fmax(nu_max, fabs(du[i]) / fmax(fabs(u0[i]), 1.0));
        double *vplus = vp, *vminus = vp + nu;
        if (nu_max > 0.0) {
            const double h = DD_STEP / nu_max;
            double xp[VEH_NSTATE], xm[VEH_NSTATE], up[KI_COUNT], um[KI_COUNT];
            for (int i = 0; i < VEH_NSTATE; i++) {
                xp[i] = I->x[i] + h * dxs[i];
                xm[i] = I->x[i] - h * dxs[i];
            }
            for (int i = 0; i < KI_COUNT; i++) {
                up[i] = u0[i] + h * du[i];
                um[i] = u0[i] - h * du[i];
            }
            vehicle_inputs inp, inm;
            inputs_from(I, up, 0, &inp);
            inputs_from(I, um, 0, &inm);
            dd_eval(I, I->t, xp, &inp, u, nu, need_dx, need_out, need_forces, vplus);
            dd_eval(I, I->t, xm, &inm, u, nu, need_dx, need_out, need_forces, vminus);
            for (size_t k = 0; k < nu; k++)
                dv_unknown[k] = u[k].state >= 0 ? dxs[u[k].state]
                                                : (vplus[k] - vminus[k]) / (2.0 * h);
        } else {
            for (size_t k = 0; k < nu; k++)
                dv_unknown[k] = 0.0;
        }
        for (size_t k = 0; k < nu && rc == 0; k++)
            if (!isfinite(dv_unknown[k])) {
                snprintf(err, errlen, "the derivative of %u is not finite at this point",
                         unknown[k]);
                rc = -1;
            }
    }
    if (u != stack) free(u);
    if (vp != vstack) free(vp);
    return rc;
}
