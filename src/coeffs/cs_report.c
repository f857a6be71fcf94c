/* Loader messages "file:line: element <tag> \"name\": problem", written once (first error wins). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/tree.h>

#include "cs_xml.h"

/* ---- error reporting ----------------------------------------------------------------- */


void cs_trim_right(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ')) s[--n] = '\0';
}

/* Element that a node stands for (an attribute stands for its element). */
xmlNodePtr cs_element_of(xmlNodePtr n)
{
    while (n && n->type != XML_ELEMENT_NODE) n = n->parent;
    return n;
}

/* Writes "file:line: element <tag> "name": msg" once. `n` may be NULL; `tag`/`name`
 * override what the node would give. */
int cs_report(cs_errs *x, long line, xmlNodePtr n, const char *tag, const char *name,
                  const char *msg)
{
    if (x->failed) return -1;
    x->failed = 1;
    if (!x->err || x->errlen == 0) return -1;
    xmlNodePtr el = cs_element_of(n);
    xmlChar *nm = NULL;
    if (!tag) tag = (el && el->name) ? (const char *)el->name : "?";
    if (!name && el) {
        static const char *const keys[] = {"name", "label", "channel"};
        for (size_t i = 0; i < 3 && !nm; i++)
            if (xmlHasNsProp(el, (const xmlChar *)keys[i], NULL))
                nm = xmlGetNoNsProp(el, (const xmlChar *)keys[i]);
        name = (const char *)nm;
    }
    if (line <= 0 && el) line = xmlGetLineNo(el);
    if (line < 0) line = 0;
    if (name && name[0])
        snprintf(x->err, x->errlen, "%s:%ld: element <%s> \"%.64s\": %s", x->file, line, tag,
                 name, msg);
    else
        snprintf(x->err, x->errlen, "%s:%ld: element <%s>: %s", x->file, line, tag, msg);
    if (nm) xmlFree(nm);
    return -1;
}

int cs_reportf(cs_errs *x, long line, xmlNodePtr n, const char *tag, const char *name,
                   const char *fmt, ...)
{
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return cs_report(x, line, n, tag, name, msg);
}
