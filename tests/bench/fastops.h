/* Prototype for the solver owner: our own compiled kernels for the serial N_Vector, the dense
 * SUNMatrix and the dense LU that CVODE calls. Debian 12's SUNDIALS 6.4.1 libraries (static
 * and shared) are built without optimisation (every loop index lives on the stack), and
 * with 16 states CVODE's time is mostly in these small kernels. Installing these function
 * pointers into the ops tables changes the speed only, not the arithmetic CVODE asks for. */
#ifndef AUV_BENCH_FASTOPS_H
#define AUV_BENCH_FASTOPS_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

/* Replaces the vector operations of a serial vector (clones made later inherit them). */
void fastops_vector(N_Vector v);

/* Replaces copy, scale-add-identity, zero and clone of a dense matrix (clones inherit). */
void fastops_matrix(SUNMatrix A);

/* Replaces setup (LU with partial pivoting) and solve of a SUNLinSol_Dense solver. */
void fastops_dense_solver(SUNLinearSolver S);

#endif
