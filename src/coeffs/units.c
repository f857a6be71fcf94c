/* Unit parser: a small recursive-descent grammar
 *   expr    := term (('*' | '/') term)*          (left-associative: a/b*c = a*c/b)
 *   term    := primary ('^' integer)?
 *   primary := symbol | '1' | '(' expr ')'
 * Exponents are bounded so that a hostile string cannot overflow the counters. */
#include "units.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define UNIT_MAX_EXP 24   /* |exponent| bound of any base unit after combination */
#define UNIT_MAX_DEPTH 8  /* parenthesis nesting */

typedef struct {
    const char *sym;
    int e[UD_COUNT];
    double scale;
} unit_symbol;

static const unit_symbol symbols[] = {
    {"kg", {1, 0, 0, 0}, 1.0},
    {"m", {0, 1, 0, 0}, 1.0},
    {"s", {0, 0, 1, 0}, 1.0},
    {"N", {1, 1, -2, 0}, 1.0},
    {"Pa", {1, -1, -2, 0}, 1.0},
    {"rad", {0, 0, 0, 1}, 1.0},
    {"deg", {0, 0, 0, 1}, 3.14159265358979323846 / 180.0},
    {"rpm", {0, 0, -1, 0}, 1.0 / 60.0}, /* rev/min -> rev/s */
    {"rev", {0, 0, 0, 0}, 1.0},
};

typedef struct {
    const char *s;
    size_t pos;
    int depth;
    char *err;
    size_t errlen;
} uparser;

static int fail(uparser *p, const char *what)
{
    if (p->err && p->errlen) snprintf(p->err, p->errlen, "%s at position %zu", what, p->pos + 1);
    return -1;
}

static void skip_ws(uparser *p)
{
    while (p->s[p->pos] == ' ' || p->s[p->pos] == '\t') p->pos++;
}

static int check_bounds(uparser *p, const unit_dim *u)
{
    for (int i = 0; i < UD_COUNT; i++)
        if (abs(u->e[i]) > UNIT_MAX_EXP) return fail(p, "exponent too large");
    if (!isfinite(u->scale) || u->scale == 0.0) return fail(p, "scale out of range");
    return 0;
}

static int parse_expr(uparser *p, unit_dim *out);

static int parse_primary(uparser *p, unit_dim *out)
{
    skip_ws(p);
    char c = p->s[p->pos];
    if (c == '(') {
        if (++p->depth > UNIT_MAX_DEPTH) return fail(p, "parentheses nested too deeply");
        p->pos++;
        if (parse_expr(p, out)) return -1;
        skip_ws(p);
        if (p->s[p->pos] != ')') return fail(p, "expected ')'");
        p->pos++;
        p->depth--;
        return 0;
    }
    if (c == '1' && !isdigit((unsigned char)p->s[p->pos + 1])) {
        p->pos++;
        memset(out->e, 0, sizeof out->e);
        out->scale = 1.0;
        return 0;
    }
    size_t start = p->pos, len = 0;
    while (isalpha((unsigned char)p->s[p->pos])) p->pos++, len++;
    if (len == 0) return fail(p, "expected a unit symbol");
    for (size_t i = 0; i < sizeof symbols / sizeof symbols[0]; i++)
        if (strlen(symbols[i].sym) == len && strncmp(symbols[i].sym, p->s + start, len) == 0) {
            memcpy(out->e, symbols[i].e, sizeof out->e);
            out->scale = symbols[i].scale;
            return 0;
        }
    p->pos = start;
    return fail(p, "unknown unit symbol (known: kg m s N Pa rad deg rpm rev 1)");
}

static int parse_term(uparser *p, unit_dim *out)
{
    if (parse_primary(p, out)) return -1;
    skip_ws(p);
    if (p->s[p->pos] != '^') return 0;
    p->pos++;
    skip_ws(p);
    int sign = 1;
    if (p->s[p->pos] == '-' || p->s[p->pos] == '+') sign = p->s[p->pos++] == '-' ? -1 : 1;
    if (!isdigit((unsigned char)p->s[p->pos])) return fail(p, "expected an integer exponent");
    int k = 0;
    while (isdigit((unsigned char)p->s[p->pos])) {
        k = 10 * k + (p->s[p->pos++] - '0');
        if (k > UNIT_MAX_EXP) return fail(p, "exponent too large");
    }
    k *= sign;
    for (int i = 0; i < UD_COUNT; i++) out->e[i] *= k;
    out->scale = pow(out->scale, k);
    return check_bounds(p, out);
}

static int parse_expr(uparser *p, unit_dim *out)
{
    if (parse_term(p, out)) return -1;
    for (;;) {
        skip_ws(p);
        char op = p->s[p->pos];
        if (op != '*' && op != '/') return 0;
        p->pos++;
        unit_dim rhs;
        if (parse_term(p, &rhs)) return -1;
        int sgn = op == '*' ? 1 : -1;
        for (int i = 0; i < UD_COUNT; i++) out->e[i] += sgn * rhs.e[i];
        out->scale = op == '*' ? out->scale * rhs.scale : out->scale / rhs.scale;
        if (check_bounds(p, out)) return -1;
    }
}

/* Parses a unit string; see units.h. */
int unit_parse(const char *s, unit_dim *out, char *err, size_t errlen)
{
    uparser p = {s, 0, 0, err, errlen};
    memset(out->e, 0, sizeof out->e);
    out->scale = 1.0;
    if (!s) return fail(&p, "missing unit");
    skip_ws(&p);
    if (s[p.pos] == '\0') return fail(&p, "empty unit");
    if (s[p.pos] == '-') {
        p.pos++;
        skip_ws(&p);
        if (s[p.pos] != '\0') return fail(&p, "unexpected text after '-'");
        return 0;
    }
    unit_dim u;
    if (parse_expr(&p, &u)) return -1;
    skip_ws(&p);
    if (s[p.pos] != '\0') return fail(&p, "unexpected character");
    *out = u;
    return 0;
}

/* Compares exponents. */
int unit_same_dim(const int a[UD_COUNT], const int b[UD_COUNT])
{
    for (int i = 0; i < UD_COUNT; i++)
        if (a[i] != b[i]) return 0;
    return 1;
}

/* Appends "sym" or "sym^k" (k = |e|) with a '*' separator. */
static void append_factor(char *buf, size_t buflen, size_t *len, int *count, const char *sym,
                          int k)
{
    char tmp[32];
    if (k == 1) snprintf(tmp, sizeof tmp, "%s%s", *count ? "*" : "", sym);
    else snprintf(tmp, sizeof tmp, "%s%s^%d", *count ? "*" : "", sym, k);
    size_t tl = strlen(tmp);
    if (*len + tl < buflen) {
        memcpy(buf + *len, tmp, tl + 1);
        *len += tl;
    }
    (*count)++;
}

/* Canonical SI spelling; see units.h. */
void unit_format(const int e[UD_COUNT], char *buf, size_t buflen)
{
    static const char *const base[UD_COUNT] = {"kg", "m", "s", "rad"};
    if (!buf || buflen == 0) return;
    buf[0] = '\0';
    char num[64] = "", den[64] = "";
    size_t nl = 0, dl = 0;
    int nc = 0, dc = 0;
    for (int i = 0; i < UD_COUNT; i++) {
        if (e[i] > 0) append_factor(num, sizeof num, &nl, &nc, base[i], e[i]);
        if (e[i] < 0) append_factor(den, sizeof den, &dl, &dc, base[i], -e[i]);
    }
    if (nc == 0 && dc == 0) return;
    if (dc == 0) snprintf(buf, buflen, "%s", num);
    else if (dc == 1) snprintf(buf, buflen, "%s/%s", nc ? num : "1", den);
    else snprintf(buf, buflen, "%s/(%s)", nc ? num : "1", den);
}
