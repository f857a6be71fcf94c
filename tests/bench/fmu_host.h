/* A minimal FMI 2.0 co-simulation host for the benchmark: dlopen the unpacked FMU's
 * binaries/linux64/<id>.so, resolve the functions it needs, read the GUID and the value
 * references by name from modelDescription.xml. Host side only: never links the FMU's code. */
#ifndef AUV_BENCH_FMU_HOST_H
#define AUV_BENCH_FMU_HOST_H

#include <stddef.h>
#include "fmi/fmi2_api.h"

#define BH_MAX_VARS 4096

typedef struct {
    char name[96];
    fmi2ValueReference vr;
} bh_var;

typedef struct {
    void *so;
    char id[128];
    char guid[128];
    char resource_uri[4200];
    bh_var *vars;
    size_t nvars;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2GetRealTYPE *GetReal;
    fmi2SetRealTYPE *SetReal;
    fmi2DoStepTYPE *DoStep;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
} bh_fmu;

/* Opens the unpacked FMU in dir (modelDescription.xml, binaries/, resources/); 0 or -1. */
int bh_open(bh_fmu *f, const char *dir, char *err, size_t errlen);
void bh_close(bh_fmu *f);

/* Value reference of a variable by name; 0 on success, -1 if there is none. */
int bh_vr(const bh_fmu *f, const char *name, fmi2ValueReference *vr);

/* What the logger keeps of one instance's messages. */
typedef struct {
    int count, errors;
    int echo;               /* print every message to stderr */
    char solver_line[1024];  /* last logSolver message starting with "terminated" */
} bh_log;

/* The logger: errors always to stderr; keeps the solver statistics line. */
void bh_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
               fmi2String category, fmi2String message, ...);

/* Solver statistics parsed from the FMU's fmi2Terminate logSolver line (all -1 if absent). */
typedef struct {
    long steps, rhs, jac, errfails, convfails, restarts;
} bh_solver_stats;
void bh_parse_solver_line(const char *line, bh_solver_stats *s);

#endif
