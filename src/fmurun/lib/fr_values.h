/* Values given as text by a user ("--set NAME=VALUE", CSV cells): parsing by the
 * variable's type, with an optional unit suffix on Reals ("15deg", "1500rpm", "0.5 m/s")
 * converted to the variable's unit through its <DisplayUnit> (FMI: display = factor *
 * value + offset, so value = (display - offset) / factor). */
#ifndef FR_VALUES_H
#define FR_VALUES_H

#include <stdbool.h>

#include "fr_error.h"
#include "fr_instance.h"
#include "fr_md.h"

typedef struct fr_value {
    fr_type type;       /* the variable's base type (Enumeration reads as Integer) */
    double real;
    int integer;
    bool boolean;
    const char *string; /* borrowed: points into the parsed text or the FMU's buffer */
} fr_value;

/* Converts x given in unit_name to the variable's own unit. unit_name may be the unit
 * itself (x unchanged) or one of its display units. */
int fr_unit_to_si(const fr_variable *v, const char *unit_name, double x, double *si, fr_error *err);

/* Parses text for variable v: Real "1.5", "90deg", "0.5 m/s"; Integer "42"; Boolean
 * true/false/1/0; String taken verbatim (borrowed, not copied). */
int fr_value_parse(const fr_variable *v, const char *text, fr_value *out, fr_error *err);

/* fmi2Set<Type> of one value. */
fmi2Status fr_value_set(fr_instance *inst, const fr_variable *v, const fr_value *val);

/* fmi2Get<Type> of one value. */
fmi2Status fr_value_get(fr_instance *inst, const fmi2ValueReference vr, fr_type type, fr_value *out);

/* The calls that get and set a value of type t (its base type's), to name them in messages. */
fr_fn fr_value_get_fn(fr_type t);
fr_fn fr_value_set_fn(fr_type t);

/* 0 if the standard lets a host set v before the run starts (parameters, inputs, start
 * values with initial exact/approx); otherwise -1 and the reason. */
int fr_value_settable(const fr_variable *v, fr_error *err);

/* Splits "NAME=VALUE" at the first '='; returns -1 if there is none or NAME is empty.
 * *name is malloc'd; *value points into arg. */
int fr_split_assignment(const char *arg, char **name, const char **value);

#endif
