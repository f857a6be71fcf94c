/* coeffset -> vehicle_params. Every derived number (m from W, Vol from B, the n|n| laws of
 * the constant and Healey propeller forms, the prime-system scaling) is computed here from
 * the current entry values, so the files carry only source numbers and an override of one
 * entry propagates to everything derived from it. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "cs_internal.h"

#define TWO_PI 6.28318530717958647692
#define CS_DEEPEST 11000.0 /* m: last row of a generated volume table (full ocean depth) */

#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); return -1; } while (0)

/* SI value through a use. */
double cs_use_value(const coeffset *cs, int u)
{
    const cs_use *us = &cs->u[u];
    double v = cs->e[us->entry].value;
    return us->negate ? -v : v;
}

static double uv(const coeffset *cs, int u, double dflt) { return u >= 0 ? cs_use_value(cs, u) : dflt; }

/* The value an entry contributes to the model: SI, or rho0/2 L^k times the nondim value. */
static double coeff_si(const coeffset *cs, int entry, double rho0, double L)
{
    const cs_entry *e = &cs->e[entry];
    return e->k >= 0 ? e->value * 0.5 * rho0 * pow(L, e->k) : e->value;
}

static const char *ename(const coeffset *cs, int entry) { return cs_str(cs, cs->e[entry].name); }

static int build_hydrostatics(const coeffset *cs, vehicle_params *p, char *err, size_t errlen)
{
    const int f = HY_BUOYANCY;
    if (cs->hy[HY_DENSITY - f] >= 0) {
        p->rho.n = 1;
        p->rho.z[0] = 0.0;
        p->rho.value[0] = cs_use_value(cs, cs->hy[HY_DENSITY - f]);
    } else {
        p->rho.n = cs->nrho;
        for (int i = 0; i < cs->nrho; i++) {
            p->rho.z[i] = cs_use_value(cs, cs->rho_row[i][0]);
            p->rho.value[i] = cs_use_value(cs, cs->rho_row[i][1]);
            if (i > 0 && !(p->rho.z[i] > p->rho.z[i - 1]))
                FAIL("%s: density profile: depth %s = %g must be greater than the row before",
                     cs_str(cs, cs->file), ename(cs, cs->u[cs->rho_row[i][0]].entry), p->rho.z[i]);
        }
    }
    const double rho0 = vehicle_rho_at(p, 0.0); /* the set's reference density */
    double vol0;
    if (cs->hy[HY_VOLUME - f] >= 0) vol0 = cs_use_value(cs, cs->hy[HY_VOLUME - f]);
    else vol0 = cs_use_value(cs, cs->hy[HY_BUOYANCY - f]) / (rho0 * p->g); /* B at the surface */
    for (int i = 0; i < 3; i++) p->rB[i] = cs_use_value(cs, cs->hy[HY_XB - f + i]);

    const int uk = cs->hy[HY_COMPRESSIBILITY - f];
    if (uk < 0) {
        p->volume.n = 1;
        p->volume.z[0] = 0.0;
        p->volume.value[0] = vol0;
        return 0;
    }
    /* Vol(z) = Vol0 (1 - kappa p(z)), p(z) = g int_0^z rho dz. Rows at 0, at every density
     * row below the surface and at CS_DEEPEST; rho is linear between density rows, so the
     * trapezoid rule gives p(z) exactly at the rows. */
    const double kappa = cs_use_value(cs, uk);
    double zs[VEH_MAX_PROFILE];
    int n = 0;
    zs[n++] = 0.0;
    for (int i = 0; i < p->rho.n && n < VEH_MAX_PROFILE - 1; i++)
        if (p->rho.n > 1 && p->rho.z[i] > 0.0 && p->rho.z[i] < CS_DEEPEST) zs[n++] = p->rho.z[i];
    zs[n++] = CS_DEEPEST;
    double pres = 0.0;
    p->volume.n = n;
    for (int i = 0; i < n; i++) {
        if (i > 0)
            pres += p->g * 0.5 * (vehicle_rho_at(p, zs[i - 1]) + vehicle_rho_at(p, zs[i])) *
                    (zs[i] - zs[i - 1]);
        p->volume.z[i] = zs[i];
        p->volume.value[i] = vol0 * (1.0 - kappa * pres);
        if (!(p->volume.value[i] > 0.0))
            FAIL("%s: compressibility %s = %g makes the volume vanish above %g m", cs_str(cs, cs->file),
                 ename(cs, cs->u[uk].entry), kappa, zs[i]);
    }
    return 0;
}

static int build_added_mass(const coeffset *cs, vehicle_params *p, double rho0, double L,
                            char *err, size_t errlen)
{
    int given[6][6];
    memset(given, -1, sizeof given);
    for (int i = 0; i < cs->nma; i++) {
        const cs_added_mass *a = &cs->ma[i];
        const double v = -coeff_si(cs, a->entry, rho0, L);
        const int r = a->row, c = a->col;
        if (given[c][r] >= 0 && r != c) {
            double o = p->MA[c][r];
            if (fabs(o - v) > 1e-9 * (fabs(o) + fabs(v)))
                FAIL("%s: added mass must be symmetric: %s gives M_A(%d,%d) = %g but %s gives "
                     "M_A(%d,%d) = %g; change both", cs_str(cs, cs->file), ename(cs, a->entry),
                     r + 1, c + 1, v, ename(cs, given[c][r]), c + 1, r + 1, o);
        }
        p->MA[r][c] = v;
        given[r][c] = a->entry;
        if (given[c][r] < 0) p->MA[c][r] = v;
    }
    p->added_mass_coriolis_in_terms = cs->ma_coriolis_in_terms;
    return 0;
}

static void build_terms(const coeffset *cs, vehicle_params *p, double rho0, double L)
{
    p->nterms = cs->nterms;
    for (int i = 0; i < cs->nterms; i++) {
        const cs_term *t = &cs->term[i];
        veh_term *o = &p->terms[i];
        memset(o, 0, sizeof *o);
        o->coeff = coeff_si(cs, t->entry, rho0, L) * t->multiplicity;
        o->dof = t->dof;
        o->family = t->family;
        o->nfactors = t->nfactors;
        memcpy(o->factor, t->factor, sizeof o->factor);
    }
}

static void build_crossflow(const coeffset *cs, vehicle_params *p)
{
    veh_crossflow *cf = &p->crossflow;
    if (!cs->cf.present) return;
    const int *s = cs->cf.slot, f = CF_CD;
    cf->kind = cs->cf.kind;
    cf->law = cs->cf.law;
    cf->ngauss = cs->cf.ngauss;
    cf->cd = uv(cs, s[CF_CD - f], 0.0);
    cf->cdy = uv(cs, s[CF_CDY - f], 0.0);
    cf->cdz = uv(cs, s[CF_CDZ - f], 0.0);
    if (cs->cf.kind == CF_MYRING) {
        cf->my_a = uv(cs, s[CF_NOSE_LENGTH - f], 0.0);
        cf->my_a_offset = uv(cs, s[CF_NOSE_OFFSET - f], 0.0);
        cf->my_b = uv(cs, s[CF_MID_LENGTH - f], 0.0);
        cf->my_c = uv(cs, s[CF_TAIL_LENGTH - f], 0.0);
        cf->my_c_offset = uv(cs, s[CF_TAIL_OFFSET - f], 0.0);
        cf->my_n = uv(cs, s[CF_NOSE_EXPONENT - f], 0.0);
        cf->my_theta = uv(cs, s[CF_TAIL_ANGLE - f], 0.0);
        cf->my_d = uv(cs, s[CF_DIAMETER - f], 0.0);
        cf->x_nose = uv(cs, s[CF_NOSE_X - f], 0.0);
    } else {
        cf->nstations = cs->cf.nst;
        for (int i = 0; i < cs->cf.nst; i++) {
            cf->st_x[i] = cs_use_value(cs, cs->cf.st[i][0]);
            cf->st_h[i] = cs_use_value(cs, cs->cf.st[i][1]);
            cf->st_b[i] = cs_use_value(cs, cs->cf.st[i][2]);
        }
    }
    p->enable[VF_CROSSFLOW] = cs->cf.enabled;
}

static int build_propeller(const coeffset *cs, vehicle_params *p, double rho0, double L,
                           char *err, size_t errlen)
{
    veh_propeller *pr = &p->prop;
    if (!cs->prop.present) return 0;
    const int *s = cs->prop.slot, f = PR_DIAMETER;
#define PV(role, d) uv(cs, s[(role) - f], d)
    p->has_propeller = 1;
    pr->n_max = PV(PR_NMAX, 0.0);
    pr->X_uu = PV(PR_HULL_RESISTANCE, 0.0);
    pr->wake = PV(PR_WAKE, 0.0);
    pr->thrust_deduction = PV(PR_THRUST_DEDUCTION, 0.0);
    pr->hand = cs->prop.hand;
    switch (cs->prop.form) {
    case PF_KTKQ: {
        const double D = PV(PR_DIAMETER, 0.0);
        pr->T_nn = rho0 * pow(D, 4) * PV(PR_A1, 0.0);
        pr->T_nU = rho0 * pow(D, 3) * PV(PR_A2, 0.0);
        pr->Q_nn = rho0 * pow(D, 5) * PV(PR_B1, 0.0);
        pr->Q_nU = rho0 * pow(D, 4) * PV(PR_B2, 0.0);
        break;
    }
    case PF_DIRECT:
        pr->T_nn = PV(PR_TNN, 0.0);
        pr->T_nU = PV(PR_TNU, 0.0);
        pr->Q_nn = PV(PR_QNN, 0.0);
        pr->Q_nU = PV(PR_QNU, 0.0);
        break;
    case PF_CONSTANT: {
        /* exact at the nominal speed: T(n0) = thrust, K_hull(n0) = torque */
        const double n0 = PV(PR_NOMINAL_SPEED, 0.0), Q = PV(PR_TORQUE, 0.0);
        if (!(n0 > 0.0)) FAIL("%s: propeller: nominal speed must be > 0", cs_str(cs, cs->file));
        pr->T_nn = PV(PR_THRUST, 0.0) / (n0 * n0);
        pr->Q_nn = fabs(Q) / (n0 * n0);
        pr->hand = Q > 0.0 ? 1.0 : -1.0;
        break;
    }
    default: { /* PF_HEALEY: X = r2 Cd0 (eta|eta| - 1) u^2, eta = eta_gain 2 pi n / u */
        const double r2 = 0.5 * rho0 * L * L, cd0 = PV(PR_CD0, 0.0), eg = PV(PR_ETA_GAIN, 0.0);
        pr->T_nn = r2 * cd0 * eg * eg * TWO_PI * TWO_PI;
        pr->X_uu = -r2 * cd0;
        pr->race_model = 1;
        pr->eta_gain = eg;
        pr->ct_gain = PV(PR_CT_GAIN, 0.0);
        pr->race_L = L;
        pr->hand = -1.0; /* no torque data (Q_nn = 0); the sign is then irrelevant */
        break;
    }
    }
#undef PV
    return 0;
}

static void build_thrusters(const coeffset *cs, vehicle_params *p, double rho0)
{
    p->nthrusters = cs->nthr;
    for (int i = 0; i < cs->nthr; i++) {
        const int *s = cs->thr[i].slot, f = TH_X;
        veh_thruster *t = &p->thr[i];
        memset(t, 0, sizeof *t);
        for (int k = 0; k < 3; k++) {
            t->r[k] = cs_use_value(cs, s[TH_X - f + k]);
            t->e[k] = cs->thr[i].axis[k];
        }
        if (cs->thr[i].form == TF_FORM_KTKQ) {
            const double D = uv(cs, s[TH_DIAMETER - f], 0.0);
            t->T_nn = rho0 * pow(D, 4) * uv(cs, s[TH_A1 - f], 0.0);
            t->T_nU = rho0 * pow(D, 3) * uv(cs, s[TH_A2 - f], 0.0);
        } else {
            t->T_nn = uv(cs, s[TH_TNN - f], 0.0);
            t->T_nU = uv(cs, s[TH_TNU - f], 0.0);
        }
        t->n_max = uv(cs, s[TH_NMAX - f], 0.0);
    }
}

static void build_fins(const coeffset *cs, vehicle_params *p)
{
    p->nfins = cs->nfins;
    for (int i = 0; i < cs->nfins; i++) {
        const int *s = cs->fin[i].slot, f = FN_X;
        veh_fin *o = &p->fins[i];
        memset(o, 0, sizeof *o);
        o->channel = cs->fin[i].channel;
        o->gain = cs->fin[i].gain;
        for (int k = 0; k < 3; k++) {
            o->r[k] = cs_use_value(cs, s[FN_X - f + k]);
            o->axis[k] = cs->fin[i].axis[k];
        }
        o->area = uv(cs, s[FN_AREA - f], 0.0);
        o->cl_alpha = uv(cs, s[FN_LIFT_SLOPE - f], 0.0);
        o->cd0 = uv(cs, s[FN_DRAG_ZERO - f], 0.0);
        o->cd_k = uv(cs, s[FN_DRAG_INDUCED - f], 0.0);
        o->alpha_stall = uv(cs, s[FN_STALL - f], 0.0);
    }
}

static void build_channels(const coeffset *cs, vehicle_params *p)
{
    for (int i = 0; i < p->nterms; i++)
        for (int k = 0; k < p->terms[i].nfactors; k++) {
            int fct = p->terms[i].factor[k];
            if (fct == TF_DR || fct == TF_ABS_DR) p->fin_channel_present[FIN_RUDDER] = 1;
            if (fct == TF_DS || fct == TF_ABS_DS) p->fin_channel_present[FIN_STERN] = 1;
            if (fct == TF_DB || fct == TF_ABS_DB) p->fin_channel_present[FIN_BOW] = 1;
        }
    for (int i = 0; i < p->nfins; i++) p->fin_channel_present[p->fins[i].channel] = 1;
    for (int c = 0; c < FIN_NCHAN; c++) {
        if (!cs->act[c].present) continue;
        const int *s = cs->act[c].slot, f = AC_MAX;
        p->act[c].max = uv(cs, s[AC_MAX - f], 0.0);
        p->act[c].rate_limit = uv(cs, s[AC_RATE_LIMIT - f], 0.0);
        p->act[c].time_constant = uv(cs, s[AC_TIME_CONSTANT - f], 0.0);
    }
}

/* Builds the (unprepared) parameter struct from the current entry values. */
int coeffset_to_params(const coeffset *cs, vehicle_params *p, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (!cs || !p) FAIL("coeffset_to_params: NULL argument");
    vehicle_params_init(p);

    const int f = RB_MASS;
    p->g = cs_use_value(cs, cs->rb[RB_GRAVITY - f]);
    p->m = cs->rb[RB_MASS - f] >= 0 ? cs_use_value(cs, cs->rb[RB_MASS - f])
                                    : cs_use_value(cs, cs->rb[RB_WEIGHT - f]) / p->g;
    for (int i = 0; i < 3; i++) p->rG[i] = cs_use_value(cs, cs->rb[RB_XG - f + i]);
    p->Ixx = cs_use_value(cs, cs->rb[RB_IXX - f]);
    p->Iyy = cs_use_value(cs, cs->rb[RB_IYY - f]);
    p->Izz = cs_use_value(cs, cs->rb[RB_IZZ - f]);
    p->Ixy = uv(cs, cs->rb[RB_IXY - f], 0.0);
    p->Ixz = uv(cs, cs->rb[RB_IXZ - f], 0.0);
    p->Iyz = uv(cs, cs->rb[RB_IYZ - f], 0.0);

    if (build_hydrostatics(cs, p, err, errlen)) return -1;
    const double rho0 = vehicle_rho_at(p, 0.0);
    const double L = uv(cs, cs->scaling_length, 0.0);
    if (build_added_mass(cs, p, rho0, L, err, errlen)) return -1;
    build_terms(cs, p, rho0, L);
    build_crossflow(cs, p);
    if (build_propeller(cs, p, rho0, L, err, errlen)) return -1;
    build_thrusters(cs, p, rho0);
    build_fins(cs, p);
    build_channels(cs, p);
    return 0;
}
