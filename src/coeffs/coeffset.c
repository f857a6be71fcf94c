/* Public accessors of a loaded coefficient set: names, SI values and units for the FMU's
 * parameter list, overrides with the same range checks as the loader, clone and free. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cs_internal.h"

/* Frees a set (NULL is fine). */
void coeffset_free(coeffset *cs)
{
    if (!cs) return;
    free(cs->pool);
    free(cs->e);
    free(cs->u);
    free(cs);
}

/* Deep copy; NULL on allocation failure. */
coeffset *coeffset_clone(const coeffset *cs)
{
    if (!cs) return NULL;
    coeffset *c = malloc(sizeof *c);
    if (!c) return NULL;
    *c = *cs;
    c->pool = malloc(cs->pool_cap ? cs->pool_cap : 1);
    c->e = malloc((cs->cap_e ? cs->cap_e : 1) * sizeof *c->e);
    c->u = malloc((cs->cap_u ? cs->cap_u : 1) * sizeof *c->u);
    if (!c->pool || !c->e || !c->u) {
        coeffset_free(c);
        return NULL;
    }
    memcpy(c->pool, cs->pool, cs->pool_len);
    if (cs->ne) memcpy(c->e, cs->e, cs->ne * sizeof *c->e);
    if (cs->nu) memcpy(c->u, cs->u, cs->nu * sizeof *c->u);
    return c;
}

/* Vehicle name of the root element. */
const char *coeffset_vehicle(const coeffset *cs) { return cs ? cs_str(cs, cs->vehicle) : ""; }

/* Text of <source>. */
const char *coeffset_source(const coeffset *cs) { return cs ? cs_str(cs, cs->source) : ""; }

/* Number of named entries. */
size_t coeffset_count(const coeffset *cs) { return cs ? cs->ne : 0; }

static const cs_entry *entry(const coeffset *cs, size_t i) { return (cs && i < cs->ne) ? &cs->e[i] : NULL; }

/* Name of entry i ("" out of range). */
const char *coeffset_name(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return e ? cs_str(cs, e->name) : "";
}

/* SI value of entry i (NaN out of range). */
double coeffset_value(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return e ? e->value : NAN;
}

/* Canonical SI unit of entry i. */
const char *coeffset_unit(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return e ? cs_str(cs, e->si_unit) : "";
}

/* Unit string as written in the file. */
const char *coeffset_unit_written(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return e ? cs_str(cs, e->unit) : "";
}

/* FMI BaseUnit exponents kg m s A K mol cd rad. */
void coeffset_unit_exponents(const coeffset *cs, size_t i, int exps[8])
{
    for (int k = 0; k < 8; k++) exps[k] = 0;
    const cs_entry *e = entry(cs, i);
    if (!e) return;
    exps[0] = e->e[UD_KG];
    exps[1] = e->e[UD_M];
    exps[2] = e->e[UD_S];
    exps[7] = e->e[UD_RAD];
}

/* Written unit when it differs from SI by a factor, else "". */
const char *coeffset_display_unit(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return (e && e->display) ? cs_str(cs, e->unit) : "";
}

/* display value = factor * SI value. */
double coeffset_display_factor(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return (e && e->display) ? 1.0 / e->scale : 1.0;
}

/* k of the rho/2 L^k scaling, -1 for a dimensional entry. */
int coeffset_nondim_scale(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return e ? e->k : -1;
}

/* "source; note" of entry i. */
const char *coeffset_description(const coeffset *cs, size_t i)
{
    const cs_entry *e = entry(cs, i);
    return e ? cs_str(cs, e->desc) : "";
}

/* Index of an entry by name, -1 if none. */
long coeffset_find(const coeffset *cs, const char *name)
{
    if (!cs || !name) return -1;
    for (size_t i = 0; i < cs->ne; i++)
        if (strcmp(cs_str(cs, cs->e[i].name), name) == 0) return (long)i;
    return -1;
}

/* Override with the range checks of every element that uses the entry. */
int coeffset_set(coeffset *cs, size_t i, double value, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    cs_entry *e = (cs && i < cs->ne) ? &cs->e[i] : NULL;
    if (!e) {
        if (err && errlen) snprintf(err, errlen, "coeffset_set: no entry %zu", i);
        return -1;
    }
    const char *name = cs_str(cs, e->name);
    if (!isfinite(value)) {
        if (err && errlen) snprintf(err, errlen, "%s: value must be a finite number", name);
        return -1;
    }
    for (size_t k = 0; k < cs->nu; k++) {
        const cs_use *u = &cs->u[k];
        if (u->entry != (int)i) continue;
        const cs_role *r = cs_role_get(u->role);
        const double v = u->negate ? -value : value;
        const char *why = cs_range_check(r->range, v);
        if (why) {
            if (err && errlen)
                snprintf(err, errlen, "%s = %g %s: %s (used by <%s> at %s:%d)", name, value,
                         cs_str(cs, e->si_unit), why, r->tag, cs_str(cs, cs->file), u->line);
            return -1;
        }
    }
    e->value = value;
    return 0;
}

/* Through-body thrusters, each an FMU input. */
size_t coeffset_thruster_count(const coeffset *cs) { return cs ? (size_t)cs->nthr : 0; }

/* Name of thruster i ("" out of range). */
const char *coeffset_thruster_name(const coeffset *cs, size_t i)
{
    return (cs && i < (size_t)cs->nthr) ? cs_str(cs, cs->thr[i].name) : "";
}
