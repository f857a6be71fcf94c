/* Log lines from several threads into one stream without mixing them: every writer gets
 * its own FILE (fr_linelog_open) that collects text until a line is complete, then writes
 * "<prefix><line>\n" to the shared destination in one piece under one mutex. A sweep
 * gives each run such a stream, so the FMU's logger, the call log and fmurun's notes of
 * one run all carry the run's prefix and no line is ever cut by another thread's. */
#ifndef FR_LINELOG_H
#define FR_LINELOG_H

#include <pthread.h>
#include <stdio.h>

#include "fr_error.h"

typedef struct fr_linelog {
    FILE *dest;           /* where whole lines go (stderr, a file) */
    pthread_mutex_t lock; /* held while one line is written */
} fr_linelog;

/* Prepares the shared sink; dest NULL means stderr. Returns -1 (err set) on failure. */
int fr_linelog_init(fr_linelog *l, FILE *dest, fr_error *err);

/* Releases the mutex; close every stream opened on l first. */
void fr_linelog_destroy(fr_linelog *l);

/* A write-only stream whose lines reach l->dest whole, each after prefix (copied).
 * fclose() flushes a last line that lacks its '\n'. NULL (err set) on failure. */
FILE *fr_linelog_open(fr_linelog *l, const char *prefix, fr_error *err);

/* One line (a '\n' is added if fmt lacks it) written whole, without a prefix. */
void fr_linelog_printf(fr_linelog *l, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif
