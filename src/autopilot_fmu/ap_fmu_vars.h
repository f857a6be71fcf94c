/* The Autopilot FMU's variables: the data they live in, the descriptor list expanded from
 * ap_variables.def (shared by the runtime and the modelDescription generator), value
 * access by value reference, and the unit definitions. */
#ifndef AUV_AP_FMU_VARS_H
#define AUV_AP_FMU_VARS_H

#include <stddef.h>
#include "autopilot.h"
#include "fmi_common.h"
#include "fmi_mdgen.h"

#define AP_FILE_MAX 1024

/* Everything a variable of the table can name (the `where` column). */
typedef struct {
    ap_params par;
    ap_inputs in;
    ap_state st;
    char waypoint_file[AP_FILE_MAX];
} ap_fmu_data;

/* Number of table variables. */
enum {
    AP_NVARS = 0
#define AP_VAR(...) + 1
#include "ap_variables.def"
#undef AP_VAR
};

/* Defaults of a new instance: ap_params_default(), zero inputs, outputs of ap_reset(). */
void ap_fmu_data_default(ap_fmu_data *d);

/* Fills out[AP_NVARS] with the descriptors in table order; start values from d. */
void ap_fmu_describe(fmic_var out[AP_NVARS], const ap_fmu_data *d);

/* Descriptor of (type, vr) in vars[AP_NVARS], or NULL. */
const fmic_var *ap_fmu_find(const fmic_var *vars, fmic_type type, fmi2ValueReference vr);

/* Where a variable lives, or NULL for an unknown vr of that type. Integer and Boolean
 * variables are both ints. */
double *ap_fmu_real(ap_fmu_data *d, fmi2ValueReference vr);
int *ap_fmu_int(ap_fmu_data *d, fmi2ValueReference vr);
int *ap_fmu_bool(ap_fmu_data *d, fmi2ValueReference vr);
char *ap_fmu_string(ap_fmu_data *d, fmi2ValueReference vr);


#endif
