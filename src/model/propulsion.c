/* Main propeller and hull resistance, seed eqs. (17)-(23) (docs/model.md), plus Healey's
 * propeller-race correction epsilon used by the NPS AUV II coefficient set.
 *
 * Mappings of the two shipped sets onto T = T_nn n|n| + T_nU |n| U_A (n in rev/s):
 *  - NPS AUV II, X = r2 Cd0 (eta|eta| - 1) u^2, eta = eta_gain 2 pi n / u, r2 = rho/2 L^2:
 *    T_nn = r2 Cd0 eta_gain^2 (2 pi)^2, T_nU = 0, X_uu = -r2 Cd0 (exact for u > 0).
 *  - REMUS 100, constant 3.86 N / -0.543 N m at 1500 rpm: T_nn = 3.86/25^2,
 *    Q_nn = 0.543/25^2, hand = -1, X_uu = -1.62. */
#include <math.h>
#include "forces.h"

/* Below this |u_r| the race correction is evaluated at +-PROP_RACE_U_MIN (see below). */
#define PROP_RACE_U_MIN 1e-3

static double sgn(double x) { return (x > 0.0) - (x < 0.0); }

/* Healey's race correction eps(u_r, n); 0 without a race model. As in MSS npsauv.m:
 * eps = -1 + sgn(n)/sgn(u) (sqrt(Ct+1) - 1)/(sqrt(Ct1+1) - 1): 0 at eta = 1, -1 at n = 0.
 * Guard for u -> 0: eta = eta_gain n_rad / u diverges, and eps grows like |n|/|u|. Every
 * race term of the NPS set multiplies eps by u (u q eps, u^2 ds eps, ...), so eps is
 * evaluated at u = sgn(u) max(|u|, 1e-3 m/s) (sgn(0) taken as +1): eps stays bounded and
 * each u^k eps term (k >= 1) goes continuously to 0 with u instead of dividing by zero.
 * Ct + 1 < 0 (strong reverse thrust, eta|eta| < -2/(ct_gain L^2)) is clamped to 0. */
double propulsion_race_eps(const vehicle_params *p, double u_r, double n)
{
    const veh_propeller *pr = &p->prop;
    if (!pr->race_model) return 0.0;
    const double su = u_r < 0.0 ? -1.0 : 1.0;
    const double u = su * fmax(fabs(u_r), PROP_RACE_U_MIN);
    const double n_rad = 2.0 * 3.14159265358979323846 * n;
    const double eta = pr->eta_gain * n_rad / u;
    const double kL2 = 0.5 * pr->ct_gain * pr->race_L * pr->race_L;
    const double ct = kL2 * eta * fabs(eta);
    const double ct1 = kL2;
    return -1.0 + sgn(n) * su * (sqrt(fmax(ct + 1.0, 0.0)) - 1.0) / (sqrt(ct1 + 1.0) - 1.0);
}

/* Adds propeller thrust (with thrust deduction), hull resistance X_u|u| u|u| and the
 * reaction torque hand * Q on the hull. Uses the limited speed c->n and water-relative u. */
void propulsion_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const veh_propeller *pr = &p->prop;
    const double u_r = c->nu_r[0];
    if (p->has_propeller) {
        const double n = c->n;
        const double an = fabs(n);
        const double ua = (1.0 - pr->wake) * u_r;
        double T = pr->T_nn * n * an + pr->T_nU * an * ua;
        double Q = pr->Q_nn * n * an + pr->Q_nU * an * ua;
        if (c->surfaced && c->prop_wet != 1.0) { /* ventilating: the wet disc part's thrust */
            T *= c->prop_wet;
            Q *= c->prop_wet;
        }
        tau[0] += (1.0 - pr->thrust_deduction) * T;
        tau[3] += pr->hand * Q;
    }
    tau[0] += pr->X_uu * u_r * fabs(u_r);
}
