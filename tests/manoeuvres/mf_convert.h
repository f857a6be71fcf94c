/* Conversions and comparisons of run CSVs: the plain single-FMU form of a system CSV (for
 * plot_run.gp), the FMI cross-check files, mirror symmetry and replay comparison. */
#ifndef MF_CONVERT_H
#define MF_CONVERT_H

#include "mf_csv.h"

/* Writes c to path with "vehicle.X" renamed X and "autopilot.X" renamed ap_X. 0 or -1. */
int mf_write_plain(const mf_csv *c, const char *path);

/* Writes the FMI cross-check files DIR/MODEL_in.csv (time and the vehicle inputs: those of
 * the comma-separated list inputs, each of which the run must have recorded, or with NULL
 * those of the usual vehicle inputs it has; one row per communication point, each value
 * held over the step that follows it) and DIR/MODEL_ref.csv (time and at most 10 motion outputs, thinned to every k-th
 * communication point if needed to stay under the rules' 1 MB, *interval = the spacing),
 * quoted names, numbers in the shortest form that reads back exactly. 0 or -1. */
int mf_write_crosscheck(const mf_csv *c, const char *dir, const char *model, const char *inputs,
                        double *interval);

/* B against A mirrored in the vertical x-z plane (y v p r phi psi delta_r change sign).
 * Prints the largest difference per column; 0 if every one is <= tol, 1 if not, -1 on a
 * structural problem (different times, missing columns). */
int mf_mirror(const mf_csv *a, const mf_csv *b, double tol);

/* Every column of ref (but time) against the same-named column of run at the same
 * times: prints the largest absolute difference per column and stores the largest
 * over the position columns (x y z) in *pos_max and over the angles in *ang_max (rad).
 * 0, or -1 on a structural problem. */
int mf_compare(const mf_csv *ref, const mf_csv *run, double *pos_max, double *ang_max);

#endif
