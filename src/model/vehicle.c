/* Assembly of the vehicle model: defaults, validation, the (constant) mass matrix and its
 * factors, the per-family force sum and the state derivative.
 *
 * Equation of motion (docs/model.md):  M dnu/dt = sum over enabled families of tau_family,
 * M = M_RB + M_A (M_A only when the added-mass family is on). Adding a family (e.g. waves):
 * give it a VF_ entry and a name below, compute any shared environment quantity once in
 * kin_context(), and add one guarded call in forces_core(). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "forces.h"
#include "waves.h"

static const char *const family_names[VF_COUNT] = {
    [VF_RIGID_BODY] = "rigid_body", [VF_HYDROSTATICS] = "hydrostatics",
    [VF_ADDED_MASS] = "added_mass", [VF_DAMPING] = "damping",
    [VF_CROSSFLOW] = "crossflow",   [VF_PROPULSION] = "propulsion",
    [VF_THRUSTERS] = "thrusters",   [VF_FINS] = "fins",
    [VF_WAVES] = "waves",
};

/* Name of a force family as used in FMI variable names; NULL when out of range. */
const char *vehicle_family_name(int family)
{
    return (family >= 0 && family < VF_COUNT) ? family_names[family] : NULL;
}

/* Neutral defaults: a loader fills in the vehicle; m = 0 on purpose so that an unfilled
 * struct fails vehicle_prepare() instead of simulating nonsense. */
void vehicle_params_init(vehicle_params *p)
{
    memset(p, 0, sizeof *p);
    p->g = 9.81;
    p->rho.n = 1;
    p->rho.value[0] = 1025.0;
    p->volume.n = 1;
    p->volume.value[0] = 0.0;
    p->crossflow.kind = CF_NONE;
    p->crossflow.law = CF_SINGLE_CD;
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p->act[ch].max = 0.4;
        p->act[ch].rate_limit = 0.0;
        p->act[ch].time_constant = 0.0;
    }
    p->sea = NULL;              /* calm water */
    p->wave_mode = WAVES_AT_CB;
    for (int f = 0; f < VF_COUNT; f++) p->enable[f] = 1;
    p->prepared = 0;
}

/* ---- small dense linear algebra (n <= 6, no allocation) ------------------------------- */

/* Cholesky test of a symmetric matrix: 1 if positive definite. */
static int is_pos_def(int n, const double *A /* n x n row-major */)
{
    double L[6][6] = {{0.0}};
    for (int j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= L[j][k] * L[j][k];
        if (!(d > 0.0) || !isfinite(d)) return 0;
        L[j][j] = sqrt(d);
        for (int i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (int k = 0; k < j; k++) s -= L[i][k] * L[j][k];
            L[i][j] = s / L[j][j];
        }
    }
    return 1;
}

/* LU with partial pivoting, in place; piv[k] is the row swapped into row k at step k. */
static int lu_factor6(double A[6][6], int piv[6])
{
    for (int k = 0; k < 6; k++) {
        int pr = k;
        for (int i = k + 1; i < 6; i++)
            if (fabs(A[i][k]) > fabs(A[pr][k])) pr = i;
        piv[k] = pr;
        if (A[pr][k] == 0.0) return -1;
        if (pr != k)
            for (int j = 0; j < 6; j++) {
                double t = A[k][j];
                A[k][j] = A[pr][j];
                A[pr][j] = t;
            }
        for (int i = k + 1; i < 6; i++) {
            A[i][k] /= A[k][k];
            for (int j = k + 1; j < 6; j++) A[i][j] -= A[i][k] * A[k][j];
        }
    }
    return 0;
}

static void lu_solve6(const double LU[6][6], const int piv[6], const double b[6], double x[6])
{
    for (int i = 0; i < 6; i++) x[i] = b[i];
    for (int k = 0; k < 6; k++) {
        double t = x[k];
        x[k] = x[piv[k]];
        x[piv[k]] = t;
    }
    for (int i = 1; i < 6; i++)
        for (int j = 0; j < i; j++) x[i] -= LU[i][j] * x[j];
    for (int i = 5; i >= 0; i--) {
        for (int j = i + 1; j < 6; j++) x[i] -= LU[i][j] * x[j];
        x[i] /= LU[i][i];
    }
}

/* ---- validation ------------------------------------------------------------------------ */

#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); return -1; } while (0)

static int check_profile(const veh_profile *t, const char *what, int allow_zero, char *err,
                         size_t errlen)
{
    if (t->n < 1 || t->n > VEH_MAX_PROFILE)
        FAIL("%s profile: %d rows (need 1..%d)", what, t->n, VEH_MAX_PROFILE);
    for (int i = 0; i < t->n; i++) {
        if (!isfinite(t->value[i]) || (allow_zero ? t->value[i] < 0.0 : !(t->value[i] > 0.0)))
            FAIL("%s profile: row %d value %g out of range", what, i, t->value[i]);
        if (t->n > 1 && !isfinite(t->z[i])) FAIL("%s profile: row %d depth not finite", what, i);
        if (i > 0 && !(t->z[i] > t->z[i - 1]))
            FAIL("%s profile: depths must be strictly ascending (row %d)", what, i);
    }
    return 0;
}

static int check_tables(const vehicle_params *p, char *err, size_t errlen)
{
    if (p->nterms < 0 || p->nterms > VEH_MAX_TERMS)
        FAIL("nterms %d out of range 0..%d", p->nterms, VEH_MAX_TERMS);
    for (int i = 0; i < p->nterms; i++) {
        const veh_term *t = &p->terms[i];
        if (t->dof > 5) FAIL("term %d: dof %d out of range", i, t->dof);
        if (t->family != VF_DAMPING && t->family != VF_FINS && t->family != VF_PROPULSION)
            FAIL("term %d: family %d is not damping, fins or propulsion", i, t->family);
        if (t->nfactors > VEH_MAX_TERM_FACTORS) FAIL("term %d: %d factors", i, t->nfactors);
        for (int k = 0; k < t->nfactors; k++)
            if (t->factor[k] >= TF_COUNT) FAIL("term %d: factor %d unknown", i, t->factor[k]);
        if (!isfinite(t->coeff)) FAIL("term %d: coefficient not finite", i);
    }
    if (p->nthrusters < 0 || p->nthrusters > VEH_MAX_THRUSTERS)
        FAIL("nthrusters %d out of range 0..%d", p->nthrusters, VEH_MAX_THRUSTERS);
    if (p->nfins < 0 || p->nfins > VEH_MAX_FINS)
        FAIL("nfins %d out of range 0..%d", p->nfins, VEH_MAX_FINS);
    for (int i = 0; i < p->nfins; i++)
        if (p->fins[i].channel < 0 || p->fins[i].channel >= FIN_NCHAN)
            FAIL("fin %d: channel %d out of range", i, p->fins[i].channel);
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        if (!(p->act[ch].max >= 0.0) || !(p->act[ch].rate_limit >= 0.0) ||
            !(p->act[ch].time_constant >= 0.0))
            FAIL("actuator %d: max, rate limit and time constant must be >= 0", ch);
    if (p->crossflow.kind != CF_NONE && p->crossflow.kind != CF_TABLE &&
        p->crossflow.kind != CF_MYRING)
        FAIL("crossflow kind %d unknown", p->crossflow.kind);
    return 0;
}

/* The along-hull option integrates over the cross-flow nodes, so it needs a hull; a sea
 * built for another g would not satisfy the dispersion relation of this vehicle's gravity. */
static int check_waves(const vehicle_params *p, char *err, size_t errlen)
{
    if (p->wave_mode != WAVES_AT_CB && p->wave_mode != WAVES_ALONG_HULL)
        FAIL("wave_mode %d unknown", p->wave_mode);
    if (p->wave_mode == WAVES_ALONG_HULL && p->crossflow.kind == CF_NONE)
        FAIL("wave_mode along-hull needs a cross-flow hull description (kind none)");
    if (sea_active(p->sea) && !(fabs(p->sea->g - p->g) <= 1e-12 * p->g))
        FAIL("sea state built with g = %.17g, vehicle has g = %.17g", p->sea->g, p->g);
    return 0;
}

/* Validates p and derives M, its LU factors and the cross-flow quadrature. */
int vehicle_prepare(vehicle_params *p, char *err, size_t errlen)
{
    p->prepared = 0;
    if (err && errlen) err[0] = '\0';
    if (!(p->m > 0.0) || !isfinite(p->m)) FAIL("mass m = %g must be > 0", p->m);
    if (!(p->g >= 0.0) || !isfinite(p->g)) FAIL("gravity g = %g must be >= 0", p->g);
    for (int i = 0; i < 3; i++)
        if (!isfinite(p->rG[i]) || !isfinite(p->rB[i])) FAIL("rG/rB not finite");

    const double I[9] = {p->Ixx, -p->Ixy, -p->Ixz, -p->Ixy, p->Iyy, -p->Iyz,
                         -p->Ixz, -p->Iyz, p->Izz};
    if (!is_pos_def(3, I))
        FAIL("inertia tensor (Ixx %g Iyy %g Izz %g Ixy %g Ixz %g Iyz %g) is not positive "
             "definite", p->Ixx, p->Iyy, p->Izz, p->Ixy, p->Ixz, p->Iyz);

    double amax = 0.0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            if (!isfinite(p->MA[i][j])) FAIL("M_A[%d][%d] not finite", i + 1, j + 1);
            if (fabs(p->MA[i][j]) > amax) amax = fabs(p->MA[i][j]);
        }
    for (int i = 0; i < 6; i++)
        for (int j = i + 1; j < 6; j++) {
            double a = p->MA[i][j], b = p->MA[j][i];
            if (fabs(a - b) > 1e-9 * (fabs(a) + fabs(b)) + 1e-12 * amax)
                FAIL("M_A is not symmetric: M_A[%d][%d] = %g, M_A[%d][%d] = %g", i + 1, j + 1,
                     a, j + 1, i + 1, b);
        }

    if (check_profile(&p->rho, "density", 0, err, errlen)) return -1;
    if (check_profile(&p->volume, "volume", 1, err, errlen)) return -1;
    if (check_tables(p, err, errlen)) return -1;

    rigid_body_mass_matrix(p, p->M);
    if (p->enable[VF_ADDED_MASS])
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) p->M[i][j] += p->MA[i][j];
    if (!is_pos_def(6, &p->M[0][0]))
        FAIL("mass matrix M_RB%s is not positive definite",
             p->enable[VF_ADDED_MASS] ? " + M_A" : "");
    memcpy(p->M_lu, p->M, sizeof p->M);
    if (lu_factor6(p->M_lu, p->M_piv)) FAIL("mass matrix is singular");

    if (p->crossflow.kind != CF_NONE && crossflow_prepare(&p->crossflow, err, errlen))
        return -1;
    if (hydrostatics_prepare(p, err, errlen)) return -1;
    if (check_waves(p, err, errlen)) return -1;
    p->fin_factors_in_fins_only = 1;
    for (int i = 0; i < p->nterms; i++)
        for (int k = 0; k < p->terms[i].nfactors; k++)
            if (p->terms[i].family != VF_FINS && term_factor_is_deflection(p->terms[i].factor[k]))
                p->fin_factors_in_fins_only = 0;
    p->prepared = 1;
    return 0;
}

/* ---- the right-hand side --------------------------------------------------------------- */

/* One context, every enabled family into its own row, then M^-1 of the sum. */
static void forces_core(const vehicle_params *p, const double x[VEH_NSTATE],
                        const vehicle_inputs *in, veh_ctx *c, vehicle_forces *out)
{
    memset(out, 0, sizeof *out);
    kin_context(p, x, in, c);
    const int *on = p->enable;

    if (on[VF_RIGID_BODY]) rigid_body_coriolis(p, c, out->tau[VF_RIGID_BODY]);
    if (on[VF_HYDROSTATICS]) hydrostatics_forces(p, c, out->tau[VF_HYDROSTATICS]);
    if (on[VF_ADDED_MASS]) added_mass_forces(p, c, out->tau[VF_ADDED_MASS]);

    /* damping, coefficient-form fins and race terms, each in its row (disabled rows skipped;
       the rows are still 0 here, and the later families add to them) */
    if (p->nterms > 0) term_table_forces(p, c, out->tau);
    if (on[VF_CROSSFLOW] && p->crossflow.kind != CF_NONE)
        crossflow_forces(p, c, out->tau[VF_CROSSFLOW]);
    if (on[VF_PROPULSION]) propulsion_forces(p, c, out->tau[VF_PROPULSION]); /* + hull drag */
    if (on[VF_THRUSTERS] && p->nthrusters > 0) thrusters_forces(p, c, out->tau[VF_THRUSTERS]);
    if (on[VF_FINS] && p->nfins > 0) fins_forces(p, c, out->tau[VF_FINS]);
    if (on[VF_WAVES] && sea_active(p->sea)) wave_forces(p, c, out->tau[VF_WAVES]);

    for (int f = 0; f < VF_COUNT; f++)
        for (int k = 0; k < 6; k++) out->total[k] += out->tau[f][k];
    lu_solve6(p->M_lu, p->M_piv, out->total, out->nu_dot);
}

/* Force breakdown of a state (same physics as vehicle_derivatives). */
void vehicle_forces_eval(const vehicle_params *p, const double x[VEH_NSTATE],
                         const vehicle_inputs *in, vehicle_forces *out)
{
    veh_ctx c;
    if (!p->prepared) {
        memset(out, 0, sizeof *out);
        for (int k = 0; k < 6; k++) out->nu_dot[k] = NAN;
        return;
    }
    forces_core(p, x, in, &c, out);
}

/* dx from the context and forces of x. */
static void derivatives_of(const vehicle_params *p, const double x[VEH_NSTATE], const veh_ctx *c,
                           const vehicle_forces *f, double dx[VEH_NSTATE])
{
    /* position of the origin moves with the ABSOLUTE velocity */
    for (int i = 0; i < 3; i++)
        dx[S_X + i] = c->R[i][0] * c->nu[0] + c->R[i][1] * c->nu[1] + c->R[i][2] * c->nu[2];
    kin_quat_rate(x + S_Q0, c->nu + 3, dx + S_Q0); /* raw q, so the norm pull sees |q| */
    for (int i = 0; i < 6; i++) dx[S_U + i] = f->nu_dot[i];
    fins_actuator_rates(p, x + S_DR, c->in->delta_cmd, dx + S_DR);
}

/* dx = f(p, x, in). An unprepared p yields NaN so that the solver stops at once. */
void vehicle_derivatives(const vehicle_params *p, const double x[VEH_NSTATE],
                         const vehicle_inputs *in, double dx[VEH_NSTATE])
{
    if (!p->prepared) {
        for (int i = 0; i < VEH_NSTATE; i++) dx[i] = NAN;
        return;
    }
    veh_ctx c;
    vehicle_forces f;
    forces_core(p, x, in, &c, &f);
    derivatives_of(p, x, &c, &f, dx);
}

/* 1 when a and b differ at most in their fin commands (bit for bit: -0 and +0 differ). */
static int only_fin_commands_differ(const vehicle_inputs *a, const vehicle_inputs *b)
{
    return memcmp(&a->n, &b->n, sizeof a->n) == 0 && memcmp(&a->t, &b->t, sizeof a->t) == 0 &&
           memcmp(a->thr_n, b->thr_n, sizeof a->thr_n) == 0 &&
           memcmp(a->current_ned, b->current_ned, sizeof a->current_ned) == 0;
}

void vehicle_derivatives_pair(const vehicle_params *p, const double x[VEH_NSTATE],
                              const vehicle_inputs *a, const vehicle_inputs *b,
                              double fa[VEH_NSTATE], double fb[VEH_NSTATE])
{
    if (!p->prepared || !only_fin_commands_differ(a, b)) {
        vehicle_derivatives(p, x, a, fa);
        vehicle_derivatives(p, x, b, fb);
        return;
    }
    veh_ctx c;
    vehicle_forces f;
    forces_core(p, x, a, &c, &f);
    derivatives_of(p, x, &c, &f, fa);
    /* the context of b: kin_context's with b's deflections (the rest reads no command) */
    c.in = b;
    int moved = 0;
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        const double d = fins_effective_delta(p, ch, x[S_DR + ch], b->delta_cmd[ch]);
        moved |= memcmp(&d, &c.delta[ch], sizeof d) != 0;
        c.delta[ch] = d;
        c.factor[TF_DR + ch] = d;
        c.factor[TF_ABS_DR + ch] = fabs(d);
    }
    if (moved && !p->fin_factors_in_fins_only) {
        vehicle_derivatives(p, x, b, fb);
        return;
    }
    if (moved) {
        /* the fins' row as forces_core builds it: table terms, then the lift/drag fins */
        double *row = f.tau[VF_FINS];
        if (p->nterms > 0) term_table_row(p, &c, VF_FINS, row);
        else for (int k = 0; k < 6; k++) row[k] = 0.0;
        if (p->enable[VF_FINS] && p->nfins > 0) fins_forces(p, &c, row);
        for (int k = 0; k < 6; k++) f.total[k] = 0.0;
        for (int fam = 0; fam < VF_COUNT; fam++)
            for (int k = 0; k < 6; k++) f.total[k] += f.tau[fam][k];
        lu_solve6(p->M_lu, p->M_piv, f.total, f.nu_dot);
    }
    derivatives_of(p, x, &c, &f, fb);
}

/* Elevation above the CB's (x, y): the same point and sum as the context's zeta, without
 * the kinematics (the FMU's wave_elevation output). */
double vehicle_wave_elevation(const vehicle_params *p, const double x[VEH_NSTATE], double t)
{
    if (!p->enable[VF_WAVES] || !sea_active(p->sea)) return 0.0;
    double q[4], R[3][3], pc[2];
    kin_quat_normalise(x + S_Q0, q);
    kin_rotation(q, R);
    for (int i = 0; i < 2; i++)
        pc[i] = x[S_X + i] + R[i][0] * p->rB[0] + R[i][1] * p->rB[1] + R[i][2] * p->rB[2];
    return sea_elevation(p->sea, pc[0], pc[1], t);
}

/* The output quantities of a context (the unprepared case is the callers'). */
static void outputs_from_context(const vehicle_params *p, const double x[VEH_NSTATE],
                                 const veh_ctx *c, vehicle_output_values *out)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 3; i++) {
        out->v_rel[i] = c->nu_r[i];
        out->v_water[i] = c->vc_b[i];
    }
    /* hypot: a finite velocity beyond 1e154 m/s (a restored absurd state) must not give U = inf */
    out->U = hypot(hypot(c->nu_r[0], c->nu_r[1]), c->nu_r[2]);
    for (int ch = 0; ch < FIN_NCHAN; ch++) out->delta[ch] = c->delta[ch];
    out->n = c->n;
    for (int j = 0; j < p->nthrusters && j < VEH_MAX_THRUSTERS; j++) {
        const double lim = p->thr[j].n_max, n = c->in->thr_n[j]; /* as thrusters.c limits it */
        out->thr_n[j] = lim > 0.0 ? fmax(-lim, fmin(lim, n)) : n;
    }
    out->zeta = c->zeta;
    out->wet = c->wet;
    out->draft = surface_draft(p, x, c);
}

static void outputs_unprepared(vehicle_output_values *out)
{
    memset(out, 0, sizeof *out);
    out->U = out->n = out->zeta = out->wet = out->draft = NAN;
    for (int i = 0; i < 3; i++) out->v_rel[i] = out->v_water[i] = NAN;
    for (int ch = 0; ch < FIN_NCHAN; ch++) out->delta[ch] = NAN;
    for (int j = 0; j < VEH_MAX_THRUSTERS; j++) out->thr_n[j] = NAN;
}

/* Output quantities from the RHS's own context, so plots show what the model uses. */
void vehicle_outputs(const vehicle_params *p, const double x[VEH_NSTATE],
                     const vehicle_inputs *in, vehicle_output_values *out)
{
    if (!p->prepared) {
        outputs_unprepared(out);
        return;
    }
    veh_ctx c;
    kin_context(p, x, in, &c);
    outputs_from_context(p, x, &c, out);
}

/* vehicle_forces_eval and vehicle_outputs of one state from one context (the FMU's outputs
 * at every communication point: the context is a fifth of an evaluation). */
void vehicle_evaluate(const vehicle_params *p, const double x[VEH_NSTATE],
                      const vehicle_inputs *in, vehicle_forces *F, vehicle_output_values *out)
{
    if (!p->prepared) {
        vehicle_forces_eval(p, x, in, F);
        outputs_unprepared(out);
        return;
    }
    veh_ctx c;
    forces_core(p, x, in, &c, F);
    outputs_from_context(p, x, &c, out);
}

/* Fills a state from position, zyx Euler angles and body velocities; fins at zero. */
void vehicle_state_from_euler(double x[VEH_NSTATE], const double pos[3], double phi,
                              double theta, double psi, const double nu[6])
{
    for (int i = 0; i < VEH_NSTATE; i++) x[i] = 0.0;
    for (int i = 0; i < 3; i++) x[S_X + i] = pos ? pos[i] : 0.0;
    kin_euler_to_quat(phi, theta, psi, x + S_Q0);
    for (int i = 0; i < 6; i++) x[S_U + i] = nu ? nu[i] : 0.0;
}

/* zyx Euler angles of the state's attitude (output only; the state stays a quaternion). */
void vehicle_state_euler(const double x[VEH_NSTATE], double *phi, double *theta, double *psi)
{
    kin_quat_to_euler(x + S_Q0, phi, theta, psi);
}
