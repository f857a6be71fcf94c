/* The identity of the REMUS 100 FMU objects as linked into fuzz_fmustate (mdgen writes the
 * real one per build; the fuzzer needs one that does not change with the build flags, so
 * that its committed seed states stay valid). */
#include "fmu_identity.h"

const char fmu_guid[] = "{auv-fuzz-fmustate-remus100}";
const char fmu_model_identifier[] = "REMUS100";
const char fmu_default_coeffset[] = "remus100.xml";
/* no known-valid bytes: the fuzzer's packaged set is validated like any other file */
const unsigned char fmu_default_coeffset_bytes[] = {0};
const size_t fmu_default_coeffset_size = 0;
