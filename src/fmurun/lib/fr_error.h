/* Error reporting for libfmurun: every fallible call fills one fixed-size message so a
 * caller can print it as is; no allocation, no global state. */
#ifndef FR_ERROR_H
#define FR_ERROR_H

#include <stddef.h>

#include "port.h"

#define FR_ERROR_MAX 1024

typedef struct fr_error {
    char msg[FR_ERROR_MAX];
} fr_error;

/* Sets the message (printf-style); a NULL err is allowed and ignored. */
void fr_error_set(fr_error *err, const char *fmt, ...) PORT_PRINTF(2, 3);

/* Prepends context ("while doing X: ") to an existing message. */
void fr_error_prefix(fr_error *err, const char *fmt, ...) PORT_PRINTF(2, 3);

/* Clears the message. */
void fr_error_clear(fr_error *err);

#endif
