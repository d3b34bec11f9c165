/* atomic.c: write-then-rename output files (atomic.h). */
#include <errno.h>
#include <stdbool.h>
#include <string.h>
#include <unistd.h>

#include "cli/atomic.h"

/* Open "PATH.tmp.PID" for writing (atomic.h). */
int cli_atomic_open(cli_atomic *a, const char *path, char *err, size_t errlen) {
    a->f = NULL;
    a->path = path;
    int n = snprintf(a->tmp, sizeof a->tmp, "%s.tmp.%ld", path, (long)getpid());
    if (n < 0 || (size_t)n >= sizeof a->tmp) {
        snprintf(err, errlen, "%.200s...: path too long", path);
        return -1;
    }
    a->f = fopen(a->tmp, "w");
    if (!a->f) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* Close, check and rename over the path (atomic.h). */
int cli_atomic_commit(cli_atomic *a, char *err, size_t errlen) {
    bool bad = ferror(a->f) != 0;
    int closed = fclose(a->f);
    a->f = NULL;
    if (closed || bad) {
        snprintf(err, errlen, "%s: write failed: %s", a->path, strerror(errno));
        remove(a->tmp);
        return -1;
    }
    if (rename(a->tmp, a->path)) {
        snprintf(err, errlen, "%s: cannot replace: %s", a->path, strerror(errno));
        remove(a->tmp);
        return -1;
    }
    return 0;
}

/* Drop the temporary (atomic.h). */
void cli_atomic_abort(cli_atomic *a) {
    if (a->f) fclose(a->f);
    a->f = NULL;
    remove(a->tmp);
}
