/* Whole-line logging from several threads (see fr_linelog.h). The per-writer stream is a
 * glibc fopencookie() stream: the FILE machinery stays as it is for every caller (fprintf,
 * fflush), and only complete lines leave the cookie. */
#define _GNU_SOURCE /* fopencookie */
#include "fr_linelog.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

typedef struct line_stream {
    fr_linelog *l;
    char *prefix;
    char *buf; /* the line so far, without its '\n' */
    size_t n, cap;
} line_stream;

/* Writes prefix, a piece of text and '\n' as one unit; the caller holds no lock. */
static void emit(fr_linelog *l, const char *prefix, const char *a, size_t na, const char *b, size_t nb)
{
    pthread_mutex_lock(&l->lock);
    if (prefix) fputs(prefix, l->dest);
    if (na) fwrite(a, 1, na, l->dest);
    if (nb) fwrite(b, 1, nb, l->dest);
    fputc('\n', l->dest);
    fflush(l->dest);
    pthread_mutex_unlock(&l->lock);
}

static int append(line_stream *s, const char *p, size_t n)
{
    if (s->n + n > s->cap) {
        size_t cap = s->cap ? s->cap : 256;
        while (cap < s->n + n) cap *= 2;
        char *q = realloc(s->buf, cap);
        if (!q) return -1;
        s->buf = q;
        s->cap = cap;
    }
    memcpy(s->buf + s->n, p, n);
    s->n += n;
    return 0;
}

static ssize_t ls_write(void *cookie, const char *data, size_t size)
{
    line_stream *s = cookie;
    size_t done = 0;
    while (done < size) {
        const char *nl = memchr(data + done, '\n', size - done);
        size_t piece = nl ? (size_t)(nl - (data + done)) : size - done;
        if (!nl) {
            if (append(s, data + done, piece) != 0) {
                /* out of memory: the line goes out cut here rather than not at all */
                emit(s->l, s->prefix, s->buf, s->n, data + done, piece);
                s->n = 0;
            }
            break;
        }
        emit(s->l, s->prefix, s->buf, s->n, data + done, piece);
        s->n = 0;
        done += piece + 1;
    }
    return (ssize_t)size;
}

static int ls_close(void *cookie)
{
    line_stream *s = cookie;
    if (s->n) emit(s->l, s->prefix, s->buf, s->n, NULL, 0);
    free(s->buf);
    free(s->prefix);
    free(s);
    return 0;
}

int fr_linelog_init(fr_linelog *l, FILE *dest, fr_error *err)
{
    l->dest = dest ? dest : stderr;
    int rc = pthread_mutex_init(&l->lock, NULL);
    if (rc != 0) {
        fr_error_set(err, "pthread_mutex_init failed (%d)", rc);
        return -1;
    }
    return 0;
}

void fr_linelog_destroy(fr_linelog *l) { pthread_mutex_destroy(&l->lock); }

FILE *fr_linelog_open(fr_linelog *l, const char *prefix, fr_error *err)
{
    line_stream *s = calloc(1, sizeof *s);
    if (s) s->prefix = strdup(prefix ? prefix : "");
    if (!s || !s->prefix) {
        if (s) free(s);
        fr_error_set(err, "out of memory");
        return NULL;
    }
    s->l = l;
    cookie_io_functions_t io = {NULL, ls_write, NULL, ls_close};
    FILE *f = fopencookie(s, "w", io);
    if (!f) {
        free(s->prefix);
        free(s);
        fr_error_set(err, "fopencookie failed");
        return NULL;
    }
    setvbuf(f, NULL, _IOLBF, 0);
    return f;
}

void fr_linelog_printf(fr_linelog *l, const char *fmt, ...)
{
    char small[1024];
    va_list ap, ap2;
    va_start(ap, fmt);
    va_copy(ap2, ap);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    char *msg = small;
    if (n >= (int)sizeof small) {
        msg = malloc((size_t)n + 1);
        if (msg) vsnprintf(msg, (size_t)n + 1, fmt, ap2);
        else msg = small; /* the truncated text */
    }
    va_end(ap2);
    if (n < 0) {
        small[0] = '\0';
        n = 0;
    }
    size_t len = strlen(msg);
    if (len && msg[len - 1] == '\n') len--;
    emit(l, NULL, msg, len, NULL, 0);
    if (msg != small) free(msg);
}
