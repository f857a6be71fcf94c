/* CSV splitting and quoting (see fr_csv.h). */
#include "fr_csv.h"

#include <stdlib.h>
#include <string.h>

static int push(fr_csv_row *row, char *f)
{
    if (row->n == row->cap) {
        size_t cap = row->cap ? row->cap * 2 : 16;
        char **p = realloc(row->fields, cap * sizeof *p);
        if (!p) return -1;
        row->fields = p;
        row->cap = cap;
    }
    row->fields[row->n++] = f;
    return 0;
}

int fr_csv_split(char *line, fr_csv_row *row)
{
    row->n = 0;
    char *p = line;
    for (;;) {
        char *start = p;
        if (*p == '"') {
            /* Unquote in place: w trails r. */
            char *r = p + 1, *w = p;
            for (;;) {
                if (*r == '\0') return -1;
                if (*r == '"') {
                    if (r[1] == '"') {
                        *w++ = '"';
                        r += 2;
                        continue;
                    }
                    r++;
                    break;
                }
                *w++ = *r++;
            }
            while (*r == ' ' || *r == '\t') r++;
            if (*r != ',' && *r != '\0') return -1;
            char sep = *r;
            *w = '\0';
            if (push(row, start) != 0) return -1;
            if (sep == '\0') return 0;
            p = r + 1;
        } else {
            char *comma = strchr(p, ',');
            if (comma) *comma = '\0';
            if (push(row, start) != 0) return -1;
            if (!comma) return 0;
            p = comma + 1;
        }
    }
}

void fr_csv_row_free(fr_csv_row *row)
{
    free(row->fields);
    row->fields = NULL;
    row->n = row->cap = 0;
}

/* True if s must be quoted as a CSV field. */
static int needs_quote(const char *s)
{
    size_t n = strlen(s);
    int quote = n > 0 && (s[0] == ' ' || s[n - 1] == ' ' || s[0] == '\t' || s[n - 1] == '\t');
    for (const char *c = s; *c && !quote; c++)
        if (*c == ',' || *c == '"' || *c == '\n' || *c == '\r') quote = 1;
    return quote;
}

size_t fr_csv_format_field(char *out, const char *s)
{
    size_t n = 0;
    int quote = needs_quote(s);
    if (quote) out[n++] = '"';
    for (const char *c = s; *c; c++) {
        if (quote && *c == '"') out[n++] = '"';
        out[n++] = *c;
    }
    if (quote) out[n++] = '"';
    return n;
}

void fr_csv_write_field(FILE *f, const char *s)
{
    if (!needs_quote(s)) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (const char *c = s; *c; c++) {
        if (*c == '"') fputc('"', f);
        fputc(*c, f);
    }
    fputc('"', f);
}
