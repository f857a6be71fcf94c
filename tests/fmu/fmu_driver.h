/* A small dlopen-based FMI 2.0 co-simulation driver for the FMU tests: reads the unpacked
 * FMU's modelDescription.xml (libxml2), loads binaries/linux64/<id>.so and resolves every
 * fmi2 function; a logger that records messages per instance. Knows FMI from the host side
 * only (never links the model). */
#ifndef AUV_FMU_DRIVER_H
#define AUV_FMU_DRIVER_H

#include <stddef.h>
#include <stdlib.h>
#include "fmi/fmi2_api.h"
#include "fmi/fmi3_api.h"

typedef struct {
    char name[128];
    unsigned vr;
    char type[16];        /* Real Integer Boolean String */
    char causality[24];
    char variability[16];
    char initial[16];     /* "" when absent */
    int has_start;
    double start;
    char start_string[256];
    int index;            /* 1-based position in ModelVariables */
    int derivative;       /* <Real derivative="i">: index of its state, 0 if none */
} fmud_var;

#define FMUD_MAX_UNKNOWNS 1024
typedef struct {
    int index;
    char dependencies[1024];
    int has_dependencies;
} fmud_unknown;

typedef struct {
    void *so;
    char dir[2048];
    char id[128];
    char guid[64];
    char resource_uri[2200];
    fmud_var *vars;
    size_t nvars;
    fmud_unknown *outputs, *initial_unknowns, *derivatives; /* FMUD_MAX_UNKNOWNS each */
    size_t noutputs, ninitial, nderivatives;
    char me_id[128];      /* <ModelExchange modelIdentifier>, "" if absent */
    int n_event_indicators;
#define FMUD_FN(name) fmi2##name##TYPE *name;
    FMUD_FN(GetTypesPlatform) FMUD_FN(GetVersion) FMUD_FN(SetDebugLogging)
    FMUD_FN(Instantiate) FMUD_FN(FreeInstance) FMUD_FN(SetupExperiment)
    FMUD_FN(EnterInitializationMode) FMUD_FN(ExitInitializationMode) FMUD_FN(Terminate)
    FMUD_FN(Reset) FMUD_FN(GetReal) FMUD_FN(GetInteger) FMUD_FN(GetBoolean) FMUD_FN(GetString)
    FMUD_FN(SetReal) FMUD_FN(SetInteger) FMUD_FN(SetBoolean) FMUD_FN(SetString)
    FMUD_FN(GetFMUstate) FMUD_FN(SetFMUstate) FMUD_FN(FreeFMUstate)
    FMUD_FN(SerializedFMUstateSize) FMUD_FN(SerializeFMUstate) FMUD_FN(DeSerializeFMUstate)
    FMUD_FN(GetDirectionalDerivative) FMUD_FN(SetRealInputDerivatives)
    FMUD_FN(GetRealOutputDerivatives) FMUD_FN(DoStep) FMUD_FN(CancelStep) FMUD_FN(GetStatus)
    FMUD_FN(GetRealStatus) FMUD_FN(GetIntegerStatus) FMUD_FN(GetBooleanStatus)
    FMUD_FN(GetStringStatus)
    /* Model Exchange */
    FMUD_FN(EnterEventMode) FMUD_FN(NewDiscreteStates) FMUD_FN(EnterContinuousTimeMode)
    FMUD_FN(CompletedIntegratorStep) FMUD_FN(SetTime) FMUD_FN(SetContinuousStates)
    FMUD_FN(GetDerivatives) FMUD_FN(GetEventIndicators) FMUD_FN(GetContinuousStates)
    FMUD_FN(GetNominalsOfContinuousStates)
#undef FMUD_FN
} fmud_fmu;

/* Opens the unpacked FMU in dir; 0 or -1 with err. */
int fmud_open(fmud_fmu *f, const char *dir, char *err, size_t errlen);
void fmud_close(fmud_fmu *f);

/* Variable by name (NULL if absent); vr by name (aborts the test if absent). */
const fmud_var *fmud_var_by_name(const fmud_fmu *f, const char *name);
unsigned fmud_vr(const fmud_fmu *f, const char *name);

/* Per-instance log: the logger's componentEnvironment. */
typedef struct {
    char text[1 << 16];
    size_t len;
    int count, errors;   /* messages; messages with status >= fmi2Error */
    int bad_args;        /* NULL instanceName/category/message seen */
    int echo;            /* print each message to stderr */
} fmud_log;

/* The logger (formats the message as printf does, records it). */
void fmud_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                 fmi2String category, fmi2String message, ...);
/* 1 if the log contains needle. */
int fmud_log_has(const fmud_log *log, const char *needle);
void fmud_log_clear(fmud_log *log);

/* Initializer of a callback struct with the recording logger and env = log. */
#define FMUD_CALLBACKS(logp) {fmud_logger, calloc, free, NULL, (logp)}

/* fmi2Instantiate with the FMU's GUID and resource URI. */
fmi2Component fmud_instantiate(const fmud_fmu *f, const char *name,
                               const fmi2CallbackFunctions *cb, int logging_on);

/* Convenience: a Real by name (aborts on an unknown name, returns NAN on a failed call). */
double fmud_get(const fmud_fmu *f, fmi2Component c, const char *name);
fmi2Status fmud_set(const fmud_fmu *f, fmi2Component c, const char *name, double value);



/* Instantiate, setupExperiment (tolerance if tol > 0, start 0), set n Reals by name, enter
 * and exit initialization; NULL (instance freed) on any failure. */
fmi2Component fmud_start(const fmud_fmu *f, const char *name, const fmi2CallbackFunctions *cb,
                         double tol, const char *const *names, const double *values, size_t n);

/* An unpacked FMI 3.0 FMU: its binary with every fmi3 function, and what the tests need of
 * its modelDescription.xml. */
typedef struct {
    void *so;
    char token[64];        /* instantiationToken */
    char resources[2300];  /* <dir>/resources/, as resourcePath */
    int directional;       /* providesDirectionalDerivatives="true" */
#define FMUD3_FN(name) fmi3##name##TYPE *name;
    FMI3_FUNCTIONS(FMUD3_FN)
#undef FMUD3_FN
} fmud3_fmu;

/* Loads binaries/x86_64-linux/<id>.so of the FMI 3.0 tree dir and reads its description;
 * 0, or -1 with err (not a 3.0 description, no token, not loadable, a function missing). */
int fmud3_open(fmud3_fmu *g, const char *dir, const char *id, char *err, size_t errlen);
void fmud3_close(fmud3_fmu *g);
#endif
