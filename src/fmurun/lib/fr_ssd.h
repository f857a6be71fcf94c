/* SystemStructure.ssd (SSP 1.0) read with libxml2: the components of one system (name,
 * FMU source, declared connectors, parameter bindings from inline or external SSV
 * ParameterValues), the connections between them, the unit definitions, the
 * DefaultExperiment and the base step of an OSP annotation. Checked here: everything that
 * needs no FMU (unique names, connections naming existing components and declared
 * connectors, output -> input direction, matching declared types, one source per input).
 * Checks against the FMUs themselves are done by fr_system. Messages name file and line. */
#ifndef FR_SSD_H
#define FR_SSD_H

#include <stdbool.h>
#include <stddef.h>

#include "fr_error.h"
#include "fr_md.h"

typedef enum {
    FR_KIND_INPUT,
    FR_KIND_OUTPUT,
    FR_KIND_INOUT,
    FR_KIND_PARAMETER,
    FR_KIND_CALCULATED_PARAMETER
} fr_ssd_kind;

typedef struct fr_ssd_connector {
    char *name;
    fr_ssd_kind kind;
    bool has_type; /* a type element (ssc:Real, ...) was given */
    fr_type type;
    char *unit; /* NULL if not given */
    int line;
} fr_ssd_connector;

/* One ssv:Parameter: the value as written (Boolean "true"/"false", numbers as text). */
typedef struct fr_ssd_parameter {
    char *name;
    fr_type type;
    char *value;
    char *unit;  /* ssv:Real unit, NULL if none */
    char *where; /* "file:line" for messages */
} fr_ssd_parameter;

typedef struct fr_ssd_component {
    char *name;
    char *source; /* as written */
    char *path;   /* resolved file or folder on disk */
    fr_ssd_connector *connectors;
    size_t n_connectors;
    fr_ssd_parameter *params;
    size_t n_params;
    int line;
} fr_ssd_component;

typedef struct fr_ssd_connection {
    size_t from, from_conn; /* component index, connector index (an output) */
    size_t to, to_conn;     /* component index, connector index (an input) */
    bool has_linear;        /* ssc:LinearTransformation: end = factor * start + offset */
    double factor, offset;
    bool suppress_unit_conversion;
    int line;
} fr_ssd_connection;

/* ssc:Unit: value in SI base units = factor * value + offset, with these exponents. */
typedef struct fr_ssd_unit {
    char *name;
    int exp[8]; /* kg m s A K mol cd rad */
    double factor, offset;
} fr_ssd_unit;

typedef struct fr_ssd {
    char *path; /* for messages */
    char *name; /* of the system */
    fr_ssd_component *components;
    size_t n_components;
    fr_ssd_connection *connections;
    size_t n_connections;
    fr_ssd_unit *units;
    size_t n_units;
    bool has_start, has_stop, has_step;
    double start, stop, step; /* DefaultExperiment; step from the OSP annotation */
    char *step_origin;        /* which annotation gave the step, for notes */
} fr_ssd;

/* How sources (FMUs, .ssv files) are resolved: against base_dir; with confined (an .ssp)
 * a source must be a relative path inside base_dir, without '..' or a URI scheme. */
typedef struct fr_ssd_resolve {
    const char *base_dir;
    bool confined;
} fr_ssd_resolve;

/* Parses and checks path; display names it in messages. s is zeroed first; on error it
 * holds nothing that needs freeing. */
int fr_ssd_load(const char *path, const char *display, const fr_ssd_resolve *res, fr_ssd *s, fr_error *err);

/* Frees everything; safe on a zeroed struct. */
void fr_ssd_free(fr_ssd *s);

/* Index of the component named name, or -1. */
long fr_ssd_find_component(const fr_ssd *s, const char *name);

/* Index of the connector named name in component c, or -1. */
long fr_ssd_find_connector(const fr_ssd_component *c, const char *name);

/* The factor and offset that convert a value in unit from to unit to (to = f * from + o)
 * through the system's ssc:Unit definitions; -1 (err set) if a unit is undefined or the
 * two have different base-unit exponents. */
int fr_ssd_unit_conversion(const fr_ssd *s, const char *from, const char *to, double *f, double *o, fr_error *err);

/* "input", "output", ... as written in the .ssd. */
const char *fr_ssd_kind_name(fr_ssd_kind k);

#endif
