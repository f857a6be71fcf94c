/* What the benchmark adds to the tests' FMU loader (tests/fmu/fmu_driver.h): a logger that
 * keeps the solver statistics line, and its parser. Host side only. */
#ifndef AUV_BENCH_FMU_HOST_H
#define AUV_BENCH_FMU_HOST_H

#include <stddef.h>
#include "fmu_driver.h"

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
