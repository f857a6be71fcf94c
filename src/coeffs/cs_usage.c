/* What each entry of a set feeds in the model: the reading of coeffset_to_params
 * (cs_params.c) turned around, per entry. */
#include "cs_internal.h"

#include <string.h>

/* Adds feeds to the entry behind use u (nothing for an absent use). */
static void mark(const coeffset *cs, int u, size_t entry, unsigned feeds, unsigned *out)
{
    if (u >= 0 && (size_t)cs->u[u].entry == entry)
        *out |= feeds;
}

static unsigned rigid_feeds(const coeffset *cs, size_t i)
{
    unsigned f = 0;
    const int *rb = cs->rb, o = RB_MASS;
    const int mass_given = rb[RB_MASS - o] >= 0;
    /* m = mass, or weight / g; the weight force is m g */
    mark(cs, rb[RB_MASS - o], i, CSF_MASS | CSF_WEIGHT, &f);
    if (!mass_given)
        mark(cs, rb[RB_WEIGHT - o], i, CSF_MASS | CSF_WEIGHT, &f);
    mark(cs, rb[RB_GRAVITY - o], i, (mass_given ? CSF_WEIGHT : CSF_MASS) | CSF_GRAVITY, &f);
    for (int k = RB_XG; k <= RB_ZG; k++)
        mark(cs, rb[k - o], i, CSF_CG, &f);
    for (int k = RB_IXX; k <= RB_IYZ; k++)
        mark(cs, rb[k - o], i, CSF_INERTIA, &f);
    /* the buoyancy rho g V: V given, or B / (rho0 g) at the surface (g cancels then) */
    const int *hy = cs->hy, h = HY_BUOYANCY;
    if (hy[HY_VOLUME - h] >= 0 || hy[HY_COMPRESSIBILITY - h] >= 0)
        mark(cs, rb[RB_GRAVITY - o], i, CSF_BUOYANCY, &f);
    return f;
}

static unsigned hydro_feeds(const coeffset *cs, size_t i)
{
    unsigned f = 0;
    const int *hy = cs->hy, o = HY_BUOYANCY;
    mark(cs, hy[HY_DENSITY - o], i, CSF_DENSITY, &f);
    for (int r = 0; r < cs->nrho; r++) {
        mark(cs, cs->rho_row[r][0], i, CSF_DENSITY, &f);
        mark(cs, cs->rho_row[r][1], i, CSF_DENSITY, &f);
    }
    if (hy[HY_VOLUME - o] >= 0)
        mark(cs, hy[HY_VOLUME - o], i, CSF_BUOYANCY, &f);
    else
        mark(cs, hy[HY_BUOYANCY - o], i, CSF_BUOYANCY, &f);
    mark(cs, hy[HY_COMPRESSIBILITY - o], i, CSF_BUOYANCY, &f);
    for (int k = HY_XB; k <= HY_ZB; k++)
        mark(cs, hy[k - o], i, CSF_CB, &f);
    mark(cs, cs->scaling_length, i, CSF_LENGTH, &f);
    return f;
}

static unsigned part_feeds(const coeffset *cs, size_t i)
{
    unsigned f = 0;
    if (cs->cf.present) {
        for (int k = 0; k < CS_CF_N; k++)
            mark(cs, cs->cf.slot[k], i, CSF_HULL, &f);
        for (int s = 0; s < cs->cf.nst; s++)
            for (int c = 0; c < 3; c++)
                mark(cs, cs->cf.st[s][c], i, CSF_HULL, &f);
    }
    if (cs->prop.present)
        for (int k = 0; k < CS_PR_N; k++) {
            /* the nominal speed of the constant form and Healey's eta gain only scale n:
               thrust and torque are functions of n / n_nominal, of eta_gain n */
            const int role = PR_DIAMETER + k;
            const int nscale = (role == PR_NOMINAL_SPEED && cs->prop.form == PF_CONSTANT) ||
                               (role == PR_ETA_GAIN && cs->prop.form == PF_HEALEY);
            mark(cs, cs->prop.slot[k], i,
                 role == PR_NMAX ? CSF_PROP_NMAX : nscale ? CSF_PROP_NSCALE : CSF_PROPELLER, &f);
        }
    for (int t = 0; t < cs->nthr; t++)
        for (int k = 0; k < CS_TH_N; k++)
            mark(cs, cs->thr[t].slot[k], i, TH_X + k == TH_NMAX ? CSF_THR_NMAX : CSF_THRUSTER,
                 &f);
    for (int n = 0; n < cs->nfins; n++)
        for (int k = 0; k < CS_FN_N; k++)
            mark(cs, cs->fin[n].slot[k], i, CSF_FIN, &f);
    for (int c = 0; c < FIN_NCHAN; c++)
        if (cs->act[c].present)
            for (int k = 0; k < CS_AC_N; k++)
                mark(cs, cs->act[c].slot[k], i, CSF_ACTUATOR, &f);
    return f;
}

void coeffset_entry_usage(const coeffset *cs, size_t i, coeffset_usage *u)
{
    memset(u, 0, sizeof *u);
    if (!cs || i >= cs->ne)
        return;
    u->feeds = rigid_feeds(cs, i) | hydro_feeds(cs, i) | part_feeds(cs, i);
    /* with coriolis="inTerms" the Munk terms are terms of their own: the matrix is then the
       accelerations' and the current's (with rates) only, as between two rotations */
    for (int k = 0; k < cs->nma; k++)
        if ((size_t)cs->ma[k].entry == i)
            u->feeds |= (cs->ma[k].row >= 3 && cs->ma[k].col >= 3) || cs->ma_coriolis_in_terms
                            ? CSF_ADDED_MASS_ROT : CSF_ADDED_MASS;
    for (int k = 0; k < cs->nterms; k++) {
        const cs_term *t = &cs->term[k];
        if ((size_t)t->entry != i)
            continue;
        int rate = 0;
        unsigned ch = 0;
        for (int j = 0; j < t->nfactors; j++) {
            const int fc = t->factor[j];
            rate |= (fc >= TF_P && fc <= TF_R) || (fc >= TF_ABS_P && fc <= TF_ABS_R);
            if (fc >= TF_DR && fc <= TF_DB)
                ch |= 1u << (fc - TF_DR);
            if (fc >= TF_ABS_DR && fc <= TF_ABS_DB)
                ch |= 1u << (fc - TF_ABS_DR);
        }
        u->feeds |= rate ? CSF_TERM : CSF_TERM | CSF_TERM_STEADY;
        if (!rate) {
            u->steady_channels |= ch;
            u->steady_unchannelled |= ch == 0;
        }
        u->term_families |= 1u << t->family;
    }
    u->nondim = cs->e[i].k >= 0;
}
