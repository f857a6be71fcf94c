/* fmuzip: packs a directory tree into an .fmu (zip) with minizip, in sorted order and with a
 * fixed time stamp so the archive depends only on the files.  Usage: fmuzip OUT.fmu DIR */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zip.h>

typedef struct {
    char **v;
    size_t n, cap;
} list;

static int push(list *l, const char *s)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 64;
        char **v = realloc(l->v, cap * sizeof *v);
        if (!v)
            return -1;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n] = strdup(s);
    return l->v[l->n++] ? 0 : -1;
}

/* Collects the regular files below root/rel (paths relative to root). */
static int walk(const char *root, const char *rel, list *out)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s%s%s", root, rel[0] ? "/" : "", rel);
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "fmuzip: %s: %s\n", dir, strerror(errno));
        return -1;
    }
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(d))) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char r[4096], full[8192];
        snprintf(r, sizeof r, "%s%s%s", rel, rel[0] ? "/" : "", e->d_name);
        snprintf(full, sizeof full, "%s/%s", root, r);
        struct stat st;
        if (stat(full, &st) != 0) {
            fprintf(stderr, "fmuzip: %s: %s\n", full, strerror(errno));
            rc = -1;
        } else if (S_ISDIR(st.st_mode)) {
            rc = walk(root, r, out);
        } else if (S_ISREG(st.st_mode)) {
            rc = push(out, r);
        }
    }
    closedir(d);
    return rc;
}

static int cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int add_file(zipFile zf, const char *root, const char *rel)
{
    char full[8192];
    snprintf(full, sizeof full, "%s/%s", root, rel);
    FILE *f = fopen(full, "rb");
    if (!f) {
        fprintf(stderr, "fmuzip: %s: %s\n", full, strerror(errno));
        return -1;
    }
    zip_fileinfo zi;
    memset(&zi, 0, sizeof zi);
    zi.tmz_date.tm_year = 1980;
    zi.tmz_date.tm_mday = 1;
    zi.external_fa = 0644u << 16;
    int rc = zipOpenNewFileInZip(zf, rel, &zi, NULL, 0, NULL, 0, NULL, Z_DEFLATED, 9);
    if (rc != ZIP_OK) {
        fprintf(stderr, "fmuzip: zipOpenNewFileInZip(%s) failed: %d\n", rel, rc);
        fclose(f);
        return -1;
    }
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
        rc = zipWriteInFileInZip(zf, buf, (unsigned)n);
        if (rc != ZIP_OK) {
            fprintf(stderr, "fmuzip: zipWriteInFileInZip(%s) failed: %d\n", rel, rc);
            fclose(f);
            zipCloseFileInZip(zf);
            return -1;
        }
    }
    int bad = ferror(f);
    fclose(f);
    rc = zipCloseFileInZip(zf);
    if (bad || rc != ZIP_OK) {
        fprintf(stderr, "fmuzip: %s: %s\n", rel, bad ? "read error" : "zipCloseFileInZip failed");
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: fmuzip OUT.fmu DIR\n");
        return 2;
    }
    list files = {0};
    if (walk(argv[2], "", &files) != 0)
        return 1;
    if (files.n == 0) {
        fprintf(stderr, "fmuzip: %s is empty\n", argv[2]);
        return 1;
    }
    qsort(files.v, files.n, sizeof *files.v, cmp);
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", argv[1]);
    zipFile zf = zipOpen(tmp, APPEND_STATUS_CREATE);
    if (!zf) {
        fprintf(stderr, "fmuzip: cannot create %s\n", tmp);
        return 1;
    }
    int rc = 0;
    for (size_t i = 0; i < files.n && rc == 0; i++)
        rc = add_file(zf, argv[2], files.v[i]);
    if (zipClose(zf, NULL) != ZIP_OK) {
        fprintf(stderr, "fmuzip: zipClose failed\n");
        rc = -1;
    }
    for (size_t i = 0; i < files.n; i++)
        free(files.v[i]);
    free(files.v);
    if (rc != 0 || rename(tmp, argv[1]) != 0) {
        fprintf(stderr, "fmuzip: failed to write %s\n", argv[1]);
        remove(tmp);
        return 1;
    }
    return 0;
}
