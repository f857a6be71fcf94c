/* The vehicle FMU's variables: the value struct expanded from variables.def, its defaults,
 * and the complete descriptor list (table + set- and model-dependent variables) shared by
 * the runtime (Get/Set checks) and the modelDescription generator. */
#ifndef AUV_FMU_VARS_H
#define AUV_FMU_VARS_H

#include <stddef.h>
#include "coeffs/coeffset.h"
#include "fmi_common.h"
#include "fmi_mdgen.h"
#include "model/vehicle.h"

/* Direct-dependency groups of outputs and state derivatives on inputs and on continuous
 * states (the DEPS columns). */
enum {
    DEP_RUDDER = 1, DEP_STERN = 2, DEP_BOW = 4, DEP_PROP = 8, DEP_THR = 16, DEP_CUR = 32,
    DEP_FINS = DEP_RUDDER | DEP_STERN | DEP_BOW,
    DEP_ALL_INPUTS = DEP_FINS | DEP_PROP | DEP_THR | DEP_CUR
};
#define DEP_S(i) (1u << (8 + (i)))  /* the continuous state S_i */
#define DEP_POS (DEP_S(S_X) | DEP_S(S_Y) | DEP_S(S_Z))
#define DEP_QUAT (DEP_S(S_Q0) | DEP_S(S_Q1) | DEP_S(S_Q2) | DEP_S(S_Q3))
#define DEP_LIN (DEP_S(S_U) | DEP_S(S_V) | DEP_S(S_W))
#define DEP_ANG (DEP_S(S_P) | DEP_S(S_Q) | DEP_S(S_R))
#define DEP_FIN_STATES (DEP_S(S_DR) | DEP_S(S_DS) | DEP_S(S_DB))
#define DEP_ALL_STATES (DEP_POS | DEP_QUAT | DEP_LIN | DEP_ANG | DEP_FIN_STATES)
_Static_assert(VEH_NSTATE + 8 <= 32, "state dependency bits fit an unsigned");

/* Value references of the generated variables. */
#define FMU_VR_ENABLE   4000u   /* Boolean enable_<family>: + family */
#define FMU_VR_FORCE    5000u   /* Real F<dof>_<family>: + 6 * row + dof, row VF_COUNT = total */
#define FMU_VR_THRUSTER 50000u  /* Real n_<thruster>: + thruster index of the packaged set */
#define FMU_VR_THR_ACTUAL 51000u /* Real output n_<thruster>_actual: + thruster index */
#define FMU_VR_COEFF    100000u /* Real coefficient: + entry index of the packaged set */
#define FMU_FORCE_ROWS  (VF_COUNT + 1)

#define FMU_STRING_MAX 4096
typedef struct { char s[FMU_STRING_MAX]; } fmu_string;

#define FMU_CT_REAL double
#define FMU_CT_INTEGER int
#define FMU_CT_BOOLEAN int
#define FMU_CT_STRING fmu_string

/* Every table variable, by field. */
typedef struct {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_CT_##type field;
#include "variables.def"
#undef FMU_VAR
} fmu_values;

/* Index of each table variable (for per-variable flags such as "set by the host"). */
enum fmu_var_index {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_IDX_##field,
#include "variables.def"
#undef FMU_VAR
    FMU_NTABLE
};

/* Value reference of each table variable: VR_<field>. */
enum fmu_table_vr {
#define FMU_VAR(name, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    VR_##field = vr,
#include "variables.def"
#undef FMU_VAR
};

/* The continuous states: value reference of each state variable and of its derivative. */
extern const fmi2ValueReference fmu_state_vr[VEH_NSTATE];
extern const fmi2ValueReference fmu_der_vr[VEH_NSTATE];
#define FMU_VR_DER 2200u          /* der(<state>): + state index */

/* State index of a state variable's vr (table output or local), or -1. */
int fmu_state_index(fmi2ValueReference vr);

/* Start values: the table's, then the set-dependent ones from the (unprepared) params of
 * the packaged set: fin actuator defaults. */
void fmu_values_defaults(fmu_values *v, const vehicle_params *set_params);

/* Start values of the enable_<family> switches: the set's, except enable_waves, which
 * starts false (calm water unless the user asks for waves). */
void fmu_enable_defaults(const vehicle_params *set_params, int enable[VF_COUNT]);

/* The complete variable list, in modelDescription order. */
typedef struct {
    fmic_var *v;
    size_t n;
    struct arena_block *arena; /* owns the generated names, descriptions, dependency lists */
    size_t *by_vr;          /* indices sorted by (type, vr) for lookup */
    unsigned short *real_direct; /* Real vr < FMU_VR_DIRECT: 1 + index into v, 0 = none; the
                                    host's Get/SetReal of every step skips the search */
} fmu_varlist;

/* Real value references below this (every table variable, state, derivative and force
 * output) are found by direct index. */
#define FMU_VR_DIRECT 8192u

/* Builds the list from the table, the packaged set and defaults (start values).
 * enable_defaults: the set's family switches. Returns 0 or -1 with err. */
int fmu_varlist_build(fmu_varlist *L, const coeffset *pkg, const fmu_values *defaults,
                      const int enable_defaults[VF_COUNT], char *err, size_t errlen);
/* Adds to the calculated variables of L (built from pkg) their dependencies in
 * Initialization Mode (init_depends, init_constant), for the modelDescription; the runtime
 * does not need them. 0, or -1 with err. */
int fmu_varlist_add_init_deps(fmu_varlist *L, const coeffset *pkg, char *err, size_t errlen);
void fmu_varlist_free(fmu_varlist *L);

/* Descriptor of (type, vr), or NULL. */
const fmic_var *fmu_varlist_find(const fmu_varlist *L, fmic_type type, fmi2ValueReference vr);

/* SI unit of coefficient i of cs (name and exponents) plus a display unit when the file
 * writes it in a non-SI unit; 0 when it has a unit, 1 when it is dimensionless. */
int fmu_coef_unit(const coeffset *cs, size_t i, fmic_unit *u, char *name, size_t namelen,
                  char *disp, size_t displen);

/* Force/moment letter of a dof (X Y Z K M N). */
char fmu_dof_letter(int dof);

#endif
