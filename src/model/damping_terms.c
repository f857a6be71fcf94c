/* Data-driven force terms: each term is coeff * (product of evaluated factors), added to
 * the row of its own family, so one loop serves damping, coefficient-form fins and the
 * propeller-race terms. The factors are evaluated once per call by kin_context(). */
#include "forces.h"

/* Immersion of the fins a coefficient-form fin term belongs to: the channel of its first
 * deflection factor (a term without one, e.g. a race term, counts as stern planes). */
static double fin_term_wet(const veh_ctx *c, const veh_term *t)
{
    for (int k = 0; k < t->nfactors; k++) {
        const int f = t->factor[k];
        if (f >= TF_DR && f <= TF_DB) return c->chan_wet[f - TF_DR];
        if (f >= TF_ABS_DR && f <= TF_ABS_DB) return c->chan_wet[f - TF_ABS_DR];
    }
    return c->chan_wet[FIN_STERN];
}

static inline double term_value(const veh_ctx *c, const veh_term *t)
{
    double v = t->coeff;
    for (int k = 0; k < t->nfactors; k++) v *= c->factor[t->factor[k]];
    return v;
}

int term_factor_is_deflection(int f)
{
    return (f >= TF_DR && f <= TF_DB) || (f >= TF_ABS_DR && f <= TF_ABS_DB);
}

void term_table_row(const vehicle_params *p, const veh_ctx *c, int family, double row[6])
{
    for (int k = 0; k < 6; k++) row[k] = 0.0;
    if (!p->enable[family]) return;
    const veh_term *t = p->terms;
    const veh_term *end = t + p->nterms;
    for (; t < end; t++)
        if (t->family == family) row[t->dof] += term_value(c, t);
    if (family != VF_FINS || !c->surfaced) return;
    for (t = p->terms; t < end; t++)
        if (t->family == VF_FINS) row[t->dof] -= (1.0 - fin_term_wet(c, t)) * term_value(c, t);
}

/* Adds every table term of an enabled family to tau[family][dof]. Disabled families are
 * skipped here because this one call feeds several families at once. At the surface a
 * second pass takes the dry part of each fin term off again (the submerged loop stays as
 * it was: same results, no per-term test). */
void term_table_forces(const vehicle_params *p, const veh_ctx *c, double tau[VF_COUNT][6])
{
    const veh_term *t = p->terms;
    const veh_term *end = t + p->nterms;
    for (; t < end; t++) {
        if (!p->enable[t->family]) continue;
        tau[t->family][t->dof] += term_value(c, t);
    }
    if (!c->surfaced || !p->enable[VF_FINS]) return;
    for (t = p->terms; t < end; t++)
        if (t->family == VF_FINS) tau[VF_FINS][t->dof] -= (1.0 - fin_term_wet(c, t)) * term_value(c, t);
}
