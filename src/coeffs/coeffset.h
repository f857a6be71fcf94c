/* Coefficient sets: an XML file (schema resources/coeffset.xsd) -> named coefficients ->
 * vehicle_params. The named list is the source of truth: the FMU exposes each entry as a
 * parameter, a user override changes the entry, and coeffset_to_params() rebuilds. */
#ifndef AUV_COEFFSET_H
#define AUV_COEFFSET_H

#include <stddef.h>
#include "../model/vehicle.h"

typedef struct coeffset coeffset;

/* Loads and schema-validates `path` against `xsd_path` (NULL: coeffset.xsd beside the file).
 * On failure returns NULL and writes "file:line: element <tag> "name": problem" into err.
 * Never half-applies: either a complete set (which also passed coeffset_to_params and
 * vehicle_prepare) or NULL. Thread safe; never calls xmlCleanupParser(). */
coeffset *coeffset_load(const char *path, const char *xsd_path, char *err, size_t errlen);

/* coeffset_load for a file that may be one this build has validated already: when its bytes
 * are exactly `known` (known_len bytes, validated against the same schema), the schema is
 * not parsed and applied again, which is most of the cost of loading. Same results. */
coeffset *coeffset_load_known(const char *path, const char *xsd_path, const void *known,
                              size_t known_len, char *err, size_t errlen);

/* Same from a memory buffer (used by the fuzzer); `name` stands for the file in messages
 * and, when xsd_path is NULL, locates coeffset.xsd (its directory). */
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
/* Value in SI (13.6 deg -> 0.2374 rad, 1500 rpm -> 25 rev/s); a non-dimensional entry
 * (coeffset_nondim_scale >= 0) keeps the value as written in the source's terms. */
double coeffset_value(const coeffset *cs, size_t i);
/* Canonical SI unit in base units, e.g. "kg*m/s^2", "kg/(m*rad)", "1/s", "rad"; "" when
 * dimensionless or non-dimensional. Parses back to the same exponents. */
const char *coeffset_unit(const coeffset *cs, size_t i);
const char *coeffset_unit_written(const coeffset *cs, size_t i); /* as written in the file */
/* Exponents of the SI unit in FMI BaseUnit order kg m s A K mol cd rad. */
void coeffset_unit_exponents(const coeffset *cs, size_t i, int exps[8]);
/* The unit as written when it is not coherent SI ("deg", "rpm", "deg/s", ...), else "";
 * with factor: display value = factor * SI value (FMI DisplayUnit factor, offset 0). */
const char *coeffset_display_unit(const coeffset *cs, size_t i);
double coeffset_display_factor(const coeffset *cs, size_t i);
/* k when the entry is non-dimensional (the model uses value * rho/2 * L^k), else -1. */
int coeffset_nondim_scale(const coeffset *cs, size_t i);
const char *coeffset_description(const coeffset *cs, size_t i); /* source / note, may be "" */
/* index of `name`, or -1 */
long coeffset_find(const coeffset *cs, const char *name);
/* Overrides entry i with an SI value (as coeffset_value returns it); rejects NaN/Inf and
 * values the range check of any element using the entry refuses (-1, message in err). */
int coeffset_set(coeffset *cs, size_t i, double value, char *err, size_t errlen);

/* Through-body thrusters of the set (each becomes an FMU input), by name. */
size_t coeffset_thruster_count(const coeffset *cs);
const char *coeffset_thruster_name(const coeffset *cs, size_t i);

/* What an entry feeds in the model, as coeffset_to_params reads it (bits of
 * coeffset_usage.feeds). */
enum {
    CSF_MASS = 1u << 0,        /* the mass as inertia (mass, or weight / g) */
    CSF_WEIGHT = 1u << 1,      /* the weight force m g */
    CSF_GRAVITY = 1u << 2,     /* g itself (the sea's dispersion relation) */
    CSF_CG = 1u << 3,          /* the centre of gravity */
    CSF_INERTIA = 1u << 4,     /* the rigid-body inertia tensor */
    CSF_DENSITY = 1u << 5,     /* the water's density (also the scale of nondimensional entries) */
    CSF_BUOYANCY = 1u << 6,    /* the buoyancy rho g V: volume, or buoyancy, compressibility */
    CSF_CB = 1u << 7,          /* the centre of buoyancy */
    CSF_LENGTH = 1u << 8,      /* the reference length of the nondimensional entries */
    CSF_HULL = 1u << 9,        /* the cross-flow hull: shape, stations, drag coefficients */
    CSF_PROPELLER = 1u << 10,  /* the main propeller and the hull resistance */
    CSF_PROP_NMAX = 1u << 11,  /* the propeller's speed limit */
    CSF_THRUSTER = 1u << 12,   /* a through-body thruster */
    CSF_THR_NMAX = 1u << 13,   /* a thruster's speed limit */
    CSF_FIN = 1u << 14,        /* a lift/drag fin */
    CSF_ACTUATOR = 1u << 15,   /* a fin actuator's limit, rate or lag */
    CSF_ADDED_MASS = 1u << 16, /* an added-mass entry in the Munk forces of the steady run (a
                                  translational row or column) */
    CSF_ADDED_MASS_ROT = 1u << 17, /* an added-mass entry that acts only with rates and
                                      accelerations (between two rotations, or Munk terms
                                      given as terms: coriolis="inTerms") */
    CSF_TERM = 1u << 18,       /* the coefficient of a term (families in term_families) */
    CSF_TERM_STEADY = 1u << 19, /* ... of a term without an angular-rate factor */
    CSF_PROP_NSCALE = 1u << 20  /* the propeller's speed scale (thrust and torque functions of
                                   n times it) */
};
typedef struct {
    unsigned feeds;            /* CSF_* */
    unsigned term_families;    /* bit per VF_* family of its terms */
    unsigned steady_channels;  /* bit per fin channel a deflection factor of one of its
                                  terms without a rate factor names */
    int steady_unchannelled;   /* one of its terms has neither a rate nor a deflection factor */
    int nondim;                /* scaled by rho0/2 L^k */
} coeffset_usage;

/* How entry i feeds the model (all zero for an entry nothing reads). */
void coeffset_entry_usage(const coeffset *cs, size_t i, coeffset_usage *u);

/* Builds the parameter struct (not yet prepared) from the entries; -1 with message on a
 * physically invalid combination. Enable flags are set to the set's defaults. */
int coeffset_to_params(const coeffset *cs, vehicle_params *p, char *err, size_t errlen);

#endif
