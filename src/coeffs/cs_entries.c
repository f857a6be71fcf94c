/* Builder helpers: attributes, strict number syntax, names, and the numeric elements that
 * become entries (name, value, unit -> SI with dimension check) or uses (ref="..."). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/tree.h>

#include "cs_xml.h"

/* ---- the set under construction -------------------------------------------------------- */


int csb_oom(builder *b) { return cs_report(b->x, 0, NULL, "coefficientSet", "", "out of memory"); }

/* Appends a string to the pool; offset in *off. */
int csb_pool_add(coeffset *cs, const char *s, size_t *off)
{
    size_t n = strlen(s) + 1;
    if (cs->pool_len + n > cs->pool_cap) {
        size_t cap = cs->pool_cap ? cs->pool_cap : 1024;
        while (cap < cs->pool_len + n) cap *= 2;
        char *p = realloc(cs->pool, cap);
        if (!p) return -1;
        cs->pool = p;
        cs->pool_cap = cap;
    }
    memcpy(cs->pool + cs->pool_len, s, n);
    *off = cs->pool_len;
    cs->pool_len += n;
    return 0;
}

coeffset *cs_new(void)
{
    coeffset *cs = calloc(1, sizeof *cs);
    if (!cs) return NULL;
    size_t off;
    if (csb_pool_add(cs, "", &off)) { /* offset 0 is the empty string */
        free(cs);
        return NULL;
    }
    for (int i = 0; i < CS_RB_N; i++) cs->rb[i] = -1;
    for (int i = 0; i < CS_HY_N; i++) cs->hy[i] = -1;
    for (int i = 0; i < CS_CF_N; i++) cs->cf.slot[i] = -1;
    for (int i = 0; i < CS_PR_N; i++) cs->prop.slot[i] = -1;
    for (int c = 0; c < FIN_NCHAN; c++)
        for (int i = 0; i < CS_AC_N; i++) cs->act[c].slot[i] = -1;
    cs->scaling_length = -1;
    return cs;
}

/* Attribute value (xmlFree it) or NULL when absent; *fail set on allocation failure. */
xmlChar *csb_attr(builder *b, xmlNodePtr n, const char *name, int *fail)
{
    if (!xmlHasNsProp(n, (const xmlChar *)name, NULL)) return NULL;
    xmlChar *v = xmlGetNoNsProp(n, (const xmlChar *)name);
    if (!v) {
        *fail = 1;
        csb_oom(b);
    }
    return v;
}

int csb_has_attr(xmlNodePtr n, const char *name)
{
    return xmlHasNsProp(n, (const xmlChar *)name, NULL) != NULL;
}

/* Strict number syntax: the whole string (surrounding blanks allowed) is one number. */
int csb_parse_number(const char *s, double *v)
{
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') s++;
    if (!*s) return -1;
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    if (end == s) return -1;
    while (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r') end++;
    if (*end) return -1;
    if (!isfinite(d) || (errno == ERANGE && fabs(d) > 1.0)) return -2;
    *v = d;
    return 0;
}

int csb_parse_bool(const char *s, int *v)
{
    if (strcmp(s, "true") == 0 || strcmp(s, "1") == 0) return *v = 1, 0;
    if (strcmp(s, "false") == 0 || strcmp(s, "0") == 0) return *v = 0, 0;
    return -1;
}

int csb_parse_int(const char *s, int lo, int hi, int *v)
{
    char *end;
    errno = 0;
    long k = strtol(s, &end, 10);
    if (end == s || *end || errno || k < lo || k > hi) return -1;
    *v = (int)k;
    return 0;
}

int csb_parse_channel(const char *s)
{
    if (strcmp(s, "delta_r") == 0) return FIN_RUDDER;
    if (strcmp(s, "delta_s") == 0) return FIN_STERN;
    if (strcmp(s, "delta_b") == 0) return FIN_BOW;
    return -1;
}


int csb_parse_dof(const char *s)
{
    static const char *const d[6] = {"X", "Y", "Z", "K", "M", "N"};
    for (int i = 0; i < 6; i++)
        if (strcmp(s, d[i]) == 0) return i;
    return -1;
}

int csb_parse_vel(const char *s)
{
    static const char *const d[6] = {"u", "v", "w", "p", "q", "r"};
    for (int i = 0; i < 6; i++)
        if (strcmp(s, d[i]) == 0) return i;
    return -1;
}

/* Three numbers separated by blanks, normalised to a unit vector. */
int csb_parse_axis(builder *b, xmlNodePtr n, const char *s, double a[3])
{
    const char *p = s;
    for (int i = 0; i < 3; i++) {
        char *end;
        errno = 0;
        a[i] = strtod(p, &end);
        if (end == p || !isfinite(a[i]))
            return cs_reportf(b->x, 0, n, NULL, NULL, "axis \"%.40s\" must be three numbers", s);
        p = end;
    }
    while (*p == ' ' || *p == '\t') p++;
    if (*p) return cs_reportf(b->x, 0, n, NULL, NULL, "axis \"%.40s\" must be three numbers", s);
    double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(fabs(len - 1.0) <= 1e-6))
        return cs_reportf(b->x, 0, n, NULL, NULL, "axis \"%.40s\" must be a unit vector (length %g)",
                       s, len);
    for (int i = 0; i < 3; i++) a[i] /= len;
    return 0;
}

/* Dimensions of the generalized force of a dof and of a velocity's time derivative. */
void csb_dof_dim(int dof, int e[UD_COUNT])
{
    static const int force[UD_COUNT] = {1, 1, -2, 0}, moment[UD_COUNT] = {1, 2, -2, 0};
    memcpy(e, dof < 3 ? force : moment, sizeof force);
}

/* ---- entries and uses -------------------------------------------------------------------- */

int csb_find_entry(const coeffset *cs, const char *name)
{
    for (size_t i = 0; i < cs->ne; i++)
        if (strcmp(cs_str(cs, cs->e[i].name), name) == 0) return (int)i;
    return -1;
}

int csb_find_thruster(const coeffset *cs, const char *name)
{
    for (int i = 0; i < cs->nthr; i++)
        if (strcmp(cs_str(cs, cs->thr[i].name), name) == 0) return i;
    return -1;
}

/* Name rules plus uniqueness over entries and thrusters. */
int csb_check_new_name(builder *b, xmlNodePtr n, const char *name)
{
    const char *why = cs_name_problem(name);
    if (why) return cs_reportf(b->x, 0, n, NULL, NULL, "name \"%.64s\" %s", name, why);
    int k = csb_find_entry(b->cs, name);
    if (k >= 0)
        return cs_reportf(b->x, 0, n, NULL, NULL, "duplicate name \"%.64s\" (first defined at line %d)",
                       name, b->cs->e[k].line);
    if (csb_find_thruster(b->cs, name) >= 0)
        return cs_reportf(b->x, 0, n, NULL, NULL, "duplicate name \"%.64s\" (also a thruster)", name);
    return 0;
}

int csb_add_use(builder *b, int entry, int negate, int role, long line, size_t ref)
{
    coeffset *cs = b->cs;
    if (cs->nu == cs->cap_u) {
        size_t cap = cs->cap_u ? 2 * cs->cap_u : 64;
        cs_use *u = realloc(cs->u, cap * sizeof *u);
        if (!u) return csb_oom(b);
        cs->u = u;
        cs->cap_u = cap;
    }
    cs->u[cs->nu] = (cs_use){entry, negate, role, (int)line, ref};
    return (int)cs->nu++;
}

/* Builds "source; note" (or prefix + that) into the pool. */
int csb_make_desc(builder *b, const char *prefix, const char *src, const char *note,
                     size_t *off)
{
    size_t n = strlen(prefix) + (src ? strlen(src) : 0) + (note ? strlen(note) : 0) + 8;
    char *d = malloc(n);
    if (!d) return csb_oom(b);
    snprintf(d, n, "%s%s%s%s", prefix, src ? src : "", (src && src[0] && note && note[0]) ? "; " : "",
             note ? note : "");
    int rc = csb_pool_add(b->cs, d, off);
    free(d);
    return rc ? csb_oom(b) : 0;
}

/* Creates the entry defined by element n (name, value, unit, optional scale/source/note).
 * Dimensional values are stored in SI; "nondim" values as written with k = scale. */
int csb_parse_entry(builder *b, xmlNodePtr n, int role, int allow_nondim)
{
    int fail = 0, idx = -1;
    xmlChar *name = csb_attr(b, n, "name", &fail), *value = csb_attr(b, n, "value", &fail);
    xmlChar *unit = csb_attr(b, n, "unit", &fail), *scale = csb_attr(b, n, "scale", &fail);
    xmlChar *src = csb_attr(b, n, "source", &fail), *note = csb_attr(b, n, "note", &fail);
    if (fail) goto done;
    if (!name || !value || !unit) {
        cs_reportf(b->x, 0, n, NULL, NULL, "needs name, value and unit%s",
                role < R_CONSTANT ? " (or ref=\"other entry\")" : "");
        goto done;
    }
    if (csb_check_new_name(b, n, (const char *)name)) goto done;

    cs_entry e;
    memset(&e, 0, sizeof e);
    e.role = role;
    e.line = (int)xmlGetLineNo(n);
    e.k = -1;
    double v;
    int rc = csb_parse_number((const char *)value, &v);
    if (rc == -1) {
        cs_reportf(b->x, 0, n, NULL, NULL, "value \"%.40s\" is not a number", (const char *)value);
        goto done;
    }
    if (rc == -2) {
        cs_reportf(b->x, 0, n, NULL, NULL, "value \"%.40s\" is not a finite number (NaN/Inf refused)",
                (const char *)value);
        goto done;
    }
    const char *prefix = "";
    char pbuf[64];
    if (strcmp((const char *)unit, "nondim") == 0) {
        if (!allow_nondim) {
            cs_reportf(b->x, 0, n, NULL, NULL, "unit \"nondim\" is only allowed for <term> and "
                    "<addedMass><entry>");
            goto done;
        }
        if (!scale || csb_parse_int((const char *)scale, 0, 8, &e.k)) {
            cs_reportf(b->x, 0, n, NULL, NULL, "unit \"nondim\" needs scale=\"k\" (0..8): the value "
                    "is multiplied by rho/2 L^k");
            goto done;
        }
        e.value = v;
        e.scale = 1.0;
        snprintf(pbuf, sizeof pbuf, "nondimensional, times rho/2 L^%d; ", e.k);
        prefix = pbuf;
        if (!b->have_nondim) b->nondim_line = e.line;
        b->have_nondim = 1;
    } else {
        if (scale) {
            cs_reportf(b->x, 0, n, NULL, NULL, "scale=\"...\" is only meaningful with unit=\"nondim\"");
            goto done;
        }
        unit_dim ud;
        char why[128];
        if (unit_parse((const char *)unit, &ud, why, sizeof why)) {
            cs_reportf(b->x, 0, n, NULL, NULL, "unit \"%.40s\": %s", (const char *)unit, why);
            goto done;
        }
        memcpy(e.e, ud.e, sizeof e.e);
        e.scale = ud.scale;
        e.value = v * ud.scale;
        e.display = ud.scale != 1.0;
        if (!isfinite(e.value)) {
            cs_reportf(b->x, 0, n, NULL, NULL, "value out of range after unit conversion");
            goto done;
        }
    }
    char si[64];
    unit_format(e.e, si, sizeof si);
    coeffset *cs = b->cs;
    if (csb_pool_add(cs, (const char *)name, &e.name) || csb_pool_add(cs, (const char *)unit, &e.unit) ||
        csb_pool_add(cs, si, &e.si_unit)) {
        csb_oom(b);
        goto done;
    }
    if (csb_make_desc(b, prefix, (const char *)src, (const char *)note, &e.desc)) goto done;
    if (cs->ne == cs->cap_e) {
        size_t cap = cs->cap_e ? 2 * cs->cap_e : 128;
        cs_entry *ne = realloc(cs->e, cap * sizeof *ne);
        if (!ne) {
            csb_oom(b);
            goto done;
        }
        cs->e = ne;
        cs->cap_e = cap;
    }
    cs->e[cs->ne] = e;
    idx = (int)cs->ne++;
done:
    xmlFree(name);
    xmlFree(value);
    xmlFree(unit);
    xmlFree(scale);
    xmlFree(src);
    xmlFree(note);
    return idx;
}

/* Checks that the unit of an own-role entry has the role's dimension. */
int csb_check_role_dim(builder *b, xmlNodePtr n, int entry, int role)
{
    const cs_entry *e = &b->cs->e[entry];
    const cs_role *r = cs_role_get(role);
    if (unit_same_dim(e->e, r->e)) return 0;
    char want[64];
    unit_format(r->e, want, sizeof want);
    return cs_reportf(b->x, 0, n, NULL, NULL, "unit \"%.40s\" has the wrong dimension: expected %s",
                   cs_str(b->cs, e->unit), want[0] ? want : "1 (dimensionless)");
}

/* A numeric role element: its own entry, or ref="name" [negate="true"]. Slot gets the use. */
int csb_parse_role(builder *b, xmlNodePtr n, int role, int *slot)
{
    if (*slot >= 0) return cs_reportf(b->x, 0, n, NULL, NULL, "duplicate element");
    int fail = 0;
    xmlChar *ref = csb_attr(b, n, "ref", &fail);
    xmlChar *neg = csb_attr(b, n, "negate", &fail);
    int rc = -1;
    if (fail) goto done;
    if (ref) {
        if (csb_has_attr(n, "name") || csb_has_attr(n, "value") || csb_has_attr(n, "unit") || csb_has_attr(n, "scale")) {
            cs_reportf(b->x, 0, n, NULL, (const char *)ref, "ref=\"...\" excludes name, value, unit and scale");
            goto done;
        }
        int negate = 0;
        if (neg && csb_parse_bool((const char *)neg, &negate)) {
            cs_reportf(b->x, 0, n, NULL, (const char *)ref, "negate must be true or false");
            goto done;
        }
        size_t off;
        if (csb_pool_add(b->cs, (const char *)ref, &off)) {
            csb_oom(b);
            goto done;
        }
        int u = csb_add_use(b, -1, negate, role, xmlGetLineNo(n), off);
        if (u < 0) goto done;
        *slot = u;
        rc = 0;
    } else {
        if (neg) {
            cs_reportf(b->x, 0, n, NULL, NULL, "negate is only allowed with ref=\"...\"");
            goto done;
        }
        int e = csb_parse_entry(b, n, role, 0);
        if (e < 0 || csb_check_role_dim(b, n, e, role)) goto done;
        int u = csb_add_use(b, e, 0, role, xmlGetLineNo(n), 0);
        if (u < 0) goto done;
        *slot = u;
        rc = 0;
    }
done:
    xmlFree(ref);
    xmlFree(neg);
    return rc;
}

/* Children of a role section: each child tag must be a role of `section`. */
int csb_parse_role_children(builder *b, xmlNodePtr parent, int section, int *slots)
{
    int first = cs_section_first(section);
    for (xmlNodePtr c = parent->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        int role = cs_role_lookup(section, (const char *)c->name);
        if (role < 0) return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <%s>", parent->name);
        if (csb_parse_role(b, c, role, &slots[role - first])) return -1;
    }
    return 0;
}

int csb_need(builder *b, xmlNodePtr n, int slot, const char *tag)
{
    if (slot >= 0) return 0;
    return cs_reportf(b->x, 0, n, NULL, NULL, "missing required element <%s>", tag);
}

/* Reports an element present in `slots` but not allowed (bit clear in `allowed`). */
int csb_check_allowed(builder *b, const int *slots, int n, int first, unsigned long allowed,
                         const char *what)
{
    for (int i = 0; i < n; i++)
        if (slots[i] >= 0 && !(allowed & (1ul << i))) {
            const cs_use *u = &b->cs->u[slots[i]];
            return cs_reportf(b->x, u->line, NULL, cs_role_get(first + i)->tag, "",
                           "not used by %s", what);
        }
    return 0;
}

int csb_check_required(builder *b, xmlNodePtr n, const int *slots, int count, int first,
                          unsigned long required, const char *what)
{
    for (int i = 0; i < count; i++)
        if ((required & (1ul << i)) && slots[i] < 0)
            return cs_reportf(b->x, 0, n, NULL, NULL, "%s needs <%s>", what, cs_role_get(first + i)->tag);
    return 0;
}
