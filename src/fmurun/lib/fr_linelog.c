/* Whole-line logging from several threads (see fr_linelog.h). Each writer's stream is a
 * port_line_stream, which hands on complete lines; they are written here under the mutex. */
#include "fr_linelog.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

struct fr_linelog_stream {
    fr_linelog *l;
    char *prefix;
    port_line_stream *lines;
};

/* Writes prefix, a piece of text and '\n' as one unit; the caller holds no lock. */
static void emit(fr_linelog *l, const char *prefix, const char *a, size_t na)
{
    port_mutex_lock(&l->lock);
    if (prefix) fputs(prefix, l->dest);
    if (na) fwrite(a, 1, na, l->dest);
    fputc('\n', l->dest);
    fflush(l->dest);
    port_mutex_unlock(&l->lock);
}

static void on_line(void *ctx, const char *text, size_t n)
{
    fr_linelog_stream *s = ctx;
    emit(s->l, s->prefix, text, n);
}

int fr_linelog_init(fr_linelog *l, FILE *dest, fr_error *err)
{
    l->dest = dest ? dest : stderr;
    if (port_mutex_init(&l->lock) != 0) {
        fr_error_set(err, "cannot create a mutex: %s", strerror(errno));
        return -1;
    }
    return 0;
}

void fr_linelog_destroy(fr_linelog *l) { port_mutex_destroy(&l->lock); }

fr_linelog_stream *fr_linelog_open(fr_linelog *l, const char *prefix, fr_error *err)
{
    fr_linelog_stream *s = calloc(1, sizeof *s);
    if (s) s->prefix = strdup(prefix ? prefix : "");
    if (!s || !s->prefix) {
        free(s);
        fr_error_set(err, "out of memory");
        return NULL;
    }
    s->l = l;
    s->lines = port_line_open(on_line, s);
    if (!s->lines) {
        fr_error_set(err, "cannot open a log stream: %s", strerror(errno));
        free(s->prefix);
        free(s);
        return NULL;
    }
    return s;
}

FILE *fr_linelog_file(fr_linelog_stream *s) { return port_line_file(s->lines); }

void fr_linelog_close(fr_linelog_stream *s)
{
    if (!s) return;
    static const char lost[] = "fmurun: part of this log was lost";
    if (port_line_close(s->lines) != 0) emit(s->l, s->prefix, lost, sizeof lost - 1);
    free(s->prefix);
    free(s);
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
    emit(l, NULL, msg, len);
    if (msg != small) free(msg);
}
