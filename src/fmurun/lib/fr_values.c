/* Text values and units (see fr_values.h). */
#include "fr_values.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/* Copies s without surrounding blanks into buf (truncating). */
static void trim_copy(const char *s, char *buf, size_t size)
{
    while (is_space(*s)) s++;
    size_t n = strlen(s);
    while (n > 0 && is_space(s[n - 1])) n--;
    if (n >= size) n = size - 1;
    memcpy(buf, s, n);
    buf[n] = '\0';
}

static void list_units(const fr_variable *v, char *buf, size_t size)
{
    size_t used = (size_t)snprintf(buf, size, "%s", v->unit);
    for (size_t i = 0; v->unit_def && i < v->unit_def->n_display && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, ", %s", v->unit_def->display[i].name);
}

int fr_unit_to_si(const fr_variable *v, const char *unit_name, double x, double *si, fr_error *err)
{
    if (!v->unit) {
        fr_error_set(err, "variable '%s' has no unit, so a value in '%s' cannot be converted", v->name, unit_name);
        return -1;
    }
    if (strcmp(unit_name, v->unit) == 0) {
        *si = x;
        return 0;
    }
    const fr_display_unit *du = fr_md_find_display_unit(v, unit_name);
    if (!du) {
        char units[256];
        list_units(v, units, sizeof units);
        fr_error_set(err, "variable '%s' is in %s; '%s' is neither that unit nor one of its display units (accepted: %s)",
                     v->name, v->unit, unit_name, units);
        return -1;
    }
    *si = (x - du->offset) / du->factor;
    return 0;
}

int fr_value_parse(const fr_variable *v, const char *text, fr_value *out, fr_error *err)
{
    memset(out, 0, sizeof *out);
    out->type = fr_base_type(v->type);
    char buf[256];
    switch (out->type) {
    case FR_REAL: {
        const char *p = text;
        while (is_space(*p)) p++;
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p) {
            fr_error_set(err, "'%s' is not a number (variable '%s' is Real)", text, v->name);
            return -1;
        }
        if (errno == ERANGE && (x > 1.0 || x < -1.0)) {
            fr_error_set(err, "'%s' is out of range for a Real (variable '%s')", text, v->name);
            return -1;
        }
        trim_copy(end, buf, sizeof buf);
        if (buf[0] == '\0') {
            out->real = x;
            return 0;
        }
        return fr_unit_to_si(v, buf, x, &out->real, err);
    }
    case FR_INTEGER: {
        trim_copy(text, buf, sizeof buf);
        char *end;
        errno = 0;
        long x = strtol(buf, &end, 10);
        if (end == buf || *end || errno == ERANGE || x < INT_MIN || x > INT_MAX) {
            fr_error_set(err, "'%s' is not an Integer (variable '%s' is %s)", text, v->name, fr_type_name(v->type));
            return -1;
        }
        out->integer = (int)x;
        return 0;
    }
    case FR_BOOLEAN:
        trim_copy(text, buf, sizeof buf);
        if (strcasecmp(buf, "true") == 0 || strcmp(buf, "1") == 0) {
            out->boolean = true;
            return 0;
        }
        if (strcasecmp(buf, "false") == 0 || strcmp(buf, "0") == 0) {
            out->boolean = false;
            return 0;
        }
        fr_error_set(err, "'%s' is not a Boolean (variable '%s': use true, false, 1 or 0)", text, v->name);
        return -1;
    case FR_STRING:
    case FR_ENUMERATION:
        out->string = text;
        return 0;
    }
    return -1;
}

fmi2Status fr_value_set(fr_instance *inst, const fr_variable *v, const fr_value *val)
{
    const fmi2ValueReference vr = v->vr;
    switch (fr_base_type(v->type)) {
    case FR_REAL: return fr_set_real(inst, &vr, 1, &val->real);
    case FR_INTEGER: {
        const fmi2Integer x = val->integer;
        return fr_set_integer(inst, &vr, 1, &x);
    }
    case FR_BOOLEAN: {
        const fmi2Boolean b = val->boolean ? fmi2True : fmi2False;
        return fr_set_boolean(inst, &vr, 1, &b);
    }
    default: {
        const fmi2String s = val->string;
        return fr_set_string(inst, &vr, 1, &s);
    }
    }
}

fmi2Status fr_value_get(fr_instance *inst, const fmi2ValueReference vr, fr_type type, fr_value *out)
{
    memset(out, 0, sizeof *out);
    out->type = fr_base_type(type);
    fmi2Status s;
    switch (out->type) {
    case FR_REAL: return fr_get_real(inst, &vr, 1, &out->real);
    case FR_INTEGER: return fr_get_integer(inst, &vr, 1, &out->integer);
    case FR_BOOLEAN: {
        fmi2Boolean b = fmi2False;
        s = fr_get_boolean(inst, &vr, 1, &b);
        out->boolean = b != fmi2False;
        return s;
    }
    default: {
        fmi2String str = NULL;
        s = fr_get_string(inst, &vr, 1, &str);
        out->string = str;
        return s;
    }
    }
}

int fr_value_settable(const fr_variable *v, fr_error *err)
{
    if (v->variability == FR_VAR_CONSTANT) {
        fr_error_set(err, "variable '%s' is a constant and cannot be set", v->name);
        return -1;
    }
    if (v->causality == FR_CAUS_INDEPENDENT) {
        fr_error_set(err, "variable '%s' is the independent variable (time); use --start", v->name);
        return -1;
    }
    if (v->causality == FR_CAUS_PARAMETER || v->causality == FR_CAUS_INPUT) return 0;
    if (v->initial == FR_INIT_EXACT || v->initial == FR_INIT_APPROX) return 0;
    fr_error_set(err, "variable '%s' (causality=%s, initial=%s) is computed by the FMU and cannot be set", v->name,
                 fr_causality_name(v->causality), fr_initial_name(v->initial));
    return -1;
}

int fr_split_assignment(const char *arg, char **name, const char **value)
{
    const char *eq = strchr(arg, '=');
    *name = NULL;
    *value = NULL;
    if (!eq || eq == arg) return -1;
    size_t n = (size_t)(eq - arg);
    while (n > 0 && is_space(arg[n - 1])) n--;
    size_t b = 0;
    while (b < n && is_space(arg[b])) b++;
    if (b == n) return -1;
    *name = malloc(n - b + 1);
    if (!*name) return -1;
    memcpy(*name, arg + b, n - b);
    (*name)[n - b] = '\0';
    *value = eq + 1;
    return 0;
}

fr_fn fr_value_get_fn(fr_type t)
{
    switch (fr_base_type(t)) {
    case FR_REAL: return FR_FN_GET_REAL;
    case FR_BOOLEAN: return FR_FN_GET_BOOLEAN;
    case FR_STRING: return FR_FN_GET_STRING;
    default: return FR_FN_GET_INTEGER;
    }
}

fr_fn fr_value_set_fn(fr_type t)
{
    switch (fr_base_type(t)) {
    case FR_REAL: return FR_FN_SET_REAL;
    case FR_BOOLEAN: return FR_FN_SET_BOOLEAN;
    case FR_STRING: return FR_FN_SET_STRING;
    default: return FR_FN_SET_INTEGER;
    }
}
