/* outfile.c: temporary file, checked close, then rename or copy in place
 * (outfile.h). */
#include "io/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Links followed at most, as the kernel's own limit. */
#define MAX_LINKS 40

/* Record "PATH: what: strerror" in err; returns -1. */
static int fail(char *err, size_t errlen, const char *path, const char *what, int e) {
    snprintf(err, errlen, "%s: %s%s%s", path, what, e ? ": " : "", e ? strerror(e) : "");
    return -1;
}

/* The name a symbolic link chain starting at path ends at (the first name
 * that is not a link, which need not exist) into out. 0, or an errno. */
static int follow_links(const char *path, char *out, size_t len) {
    if (strlen(path) >= len) return ENAMETOOLONG;
    strcpy(out, path);
    for (int hops = 0;; hops++) {
        struct stat st;
        if (lstat(out, &st)) return errno == ENOENT ? 0 : errno;
        if (!S_ISLNK(st.st_mode)) return 0;
        if (hops == MAX_LINKS) return ELOOP;
        char link[PATH_MAX];
        ssize_t n = readlink(out, link, sizeof link - 1);
        if (n < 0) return errno;
        link[n] = '\0';
        if (link[0] == '/') {
            if ((size_t)n >= len) return ENAMETOOLONG;
            strcpy(out, link);
        } else {
            char *slash = strrchr(out, '/');
            size_t dir = slash ? (size_t)(slash - out) + 1 : 0;
            if (dir + (size_t)n >= len) return ENAMETOOLONG;
            memmove(out + dir, link, (size_t)n + 1);
        }
    }
}

/* Remove a temporary whose writer was interrupted (a signal handler). */
static void remove_temp(void *tmp) { unlink(tmp); }

/* A temporary "BASE.tmp.XXXXXX" open for writing, removed by a
 * terminating signal until it is committed or aborted; 0 or an errno. */
static int make_temp(io_out *o, const char *base) {
    int n = snprintf(o->tmp, sizeof o->tmp, "%s.tmp.XXXXXX", base);
    if (n < 0 || (size_t)n >= sizeof o->tmp) return ENAMETOOLONG;
    /* registered first, so that no signal comes between the file and its
     * cleanup (an unlink of a name not yet made does nothing) */
    io_cleanup_push(&o->cleanup, remove_temp, o->tmp);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        io_cleanup_pop(&o->cleanup);
        o->tmp[0] = '\0';
        return errno;
    }
    o->f = fdopen(fd, "wb");
    if (!o->f) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        io_cleanup_pop(&o->cleanup);
        o->tmp[0] = '\0';
        return e;
    }
    return 0;
}

/* Whether path is standard output: "-", /dev/stdout, or the file it is
 * redirected to by another name (a character device such as /dev/null
 * is no one's). */
static bool is_stdout(const char *path) {
    struct stat st, out;
    return !strcmp(path, "-") || !strcmp(path, "/dev/stdout") ||
           (stat(path, &st) == 0 && fstat(STDOUT_FILENO, &out) == 0 && out.st_dev == st.st_dev &&
            out.st_ino == st.st_ino && !S_ISCHR(st.st_mode));
}

/* See outfile.h. */
int io_out_open(io_out *o, const char *path, char *err, size_t errlen) {
    memset(o, 0, sizeof *o);
    o->path = path;
    if (!path || !*path) return fail(err, errlen, "(no name)", "expected a file name", 0);
    struct stat st;
    bool exists = stat(path, &st) == 0;
    if (!exists && errno != ENOENT) return fail(err, errlen, path, "cannot write", errno);
    /* standard output by any name (its regular file reached through
     * /proc/self/fd/1 too): the descriptor itself, written in place */
    o->to_stdout = is_stdout(path);
    o->in_place = o->to_stdout || (exists && !S_ISREG(st.st_mode));
    int e;
    if (o->in_place) {
        snprintf(o->target, sizeof o->target, "%s", path);
        const char *dir = getenv("TMPDIR");
        char base[4096];
        snprintf(base, sizeof base, "%s/deltasim-out", dir && *dir ? dir : "/tmp");
        e = make_temp(o, base);
    } else {
        e = follow_links(path, o->target, sizeof o->target);
        if (!e) e = make_temp(o, o->target);
    }
    if (e) return fail(err, errlen, path, "cannot write", e);
    return 0;
}

/* See outfile.h. */
const char *io_out_name(io_out *o) {
    if (o->f) {
        if (fflush(o->f) || ferror(o->f)) o->close_err = errno ? errno : EIO;
        if (fclose(o->f) && !o->close_err) o->close_err = errno;
        o->f = NULL;
    }
    return o->tmp;
}

/* Copy the temporary's bytes to descriptor fd; 0 or an errno. */
static int copy_to(const char *tmp, int fd) {
    int in = open(tmp, O_RDONLY);
    if (in < 0) return errno;
    char buf[1 << 16];
    int e = 0;
    for (;;) {
        ssize_t n = read(in, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            e = errno;
            break;
        }
        if (n == 0) break;
        for (ssize_t done = 0; done < n;) {
            ssize_t k = write(fd, buf + done, (size_t)(n - done));
            if (k < 0 && errno == EINTR) continue;
            if (k < 0) {
                e = errno;
                break;
            }
            done += k;
        }
        if (e) break;
    }
    close(in);
    return e;
}

/* See outfile.h. */
int io_out_commit(io_out *o, char *err, size_t errlen) {
    int e = 0;
    if (o->f) {
        if (fflush(o->f) || ferror(o->f)) e = errno ? errno : EIO;
        if (fclose(o->f) && !e) e = errno;
        o->f = NULL;
    }
    if (!e) e = o->close_err;
    if (e) {
        unlink(o->tmp);
        io_cleanup_pop(&o->cleanup);
        return fail(err, errlen, o->path, "write failed", e);
    }
    if (o->in_place) {
        int fd = o->to_stdout ? dup(STDOUT_FILENO) : open(o->target, O_WRONLY);
        e = fd < 0 ? errno : copy_to(o->tmp, fd);
        if (fd >= 0 && close(fd) && !e) e = errno;
        unlink(o->tmp);
        io_cleanup_pop(&o->cleanup);
        return e ? fail(err, errlen, o->path, "write failed", e) : 0;
    }
    struct stat st;
    mode_t mode;
    if (stat(o->target, &st) == 0) {
        mode = st.st_mode & 07777;
    } else {
        mode_t mask = umask(0);
        umask(mask);
        mode = 0666 & ~mask;
    }
    if (chmod(o->tmp, mode) || rename(o->tmp, o->target)) {
        e = errno;
        unlink(o->tmp);
        io_cleanup_pop(&o->cleanup);
        return fail(err, errlen, o->path, "cannot replace", e);
    }
    io_cleanup_pop(&o->cleanup);
    return 0;
}

/* See outfile.h. */
void io_out_abort(io_out *o) {
    if (o->f) fclose(o->f);
    o->f = NULL;
    if (o->tmp[0]) unlink(o->tmp);
    io_cleanup_pop(&o->cleanup);
    o->tmp[0] = '\0';
}

/* Where output path ends: the existing file's device and inode, or for a
 * name not yet there its directory's with its last component. */
typedef struct out_place {
    dev_t dev;
    ino_t ino;
    bool exists, device;
    char name[NAME_MAX + 1];
} out_place;

/* The place of path after its links; false when it cannot be found. */
static bool place_of(const char *path, out_place *pl) {
    char target[4096];
    struct stat st;
    memset(pl, 0, sizeof *pl);
    if (follow_links(path, target, sizeof target)) return false;
    if (stat(target, &st) == 0) {
        *pl = (out_place){
            .dev = st.st_dev, .ino = st.st_ino, .exists = true, .device = S_ISCHR(st.st_mode)};
        return true;
    }
    char *slash = strrchr(target, '/');
    const char *base = slash ? slash + 1 : target;
    if (strlen(base) > NAME_MAX) return false;
    strcpy(pl->name, base);
    if (slash == target) slash[1] = '\0'; /* "/name": the root */
    else if (slash) *slash = '\0';
    if (stat(slash ? target : ".", &st)) return false;
    pl->dev = st.st_dev;
    pl->ino = st.st_ino;
    return true;
}

/* See outfile.h. */
bool io_out_same(const char *a, const char *b) {
    if (is_stdout(a) || is_stdout(b)) return is_stdout(a) && is_stdout(b);
    out_place pa, pb;
    if (!place_of(a, &pa) || !place_of(b, &pb)) return !strcmp(a, b);
    return pa.exists == pb.exists && pa.dev == pb.dev && pa.ino == pb.ino && !pa.device &&
           !strcmp(pa.name, pb.name);
}

/* See outfile.h. */
int io_out_write(const char *path, void (*print)(FILE *f, void *arg), void *arg, char *err,
                 size_t errlen) {
    io_out o;
    if (io_out_open(&o, path, err, errlen)) return -1;
    print(o.f, arg);
    return io_out_commit(&o, err, errlen);
}
