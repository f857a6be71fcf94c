/* The benchmark's logger and solver-line parser (see fmu_host.h). */
#include "fmu_host.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void bh_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
               fmi2String category, fmi2String message, ...)
{
    bh_log *log = env;
    char buf[1024];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message ? message : "", ap);
    va_end(ap);
    if (!log)
        return;
    log->count++;
    if (status >= fmi2Error)
        log->errors++;
    if (status >= fmi2Warning || log->echo)
        fprintf(stderr, "[%s %s %d] %s\n", instanceName ? instanceName : "?",
                category ? category : "?", (int)status, buf);
    if (category && strcmp(category, "logSolver") == 0 && strncmp(buf, "terminated", 10) == 0)
        snprintf(log->solver_line, sizeof log->solver_line, "%s", buf);
}

void bh_parse_solver_line(const char *line, bh_solver_stats *s)
{
    s->steps = s->rhs = s->jac = s->errfails = s->convfails = s->restarts = -1;
    const char *p = line ? strchr(line, ':') : NULL;
    if (!p)
        return;
    long v[6];
    if (sscanf(p + 1, " %ld steps, %ld RHS evaluations, %ld Jacobians, %ld error test failures, "
               "%ld convergence failures, %ld restarts", &v[0], &v[1], &v[2], &v[3], &v[4],
               &v[5]) == 6) {
        s->steps = v[0]; s->rhs = v[1]; s->jac = v[2];
        s->errfails = v[3]; s->convfails = v[4]; s->restarts = v[5];
    }
}
