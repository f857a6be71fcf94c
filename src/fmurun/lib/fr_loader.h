/* Loading an FMU's shared object: binaries/<platform>/<modelIdentifier>.<so/dll> is opened with
 * RTLD_LOCAL|RTLD_NOW (so two FMUs never see each other's symbols), every function of the
 * FMU's FMI version is resolved, and the version (and for 2.0 the types platform) is checked.
 * The platform folder is the version's: linux64/win64 for FMI 2.0, x86_64-linux/x86_64-windows
 * for FMI 3.0. */
#ifndef FR_LOADER_H
#define FR_LOADER_H

#include <stdbool.h>

#include "fmi/fmi2_api.h"
#include "fmi/fmi3_api.h"
#include "fr_error.h"
#include "fr_md.h"

/* The common and co-simulation functions. A function is NULL only if the binary lacks it
 * and no capability flag of the modelDescription requires it. */
typedef struct fr_fmi2_api {
    fmi2GetTypesPlatformTYPE *GetTypesPlatform;
    fmi2GetVersionTYPE *GetVersion;
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2GetStringTYPE *GetString;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2SetStringTYPE *SetString;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE *SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *GetRealOutputDerivatives;
    fmi2DoStepTYPE *DoStep;
    fmi2CancelStepTYPE *CancelStep;
    fmi2GetStatusTYPE *GetStatus;
    fmi2GetRealStatusTYPE *GetRealStatus;
    fmi2GetIntegerStatusTYPE *GetIntegerStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetStringStatusTYPE *GetStringStatus;
    /* Model Exchange (resolved when the modelDescription has <ModelExchange>) */
    fmi2EnterEventModeTYPE *EnterEventMode;
    fmi2NewDiscreteStatesTYPE *NewDiscreteStates;
    fmi2EnterContinuousTimeModeTYPE *EnterContinuousTimeMode;
    fmi2CompletedIntegratorStepTYPE *CompletedIntegratorStep;
    fmi2SetTimeTYPE *SetTime;
    fmi2SetContinuousStatesTYPE *SetContinuousStates;
    fmi2GetDerivativesTYPE *GetDerivatives;
    fmi2GetEventIndicatorsTYPE *GetEventIndicators;
    fmi2GetContinuousStatesTYPE *GetContinuousStates;
    fmi2GetNominalsOfContinuousStatesTYPE *GetNominalsOfContinuousStates;
} fr_fmi2_api;

/* Every FMI 3.0 function, by its name without "fmi3"; NULL where the binary lacks it and no
 * interface or capability flag of the modelDescription requires it. */
typedef struct fr_fmi3_api {
#define FR_FMI3_FIELD(name) fmi3##name##TYPE *name;
    FMI3_FUNCTIONS(FR_FMI3_FIELD)
#undef FR_FMI3_FIELD
} fr_fmi3_api;

typedef struct fr_fmu {
    void *handle;
    int fmi_major;       /* md->fmi_major: which of api and api3 is filled */
    char *binary_path;   /* absolute path of the .so */
    char *resource_uri;  /* file:///abs/root/resources/ (percent-encoded), FMI 2.0's fmuResourceLocation */
    char *resource_path; /* /abs/root/resources/, FMI 3.0's resourcePath */
    fr_fmi2_api api;
    fr_fmi3_api api3;
} fr_fmu;

/* Loads root/binaries/<this platform for md's version>/<md->model_identifier><suffix> and checks it. fmu is
 * zeroed first. */
int fr_fmu_load(fr_fmu *fmu, const char *root, const fr_model_description *md, fr_error *err);

/* dlcloses and frees; safe on a zeroed struct. Free every instance first. */
void fr_fmu_unload(fr_fmu *fmu);

/* "file://" + the percent-encoded absolute path (RFC 3986: unreserved characters and '/'
 * are kept), with a trailing '/' added if dir is true. Returns malloc'd text or NULL. */
char *fr_file_uri(const char *abs_path, bool dir);

#endif
