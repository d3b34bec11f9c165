/* table2.c: the paper's Table 2 as an experiment (table2.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/atomic.h"
#include "cli/cli.h"
#include "cli/table2.h"

const char *const t2_scenes[T2_NSCENES] = {"teapot", "tree"};
const char *const t2_schemes[T2_NSCHEMES] = {"dpfl", "dpfsl", "dpf", "dpfs"};

static const char *const scene_titles[T2_NSCENES] = {"Teapot", "Tree"};
static const char *const scheme_titles[T2_NSCHEMES] = {"DPFL", "DPFSL", "DPF", "DPFS"};

/* The cell of scene si, scheme ki, processor index pi. */
cli_cell *t2_cell(t2_run *t, int si, int ki, int pi) {
    return &t->cells[(si * T2_NSCHEMES + ki) * PAPER_NPROCS + pi];
}

/* Build the scenes and run every cell (table2.h). */
int t2_execute(t2_run *t, const machine_config *mc, int jobs, char *err,
               size_t errlen) {
    memset(t, 0, sizeof *t);
    for (int si = 0; si < T2_NSCENES; si++) {
        scene_options so = {.source = t2_scenes[si], .ground = -1};
        if (scene_load(&so, &t->scenes[si], err, errlen)) {
            t2_free(t);
            return -1;
        }
    }
    for (int si = 0; si < T2_NSCENES; si++)
        for (int ki = 0; ki < T2_NSCHEMES; ki++)
            for (int pi = 0; pi < PAPER_NPROCS; pi++) {
                cli_cell *c = t2_cell(t, si, ki, pi);
                c->s = &t->scenes[si];
                c->scene_name = t2_scenes[si];
                c->scheme = t2_schemes[ki];
                c->procs = paper_procs[pi];
            }
    if (cli_run_cells(t->cells, T2_NCELLS, mc, jobs, "table2 ", false)) {
        for (int i = 0; i < T2_NCELLS; i++)
            if (t->cells[i].status) {
                snprintf(err, errlen, "%s %s P=%d: %s", t->cells[i].scene_name,
                         t->cells[i].scheme, t->cells[i].procs, t->cells[i].note);
                break;
            }
        return -1;
    }
    return 0;
}

/* Free the scenes. */
void t2_free(t2_run *t) {
    for (int si = 0; si < T2_NSCENES; si++) scene_free(&t->scenes[si]);
}

/* Rate of a cell in thousands of triangles/s as text, "-" if it does not
 * fit. */
static void rate_text(const cli_cell *c, char *buf, size_t len) {
    if (!c->fits) snprintf(buf, len, "-");
    else snprintf(buf, len, "%.0fK", cli_cell_rate(c) / 1e3);
}

/* Teapot error statistics over the cells the paper gives. */
static void error_stats(t2_run *t, double *mean_abs, double *max_abs, int *n) {
    double sum = 0, mx = 0;
    int k = 0;
    for (int ki = 0; ki < T2_NSCHEMES; ki++)
        for (int pi = 0; pi < PAPER_NPROCS; pi++) {
            const cli_cell *c = t2_cell(t, 0, ki, pi);
            double p = paper_rate("teapot", c->scheme, c->procs);
            if (p <= 0 || !c->fits) continue;
            double e = fabs(cli_cell_rate(c) / p - 1.0);
            sum += e;
            if (e > mx) mx = e;
            k++;
        }
    *mean_abs = k ? sum / k : 0;
    *max_abs = mx;
    *n = k;
}

/* One row of the table: a label and seven cells, as text or Markdown. */
static void row(FILE *f, bool md, const char *label, char cells[][24]) {
    fprintf(f, md ? "| %s |" : "%-14s", label);
    for (int pi = 0; pi < PAPER_NPROCS; pi++)
        fprintf(f, md ? " %s |" : "%9s", cells[pi]);
    fputc('\n', f);
}

/* The table, as text or Markdown. */
static void print_table(t2_run *t, FILE *f, bool md) {
    char cells[PAPER_NPROCS][24];
    for (int pi = 0; pi < PAPER_NPROCS; pi++) snprintf(cells[pi], 24, "%d", paper_procs[pi]);
    row(f, md, "#Procs", cells);
    if (md) {
        fputs("|---|", f);
        for (int pi = 0; pi < PAPER_NPROCS; pi++) fputs("---:|", f);
        fputc('\n', f);
    }
    for (int si = 0; si < T2_NSCENES; si++) {
        if (md) fprintf(f, "| **%s** |%s\n", scene_titles[si], "  |  |  |  |  |  |  |");
        else fprintf(f, "%s\n", scene_titles[si]);
        for (int ki = 0; ki < T2_NSCHEMES; ki++) {
            char label[48];
            bool any_paper = false;
            for (int pi = 0; pi < PAPER_NPROCS; pi++) {
                rate_text(t2_cell(t, si, ki, pi), cells[pi], 24);
                any_paper |= paper_rate(t2_scenes[si], t2_schemes[ki], paper_procs[pi]) > 0;
            }
            snprintf(label, sizeof label, "%s%s", md ? "" : "  ", scheme_titles[ki]);
            row(f, md, label, cells);
            if (!any_paper) continue;
            for (int pi = 0; pi < PAPER_NPROCS; pi++) {
                double p = paper_rate(t2_scenes[si], t2_schemes[ki], paper_procs[pi]);
                snprintf(cells[pi], 24, "%.0fK", p / 1e3);
            }
            snprintf(label, sizeof label, "%s  paper", md ? "" : "  ");
            row(f, md, label, cells);
            for (int pi = 0; pi < PAPER_NPROCS; pi++) {
                const cli_cell *c = t2_cell(t, si, ki, pi);
                double p = paper_rate(t2_scenes[si], t2_schemes[ki], paper_procs[pi]);
                if (!c->fits) snprintf(cells[pi], 24, "-");
                else snprintf(cells[pi], 24, "%+.1f%%", 100.0 * (cli_cell_rate(c) / p - 1.0));
            }
            snprintf(label, sizeof label, "%s  error", md ? "" : "  ");
            row(f, md, label, cells);
        }
    }
    double mean_abs, max_abs;
    int n;
    error_stats(t, &mean_abs, &max_abs, &n);
    fprintf(f, "%sTeapot against the paper: %d cells, mean |error| %.2f%%, "
            "max |error| %.2f%%. Rates in triangles/s; - does not fit.\n",
            md ? "\n" : "\n", n, 100.0 * mean_abs, 100.0 * max_abs);
}

/* Plain-text table (table2.h). */
void t2_print_text(t2_run *t, FILE *f) { print_table(t, f, false); }

/* Markdown table (table2.h). */
void t2_print_markdown(t2_run *t, FILE *f) { print_table(t, f, true); }

/* Print a time column: seconds at full precision, empty if it does not
 * fit. */
static void time_col(FILE *f, const cli_cell *c, sim_time ps) {
    if (c->fits) fprintf(f, ",%.17g", cli_seconds(ps));
    else fputc(',', f);
}

/* One CSV row per cell (table2.h). */
void t2_print_csv(t2_run *t, FILE *f) {
    fputs("scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits\n", f);
    for (int i = 0; i < T2_NCELLS; i++) {
        const cli_cell *c = &t->cells[i];
        fprintf(f, "%s,%s,%d,", c->scene_name, c->scheme, c->procs);
        if (c->fits) fprintf(f, "%.17g", cli_cell_rate(c));
        time_col(f, c, c->frame_ps);
        time_col(f, c, c->render_ps);
        time_col(f, c, c->compose_ps);
        fprintf(f, ",%s\n", c->fits ? "yes" : "no");
    }
}

/* Write a file atomically through print (table2.h). */
int t2_write_file(t2_run *t, const char *path, void (*print)(t2_run *, FILE *)) {
    cli_atomic out;
    char err[4400];
    if (cli_atomic_open(&out, path, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    print(t, out.f);
    if (cli_atomic_commit(&out, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}
