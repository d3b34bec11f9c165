/* figures.c: the paper's figures from simulated runs (experiments.h,
 * exp_figures).
 *
 * Figure 10 (relative speedup of both scenes under DPFL and DPFSL),
 * Figures 11 and 12 (DPFSL's Render and Compose time against P for the
 * Teapot and the Tree) as PNG and SVG through gnuplot, Figures 8/9 (the
 * two scenes rendered) as PNG and Figure 6 (what each of 4 nodes rendered
 * of the Teapot beside the composited frame) as fig6-teapot-4nodes.png.
 * The numbers come from a Table 2 run, or from the CSV a previous
 * `deltasim table2 --csv` wrote, so `make reproduce` runs every cell once.
 * Each figure's data (.dat) and gnuplot script (.gp) stay beside it: the
 * script plots the data beside it when run by hand (`gnuplot NAME.gp` in
 * the directory), and takes its outputs and data as ARGs when deltasim
 * runs it (io/gnuplot.h), so the directory's name never reaches gnuplot.
 *
 * Relative speedup, as the paper defines it: S(P) = Pmin * T(Pmin) / T(P),
 * with Pmin the smallest configuration of the table the scene fits in; the
 * ideal is S(P) = P.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "experiments/exp_int.h"
#include "io/csv.h"
#include "io/gnuplot.h"
#include "io/infile.h"
#include "io/outfile.h"
#include "observers/observers.h"
#include "render/image_io.h"
#include "render/rast.h"

/* One row of a Table 2 CSV: what the figures need. */
typedef struct fig_cell {
    bool fits;
    double frame_s, render_s, compose_s;
} fig_cell;

typedef struct fig_data {
    fig_cell c[EXP_T2_NSCENES][EXP_T2_NSCHEMES][EXP_PAPER_NPROCS];
    double triangles[EXP_T2_NSCENES]; /* each scene's, to turn the paper's rates into times */
} fig_data;

/* Index of name in list, or -1. */
static int index_of(const char *const *list, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (!strcmp(list[i], name)) return i;
    return -1;
}

/* Fill d from a finished Table 2 run. */
static void from_run(exp_t2 *t, fig_data *d) {
    for (int si = 0; si < EXP_T2_NSCENES; si++)
        for (int ki = 0; ki < EXP_T2_NSCHEMES; ki++)
            for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
                const exp_cell *c = exp_t2_cell(t, si, ki, pi);
                d->c[si][ki][pi] =
                    (fig_cell){c->r.fits, exp_seconds(c->r.frame_ps), exp_seconds(c->r.render_ps),
                               exp_seconds(c->r.compose_ps)};
                if (c->r.ntris) d->triangles[si] = (double)c->r.ntris;
            }
}

/* One CSV line (NUL-terminated, no newline) into d: a cell of Table 2,
 * given once, "yes" with its four numbers (a positive rate and frame) or
 * "no" with none. 0, or -1 with what is wrong, naming the value, in why. */
static int csv_line(char *line, fig_data *d, bool seen[][EXP_T2_NSCHEMES][EXP_PAPER_NPROCS],
                    char *why, size_t whylen) {
    static const char *const number_names[4] = {"tri_per_s", "frame_s", "render_s", "compose_s"};
    char *f[32];
    int n = io_csv_split(line, f, 32);
    if (n < 0) {
        snprintf(why, whylen, "a quote left open, or more than 32 fields");
        return -1;
    }
    if (n < 8) {
        snprintf(why, whylen,
                 "%d fields, expected scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits",
                 n);
        return -1;
    }
    int si = index_of(exp_t2_scenes, EXP_T2_NSCENES, f[0]);
    int ki = index_of(exp_t2_schemes, EXP_T2_NSCHEMES, f[1]);
    int pi = -1;
    for (int i = 0; i < EXP_PAPER_NPROCS; i++) {
        char procs[16];
        snprintf(procs, sizeof procs, "%d", exp_paper_procs[i]);
        if (!strcmp(f[2], procs)) pi = i;
    }
    if (si < 0 || ki < 0 || pi < 0) {
        snprintf(why, whylen, "'%.40s,%.40s,%.40s': not a cell of Table 2", f[0], f[1], f[2]);
        return -1;
    }
    if (seen[si][ki][pi]) {
        snprintf(why, whylen, "%s %s P=%s: the cell given twice", f[0], f[1], f[2]);
        return -1;
    }
    bool fits = !strcmp(f[7], "yes");
    if (!fits && strcmp(f[7], "no")) {
        snprintf(why, whylen, "fits '%.40s': expected yes or no", f[7]);
        return -1;
    }
    double v[4] = {0};
    for (int k = 0; k < 4; k++) {
        if (!fits && *f[3 + k]) {
            snprintf(why, whylen, "%s '%.40s': a cell that does not fit has no numbers",
                     number_names[k], f[3 + k]);
            return -1;
        }
        if (fits && (io_csv_read_number(f[3 + k], &v[k]) || (k < 2 && v[k] <= 0))) {
            snprintf(why, whylen, "%s '%.40s': expected a finite number %s", number_names[k],
                     f[3 + k], k < 2 ? "above 0 (the cell fits)" : "of 0 or more");
            return -1;
        }
    }
    d->c[si][ki][pi] = (fig_cell){fits, v[1], v[2], v[3]};
    if (fits) d->triangles[si] = round(v[0] * v[1]); /* the rate is the count over the frame */
    seen[si][ki][pi] = true;
    return 0;
}

/* Read a `table2 --csv` file into d. 0, or -1 with err naming the file
 * and line. */
static int from_csv(const char *path, fig_data *d, char *err, size_t errlen) {
    char *text;
    size_t len;
    if (io_read_file(path, "a table2 CSV", EXP_INI_MAX_BYTES, true, &text, &len, err, errlen))
        return -1;
    memset(d, 0, sizeof *d);
    static bool seen[EXP_T2_NSCENES][EXP_T2_NSCHEMES][EXP_PAPER_NPROCS];
    memset(seen, 0, sizeof seen);
    static const char header[] = "scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits";
    int lineno = 0, rows = 0, rc = 0, lines;
    char *cursor = text, *line;
    while (!rc && (line = io_csv_next(&cursor, &lines))) {
        int at = lineno + 1; /* the record's first line, for messages */
        lineno += lines;
        char why[256];
        if (at == 1 && strncmp(line, header, sizeof header - 1)) {
            snprintf(err, errlen, "%s:1: expected the header of `deltasim table2 --csv`", path);
            rc = -1;
        } else if (at > 1 && *line && csv_line(line, d, seen, why, sizeof why)) {
            snprintf(err, errlen, "%s:%d: %s", path, at, why);
            rc = -1;
        } else if (at > 1 && *line) {
            rows++;
        }
    }
    free(text);
    if (!rc && rows != EXP_T2_NCELLS) {
        snprintf(err, errlen, "%s: %d cells, expected %d", path, rows, EXP_T2_NCELLS);
        rc = -1;
    }
    return rc;
}

/* A figure: its base name, and the lines of its script between the common
 * head and the plot's outputs. */
typedef struct figure {
    char base[64];
    const char *settings; /* title, axes, key */
    char plot[2048];      /* the plot command, data named `data` */
} figure;

/* The script of figure g: by hand it writes BASE.png and BASE.svg from
 * BASE.dat beside it; run by deltasim, its outputs and data are ARG1-3. */
static void script(FILE *f, void *arg) {
    const figure *g = arg;
    fprintf(f,
            "# %s (deltasim figures): `gnuplot %s.gp` redraws it from %s.dat\n"
            "png = ARGC >= 1 ? ARG1 : '%s.png'\n"
            "svg = ARGC >= 2 ? ARG2 : '%s.svg'\n"
            "data = ARGC >= 3 ? ARG3 : '%s.dat'\n"
            "%s"
            "set datafile missing '?'\n"
            "set terminal pngcairo size 900,600 font 'sans,11'\n"
            "set output png\n%s\n"
            "set terminal svg size 900,600 font 'sans,11'\n"
            "set output svg\nreplot\nset output\n",
            g->base, g->base, g->base, g->base, g->base, g->base, g->settings, g->plot);
}

/* Write text through print into dir/name as an output file. 0 or -1. */
static int write_file(const char *dir, const char *name, void (*print)(FILE *f, void *arg),
                      void *arg, char *err, size_t errlen) {
    char path[4200];
    if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) {
        snprintf(err, errlen, "%.64s...: a name too long", dir);
        return -1;
    }
    io_out o;
    if (io_out_open(&o, path, err, errlen)) return -1;
    print(o.f, arg);
    return io_out_commit(&o, err, errlen);
}

/* Draw figure g from dir/BASE.dat into dir/BASE.png and .svg, and keep its
 * script as dir/BASE.gp. 0 or -1. */
static int draw(const char *dir, const figure *g, char *err, size_t errlen) {
    char name[96], png[4200], svg[4200], dat[4200];
    snprintf(name, sizeof name, "%s.gp", g->base);
    if (write_file(dir, name, script, (void *)g, err, errlen)) return -1;
    snprintf(png, sizeof png, "%s/%s.png", dir, g->base);
    snprintf(svg, sizeof svg, "%s/%s.svg", dir, g->base);
    snprintf(dat, sizeof dat, "%s/%s.dat", dir, g->base);
    const char *outs[2] = {png, svg}, *texts[1] = {dat};
    return io_gnuplot(script, (void *)g, outs, 2, texts, 1, g->base, err, errlen);
}

/* The Okabe-Ito palette (Okabe and Ito, "Color Universal Design", 2002):
 * told apart with every common colour-vision deficiency, and on white. */
#define FIG_BLUE       "'#0072B2'"
#define FIG_VERMILLION "'#D55E00'"
#define FIG_GREEN      "'#009E73'"
#define FIG_PURPLE     "'#CC79A7'"

/* Figure 10's series: scene, scheme index in exp_t2_schemes order (DPFL,
 * DPFSL first), title, colour and point type. */
static const struct speedup_series {
    int si, ki;
    const char *title, *colour;
    int point;
} speedup_series[4] = {{0, 0, "Teapot DPFL", FIG_BLUE, 4},
                       {0, 1, "Teapot DPFSL", FIG_VERMILLION, 6},
                       {1, 0, "Tree DPFL", FIG_GREEN, 8},
                       {1, 1, "Tree DPFSL", FIG_PURPLE, 12}};

/* S(P) = Pmin T(Pmin) / T(P) of a series from its times (T[pi], 0 where
 * the scene does not fit) into S (0 where none). */
static void speedups(const double *T, double *S) {
    int base = -1;
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
        if (base < 0 && T[pi] > 0) base = pi;
        S[pi] = base >= 0 && T[pi] > 0 ? exp_paper_procs[base] * T[base] / T[pi] : 0;
    }
}

/* Figure 10's data: S(P) per series, simulated and the paper's (from
 * Table 2's rates: T = triangles / rate), '?' where a scene does not fit. */
static void speedup_data(FILE *f, void *arg) {
    const fig_data *d = arg;
    fputs("# relative speedup S(P) = Pmin T(Pmin) / T(P), Pmin the smallest P the scene fits;\n"
          "# columns: P, then simulated teapot-dpfl teapot-dpfsl tree-dpfl tree-dpfsl, then the\n"
          "# paper's (Table 2) in the same order (? = does not fit)\n",
          f);
    double S[8][EXP_PAPER_NPROCS];
    for (int k = 0; k < 4; k++) {
        const struct speedup_series *q = &speedup_series[k];
        double sim[EXP_PAPER_NPROCS], paper[EXP_PAPER_NPROCS];
        for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
            const fig_cell *c = &d->c[q->si][q->ki][pi];
            sim[pi] = c->fits ? c->frame_s : 0;
            double rate =
                exp_paper_rate(exp_t2_scenes[q->si], exp_t2_schemes[q->ki], exp_paper_procs[pi]);
            paper[pi] = rate > 0 ? 1 / rate : 0; /* times up to the count, which cancels */
        }
        speedups(sim, S[k]);
        speedups(paper, S[4 + k]);
    }
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
        fprintf(f, "%d", exp_paper_procs[pi]);
        for (int k = 0; k < 8; k++) {
            if (S[k][pi] > 0) fprintf(f, " %.6g", S[k][pi]);
            else fputs(" ?", f);
        }
        fputc('\n', f);
    }
}

/* Figure 10: relative speedup, the simulation's lines and the paper's
 * points. 0 or -1. */
static int figure10(const char *dir, const fig_data *d, char *err, size_t errlen) {
    if (write_file(dir, "fig10-speedup.dat", speedup_data, (void *)d, err, errlen)) return -1;
    figure g = {.base = "fig10-speedup",
                .settings = "set title 'Relative speedup S(P) = Pmin T(Pmin) / T(P): lines the "
                            "simulated Delta, open points the paper (Table 2)'\n"
                            "set xlabel 'processors'\nset ylabel 'relative speedup'\n"
                            "set logscale xy 2\nset xrange [6:640]\nset yrange [6:640]\n"
                            "set key top left\nset grid\n"};
    size_t at = (size_t)snprintf(g.plot, sizeof g.plot,
                                 "plot x title 'ideal' with lines dt 2 lc rgb 'gray40'");
    for (int k = 0; k < 4 && at < sizeof g.plot; k++) {
        const struct speedup_series *q = &speedup_series[k];
        at += (size_t)snprintf(g.plot + at, sizeof g.plot - at,
                               ", \\\n  data using 1:%d title '%s' with linespoints lw 2 dt %d "
                               "pt %d lc rgb %s, \\\n  data using 1:%d title '%s (paper)' "
                               "with points pt %d ps 1.6 lc rgb %s",
                               2 + k, q->title, 1 + k, q->point + 1, q->colour, 6 + k, q->title,
                               q->point, q->colour);
    }
    return draw(dir, &g, err, errlen);
}

/* Figures 11 and 12's data: DPFSL's breakdown of one scene. */
typedef struct breakdown_arg {
    const fig_data *d;
    int si;
} breakdown_arg;

/* The breakdown in milliseconds, and the paper's frame from its rate. */
static void breakdown_data(FILE *f, void *arg) {
    const breakdown_arg *b = arg;
    fputs("# DPFSL, the slowest node (the one whose frame ends last), milliseconds:\n"
          "# P render compose frame paper-frame (the paper's: triangles / Table 2's rate)\n",
          f);
    int ki = index_of(exp_t2_schemes, EXP_T2_NSCHEMES, "dpfsl");
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
        const fig_cell *c = &b->d->c[b->si][ki][pi];
        if (c->fits)
            fprintf(f, "%d %.9g %.9g %.9g", exp_paper_procs[pi], 1e3 * c->render_s,
                    1e3 * c->compose_s, 1e3 * c->frame_s);
        else fprintf(f, "%d ? ? ?", exp_paper_procs[pi]);
        double rate = exp_paper_rate(exp_t2_scenes[b->si], "dpfsl", exp_paper_procs[pi]);
        if (rate > 0 && b->d->triangles[b->si] > 0)
            fprintf(f, " %.9g\n", 1e3 * b->d->triangles[b->si] / rate);
        else fputs(" ?\n", f);
    }
}

/* Figures 11 and 12: DPFSL's time breakdown for scene si. 0 or -1. */
static int breakdown(const char *dir, const fig_data *d, int si, int number, char *err,
                     size_t errlen) {
    static const char *const names[EXP_T2_NSCENES] = {"Teapot", "Tree"};
    char settings[1024];
    snprintf(settings, sizeof settings,
             "set title \"Time breakdown of the slowest node, %s scene, DPFSL (simulated "
             "Delta)\\nframe = that node's Render + Compose; open circles: the paper's frame "
             "(Table 2)\"\n"
             "set xlabel 'processors'\nset ylabel 'milliseconds'\n"
             "set logscale x 2\nset logscale y 10\nset format y '%%g'\n"
             "set xrange [6:640]\nset key top right\nset grid\n",
             names[si]);
    figure g = {.settings = settings};
    snprintf(g.base, sizeof g.base, "fig%d-%s-breakdown", number, exp_t2_scenes[si]);
    char name[96];
    snprintf(name, sizeof name, "%s.dat", g.base);
    breakdown_arg b = {d, si};
    if (write_file(dir, name, breakdown_data, &b, err, errlen)) return -1;
    snprintf(g.plot, sizeof g.plot,
             "plot data using 1:2 title 'Render' with linespoints lw 2 pt 5 lc rgb " FIG_BLUE
             ", \\\n  data using 1:3 title 'Compose' with linespoints lw 2 dt 4 pt 7 lc "
             "rgb " FIG_VERMILLION
             ", \\\n  data using 1:4 title 'frame' with lines lw 2 dt 2 lc rgb 'gray30', \\\n"
             "  data using 1:5 title 'frame (paper)' with points pt 6 ps 1.6 lc rgb 'black'");
    return draw(dir, &g, err, errlen);
}

/* Figures 8/9: a serial render of scene si to dir/name. 0 or -1. */
static int render_scene(const char *dir, int si, const char *name, char *err, size_t errlen) {
    scene s;
    scene_options so = {.source = exp_t2_scenes[si], .ground = -1};
    if (scene_load(&so, &s, err, errlen)) return -1;
    int rc = -1;
    rast_ctx *ctx = rast_prepare(&s, 0, 0, err, errlen);
    rast_frame fr;
    if (ctx && !rast_frame_init(&fr, rast_ctx_width(ctx), rast_ctx_height(ctx))) {
        rast_counts cnt = {0};
        rast_target t = {.frame = &fr};
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        if (rast_draw(ctx, NULL, s.ntris, &t, &cnt))
            snprintf(err, errlen, "%s: rasterization failed", path);
        else if (!img_write_png(path, &fr, s.background, err, errlen)) rc = 0;
        rast_frame_free(&fr);
    } else if (ctx) {
        snprintf(err, errlen, "out of memory for a frame");
    }
    rast_ctx_free(ctx);
    scene_free(&s);
    return rc;
}

/* Figure 6: the Teapot on 2 x 2 nodes under DPFSL, each node's sub-image
 * beside the composited frame. 0 or -1. */
static int figure6(const char *dir, const machine_config *mc, char *err, size_t errlen) {
    scene s;
    scene_options so = {.source = "teapot", .ground = -1};
    if (scene_load(&so, &s, err, errlen)) return -1;
    char path[4200];
    snprintf(path, sizeof path, "%s/fig6-teapot-4nodes.png", dir);
    int rc = obs_mosaic_run_write(&s, mc, "dpfsl", 2, 2, 0, path, err, errlen);
    scene_free(&s);
    return rc;
}

/* See experiments.h. */
int exp_figures(const char *outdir, const char *table, const machine_config *mc, int jobs,
                char *err, size_t errlen) {
    if (strlen(outdir) > 4000) { /* every path below is outdir and a short name */
        snprintf(err, errlen, "--outdir '%.64s...': a name too long", outdir);
        return -2;
    }
    if (mkdir(outdir, 0777) && errno != EEXIST) {
        snprintf(err, errlen, "%s: cannot create: %s", outdir, strerror(errno));
        return -1;
    }
    static fig_data d;
    if (table) {
        if (from_csv(table, &d, err, errlen)) return -2; /* the user's input */
    } else {
        static exp_t2 t;
        if (exp_t2_run(&t, mc, jobs, err, errlen)) return -1;
        from_run(&t, &d);
        exp_t2_free(&t);
    }
    if (figure10(outdir, &d, err, errlen) || breakdown(outdir, &d, 0, 11, err, errlen) ||
        breakdown(outdir, &d, 1, 12, err, errlen) ||
        render_scene(outdir, 0, "fig8-teapot.png", err, errlen) ||
        render_scene(outdir, 1, "fig9-tree.png", err, errlen) || figure6(outdir, mc, err, errlen))
        return -1;
    return 0;
}
