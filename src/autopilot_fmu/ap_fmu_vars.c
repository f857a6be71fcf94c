/* Expansions of ap_variables.def: descriptors, value access, defaults. */
#include "ap_fmu_vars.h"

#include <string.h>

void ap_fmu_data_default(ap_fmu_data *d)
{
    memset(d, 0, sizeof *d);
    ap_params_default(&d->par);
    ap_reset(&d->par, &d->st);
}

#define AP_T_REAL FMIC_REAL
#define AP_T_INTEGER FMIC_INTEGER
#define AP_T_BOOLEAN FMIC_BOOLEAN
#define AP_T_STRING FMIC_STRING
#define AP_C_PARAMETER FMIC_PARAMETER
#define AP_C_INPUT FMIC_INPUT
#define AP_C_OUTPUT FMIC_OUTPUT
#define AP_V_FIXED FMIC_FIXED
#define AP_V_TUNABLE FMIC_TUNABLE
#define AP_V_CONTINUOUS FMIC_CONTINUOUS
#define AP_V_DISCRETE FMIC_DISCRETE
#define AP_I_EXACT FMIC_EXACT
#define AP_I_CALCULATED FMIC_CALCULATED
#define AP_I_INITIAL_NONE FMIC_INITIAL_NONE

/* start value of a row read through its `where` (0 for strings; they use start_string) */
#define AP_S_REAL(d, w) ((d)->w)
#define AP_S_INTEGER(d, w) ((double)(d)->w)
#define AP_S_BOOLEAN(d, w) ((double)((d)->w != 0))
#define AP_S_STRING(d, w) 0.0
#define AP_SS_REAL(d, w) NULL
#define AP_SS_INTEGER(d, w) NULL
#define AP_SS_BOOLEAN(d, w) NULL
#define AP_SS_STRING(d, w) ((d)->w)

/* The knowns each output's initial value depends on: ap_reset (src/autopilot/autopilot.c)
 * starts every loop at its trim value within its limit and the propeller at the
 * feed-forward speed within its limits, and tracks the setpoints; waypoint mode (mode 1)
 * starts at the first waypoint's depth (the waypoint file's, when one is given), heading
 * still unwrapped, waypoint 1 active. The inputs come in only at the first step. */
static const struct {
    const char *name, *init_depends;
} init_rules[] = {
    {"delta_r", "delta_r_trim delta_r_max"},
    {"delta_s", "delta_s_trim delta_s_max"},
    {"n", "speed_cmd n_nominal u_nominal n_min n_max"},
    {"theta_ref", "theta_trim theta_max"},
    {"psi_ref", "mode heading_cmd"},
    {"z_ref", "mode depth_cmd waypoint_file wp_z[1]"},
    {"U_ref", "speed_cmd"},
    {"cross_track", ""},
    {"active_waypoint", "mode"},
    {"mission_complete", ""},
    {"manoeuvre_phase", ""},
};

/* The initial dependencies of an output (NULL for a variable that has none to declare). */
static const char *init_depends_of(const char *name)
{
    for (size_t k = 0; k < sizeof init_rules / sizeof init_rules[0]; k++)
        if (strcmp(init_rules[k].name, name) == 0)
            return init_rules[k].init_depends;
    return NULL;
}

void ap_fmu_describe(fmic_var out[AP_NVARS], const ap_fmu_data *d)
{
    size_t i = 0;
#define AP_VAR(NM, VR, TY, CA, VA, IN, UN, DU, DE, WH)                                   \
    out[i].name = NM;                                                                    \
    out[i].vr = VR;                                                                      \
    out[i].type = AP_T_##TY;                                                             \
    out[i].causality = AP_C_##CA;                                                        \
    out[i].variability = AP_V_##VA;                                                      \
    out[i].initial = AP_I_##IN;                                                          \
    out[i].start = AP_S_##TY(d, WH);                                                     \
    out[i].start_string = AP_SS_##TY(d, WH);                                             \
    out[i].unit = UN;                                                                    \
    out[i].display_unit = DU;                                                            \
    out[i].description = DE;                                                             \
    out[i].depends = "";                                                                 \
    out[i].init_depends = init_depends_of(NM);                                           \
    out[i].init_constant = NULL;                                                         \
    i++;
#include "ap_variables.def"
#undef AP_VAR
}

const fmic_var *ap_fmu_find(const fmic_var *vars, fmic_type type, fmi2ValueReference vr)
{
    for (size_t i = 0; i < AP_NVARS; i++)
        if (vars[i].vr == vr && vars[i].type == type)
            return &vars[i];
    return NULL;
}

/* Where (type, vr) lives: one switch over the table (value references are unique across
 * types here), so a vr of the wrong type is unknown. */
static void *where(ap_fmu_data *d, fmic_type type, fmi2ValueReference vr)
{
    switch (vr) {
#define AP_VAR(NM, VR, TY, CA, VA, IN, UN, DU, DE, WH) \
    case VR: return type == AP_T_##TY ? (void *)&d->WH : NULL;
#include "ap_variables.def"
#undef AP_VAR
    default: return NULL;
    }
}

double *ap_fmu_real(ap_fmu_data *d, fmi2ValueReference vr) { return where(d, FMIC_REAL, vr); }
int *ap_fmu_int(ap_fmu_data *d, fmi2ValueReference vr) { return where(d, FMIC_INTEGER, vr); }
int *ap_fmu_bool(ap_fmu_data *d, fmi2ValueReference vr) { return where(d, FMIC_BOOLEAN, vr); }
char *ap_fmu_string(ap_fmu_data *d, fmi2ValueReference vr) { return where(d, FMIC_STRING, vr); }

