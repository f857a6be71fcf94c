/* Waypoint list from a CSV resource file (see guidance.h). */
#include "guidance.h"
#include "port.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parses one double from *p up to a comma or end; advances *p past the comma. */
static int parse_field(const char **p, double *v)
{
    char *end = NULL;
    while (**p == ' ' || **p == '\t')
        (*p)++;
    *v = strtod(*p, &end);
    if (end == *p)
        return -1;
    while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n')
        end++;
    if (*end == ',')
        end++;
    else if (*end != '\0')
        return -1;
    *p = end;
    return isfinite(*v) ? 0 : -1;
}

int ap_waypoints_read_csv(const char *path, ap_waypoints *w, char *err, size_t errlen)
{
    FILE *f = port_fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open", path);
        return -1;
    }
    char line[512];
    int lineno = 0, rows = 0, rc = 0, header = 0;
    w->count = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            snprintf(err, errlen, "%s:%d: line too long", path, lineno);
            rc = -1;
            break;
        }
        const char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0')
            continue;
        double v[3];
        const char *q = p;
        int ok = parse_field(&q, &v[0]) == 0 && parse_field(&q, &v[1]) == 0 &&
                 parse_field(&q, &v[2]) == 0 && *q == '\0';
        if (!ok) {
            /* one non-numeric line before the first row is a header; anything else is an error */
            double dummy;
            const char *h = p;
            if (rows == 0 && !header && parse_field(&h, &dummy) != 0) {
                header = 1;
                continue;
            }
            snprintf(err, errlen, "%s:%d: expected three numbers x,y,z", path, lineno);
            rc = -1;
            break;
        }
        if (rows >= AP_MAX_WAYPOINTS) {
            snprintf(err, errlen, "%s:%d: more than %d waypoints", path, lineno,
                     AP_MAX_WAYPOINTS);
            rc = -1;
            break;
        }
        w->x[rows] = v[0];
        w->y[rows] = v[1];
        w->z[rows] = v[2];
        rows++;
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: read error", path);
        rc = -1;
    }
    if (fclose(f) != 0 && rc == 0) {
        snprintf(err, errlen, "%s: close failed", path);
        rc = -1;
    }
    if (rc == 0 && rows == 0) {
        snprintf(err, errlen, "%s: no waypoints", path);
        rc = -1;
    }
    if (rc == 0)
        w->count = rows;
    return rc;
}
