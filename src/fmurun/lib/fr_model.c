/* Opening an FMU from disk (see fr_model.h). */
#include "fr_model.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fr_model_open(fr_model *m, const char *path, const fr_zip_limits *limits, fr_error *err)
{
    memset(m, 0, sizeof *m);
    if (fr_unpack(path, limits, &m->dir, err) != 0) return -1;
    size_t n = strlen(m->dir.root) + sizeof "/modelDescription.xml";
    char *md_path = malloc(n);
    if (!md_path) {
        fr_error_set(err, "out of memory");
        fr_model_close(m);
        return -1;
    }
    snprintf(md_path, n, "%s/modelDescription.xml", m->dir.root);
    int rc = fr_md_load_file_as(md_path, "modelDescription.xml", &m->md, err);
    free(md_path);
    if (rc != 0) {
        fr_error_prefix(err, "%s: ", path);
        fr_model_close(m);
        return -1;
    }
    if (fr_fmu_load(&m->fmu, m->dir.root, &m->md, err) != 0) {
        fr_error_prefix(err, "%s: ", path);
        fr_model_close(m);
        return -1;
    }
    return 0;
}

void fr_model_close(fr_model *m)
{
    if (!m) return;
    fr_fmu_unload(&m->fmu);
    fr_md_free(&m->md);
    fr_unpack_close(&m->dir);
}
