/* outfile.h: output files that never destroy what they replace and never
 * appear half-written (docs/robustness.md, "Output files").
 *
 * Every file deltasim writes goes through here. Content is always written
 * into a fresh temporary file first; what happens when it is complete
 * depends on the target:
 *   - "-" is standard output: the content is copied to it;
 *   - a target that exists and is not a regular file (a device such as
 *     /dev/null or /dev/full, a FIFO, /dev/stdout) is opened and written in
 *     place, and is never replaced; the temporary lives in $TMPDIR (or
 *     /tmp);
 *   - a symbolic link is followed to the name it finally points to, and
 *     that file is replaced: the link stays a link;
 *   - a regular file, or a name nothing has yet, is replaced atomically: the
 *     temporary sits in the same directory ("NAME.tmp.XXXXXX") and is
 *     renamed over it, keeping the old file's permissions (a new file gets
 *     0666 less the umask).
 * On any failure the temporary is removed and the target is left as it
 * was (a device or FIFO may have received part of the content). Knows
 * nothing of the project: it is the bottom layer with sim/.
 */
#ifndef IO_OUTFILE_H
#define IO_OUTFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "io/signals.h"

typedef struct io_out {
    FILE *f;           /* the temporary, open for writing              */
    const char *path;  /* as given: what messages name                 */
    char target[4096]; /* the file replaced or written in place        */
    char tmp[4096];    /* the temporary's name                         */
    bool in_place;     /* target is not a regular file (or "-")        */
    bool to_stdout;
    int close_err;      /* an error closing the temporary early         */
    io_cleanup cleanup; /* removes the temporary on SIGINT, SIGTERM, SIGHUP */
} io_out;

/* Open a temporary for path. Returns 0, or -1 with "PATH: why" in err (no
 * such directory, a name too long, a link loop, no permission). */
int io_out_open(io_out *o, const char *path, char *err, size_t errlen);

/* For a library that opens files by name itself: close o->f and give the
 * temporary's name to write (then io_out_commit as usual). */
const char *io_out_name(io_out *o);

/* Complete the file: close the temporary, checking every write, then
 * rename it over the target or copy it into the target in place. Returns
 * 0, or -1 with "PATH: why" in err after removing the temporary. */
int io_out_commit(io_out *o, char *err, size_t errlen);

/* Write path as an output file through print(f, arg): io_out_open, the
 * printing, io_out_commit. 0, or -1 with their message in err. */
int io_out_write(const char *path, void (*print)(FILE *f, void *arg), void *arg, char *err,
                 size_t errlen);

/* Give up: close and remove the temporary; the target is untouched. */
void io_out_abort(io_out *o);

/* Whether outputs a and b would end in one file: the same existing file
 * (a character device such as /dev/null excepted: it takes any number),
 * or, for names not yet there, the same name in the same directory, each
 * after its symbolic links are followed; or both standard output ("-",
 * /dev/stdout, or its file by another name). */
bool io_out_same(const char *a, const char *b);

#endif
