/* The bodies of the entry points FMI 2.0 and FMI 3.0 share (fmi2_functions.c,
 * fmi3_functions.c): handle and state checks, argument checks and the table's callback, for
 * the instance behind c. fn names the entry point called, in messages. Compiled into each
 * FMU's objects with the table (fmic_this_model). */
#ifndef AUV_FMI_CALLS_H
#define AUV_FMI_CALLS_H

#include "fmi_model.h"

/* The end of an instantiation: interface, GUID (token) and the table's instantiate. b is
 * freed on failure (logged); 1 on success. want: FMIC_IF_COSIM or FMIC_IF_ME. */
int fmic_call_instantiate(fmic_base *b, const char *fn, unsigned want, const char *guid,
                          const char *resource);
/* Free the instance (nothing for an invalid handle). */
void fmic_call_free(fmi2Component c);
/* The experiment's checks, then the table's setup_experiment; an infinite stop time is none. */
fmi2Status fmic_call_experiment(fmic_base *b, const char *fn, int tol_defined, double tol,
                                double start, int stop_defined, double stop);
/* Initialization mode: enter it on b (state already checked). */
void fmic_call_enter_initialization(fmic_base *b);
fmi2Status fmic_call_exit_initialization(fmi2Component c, const char *fn);
fmi2Status fmic_call_terminate(fmi2Component c, const char *fn);
fmi2Status fmic_call_reset(fmi2Component c, const char *fn);
/* One co-simulation step from tc by h. */
fmi2Status fmic_call_do_step(fmi2Component c, const char *fn, double tc, double h);

/* ---- Model Exchange ---- */
/* The opening of a Model Exchange function: a valid instance of that kind, in a state that
 * allows the call; else NULL (logged). */
fmic_base *fmic_call_me_enter(fmi2Component c, unsigned mask, const char *fn);
fmi2Status fmic_call_enter_event_mode(fmi2Component c, const char *fn);
/* Event iteration: info zeroed, then filled by the table. */
fmi2Status fmic_call_new_discrete_states(fmi2Component c, const char *fn, fmi2EventInfo *info);
fmi2Status fmic_call_enter_ct_mode(fmi2Component c, const char *fn);
/* *enter_event: 1 when the FMU asks for event mode. */
fmi2Status fmic_call_completed_step(fmi2Component c, const char *fn, int *enter_event);
fmi2Status fmic_call_set_time(fmi2Component c, const char *fn, double t);
fmi2Status fmic_call_set_states(fmi2Component c, const char *fn, const double x[], size_t nx);
fmi2Status fmic_call_get_derivatives(fmi2Component c, const char *fn, double dx[], size_t nx);
fmi2Status fmic_call_get_event_indicators(fmi2Component c, const char *fn, size_t ni);
fmi2Status fmic_call_get_states(fmi2Component c, const char *fn, double x[], size_t nx);
fmi2Status fmic_call_get_nominals(fmi2Component c, const char *fn, double x[], size_t nx);

/* ---- FMU states (absent: the capability flag named when the table has no codec) ---- */
fmi2Status fmic_call_get_fmu_state(fmi2Component c, const char *fn, const char *absent,
                                   fmi2FMUstate *st);
fmi2Status fmic_call_set_fmu_state(fmi2Component c, const char *fn, const char *absent,
                                   fmi2FMUstate st);
/* An error on a valid instance: fn is not supported (why). */
fmi2Status fmic_call_absent(fmi2Component c, const char *fn, const char *why);

#endif
