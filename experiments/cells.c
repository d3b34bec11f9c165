/* cells.c: a pool of worker processes running independent simulated
 * frames (experiments.h, exp_run_cells).
 *
 * Workers are fork()ed children that share the already built scenes and
 * machine files with the parent; each takes a cell's index on one pipe
 * and answers its exp_result on another, whole. The parent keeps every
 * worker busy and stores each answer in its cell's slot. A worker that
 * dies (killed, out of memory) costs only its cell: the cell is handed
 * out once more, to a new worker put in its place, and fails with the
 * reason if that one dies too; every other cell still runs. At the end
 * every pipe is closed and every child waited for; a SIGINT, SIGTERM or
 * SIGHUP to the parent ends the workers before the parent (io/signals.h).
 */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "experiments/experiments.h"
#include "io/signals.h"

#define MAX_JOBS 64

/* Run cell c on machine mc (or its own) here; the result into *r. */
static void run_one(const exp_cell *c, const machine_config *mc, exp_result *r) {
    memset(r, 0, sizeof *r);
    if (c->mc) mc = c->mc;
    int rows = c->rows, cols = c->cols;
    if (!rows && !machine_default_shape(mc, c->procs, &rows, &cols)) {
        r->status = COMP_BAD_INPUT;
        snprintf(r->note, sizeof r->note,
                 "the machine file has no default shape for %d "
                 "processors",
                 c->procs);
        return;
    }
    comp_config cfg = {.s = c->s,
                       .mc = mc,
                       .rows = rows,
                       .cols = cols,
                       .scheme = c->scheme,
                       .deal = c->deal,
                       .width = c->width,
                       .height = c->height,
                       .opt = c->opt};
    comp_result res;
    char err[512] = "";
    exp_prepare_heap(exp_run_heap_bytes(rows * cols, c->s, c->width, c->height));
    r->status = comp_run(&cfg, &res, NULL, err, sizeof err);
    if (r->status != COMP_OK) {
        snprintf(r->note, sizeof r->note, "%.200s", err);
        return;
    }
    *r = (exp_result){.rows = rows,
                      .cols = cols,
                      .fits = res.fits,
                      .ntris = res.ntris,
                      .frame_ps = res.frame_ps,
                      .render_ps = res.render_ps,
                      .compose_ps = res.compose_ps,
                      .idle_ps = res.idle_ps,
                      .render_max_ps = res.render_max_ps,
                      .compose_max_ps = res.compose_max_ps,
                      .messages = res.messages,
                      .bytes = res.bytes,
                      .events = res.events};
    snprintf(r->note, sizeof r->note, "%s", res.does_not_fit);
    comp_result_free(&res);
}

/* What a worker answers. */
typedef struct answer {
    int index;
    exp_result r;
} answer;

/* Read or write exactly len bytes; -1 on end of file or error. */
static int full_io(int fd, void *buf, size_t len, bool writing) {
    char *p = buf;
    while (len) {
        ssize_t k = writing ? write(fd, p, len) : read(fd, p, len);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        p += k;
        len -= (size_t)k;
    }
    return 0;
}

/* A worker: run the cells whose indices arrive on `in`, answer on `out`,
 * until the pipe closes. */
static void worker(const exp_cell *cells, const machine_config *mc, int in, int out) {
    answer a;
    while (full_io(in, &a.index, sizeof a.index, false) == 0) {
        run_one(&cells[a.index], mc, &a.r);
        if (full_io(out, &a, sizeof a, true)) break;
    }
    _exit(0);
}

/* Print a progress line for a finished cell. */
static void progress(const char *label, const exp_cell *c, int done, int n) {
    char what[96];
    if (c->r.status) snprintf(what, sizeof what, "failed");
    else if (!c->r.fits) snprintf(what, sizeof what, "does not fit");
    else snprintf(what, sizeof what, "%.0f triangles/s", exp_cell_rate(c));
    fprintf(stderr, "%s[%d/%d] %s %s P=%d: %s\n", label ? label : "", done, n, c->scene_name,
            exp_cell_name(c), c->procs, what);
}

/* The pool: each worker's pid (0: none) and pipes, and the cell it runs
 * (-1: none); what the workers share; the cleanup that stops them all if
 * the process is ended by a signal. */
typedef struct pool {
    int n;
    pid_t pid[MAX_JOBS];
    int to[MAX_JOBS], from[MAX_JOBS];
    int cell[MAX_JOBS];
    const exp_cell *cells;
    const machine_config *mc;
    io_cleanup stop_all;
} pool;

/* On a terminating signal: end every worker and wait for it (signals.h). */
static void kill_workers(void *arg) {
    pool *p = arg;
    for (int w = 0; w < p->n; w++)
        if (p->pid[w] > 0) kill(p->pid[w], SIGTERM);
    for (int w = 0; w < p->n; w++)
        if (p->pid[w] > 0) waitpid(p->pid[w], NULL, 0);
}

/* Start worker w (its slot free); 0, or -1 with errno set and nothing
 * left open. */
static int start_one(pool *p, int w) {
    int a[2], b[2];
    if (pipe(a)) return -1;
    if (pipe(b)) {
        close(a[0]);
        close(a[1]);
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        int e = errno;
        close(a[0]);
        close(a[1]);
        close(b[0]);
        close(b[1]);
        errno = e;
        return -1;
    }
    if (pid == 0) {
        io_cleanup_forget(); /* the parent's temporaries and workers */
        close(a[1]);
        close(b[0]);
        for (int k = 0; k < p->n; k++)
            if (k != w && p->pid[k] > 0) {
                close(p->to[k]);
                close(p->from[k]);
            }
        worker(p->cells, p->mc, a[0], b[1]);
    }
    close(a[0]);
    close(b[1]);
    p->pid[w] = pid;
    p->to[w] = a[1];
    p->from[w] = b[0];
    p->cell[w] = -1;
    return 0;
}

/* Close worker w's pipes and wait for it; its exit status into *status
 * (0 when it could not be had). */
static void end_one(pool *p, int w, int *status) {
    close(p->to[w]);
    close(p->from[w]);
    *status = 0;
    while (waitpid(p->pid[w], status, 0) < 0 && errno == EINTR) {}
    p->pid[w] = 0;
    p->cell[w] = -1;
}

/* Why a worker that ended with `status` did not answer. */
static void death_note(int status, char *note, size_t len) {
    if (WIFSIGNALED(status))
        snprintf(note, len, "its worker was killed by signal %d (%s%s)", WTERMSIG(status),
                 strsignal(WTERMSIG(status)),
                 WTERMSIG(status) == SIGKILL ? ": out of host memory, perhaps" : "");
    else snprintf(note, len, "its worker ended without answering (exit %d)", WEXITSTATUS(status));
}

/* The work: the cells not yet handed out, and those to hand out again. */
typedef struct queue {
    int next, n;
    int again[MAX_JOBS]; /* lost cells, each retried once */
    int nagain;
    unsigned char *lost; /* per cell: times its worker died */
    int restarts;        /* workers put in a dead one's place */
} queue;

/* Give worker w the next cell (a lost one first), if any; -1 when it
 * cannot take it. */
static int feed(pool *p, int w, queue *q) {
    int c = q->nagain ? q->again[--q->nagain] : q->next < q->n ? q->next++ : -1;
    if (c < 0) return 0;
    if (full_io(p->to[w], &c, sizeof c, true)) {
        q->again[q->nagain++] = c; /* not given: still to do */
        return -1;
    }
    p->cell[w] = c;
    return 0;
}

/* Worker w did not answer for its cell: note why, hand the cell out once
 * more (a worker killed once may have been unlucky), and put a new worker
 * in its place. */
static void lost(pool *p, int w, queue *q, exp_cell *cells) {
    int c = p->cell[w], status;
    end_one(p, w, &status);
    if (c >= 0) {
        death_note(status, cells[c].r.note, sizeof cells[c].r.note);
        bool again = ++q->lost[c] < 2 && q->nagain < MAX_JOBS;
        if (again) q->again[q->nagain++] = c;
        fprintf(stderr, "deltasim: %s %s P=%d: %s%s\n", cells[c].scene_name,
                exp_cell_name(&cells[c]), cells[c].procs, cells[c].r.note,
                again ? "; running it once more" : "");
    }
    /* each cell can cost two workers at the most: more deaths than that
     * are workers that die as they start, and the pool gives up on them */
    if (++q->restarts > 2 * q->n) return;
    if (start_one(p, w)) {
        p->pid[w] = 0;
        fprintf(stderr, "deltasim: cannot start a worker: %s\n", strerror(errno));
    }
}

/* Run the cells with the pool's workers; how many were answered. */
static int drive(pool *p, exp_cell *cells, queue *q, const char *label, bool quiet) {
    int done = 0;
    for (int w = 0; w < p->n; w++)
        if (p->pid[w] > 0) feed(p, w, q);
    for (;;) {
        struct pollfd pf[MAX_JOBS];
        int any = 0;
        for (int w = 0; w < p->n; w++) {
            bool busy = p->pid[w] > 0 && p->cell[w] >= 0;
            pf[w] = (struct pollfd){.fd = busy ? p->from[w] : -1, .events = POLLIN};
            any |= busy;
        }
        if (!any) break; /* everything answered, or no worker left */
        if (poll(pf, (nfds_t)p->n, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int w = 0; w < p->n; w++) {
            if (pf[w].fd < 0 || !(pf[w].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            answer a;
            if (full_io(p->from[w], &a, sizeof a, false) || a.index != p->cell[w]) {
                lost(p, w, q, cells);
            } else {
                cells[a.index].r = a.r;
                p->cell[w] = -1;
                done++;
                if (!quiet) progress(label, &cells[a.index], done, q->n);
            }
            while (p->pid[w] > 0 && p->cell[w] < 0 && (q->nagain || q->next < q->n))
                if (feed(p, w, q)) lost(p, w, q, cells);
        }
    }
    return done;
}

/* Run every cell (see experiments.h). */
int exp_run_cells(exp_cell *cells, int n, const machine_config *mc, int jobs, const char *label,
                  bool quiet) {
    if (jobs > n) jobs = n;
    if (jobs > MAX_JOBS) jobs = MAX_JOBS;
    int failed = 0;
    if (jobs <= 1) {
        for (int i = 0; i < n; i++) {
            run_one(&cells[i], mc, &cells[i].r);
            failed |= cells[i].r.status != 0;
            if (!quiet) progress(label, &cells[i], i + 1, n);
        }
        return failed ? -1 : 0;
    }
    /* a cell no worker answers for stays failed, with the reason its
     * worker died, or this one */
    for (int i = 0; i < n; i++) {
        memset(&cells[i].r, 0, sizeof cells[i].r);
        cells[i].r.status = COMP_FAILED;
        snprintf(cells[i].r.note, sizeof cells[i].r.note, "not run: no worker could start");
    }
    unsigned char *lost_count = calloc((size_t)n, 1);
    if (!lost_count) {
        fprintf(stderr, "deltasim: out of host memory for the workers\n");
        return -1;
    }
    fflush(NULL);
    /* a worker that dies must not kill the parent writing to it */
    struct sigaction ignore = {.sa_handler = SIG_IGN}, old;
    sigaction(SIGPIPE, &ignore, &old);
    static pool p; /* the signal cleanup reads it */
    p = (pool){.cells = cells, .mc = mc};
    io_cleanup_push(&p.stop_all, kill_workers, &p);
    for (int w = 0; w < jobs; w++, p.n++)
        if (start_one(&p, w)) break;
    if (p.n == 0) fprintf(stderr, "deltasim: cannot start a worker: %s\n", strerror(errno));
    queue q = {.n = n, .lost = lost_count};
    drive(&p, cells, &q, label, quiet);
    for (int w = 0; w < p.n; w++) {
        int status;
        if (p.pid[w] > 0) end_one(&p, w, &status);
    }
    io_cleanup_pop(&p.stop_all);
    sigaction(SIGPIPE, &old, NULL);
    free(lost_count);
    for (int i = 0; i < n; i++) failed |= cells[i].r.status != 0;
    return failed ? -1 : 0;
}

/* Triangles per second of a cell that ran and fits. */
double exp_cell_rate(const exp_cell *c) {
    if (c->r.status || !c->r.fits || c->r.frame_ps <= 0) return 0.0;
    return (double)c->r.ntris / exp_seconds(c->r.frame_ps);
}
