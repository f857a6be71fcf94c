/* Internal interface between vehicle.c (assembly) and the force-family modules.
 * Each function ADDS its generalized force (body axes, about the origin) to tau[6]. */
#ifndef AUV_FORCES_H
#define AUV_FORCES_H

#include "vehicle.h"

/* Adds a force F (body axes) acting at the body point r: F itself and its moment r x F
 * about the origin (fins, thrusters). */
static inline void forces_add_at(double tau[6], const double r[3], const double F[3])
{
    tau[0] += F[0];
    tau[1] += F[1];
    tau[2] += F[2];
    tau[3] += r[1] * F[2] - r[2] * F[1];
    tau[4] += r[2] * F[0] - r[0] * F[2];
    tau[5] += r[0] * F[1] - r[1] * F[0];
}

/* kinematics.c: quaternion algebra and the per-call context */
void kin_quat_normalise(const double q_in[4], double q[4]);
void kin_rotation(const double q[4], double R[3][3]);            /* body -> NED */
void kin_quat_to_euler(const double q[4], double *phi, double *theta, double *psi);
void kin_euler_to_quat(double phi, double theta, double psi, double q[4]);
/* dq/dt for body rates w, with a gentle pull back to |q| = 1 */
void kin_quat_rate(const double q[4], const double w[3], double dq[4]);
void kin_context(const vehicle_params *p, const double x[VEH_NSTATE],
                 const vehicle_inputs *in, veh_ctx *c);

/* rigid_body.c */
void rigid_body_mass_matrix(const vehicle_params *p, double M[6][6]);
void rigid_body_coriolis(const vehicle_params *p, const veh_ctx *c, double tau[6]);
/* hydrostatics.c */
void hydrostatics_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
/* added_mass.c: Kirchhoff F_I2(nu_r) plus the current term -M_A [w x v_c_b; 0] */
void added_mass_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
/* damping_terms.c: every table term, each into the row of its family: tau[family][dof] */
void term_table_forces(const vehicle_params *p, const veh_ctx *c, double tau[VF_COUNT][6]);
/* wave_forces.c: Froude-Krylov and the added-mass reaction M_A [a_f; 0] (when added mass
 * is on) from the wave kinematics kin_context() put into c; nothing when c holds none */
void wave_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
/* crossflow.c */
int crossflow_prepare(veh_crossflow *cf, char *err, size_t errlen);
void crossflow_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
int crossflow_sections(const veh_crossflow *cf, int ng, double x[], double w[], double h[],
                       double b[]);
/* hydrostatics.c: the free-surface hull (vehicle_prepare) and the immersion of one call
   (kin_context); the draft of the outputs */
int hydrostatics_prepare(vehicle_params *p, char *err, size_t errlen);
void surface_context(const vehicle_params *p, const double x[VEH_NSTATE], veh_ctx *c);
double surface_draft(const vehicle_params *p, const double x[VEH_NSTATE], const veh_ctx *c);
/* propulsion.c: main propeller, hull resistance; also computes the race correction eps */
double propulsion_race_eps(const vehicle_params *p, double u_r, double n);
void propulsion_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
/* thrusters.c */
void thrusters_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
/* fins.c: lift/drag-form fins, and the actuator dynamics of the three channels */
void fins_forces(const vehicle_params *p, const veh_ctx *c, double tau[6]);
void fins_actuator_rates(const vehicle_params *p, const double delta[FIN_NCHAN],
                         const double cmd[FIN_NCHAN], double ddelta[FIN_NCHAN]);
/* fins.c: deflection to use for channel ch: the clamped command for an ideal actuator
 * (time_constant == 0 and rate_limit == 0, whose state rate is 0), else the clamped state.
 * kin_context() fills c->delta[ch] with it. */
double fins_effective_delta(const vehicle_params *p, int ch, double state, double cmd);
/* The term-table part of one family's row (zeroed first), summed as term_table_forces sums
 * it: the same terms in the same order, and at the surface the same dry parts. */
void term_table_row(const vehicle_params *p, const veh_ctx *c, int family, double row[6]);
/* 1 when the factor f is a fin deflection (TF_DR .. TF_ABS_DB). */
int term_factor_is_deflection(int f);

#endif
