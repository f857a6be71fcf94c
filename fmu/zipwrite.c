/* Zip writing for packaging and tests (see zipwrite.h). */
#include "zipwrite.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zip.h>
#include <zlib.h>

struct zw {
    zipFile zf;
};

static const uLong MADE_BY_UNIX = (3u << 8) | 20u;

zw *zw_open(const char *path)
{
    zw *z = calloc(1, sizeof *z);
    if (!z) return NULL;
    z->zf = zipOpen64(path, APPEND_STATUS_CREATE);
    if (!z->zf) {
        free(z);
        return NULL;
    }
    return z;
}

static int open_entry(zw *z, const char *name, unsigned mode, int raw, int zip64, int method)
{
    zip_fileinfo zi;
    memset(&zi, 0, sizeof zi);
    zi.tmz_date.tm_year = 1980;
    zi.tmz_date.tm_mday = 1;
    zi.external_fa = (uLong)mode << 16;
    return zipOpenNewFileInZip4_64(z->zf, name, &zi, NULL, 0, NULL, 0, NULL, method, method ? 6 : 0, raw, -MAX_WBITS,
                                   8, Z_DEFAULT_STRATEGY, NULL, 0, MADE_BY_UNIX, 0, zip64) == ZIP_OK
               ? 0
               : -1;
}

int zw_add_bytes(zw *z, const char *name, const void *data, size_t n, unsigned mode)
{
    /* Empty entries are stored: a deflate stream per empty file costs time and nothing else. */
    if (open_entry(z, name, mode, 0, 0, n ? Z_DEFLATED : 0) != 0) return -1;
    int rc = n ? zipWriteInFileInZip(z->zf, data, (unsigned)n) : ZIP_OK;
    if (zipCloseFileInZip(z->zf) != ZIP_OK) rc = -1;
    return rc == ZIP_OK ? 0 : -1;
}

int zw_add_file(zw *z, const char *name, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    if (open_entry(z, name, ZW_MODE_FILE, 0, 0, Z_DEFLATED) != 0) {
        fclose(f);
        return -1;
    }
    unsigned char buf[65536];
    int rc = 0;
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, f)) > 0)
        if (zipWriteInFileInZip(z->zf, buf, (unsigned)k) != ZIP_OK) rc = -1;
    if (ferror(f)) rc = -1;
    fclose(f);
    if (zipCloseFileInZip(z->zf) != ZIP_OK) rc = -1;
    return rc;
}

int zw_add_zeros(zw *z, const char *name, uint64_t real_size, uint64_t declared_size)
{
    if (open_entry(z, name, ZW_MODE_FILE, 1, declared_size >= 0xffffffffu, Z_DEFLATED) != 0) return -1;
    static const unsigned char zeros[65536];
    unsigned char out[65536];
    z_stream s;
    memset(&s, 0, sizeof s);
    if (deflateInit2(&s, 9, Z_DEFLATED, -MAX_WBITS, 9, Z_DEFAULT_STRATEGY) != Z_OK) return -1;
    int rc = 0;
    uint64_t left = real_size;
    for (;;) {
        unsigned chunk = left > sizeof zeros ? (unsigned)sizeof zeros : (unsigned)left;
        s.next_in = (Bytef *)zeros;
        s.avail_in = chunk;
        left -= chunk;
        int flush = left == 0 ? Z_FINISH : Z_NO_FLUSH;
        int zr;
        do {
            s.next_out = out;
            s.avail_out = sizeof out;
            zr = deflate(&s, flush);
            if (zr == Z_STREAM_ERROR) rc = -1;
            unsigned have = (unsigned)(sizeof out - s.avail_out);
            if (have && zipWriteInFileInZip(z->zf, out, have) != ZIP_OK) rc = -1;
        } while (s.avail_out == 0 && rc == 0);
        if (flush == Z_FINISH || rc != 0) break;
    }
    deflateEnd(&s);
    uLong crc = crc32(0L, Z_NULL, 0);
    for (uint64_t done = 0; done < declared_size;) {
        unsigned chunk = declared_size - done > sizeof zeros ? (unsigned)sizeof zeros : (unsigned)(declared_size - done);
        crc = crc32(crc, zeros, chunk);
        done += chunk;
    }
    if (zipCloseFileInZipRaw64(z->zf, declared_size, crc) != ZIP_OK) rc = -1;
    return rc;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static int add_tree_rel(zw *z, const char *root, const char *rel)
{
    char path[4096];
    snprintf(path, sizeof path, "%s%s%s", root, *rel ? "/" : "", rel);
    DIR *d = opendir(path);
    if (!d) return -1;
    char **names = NULL;
    size_t n = 0, cap = 0;
    int rc = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        if (n == cap) {
            cap = cap ? cap * 2 : 16;
            char **p = realloc(names, cap * sizeof *p);
            if (!p) { rc = -1; break; }
            names = p;
        }
        char *dup = strdup(e->d_name);
        if (!dup) { rc = -1; break; }
        names[n++] = dup;
    }
    closedir(d);
    if (n) qsort(names, n, sizeof *names, cmp_str);
    for (size_t i = 0; i < n; i++) {
        char sub[4096], full[8200];
        int k1 = snprintf(sub, sizeof sub, "%s%s%s", rel, *rel ? "/" : "", names[i]);
        int k2 = snprintf(full, sizeof full, "%s/%s", root, sub);
        struct stat st;
        if (k1 < 0 || (size_t)k1 >= sizeof sub || k2 < 0 || (size_t)k2 >= sizeof full || lstat(full, &st) != 0) rc = -1;
        else if (S_ISDIR(st.st_mode)) rc |= add_tree_rel(z, root, sub);
        else if (S_ISREG(st.st_mode)) rc |= zw_add_file(z, sub, full);
        free(names[i]);
    }
    free(names);
    return rc;
}

int zw_add_tree(zw *z, const char *dir) { return add_tree_rel(z, dir, ""); }

int zw_close(zw *z)
{
    int rc = zipClose(z->zf, NULL) == ZIP_OK ? 0 : -1;
    free(z);
    return rc;
}
