/* The fuzz_fmustate input format, shared with the seed generator: one flag byte, then the
 * bytes handed to fmi2DeSerializeFMUstate. */
#ifndef AUV_FUZZ_FMUSTATE_H
#define AUV_FUZZ_FMUSTATE_H

/* Patch the envelope's size field and checksum first, so mutations reach the payload
 * parser instead of stopping at the checksum. */
#define FUZZ_STATE_FIX_ENVELOPE 0x01u
/* After a successful fmi2SetFMUstate, step FUZZ_STATE_STEP_H and read every Real output. */
#define FUZZ_STATE_STEP 0x02u
/* Deserialize over an existing state (the FMU must replace it, not leak it). */
#define FUZZ_STATE_REPLACE 0x04u

/* Length of that step, s. Short, because a mutated state can be stiff (tiny mass, fast
 * fins, short waves) and the point is what a step does with the state, not how far it gets:
 * one internal step already reads every field. At 0.05 s a stiff state ran CVODE to its
 * step limit, and the target managed 35 executions/s. */
#define FUZZ_STATE_STEP_H 1e-3

#endif
