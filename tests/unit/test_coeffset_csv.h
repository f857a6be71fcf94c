/* Test helper for the coefficient-set tests: reads the data CSVs (name,value,unit,group,
 * source,note; RFC 4180 quoting) independently of the loader under test, and converts a
 * CSV value to SI with its own small unit table. Header-only (static), so that it does not
 * become a test of its own. */
#ifndef TEST_COEFFSET_CSV_H
#define TEST_COEFFSET_CSV_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CSVT_MAX_ROWS 400

typedef struct {
    char name[64];
    char value[64];
    char unit[96];
} csvt_row;

typedef struct {
    int n;
    csvt_row row[CSVT_MAX_ROWS];
} csvt_table;

/* Reads one field (quoted or not) starting at *p into out; advances past the separator. */
static void csvt_field(const char **p, char *out, size_t outlen)
{
    const char *s = *p;
    size_t k = 0;
    if (*s == '"') {
        s++;
        for (;;) {
            if (*s == '\0') break;
            if (*s == '"' && s[1] == '"') { if (k + 1 < outlen) out[k++] = '"'; s += 2; continue; }
            if (*s == '"') { s++; break; }
            if (k + 1 < outlen) out[k++] = *s;
            s++;
        }
    } else {
        while (*s && *s != ',' && *s != '\n' && *s != '\r') {
            if (k + 1 < outlen) out[k++] = *s;
            s++;
        }
    }
    out[k] = '\0';
    if (*s == ',') s++;
    *p = s;
}

/* Loads a whole CSV (header skipped); returns 0 on success. Rows may span lines inside quotes. */
static int csvt_load(const char *path, csvt_table *t)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    static char buf[1 << 20];
    size_t len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[len] = '\0';
    const char *p = strchr(buf, '\n');
    if (!p) return -1;
    p++;
    t->n = 0;
    char scratch[4096];
    while (*p && t->n < CSVT_MAX_ROWS) {
        csvt_row *r = &t->row[t->n];
        csvt_field(&p, r->name, sizeof r->name);
        csvt_field(&p, r->value, sizeof r->value);
        csvt_field(&p, r->unit, sizeof r->unit);
        for (int i = 0; i < 3; i++) csvt_field(&p, scratch, sizeof scratch); /* group source note */
        while (*p == '\r' || *p == '\n') p++;
        if (r->name[0]) t->n++;
    }
    return 0;
}

static const csvt_row *csvt_find(const csvt_table *t, const char *name)
{
    for (int i = 0; i < t->n; i++)
        if (strcmp(t->row[i].name, name) == 0) return &t->row[i];
    return NULL;
}

/* SI factor of a CSV unit: the data sheets use coherent SI except deg and rpm. */
static double csvt_si_factor(const char *unit)
{
    if (strcmp(unit, "deg") == 0) return 3.14159265358979323846 / 180.0;
    if (strcmp(unit, "rpm") == 0) return 1.0 / 60.0;
    return 1.0;
}

/* k of a CSV unit "nondim (rho/2 L^k) x ...", or -1. */
static int csvt_nondim_k(const char *unit)
{
    int k;
    if (sscanf(unit, "nondim (rho/2 L^%d)", &k) == 1) return k;
    return -1;
}


#ifdef AUV_COEFFSET_H
/* Traceability: every entry whose name is a CSV row has the CSV's value (in SI via the
 * CSV's unit, or as written with the CSV's k for a non-dimensional row) and the CSV's unit.
 * Entries not in the CSV must be listed in `extra` (NULL-terminated). Written units that
 * differ from the CSV spelling only as "-" vs "1" are accepted; rows in `unit_exempt` are
 * compared by value only. Returns the number of entries traced. */
static int csvt_trace(const coeffset *cs, const csvt_table *t, const char *const *extra,
                      const char *const *unit_exempt)
{
    int traced = 0;
    for (size_t i = 0; i < coeffset_count(cs); i++) {
        const char *name = coeffset_name(cs, i);
        const csvt_row *r = csvt_find(t, name);
        if (!r) {
            int listed = 0;
            for (const char *const *e = extra; e && *e; e++) listed |= strcmp(*e, name) == 0;
            CHECK(listed, "entry %s is not a row of the CSV and not in the list of extras", name);
            continue;
        }
        char *end;
        double v = strtod(r->value, &end);
        CHECK(end != r->value && *end == '\0', "CSV value of %s (%s) is not a number", name, r->value);
        int k = csvt_nondim_k(r->unit);
        if (k >= 0) {
            CHECK(coeffset_nondim_scale(cs, i) == k, "%s: scale k %d, CSV says %d", name,
                  coeffset_nondim_scale(cs, i), k);
            CHECK_REL(coeffset_value(cs, i), v, 1e-15, name);
        } else {
            CHECK(coeffset_nondim_scale(cs, i) == -1, "%s is nondim in the set but not in the CSV", name);
            CHECK_REL(coeffset_value(cs, i), v * csvt_si_factor(r->unit), 1e-14, name);
            int exempt = 0;
            for (const char *const *e = unit_exempt; e && *e; e++) exempt |= strcmp(*e, name) == 0;
            const char *wu = coeffset_unit_written(cs, i);
            int same = strcmp(wu, r->unit) == 0 || (strcmp(r->unit, "-") == 0 && strcmp(wu, "1") == 0);
            CHECK(same || exempt, "%s: unit written \"%s\", CSV \"%s\"", name, wu, r->unit);
        }
        traced++;
    }
    return traced;
}
#endif

#endif
