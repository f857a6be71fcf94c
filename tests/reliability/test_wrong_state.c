/* Table-driven: every exported fmi2 function that takes an instance, called in each of the
 * states instantiated, initializationMode, stepComplete, stepFailed, terminated and error.
 * The "allowed" column is our reading of the FMI 2.0.4 co-simulation state table (section
 * 4.2.4), written down independently of the FMU's own masks. Where the standard forbids the
 * call it must return fmi2Error with exactly one log line (status fmi2Error, category
 * logStatusError, naming the function); where it allows it, the call (with arguments that are
 * valid there) must give its documented status and no error. Every function is also called
 * with a NULL and with a foreign instance pointer: fmi2Error, no logger call, no crash. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

enum { SI, SN, SS, SF, ST, SE, NSTATES };
static const char *const state_name[NSTATES] = {"instantiated", "initializationMode", "stepComplete",
                                                "stepFailed", "terminated", "error"};
#define B(s) (1u << (s))
#define LIVE (B(SI) | B(SN) | B(SS) | B(SF) | B(ST) | B(SE))

typedef struct {
    fmud_fmu F;
    fmud_log log;
    fmi2ValueReference vr_u, vr_dr, vr_bool, vr_file;
    fmi2FMUstate blob;      /* a valid state of this FMU (owned by `donor`) */
    fmi2Component donor;
    char *ser;              /* its serialized form */
    size_t ser_len;
} ctx;

typedef fmi2Status call_fn(ctx *x, fmi2Component c);

static fmi2Status c_SetDebugLogging(ctx *x, fmi2Component c)
{
    const fmi2String cat[] = {"logEvents"};
    return x->F.SetDebugLogging(c, fmi2True, 1, cat);
}
static fmi2Status c_SetupExperiment(ctx *x, fmi2Component c)
{ return x->F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0); }
static fmi2Status c_EnterInit(ctx *x, fmi2Component c) { return x->F.EnterInitializationMode(c); }
static fmi2Status c_ExitInit(ctx *x, fmi2Component c) { return x->F.ExitInitializationMode(c); }
static fmi2Status c_Terminate(ctx *x, fmi2Component c) { return x->F.Terminate(c); }
static fmi2Status c_Reset(ctx *x, fmi2Component c) { return x->F.Reset(c); }
static fmi2Status c_GetReal(ctx *x, fmi2Component c)
{ fmi2Real v; return x->F.GetReal(c, &x->vr_u, 1, &v); }
static fmi2Status c_GetInteger(ctx *x, fmi2Component c)
{ fmi2Integer v[1]; return x->F.GetInteger(c, &x->vr_u, 0, v); }
static fmi2Status c_GetBoolean(ctx *x, fmi2Component c)
{ fmi2Boolean v; return x->F.GetBoolean(c, &x->vr_bool, 1, &v); }
static fmi2Status c_GetString(ctx *x, fmi2Component c)
{ fmi2String v = NULL; return x->F.GetString(c, &x->vr_file, 1, &v); }
static fmi2Status c_SetReal(ctx *x, fmi2Component c)
{ const fmi2Real v = 0.01; return x->F.SetReal(c, &x->vr_dr, 1, &v); }
static fmi2Status c_SetInteger(ctx *x, fmi2Component c)
{ const fmi2Integer v[1] = {0}; return x->F.SetInteger(c, &x->vr_u, 0, v); }
static fmi2Status c_SetBoolean(ctx *x, fmi2Component c)
{ const fmi2Boolean v[1] = {0}; return x->F.SetBoolean(c, &x->vr_bool, 0, v); }
static fmi2Status c_SetString(ctx *x, fmi2Component c)
{ const fmi2String v[1] = {""}; return x->F.SetString(c, &x->vr_file, 0, v); }
static fmi2Status c_GetFMUstate(ctx *x, fmi2Component c)
{
    fmi2FMUstate s = NULL;
    fmi2Status st = x->F.GetFMUstate(c, &s);
    if (s)
        x->F.FreeFMUstate(c, &s);
    return st;
}
static fmi2Status c_SetFMUstate(ctx *x, fmi2Component c) { return x->F.SetFMUstate(c, x->blob); }
static fmi2Status c_FreeFMUstate(ctx *x, fmi2Component c)
{ fmi2FMUstate s = NULL; return x->F.FreeFMUstate(c, &s); }
static fmi2Status c_SerializedSize(ctx *x, fmi2Component c)
{ size_t n = 0; return x->F.SerializedFMUstateSize(c, x->blob, &n); }
static fmi2Status c_Serialize(ctx *x, fmi2Component c)
{
    char *buf = malloc(x->ser_len);
    fmi2Status st = x->F.SerializeFMUstate(c, x->blob, buf, x->ser_len);
    free(buf);
    return st;
}
static fmi2Status c_DeSerialize(ctx *x, fmi2Component c)
{
    fmi2FMUstate s = NULL;
    fmi2Status st = x->F.DeSerializeFMUstate(c, x->ser, x->ser_len, &s);
    if (s)
        x->F.FreeFMUstate(c, &s);
    return st;
}
static fmi2Status c_GetDirectionalDerivative(ctx *x, fmi2Component c)
{
    const fmi2Real dk = 1.0;
    fmi2Real du = 0;
    return x->F.GetDirectionalDerivative(c, &x->vr_u, 1, &x->vr_dr, 1, &dk, &du);
}
static fmi2Status c_SetRealInputDerivatives(ctx *x, fmi2Component c)
{
    const fmi2Integer order[1] = {1};
    const fmi2Real v[1] = {0};
    return x->F.SetRealInputDerivatives(c, &x->vr_dr, 0, order, v);
}
static fmi2Status c_GetRealOutputDerivatives(ctx *x, fmi2Component c)
{
    const fmi2Integer order = 1;
    fmi2Real v = 0;
    return x->F.GetRealOutputDerivatives(c, &x->vr_u, 1, &order, &v);
}
static fmi2Status c_DoStep(ctx *x, fmi2Component c) { return x->F.DoStep(c, 0.0, 0.1, fmi2True); }
static fmi2Status c_CancelStep(ctx *x, fmi2Component c) { return x->F.CancelStep(c); }
static fmi2Status c_GetStatus(ctx *x, fmi2Component c)
{ fmi2Status v; return x->F.GetStatus(c, fmi2DoStepStatus, &v); }
static fmi2Status c_GetRealStatus(ctx *x, fmi2Component c)
{ fmi2Real v; return x->F.GetRealStatus(c, fmi2LastSuccessfulTime, &v); }
static fmi2Status c_GetIntegerStatus(ctx *x, fmi2Component c)
{ fmi2Integer v; return x->F.GetIntegerStatus(c, fmi2DoStepStatus, &v); }
static fmi2Status c_GetBooleanStatus(ctx *x, fmi2Component c)
{ fmi2Boolean v; return x->F.GetBooleanStatus(c, fmi2Terminated, &v); }
static fmi2Status c_GetStringStatus(ctx *x, fmi2Component c)
{ fmi2String v; return x->F.GetStringStatus(c, fmi2PendingStatus, &v); }

typedef struct {
    const char *name;        /* as it must appear in the log line */
    unsigned allowed;        /* states in which FMI 2.0.4 allows the call */
    fmi2Status legal_status; /* what the call gives there with these arguments */
    const char *legal_why;   /* log text when legal_status is an error (unsupported) */
    call_fn *call;
} entry;

#define ALL_GET (B(SN) | B(SS) | B(SF) | B(ST) | B(SE))
#define ALL_SET (B(SI) | B(SN) | B(SS))
#define STATUS (B(SS) | B(SF) | B(ST))
static const entry table[] = {
    {"fmi2SetDebugLogging", LIVE, fmi2OK, NULL, c_SetDebugLogging},
    {"fmi2SetupExperiment", B(SI), fmi2OK, NULL, c_SetupExperiment},
    {"fmi2EnterInitializationMode", B(SI), fmi2OK, NULL, c_EnterInit},
    {"fmi2ExitInitializationMode", B(SN), fmi2OK, NULL, c_ExitInit},
    {"fmi2Terminate", B(SS) | B(SF), fmi2OK, NULL, c_Terminate},
    {"fmi2Reset", LIVE, fmi2OK, NULL, c_Reset},
    {"fmi2GetReal", ALL_GET, fmi2OK, NULL, c_GetReal},
    {"fmi2GetInteger", ALL_GET, fmi2OK, NULL, c_GetInteger},
    {"fmi2GetBoolean", ALL_GET, fmi2OK, NULL, c_GetBoolean},
    {"fmi2GetString", ALL_GET, fmi2OK, NULL, c_GetString},
    {"fmi2SetReal", ALL_SET, fmi2OK, NULL, c_SetReal},
    {"fmi2SetInteger", ALL_SET, fmi2OK, NULL, c_SetInteger},
    {"fmi2SetBoolean", ALL_SET, fmi2OK, NULL, c_SetBoolean},
    {"fmi2SetString", ALL_SET, fmi2OK, NULL, c_SetString},
    {"fmi2GetFMUstate", LIVE, fmi2OK, NULL, c_GetFMUstate},
    {"fmi2SetFMUstate", LIVE, fmi2OK, NULL, c_SetFMUstate},
    {"fmi2FreeFMUstate", LIVE, fmi2OK, NULL, c_FreeFMUstate},
    {"fmi2SerializedFMUstateSize", LIVE, fmi2OK, NULL, c_SerializedSize},
    {"fmi2SerializeFMUstate", LIVE, fmi2OK, NULL, c_Serialize},
    {"fmi2DeSerializeFMUstate", LIVE, fmi2OK, NULL, c_DeSerialize},
    /* providesDirectionalDerivative="true": at communication points (not in initialization) */
    {"fmi2GetDirectionalDerivative", B(SS) | B(SF) | B(ST) | B(SE), fmi2OK, NULL,
     c_GetDirectionalDerivative},
    {"fmi2SetRealInputDerivatives", ALL_SET, fmi2OK, NULL, c_SetRealInputDerivatives},
    {"fmi2GetRealOutputDerivatives", B(SS) | B(SF) | B(ST) | B(SE), fmi2OK, NULL,
     c_GetRealOutputDerivatives},
    {"fmi2DoStep", B(SS), fmi2OK, NULL, c_DoStep},
    /* only in stepInProgress, which a synchronous FMU never enters */
    {"fmi2CancelStep", 0, fmi2Error, NULL, c_CancelStep},
    {"fmi2GetStatus", STATUS, fmi2OK, NULL, c_GetStatus},
    {"fmi2GetRealStatus", STATUS, fmi2OK, NULL, c_GetRealStatus},
    /* no Integer / String status kinds are defined for a synchronous FMU */
    {"fmi2GetIntegerStatus", STATUS, fmi2Discard, NULL, c_GetIntegerStatus},
    {"fmi2GetBooleanStatus", STATUS, fmi2OK, NULL, c_GetBooleanStatus},
    {"fmi2GetStringStatus", STATUS, fmi2Discard, NULL, c_GetStringStatus},
};
#define NTABLE (sizeof table / sizeof table[0])

/* Drives c (any live state) into state s; returns 0 or -1. */
static int drive(ctx *x, fmi2Component c, int s)
{
    fmud_fmu *F = &x->F;
    if (F->Reset(c) != fmi2OK)
        return -1;
    if (s == SI)
        return 0;
    if (F->SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK)
        return -1;
    if (s == SF && fmud_set(F, c, "Xuu", -1e308) != fmi2OK) /* overflows at the first RHS */
        return -1;
    if (F->EnterInitializationMode(c) != fmi2OK)
        return -1;
    if (s == SN)
        return 0;
    if (F->ExitInitializationMode(c) != fmi2OK)
        return -1;
    switch (s) {
    case SS: return 0;
    case SF: return F->DoStep(c, 0, 0.1, fmi2True) == fmi2Discard ? 0 : -1;
    case ST: return F->Terminate(c) == fmi2OK ? 0 : -1;
    case SE: return F->DoStep(c, 0, -1.0, fmi2True) == fmi2Error ? 0 : -1;
    }
    return -1;
}

int main(void)
{
    static ctx X; /* large (the log buffer) */
    fmud_fmu *F = &X.F;
    if (rel_open(F, "REMUS100") != 0)
        return tu_finish("reliability.wrong_state");
    X.vr_u = fmud_vr(F, "u");
    X.vr_dr = fmud_vr(F, "delta_r");
    X.vr_file = fmud_vr(F, "coefficient_file");
    int have_bool = 0;
    for (size_t i = 0; i < F->nvars && !have_bool; i++)
        if (strcmp(F->vars[i].type, "Boolean") == 0) {
            X.vr_bool = F->vars[i].vr;
            have_bool = 1;
        }
    CHECK(have_bool, "a Boolean variable exists");
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&X.log);

    /* a valid FMU state and its serialization, from a donor instance in step mode */
    X.donor = fmud_start(F, "donor", &cb, 0, NULL, NULL, 0);
    CHECK(X.donor && F->DoStep(X.donor, 0, 0.2, fmi2True) == fmi2OK, "donor");
    CHECK(F->GetFMUstate(X.donor, &X.blob) == fmi2OK &&
          F->SerializedFMUstateSize(X.donor, X.blob, &X.ser_len) == fmi2OK, "donor state");
    X.ser = malloc(X.ser_len);
    CHECK(F->SerializeFMUstate(X.donor, X.blob, X.ser, X.ser_len) == fmi2OK, "serialize");

    fmi2Component c = fmud_instantiate(F, "wrong_state", &cb, 0);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return tu_finish("reliability.wrong_state");
    int illegal = 0, legal = 0;
    for (size_t i = 0; i < NTABLE; i++) {
        const entry *e = &table[i];
        for (int s = 0; s < NSTATES; s++) {
            if (drive(&X, c, s) != 0) {
                CHECK(0, "could not reach state %s for %s: %s", state_name[s], e->name, X.log.text);
                continue;
            }
            fmud_log_clear(&X.log);
            const fmi2Status st = e->call(&X, c);
            if (e->allowed & B(s)) {
                legal++;
                CHECK(st == e->legal_status, "%s in %s (allowed): status %d, expected %d: %s",
                      e->name, state_name[s], (int)st, (int)e->legal_status, X.log.text);
                if (e->legal_status == fmi2Error)
                    CHECK(X.log.errors == 1 && fmud_log_has(&X.log, e->legal_why),
                          "%s in %s: one error naming the reason: %s", e->name, state_name[s],
                          X.log.text);
                else
                    CHECK(X.log.errors == 0, "%s in %s (allowed): no error logged: %s", e->name,
                          state_name[s], X.log.text);
                continue;
            }
            illegal++;
            CHECK(st == fmi2Error, "%s in %s (forbidden): status %d, expected fmi2Error", e->name,
                  state_name[s], (int)st);
            CHECK(X.log.count == 1 && X.log.errors == 1 &&
                  rel_count(&X.log, "[logStatusError]") == 1 && fmud_log_has(&X.log, e->name),
                  "%s in %s (forbidden): one logStatusError line naming the function, got %d: %s",
                  e->name, state_name[s], X.log.count, X.log.text);
        }
    }
    printf("%d forbidden and %d allowed (function, state) pairs checked\n", illegal, legal);
    CHECK(illegal + legal == (int)(NTABLE * NSTATES), "every (function, state) cell was reached");

    /* NULL and foreign instance pointers: fmi2Error, nothing logged (there is no instance to
       log for), no crash */
    static unsigned char foreign[8192]; /* zeroed: no magic */
    fmi2Component bad[2] = {NULL, foreign};
    for (int b = 0; b < 2; b++) {
        for (size_t i = 0; i < NTABLE; i++) {
            fmud_log_clear(&X.log);
            const fmi2Status st = table[i].call(&X, bad[b]);
            CHECK(st == fmi2Error, "%s with a %s instance: status %d", table[i].name,
                  b ? "foreign" : "NULL", (int)st);
            CHECK(X.log.count == 0 && X.log.bad_args == 0, "%s: no logger call", table[i].name);
        }
        F->FreeInstance(bad[b]);
    }
    CHECK(memcmp(foreign, (unsigned char[8192]){0}, sizeof foreign) == 0,
          "the foreign block was never written");
    CHECK(X.log.bad_args == 0, "never NULL logger arguments");
    F->FreeInstance(c);
    F->FreeFMUstate(X.donor, &X.blob);
    F->FreeInstance(X.donor);
    free(X.ser);
    fmud_close(F);
    return tu_finish("reliability.wrong_state");
}
