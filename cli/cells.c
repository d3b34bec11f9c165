/* cells.c: parallel runner of independent simulated frames (cells.h). */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cells.h"
#include "cli/cli.h"
#include "cli/run_common.h"
#include "compose/compose.h"

#define MAX_JOBS 64

/* What a worker sends back for one cell. */
typedef struct cell_out {
    int index, status;
    int rows, cols;
    bool fits;
    size_t ntris;
    sim_time frame_ps, render_ps, compose_ps, idle_ps;
    sim_time render_max_ps, compose_max_ps;
    uint64_t messages, bytes, events;
    char note[256];
} cell_out;

/* Run cell c on mc in this process and summarize it into *o. */
static void run_one(const cli_cell *c, int index, const machine_config *mc,
                    cell_out *o) {
    memset(o, 0, sizeof *o);
    o->index = index;
    int rows = c->rows, cols = c->cols;
    if (!rows && !machine_default_shape(mc, c->procs, &rows, &cols)) {
        o->status = COMP_BAD_INPUT;
        snprintf(o->note, sizeof o->note, "the machine file has no default shape "
                 "for %d processors", c->procs);
        return;
    }
    comp_config cfg = {
        .s = c->s, .mc = mc, .rows = rows, .cols = cols,
        .scheme = c->scheme, .deal = c->deal,
        .width = c->width, .height = c->height, .opt = c->opt,
    };
    comp_result r;
    char err[512] = "";
    cli_prefault_heap(cli_sim_heap_bytes(rows * cols) +
                      cli_frame_heap_bytes(c->s, c->width, c->height));
    o->status = comp_run(&cfg, &r, NULL, err, sizeof err);
    if (o->status != COMP_OK) {
        snprintf(o->note, sizeof o->note, "%.200s", err);
        return;
    }
    o->rows = rows;
    o->cols = cols;
    o->fits = r.fits;
    o->ntris = r.ntris;
    o->frame_ps = r.frame_ps;
    o->render_ps = r.render_ps;
    o->compose_ps = r.compose_ps;
    o->idle_ps = r.idle_ps;
    o->render_max_ps = r.render_max_ps;
    o->compose_max_ps = r.compose_max_ps;
    o->messages = r.messages;
    o->bytes = r.bytes;
    o->events = r.events;
    snprintf(o->note, sizeof o->note, "%s", r.does_not_fit);
    comp_result_free(&r);
}

/* Copy a worker's summary into its cell. */
static void store(cli_cell *c, const cell_out *o) {
    c->status = o->status;
    if (o->rows) {
        c->rows = o->rows;
        c->cols = o->cols;
    }
    c->fits = o->fits;
    c->ntris = o->ntris;
    c->frame_ps = o->frame_ps;
    c->render_ps = o->render_ps;
    c->compose_ps = o->compose_ps;
    c->idle_ps = o->idle_ps;
    c->render_max_ps = o->render_max_ps;
    c->compose_max_ps = o->compose_max_ps;
    c->messages = o->messages;
    c->bytes = o->bytes;
    c->events = o->events;
    memcpy(c->note, o->note, sizeof c->note);
}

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
static void worker(cli_cell *cells, const machine_config *mc, int in, int out) {
    int index;
    while (full_io(in, &index, sizeof index, false) == 0) {
        cell_out o;
        run_one(&cells[index], index, mc, &o);
        if (full_io(out, &o, sizeof o, true)) break;
    }
    _exit(0);
}

/* Print a progress line for a finished cell. */
static void progress(const char *label, const cli_cell *c, int done, int n) {
    char what[96];
    if (c->status) snprintf(what, sizeof what, "failed");
    else if (!c->fits) snprintf(what, sizeof what, "does not fit");
    else snprintf(what, sizeof what, "%.0f triangles/s", cli_cell_rate(c));
    fprintf(stderr, "%s[%d/%d] %s %s P=%d: %s\n", label ? label : "", done, n,
            c->scene_name, c->scheme, c->procs, what);
}

/* Run every cell (see cells.h). */
int cli_run_cells(cli_cell *cells, int n, const machine_config *mc, int jobs,
                  const char *label, bool quiet) {
    if (jobs > n) jobs = n;
    if (jobs > MAX_JOBS) jobs = MAX_JOBS;
    int failed = 0;
    if (jobs <= 1) {
        for (int i = 0; i < n; i++) {
            cell_out o;
            run_one(&cells[i], i, mc, &o);
            store(&cells[i], &o);
            failed |= o.status != 0;
            if (!quiet) progress(label, &cells[i], i + 1, n);
        }
        return failed ? -1 : 0;
    }
    fflush(NULL);
    pid_t pid[MAX_JOBS];
    int to[MAX_JOBS], from[MAX_JOBS], busy[MAX_JOBS];
    int next = 0, done = 0, started = 0;
    for (int w = 0; w < jobs; w++) {
        int a[2], b[2];
        if (pipe(a) || pipe(b)) {
            perror("deltasim: pipe");
            return -1;
        }
        pid[w] = fork();
        if (pid[w] < 0) {
            perror("deltasim: fork");
            return -1;
        }
        if (pid[w] == 0) {
            close(a[1]);
            close(b[0]);
            for (int k = 0; k < w; k++) {
                close(to[k]);
                close(from[k]);
            }
            worker(cells, mc, a[0], b[1]);
        }
        close(a[0]);
        close(b[1]);
        to[w] = a[1];
        from[w] = b[0];
        busy[w] = 0;
        started++;
    }
    signal(SIGPIPE, SIG_IGN);
    for (int w = 0; w < jobs && next < n; w++) {
        if (full_io(to[w], &next, sizeof next, true) == 0) {
            busy[w] = 1;
            next++;
        }
    }
    while (done < n) {
        struct pollfd pf[MAX_JOBS];
        for (int w = 0; w < jobs; w++) {
            pf[w].fd = busy[w] ? from[w] : -1;
            pf[w].events = POLLIN;
            pf[w].revents = 0;
        }
        if (poll(pf, (nfds_t)jobs, -1) < 0) {
            if (errno == EINTR) continue;
            perror("deltasim: poll");
            failed = 1;
            break;
        }
        int progressed = 0;
        for (int w = 0; w < jobs; w++) {
            if (!busy[w] || !(pf[w].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            cell_out o;
            busy[w] = 0;
            if (full_io(from[w], &o, sizeof o, false) || o.index < 0 || o.index >= n) {
                fprintf(stderr, "deltasim: a worker died\n");
                failed = 1;
                continue;
            }
            progressed = 1;
            store(&cells[o.index], &o);
            failed |= o.status != 0;
            done++;
            if (!quiet) progress(label, &cells[o.index], done, n);
            if (next < n && full_io(to[w], &next, sizeof next, true) == 0) {
                busy[w] = 1;
                next++;
            }
        }
        int any_busy = 0;
        for (int w = 0; w < jobs; w++) any_busy |= busy[w];
        if (!any_busy && !progressed && done < n) break;   /* workers lost */
        if (!any_busy && done < n && next >= n) break;
    }
    for (int w = 0; w < started; w++) {
        close(to[w]);
        close(from[w]);
    }
    for (int w = 0; w < started; w++) waitpid(pid[w], NULL, 0);
    if (done < n) failed = 1;
    return failed ? -1 : 0;
}

/* Triangles per second of a cell that ran and fits. */
double cli_cell_rate(const cli_cell *c) {
    if (c->status || !c->fits || c->frame_ps <= 0) return 0.0;
    return (double)c->ntris / cli_seconds(c->frame_ps);
}
