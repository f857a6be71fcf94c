/* Tiny test helpers (see testutil.h). */
#include <math.h>
#include "testutil.h"

void tu_rk4(const vehicle_params *p, double x[VEH_NSTATE], const vehicle_inputs *in,
            double t_end, double dt,
            void (*cb)(double t, const double *x, void *user), void *user)
{
    double k1[VEH_NSTATE], k2[VEH_NSTATE], k3[VEH_NSTATE], k4[VEH_NSTATE], tmp[VEH_NSTATE];
    long nsteps = (long)ceil(t_end / dt - 1e-9);
    double h = t_end / (double)nsteps;
    for (long s = 0; s < nsteps; s++) {
        vehicle_derivatives(p, x, in, k1);
        for (int i = 0; i < VEH_NSTATE; i++) tmp[i] = x[i] + 0.5 * h * k1[i];
        vehicle_derivatives(p, tmp, in, k2);
        for (int i = 0; i < VEH_NSTATE; i++) tmp[i] = x[i] + 0.5 * h * k2[i];
        vehicle_derivatives(p, tmp, in, k3);
        for (int i = 0; i < VEH_NSTATE; i++) tmp[i] = x[i] + h * k3[i];
        vehicle_derivatives(p, tmp, in, k4);
        for (int i = 0; i < VEH_NSTATE; i++)
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        if (cb) cb((double)(s + 1) * h, x, user);
    }
}

void tu_rk4_step_t(const vehicle_params *p, double x[VEH_NSTATE], vehicle_inputs *in,
                   double t, double h)
{
    double k1[VEH_NSTATE], k2[VEH_NSTATE], k3[VEH_NSTATE], k4[VEH_NSTATE], tmp[VEH_NSTATE];
    in->t = t;
    vehicle_derivatives(p, x, in, k1);
    for (int i = 0; i < VEH_NSTATE; i++) tmp[i] = x[i] + 0.5 * h * k1[i];
    in->t = t + 0.5 * h;
    vehicle_derivatives(p, tmp, in, k2);
    for (int i = 0; i < VEH_NSTATE; i++) tmp[i] = x[i] + 0.5 * h * k2[i];
    vehicle_derivatives(p, tmp, in, k3);
    for (int i = 0; i < VEH_NSTATE; i++) tmp[i] = x[i] + h * k3[i];
    in->t = t + h;
    vehicle_derivatives(p, tmp, in, k4);
    for (int i = 0; i < VEH_NSTATE; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}
