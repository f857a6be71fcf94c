/* Loader: XML text -> schema validation -> a complete coeffset, or NULL with
 * "file:line: element <tag> "name": problem".
 *
 * Order of work: well-formedness (libxml2 parser, errors caught per parser context),
 * schema validation (errors caught per validation context), then the semantic build into a
 * fresh set (units, dimensions, names, references, ranges, structure), then
 * coeffset_to_params() and vehicle_prepare() on a scratch vehicle_params so that a set that
 * loads is a set that simulates. Nothing is returned until all of that succeeded.
 *
 * Thread safety: no libxml2 global handler is touched; every error callback receives its
 * own context. xmlInitParser() and xmlSchemaInitTypes() are run once per process through
 * port_once (neither first run is safe against a concurrent one). The loader
 * never calls xmlCleanupParser(): the host process may be using libxml2 too. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/xmlschemastypes.h>
#include <libxml/tree.h>
#include <libxml/xmlschemas.h>

#include "cs_xml.h"
#include "port.h"

/* libxml2 parser errors arrive here with the parser context as data. */
static void parser_error_cb(void *data, xmlErrorPtr e)
{
    xmlParserCtxtPtr ctxt = data;
    if (!ctxt || !e || e->level == XML_ERR_WARNING) return;
    cs_errs *x = ctxt->_private;
    if (!x || x->failed) return;
    char msg[400];
    snprintf(msg, sizeof msg, "not well-formed XML: %s", e->message ? e->message : "error");
    cs_trim_right(msg);
    const char *tag = (ctxt->node && ctxt->node->name) ? (const char *)ctxt->node->name : "none";
    cs_report(x, e->line > 0 ? e->line : 1, NULL, tag, "", msg);
}

/* Schema validation errors: data is our context, e->node the offending node. */
static void schema_error_cb(void *data, xmlErrorPtr e)
{
    cs_errs *x = data;
    if (!x || !e || e->level == XML_ERR_WARNING || x->failed) return;
    char msg[400];
    snprintf(msg, sizeof msg, "schema: %s", e->message ? e->message : "invalid");
    cs_trim_right(msg);
    xmlNodePtr n = cs_element_of((xmlNodePtr)e->node);
    long line = n ? xmlGetLineNo(n) : e->line;
    cs_report(x, line, n, n ? NULL : "?", n ? NULL : "", msg);
}

/* Errors while reading the schema file itself. */
static void xsd_error_cb(void *data, xmlErrorPtr e)
{
    cs_errs *x = data;
    if (!x || !e || e->level == XML_ERR_WARNING || x->failed) return;
    char msg[400];
    snprintf(msg, sizeof msg, "cannot use the schema: %s", e->message ? e->message : "error");
    cs_trim_right(msg);
    cs_report(x, e->line > 0 ? e->line : 0, NULL, "schema", "", msg);
}

/* ---- entry points ------------------------------------------------------------------------ */

static port_once_t xml_once = PORT_ONCE_INIT;
/* libxml2 2.9 builds its XSD type library lazily in the first xmlSchemaParse, unguarded:
 * two first loads in two threads would both build it (one copy lost). Build it here, once. */
static void xml_init_once(void)
{
    xmlInitParser();
    xmlSchemaInitTypes();
}

/* Directory of `path` + "/coeffset.xsd" (or "coeffset.xsd" when path has no directory). */
static char *default_xsd(const char *path)
{
    const char *slash = path ? strrchr(path, '/') : NULL;
    size_t dl = slash ? (size_t)(slash - path) + 1 : 0;
    char *s = malloc(dl + sizeof "coeffset.xsd");
    if (!s) return NULL;
    if (dl) memcpy(s, path, dl);
    memcpy(s + dl, "coeffset.xsd", sizeof "coeffset.xsd");
    return s;
}

static int only_blanks(const char *buf, size_t len)
{
    for (size_t i = 0; i < len; i++)
        if (buf[i] != ' ' && buf[i] != '\n' && buf[i] != '\r' && buf[i] != '\t') return 0;
    return 1;
}

/* Reads a whole file of at most CS_MAX_FILE bytes; 0, or -1 with a message in x. */
static int read_file(cs_errs *x, const char *path, char **out, size_t *outlen)
{
    *out = NULL;
    *outlen = 0;
    FILE *f = port_fopen(path, "rb");
    if (!f) return cs_reportf(x, 0, NULL, "none", "", "cannot open: %s", strerror(errno));
    size_t cap = 65536, len = 0;
    char *buf = malloc(cap);
    int bad = !buf;
    while (!bad) {
        if (len == cap) {
            if (cap > CS_MAX_FILE) break;
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                bad = 1;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) {
            if (ferror(f)) bad = 2;
            break;
        }
    }
    fclose(f);
    if (!bad && len > CS_MAX_FILE) bad = 3;
    if (bad) {
        free(buf);
        return cs_report(x, 0, NULL, "none", "", bad == 1 ? "out of memory" : bad == 2 ? "read error"
                                                                   : "file larger than 16 MiB");
    }
    *out = buf;
    *outlen = len;
    return 0;
}

/* Validates doc against the schema at xsd; 0 when valid. */
static int validate(cs_errs *x, xmlDocPtr doc, const char *xsd)
{
    char xmsg[600] = "";
    cs_errs xe = {xsd, xmsg, sizeof xmsg, 0}; /* problems of the schema file itself */
    int rc = -1;
    xmlSchemaValidCtxtPtr vctxt = NULL;
    xmlSchemaPtr schema = NULL;
    /* read the schema ourselves: a missing file then gives our message instead of a
       libxml2 I/O warning on stderr (the schema has no includes, so no base URI is needed) */
    char *text = NULL;
    size_t tlen = 0;
    xmlSchemaParserCtxtPtr pctxt = NULL;
    if (read_file(&xe, xsd, &text, &tlen)) goto out;
    if (tlen > (size_t)INT_MAX) {
        cs_report(&xe, 0, NULL, "schema", "", "schema file too large");
        goto out;
    }
    pctxt = xmlSchemaNewMemParserCtxt(text, (int)tlen);
    if (!pctxt) {
        cs_report(&xe, 0, NULL, "schema", "", "cannot create a schema parser (out of memory)");
        goto out;
    }
    xmlSchemaSetParserStructuredErrors(pctxt, xsd_error_cb, &xe);
    schema = xmlSchemaParse(pctxt);
    if (!schema) {
        cs_report(&xe, 0, NULL, "schema", "", "cannot read the schema file");
        goto out;
    }
    vctxt = xmlSchemaNewValidCtxt(schema);
    if (!vctxt) {
        cs_report(x, 0, NULL, "schema", "", "cannot create a validation context (out of memory)");
        goto out;
    }
    xmlSchemaSetValidStructuredErrors(vctxt, schema_error_cb, x);
    int v = xmlSchemaValidateDoc(vctxt, doc);
    if (v != 0) {
        cs_report(x, 0, xmlDocGetRootElement(doc), NULL, "", v < 0 ? "schema validation failed "
               "(internal error)" : "schema: document is not valid");
        goto out;
    }
    rc = 0;
out:
    if (xe.failed) cs_report(x, 0, NULL, "none", "", xmsg);
    if (vctxt) xmlSchemaFreeValidCtxt(vctxt);
    if (schema) xmlSchemaFree(schema);
    if (pctxt) xmlSchemaFreeParserCtxt(pctxt);
    free(text);
    return rc;
}

/* Drops what libxml2 sends to its generic error channel (stderr by default, i.e. the
 * host's): an input that cannot be converted from its declared encoding is reported there
 * only; the load still fails through the structured callbacks with file:line. */
static void quiet_generic(void *ctx, const char *msg, ...)
{
    (void)ctx;
    (void)msg;
}

static coeffset *load_memory(const char *buf, size_t len, const char *name,
                             const char *xsd_path, int valid, char *err, size_t errlen);

/* load_memory with the generic error handler of this thread silenced. */
static coeffset *load_memory_quiet(const char *buf, size_t len, const char *name,
                                   const char *xsd_path, int valid, char *err, size_t errlen)
{
    port_once(&xml_once, xml_init_once);
    /* libxml2 keeps the generic handler per thread: concurrent loads do not interfere */
    xmlGenericErrorFunc old_fn = xmlGenericError;
    void *old_ctx = xmlGenericErrorContext;
    xmlSetGenericErrorFunc(NULL, quiet_generic);
    coeffset *cs = load_memory(buf, len, name, xsd_path, valid, err, errlen);
    xmlSetGenericErrorFunc(old_ctx, old_fn);
    return cs;
}

/* Loads a set from memory; see coeffset.h. */
coeffset *coeffset_load_memory(const char *buf, size_t len, const char *name,
                               const char *xsd_path, char *err, size_t errlen)
{
    return load_memory_quiet(buf, len, name, xsd_path, 0, err, errlen);
}

/* valid: buf is known to pass the schema (the schema is then not applied). */
static coeffset *load_memory(const char *buf, size_t len, const char *name,
                             const char *xsd_path, int valid, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    cs_errs x = {name ? name : "<memory>", err, errlen, 0};
    if (!buf || len == 0 || only_blanks(buf, len)) {
        cs_report(&x, 1, NULL, "none", "", "empty file");
        return NULL;
    }
    if (len > CS_MAX_FILE || len > (size_t)INT_MAX) {
        cs_report(&x, 1, NULL, "none", "", "file larger than 16 MiB");
        return NULL;
    }
    port_once(&xml_once, xml_init_once);

    coeffset *cs = NULL;
    char *xsd_alloc = NULL;
    xmlDocPtr doc = NULL;
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    if (!ctxt) {
        cs_report(&x, 1, NULL, "none", "", "out of memory");
        goto fail;
    }
    ctxt->_private = &x;
    ctxt->sax->serror = parser_error_cb;
    doc = xmlCtxtReadMemory(ctxt, buf, (int)len, x.file, NULL,
                            XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING |
                            XML_PARSE_BIG_LINES);
    if (!doc || !ctxt->wellFormed) {
        cs_report(&x, 1, NULL, "none", "", "not well-formed XML");
        goto fail;
    }
    if (doc->intSubset || doc->extSubset) {
        cs_report(&x, 1, NULL, "none", "", "a DOCTYPE/DTD is not allowed in a coefficient file");
        goto fail;
    }
    const char *xsd = xsd_path;
    if (!xsd && !valid) {
        xsd_alloc = default_xsd(name);
        if (!xsd_alloc) {
            cs_report(&x, 1, NULL, "none", "", "out of memory");
            goto fail;
        }
        xsd = xsd_alloc;
    }
    if (!valid && validate(&x, doc, xsd)) goto fail;

    cs = cs_new();
    if (!cs || csb_pool_add(cs, x.file, &cs->file)) {
        cs_report(&x, 1, NULL, "none", "", "out of memory");
        goto fail;
    }
    builder b;
    memset(&b, 0, sizeof b);
    b.cs = cs;
    b.x = &x;
    if (csb_build(&b, doc)) goto fail;

    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctxt);
    free(xsd_alloc);
    return cs;
fail:
    coeffset_free(cs);
    if (doc) xmlFreeDoc(doc);
    if (ctxt) xmlFreeParserCtxt(ctxt);
    free(xsd_alloc);
    if (!x.failed) cs_report(&x, 0, NULL, "none", "", "cannot load");
    return NULL;
}

/* Reads a whole file (bounded) and loads it; see coeffset.h. */
coeffset *coeffset_load(const char *path, const char *xsd_path, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    cs_errs x = {path ? path : "<null>", err, errlen, 0};
    if (!path) {
        cs_report(&x, 0, NULL, "none", "", "no file name");
        return NULL;
    }
    char *buf;
    size_t len;
    if (read_file(&x, path, &buf, &len)) return NULL;
    coeffset *cs = coeffset_load_memory(buf, len, path, xsd_path, err, errlen);
    free(buf);
    return cs;
}

coeffset *coeffset_load_known(const char *path, const char *xsd_path, const void *known,
                              size_t known_len, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    cs_errs x = {path ? path : "<null>", err, errlen, 0};
    if (!path) {
        cs_report(&x, 0, NULL, "none", "", "no file name");
        return NULL;
    }
    char *buf;
    size_t len;
    if (read_file(&x, path, &buf, &len)) return NULL;
    const int valid = known && len == known_len && memcmp(buf, known, len) == 0;
    coeffset *cs = load_memory_quiet(buf, len, path, xsd_path, valid, err, errlen);
    free(buf);
    return cs;
}
