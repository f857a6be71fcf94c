/* Vehicle model: parameter, state and input structs and the single RHS entry point.
 * Pure C, SI units (m, s, kg, N, rad; propeller speeds in rev/s), no FMI, no CVODE, no XML.
 * Conventions: NED inertial frame, SNAME body axes (x fwd, y stbd, z down), see docs/model.md. */
#ifndef AUV_VEHICLE_H
#define AUV_VEHICLE_H

#include <stddef.h>

struct veh_sea_s; /* a built sea state, waves.h (vehicle.h need not include it) */

/* ---- state vector layout ------------------------------------------------------------ */
enum veh_state_index {
    S_X, S_Y, S_Z,                 /* NED position of the body origin, m */
    S_Q0, S_Q1, S_Q2, S_Q3,        /* unit quaternion body->NED, scalar first */
    S_U, S_V, S_W, S_P, S_Q, S_R,  /* body velocities (absolute, not relative to water) */
    S_DR, S_DS, S_DB,              /* actual fin deflections of the three channels, rad */
    VEH_NSTATE
};

/* Fin channels: one command each; a set maps each physical fin to a channel. */
enum veh_fin_channel { FIN_RUDDER, FIN_STERN, FIN_BOW, FIN_NCHAN };

/* Force families: each has an enable flag and a row in the breakdown. */
enum veh_family {
    VF_RIGID_BODY,   /* rigid-body Coriolis/centripetal -C_RB(nu) nu */
    VF_HYDROSTATICS, /* restoring force, eq. (8) */
    VF_ADDED_MASS,   /* Kirchhoff F_I2(nu_r) and the current term -M_A [w x v_c; 0] */
    VF_DAMPING,      /* term-table terms tagged damping, eq. (15) */
    VF_CROSSFLOW,    /* cross-flow drag integral, eq. (16) / (36a) */
    VF_PROPULSION,   /* main propeller, hull resistance, propeller-race terms, eqs. (17)-(23) */
    VF_THRUSTERS,    /* through-body thrusters */
    VF_FINS,         /* control fins: coefficient-form terms (24) + lift/drag fins (25)-(32) */
    VF_WAVES,        /* surface waves: Froude-Krylov + added-mass reaction to the fluid
                        acceleration (the wave velocity itself enters through nu_r). Kept
                        last so that the indices of the families before it do not change. */
    VF_COUNT
};

/* Where the wave kinematics are evaluated (vehicle_params.wave_mode). */
enum veh_wave_mode {
    WAVES_AT_CB,      /* at the centre of buoyancy: slender-body (Morison-type) limit */
    WAVES_ALONG_HULL  /* also at the cross-flow Gauss nodes: Froude-Krylov integrated along
                         the hull and the cross-flow drag with the station wave velocity
                         (needs a cross-flow hull description, kind != CF_NONE) */
};

/* Factors a damping/fin term may multiply; a term is coeff * product of factors. */
enum veh_factor {
    TF_U, TF_V, TF_W, TF_P, TF_Q, TF_R,                         /* relative body velocities */
    TF_ABS_U, TF_ABS_V, TF_ABS_W, TF_ABS_P, TF_ABS_Q, TF_ABS_R,
    TF_VW,        /* sqrt(v^2 + w^2) */
    TF_SPEED,     /* sqrt(u^2 + v^2 + w^2) */
    TF_DR, TF_DS, TF_DB,                                        /* actual fin deflections */
    TF_ABS_DR, TF_ABS_DS, TF_ABS_DB,
    TF_N, TF_ABS_N, /* main propeller speed, rev/s */
    TF_EPS,         /* propeller-race correction epsilon (NPS AUV II), 0 without a race model */
    TF_COUNT
};

#define VEH_MAX_TERM_FACTORS 6
#define VEH_MAX_TERMS        192
#define VEH_MAX_STATIONS     64   /* tabulated cross-flow stations */
#define VEH_MAX_GAUSS        32   /* Gauss-Legendre points of the cross-flow integral */
#define VEH_HULL_SECTIONS    64   /* hull sections of the free-surface hydrostatics */
#define VEH_MAX_THRUSTERS    8
#define VEH_MAX_FINS         8
#define VEH_MAX_PROFILE      32   /* depth-profile table rows */

/* One term of the data-driven force table. */
typedef struct {
    double coeff;                             /* SI coefficient (already dimensional) */
    unsigned char dof;                        /* 0..5 = X Y Z K M N */
    unsigned char family;                     /* VF_DAMPING, VF_FINS or VF_PROPULSION */
    unsigned char nfactors;
    unsigned char factor[VEH_MAX_TERM_FACTORS]; /* enum veh_factor */
} veh_term;

/* Depth profile: value(z) by linear interpolation in a table (n >= 1; constant if n == 1). */
typedef struct {
    int n;
    double z[VEH_MAX_PROFILE];
    double value[VEH_MAX_PROFILE];
} veh_profile;

enum veh_crossflow_kind { CF_NONE, CF_TABLE, CF_MYRING };
enum veh_crossflow_law { CF_SINGLE_CD /* eq. (16) */, CF_TWO_CD /* NPS eq. (36a) */ };

typedef struct {
    int kind;                 /* enum veh_crossflow_kind */
    int law;                  /* enum veh_crossflow_law */
    double cd;                /* eq. (16) */
    double cdy, cdz;          /* eq. (36a): h(x) with cdy, b(x) with cdz */
    int nstations;            /* CF_TABLE: x ascending, h and b at each x */
    double st_x[VEH_MAX_STATIONS], st_h[VEH_MAX_STATIONS], st_b[VEH_MAX_STATIONS];
    /* CF_MYRING (Myring 1976 profile; x_nose is the nose tip in body axes, hull along -x) */
    double my_a, my_a_offset, my_b, my_c, my_c_offset, my_n, my_theta, my_d, x_nose;
    int ngauss;               /* Gauss-Legendre points, 1..VEH_MAX_GAUSS */
    /* precomputed by vehicle_prepare(): nodes and weight*h, weight*b */
    double gx[VEH_MAX_GAUSS], gwh[VEH_MAX_GAUSS], gwb[VEH_MAX_GAUSS];
    double gws[VEH_MAX_GAUSS]; /* weight * section area (pi h b / 4): along-hull waves */
} veh_crossflow;

/* Hull sections for the hydrostatics at the free surface, derived by vehicle_prepare() from
 * the cross-flow hull description (n = 0 without one: constant buoyancy everywhere).
 * Elliptic sections (semi-axes ay horizontal, az vertical) on the axis (x, yc, zc); the
 * weights wv are the quadrature weight times the full section area, normalised to sum 1,
 * and x is shifted so that sum wv x = rB[0]: fully submerged, the strips give exactly the
 * set's volume and centre of buoyancy (the hull shape only says how it emerges). */
typedef struct {
    int n;
    double x[VEH_HULL_SECTIONS], wv[VEH_HULL_SECTIONS], ay[VEH_HULL_SECTIONS], az[VEH_HULL_SECTIONS];
    double yc, zc;            /* the hull axis in body axes: rB[1], rB[2] */
    double ay_cb, az_cb;      /* semi-axes of the section through the CB (interpolated) */
    double r_bound;           /* radius about the CB of a sphere holding hull, fins, propeller */
    double x_fwd, x_aft;      /* body x of the hull's ends (bow planes; propeller, tail fins) */
    double r_max;             /* largest section semi-axis: propeller and coefficient-form fin disc */
} veh_hull;

/* Main propeller, eqs. (17)-(23): T = T_nn n|n| + T_nU |n| U_A, U_A = (1-w) u_r. */
typedef struct {
    double T_nn, T_nU;        /* N/(rev/s)^2, N/((rev/s)(m/s)) */
    double Q_nn, Q_nU;        /* propeller torque, same form, N m */
    double hand;              /* sign of the hull reaction: K_hull = hand * Q  (e.g. -1) */
    double wake;              /* wake fraction w_f */
    double thrust_deduction;  /* t */
    double X_uu;              /* hull resistance coefficient X_u|u| (< 0), kg/m */
    double n_max;             /* |n| limit, rev/s (<= 0: none) */
    /* optional propeller-race correction (Healey): eps = -1 + sgn(n)/sgn(u) *
       (sqrt(Ct+1) - 1)/(sqrt(Ct1+1) - 1), Ct = ct_gain L^2 eta|eta| / 2, Ct1 = ct_gain L^2 / 2,
       eta = eta_gain n_rad / u */
    int race_model;
    double eta_gain, ct_gain, race_L;
} veh_propeller;

/* Through-body thruster: force T e at r, moment r x (T e). */
typedef struct {
    double r[3], e[3];        /* position (body axes) and unit axis */
    double T_nn, T_nU;        /* thrust law like the main propeller, U_A = e . v_r */
    double n_max;
} veh_thruster;

/* Fin in lift/drag form, eqs. (25)-(32) in vector form. */
typedef struct {
    int channel;              /* enum veh_fin_channel */
    double gain;              /* deflection of this fin = gain * channel deflection */
    double r[3];              /* centre of pressure, body axes */
    double axis[3];           /* unit axis the fin turns about (normal of its plane of action) */
    double area;              /* planform area, m^2 */
    double cl_alpha;          /* lift slope, 1/rad */
    double cd0;               /* zero-lift drag coefficient */
    double cd_k;              /* induced drag factor: C_D = cd0 + cd_k C_L^2 */
    double alpha_stall;       /* |alpha| beyond which C_L is held at its stall value, rad (<= 0: none) */
} veh_fin;

/* Fin actuator of one channel: limit, rate limit, first-order lag. */
typedef struct {
    double max;               /* |delta| limit, rad */
    double rate_limit;        /* rad/s, 0 = none */
    double time_constant;     /* s, 0 = ideal (deflection follows the command at once) */
} veh_actuator;

/* Everything the RHS needs. Built by the coefficient loader; vehicle_prepare() derives the rest. */
typedef struct {
    /* rigid body */
    double m, g;
    double rG[3];                     /* CG in body axes */
    double Ixx, Iyy, Izz, Ixy, Ixz, Iyz; /* about the body origin; tensor has -Ixy etc. off-diagonal */
    /* hydrostatics: B(z) = rho(z) g Vol(z) */
    double rB[3];
    veh_profile rho;                  /* water density vs depth, kg/m^3 */
    veh_profile volume;               /* displaced volume vs depth, m^3 */
    /* added mass, symmetric 6x6, M_A = -[X_udot ...] */
    double MA[6][6];
    /* 1: the term table already holds the added-mass Coriolis part (whole hydrodynamic
       coefficients such as Healey's Xwq, Yr, Zq, Muq; MSS npsauv.m has no separate C_A), so
       the Kirchhoff F_I2 must not be added again; M_A stays in the mass matrix and the
       current term -M_A [w x v_c; 0] stays. 0 (default): F_I2 from M_A. */
    int added_mass_coriolis_in_terms;
    /* data-driven terms (damping, coefficient-form fins, propeller-race) */
    int nterms;
    veh_term terms[VEH_MAX_TERMS];
    veh_crossflow crossflow;
    int has_propeller;
    veh_propeller prop;
    int nthrusters;
    veh_thruster thr[VEH_MAX_THRUSTERS];
    int nfins;
    veh_fin fins[VEH_MAX_FINS];
    int fin_channel_present[FIN_NCHAN];
    veh_actuator act[FIN_NCHAN];
    veh_hull hull;                    /* derived by vehicle_prepare() */
    /* surface waves: the sea is NOT owned (whoever built it keeps it alive while p is used;
       NULL = calm water); wave_mode is an enum veh_wave_mode */
    const struct veh_sea_s *sea;
    int wave_mode;
    /* run-time switches, one per family (1 = on) */
    int enable[VF_COUNT];
    /* derived by vehicle_prepare(): LU factors of M_RB (+ M_A when enabled) */
    double M[6][6];
    double M_lu[6][6];
    int M_piv[6];
    int fin_factors_in_fins_only; /* no term outside VF_FINS has a fin-deflection factor */
    int prepared;
} vehicle_params;

/* Inputs held constant over a solver step. */
typedef struct {
    double delta_cmd[FIN_NCHAN];      /* commanded fin deflections, rad */
    double n;                         /* main propeller speed, rev/s */
    double thr_n[VEH_MAX_THRUSTERS];  /* thruster speeds, rev/s */
    double current_ned[3];            /* ambient current, NED, m/s */
    double t;                         /* simulation time, s: the solver sets it at EVERY RHS
                                         call (the sea is time-dependent); unused when calm */
} vehicle_inputs;

/* Force breakdown of one state: generalized force per family, body axes at the origin. */
typedef struct {
    double tau[VF_COUNT][6];
    double total[6];
    double nu_dot[6];                 /* resulting body accelerations */
} vehicle_forces;

/* Per-call context computed once and shared by the force modules. */
typedef struct {
    double q[4];                      /* normalised quaternion */
    double R[3][3];                   /* rotation body->NED */
    double nu[6];                     /* absolute body velocity */
    double nu_r[6];                   /* velocity relative to the water */
    double vc_b[3];                   /* current + wave velocity at the CB, body axes */
    double z;                         /* depth of the origin */
    double rho;                       /* water density at depth */
    double delta[FIN_NCHAN];          /* actual fin deflections */
    double n;                         /* main propeller speed, rev/s (limited) */
    double eps;                       /* propeller-race correction */
    double factor[TF_COUNT];          /* the term-table factors, evaluated */
    /* surface waves (all +0.0 when the family is off or the sea is calm), body axes at the
       CB. vc_b above already includes vw_b, so nu_r is relative to current + waves.
       MODEL-deviation: aw_b is the MATERIAL fluid acceleration Dv/Dt = dv/dt + (v.grad)v,
       not the fixed-point dv/dt: with dv/dt a free neutrally buoyant body lacks the
       second-order Bernoulli (wave suction) force and sinks relative to the water particles
       (waves.h, 'Which a_f'; docs/model.md); with Dv/Dt it follows them. */
    double t;                         /* simulation time, s (in->t) */
    double zeta;                      /* elevation above the CB's (x, y), up positive */
    double vw_b[3];                   /* wave orbital velocity at the CB */
    double aw_b[3];                   /* wave material acceleration at the CB */
    int wave_nst;                     /* stations filled below (WAVES_ALONG_HULL), else 0 */
    double vw_st[VEH_MAX_GAUSS][3];   /* wave velocity at cross-flow node k (x = gx[k]) */
    double aw_st[VEH_MAX_GAUSS][3];   /* wave material acceleration at node k */
    /* free surface (hydrostatics.c, surface_context): surfaced = 0 when the hull, its fins
       and propeller are certainly below the local surface; the forces then read none of the
       fields after it (all 1 and rB: a context built by hand may leave them 0) */
    int surfaced;                     /* 1: some part may be out of the water */
    double wet;                       /* submerged fraction of the hull volume */
    double wet_c[3];                  /* centre of the submerged volume, body axes (rB when 1) */
    double chan_wet[FIN_NCHAN];       /* coefficient-form fins: immersion of each channel */
    double fin_wet[VEH_MAX_FINS];     /* lift/drag fins: immersion of each fin */
    double prop_wet;                  /* immersion of the propeller disc */
    const vehicle_inputs *in;
} veh_ctx;

/* Sets every field to a neutral default (all families on, no terms, unit quaternion use). */
void vehicle_params_init(vehicle_params *p);

/* Validates p and derives the mass-matrix factors and quadrature; 0 on success, else -1
 * with a message in err. Call again after any change of p (including enable flags). */
int vehicle_prepare(vehicle_params *p, char *err, size_t errlen);

/* The RHS: dx = f(p, x, in). p must be prepared. Never allocates. */
void vehicle_derivatives(const vehicle_params *p, const double x[VEH_NSTATE],
                         const vehicle_inputs *in, double dx[VEH_NSTATE]);

/* fa = f(p, x, a) and fb = f(p, x, b), bit for bit what two vehicle_derivatives calls give,
 * for inputs that differ in a step of the co-simulation: when they differ only in fin
 * commands, fb is fa with the fins' part evaluated again (nothing else reads the
 * deflections; with actuator dynamics only the rates read the commands). */
void vehicle_derivatives_pair(const vehicle_params *p, const double x[VEH_NSTATE],
                              const vehicle_inputs *a, const vehicle_inputs *b,
                              double fa[VEH_NSTATE], double fb[VEH_NSTATE]);

/* How many leading state components can change: VEH_NSTATE, or S_DR when every fin
 * actuator is ideal (the fin states then have derivative 0 for ever). */
int vehicle_active_states(const vehicle_params *p);

/* Same physics as vehicle_derivatives, returning the breakdown per family. */
void vehicle_forces_eval(const vehicle_params *p, const double x[VEH_NSTATE],
                         const vehicle_inputs *in, vehicle_forces *out);

/* Fills a state from NED position, Euler angles (zyx, rad) and body velocities. */
void vehicle_state_from_euler(double x[VEH_NSTATE], const double pos[3], double phi,
                              double theta, double psi, const double nu[6]);

/* Euler angles zyx (rad) of the state's quaternion. */
void vehicle_state_euler(const double x[VEH_NSTATE], double *phi, double *theta, double *psi);

/* Water density and displaced volume at depth z. */
double vehicle_rho_at(const vehicle_params *p, double z);
double vehicle_volume_at(const vehicle_params *p, double z);

/* Wave elevation (m, up positive) above the CB's horizontal position at time t: what the
 * model sees, so 0 when the waves family is off or p->sea is NULL or calm. */
double vehicle_wave_elevation(const vehicle_params *p, const double x[VEH_NSTATE], double t);

/* Derived quantities of one state as the RHS uses them, for outputs and plots. */
typedef struct {
    double U;                         /* speed through the water |v_rel|, m/s */
    double v_rel[3];                  /* body velocity minus the water velocity, body axes */
    double v_water[3];                /* water velocity at the CB (current + waves), body axes */
    double delta[FIN_NCHAN];          /* actual fin deflections used, rad */
    double n;                         /* main propeller speed used (limited), rev/s */
    double thr_n[VEH_MAX_THRUSTERS];  /* thruster speeds used (limited), rev/s; 0 beyond
                                         p->nthrusters */
    double zeta;                      /* wave elevation above the CB at in->t, m, up positive
                                         (0 when the waves family is off or the sea calm) */
    double wet;                       /* submerged fraction of the hull volume, 0..1 */
    double draft;                     /* draft at the CB: depth of the hull's bottom below
                                         the surface above the CB, m (keel depth there) */
} vehicle_output_values;

/* Fills out from (p, x, in) with the same context the RHS builds; p must be prepared (else
 * every value is NaN). Never allocates. */
void vehicle_outputs(const vehicle_params *p, const double x[VEH_NSTATE],
                     const vehicle_inputs *in, vehicle_output_values *out);
/* vehicle_forces_eval and vehicle_outputs of one state at the cost of one evaluation. */
void vehicle_evaluate(const vehicle_params *p, const double x[VEH_NSTATE],
                      const vehicle_inputs *in, vehicle_forces *F, vehicle_output_values *out);

/* Submerged area fraction of a unit disc whose centre is t radii below a straight waterline
 * (1 for t >= 1, 0 for t <= -1), and the first moment of that wet part about the centre
 * along the downward direction, divided by pi (times R^3 / R^2 gives the offset). */
double surface_disc_wet(double t);
double surface_disc_moment(double t);

/* Family names as used in FMI variable names (enable_<name>, F<dof>_<name>). */
const char *vehicle_family_name(int family);

#endif
