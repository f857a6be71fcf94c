/* The vehicle FMU's variable list: variables.def plus the variables generated from the
 * model (enable_<family>, F<dof>_<family>) and the packaged coefficient set (one input per
 * thruster, one fixed parameter per coefficient). */
#include "fmu_vars.h"
#include "sim/vehicle_sim.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


struct arena_block;

/* ---- continuous states --------------------------------------------------------------- */

const fmi2ValueReference fmu_state_vr[VEH_NSTATE] = {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field)
#define FMU_STATE(nm, idx, kind, vr, un, di, de, dvr, dun, ddi, dde, ddeps) [idx] = vr,
#include "variables.def"
#undef FMU_STATE
#undef FMU_VAR
};
const fmi2ValueReference fmu_der_vr[VEH_NSTATE] = {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field)
#define FMU_STATE(nm, idx, kind, vr, un, di, de, dvr, dun, ddi, dde, ddeps) [idx] = dvr,
#include "variables.def"
#undef FMU_STATE
#undef FMU_VAR
};
static const char *const state_names[VEH_NSTATE] = {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field)
#define FMU_STATE(nm, idx, kind, vr, un, di, de, dvr, dun, ddi, dde, ddeps) [idx] = #nm,
#include "variables.def"
#undef FMU_STATE
#undef FMU_VAR
};

int fmu_state_index(fmi2ValueReference vr)
{
    for (int i = 0; i < VEH_NSTATE; i++)
        if (fmu_state_vr[i] == vr)
            return i;
    return -1;
}

char fmu_dof_letter(int dof) { return "XYZKMN"[dof >= 0 && dof < 6 ? dof : 0]; }

void fmu_values_defaults(fmu_values *v, const vehicle_params *sp)
{
    memset(v, 0, sizeof *v);
#define FMU_DEF_REAL(field, start) v->field = (start);
#define FMU_DEF_INTEGER(field, start) v->field = (start);
#define FMU_DEF_BOOLEAN(field, start) v->field = (start) != 0;
#define FMU_DEF_STRING(field, start) v->field.s[0] = '\0';
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_DEF_##type(field, start)
#include "variables.def"
#undef FMU_VAR
    if (sp) {
        /* one actuator parameter set for all channels, as the sim completes a set */
        vsim_settings st;
        vsim_settings_defaults(sp, &st);
        v->fin_time_constant = st.fin_time_constant;
        v->fin_rate_limit = st.fin_rate_limit;
        v->fin_max = st.fin_max;
    }
}

void fmu_enable_defaults(const vehicle_params *sp, int enable[VF_COUNT])
{
    vsim_settings st;
    vsim_settings_defaults(sp, &st);
    memcpy(enable, st.enable, sizeof st.enable);
}

/* ---- units ----------------------------------------------------------------------------- */

/* SI unit of coefficient i (the set's canonical SI name and exponents) plus a display unit
 * when the file writes it in a non-SI unit (deg, rpm). Returns 0 when the entry has a
 * unit, 1 when it is dimensionless or non-dimensional (no unit attribute). */
int fmu_coef_unit(const coeffset *cs, size_t i, fmic_unit *u, char *name, size_t namelen,
                  char *disp, size_t displen)
{
    const char *si = coeffset_unit(cs, i);
    if (!si || !si[0] || coeffset_nondim_scale(cs, i) >= 0)
        return 1;
    memset(u, 0, sizeof *u);
    snprintf(name, namelen, "%s", si);
    int e[8];
    coeffset_unit_exponents(cs, i, e);
    for (int b = 0; b < FMIC_NBASE; b++)
        u->exp[b] = e[b];
    u->factor = 1.0;
    const char *d = coeffset_display_unit(cs, i);
    if (d && d[0]) {
        snprintf(disp, displen, "%s", d);
        u->display[0].factor = coeffset_display_factor(cs, i);
        u->ndisplay = 1;
    } else {
        disp[0] = '\0';
    }
    return 0;
}

/* ---- string arena: a chain of blocks, so stored strings never move ---------------- */

#define ARENA_BLOCK 65536
typedef struct arena_block {
    struct arena_block *next;
    size_t used;
    char data[ARENA_BLOCK];
} arena_block;

static const char *arena_add(fmu_varlist *L, const char *s, int *fail)
{
    size_t n = strlen(s) + 1;
    arena_block *b = L->arena;
    if (n > ARENA_BLOCK) {
        *fail = 1;
        return NULL;
    }
    if (!b || b->used + n > ARENA_BLOCK) {
        arena_block *nb = malloc(sizeof *nb);
        if (!nb) {
            *fail = 1;
            return NULL;
        }
        nb->next = b;
        nb->used = 0;
        L->arena = b = nb;
    }
    char *p = b->data + b->used;
    memcpy(p, s, n);
    b->used += n;
    return p;
}

static const char *dep_names(fmu_varlist *L, unsigned mask, const coeffset *pkg, int *fail)
{
    char buf[4096] = "";
    size_t len = 0;
#define ADD(s) len += (size_t)snprintf(buf + len, len < sizeof buf ? sizeof buf - len : 0, "%s%s", len ? " " : "", s)
    if (mask & DEP_RUDDER) ADD("delta_r");
    if (mask & DEP_STERN) ADD("delta_s");
    if (mask & DEP_BOW) ADD("delta_b");
    if (mask & DEP_PROP) ADD("n");
    if (mask & DEP_THR)
        for (size_t t = 0; t < coeffset_thruster_count(pkg); t++) {
            char nm[128];
            snprintf(nm, sizeof nm, "n_%s", coeffset_thruster_name(pkg, t));
            ADD(nm);
        }
    if (mask & DEP_CUR) {
        ADD("current_north");
        ADD("current_east");
        ADD("current_down");
    }
    for (int i = 0; i < VEH_NSTATE; i++)
        if (mask & DEP_S(i))
            ADD(state_names[i]);
#undef ADD
    if (len >= sizeof buf) {
        *fail = 1;
        return NULL;
    }
    return arena_add(L, buf, fail);
}

/* Inputs each force family depends on directly (conservatively: any set may give a term
 * table family terms in fin angles or propeller speed; every hydrodynamic force sees the
 * current through the relative velocity). */
static unsigned family_deps(int fam)
{
    /* the water's velocity and density where the vehicle is: position (waves, depth
       profiles), attitude (current and waves into body axes) */
    const unsigned fluid = DEP_CUR | DEP_POS | DEP_QUAT | DEP_LIN | DEP_ANG;
    switch (fam) {
    case VF_RIGID_BODY: return DEP_LIN | DEP_ANG; /* -C_RB(nu) nu, absolute velocities */
    case VF_HYDROSTATICS: return DEP_POS | DEP_QUAT; /* rho(z), Vol(z), attitude; the wave surface over x, y */
    case VF_WAVES: return DEP_POS | DEP_QUAT; /* the sea's acceleration where the CB is; time */
    case VF_ADDED_MASS: return fluid;
    case VF_CROSSFLOW: /* the sections' (v + x r, w - x q) */
        return fluid & ~(DEP_S(S_U) | DEP_S(S_P));
    case VF_THRUSTERS: return fluid | DEP_THR;
    case VF_DAMPING:
    case VF_PROPULSION:
    case VF_FINS: return fluid | DEP_FINS | DEP_PROP | DEP_FIN_STATES;
    default: return DEP_ALL_INPUTS | DEP_ALL_STATES; /* total */
    }
}


/* The DEPS column of the table and the DER_DEPS of every state derivative. */
static const unsigned table_deps[FMU_NTABLE] = {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field) deps,
#include "variables.def"
#undef FMU_VAR
};
static const unsigned der_deps[VEH_NSTATE] = {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field)
#define FMU_STATE(nm, idx, kind, vr, un, di, de, dvr, dun, ddi, dde, ddeps) [idx] = ddeps,
#include "variables.def"
#undef FMU_STATE
#undef FMU_VAR
};

/* ---- dependencies of the initial unknowns ------------------------------------------------
 * What fmu_prepare_initial (fmu_run.c) computes from the knowns of Initialization Mode
 * (every input and every initial="exact" variable), as groups of knowns (IK_*). A state
 * starts at its parameter (x0 ... r0) or, when trim_speed > 0, at the trim, which depends on
 * trim_speed, the coefficients that act in a steady straight run (coefficient_groups), the
 * switches of the calm-water families and the thruster inputs (vehicle_trim: still water,
 * calm sea, the fins and propeller its own unknowns); p, q, r are 0 in the trim. The fin
 * actuator state starts at the clamped command or at the trim's fin angle; an input the host
 * did not set stands in for the trim's (n, delta_*). Everything else is computed from the
 * initial state and inputs (its DEPS, mapped by init_of_deps) with the parameters of the
 * families that compute it. fmu.init_deps_* checks the result against the binary. */
enum {
    IK_X0, IK_Y0, IK_Z0, IK_PHI0, IK_THETA0, IK_PSI0, IK_U0, IK_V0, IK_W0, IK_P0, IK_Q0, IK_R0,
    IK_TRIM_SPEED, IK_FIN_MAX, IK_FIN_DYN, IK_WAVES, IK_RUDDER, IK_STERN, IK_BOW, IK_PROP,
    IK_CUR, IK_THR, IK_WAVE_MODE,
    /* coefficients (and coefficient_file, in every one of these) by what they feed */
    IK_C_TRIM,      /* the steady straight run: a force at p = q = r = 0 */
    IK_C_ANY,       /* anything: the accelerations */
    IK_C_WATER,     /* where the water is sampled: the centre of buoyancy, g of the sea */
    IK_C_HULL,      /* the hull against the surface: its shape, volume, centre of buoyancy */
    IK_C_PROP_NMAX, IK_C_THR_NMAX,
    IK_C_NSCALE,    /* the scale of the propeller speed: the trim's n, nothing else of it */
    IK_C_FILE,      /* coefficient_file alone: another set, other channels and terms */
    IK_C_FAM0,      /* + family: the coefficients a family's force reads */
    IK_ENABLE0 = IK_C_FAM0 + VF_COUNT
};
#define IK(b) (1ull << (b))
#define IK_ENABLE(f) IK(IK_ENABLE0 + (f))
#define IK_C_FAM(f) IK(IK_C_FAM0 + (f))
_Static_assert(IK_ENABLE0 + VF_COUNT <= 64, "initial-dependency groups fit 64 bits");
#define IK_C_ALL_FAM (IK_C_FAM(VF_COUNT) - IK_C_FAM(0))
#define IK_COEFFS (IK(IK_C_TRIM) | IK(IK_C_ANY) | IK(IK_C_WATER) | IK(IK_C_HULL) | \
                   IK(IK_C_PROP_NMAX) | IK(IK_C_THR_NMAX) | IK(IK_C_NSCALE) | IK(IK_C_FILE) | \
                   IK_C_ALL_FAM)
#define IK_ENABLE_ALL (IK_ENABLE(VF_COUNT) - IK_ENABLE(0))
#define IK_SEA (IK(IK_WAVES) | IK_ENABLE(VF_WAVES))
/* what the trim depends on, and with it every state but the position (the rigid-body
   term -C_RB(nu) nu vanishes at p = q = r = 0) */
#define IK_TRIM (IK(IK_TRIM_SPEED) | IK(IK_C_TRIM) | IK(IK_THR) | \
                 (IK_ENABLE_ALL & ~IK_ENABLE(VF_WAVES) & ~IK_ENABLE(VF_RIGID_BODY)))

/* What the rules need to know of the packaged set. */
typedef struct {
    size_t nthr;            /* thrusters (each an input) */
    unsigned trim_channels; /* bit per fin channel the trim sets: the rudder, and the stern
                               planes, or the bow planes of a set without stern planes */
    int munk_in_terms;      /* the added-mass family is the current's term alone (with rates) */
    uint64_t trim;          /* IK_TRIM without the switches of families that vanish there */
} init_ctx;

/* Removes the trim from m where the value vanishes at p = q = r = 0 whatever the trim is:
 * it then depends on the trim only through trim_speed, which replaces the rates by 0. */
static uint64_t rates_vanish(uint64_t m)
{
    return (m & ~IK_TRIM) | IK(IK_TRIM_SPEED);
}

/* The knowns the initial value of state i depends on (a fin channel the trim does not set
 * starts at its command; only another set, through coefficient_file, can trim it). */
static uint64_t state_init(const init_ctx *cx, int i)
{
    if (i >= S_DR && !(cx->trim_channels & (1u << (i - S_DR))))
        return IK(IK_RUDDER + (i - S_DR)) | IK(IK_FIN_MAX) | IK(IK_TRIM_SPEED) | IK(IK_C_FILE);
    switch (i) {
    case S_X: return IK(IK_X0);
    case S_Y: return IK(IK_Y0);
    case S_Z: return IK(IK_Z0);
    case S_Q0: case S_Q1: case S_Q2: case S_Q3:
        return IK(IK_PHI0) | IK(IK_THETA0) | IK(IK_PSI0) | cx->trim;
    case S_U: case S_V: case S_W: return IK(IK_U0 + (i - S_U)) | cx->trim;
    case S_P: case S_Q: case S_R: return IK(IK_P0 + (i - S_P)) | IK(IK_TRIM_SPEED);
    default: /* S_DR, S_DS, S_DB: the clamped command, or the trim's angle */
        return IK(IK_RUDDER + (i - S_DR)) | IK(IK_FIN_MAX) | cx->trim;
    }
}

/* The knowns behind a DEPS mask (inputs and states of the model at the initial point): a
 * fin command the host did not set is the trim's angle, as the actuator state; n is the
 * trim's propeller speed. */
static uint64_t init_of_deps(const init_ctx *cx, unsigned deps)
{
    uint64_t m = 0;
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        if (deps & (DEP_RUDDER << ch))
            m |= state_init(cx, S_DR + ch);
    if (deps & DEP_PROP) m |= IK(IK_PROP) | cx->trim | IK(IK_C_NSCALE);
    if (deps & DEP_THR) m |= IK(IK_THR);
    if (deps & DEP_CUR) m |= IK(IK_CUR);
    for (int i = 0; i < VEH_NSTATE; i++)
        if (deps & DEP_S(i))
            m |= state_init(cx, i);
    return m;
}
_Static_assert(DEP_STERN == DEP_RUDDER << FIN_STERN && DEP_BOW == DEP_RUDDER << FIN_BOW,
               "fin input bits follow the channels");

/* Parameters a force family's value uses besides its inputs and states. */
static uint64_t family_params(int fam)
{
    const uint64_t p = IK_C_FAM(fam) | IK_ENABLE(fam);
    switch (fam) {
    case VF_RIGID_BODY: return p;
    case VF_DAMPING: case VF_PROPULSION: case VF_FINS: return p | IK_SEA | IK(IK_FIN_DYN);
    case VF_CROSSFLOW: return p | IK_SEA | IK(IK_WAVE_MODE);
    case VF_WAVES: /* Froude-Krylov, and the added mass's reaction when that family is on */
        return p | IK_SEA | IK(IK_WAVE_MODE) | IK_ENABLE(VF_ADDED_MASS);
    default: return p | IK_SEA;
    }
}

/* The initial dependencies of the variable v (an initial unknown) whose DEPS mask is deps;
 * *constant: the groups that enter as a constant factor. */
static uint64_t init_deps(const init_ctx *cx, const fmic_var *v, unsigned deps,
                          uint64_t *constant)
{
    *constant = 0;
    const fmi2ValueReference vr = v->vr;
    if (vr >= VR_trim_delta_r && vr <= VR_trim_delta_b) /* a channel's trim angle */
        return state_init(cx, S_DR + (int)(vr - VR_trim_delta_r)) &
               ~(IK(IK_RUDDER) | IK(IK_STERN) | IK(IK_BOW) | IK(IK_FIN_MAX));
    if (vr == VR_trim_n)
        return cx->trim | IK(IK_C_NSCALE);
    if (v->causality == FMIC_CALCULATED_PARAMETER) /* the trim results, 0 without a trim */
        return cx->trim;
    if (vr >= FMU_VR_FORCE && vr < FMU_VR_FORCE + 6u * FMU_FORCE_ROWS) {
        const int row = (int)(vr - FMU_VR_FORCE) / 6;
        if (row == VF_THRUSTERS && cx->nthr == 0)
            return 0; /* no thruster input: every thruster of any set runs at n = 0, T = 0 */
        if (row == VF_RIGID_BODY || (row == VF_ADDED_MASS && cx->munk_in_terms))
            /* -C_RB(nu) nu, -M_A [w x v_c; 0]: zero without rates */
            return rates_vanish(init_of_deps(cx, family_deps(row))) | family_params(row);
        if (row < VF_COUNT)
            return init_of_deps(cx, family_deps(row)) | family_params(row);
        return init_of_deps(cx, DEP_ALL_INPUTS | DEP_ALL_STATES) | IK_C_ALL_FAM | IK_ENABLE_ALL |
               IK_SEA | IK(IK_FIN_DYN) | IK(IK_WAVE_MODE);
    }
    if (vr >= FMU_VR_THR_ACTUAL && vr < FMU_VR_COEFF) /* its input (added by the caller),
                                                          limited to the set's n_max */
        return IK(IK_C_THR_NMAX);
    if (v->derivative) {
        const uint64_t m = init_of_deps(cx, deps);
        const int s = (int)(vr - FMU_VR_DER);
        if (s >= S_U && s <= S_R) /* the forces over the mass matrix */
            return m | IK(IK_C_ANY) | IK_ENABLE_ALL | IK_SEA | IK(IK_FIN_DYN) | IK(IK_WAVE_MODE);
        if (s >= S_DR) /* the actuator's lag and rate limit */
            return m | IK(IK_FIN_DYN);
        if (s == S_Z) /* the trim runs level; the vertical speed does not see the heading */
            return rates_vanish(m) & ~IK(IK_PSI0);
        if (s >= S_Q0 && s <= S_Q3) /* the trim has no rates */
            return rates_vanish(m);
        return m; /* kinematics */
    }
    switch (vr) {
    case VR_x: *constant = IK(IK_X0); return IK(IK_X0);
    case VR_y: *constant = IK(IK_Y0); return IK(IK_Y0);
    case VR_z: *constant = IK(IK_Z0); return IK(IK_Z0);
    /* the Euler angles of the initial attitude: phi0, theta0, psi0 back, except that a
       theta0 beyond +-90 deg comes back as 180 deg - theta0 with phi and psi turned by
       180 deg; the trim gives phi and theta and keeps psi0 */
    case VR_phi: return IK(IK_PHI0) | IK(IK_THETA0) | cx->trim;
    case VR_theta: return IK(IK_THETA0) | cx->trim;
    case VR_psi: return IK(IK_PSI0) | IK(IK_THETA0) | IK(IK_TRIM_SPEED);
    case VR_U: case VR_wave_elevation:
        /* the water at the centre of buoyancy */
        return init_of_deps(cx, deps) | IK(IK_C_WATER) | IK_SEA;
    case VR_submerged_fraction: case VR_draft: /* the hull against the local surface */
        return init_of_deps(cx, deps) | IK(IK_C_HULL) | IK_SEA;
    case VR_delta_r_actual: case VR_delta_s_actual: case VR_delta_b_actual:
        /* the actuator state, or the clamped command for an ideal actuator */
        return init_of_deps(cx, deps) | IK(IK_FIN_DYN);
    case VR_n_actual: return init_of_deps(cx, deps) | IK(IK_C_PROP_NMAX);
    default: /* the local states */
        return fmu_state_index(vr) >= 0 ? state_init(cx, fmu_state_index(vr))
                                         : init_of_deps(cx, deps);
    }
}

/* The groups of coefficient i of the packaged set: what it feeds (coeffset_entry_usage);
 * none for an entry the model does not read (the fin actuator entries are only the defaults
 * of fin_time_constant, fin_rate_limit and fin_max). */
static uint64_t coefficient_groups(const init_ctx *cx, const coeffset *pkg, size_t i)
{
    coeffset_usage u;
    coeffset_entry_usage(pkg, i, &u);
    /* a term acts in the trim without rates, and with no deflection but of the channels the
       trim sets (it holds the others at 0) */
    const int trim_term = u.steady_unchannelled || (u.steady_channels & cx->trim_channels);
    const unsigned f = u.feeds & ~(trim_term ? 0u : CSF_TERM_STEADY);
    uint64_t g = 0;
    /* every nondimensional entry scales with the density and the length */
    const unsigned scale = CSF_DENSITY | CSF_LENGTH;
    const unsigned sea = CSF_GRAVITY | CSF_CB | scale; /* what the water's motion at the CB
                                                          and its forces see */
    /* a speed limit changes no trim: one that binds leaves no steady state */
    if (f & (CSF_WEIGHT | CSF_CG | CSF_BUOYANCY | CSF_CB | scale | CSF_HULL | CSF_PROPELLER |
             CSF_THRUSTER | CSF_FIN | CSF_ADDED_MASS | CSF_TERM_STEADY))
        g |= IK(IK_C_TRIM);
    if (f & CSF_PROP_NSCALE)
        g |= IK(IK_C_NSCALE) | IK_C_FAM(VF_PROPULSION);
    if (f & ~CSF_ACTUATOR)
        g |= IK(IK_C_ANY);
    if (f & (CSF_GRAVITY | CSF_CB))
        g |= IK(IK_C_WATER);
    if (f & (CSF_GRAVITY | CSF_CB | CSF_HULL | CSF_BUOYANCY))
        g |= IK(IK_C_HULL);
    if (f & CSF_PROP_NMAX)
        g |= IK(IK_C_PROP_NMAX);
    if (f & CSF_THR_NMAX)
        g |= IK(IK_C_THR_NMAX);
    if (f & (CSF_MASS | CSF_CG | CSF_INERTIA))
        g |= IK_C_FAM(VF_RIGID_BODY);
    if (f & (CSF_WEIGHT | CSF_CG | CSF_BUOYANCY | CSF_CB | CSF_DENSITY | CSF_HULL | CSF_GRAVITY))
        g |= IK_C_FAM(VF_HYDROSTATICS);
    if (f & (CSF_ADDED_MASS | CSF_ADDED_MASS_ROT | sea))
        g |= IK_C_FAM(VF_ADDED_MASS) | IK_C_FAM(VF_WAVES);
    if (f & (CSF_HULL | CSF_BUOYANCY | sea))
        g |= IK_C_FAM(VF_CROSSFLOW) | IK_C_FAM(VF_WAVES);
    if (f & (CSF_PROPELLER | CSF_PROP_NMAX | sea))
        g |= IK_C_FAM(VF_PROPULSION);
    if (f & CSF_PROP_NMAX) /* the trim's n too, where it binds */
        g |= IK(IK_C_NSCALE);
    if (f & (CSF_THRUSTER | CSF_THR_NMAX | sea))
        g |= IK_C_FAM(VF_THRUSTERS);
    if (f & (CSF_FIN | sea))
        g |= IK_C_FAM(VF_FINS);
    if (f & sea)
        g |= IK_C_FAM(VF_DAMPING);
    for (int fam = 0; fam < VF_COUNT; fam++)
        if (u.term_families & (1u << fam))
            g |= IK_C_FAM(fam);
    return g;
}

/* The groups of a known of Initialization Mode: none for the solver's tolerances and step,
 * which no initial value uses, and for a variable that is not a known. */
static uint64_t known_groups(const init_ctx *cx, const fmic_var *v, const coeffset *pkg)
{
    if (v->causality != FMIC_INPUT && v->initial != FMIC_EXACT)
        return 0;
    const fmi2ValueReference vr = v->vr;
    if (v->type == FMIC_BOOLEAN) /* enable_thrusters switches nothing without thrusters */
        return vr - FMU_VR_ENABLE == VF_THRUSTERS && coeffset_thruster_count(pkg) == 0
                   ? 0 : IK_ENABLE((int)(vr - FMU_VR_ENABLE));
    if (vr == VR_coefficient_file)
        return IK_COEFFS;
    if (vr >= FMU_VR_COEFF)
        return coefficient_groups(cx, pkg, vr - FMU_VR_COEFF);
    if (vr >= FMU_VR_THRUSTER)
        return IK(IK_THR);
    if (vr >= VR_x0 && vr <= VR_r0)
        return IK(IK_X0 + (int)(vr - VR_x0));
    if (vr == VR_wave_mode) /* the cross-flow stations' sea: the wave and cross-flow forces */
        return IK(IK_WAVE_MODE);
    if (vr >= VR_wave_Hs && vr <= VR_wave_mode)
        return IK(IK_WAVES);
    if (vr >= VR_delta_r && vr <= VR_n)
        return IK(IK_RUDDER + (int)(vr - VR_delta_r));
    if (vr >= VR_current_north && vr <= VR_current_down)
        return IK(IK_CUR);
    switch (vr) {
    case VR_trim_speed: return IK(IK_TRIM_SPEED);
    case VR_fin_max: return IK(IK_FIN_MAX);
    case VR_fin_time_constant: case VR_fin_rate_limit: return IK(IK_FIN_DYN);
    default: return 0; /* rtol, atol, max_step */
    }
}
_Static_assert(VR_r0 - VR_x0 == IK_R0 - IK_X0 && VR_n - VR_delta_r == IK_PROP - IK_RUDDER &&
               VR_wave_mode - VR_wave_Hs == 9, "known groups follow the table's order");

/* The names of the knowns in the groups of mask, in list order, space-separated, in the
 * arena ("" for none). */
static const char *known_names(fmu_varlist *L, size_t nvars, const uint64_t *groups,
                               uint64_t mask, int *fail)
{
    size_t len = 0, cap = 1;
    for (size_t j = 0; j < nvars; j++)
        cap += strlen(L->v[j].name) + 1;
    char *buf = malloc(cap);
    if (!buf) {
        *fail = 1;
        return NULL;
    }
    buf[0] = '\0';
    for (size_t j = 0; j < nvars; j++) {
        if (!(groups[j] & mask))
            continue;
        len += (size_t)snprintf(buf + len, cap - len, "%s%s", len ? " " : "", L->v[j].name);
    }
    const char *s = arena_add(L, buf, fail);
    free(buf);
    return s;
}

static int cmp_vr(const void *a, const void *b, void *ctx);

int fmu_varlist_build(fmu_varlist *L, const coeffset *pkg, const fmu_values *defaults,
                      const int enable_defaults[VF_COUNT], char *err, size_t errlen)
{
    memset(L, 0, sizeof *L);
    const size_t nthr = coeffset_thruster_count(pkg), ncoef = coeffset_count(pkg);
    const size_t cap = FMU_NTABLE + 2 * VEH_NSTATE + VF_COUNT + 6 * FMU_FORCE_ROWS + 2 * nthr + ncoef;
    L->v = calloc(cap, sizeof *L->v);
    L->by_vr = calloc(cap, sizeof *L->by_vr);
    if (!L->v || !L->by_vr)
        goto oom;
    int fail = 0;
    static const char *const empty = "";
    size_t k = 0;
    /* 1. the table, in table order */
#define FMU_START_REAL(field) defaults->field
#define FMU_START_INTEGER(field) (double)defaults->field
#define FMU_START_BOOLEAN(field) (double)defaults->field
#define FMU_START_STRING(field) 0.0
#define FMU_VAR(a_nm, a_vr, a_ty, a_ca, a_va, a_in, a_st, a_un, a_di, a_de, a_dp, a_fi)  \
    L->v[k].name = #a_nm; L->v[k].vr = a_vr; L->v[k].type = FMIC_##a_ty;                  \
    L->v[k].causality = FMIC_##a_ca; L->v[k].variability = FMIC_##a_va;                  \
    L->v[k].initial = FMIC_##a_in; L->v[k].start = FMU_START_##a_ty(a_fi);               \
    L->v[k].start_string = empty; L->v[k].unit = a_un; L->v[k].display_unit = a_di;       \
    L->v[k].description = a_de;                                                           \
    L->v[k].depends = a_dp ? dep_names(L, a_dp, pkg, &fail) : NULL;                       \
    k++;
#include "variables.def"
#undef FMU_VAR
    /* the only String start is coefficient_file's, a field of defaults */
    L->v[FMU_IDX_coefficient_file].start_string = defaults->coefficient_file.s;
    char nm[256], ds[512];
    /* 1b. the continuous states that are not table outputs, then every state derivative */
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field)
#define FMU_STATE(a_nm, a_idx, a_kind, a_vr, a_un, a_di, a_de, a_dvr, a_dun, a_ddi, a_dde, a_dd) \
    if (FMU_KIND_##a_kind)                                                                      \
        L->v[k++] = (fmic_var){#a_nm, a_vr, FMIC_REAL, FMIC_LOCAL, FMIC_CONTINUOUS,             \
                               FMIC_CALCULATED, 0.0, empty, a_un, a_di, a_de, NULL, NULL,      \
                               NULL, NULL};
#define FMU_KIND_TABLE 0
#define FMU_KIND_LOCAL 1
#include "variables.def"
#undef FMU_STATE
#define FMU_STATE(a_nm, a_idx, a_kind, a_vr, a_un, a_di, a_de, a_dvr, a_dun, a_ddi, a_dde, a_dd) \
    L->v[k++] = (fmic_var){"der(" #a_nm ")", a_dvr, FMIC_REAL, FMIC_LOCAL, FMIC_CONTINUOUS,     \
                           FMIC_CALCULATED, 0.0, empty, a_dun, a_ddi, a_dde,                   \
                           dep_names(L, a_dd, pkg, &fail), #a_nm, NULL, NULL};
#include "variables.def"
#undef FMU_STATE
#undef FMU_KIND_TABLE
#undef FMU_KIND_LOCAL
#undef FMU_VAR
    /* 2. family switches */
    for (int f = 0; f < VF_COUNT; f++) {
        snprintf(nm, sizeof nm, "enable_%s", vehicle_family_name(f));
        snprintf(ds, sizeof ds, "Switch for the %s force family", vehicle_family_name(f));
        fmic_var *v = &L->v[k++];
        *v = (fmic_var){arena_add(L, nm, &fail), FMU_VR_ENABLE + (unsigned)f, FMIC_BOOLEAN,
                        FMIC_PARAMETER, FMIC_FIXED, FMIC_EXACT, enable_defaults[f] ? 1.0 : 0.0,
                        empty, NULL, NULL, arena_add(L, ds, &fail), NULL, NULL, NULL, NULL};
    }
    /* 3. force breakdown outputs */
    for (int row = 0; row < FMU_FORCE_ROWS; row++) {
        const char *fam = row < VF_COUNT ? vehicle_family_name(row) : "total";
        for (int dof = 0; dof < 6; dof++) {
            snprintf(nm, sizeof nm, "F%c_%s", fmu_dof_letter(dof), fam);
            snprintf(ds, sizeof ds, "%s %c of the %s family, body axes about the origin",
                     dof < 3 ? "Force" : "Moment", fmu_dof_letter(dof), fam);
            fmic_var *v = &L->v[k++];
            *v = (fmic_var){arena_add(L, nm, &fail), FMU_VR_FORCE + (unsigned)(6 * row + dof),
                            FMIC_REAL, FMIC_OUTPUT, FMIC_CONTINUOUS, FMIC_CALCULATED, 0.0, empty,
                            dof < 3 ? "N" : "N.m", NULL, arena_add(L, ds, &fail),
                            dep_names(L, family_deps(row), pkg, &fail), NULL, NULL,
                            NULL};
        }
    }
    /* 4. thruster inputs */
    for (size_t t = 0; t < nthr; t++) {
        snprintf(nm, sizeof nm, "n_%s", coeffset_thruster_name(pkg, t));
        snprintf(ds, sizeof ds, "Speed of thruster %s in rev/s", coeffset_thruster_name(pkg, t));
        fmic_var *v = &L->v[k++];
        *v = (fmic_var){arena_add(L, nm, &fail), FMU_VR_THRUSTER + (unsigned)t, FMIC_REAL,
                        FMIC_INPUT, FMIC_CONTINUOUS, FMIC_INITIAL_NONE, 0.0, empty, "1/s", "rpm",
                        arena_add(L, ds, &fail), NULL, NULL, NULL, NULL};
    }
    /* 5. the thruster speeds the model uses (each depends on its own input only) */
    for (size_t t = 0; t < nthr; t++) {
        const char *tn = coeffset_thruster_name(pkg, t);
        char dep[160];
        snprintf(nm, sizeof nm, "n_%s_actual", tn);
        snprintf(dep, sizeof dep, "n_%s", tn);
        snprintf(ds, sizeof ds, "Speed of thruster %s the model uses (limited to its n_max)", tn);
        fmic_var *v = &L->v[k++];
        *v = (fmic_var){arena_add(L, nm, &fail), FMU_VR_THR_ACTUAL + (unsigned)t, FMIC_REAL,
                        FMIC_OUTPUT, FMIC_CONTINUOUS, FMIC_CALCULATED, 0.0, empty, "1/s", "rpm",
                        arena_add(L, ds, &fail), arena_add(L, dep, &fail), NULL, NULL, NULL};
    }
    /* 6. coefficients */
    for (size_t i = 0; i < ncoef; i++) {
        fmic_unit u;
        char un[128], dn[64];
        int nounit = fmu_coef_unit(pkg, i, &u, un, sizeof un, dn, sizeof dn);
        const char *d = coeffset_description(pkg, i);
        snprintf(ds, sizeof ds, "Coefficient %s%s%s", coeffset_name(pkg, i), d && d[0] ? ": " : "",
                 d ? d : "");
        fmic_var *v = &L->v[k++];
        *v = (fmic_var){arena_add(L, coeffset_name(pkg, i), &fail), FMU_VR_COEFF + (unsigned)i,
                        FMIC_REAL, FMIC_PARAMETER, FMIC_FIXED, FMIC_EXACT, coeffset_value(pkg, i),
                        empty, nounit ? NULL : arena_add(L, un, &fail),
                        (nounit || !dn[0]) ? NULL : arena_add(L, dn, &fail),
                        arena_add(L, ds, &fail), NULL, NULL, NULL, NULL};
    }
    L->n = k;
    if (fail)
        goto oom;
    for (size_t i = 0; i < k; i++)
        L->by_vr[i] = i;
    /* insertion sort by (type, vr): a few hundred entries, once per instance */
    for (size_t i = 1; i < k; i++) {
        size_t x = L->by_vr[i], j = i;
        while (j > 0 && cmp_vr(&L->by_vr[j - 1], &x, L) > 0) {
            L->by_vr[j] = L->by_vr[j - 1];
            j--;
        }
        L->by_vr[j] = x;
    }
    if (L->n < 0xFFFFu) {
        L->real_direct = calloc(FMU_VR_DIRECT, sizeof *L->real_direct);
        if (!L->real_direct)
            goto oom;
        for (size_t i = 0; i < L->n; i++)
            if (L->v[i].type == FMIC_REAL && L->v[i].vr < FMU_VR_DIRECT &&
                !L->real_direct[L->v[i].vr]) /* the first of aliases, as the search finds */
                L->real_direct[L->v[i].vr] = (unsigned short)(i + 1);
    }
    return 0;
oom:
    snprintf(err, errlen, "out of memory building the variable list");
    fmu_varlist_free(L);
    return -1;
}

int fmu_varlist_add_init_deps(fmu_varlist *L, const coeffset *pkg, char *err, size_t errlen)
{
    const size_t k = L->n, nthr = coeffset_thruster_count(pkg);
    int fail = 0;
    init_ctx cx = {nthr, 0u, 0, IK_TRIM};
    vehicle_params *pp = malloc(sizeof *pp);
    uint64_t *groups = calloc(k ? k : 1, sizeof *groups);
    char e[512] = "out of memory";
    if (!groups || !pp || coeffset_to_params(pkg, pp, e, sizeof e) != 0) {
        free(pp);
        free(groups);
        snprintf(err, errlen, "the initial dependencies: %s", e);
        return -1;
    }
    cx.trim_channels = pp->fin_channel_present[FIN_RUDDER] ? 1u << FIN_RUDDER : 0u;
    cx.trim_channels |= pp->fin_channel_present[FIN_STERN] ? 1u << FIN_STERN
                        : pp->fin_channel_present[FIN_BOW] ? 1u << FIN_BOW : 0u;
    cx.munk_in_terms = pp->added_mass_coriolis_in_terms;
    if (cx.munk_in_terms)
        cx.trim &= ~IK_ENABLE(VF_ADDED_MASS);
    free(pp);
    for (size_t j = 0; j < k; j++)
        groups[j] = known_groups(&cx, &L->v[j], pkg);
    for (size_t i = 0; i < k && !fail; i++) {
        fmic_var *v = &L->v[i];
        if (v->causality == FMIC_INPUT || v->initial == FMIC_EXACT)
            continue;
        uint64_t constant;
        const unsigned deps = i < FMU_NTABLE ? table_deps[i]
                              : v->derivative ? der_deps[v->vr - FMU_VR_DER] : 0u;
        const uint64_t m = init_deps(&cx, v, deps, &constant);
        v->init_depends = known_names(L, k, groups, m, &fail);
        v->init_constant = constant ? known_names(L, k, groups, constant, &fail) : NULL;
        if (v->vr >= FMU_VR_THR_ACTUAL && v->vr < FMU_VR_THR_ACTUAL + nthr && !fail) {
            /* its own thruster's input, of all thruster inputs in the mask */
            char buf[4096];
            snprintf(buf, sizeof buf, "%s%sn_%s", v->init_depends,
                     v->init_depends[0] ? " " : "",
                     coeffset_thruster_name(pkg, v->vr - FMU_VR_THR_ACTUAL));
            v->init_depends = arena_add(L, buf, &fail);
        }
    }
    free(groups);
    if (fail) {
        snprintf(err, errlen, "out of memory writing the initial dependencies");
        return -1;
    }
    return 0;
}

static int cmp_vr(const void *a, const void *b, void *ctx)
{
    const fmu_varlist *L = ctx;
    const fmic_var *x = &L->v[*(const size_t *)a], *y = &L->v[*(const size_t *)b];
    if (x->type != y->type)
        return x->type < y->type ? -1 : 1;
    return x->vr < y->vr ? -1 : x->vr > y->vr;
}

void fmu_varlist_free(fmu_varlist *L)
{
    free(L->v);
    for (arena_block *b = L->arena, *nx; b; b = nx) {
        nx = b->next;
        free(b);
    }
    free(L->by_vr);
    free(L->real_direct);
    memset(L, 0, sizeof *L);
}

const fmic_var *fmu_varlist_find(const fmu_varlist *L, fmic_type type, fmi2ValueReference vr)
{
    if (type == FMIC_REAL && vr < FMU_VR_DIRECT && L->real_direct)
        return L->real_direct[vr] ? &L->v[L->real_direct[vr] - 1] : NULL;
    size_t lo = 0, hi = L->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        const fmic_var *v = &L->v[L->by_vr[mid]];
        if (v->type < type || (v->type == type && v->vr < vr))
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo < L->n) {
        const fmic_var *v = &L->v[L->by_vr[lo]];
        if (v->type == type && v->vr == vr)
            return v;
    }
    return NULL;
}

