/* gzip.c: gzip through a stdio stream, by fopencookie and zlib (gzip.h). */
#include "io/gzip.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* The stream's state: zlib's, the stream written to, whether it failed. */
typedef struct gz_cookie {
    z_stream z;
    FILE *out;
    bool failed;
    unsigned char buf[1 << 16];
} gz_cookie;

/* See gzip.h. */
bool io_gzip_wanted(const char *path) {
    size_t n = path ? strlen(path) : 0;
    return n > 3 && !strcmp(path + n - 3, ".gz");
}

/* Deflate what z holds with `flush`, writing every full buffer to out. */
static void pump(gz_cookie *g, int flush) {
    int rc;
    do {
        g->z.next_out = g->buf;
        g->z.avail_out = sizeof g->buf;
        rc = deflate(&g->z, flush);
        size_t have = sizeof g->buf - g->z.avail_out;
        if (have && fwrite(g->buf, 1, have, g->out) != have) g->failed = true;
    } while (g->z.avail_out == 0 && rc != Z_STREAM_END && !g->failed);
}

/* fopencookie's write: everything taken, or -1 after a failure. */
static ssize_t gz_write(void *cookie, const char *data, size_t len) {
    gz_cookie *g = cookie;
    if (g->failed) return -1;
    g->z.next_in = (unsigned char *)data;
    g->z.avail_in = (uInt)len; /* stdio writes a buffer at a time, far below 4 GiB */
    pump(g, Z_NO_FLUSH);
    return g->failed ? -1 : (ssize_t)len;
}

/* fopencookie's close: the member's end, then the state freed. */
static int gz_close(void *cookie) {
    gz_cookie *g = cookie;
    if (!g->failed) {
        g->z.next_in = NULL;
        g->z.avail_in = 0;
        pump(g, Z_FINISH);
    }
    bool failed = g->failed;
    deflateEnd(&g->z);
    free(g);
    return failed ? EOF : 0;
}

/* See gzip.h. */
FILE *io_gzip_open(FILE *out) {
    gz_cookie *g = calloc(1, sizeof *g);
    if (!g) return NULL;
    g->out = out;
    /* windowBits 15 + 16: a gzip wrapper, with zlib's fixed header (no
     * time, no name) */
    if (deflateInit2(&g->z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
        free(g);
        return NULL;
    }
    cookie_io_functions_t io = {.write = gz_write, .close = gz_close};
    FILE *f = fopencookie(g, "w", io);
    if (!f) {
        deflateEnd(&g->z);
        free(g);
    }
    return f;
}
