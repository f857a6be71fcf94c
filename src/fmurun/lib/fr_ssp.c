/* System files on disk (see fr_ssp.h). A zip is recognised by its signature, not by its
 * name, so a misnamed file still gets the zip rules rather than an XML parse error. */
#include "fr_ssp.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "port.h"

/* True if the file starts with a zip local header or end-of-central-directory record. */
static bool looks_like_zip(const char *path)
{
    FILE *f = port_fopen(path, "rb");
    if (!f) return false;
    unsigned char b[4] = {0};
    size_t n = fread(b, 1, 4, f);
    fclose(f);
    return n == 4 && b[0] == 'P' && b[1] == 'K' && ((b[2] == 3 && b[3] == 4) || (b[2] == 5 && b[3] == 6));
}

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", a, b);
    return p;
}

/* Folder of a file path ("." if none), malloc'd and absolute. */
static char *dir_of(const char *path)
{
    char *copy = strdup(path);
    if (!copy) return NULL;
    char *slash = NULL;
    for (char *q = copy; *q; q++)
        if (port_is_sep(*q)) slash = q;
    if (slash == copy || (PORT_WINDOWS && slash == copy + 2 && copy[1] == ':')) slash[1] = '\0'; /* "/", "C:\\" */
    else if (slash) *slash = '\0';
    else {
        free(copy);
        copy = strdup(".");
        if (!copy) return NULL;
    }
    char *abs = port_realpath_dup(copy);
    free(copy);
    return abs;
}

static int load_ssd_in(fr_ssp *p, const char *dir, bool confined, const char *shown, fr_error *err)
{
    char *ssd = join(dir, "SystemStructure.ssd");
    if (!ssd) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    if (port_file_kind(ssd, 1) != PORT_FILE) {
        fr_error_set(err, "%s: no SystemStructure.ssd at its top level", shown);
        free(ssd);
        return -1;
    }
    fr_ssd_resolve res = {dir, confined};
    char *display = join(shown, "SystemStructure.ssd");
    int rc = display ? fr_ssd_load(ssd, display, &res, &p->ssd, err) : -1;
    if (!display) fr_error_set(err, "out of memory");
    free(display);
    free(ssd);
    return rc;
}

int fr_ssp_open(fr_ssp *p, const char *path, const fr_zip_limits *limits, fr_error *err)
{
    memset(p, 0, sizeof *p);
    port_kind kind = port_file_kind(path, 0);
    if (kind == PORT_NONE) {
        fr_error_set(err, "cannot open '%s': %s", path, strerror(errno));
        return -1;
    }
    if (kind == PORT_DIR) {
        char *dir = port_realpath_dup(path);
        if (!dir) {
            fr_error_set(err, "cannot resolve '%s': %s", path, strerror(errno));
            return -1;
        }
        int rc = load_ssd_in(p, dir, false, path, err);
        free(dir);
        return rc;
    }
    if (!looks_like_zip(path)) {
        char *dir = dir_of(path);
        if (!dir) {
            fr_error_set(err, "cannot resolve the folder of '%s': %s", path, strerror(errno));
            return -1;
        }
        fr_ssd_resolve res = {dir, false};
        int rc = fr_ssd_load(path, path, &res, &p->ssd, err);
        free(dir);
        return rc;
    }
    char tmp[PORT_PATH_MAX];
    if (port_make_temp_dir("fmurun-ssp-", tmp, sizeof tmp) != 0) {
        fr_error_set(err, "cannot create a temporary folder: %s", strerror(errno));
        return -1;
    }
    p->tmp_root = strdup(tmp);
    if (!p->tmp_root) {
        fr_error_set(err, "out of memory");
        fr_remove_tree(tmp);
        return -1;
    }
    if (fr_zip_extract(path, p->tmp_root, limits, err) != 0) {
        fr_error_prefix(err, "%s: ", path);
        fr_ssp_close(p);
        return -1;
    }
    if (load_ssd_in(p, p->tmp_root, true, path, err) != 0) {
        fr_ssp_close(p);
        return -1;
    }
    return 0;
}

void fr_ssp_close(fr_ssp *p)
{
    if (!p) return;
    fr_ssd_free(&p->ssd);
    if (p->tmp_root) fr_remove_tree(p->tmp_root);
    free(p->tmp_root);
    p->tmp_root = NULL;
}
