/* crosscheck_check: checks one exported-FMU directory against the FMI cross-check rules
 * (modelica/fmi-cross-check, FMI-CROSS-CHECK-RULES.md: 9.1.4 files, 9.1.5 directory
 * structure, appendix B CSV rules), the way the cross-check repository's own validation
 * reads them, plus the stricter promises of our writer (at most 10 reference variables,
 * reference times on the communication grid and at StartTime and StopTime).
 *
 *   crosscheck_check DIR      DIR = .../fmus/2.0/cs/<platform>/<tool>/<version>/<Model>
 *
 * Prints every problem found; exit 0 if none, 1 if any, 2 on a usage error. */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <unzip.h>

#define MAX_VARS 4096
#define MAX_COLS 64
#define MAX_NAME 128

static int problems;

static void problem(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void problem(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("crosscheck_check: ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
    problems++;
}

/* ---- the FMU's variables ------------------------------------------------------------ */
typedef struct {
    int n;
    char name[MAX_VARS][MAX_NAME];
    char causality[MAX_VARS][24];
} var_table;

static int find_var(const var_table *v, const char *name)
{
    for (int i = 0; i < v->n; i++)
        if (!strcmp(v->name[i], name))
            return i;
    return -1;
}

static char *unzip_entry(const char *fmu, const char *entry, size_t *len)
{
    unzFile z = unzOpen(fmu);
    if (!z) {
        problem("%s: not a readable zip archive", fmu);
        return NULL;
    }
    char *b = NULL;
    unz_file_info info;
    if (unzLocateFile(z, entry, 1) != UNZ_OK) {
        problem("%s: no %s", fmu, entry);
    } else if (unzGetCurrentFileInfo(z, &info, NULL, 0, NULL, 0, NULL, 0) != UNZ_OK ||
               info.uncompressed_size > 64u * 1024u * 1024u) {
        problem("%s: %s unreadable or implausibly large", fmu, entry);
    } else if (unzOpenCurrentFile(z) != UNZ_OK) {
        problem("%s: cannot open %s", fmu, entry);
    } else {
        b = malloc(info.uncompressed_size + 1);
        const int n = b ? unzReadCurrentFile(z, b, (unsigned)info.uncompressed_size) : -1;
        const int rc = unzCloseCurrentFile(z);
        if (n < 0 || (uLong)n != info.uncompressed_size || rc != UNZ_OK) {
            problem("%s: %s does not unpack (CRC or size)", fmu, entry);
            free(b);
            b = NULL;
        } else {
            b[n] = '\0';
            *len = (size_t)n;
        }
    }
    if (unzClose(z) != UNZ_OK)
        problem("%s: error closing the archive", fmu);
    return b;
}

static int is_el(const xmlNode *n, const char *name)
{
    return n->type == XML_ELEMENT_NODE && !xmlStrcmp(n->name, (const xmlChar *)name);
}

/* Reads the modelDescription of fmu: FMI 2.0, co-simulation, the variables. 0 or -1. */
static int read_fmu(const char *fmu, var_table *v)
{
    size_t len = 0;
    char *xml = unzip_entry(fmu, "modelDescription.xml", &len);
    if (!xml)
        return -1;
    xmlDoc *doc = xmlReadMemory(xml, (int)len, "modelDescription.xml", NULL,
                                XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    free(xml);
    if (!doc) {
        problem("%s: modelDescription.xml is not well-formed XML", fmu);
        return -1;
    }
    int rc = 0;
    xmlNode *root = xmlDocGetRootElement(doc);
    if (!root || !is_el(root, "fmiModelDescription")) {
        problem("%s: root element is not fmiModelDescription", fmu);
        rc = -1;
        goto out;
    }
    xmlChar *ver = xmlGetProp(root, (const xmlChar *)"fmiVersion");
    if (!ver || xmlStrcmp(ver, (const xmlChar *)"2.0"))
        problem("%s: fmiVersion is %s, the directory says 2.0", fmu, ver ? (char *)ver : "(none)");
    xmlFree(ver);
    int cs = 0;
    v->n = 0;
    for (xmlNode *c = root->children; c; c = c->next) {
        if (is_el(c, "CoSimulation"))
            cs = 1;
        if (!is_el(c, "ModelVariables"))
            continue;
        for (xmlNode *s = c->children; s; s = s->next) {
            if (!is_el(s, "ScalarVariable"))
                continue;
            if (v->n == MAX_VARS) {
                problem("%s: more than %d variables", fmu, MAX_VARS);
                rc = -1;
                goto out;
            }
            xmlChar *nm = xmlGetProp(s, (const xmlChar *)"name");
            xmlChar *ca = xmlGetProp(s, (const xmlChar *)"causality");
            snprintf(v->name[v->n], MAX_NAME, "%s", nm ? (char *)nm : "");
            snprintf(v->causality[v->n], sizeof v->causality[0], "%s", ca ? (char *)ca : "local");
            xmlFree(nm);
            xmlFree(ca);
            v->n++;
        }
    }
    if (!cs)
        problem("%s: no CoSimulation element, the directory says cs", fmu);
    if (v->n == 0)
        problem("%s: no variables", fmu);
out:
    xmlFreeDoc(doc);
    return rc;
}

/* ---- files ---------------------------------------------------------------------------- */
static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) ? (long)st.st_size : -1;
}

/* Appendix B: numbers are unquoted C floating literals (decimal here), finite. */
static int c_number(const char *s, double *out)
{
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0;
    while (isdigit((unsigned char)*p)) { p++; digits++; }
    if (*p == '.') {
        p++;
        while (isdigit((unsigned char)*p)) { p++; digits++; }
    }
    if (!digits)
        return -1;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!isdigit((unsigned char)*p))
            return -1;
        while (isdigit((unsigned char)*p))
            p++;
    }
    if (*p)
        return -1;
    errno = 0;
    *out = strtod(s, NULL);
    return errno == ERANGE || !isfinite(*out) ? -1 : 0;
}

typedef struct {
    int ncols;
    char names[MAX_COLS][MAX_NAME];
    size_t nrows;
    double *t;      /* time column */
    double t_first, t_last;
} csv_info;

/* Splits line (no newline) at commas into at most max fields; returns the count, or -1. */
static int split(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        if (n == max)
            return -1;
        f[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            return n;
        *c = '\0';
        p = c + 1;
    }
}

/* Checks one CSV of the cross-check rules; the names must be variables of v (inputs only
 * when inputs_only). Fills ci; 0 if it could be read at all. */
static int check_csv(const char *path, const var_table *v, int inputs_only, csv_info *ci)
{
    memset(ci, 0, sizeof *ci);
    const long size = file_size(path);
    if (size < 0) {
        problem("%s: missing", path);
        return -1;
    }
    if (size > 1000000)
        problem("%s: %ld bytes, the rules allow 1 MB", path, size);
    FILE *f = fopen(path, "r");
    if (!f) {
        problem("%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL, *fld[MAX_COLS];
    size_t cap = 0, lineno = 0, tcap = 0;
    ssize_t len;
    int rc = -1;
    while ((len = getline(&line, &cap, f)) > 0) {
        lineno++;
        if (line[len - 1] != '\n') {
            problem("%s:%zu: the last line has no line end", path, lineno);
        } else {
            line[--len] = '\0';
        }
        if (len > 0 && line[len - 1] == '\r')
            line[--len] = '\0';
        const int n = split(line, fld, MAX_COLS);
        if (n < 0) {
            problem("%s:%zu: more than %d columns", path, lineno, MAX_COLS);
            goto out;
        }
        if (lineno == 1) {
            ci->ncols = n;
            for (int j = 0; j < n; j++) {
                const size_t l = strlen(fld[j]);
                if (l < 3 || fld[j][0] != '"' || fld[j][l - 1] != '"') {
                    problem("%s:1: column %d name %s is not in double quotes", path, j + 1,
                            l ? fld[j] : "(empty; a separator at the end of the line?)");
                    snprintf(ci->names[j], MAX_NAME, "%s", fld[j]);
                } else {
                    snprintf(ci->names[j], MAX_NAME, "%.*s", (int)(l - 2), fld[j] + 1);
                }
                for (int k = 0; k < j; k++)
                    if (!strcmp(ci->names[k], ci->names[j]))
                        problem("%s:1: column %s twice", path, ci->names[j]);
                if (j == 0) {
                    if (strcmp(ci->names[0], "time"))
                        problem("%s:1: the first column is %s, not time", path, ci->names[0]);
                    continue;
                }
                const int k = find_var(v, ci->names[j]);
                if (k < 0)
                    problem("%s:1: %s is no variable of the FMU", path, ci->names[j]);
                else if (inputs_only && strcmp(v->causality[k], "input"))
                    problem("%s:1: %s is not an input of the FMU (causality %s)", path,
                            ci->names[j], v->causality[k]);
            }
            if (n < 2)
                problem("%s:1: no variable besides time", path);
            continue;
        }
        if (n != ci->ncols) {
            problem("%s:%zu: %d fields, the header has %d", path, lineno, n, ci->ncols);
            goto out;
        }
        double t = 0.0;
        for (int j = 0; j < n; j++) {
            double x;
            if (c_number(fld[j], &x) != 0) {
                problem("%s:%zu: column %d \"%s\" is not a finite decimal number", path, lineno,
                        j + 1, fld[j]);
                goto out;
            }
            if (j == 0)
                t = x;
        }
        if (ci->nrows == tcap) {
            tcap = tcap ? 2 * tcap : 1024;
            double *nt = realloc(ci->t, tcap * sizeof *nt);
            if (!nt) {
                problem("%s: out of memory", path);
                goto out;
            }
            ci->t = nt;
        }
        if (ci->nrows > 0 && t < ci->t[ci->nrows - 1])
            problem("%s:%zu: time %g goes back (previous %g)", path, lineno, t,
                    ci->t[ci->nrows - 1]);
        ci->t[ci->nrows++] = t;
    }
    if (ferror(f))
        problem("%s: read error", path);
    else if (lineno == 0)
        problem("%s: empty", path);
    else if (ci->nrows < 2)
        problem("%s: fewer than two data rows", path);
    else
        rc = 0;
    if (ci->nrows > 0) {
        ci->t_first = ci->t[0];
        ci->t_last = ci->t[ci->nrows - 1];
    }
out:
    free(line);
    fclose(f);
    return rc;
}

/* ---- the _ref.opt --------------------------------------------------------------------- */
typedef struct {
    double start, stop, step, reltol, interval;
    int have_interval;
} ref_opt;

static int check_opt(const char *path, ref_opt *o)
{
    memset(o, 0, sizeof *o);
    const long size = file_size(path);
    if (size < 0) {
        problem("%s: missing", path);
        return -1;
    }
    if (size > 1000000)
        problem("%s: larger than 1 MB", path);
    FILE *f = fopen(path, "r");
    if (!f) {
        problem("%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    static const char *const keys[] = {"StartTime", "StopTime", "StepSize", "RelTol",
                                       "AbsTol", "SolverType", "OutputIntervalLength"};
    int seen[7] = {0};
    char *line = NULL;
    size_t cap = 0, lineno = 0;
    while (getline(&line, &cap, f) > 0) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        char *comma = strchr(line, ',');
        if (!comma || strchr(comma + 1, ',')) {
            problem("%s:%zu: not 'Key, value'", path, lineno);
            continue;
        }
        *comma = '\0';
        char *val = comma + 1;
        while (*val == ' ')
            val++;
        int k = -1;
        for (int i = 0; i < 7; i++)
            if (!strcmp(line, keys[i]))
                k = i;
        if (k < 0) {
            problem("%s:%zu: unknown key '%s'", path, lineno, line);
            continue;
        }
        if (seen[k]++)
            problem("%s:%zu: %s twice", path, lineno, keys[k]);
        double x = 0.0;
        if (k != 5 && c_number(val, &x) != 0) {
            problem("%s:%zu: %s value '%s' is not a number", path, lineno, keys[k], val);
            continue;
        }
        switch (k) {
        case 0: o->start = x; break;
        case 1: o->stop = x; break;
        case 2: o->step = x; break;
        case 3: o->reltol = x; break;
        case 6: o->interval = x; o->have_interval = 1; break;
        default: break;
        }
    }
    free(line);
    fclose(f);
    int rc = 0;
    for (int i = 0; i < 4; i++)
        if (!seen[i]) {
            problem("%s: required element %s missing", path, keys[i]);
            rc = -1;
        }
    if (rc == 0) {
        if (!(o->start < o->stop))
            problem("%s: StartTime %g is not before StopTime %g", path, o->start, o->stop);
        if (o->step < 0 || o->step > o->stop - o->start)
            problem("%s: StepSize %g outside [0, StopTime - StartTime]", path, o->step);
        if (!(o->reltol > 0 && o->reltol < 1))
            problem("%s: RelTol %g is not in (0, 1)", path, o->reltol);
        if (o->have_interval && !(o->interval > 0))
            problem("%s: OutputIntervalLength %g is not positive", path, o->interval);
    }
    return rc;
}

/* x is a whole multiple of h (relative to the size of x) */
static int on_grid(double x, double h)
{
    const double k = x / h;
    return fabs(k - nearbyint(k)) < 1e-6;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fputs("usage: crosscheck_check DIR   (DIR = .../fmus/2.0/cs/<platform>/<tool>/<version>/<Model>)\n",
              stderr);
        return 2;
    }
    LIBXML_TEST_VERSION
    char dir[3072];
    snprintf(dir, sizeof dir, "%s", argv[1]);
    size_t dl = strlen(dir);
    while (dl > 1 && dir[dl - 1] == '/')
        dir[--dl] = '\0';

    /* 9.1.5: fmus/{FMI_Version}/{FMI_Type}/{Platform}/{Tool}/{Version}/{Model_Name} */
    char segs[8][256];
    int ns = 0;
    {
        char tmp[3072];
        snprintf(tmp, sizeof tmp, "%s", dir);
        char *p = tmp + strlen(tmp);
        while (ns < 7 && p > tmp) {
            char *slash = p;
            while (slash > tmp && slash[-1] != '/')
                slash--;
            snprintf(segs[ns++], sizeof segs[0], "%.*s", (int)(p - slash), slash);
            p = slash > tmp ? slash - 1 : tmp;
        }
    }
    const char *model = ns > 0 ? segs[0] : "";
    if (ns < 7 || strcmp(segs[6], "fmus")) {
        problem("%s: not fmus/<FMI version>/<type>/<platform>/<tool>/<version>/<model>", dir);
    } else {
        if (strcmp(segs[5], "1.0") && strcmp(segs[5], "2.0"))
            problem("%s: FMI version directory '%s' is not 1.0 or 2.0", dir, segs[5]);
        if (strcmp(segs[4], "cs") && strcmp(segs[4], "me"))
            problem("%s: FMI type directory '%s' is not cs or me", dir, segs[4]);
        static const char *const plats[] = {"c-code", "darwin64", "linux32", "linux64", "win32", "win64"};
        int ok = 0;
        for (size_t i = 0; i < sizeof plats / sizeof plats[0]; i++)
            ok |= !strcmp(segs[3], plats[i]);
        if (!ok)
            problem("%s: platform directory '%s' is not one of the rules' platforms", dir, segs[3]);
        if (strcmp(segs[5], "2.0") || strcmp(segs[4], "cs"))
            problem("%s: this checker knows FMI 2.0 co-simulation only", dir);
    }

    /* 9.1.4: the files, nothing else (notCompliantWithLatestRules would disown them) */
    char fmu[4096], in[4096], ref[4096], opt[4096];
    snprintf(fmu, sizeof fmu, "%s/%s.fmu", dir, model);
    snprintf(in, sizeof in, "%s/%s_in.csv", dir, model);
    snprintf(ref, sizeof ref, "%s/%s_ref.csv", dir, model);
    snprintf(opt, sizeof opt, "%s/%s_ref.opt", dir, model);
    int readme = 0;
    DIR *d = opendir(dir);
    if (!d) {
        problem("%s: cannot open the directory: %s", dir, strerror(errno));
        return 1;
    }
    for (struct dirent *e; (e = readdir(d));) {
        const char *n = e->d_name;
        if (!strcmp(n, ".") || !strcmp(n, ".."))
            continue;
        char want[4][sizeof segs[0] + 16];
        snprintf(want[0], sizeof want[0], "%s.fmu", model);
        snprintf(want[1], sizeof want[1], "%s_in.csv", model);
        snprintf(want[2], sizeof want[2], "%s_ref.csv", model);
        snprintf(want[3], sizeof want[3], "%s_ref.opt", model);
        int known = 0;
        for (int i = 0; i < 4; i++)
            known |= !strcmp(n, want[i]);
        if (!strcmp(n, "README.txt") || !strcmp(n, "README.md")) {
            known = 1;
            readme = 1;
        }
        if (!known)
            problem("%s: unexpected file %s%s", dir, n,
                    !strcmp(n, "notCompliantWithLatestRules") ? " (the submission disowns itself)" : "");
    }
    closedir(d);
    if (!readme)
        problem("%s: no README.txt or README.md", dir);

    const long fsize = file_size(fmu);
    var_table *v = calloc(1, sizeof *v);
    if (!v) {
        problem("out of memory");
        return 1;
    }
    if (fsize < 0)
        problem("%s: missing", fmu);
    else if (fsize > 10000000)
        problem("%s: %ld bytes, the rules allow 10 MB for an FMU", fmu, fsize);
    const int have_fmu = fsize >= 0 && read_fmu(fmu, v) == 0;

    ref_opt o;
    const int have_opt = check_opt(opt, &o) == 0;

    int has_inputs = 0;
    for (int i = 0; i < v->n; i++)
        has_inputs |= !strcmp(v->causality[i], "input");
    csv_info ci, cr;
    memset(&ci, 0, sizeof ci);
    memset(&cr, 0, sizeof cr);
    int have_in = 0;
    if (file_size(in) >= 0 || has_inputs) /* our FMUs have inputs: the file must be there */
        have_in = have_fmu && check_csv(in, v, 1, &ci) == 0;
    if (have_in) /* "must match the input variables": each input has its column */
        for (int i = 0; i < v->n; i++) {
            if (strcmp(v->causality[i], "input"))
                continue;
            int found = 0;
            for (int j = 1; j < ci.ncols; j++)
                found |= !strcmp(ci.names[j], v->name[i]);
            if (!found)
                problem("%s: no column for the FMU input %s", in, v->name[i]);
        }
    const int have_ref = have_fmu && check_csv(ref, v, 0, &cr) == 0;
    if (have_ref && cr.ncols - 1 > 10)
        problem("%s: %d variables, more than the 10 the rules recommend", ref, cr.ncols - 1);

    if (have_opt && have_ref) {
        const double eps = 1e-9 * fmax(1.0, fabs(o.stop));
        if (fabs(cr.t_first - o.start) > eps)
            problem("%s: starts at %g, StartTime is %g", ref, cr.t_first, o.start);
        if (fabs(cr.t_last - o.stop) > eps)
            problem("%s: ends at %g, StopTime is %g", ref, cr.t_last, o.stop);
        for (size_t i = 0; i < cr.nrows && o.step > 0; i++)
            if (!on_grid(cr.t[i] - o.start, o.step)) {
                problem("%s: time %g is not a communication point (StepSize %g)", ref, cr.t[i], o.step);
                break;
            }
        if (o.have_interval) {
            if (o.step > 0 && !on_grid(o.interval, o.step))
                problem("%s: OutputIntervalLength %g is no multiple of StepSize %g", opt, o.interval, o.step);
            for (size_t i = 1; i + 1 < cr.nrows; i++)
                if (fabs(cr.t[i] - cr.t[i - 1] - o.interval) > 1e-6 * o.interval) {
                    problem("%s: rows %zu and %zu are %g s apart, OutputIntervalLength is %g",
                            ref, i + 1, i + 2, cr.t[i] - cr.t[i - 1], o.interval);
                    break;
                }
        }
    }
    if (have_opt && have_in) {
        const double eps = 1e-9 * fmax(1.0, fabs(o.stop));
        if (ci.t_first > o.start + eps || ci.t_last < o.stop - eps)
            problem("%s: covers [%g, %g], not the run [%g, %g]", in, ci.t_first, ci.t_last,
                    o.start, o.stop);
        /* every communication point has its row, or the held inputs would be guessed */
        if (o.step > 0) {
            const size_t want = (size_t)nearbyint((o.stop - o.start) / o.step) + 1;
            size_t at_points = 0;
            for (size_t i = 0; i < ci.nrows; i++)
                at_points += on_grid(ci.t[i] - o.start, o.step);
            if (at_points < want)
                problem("%s: %zu rows at communication points, the run has %zu", in, at_points, want);
        }
    }
    free(ci.t);
    free(cr.t);
    free(v);
    xmlCleanupParser();
    if (problems)
        printf("crosscheck_check: %s: %d problem%s\n", dir, problems, problems == 1 ? "" : "s");
    else
        printf("crosscheck_check: %s: complies (FMU, _in.csv, _ref.csv, _ref.opt, README)\n", dir);
    return problems ? 1 : 0;
}
