/* Term table: coeff * product of factors, each term into the row of its family; checked
 * against hand-written formulas, directly and through the full model's factor evaluation. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static void add_term(vehicle_params *p, int family, int dof, double coeff, int nf, const int *f)
{
    veh_term *t = &p->terms[p->nterms++];
    t->coeff = coeff;
    t->family = (unsigned char)family;
    t->dof = (unsigned char)dof;
    t->nfactors = (unsigned char)nf;
    for (int i = 0; i < nf; i++) t->factor[i] = (unsigned char)f[i];
}

#define TERM(fam, dof, c, ...) do { const int f_[] = { __VA_ARGS__ }; \
    add_term(p, fam, dof, c, (int)(sizeof f_ / sizeof f_[0]), f_); } while (0)

/* The REMUS-like and NPS-like term set used by both checks. */
static void build_terms(vehicle_params *p)
{
    TERM(VF_DAMPING, 1, -1310.0, TF_V, TF_ABS_V);                 /* Yvv v|v| */
    TERM(VF_DAMPING, 1, -28.6, TF_U, TF_V);                       /* Yuv u v */
    TERM(VF_DAMPING, 2, -75.0, TF_W, TF_VW);                      /* Zw|w| w sqrt(v^2+w^2) */
    TERM(VF_DAMPING, 1, -3.5, TF_V, TF_V, TF_V);                  /* cubic Yvvv v^3 */
    TERM(VF_DAMPING, 5, -94.0, TF_R, TF_ABS_R);                   /* Nrr r|r| */
    TERM(VF_DAMPING, 3, -0.13, TF_P, TF_ABS_P);                   /* Kpp p|p| */
    TERM(VF_DAMPING, 0, -0.4, TF_SPEED, TF_U);                    /* X speed u */
    TERM(VF_FINS, 1, 9.64, TF_U, TF_U, TF_DR);                    /* Yuudr u^2 dr */
    TERM(VF_FINS, 4, -6.15, TF_U, TF_U, TF_DS);                   /* Muuds u^2 ds */
    TERM(VF_FINS, 0, -2.0, TF_U, TF_U, TF_DS, TF_DS);             /* Xdsds u^2 ds^2 */
    TERM(VF_FINS, 5, 0.7, TF_ABS_DB, TF_U);                       /* |db| u */
    TERM(VF_PROPULSION, 2, -0.9, TF_U, TF_Q, TF_EPS);             /* Zqn u q eps */
    TERM(VF_PROPULSION, 0, 0.02, TF_ABS_N, TF_N);                 /* n|n| */
    TERM(VF_DAMPING, 4, 2.5, TF_ABS_U, TF_ABS_W, TF_ABS_Q, TF_ABS_V, TF_U, TF_V); /* 6 factors */
}

/* The same forces written out by hand. */
static void hand(double u, double v, double w, double p, double q, double r, double dr,
                 double ds, double db, double n, double eps, double D[6], double F[6], double P[6])
{
    for (int i = 0; i < 6; i++) D[i] = F[i] = P[i] = 0.0;
    D[1] = -1310.0 * v * fabs(v) - 28.6 * u * v - 3.5 * v * v * v;
    D[2] = -75.0 * w * sqrt(v * v + w * w);
    D[5] = -94.0 * r * fabs(r);
    D[3] = -0.13 * p * fabs(p);
    D[0] = -0.4 * sqrt(u * u + v * v + w * w) * u;
    D[4] = 2.5 * fabs(u) * fabs(w) * fabs(q) * fabs(v) * u * v;
    F[1] = 9.64 * u * u * dr;
    F[4] = -6.15 * u * u * ds;
    F[0] = -2.0 * u * u * ds * ds;
    F[5] = 0.7 * fabs(db) * u;
    P[2] = -0.9 * u * q * eps;
    P[0] = 0.02 * n * fabs(n);
}

int main(void)
{
    vehicle_params P, *p = &P;
    vehicle_params_init(p);
    build_terms(p);

    /* --- direct: factors filled by hand */
    {
        const double u = 1.4, v = -0.23, w = 0.17, pp = 0.3, q = -0.12, r = 0.21;
        const double dr = 0.1, ds = -0.05, db = -0.07, n = -12.0, eps = 0.37;
        veh_ctx c;
        memset(&c, 0, sizeof c);
        double *f = c.factor;
        const double nu[6] = { u, v, w, pp, q, r };
        for (int i = 0; i < 6; i++) { f[TF_U + i] = nu[i]; f[TF_ABS_U + i] = fabs(nu[i]); }
        f[TF_VW] = sqrt(v * v + w * w);
        f[TF_SPEED] = sqrt(u * u + v * v + w * w);
        f[TF_DR] = dr; f[TF_DS] = ds; f[TF_DB] = db;
        f[TF_ABS_DR] = fabs(dr); f[TF_ABS_DS] = fabs(ds); f[TF_ABS_DB] = fabs(db);
        f[TF_N] = n; f[TF_ABS_N] = fabs(n); f[TF_EPS] = eps;
        double tau[VF_COUNT][6] = { { 0.0 } };
        term_table_forces(p, &c, tau);
        double D[6], F[6], Pp[6];
        hand(u, v, w, pp, q, r, dr, ds, db, n, eps, D, F, Pp);
        for (int k = 0; k < 6; k++) {
            CHECK_NEAR(tau[VF_DAMPING][k], D[k], 1e-12 * (1.0 + fabs(D[k])), "damping row");
            CHECK_NEAR(tau[VF_FINS][k], F[k], 1e-12 * (1.0 + fabs(F[k])), "fins row");
            CHECK_NEAR(tau[VF_PROPULSION][k], Pp[k], 1e-12 * (1.0 + fabs(Pp[k])), "propulsion row");
            for (int fam = 0; fam < VF_COUNT; fam++)
                if (fam != VF_DAMPING && fam != VF_FINS && fam != VF_PROPULSION)
                    CHECK(tau[fam][k] == 0.0, "family %d got a term", fam);
        }
        /* adds, does not overwrite */
        term_table_forces(p, &c, tau);
        CHECK_NEAR(tau[VF_DAMPING][1], 2.0 * D[1], 1e-12 * fabs(D[1]), "accumulates");
        /* a disabled family contributes nothing */
        p->enable[VF_FINS] = 0;
        double t2[VF_COUNT][6] = { { 0.0 } };
        term_table_forces(p, &c, t2);
        for (int k = 0; k < 6; k++) CHECK(t2[VF_FINS][k] == 0.0, "disabled fins row");
        CHECK_NEAR(t2[VF_DAMPING][1], D[1], 1e-12 * fabs(D[1]), "damping still on");
        p->enable[VF_FINS] = 1;
        /* sign symmetry of the odd terms: v -> -v flips Yvv, Yuv, v^3 */
        f[TF_V] = -v;
        double t3[VF_COUNT][6] = { { 0.0 } };
        term_table_forces(p, &c, t3);
        CHECK_NEAR(t3[VF_DAMPING][1], -D[1], 1e-12 * fabs(D[1]), "odd in v");
    }

    /* --- through the model: kin_context's factors are the relative velocities and fins */
    {
        char err[256];
        p->m = 30.48; p->Ixx = 0.177; p->Iyy = 3.45; p->Izz = 3.45;
        for (int f = 0; f < VF_COUNT; f++)
            p->enable[f] = (f == VF_DAMPING || f == VF_FINS || f == VF_PROPULSION);
        p->has_propeller = 1;  /* T_nn = 0 etc.: only the table terms act */
        for (int ch = 0; ch < FIN_NCHAN; ch++) {
            p->fin_channel_present[ch] = 1;
            p->act[ch].max = 0.3;
            p->act[ch].time_constant = 0.1;  /* the state is the deflection */
        }
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        const double nu[6] = { 1.5, 0.1, -0.2, 0.05, 0.08, -0.3 };
        double x[VEH_NSTATE];
        vehicle_state_from_euler(x, NULL, 0.1, -0.2, 0.5, nu);
        x[S_DR] = 0.12; x[S_DS] = -0.08; x[S_DB] = 0.2;
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        in.n = 20.0;
        in.current_ned[0] = 0.4;   /* the terms must see nu_r = nu - [R^T v_c; 0] */
        in.current_ned[2] = -0.1;
        double q4[4], R[3][3];
        kin_euler_to_quat(0.1, -0.2, 0.5, q4);
        kin_rotation(q4, R);
        double vr[3];
        for (int i = 0; i < 3; i++)
            vr[i] = nu[i] - (R[0][i] * in.current_ned[0] + R[1][i] * in.current_ned[1] +
                             R[2][i] * in.current_ned[2]);
        vehicle_forces fo;
        vehicle_forces_eval(p, x, &in, &fo);
        double D[6], F[6], Pp[6];
        hand(vr[0], vr[1], vr[2], nu[3], nu[4], nu[5], 0.12, -0.08, 0.2, 20.0, 0.0, D, F, Pp);
        for (int k = 0; k < 6; k++) {
            CHECK_NEAR(fo.tau[VF_DAMPING][k], D[k], 1e-11 * (1.0 + fabs(D[k])), "model: damping");
            CHECK_NEAR(fo.tau[VF_FINS][k], F[k], 1e-11 * (1.0 + fabs(F[k])), "model: fins");
            CHECK_NEAR(fo.tau[VF_PROPULSION][k], Pp[k], 1e-11 * (1.0 + fabs(Pp[k])), "model: prop");
        }
    }
    return tu_finish("test_terms");
}
