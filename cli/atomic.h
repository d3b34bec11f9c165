/* atomic.h: output files that appear whole or not at all.
 *
 * Every file the commands write (CSV, Markdown, traces, link tables, the
 * machine file after calibration) is written to "PATH.tmp.PID" beside it
 * and renamed over PATH only once complete, so a failed or interrupted run
 * never leaves a half-written file. (The image writers in render/ and the
 * NFF writer in scenes/ follow the same rule in their own layer.)
 */
#ifndef CLI_ATOMIC_H
#define CLI_ATOMIC_H

#include <stddef.h>
#include <stdio.h>

/* A file being written: the stream and the temporary name. */
typedef struct cli_atomic {
    FILE *f;
    char tmp[4200];
    const char *path;
} cli_atomic;

/* Open the temporary file for path. Returns 0, or -1 with a message in
 * err (path too long, cannot create). */
int cli_atomic_open(cli_atomic *a, const char *path, char *err, size_t errlen);

/* Close the stream and rename the temporary over the path. Returns 0, or
 * -1 with a message in err after removing the temporary (a write error,
 * a failed rename). */
int cli_atomic_commit(cli_atomic *a, char *err, size_t errlen);

/* Close and remove the temporary without touching the path. */
void cli_atomic_abort(cli_atomic *a);

#endif
