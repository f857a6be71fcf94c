/* Internal interface of the loader's modules: error reporting with file:line:element
 * (cs_report.c), the builder helpers that turn numeric XML elements into entries and uses
 * (cs_entries.c), the section parsers and whole-document checks (cs_sections.c), and the
 * libxml2 entry points (cs_load.c). Uses libxml2 types; not part of the public API. */
#ifndef AUV_CS_XML_H
#define AUV_CS_XML_H

#include <libxml/tree.h>
#include "cs_internal.h"

#define CS_MAX_FILE (16u * 1024u * 1024u)
#define CS_DEFAULT_GAUSS 16
#define BIT(role, first) (1ul << ((role) - (first)))

/* Where messages go: the first error wins. */
typedef struct {
    const char *file;  /* name used in messages */
    char *err;
    size_t errlen;
    int failed;        /* first error wins */
} cs_errs;

/* The set under construction and what the whole-document checks need to know. */
typedef struct {
    coeffset *cs;
    cs_errs *x;
    int have_conv_channel[FIN_NCHAN];
    int uses_eps;
    long eps_line;
    int have_nondim;
    long nondim_line;
} builder;

/* The element a node stands for (an attribute stands for its element). */
xmlNodePtr cs_element_of(xmlNodePtr n);
/* Strips trailing blanks and newlines (libxml2 messages end in one). */
void cs_trim_right(char *s);
/* Writes the message once; returns -1 so that callers can "return cs_report(...)". */
int cs_report(cs_errs *x, long line, xmlNodePtr n, const char *tag, const char *name,
                  const char *msg);
int cs_reportf(cs_errs *x, long line, xmlNodePtr n, const char *tag, const char *name,
                   const char *fmt, ...);
/* Allocation failure message. */
int csb_oom(builder *b);
/* A new empty set with every slot absent (-1). */
coeffset *cs_new(void);
/* Attribute value (xmlFree it), NULL when absent; *fail set on allocation failure. */
xmlChar *csb_attr(builder *b, xmlNodePtr n, const char *name, int *fail);
int csb_pool_add(coeffset *cs, const char *s, size_t *off);
int csb_has_attr(xmlNodePtr n, const char *name);
int csb_parse_number(const char *s, double *v);
int csb_parse_bool(const char *s, int *v);
int csb_parse_int(const char *s, int lo, int hi, int *v);
int csb_parse_channel(const char *s);
int csb_parse_dof(const char *s);
int csb_parse_vel(const char *s);
int csb_parse_axis(builder *b, xmlNodePtr n, const char *s, double a[3]);
void csb_dof_dim(int dof, int e[UD_COUNT]);
int csb_find_entry(const coeffset *cs, const char *name);
int csb_find_thruster(const coeffset *cs, const char *name);
int csb_check_new_name(builder *b, xmlNodePtr n, const char *name);
int csb_add_use(builder *b, int entry, int negate, int role, long line, size_t ref);
int csb_make_desc(builder *b, const char *prefix, const char *src, const char *note,
                     size_t *off);
int csb_parse_entry(builder *b, xmlNodePtr n, int role, int allow_nondim);
int csb_check_role_dim(builder *b, xmlNodePtr n, int entry, int role);
int csb_parse_role(builder *b, xmlNodePtr n, int role, int *slot);
int csb_parse_role_children(builder *b, xmlNodePtr parent, int section, int *slots);
int csb_need(builder *b, xmlNodePtr n, int slot, const char *tag);
int csb_check_allowed(builder *b, const int *slots, int n, int first, unsigned long allowed,
                         const char *what);
int csb_check_required(builder *b, xmlNodePtr n, const int *slots, int count, int first,
                          unsigned long required, const char *what);

/* Builds the set from a schema-valid document; 0, or -1 with the message in b->x. */
int csb_build(builder *b, xmlDocPtr doc);

#endif
