/* Tiny test helpers: checks that count failures (testcheck.h), and a fixed-step RK4 over
 * the model RHS (the physics tests integrate without CVODE so that they test the model
 * alone). */
#ifndef AUV_TESTUTIL_H
#define AUV_TESTUTIL_H

#include "model/vehicle.h"
#include "testcheck.h"

/* Integrates the model from t=0 to t_end with fixed RK4 steps of dt (state renormalised
 * only through the RHS's own quaternion pull). Calls cb(t, x, user) after each step if cb. */
void tu_rk4(const vehicle_params *p, double x[VEH_NSTATE], const vehicle_inputs *in,
            double t_end, double dt,
            void (*cb)(double t, const double *x, void *user), void *user);

/* One RK4 step of size h from time t that sets in->t at every stage, as the solver's RHS
 * wrapper does (a sea makes the RHS time-dependent). */
void tu_rk4_step_t(const vehicle_params *p, double x[VEH_NSTATE], vehicle_inputs *in,
                   double t, double h);

#endif
