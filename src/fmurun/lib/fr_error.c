/* Fixed-size error messages (see fr_error.h). */
#include "fr_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void fr_error_set(fr_error *err, const char *fmt, ...)
{
    if (!err) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
}

void fr_error_prefix(fr_error *err, const char *fmt, ...)
{
    if (!err) return;
    char out[FR_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out, sizeof out, fmt, ap);
    va_end(ap);
    size_t used = n < 0 ? 0 : (size_t)n < sizeof out ? (size_t)n : sizeof out - 1;
    size_t rest = strnlen(err->msg, sizeof err->msg);
    if (rest > sizeof out - 1 - used) rest = sizeof out - 1 - used;
    memcpy(out + used, err->msg, rest);
    out[used + rest] = '\0';
    memcpy(err->msg, out, used + rest + 1);
}

void fr_error_clear(fr_error *err)
{
    if (err) err->msg[0] = '\0';
}
