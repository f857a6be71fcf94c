/* The vehicle FMU between its variable values and the sim (src/sim): coefficient sets,
 * parameters, trim and initial state, the inputs by value reference, the output values and
 * their derivatives, the directional derivatives. The framework's callbacks are in
 * instance.c, cosim.c, modex.c and fmu_state.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_identity.h"
#include "fmu_instance.h"
#include "port.h"

coeffset *fmu_load_coeffset(fmu_instance *I, const char *file, char *err, size_t errlen)
{
    if (!file || !file[0]) {
        coeffset *cs = coeffset_clone(I->cs_pkg);
        if (!cs)
            snprintf(err, errlen, "out of memory copying the packaged coefficient set");
        return cs;
    }
    char path[PATH_MAX + FMU_STRING_MAX], xsd[PATH_MAX + 32];
    if (port_path_is_absolute(file))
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
    I->host_gen++;
    fmu_values_defaults(&I->vals, &I->pkg_params);
    memset(I->host_set, 0, sizeof I->host_set);
    memcpy(I->enable, I->enable_default, sizeof I->enable);
    memset(I->thr_n, 0, sizeof I->thr_n);
    memset(&I->sim.forces, 0, sizeof I->sim.forces);
    I->sim.eval_at_step = 0; /* until a host reads an output of the force evaluation */
    memset(I->coef_set, 0, I->ncoef ? I->ncoef : 1);
    I->coef_gen++;
    memset(I->sim.clamped, 0, sizeof I->sim.clamped);
    memset(I->sim.x, 0, sizeof I->sim.x);
    I->t_start = I->sim.t = I->sim.last_successful_time = 0.0;
    I->t_stop = 0.0;
    I->clock_offset = 0.0;
    I->stop_defined = 0;
    I->tolerance = 0.0;
    I->tolerance_defined = 0;
    I->sim.restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    I->init_dirty = 1;
    coeffset *cs = fmu_load_coeffset(I, "", err, errlen);
    if (!cs)
        return -1;
    return fmu_adopt_coeffset(I, cs, err, errlen);
}

int fmu_build_params(fmu_instance *I, char *err, size_t errlen)
{
    vehicle_params p;
    char e[512];
    if (coeffset_to_params(I->cs_work, &p, e, sizeof e) != 0) {
        snprintf(err, errlen, "coefficient set: %s", e);
        return -1;
    }
    const fmu_values *v = &I->vals;
    vsim_settings st;
    for (int f = 0; f < VF_COUNT; f++)
        st.enable[f] = I->enable[f];
    st.fin_time_constant = v->fin_time_constant;
    st.fin_rate_limit = v->fin_rate_limit;
    st.fin_max = v->fin_max;
    st.wave_spectrum = v->wave_spectrum;
    st.wave_Hs = v->wave_Hs;
    st.wave_Tp = v->wave_Tp;
    st.wave_gamma = v->wave_gamma;
    st.wave_direction = v->wave_direction;
    st.wave_spreading = v->wave_spreading;
    st.water_depth = v->water_depth;
    st.wave_components = v->wave_components;
    st.wave_seed = v->wave_seed;
    st.wave_mode = v->wave_mode;
    return vsim_build(&I->sim, &p, &st, err, errlen);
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

/* The model's inputs from input values u: the limits applied, logged (once per excursion)
 * when log is set, silently otherwise (perturbed evaluations). */
static void inputs_from(fmu_instance *I, const double u[KI_COUNT], int log, vehicle_inputs *in)
{
    vehicle_inputs cmd;
    const char *thr_name[VEH_MAX_THRUSTERS];
    memset(&cmd, 0, sizeof cmd);
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        cmd.delta_cmd[ch] = u[KI_DELTA_R + ch];
    cmd.n = u[KI_N];
    /* the packaged set's thrusters are the FMU's inputs; the model's are the working set's */
    for (size_t t = 0; t < I->nthr && t < VEH_MAX_THRUSTERS; t++) {
        const long j = I->thr_map[t];
        if (j < 0 || j >= I->sim.params.nthrusters)
            continue;
        cmd.thr_n[j] = u[KI_THR0 + t];
        thr_name[j] = coeffset_thruster_name(I->cs_pkg, t);
    }
    cmd.current_ned[0] = u[KI_CUR_N];
    cmd.current_ned[1] = u[KI_CUR_E];
    cmd.current_ned[2] = u[KI_CUR_D];
    vsim_limit_inputs(&I->sim, &cmd, thr_name, log, in);
}

void fmu_update_inputs(fmu_instance *I)
{
    double u[KI_COUNT];
    input_values(I, u);
    inputs_from(I, u, 1, &I->sim.in);
}

/* The model's inputs at time t (the sea is time-dependent; everything else is held). */
static vehicle_inputs inputs_at(const fmu_instance *I, double t)
{
    vehicle_inputs in = I->sim.in;
    in.t = t;
    return in;
}

/* 1 when the waves act on the vehicle (the RHS then depends on time). */
static int waves_on(const fmu_instance *I)
{
    return I->sim.params.enable[VF_WAVES] && sea_active(I->sim.params.sea);
}

int fmu_compute_outputs(fmu_instance *I)
{
    const int rc = vsim_update_outputs(&I->sim); /* it checks every value an output copies */
    fmu_copy_outputs(I);
    return rc;
}

void fmu_copy_outputs(fmu_instance *I)
{
    fmu_values *v = &I->vals;
    const double *x = I->sim.x;
    const vehicle_output_values o = I->sim.out;
    v->x = x[S_X];
    v->y = x[S_Y];
    v->z = x[S_Z];
    v->phi = I->sim.euler[0];
    v->theta = I->sim.euler[1];
    v->psi = I->sim.euler[2];
    v->u = x[S_U];
    v->v = x[S_V];
    v->w = x[S_W];
    v->p = x[S_P];
    v->q = x[S_Q];
    v->r = x[S_R];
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
        I->thr_actual[t] = (j >= 0 && j < I->sim.params.nthrusters) ? o.thr_n[j] : 0.0;
    }
}

int fmu_configure_solver(fmu_instance *I, char *err, size_t errlen)
{
    return vsim_configure(&I->sim, I->vals.rtol, I->vals.atol, I->vals.max_step,
                          I->stop_defined ? I->t_stop : INFINITY, err, errlen);
}

int fmu_prepare_initial(fmu_instance *I, char *err, size_t errlen)
{
    fmu_values *v = &I->vals;
    I->host_gen++; /* the calculated parameters, the inputs the trim stands in for */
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
        vehicle_params calm = I->sim.params;
        calm.sea = NULL;
        if (vehicle_trim(&calm, v->trim_speed, &I->sim.in, &tr, e, sizeof e) != 0) {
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
        vehicle_state_from_euler(I->sim.x, pos, phi, theta, psi + v->psi0, tr.x + S_U);
        for (int ch = 0; ch < FIN_NCHAN; ch++)
            I->sim.x[S_DR + ch] = tr.x[S_DR + ch];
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
        vehicle_state_from_euler(I->sim.x, pos, v->phi0, v->theta0, v->psi0, nu);
        for (int ch = 0; ch < FIN_NCHAN; ch++)  /* actuators start at rest at the command */
            I->sim.x[S_DR + ch] = I->sim.in.delta_cmd[ch];
    }
    for (int i = 0; i < VEH_NSTATE; i++)
        if (!isfinite(I->sim.x[i])) {
            snprintf(err, errlen, "initial state component %d is not finite", i);
            return -1;
        }
    I->sim.t = I->sim.last_successful_time = I->t_start;
    (void)fmu_compute_outputs(I);
    I->init_dirty = 0;
    I->sim.restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    return 0;
}

void fmu_derivatives(const fmu_instance *I, double dx[VEH_NSTATE])
{
    vsim_derivatives(&I->sim, I->sim.t, I->sim.x, dx);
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
        vehicle_forces_eval(&I->sim.params, x, &in, &F);
        const unsigned row = (vr - FMU_VR_FORCE) / 6, dof = (vr - FMU_VR_FORCE) % 6;
        return row < VF_COUNT ? F.tau[row][dof] : F.total[dof];
    }
    vehicle_output_values o;
    vehicle_outputs(&I->sim.params, x, &in, &o);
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
        xp[i] = I->sim.x[i] + h * dx[i];
        xm[i] = I->sim.x[i] - h * dx[i];
    }
    return (output_at(I, xp, I->sim.t + h, vr) - output_at(I, xm, I->sim.t - h, vr)) / (2 * h);
}

/* fmu_output_derivative maps value references to state indices by offset */
_Static_assert(VR_r - VR_u == S_R - S_U, "u..r outputs follow the state layout");
_Static_assert(VR_delta_b_actual - VR_delta_r_actual == FIN_BOW - FIN_RUDDER &&
               VR_delta_s_actual - VR_delta_r_actual == FIN_STERN - FIN_RUDDER,
               "fin outputs follow the channel order");

int fmu_output_derivative(fmu_instance *I, fmi2ValueReference vr, double *value)
{
    double dx[VEH_NSTATE];
    const vehicle_inputs in = inputs_at(I, I->sim.t);
    vehicle_derivatives(&I->sim.params, I->sim.x, &in, dx);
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
        vehicle_outputs(&I->sim.params, I->sim.x, &in, &o);
        const double *vrel = o.v_rel, *vcb = o.v_water;
        const double *om = I->sim.x + S_P;
        const double cr[3] = {om[1] * vcb[2] - om[2] * vcb[1], om[2] * vcb[0] - om[0] * vcb[2],
                              om[0] * vcb[1] - om[1] * vcb[0]};
        double dot = 0.0;
        for (int i = 0; i < 3; i++)
            dot += vrel[i] * (dx[S_U + i] + cr[i]);
        *value = o.U > 0.0 ? dot / o.U : 0.0;
        return 0;
    }
    case VR_delta_r_actual: case VR_delta_s_actual: case VR_delta_b_actual: {
        const int ch = (int)(vr - VR_delta_r_actual);
        const veh_actuator *a = &I->sim.params.act[ch];
        const int ideal = !(a->time_constant > 0.0) && !(a->rate_limit > 0.0);
        const double s = I->sim.x[S_DR + ch];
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
        vehicle_derivatives(&I->sim.params, x, &in, dx);
    if (need_out)
        vehicle_outputs(&I->sim.params, x, &in, &o);
    if (need_forces)
        vehicle_forces_eval(&I->sim.params, x, &in, &F);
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
            val[k] = (j >= 0 && j < I->sim.params.nthrusters) ? o.thr_n[j] : 0.0;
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
            nu_max = fmax(nu_max, fabs(dxs[i]) / fmax(fabs(I->sim.x[i]), 1.0));
        for (int i = 0; i < KI_COUNT; i++)
            nu_max = fmax(nu_max, fabs(du[i]) / fmax(fabs(u0[i]), 1.0));
        double *vplus = vp, *vminus = vp + nu;
        if (nu_max > 0.0) {
            const double h = DD_STEP / nu_max;
            double xp[VEH_NSTATE], xm[VEH_NSTATE], up[KI_COUNT], um[KI_COUNT];
            for (int i = 0; i < VEH_NSTATE; i++) {
                xp[i] = I->sim.x[i] + h * dxs[i];
                xm[i] = I->sim.x[i] - h * dxs[i];
            }
            for (int i = 0; i < KI_COUNT; i++) {
                up[i] = u0[i] + h * du[i];
                um[i] = u0[i] - h * du[i];
            }
            vehicle_inputs inp, inm;
            inputs_from(I, up, 0, &inp);
            inputs_from(I, um, 0, &inm);
            dd_eval(I, I->sim.t, xp, &inp, u, nu, need_dx, need_out, need_forces, vplus);
            dd_eval(I, I->sim.t, xm, &inm, u, nu, need_dx, need_out, need_forces, vminus);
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
