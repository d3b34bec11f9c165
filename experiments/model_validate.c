/* model_validate.c: the performance model against the simulator over a
 * grid of scenes x processor counts x machines, every registered scheme
 * (model.h, docs/model.md, "Validation").
 *
 * For every cell the simulator runs every scheme that accepts the shape;
 * the model's frame is compared with each simulated frame, and its
 * choice (exp_model_auto) with the simulator's fastest scheme: right when
 * the chosen scheme's simulated frame is within 3% of the fastest's.
 */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/experiments.h"
#include "experiments/model.h"
#include "io/gnuplot.h"
#include "io/outfile.h"

#define V_MAX_SCHEMES 16
#define V_TOL         0.10 /* the frame error a cell may have            */
#define V_AUTO_TOL    0.03 /* auto is right within this of the fastest   */

/* The grid's scenes (docs/scenes.md: sizes of 100K-500K triangles where
 * the generator has one) and machines. */
typedef struct vscene {
    const char *name;
    int size;
} vscene;
static const vscene full_scenes[] = {{"teapot", 0}, {"tree", 0},  {"tetra", 9},
                                     {"mount", 8},  {"balls", 3}, {"gears", 8}};
static const vscene quick_scenes[] = {{"teapot", 20}, {"tree", 6}};
static const int full_procs[] = {8, 16, 32, 64, 128, 256, 512};
static const int quick_procs[] = {8, 64};

typedef struct vmachine {
    const char *label, *file, *set_key, *set_value;
} vmachine;
/* the third: the Delta with links 4x slower (25 MB/s / 4) */
static const vmachine machines[] = {
    {"delta", "delta.ini", NULL, NULL},
    {"paragon", "paragon.ini", NULL, NULL},
    {"delta-slow-links", "delta.ini", "network.channel_bandwidth", "6250000"}};

/* One (scene, machine, procs) cell: every scheme's model and simulation. */
typedef struct vcell {
    int si, mi, procs, rows, cols;
    int nk;
    const char *scheme[V_MAX_SCHEMES];
    double model_s[V_MAX_SCHEMES], sim_s[V_MAX_SCHEMES];
    bool sim_fits[V_MAX_SCHEMES], model_fits[V_MAX_SCHEMES];
    int first;     /* its first simulated cell                 */
    char pick[32]; /* the model's choice                       */
    int fastest;   /* the simulator's fastest that fits, or -1 */
    bool auto_ok;
} vcell;

typedef struct vgrid {
    const vscene *scenes;
    int nscenes, nprocs;
    const int *procs;
    scene s[8];
    exp_mstats st[8];
    machine_config mc[3];
    vcell *cells;
    int ncells;
    exp_cell *runs;
    int nruns;
    char unknown[256];
} vgrid;

/* Load the machines: the files beside `base` (the machine file the
 * command was given, or the default). 0, or -1 with err. */
static int load_machines(vgrid *g, const char *base, char *err, size_t errlen) {
    machine_config first;
    if (machine_config_find(base, &first, err, errlen)) return -1;
    char dir[512];
    snprintf(dir, sizeof dir, "%s", first.path);
    char *d = dirname(dir);
    for (int i = 0; i < 3; i++) {
        char path[1100];
        snprintf(path, sizeof path, "%s/%s", d, machines[i].file);
        if (machine_config_load(path, &g->mc[i], err, errlen)) return -1;
        if (machines[i].set_key &&
            machine_config_set(&g->mc[i], machines[i].set_key, machines[i].set_value, "validate",
                               err, errlen))
            return -1;
        if (comp_check_machine(&g->mc[i], err, errlen)) return -1;
    }
    return 0;
}

/* Load every scene and measure it once. 0, or -1 with err. */
static int load_scenes(vgrid *g, char *err, size_t errlen) {
    for (int i = 0; i < g->nscenes; i++) {
        scene_options so = {.source = g->scenes[i].name, .size = g->scenes[i].size, .ground = -1};
        if (scene_load(&so, &g->s[i], err, errlen)) return -1;
        if (exp_mstats_measure(&g->s[i], 0, 0, &g->st[i], err, errlen)) return -1;
    }
    return 0;
}

/* The cells and their simulated runs. 0, or -1 with err. */
static int build(vgrid *g, char *err, size_t errlen) {
    g->ncells = g->nscenes * 3 * g->nprocs;
    g->cells = calloc((size_t)g->ncells, sizeof *g->cells);
    g->runs = calloc((size_t)g->ncells * V_MAX_SCHEMES, sizeof *g->runs);
    if (!g->cells || !g->runs) return snprintf(err, errlen, "out of memory"), -1;
    int c = 0;
    for (int si = 0; si < g->nscenes; si++)
        for (int mi = 0; mi < 3; mi++)
            for (int pi = 0; pi < g->nprocs; pi++, c++) {
                vcell *v = &g->cells[c];
                *v = (vcell){.si = si, .mi = mi, .procs = g->procs[pi], .first = g->nruns};
                if (!machine_default_shape(&g->mc[mi], v->procs, &v->rows, &v->cols))
                    return snprintf(err, errlen, "%s has no shape for %d processors",
                                    g->mc[mi].path, v->procs),
                           -1;
                for (int k = 0; k < comp_scheme_count() && v->nk < V_MAX_SCHEMES; k++) {
                    const char *name = comp_scheme_name(k);
                    char why[256];
                    if (!comp_scheme_accepts(name, v->rows, v->cols, why, sizeof why)) continue;
                    v->scheme[v->nk++] = name;
                    g->runs[g->nruns++] = (exp_cell){.s = &g->s[si],
                                                     .scene_name = g->scenes[si].name,
                                                     .scheme = name,
                                                     .procs = v->procs,
                                                     .rows = v->rows,
                                                     .cols = v->cols,
                                                     .mc = &g->mc[mi]};
                }
            }
    return 0;
}

/* The model of every cell and scheme, its choice, and the comparison. */
static void judge(vgrid *g) {
    for (int c = 0; c < g->ncells; c++) {
        vcell *v = &g->cells[c];
        const exp_mstats *st = &g->st[v->si];
        const machine_config *mc = &g->mc[v->mi];
        v->fastest = -1;
        for (int k = 0; k < v->nk; k++) {
            const exp_cell *r = &g->runs[v->first + k];
            exp_model m;
            char why[256];
            v->model_s[k] =
                exp_model_eval(st, mc, v->scheme[k], v->rows, v->cols, 0, NULL, &m, why, sizeof why)
                    ? NAN
                    : m.frame_s;
            v->model_fits[k] = m.fits;
            v->sim_s[k] = r->r.status ? NAN : exp_seconds(r->r.frame_ps);
            v->sim_fits[k] = !r->r.status && r->r.fits;
            if (v->sim_fits[k] && (v->fastest < 0 || v->sim_s[k] < v->sim_s[v->fastest]))
                v->fastest = k;
        }
        exp_model best;
        char why[256];
        v->pick[0] = '\0';
        if (!exp_model_auto(st, mc, v->rows, v->cols, 0, NULL, &best, g->unknown, sizeof g->unknown,
                            why, sizeof why))
            snprintf(v->pick, sizeof v->pick, "%s", best.scheme);
        v->auto_ok = v->fastest < 0;
        for (int k = 0; k < v->nk && v->fastest >= 0; k++)
            if (!strcmp(v->scheme[k], v->pick))
                v->auto_ok =
                    v->sim_fits[k] && v->sim_s[k] <= v->sim_s[v->fastest] * (1 + V_AUTO_TOL);
    }
}

/* Relative error of the model's frame for scheme k of v (NAN: none). */
static double verr(const vcell *v, int k) {
    if (!v->sim_fits[k] || !(v->sim_s[k] > 0) || isnan(v->model_s[k])) return NAN;
    return v->model_s[k] / v->sim_s[k] - 1;
}

/* The report: a line per cell, the misses, the summary. */
static void report(const vgrid *g, FILE *f, int *within, int *judged, int *right, int *cells) {
    *within = *judged = *right = *cells = 0;
    fprintf(f,
            "%-7s %-16s %5s  model error of each scheme's frame (simulated ms)  | auto "
            "/ fastest\n",
            "scene", "machine", "procs");
    for (int c = 0; c < g->ncells; c++) {
        const vcell *v = &g->cells[c];
        fprintf(f, "%-7s %-16s %5d ", g->scenes[v->si].name, machines[v->mi].label, v->procs);
        for (int k = 0; k < v->nk; k++) {
            double e = verr(v, k);
            if (isnan(e)) {
                fprintf(f, " %s -", v->scheme[k]);
                continue;
            }
            (*judged)++;
            *within += fabs(e) <= V_TOL;
            fprintf(f, " %s %+.1f%%%s(%.1f)", v->scheme[k], 100 * e, fabs(e) > V_TOL ? "!" : "",
                    1e3 * v->sim_s[k]);
        }
        (*cells)++;
        *right += v->auto_ok;
        fprintf(f, " | %s / %s%s\n", v->pick[0] ? v->pick : "-",
                v->fastest >= 0 ? v->scheme[v->fastest] : "-", v->auto_ok ? "" : "  MISS");
    }
    if (g->unknown[0]) fprintf(f, "schemes the model does not know: %s\n", g->unknown);
    fprintf(f,
            "frames within %.0f%%: %d of %d (%.1f%%); auto right (within %.0f%% of the "
            "fastest): %d of %d cells (%.1f%%)\n",
            100 * V_TOL, *within, *judged, *judged ? 100.0 * *within / *judged : 0,
            100 * V_AUTO_TOL, *right, *cells, *cells ? 100.0 * *right / *cells : 0);
}

/* The CSV: a row per cell and scheme. */
static void print_csv(FILE *f, void *arg) {
    const vgrid *g = arg;
    fprintf(f, "scene,machine,procs,mesh,scheme,model_frame_s,frame_s,error,auto,fastest\n");
    for (int c = 0; c < g->ncells; c++) {
        const vcell *v = &g->cells[c];
        for (int k = 0; k < v->nk; k++)
            fprintf(f, "%s,%s,%d,%dx%d,%s,%.9g,%.9g,%.6f,%s,%s\n", g->scenes[v->si].name,
                    machines[v->mi].label, v->procs, v->rows, v->cols, v->scheme[k], v->model_s[k],
                    v->sim_fits[k] ? v->sim_s[k] : NAN, verr(v, k), v->pick,
                    v->fastest >= 0 ? v->scheme[v->fastest] : "");
    }
}

/* The figure's data: per machine a block of (log2 P, scene index, the
 * simulator's winner's index in the registry, its name). */
static void print_dat(FILE *f, void *arg) {
    const vgrid *g = arg;
    for (int mi = 0; mi < 3; mi++) {
        fprintf(f, "# %s\n", machines[mi].label);
        for (int c = 0; c < g->ncells; c++) {
            const vcell *v = &g->cells[c];
            if (v->mi != mi || v->fastest < 0) continue;
            int idx = 0;
            for (int k = 0; k < comp_scheme_count(); k++)
                if (!strcmp(comp_scheme_name(k), v->scheme[v->fastest])) idx = k;
            fprintf(f, "%d %d %d %s%s\n", (int)lround(log2(v->procs)), v->si, idx,
                    v->scheme[v->fastest], v->auto_ok ? "" : "*");
        }
        fprintf(f, "\n\n");
    }
}

/* The figure's script: three panels, a coloured square per (P, scene)
 * with the winner's name; a star where auto missed it. */
static void print_gp(FILE *f, void *arg) {
    const vgrid *g = arg;
    fprintf(f,
            "# model_winners (deltasim model --validate): `gnuplot model_winners.gp`\n"
            "png = ARGC >= 1 ? ARG1 : 'model_winners.png'\n"
            "data = ARGC >= 2 ? ARG2 : 'model_winners.dat'\n"
            "set terminal pngcairo size 1500,520 font 'sans,10'\nset output png\n"
            "set multiplot layout 1,3 title 'Fastest simulated scheme (* : the model chose "
            "another)'\nunset key\nset xrange [2.5:9.5]\nset yrange [-0.6:%d.6]\n"
            "set xtics ('8' 3, '16' 4, '32' 5, '64' 6, '128' 7, '256' 8, '512' 9)\n"
            "set xlabel 'processors'\nset cbrange [0:%d]\nunset colorbox\n"
            "set palette defined (0 '#0072B2', 1 '#D55E00', 2 '#009E73', 3 '#CC79A7', "
            "4 '#E69F00', 5 '#56B4E9', 6 '#F0E442', 7 '#999999')\nset ytics (",
            g->nscenes - 1, comp_scheme_count() > 8 ? comp_scheme_count() - 1 : 7);
    for (int i = 0; i < g->nscenes; i++)
        fprintf(f, "%s'%s' %d", i ? ", " : "", g->scenes[i].name, i);
    fprintf(f, ")\n");
    for (int mi = 0; mi < 3; mi++)
        fprintf(f,
                "set title '%s'\nplot data index %d using 1:2:3 with points pt 5 ps 7 lc "
                "palette, '' index %d using 1:2:4 with labels tc 'white'\n",
                machines[mi].label, mi, mi);
    fprintf(f, "unset multiplot\nset output\n");
}

/* Write text through print into dir/name. 0 or -1. */
static int write_into(const char *dir, const char *name, void (*print)(FILE *, void *), void *arg,
                      char *err, size_t errlen) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    io_out o;
    if (io_out_open(&o, path, err, errlen)) return -1;
    print(o.f, arg);
    return io_out_commit(&o, err, errlen);
}

/* The figure into dir: model_winners.{dat,gp,png}. 0 or -1. */
static int figure(vgrid *g, const char *dir, char *err, size_t errlen) {
    if (write_into(dir, "model_winners.dat", print_dat, g, err, errlen) ||
        write_into(dir, "model_winners.gp", print_gp, g, err, errlen))
        return -1;
    char png[4200], dat[4200];
    snprintf(png, sizeof png, "%s/model_winners.png", dir);
    snprintf(dat, sizeof dat, "%s/model_winners.dat", dir);
    const char *outs[1] = {png}, *texts[1] = {dat};
    return io_gnuplot(print_gp, g, outs, 1, texts, 1, "model_winners", err, errlen);
}

/* Free the grid. */
static void vgrid_free(vgrid *g) {
    for (int i = 0; i < g->nscenes; i++) {
        exp_mstats_free(&g->st[i]);
        scene_free(&g->s[i]);
    }
    free(g->cells);
    free(g->runs);
}

/* See model.h. */
int exp_model_validate(const char *machine_path, bool quick, int jobs, const char *csv,
                       const char *outdir, FILE *out, char *err, size_t errlen) {
    vgrid g;
    memset(&g, 0, sizeof g);
    g.scenes = quick ? quick_scenes : full_scenes;
    g.nscenes = quick ? 2 : 6;
    g.procs = quick ? quick_procs : full_procs;
    g.nprocs = quick ? 2 : 7;
    int rc = -2;
    if (load_machines(&g, machine_path, err, errlen) || load_scenes(&g, err, errlen) ||
        build(&g, err, errlen))
        goto done;
    rc = -1;
    if (exp_run_cells(g.runs, g.nruns, &g.mc[0], jobs, "validate ", quick)) {
        snprintf(err, errlen, "a simulated cell failed");
        goto done;
    }
    judge(&g);
    int within, judged, right, cells;
    report(&g, out, &within, &judged, &right, &cells);
    if (csv) {
        io_out o;
        if (io_out_open(&o, csv, err, errlen)) goto done;
        print_csv(o.f, &g);
        if (io_out_commit(&o, err, errlen)) goto done;
    }
    if (outdir && figure(&g, outdir, err, errlen)) goto done;
    rc = 0;
done:
    vgrid_free(&g);
    return rc;
}
