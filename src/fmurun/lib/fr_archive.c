/* Hostile-zip extraction and FMU folder handling (see fr_archive.h).
 *
 * minizip is used only to walk the central directory and to read each entry's raw
 * (still compressed) bytes; inflating is done here with zlib so the inflated size, the
 * ratio and the CRC are measured on the data itself, never taken from the headers. Files
 * are created exclusively below an open folder (port_dir: openat(O_CREAT|O_EXCL|O_NOFOLLOW)
 * on POSIX), so even a name that slipped past the checks could not follow a link or
 * overwrite a file. The archive is opened by UTF-8 path through port_fopen. */
#include "fr_archive.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unzip.h>
#include <zlib.h>

#include "port.h"

#define CHUNK (64u * 1024u)
#define ZIP_HOST_UNIX 3u
#define ZIP_HOST_OSX 19u
#define MODE_TYPE 0170000u
#define MODE_REG 0100000u
#define MODE_DIR 0040000u
#define MODE_LNK 0120000u

fr_zip_limits fr_zip_default_limits(void)
{
    fr_zip_limits l;
    l.max_entry_bytes = 512ull << 20;
    l.max_total_bytes = 2ull << 30;
    l.max_entries = 10000;
    l.max_ratio = 200.0;
    l.ratio_min_bytes = 4ull << 20;
    l.max_name_length = 1024;
    l.max_depth = 64;
    return l;
}

/* Validates an entry name; on success sets *is_dir and leaves the components in name
 * separated by '\0' (count in *ncomp). */
static int check_name(char *name, size_t len, const fr_zip_limits *lim, bool *is_dir,
                      unsigned *ncomp, fr_error *err)
{
    if (len == 0) {
        fr_error_set(err, "zip entry with an empty name");
        return -1;
    }
    if (strlen(name) != len) {
        fr_error_set(err, "zip entry name contains a NUL byte: '%s'", name);
        return -1;
    }
    if (len > lim->max_name_length) {
        fr_error_set(err, "zip entry name longer than %u bytes", lim->max_name_length);
        return -1;
    }
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)name[i];
        if (c < 0x20 || c == 0x7f) {
            fr_error_set(err, "zip entry name contains a control character: '%s'", name);
            return -1;
        }
        if (c == '\\') {
            fr_error_set(err, "zip entry '%s' contains a backslash (refused: could be a path on Windows)",
                         name);
            return -1;
        }
    }
    if (name[0] == '/') {
        fr_error_set(err, "zip entry '%s' has an absolute path (refused)", name);
        return -1;
    }
    if (len >= 2 && name[1] == ':' &&
        ((name[0] >= 'A' && name[0] <= 'Z') || (name[0] >= 'a' && name[0] <= 'z'))) {
        fr_error_set(err, "zip entry '%s' starts with a drive letter (refused)", name);
        return -1;
    }
    *is_dir = name[len - 1] == '/';
    if (*is_dir) name[--len] = '\0';
    unsigned n = 0;
    char *p = name;
    char *end = name + len;
    while (p <= end) {
        char *slash = memchr(p, '/', (size_t)(end - p));
        char *cend = slash ? slash : end;
        size_t clen = (size_t)(cend - p);
        if (clen == 0) {
            fr_error_set(err, "zip entry name has an empty path component (refused)");
            return -1;
        }
        if ((clen == 1 && p[0] == '.') || (clen == 2 && p[0] == '.' && p[1] == '.')) {
            fr_error_set(err, "zip entry name has a '%.*s' component (path traversal refused)",
                         (int)clen, p);
            return -1;
        }
        if (++n > lim->max_depth) {
            fr_error_set(err, "zip entry name deeper than %u folders", lim->max_depth);
            return -1;
        }
        *cend = '\0';
        p = cend + 1;
        if (!slash) break;
    }
    *ncomp = n;
    return 0;
}

/* Opens (creating as needed) the folder chain of the first ncomp components below root.
 * Returns root itself for ncomp 0, else a new port_dir, or NULL. */
static port_dir *open_parent(port_dir *root, const char *comps, unsigned ncomp, const char *entry,
                             fr_error *err)
{
    port_dir *d = root;
    const char *c = comps;
    for (unsigned i = 0; i < ncomp; i++) {
        port_dir *next = port_dir_child(d, c);
        if (!next) fr_error_set(err, "cannot create folder for '%s': %s", entry, strerror(errno));
        if (d != root) port_dir_close(d);
        if (!next) return NULL;
        d = next;
        c += strlen(c) + 1;
    }
    return d;
}

static int write_all(FILE *f, const unsigned char *buf, size_t n, const char *entry, fr_error *err)
{
    if (fwrite(buf, 1, n, f) != n) {
        fr_error_set(err, "cannot write '%s': %s", entry, strerror(errno));
        return -1;
    }
    return 0;
}

/* minizip's stdio file functions, but opening the archive by UTF-8 path (port_fopen). */
static voidpf ZCALLBACK open_utf8(voidpf opaque, const void *filename, int mode)
{
    (void)opaque;
    if (!filename || (mode & ZLIB_FILEFUNC_MODE_READWRITEFILTER) != ZLIB_FILEFUNC_MODE_READ) return NULL;
    return port_fopen(filename, "rb");
}

typedef struct entry_ctx {
    const fr_zip_limits *lim;
    const char *name;       /* for messages */
    uint64_t declared_size; /* from the central directory: checked, not trusted */
    uint64_t out;           /* inflated bytes so far */
    uint64_t total_before;  /* inflated bytes of the previous entries */
    uLong crc;
} entry_ctx;

/* Accounts for n more inflated bytes and enforces every size bound before they are written. */
static int account(entry_ctx *e, size_t n, uint64_t consumed, fr_error *err)
{
    e->out += n;
    if (e->out > e->declared_size) {
        fr_error_set(err, "zip entry '%s' inflates beyond its declared size of %llu bytes (refused)",
                     e->name, (unsigned long long)e->declared_size);
        return -1;
    }
    if (e->out > e->lim->max_entry_bytes) {
        fr_error_set(err, "zip entry '%s' inflates beyond the limit of %llu bytes per entry",
                     e->name, (unsigned long long)e->lim->max_entry_bytes);
        return -1;
    }
    if (e->total_before + e->out > e->lim->max_total_bytes) {
        fr_error_set(err, "zip archive inflates beyond the limit of %llu bytes in total",
                     (unsigned long long)e->lim->max_total_bytes);
        return -1;
    }
    if (e->out > e->lim->ratio_min_bytes && (double)e->out > e->lim->max_ratio * (double)(consumed ? consumed : 1)) {
        fr_error_set(err, "zip entry '%s' has a compression ratio beyond %.0f:1 (zip bomb refused)",
                     e->name, e->lim->max_ratio);
        return -1;
    }
    return 0;
}

/* Reads the current entry's raw bytes, inflates (method 8) or copies (method 0) them into
 * out, checking sizes and CRC. */
static int extract_data(unzFile uf, int method, FILE *out, entry_ctx *e, uLong want_crc, fr_error *err)
{
    unsigned char *in = malloc(CHUNK);
    unsigned char *outb = malloc(CHUNK);
    z_stream z;
    memset(&z, 0, sizeof z);
    int rc = -1;
    bool zinit = false, stream_end = false;
    uint64_t consumed = 0;
    if (!in || !outb) {
        fr_error_set(err, "out of memory");
        goto done;
    }
    if (method == Z_DEFLATED) {
        if (inflateInit2(&z, -MAX_WBITS) != Z_OK) {
            fr_error_set(err, "zlib inflateInit2 failed");
            goto done;
        }
        zinit = true;
    }
    e->crc = crc32(0L, Z_NULL, 0);
    for (;;) {
        int n = unzReadCurrentFile(uf, in, CHUNK);
        if (n < 0) {
            fr_error_set(err, "cannot read zip entry '%s' (minizip error %d)", e->name, n);
            goto done;
        }
        if (n == 0) break;
        consumed += (uint64_t)n;
        if (method == 0) {
            if (account(e, (size_t)n, consumed, err) != 0) goto done;
            e->crc = crc32(e->crc, in, (uInt)n);
            if (write_all(out, in, (size_t)n, e->name, err) != 0) goto done;
            continue;
        }
        if (stream_end) {
            fr_error_set(err, "zip entry '%s' has data after the end of its deflate stream", e->name);
            goto done;
        }
        z.next_in = in;
        z.avail_in = (uInt)n;
        /* Drain: inflate may hold output back even after all input is consumed. */
        do {
            z.next_out = outb;
            z.avail_out = CHUNK;
            int zr = inflate(&z, Z_NO_FLUSH);
            if (zr == Z_STREAM_END) {
                stream_end = true;
            } else if (zr != Z_OK && zr != Z_BUF_ERROR) {
                fr_error_set(err, "zip entry '%s' has corrupt deflate data (zlib %d)", e->name, zr);
                goto done;
            }
            size_t produced = CHUNK - z.avail_out;
            if (produced == 0 && zr == Z_BUF_ERROR) break;
            if (account(e, produced, consumed - z.avail_in, err) != 0) goto done;
            e->crc = crc32(e->crc, outb, (uInt)produced);
            if (write_all(out, outb, produced, e->name, err) != 0) goto done;
        } while (!stream_end && (z.avail_in > 0 || z.avail_out == 0));
        if (stream_end && z.avail_in > 0) {
            fr_error_set(err, "zip entry '%s' has data after the end of its deflate stream", e->name);
            goto done;
        }
    }
    if (method == Z_DEFLATED && !stream_end) {
        fr_error_set(err, "zip entry '%s' has a truncated deflate stream", e->name);
        goto done;
    }
    if (e->out != e->declared_size) {
        fr_error_set(err, "zip entry '%s' inflates to %llu bytes but its header declares %llu",
                     e->name, (unsigned long long)e->out, (unsigned long long)e->declared_size);
        goto done;
    }
    if (e->crc != want_crc) {
        fr_error_set(err, "zip entry '%s' fails its CRC-32 check", e->name);
        goto done;
    }
    rc = 0;
done:
    if (zinit) inflateEnd(&z);
    free(in);
    free(outb);
    return rc;
}

int fr_zip_extract(const char *zip_path, const char *dest_dir, const fr_zip_limits *limits,
                   fr_error *err)
{
    fr_zip_limits defl = fr_zip_default_limits();
    const fr_zip_limits *lim = limits ? limits : &defl;
    int rc = -1;
    char *name = NULL;
    port_dir *root = NULL;
    zlib_filefunc64_def io;
    fill_fopen64_filefunc(&io);
    io.zopen64_file = open_utf8;
    unzFile uf = unzOpen2_64(zip_path, &io);
    if (!uf) {
        fr_error_set(err, "'%s' is not a readable zip archive", zip_path);
        return -1;
    }
    unz_global_info64 gi;
    if (unzGetGlobalInfo64(uf, &gi) != UNZ_OK) {
        fr_error_set(err, "'%s': cannot read the zip central directory", zip_path);
        goto done;
    }
    if (gi.number_entry > lim->max_entries) {
        fr_error_set(err, "'%s' has %llu entries, more than the limit of %lu", zip_path,
                     (unsigned long long)gi.number_entry, lim->max_entries);
        goto done;
    }
    root = port_dir_open(dest_dir);
    if (!root) {
        fr_error_set(err, "cannot open folder '%s': %s", dest_dir, strerror(errno));
        goto done;
    }
    name = malloc((size_t)lim->max_name_length + 2);
    if (!name) {
        fr_error_set(err, "out of memory");
        goto done;
    }
    uint64_t total = 0;
    unsigned long count = 0;
    int zr = unzGoToFirstFile(uf);
    while (zr == UNZ_OK) {
        if (++count > lim->max_entries) {
            fr_error_set(err, "'%s' has more entries than the limit of %lu", zip_path, lim->max_entries);
            goto done;
        }
        unz_file_info64 info;
        if (unzGetCurrentFileInfo64(uf, &info, name, lim->max_name_length + 1, NULL, 0, NULL, 0) != UNZ_OK) {
            fr_error_set(err, "'%s': cannot read entry %lu of the central directory", zip_path, count);
            goto done;
        }
        if (info.size_filename > lim->max_name_length) {
            fr_error_set(err, "'%s': entry %lu has a name longer than %u bytes", zip_path, count,
                         lim->max_name_length);
            goto done;
        }
        name[info.size_filename] = '\0';
        char shown[96];
        snprintf(shown, sizeof shown, "%s", name);
        bool is_dir = false;
        unsigned ncomp = 0;
        if (check_name(name, info.size_filename, lim, &is_dir, &ncomp, err) != 0) goto done;
        unsigned host = (unsigned)(info.version >> 8);
        unsigned mode = (unsigned)((info.external_fa >> 16) & 0xFFFFu);
        if (host == ZIP_HOST_UNIX || host == ZIP_HOST_OSX) {
            unsigned type = mode & MODE_TYPE;
            if (type == MODE_LNK) {
                fr_error_set(err, "zip entry '%s' is a symbolic link (refused)", shown);
                goto done;
            }
            if (type != 0 && type != MODE_REG && type != MODE_DIR) {
                fr_error_set(err, "zip entry '%s' is a special file (mode %o, refused)", shown, mode);
                goto done;
            }
            if (type == MODE_DIR) is_dir = true;
        }
        if (info.external_fa & 0x10u) is_dir = true; /* MS-DOS directory attribute */
        if (info.flag & 1u) {
            fr_error_set(err, "zip entry '%s' is encrypted (not supported)", shown);
            goto done;
        }
        if (is_dir) {
            port_dir *d = open_parent(root, name, ncomp, shown, err);
            if (!d) goto done;
            if (d != root) port_dir_close(d);
        } else {
            if (info.compression_method != 0 && info.compression_method != Z_DEFLATED) {
                fr_error_set(err, "zip entry '%s' uses compression method %lu (only stored and deflate are supported)",
                             shown, info.compression_method);
                goto done;
            }
            /* Early refusal from the header; the real bound is enforced while inflating. */
            if (info.uncompressed_size > lim->max_entry_bytes) {
                fr_error_set(err, "zip entry '%s' declares %llu bytes, beyond the limit of %llu bytes per entry",
                             shown, (unsigned long long)info.uncompressed_size,
                             (unsigned long long)lim->max_entry_bytes);
                goto done;
            }
            if (total + info.uncompressed_size > lim->max_total_bytes) {
                fr_error_set(err, "zip archive declares more than the limit of %llu bytes in total",
                             (unsigned long long)lim->max_total_bytes);
                goto done;
            }
            port_dir *dir = open_parent(root, name, ncomp - 1, shown, err);
            if (!dir) goto done;
            const char *leaf = name;
            for (unsigned i = 0; i + 1 < ncomp; i++) leaf += strlen(leaf) + 1;
            FILE *file = port_dir_create(dir, leaf);
            int saved = errno;
            if (dir != root) port_dir_close(dir);
            if (!file) {
                if (saved == EEXIST)
                    fr_error_set(err, "zip entry '%s' appears twice (refused)", shown);
                else
                    fr_error_set(err, "cannot create '%s': %s", shown, strerror(saved));
                goto done;
            }
            int method = 0, level = 0;
            if (unzOpenCurrentFile2(uf, &method, &level, 1) != UNZ_OK) {
                fr_error_set(err, "cannot open zip entry '%s'", shown);
                fclose(file);
                goto done;
            }
            entry_ctx e = {lim, shown, info.uncompressed_size, 0, total, 0};
            int xr = extract_data(uf, method, file, &e, info.crc, err);
            int cr = unzCloseCurrentFile(uf);
            if (fclose(file) != 0 && xr == 0) {
                fr_error_set(err, "cannot write '%s': %s", shown, strerror(errno));
                xr = -1;
            }
            if (xr != 0) goto done;
            if (cr != UNZ_OK) {
                fr_error_set(err, "zip entry '%s': minizip error %d on close", shown, cr);
                goto done;
            }
            total += e.out;
        }
        zr = unzGoToNextFile(uf);
    }
    if (zr != UNZ_END_OF_LIST_OF_FILE) {
        fr_error_set(err, "'%s': corrupt central directory (minizip error %d)", zip_path, zr);
        goto done;
    }
    rc = 0;
done:
    free(name);
    port_dir_close(root);
    if (unzClose(uf) != UNZ_OK && rc == 0) {
        fr_error_set(err, "'%s': minizip error on close", zip_path);
        rc = -1;
    }
    return rc;
}

int fr_remove_tree(const char *path)
{
    return port_remove_tree(path);
}

int fr_unpack(const char *path, const fr_zip_limits *limits, fr_unpacked *out, fr_error *err)
{
    out->root = NULL;
    out->is_temporary = false;
    port_kind kind = port_file_kind(path, 0);
    if (kind == PORT_NONE) {
        fr_error_set(err, "cannot open '%s': %s", path, strerror(errno));
        return -1;
    }
    if (kind == PORT_DIR) {
        out->root = port_realpath_dup(path);
        if (!out->root) {
            fr_error_set(err, "cannot resolve '%s': %s", path, strerror(errno));
            return -1;
        }
    } else {
        char tmp[PORT_PATH_MAX];
        if (port_make_temp_dir("fmurun-", tmp, sizeof tmp) != 0) {
            fr_error_set(err, "cannot create a temporary folder: %s", strerror(errno));
            return -1;
        }
        out->root = strdup(tmp);
        if (!out->root) {
            fr_error_set(err, "out of memory");
            fr_remove_tree(tmp);
            return -1;
        }
        out->is_temporary = true;
        if (fr_zip_extract(path, out->root, limits, err) != 0) {
            fr_error_prefix(err, "%s: ", path);
            fr_unpack_close(out);
            return -1;
        }
    }
    size_t n = strlen(out->root) + sizeof "/modelDescription.xml";
    char *md = malloc(n);
    if (!md) {
        fr_error_set(err, "out of memory");
        fr_unpack_close(out);
        return -1;
    }
    snprintf(md, n, "%s/modelDescription.xml", out->root);
    int ok = port_file_kind(md, 1) == PORT_FILE;
    free(md);
    if (!ok) {
        fr_error_set(err, "%s: the FMU has no modelDescription.xml at its top level", path);
        fr_unpack_close(out);
        return -1;
    }
    return 0;
}

void fr_unpack_close(fr_unpacked *u)
{
    if (!u) return;
    if (u->root && u->is_temporary) fr_remove_tree(u->root);
    free(u->root);
    u->root = NULL;
    u->is_temporary = false;
}
