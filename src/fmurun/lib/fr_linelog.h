/* Log lines from several threads into one stream without mixing them: every writer gets
 * its own stream (fr_linelog_open) that collects text until a line is complete, then writes
 * "<prefix><line>\n" to the shared destination in one piece under one mutex. A sweep
 * gives each run such a stream, so the FMU's logger, the call log and fmurun's notes of
 * one run all carry the run's prefix and no line is ever cut by another thread's. (With
 * glibc a line goes out as soon as it is complete; on Windows a run's lines go out when
 * its stream is closed: see port_line_open.) */
#ifndef FR_LINELOG_H
#define FR_LINELOG_H

#include <stdio.h>

#include "fr_error.h"
#include "port.h"

typedef struct fr_linelog {
    FILE *dest;      /* where whole lines go (stderr, a file) */
    port_mutex lock; /* held while one line is written */
} fr_linelog;

/* One writer's stream. */
typedef struct fr_linelog_stream fr_linelog_stream;

/* Prepares the shared sink; dest NULL means stderr. Returns -1 (err set) on failure. */
int fr_linelog_init(fr_linelog *l, FILE *dest, fr_error *err);

/* Releases the mutex; close every stream opened on l first. */
void fr_linelog_destroy(fr_linelog *l);

/* A write-only stream whose lines reach l->dest whole, each after prefix (copied). NULL
 * (err set) on failure. */
fr_linelog_stream *fr_linelog_open(fr_linelog *l, const char *prefix, fr_error *err);

/* The stream's FILE, for fprintf and for the FMU's logger (close with fr_linelog_close). */
FILE *fr_linelog_file(fr_linelog_stream *s);

/* Writes what is left (a last line without its '\n' too) and frees the stream. */
void fr_linelog_close(fr_linelog_stream *s);

/* One line (a '\n' is added if fmt lacks it) written whole, without a prefix. */
void fr_linelog_printf(fr_linelog *l, const char *fmt, ...) PORT_PRINTF(2, 3);

#endif
