/* Data-driven force terms: each term is coeff * (product of evaluated factors), added to
 * the row of its own family, so one loop serves damping, coefficient-form fins and the
 * propeller-race terms. The factors are evaluated once per call by kin_context(). */
#include "forces.h"

/* Adds every table term of an enabled family to tau[family][dof]. Disabled families are
 * skipped here because this one call feeds several families at once. */
void term_table_forces(const vehicle_params *p, const veh_ctx *c, double tau[VF_COUNT][6])
{
    const veh_term *t = p->terms;
    const veh_term *end = t + p->nterms;
    for (; t < end; t++) {
        if (!p->enable[t->family]) continue;
        double v = t->coeff;
        for (int k = 0; k < t->nfactors; k++) v *= c->factor[t->factor[k]];
        tau[t->family][t->dof] += v;
    }
}
