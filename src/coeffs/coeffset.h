/* Coefficient sets: an XML file (schema resources/coeffset.xsd) -> named coefficients ->
 * vehicle_params. The named list is the source of truth: the FMU exposes each entry as a
 * parameter, a user override changes the entry, and coeffset_to_params() rebuilds. */
#ifndef AUV_COEFFSET_H
#define AUV_COEFFSET_H

#include <stddef.h>
#include "../model/vehicle.h"

typedef struct coeffset coeffset;

/* Loads and schema-validates `path` against `xsd_path` (NULL: coeffset.xsd beside the file).
 * On failure returns NULL and writes "file:line: element <name>: problem" into err.
 * Never half-applies: either a complete set or NULL. */
coeffset *coeffset_load(const char *path, const char *xsd_path, char *err, size_t errlen);

/* Same from a memory buffer (used by the fuzzer); `name` stands for the file in messages. */
coeffset *coeffset_load_memory(const char *buf, size_t len, const char *name,
                               const char *xsd_path, char *err, size_t errlen);

void coeffset_free(coeffset *cs);
coeffset *coeffset_clone(const coeffset *cs);

/* Vehicle name (e.g. "REMUS100") and source citation of the set. */
const char *coeffset_vehicle(const coeffset *cs);
const char *coeffset_source(const coeffset *cs);

/* The named numeric entries, in file order. */
size_t coeffset_count(const coeffset *cs);
const char *coeffset_name(const coeffset *cs, size_t i);
double coeffset_value(const coeffset *cs, size_t i);
const char *coeffset_unit(const coeffset *cs, size_t i);        /* as written in the file */
const char *coeffset_description(const coeffset *cs, size_t i); /* source / note, may be "" */
/* index of `name`, or -1 */
long coeffset_find(const coeffset *cs, const char *name);
/* Overrides entry i; rejects NaN/Inf and values the entry's range check refuses (-1). */
int coeffset_set(coeffset *cs, size_t i, double value, char *err, size_t errlen);

/* Through-body thrusters of the set (each becomes an FMU input), by name. */
size_t coeffset_thruster_count(const coeffset *cs);
const char *coeffset_thruster_name(const coeffset *cs, size_t i);

/* Builds the parameter struct (not yet prepared) from the entries; -1 with message on a
 * physically invalid combination. Enable flags are set to the set's defaults. */
int coeffset_to_params(const coeffset *cs, vehicle_params *p, char *err, size_t errlen);

#endif
