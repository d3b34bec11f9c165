/* cmd_sweep.c: `deltasim sweep`: a grid of simulated frames, schemes x
 * processor counts, each cell in its own child process (fork), a few at a
 * time.
 *
 *   deltasim sweep SCENE [scene options] --schemes a,b --procs 8,16,...
 *                  [--machine F] [--csv F] [--jobs N] [frame options]
 *
 * Results come out in a fixed order (schemes as given, then processor
 * counts as given) whatever order the cells finish in; a progress line per
 * finished cell goes to stderr. The CSV is written to a temporary name and
 * renamed; without --csv a table goes to stdout.
 */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/run_common.h"

#define MAX_LIST 64

/* One cell's outcome, passed from the child through a pipe. */
typedef struct cell {
    int scheme;              /* index into the scheme list */
    int procs, rows, cols;
    int status;              /* COMP_OK, COMP_BAD_INPUT, COMP_FAILED */
    int fits;
    double tri_per_s, frame_s, render_s, compose_s, idle_s, wall_s;
    unsigned long long messages, bytes;
    char err[512];
} cell;

/* Print the usage lines to f. */
static void usage(FILE *f) {
    fprintf(f, "usage: deltasim sweep SCENE [scene options] --schemes a,b --procs 8,16,...\n"
               "                      [--machine F] [--csv F] [--jobs N]\n"
               "  scene options: %s\n  frame options: %s\n",
            cli_scene_usage, cli_frame_usage);
}

/* Split a comma list into at most MAX_LIST items (s is modified). Returns
 * the count, or -1 for an empty item or too many. */
static int split(char *s, char **items) {
    int n = 0;
    for (char *tok = s;; ) {
        char *comma = strchr(tok, ',');
        if (comma) *comma = '\0';
        if (!*tok || n == MAX_LIST) return -1;
        items[n++] = tok;
        if (!comma) break;
        tok = comma + 1;
    }
    return n;
}

/* Run one cell in this (child) process. */
static void run_cell(const scene *s, const machine_config *mc, const cli_frame_opts *fo,
                     const char *scheme, int deal, cell *c) {
    comp_config cc = {.s = s, .mc = mc, .rows = c->rows, .cols = c->cols, .scheme = scheme,
                      .deal = deal, .opt = fo->opt};
    cli_frame_size(fo, s, &cc.width, &cc.height);
    comp_result r;
    double t0 = cli_host_seconds();
    c->status = comp_run(&cc, &r, NULL, c->err, sizeof c->err);
    c->wall_s = cli_host_seconds() - t0;
    if (c->status != COMP_OK) return;
    c->frame_s = (double)r.frame_ps / 1e12;
    c->tri_per_s = r.frame_ps ? (double)r.ntris / c->frame_s : 0;
    c->render_s = (double)r.render_ps / 1e12;
    c->compose_s = (double)r.compose_ps / 1e12;
    c->idle_s = (double)r.idle_ps / 1e12;
    c->messages = r.messages;
    c->bytes = r.bytes;
    c->fits = r.fits;
    comp_result_free(&r);
}

/* Write the CSV to path atomically; 0 or -1 (message printed). */
static int write_csv(const char *path, const char *scene_name, char **schemes,
                     const cell *cells, int ncells) {
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        cli_error("sweep: %s: %s", path, strerror(errno));
        return -1;
    }
    fprintf(f, "scene,scheme,procs,mesh,tri_per_s,frame_s,render_s,compose_s,idle_s,"
               "messages,bytes,fits\n");
    for (int i = 0; i < ncells; i++) {
        const cell *c = &cells[i];
        fprintf(f, "%s,%s,%d,%dx%d,%.17g,%.17g,%.17g,%.17g,%.17g,%llu,%llu,%s\n", scene_name,
                schemes[c->scheme], c->procs, c->rows, c->cols, c->tri_per_s, c->frame_s,
                c->render_s, c->compose_s, c->idle_s, c->messages, c->bytes,
                c->fits ? "true" : "false");
    }
    if (fclose(f) || rename(tmp, path)) {
        cli_error("sweep: %s: %s", path, strerror(errno));
        unlink(tmp);
        return -1;
    }
    return 0;
}

/* Run `deltasim sweep`; exit status per cli.h. */
int cmd_sweep(int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    char *schemes_arg = NULL, *procs_arg = NULL;
    const char *csv = NULL;
    int jobs = 2;
    for (int i = 1; i < argc;) {
        const char *a = argv[i];
        int r = cli_scene_option(&so, argc, argv, &i);
        if (r == 0) r = cli_frame_option(&fo, argc, argv, &i);
        if (r < 0) return CLI_USAGE;
        if (r > 0) continue;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "--schemes") || !strcmp(a, "--procs") || !strcmp(a, "--csv") ||
                   !strcmp(a, "--jobs")) {
            if (i + 1 >= argc) {
                cli_error("sweep: %s: expected a value", a);
                return CLI_USAGE;
            }
            char *v = argv[++i];
            if (!strcmp(a, "--schemes")) schemes_arg = v;
            else if (!strcmp(a, "--procs")) procs_arg = v;
            else if (!strcmp(a, "--csv")) csv = v;
            else {
                char *end;
                long j = strtol(v, &end, 10);
                if (!*v || *end || j < 1 || j > 256) {
                    cli_error("sweep: --jobs '%s': expected a whole number 1..256", v);
                    return CLI_USAGE;
                }
                jobs = (int)j;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            cli_error("sweep: unknown option '%s'", a);
            usage(stderr);
            return CLI_USAGE;
        } else if (so.source) {
            cli_error("sweep: expected one SCENE, found '%s' after '%s'", a, so.source);
            return CLI_USAGE;
        } else {
            so.source = a;
        }
        i++;
    }
    if (!so.source || !schemes_arg || !procs_arg) {
        cli_error("sweep: expected a SCENE, --schemes a,b and --procs P1,P2,...");
        usage(stderr);
        return CLI_USAGE;
    }
    char *schemes[MAX_LIST], *plist[MAX_LIST];
    int ns = split(schemes_arg, schemes), np = split(procs_arg, plist);
    if (ns < 0 || np < 0) {
        cli_error("sweep: --schemes and --procs take 1..%d comma-separated items", MAX_LIST);
        return CLI_USAGE;
    }
    char err[4096];
    machine_config mc;
    if (machine_config_find(fo.machine, &mc, err, sizeof err)) {
        cli_error("%s", err);
        return CLI_USAGE;
    }
    int ncells = ns * np;
    cell *cells = calloc((size_t)ncells, sizeof *cells);
    if (!cells) {
        cli_error("sweep: out of memory");
        return CLI_INTERNAL;
    }
    /* check every cell before running any */
    for (int si = 0; si < ns; si++)
        for (int pi = 0; pi < np; pi++) {
            cell *c = &cells[si * np + pi];
            char *end;
            long p = strtol(plist[pi], &end, 10);
            if (!*plist[pi] || *end || p < 1 || p > INT_MAX) {
                cli_error("sweep: --procs item '%s': expected a whole number of 1 or more",
                          plist[pi]);
                free(cells);
                return CLI_USAGE;
            }
            c->scheme = si;
            c->procs = (int)p;
            if (machine_choose_shape(&mc, c->procs, NULL, &c->rows, &c->cols, err, sizeof err) ||
                !comp_scheme_accepts(schemes[si], c->rows, c->cols, err, sizeof err)) {
                cli_error("sweep: %s", err);
                free(cells);
                return CLI_USAGE;
            }
        }
    scene s;
    if (scene_load(&so, &s, err, sizeof err)) {
        cli_error("%s", err);
        free(cells);
        return CLI_USAGE;
    }
    int deal = scene_deal_granularity(&so);
    fflush(NULL);

    /* a child per cell, at most `jobs` at a time */
    pid_t *pids = calloc((size_t)ncells, sizeof *pids);
    int *fds = calloc((size_t)ncells, sizeof *fds);
    int next = 0, running = 0, done = 0, failed = 0;
    if (!pids || !fds) {
        cli_error("sweep: out of memory");
        return CLI_INTERNAL;
    }
    while (done < ncells) {
        while (running < jobs && next < ncells) {
            int pfd[2];
            if (pipe(pfd)) {
                cli_error("sweep: pipe: %s", strerror(errno));
                return CLI_INTERNAL;
            }
            pid_t pid = fork();
            if (pid < 0) {
                cli_error("sweep: fork: %s", strerror(errno));
                return CLI_INTERNAL;
            }
            if (pid == 0) {
                close(pfd[0]);
                cell *c = &cells[next];
                run_cell(&s, &mc, &fo, schemes[c->scheme], deal, c);
                const char *p = (const char *)c;
                size_t left = sizeof *c;
                while (left) {
                    ssize_t w = write(pfd[1], p, left);
                    if (w <= 0) _exit(3);
                    p += w;
                    left -= (size_t)w;
                }
                _exit(0);
            }
            close(pfd[1]);
            pids[next] = pid;
            fds[next] = pfd[0];
            next++;
            running++;
        }
        int wst;
        pid_t pid = wait(&wst);
        if (pid < 0) {
            cli_error("sweep: wait: %s", strerror(errno));
            return CLI_INTERNAL;
        }
        int k;
        for (k = 0; k < next && pids[k] != pid; k++) {}
        if (k == next) continue;
        running--;
        done++;
        cell got;
        size_t have = 0;
        char *p = (char *)&got;
        ssize_t n;
        while (have < sizeof got && (n = read(fds[k], p + have, sizeof got - have)) > 0)
            have += (size_t)n;
        close(fds[k]);
        cell *c = &cells[k];
        if (have != sizeof got || !WIFEXITED(wst) || WEXITSTATUS(wst) != 0) {
            snprintf(c->err, sizeof c->err, "the child process died (status %d)", wst);
            c->status = COMP_FAILED;
        } else {
            *c = got;
        }
        if (c->status != COMP_OK) {
            failed++;
            fprintf(stderr, "sweep: [%d/%d] %s P=%d: failed: %s\n", done, ncells,
                    schemes[c->scheme], c->procs, c->err);
        } else {
            fprintf(stderr, "sweep: [%d/%d] %s P=%d (%dx%d): %.0f triangles/s%s, host %.2f s\n",
                    done, ncells, schemes[c->scheme], c->procs, c->rows, c->cols,
                    c->tri_per_s, c->fits ? "" : " (does not fit)", c->wall_s);
        }
    }
    free(pids);
    free(fds);
    int rc = CLI_OK;
    if (failed) {
        cli_error("sweep: %d of %d cells failed; no results written", failed, ncells);
        rc = CLI_INTERNAL;
    } else if (csv) {
        if (write_csv(csv, s.name, schemes, cells, ncells)) rc = CLI_INTERNAL;
    } else {
        printf("%-8s %6s %7s %14s %12s %12s %12s %12s %9s %12s %5s\n", "scheme", "procs", "mesh",
               "tri_per_s", "frame_s", "render_s", "compose_s", "idle_s", "messages", "bytes",
               "fits");
        for (int i = 0; i < ncells; i++) {
            const cell *c = &cells[i];
            char mesh[24];
            snprintf(mesh, sizeof mesh, "%dx%d", c->rows, c->cols);
            printf("%-8s %6d %7s %14.0f %12.6f %12.6f %12.6f %12.6f %9llu %12llu %5s\n",
                   schemes[c->scheme], c->procs, mesh, c->tri_per_s, c->frame_s, c->render_s,
                   c->compose_s, c->idle_s, c->messages, c->bytes, c->fits ? "yes" : "no");
        }
    }
    free(cells);
    scene_free(&s);
    return rc;
}
