/* Helpers shared by the reliability tests (tests/reliability): they drive the packaged FMU
 * trees through tests/fmu/fmu_driver.h exactly as a host does, and add what those tests
 * need on top: the motion outputs, log counting, a logger that keeps the raw (unformatted)
 * message, bitwise snapshots of every Real, and timing. */
#ifndef AUV_REL_UTIL_H
#define AUV_REL_UTIL_H

#include <stddef.h>
#include "fmu_driver.h"

#define REL_PI 3.14159265358979323846

/* The twelve motion outputs (SNAME), in state order. */
#define REL_NMOTION 12
extern const char *const rel_motion_names[REL_NMOTION];

/* Opens AUV_FMU_ROOT/<id>; 0 or -1 (a CHECK failure is recorded). */
int rel_open(fmud_fmu *f, const char *id);

/* Value references of the motion outputs. */
void rel_motion_vrs(const fmud_fmu *f, fmi2ValueReference vr[REL_NMOTION]);

/* Number of non-overlapping occurrences of needle in the log text. */
int rel_count(const fmud_log *log, const char *needle);

/* All Real variables of the FMU: vr list (malloc'ed, *n entries). */
fmi2ValueReference *rel_real_vrs(const fmud_fmu *f, size_t *n);

/* Real variables with the given causality ("parameter", "input", ...). */
fmi2ValueReference *rel_real_vrs_of(const fmud_fmu *f, const char *causality, size_t *n);

/* The variable of a Real vr (NULL if none). */
const fmud_var *rel_real_var(const fmud_fmu *f, fmi2ValueReference vr);

/* A logger that records the message exactly as passed (no printf formatting): the
 * environment is an fmud_log. Lets a test see how the FMU escaped '%'. */
void rel_raw_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                    fmi2String category, fmi2String message, ...);

/* Monotonic wall-clock seconds. */
double rel_now(void);

/* Makes <tmp>/<name>/ a copy (symlinks) of the FMU tree dir: modelDescription.xml,
 * binaries/linux64/<id>.so and resources/ link to the originals. Returns 0 or -1.
 * out receives the new tree's absolute path. */
int rel_link_tree(const char *dir, const char *id, const char *name, char *out, size_t outlen);
/* Removes what rel_link_tree made. */
void rel_unlink_tree(const char *tree, const char *id);

/* Percent-encodes path into out the way FMI Library's jm_create_URL_from_abs_path does
 * (every byte outside [/A-Za-z0-9._~-] as %XX), prefixed by prefix. */
void rel_encode_uri(const char *prefix, const char *path, const char *suffix, char *out,
                    size_t outlen);

/* ---- importer replays (test_replay_*.c) ---- */

/* An unpacked FMU laid out the way an importer leaves it: <TMPDIR>/<name> (name may hold
 * spaces) with modelDescription.xml and binaries/linux64/<id>.so linked to the build tree
 * AUV_FMU_ROOT/<id>, and a real resources/ folder: the schema linked, and a copy of the
 * packaged coefficient set <setfile> in which each coefficient coef[i] has the value
 * value[i]. The shared object's own fallback (its realpath) leads to the unmodified set,
 * so a run that reads coef[i] back as value[i] got its coefficients through the resource
 * URI. Returns 0 or -1; out receives the tree's absolute path. */
int rel_importer_tree(const char *id, const char *setfile, const char *name,
                      const char *const coef[], const char *const value[], size_t ncoef,
                      char *out, size_t outlen);
/* Removes what rel_importer_tree made. */
void rel_importer_tree_remove(const char *tree, const char *id, const char *setfile);

/* The marked coefficient of the replays' trees: Xuu of remus100.xml set to this value, which
 * the packaged set does not have, so reading it back proves the resource URI was used (the
 * same number as written into the XML, and as the checks compare it). */
#define REL_REPLAY_XUU_TEXT "-2.025"
#define REL_REPLAY_XUU (-2.025)

/* Symmetric vehicle: the replays' trees also make the vehicle symmetric: neutral (B = W = 299 N), CG on the
 * centre line (zg = 0), no propeller torque. Its trimmed straight run is then an exact
 * invariant motion. The real set's is not: Prestero's REMUS 100 is directionally unstable
 * there (eigenvalue +0.95 1/s, sway-yaw), so an accurate integration leaves it, from its
 * own round-off, within a minute or two; its heel makes every force asymmetric. */

/* Opens REMUS100 into f and makes its importer tree <TMPDIR>/<name> with the marked Xuu
 * and the symmetric vehicle (rel_importer_tree); 0, or -1 with a CHECK failure recorded.
 * tree receives its path. */
int rel_replay_open(fmud_fmu *f, const char *name, char *tree, size_t treelen);
/* Removes the tree of rel_replay_open and closes f. */
void rel_replay_close(fmud_fmu *f, const char *tree);

/* The vehicle's seven Real inputs in the order a connected controller feeds them. */
#define REL_NINPUT 7
extern const char *const rel_input_names[REL_NINPUT];

/* What a connected controller holding the trim feeds: the trim fin angles and propeller
 * speed the FMU reports (four fmi2GetReal calls, in rel_input_names order), zero current. */
void rel_trim_inputs(const fmud_fmu *f, fmi2Component c, double v[REL_NINPUT]);

/* Sets all seven inputs in one fmi2SetReal call, as libcosim and OMSimulator do; 1 if fmi2OK. */
int rel_set_inputs(const fmud_fmu *f, fmi2Component c, const double v[REL_NINPUT]);

/* Motion outputs and U at one communication point. */
typedef struct {
    double t;
    double m[REL_NMOTION]; /* x y z phi theta psi u v w p q r */
    double U;
} rel_snap;

/* Reads the motion outputs and U; 0 or -1. */
int rel_snap_get(const fmud_fmu *f, fmi2Component c, double t, rel_snap *s);

/* Checks, by independent kinematics, that a -> b is a straight level run at the speed U
 * through still water: |(u, v, w)| = U, the NED velocity R(phi, theta, psi) (u, v, w) is
 * horizontal, every velocity and angle is unchanged, and the position moved by that NED
 * velocity times (b.t - a.t). Returns the number of failed checks (0 = all passed). */
int rel_check_steady(const rel_snap *a, const rel_snap *b, double U, const char *who);

/* 1 if the bytes of s are valid UTF-8 (a Python host decodes every log message). */
int rel_utf8_valid(const char *s);

#endif
