/* modelDescription.xml of an FMI 2.0 or FMI 3.0 FMU, read with libxml2 and checked against
 * the rules a host relies on (enumerations, causality/variability/initial combinations,
 * start values, unique names, value references, units). Messages name the file and line.
 * Both versions land in one description: an FMI 3.0 Float64 is a Real, Int32 an Integer
 * (the host's value types are those of FMI 2.0, which the 3.0 scalars match); the 3.0
 * types without a 2.0 counterpart, arrays and structural parameters are refused by name; an
 * <Alias> is a variable of its own with the same value reference, as a 2.0 alias is. */
#ifndef FR_MD_H
#define FR_MD_H

#include <stdbool.h>
#include <stddef.h>

#include "fmi/fmi2_api.h"
#include "fr_error.h"

typedef enum { FR_REAL, FR_INTEGER, FR_BOOLEAN, FR_STRING, FR_ENUMERATION } fr_type;
typedef enum {
    FR_CAUS_PARAMETER,
    FR_CAUS_CALCULATED_PARAMETER,
    FR_CAUS_INPUT,
    FR_CAUS_OUTPUT,
    FR_CAUS_LOCAL,
    FR_CAUS_INDEPENDENT
} fr_causality;
typedef enum { FR_VAR_CONSTANT, FR_VAR_FIXED, FR_VAR_TUNABLE, FR_VAR_DISCRETE, FR_VAR_CONTINUOUS } fr_variability;
typedef enum { FR_INIT_NONE, FR_INIT_EXACT, FR_INIT_APPROX, FR_INIT_CALCULATED } fr_initial;

/* FMI semantics: value_in_display_unit = factor * value_in_unit + offset. */
typedef struct fr_display_unit {
    char *name;
    double factor;
    double offset;
} fr_display_unit;

typedef struct fr_unit {
    char *name;
    fr_display_unit *display;
    size_t n_display;
} fr_unit;

typedef struct fr_variable {
    char *name;
    char *description; /* NULL if absent */
    fmi2ValueReference vr;
    fr_type type;
    fr_causality causality;
    fr_variability variability;
    fr_initial initial; /* after applying the standard's defaults; NONE where not allowed */
    bool has_start;
    double start_real;   /* Real */
    int start_int;       /* Integer, Enumeration */
    bool start_bool;     /* Boolean */
    char *start_string;  /* String; NULL if no start */
    char *declared_type; /* NULL if absent */
    char *unit;          /* Real: the unit name (own or from declaredType), NULL if none */
    const fr_unit *unit_def;             /* its <Unit>, NULL if not in UnitDefinitions */
    const fr_display_unit *display_unit; /* NULL if none */
    int line;                            /* line of its element (<ScalarVariable>, <Float64>, <Alias>, ...) */
} fr_variable;

typedef struct fr_cs_capabilities {
    bool needs_execution_tool;
    bool can_handle_variable_step;
    bool can_interpolate_inputs;
    int max_output_derivative_order;
    bool can_run_asynchronuously;
    bool can_be_instantiated_only_once_per_process;
    bool can_not_use_memory_management_functions;
    bool can_get_and_set_fmu_state;
    bool can_serialize_fmu_state;
    bool provides_directional_derivative;
    bool present; /* the FMU has <CoSimulation> (else it is Model Exchange only) */
} fr_cs_capabilities;

/* <ModelExchange>, when the FMU also has that interface. */
typedef struct fr_me_capabilities {
    bool present;
    char *model_identifier;
    bool needs_execution_tool;
    bool completed_integrator_step_not_needed;
    bool can_get_and_set_fmu_state;
    bool provides_directional_derivative;
} fr_me_capabilities;

typedef struct fr_default_experiment {
    bool has_start, has_stop, has_tolerance, has_step;
    double start, stop, tolerance, step;
} fr_default_experiment;

typedef struct fr_model_description {
    char *path; /* for messages */
    char *fmi_version;
    int fmi_major; /* 2 or 3 */
    char *model_name;
    char *guid; /* FMI 2.0 guid, FMI 3.0 instantiationToken */
    char *generation_tool; /* NULL if absent */
    char *model_identifier; /* from <CoSimulation>, or <ModelExchange> without it */
    fr_cs_capabilities cs;
    fr_me_capabilities me;
    size_t n_states;           /* <ModelStructure>: <Derivatives> entries (2.0), <ContinuousStateDerivative> (3.0) */
    size_t n_event_indicators; /* numberOfEventIndicators (2.0), <EventIndicator> entries (3.0) */
    fr_default_experiment experiment;
    fr_unit *units;
    size_t n_units;
    fr_variable *vars;
    size_t n_vars;
} fr_model_description;

/* Parses and checks a modelDescription.xml file; md is zeroed first. On error md holds
 * nothing that needs freeing (it is freed internally). */
int fr_md_load_file(const char *path, fr_model_description *md, fr_error *err);

/* Same, naming the file display_name in messages (e.g. "modelDescription.xml"). */
int fr_md_load_file_as(const char *path, const char *display_name, fr_model_description *md, fr_error *err);

/* Same from memory; name is used in messages (e.g. "modelDescription.xml"). */
int fr_md_load_memory(const char *buf, size_t len, const char *name, fr_model_description *md,
                      fr_error *err);

/* Frees everything; safe on a zeroed struct. */
void fr_md_free(fr_model_description *md);

/* The variable with that exact name, or NULL. */
const fr_variable *fr_md_find(const fr_model_description *md, const char *name);

/* The display unit of the variable's unit with that name, or NULL. */
const fr_display_unit *fr_md_find_display_unit(const fr_variable *v, const char *name);

/* Names as written in modelDescription.xml. */
const char *fr_type_name(fr_type t);
const char *fr_causality_name(fr_causality c);
const char *fr_variability_name(fr_variability v);
const char *fr_initial_name(fr_initial i);

/* Enumeration shares fmi2Integer's get/set functions and value-reference space. */
fr_type fr_base_type(fr_type t);

#endif
