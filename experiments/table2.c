/* table2.c: the paper's Table 2 as an experiment, beside the paper's
 * rates and memory limits, with the bands (experiments.h, exp_t2_run). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/experiments.h"
#include "io/csv.h"

const char *const exp_t2_scenes[EXP_T2_NSCENES] = {"teapot", "tree"};
const char *const exp_t2_schemes[EXP_T2_NSCHEMES] = {"dpfl", "dpfsl", "dpf", "dpfs"};

static const char *const scene_titles[EXP_T2_NSCENES] = {"Teapot", "Tree"};
static const char *const scheme_titles[EXP_T2_NSCHEMES] = {"DPFL", "DPFSL", "DPF", "DPFS"};

/* The cell of scene si, scheme ki, processor index pi. */
exp_cell *exp_t2_cell(exp_t2 *t, int si, int ki, int pi) {
    return &t->cells[(si * EXP_T2_NSCHEMES + ki) * EXP_PAPER_NPROCS + pi];
}

/* Index of a scene name in exp_t2_scenes, or -1. */
static int scene_index(const char *name) {
    for (int si = 0; si < EXP_T2_NSCENES; si++)
        if (!strcmp(exp_t2_scenes[si], name)) return si;
    return -1;
}

/* The first failed cell of n into err; -1. */
static int failed_cell(const exp_cell *cells, int n, char *err, size_t errlen) {
    for (int i = 0; i < n; i++)
        if (cells[i].r.status) {
            snprintf(err, errlen, "%s %s P=%d: %s", cells[i].scene_name, cells[i].scheme,
                     cells[i].procs, cells[i].r.note);
            break;
        }
    return -1;
}

static void auto_rows(exp_t2 *t, FILE *f, bool md, int si, char cells[][24]);

/* Build the scenes and run every cell (experiments.h). */
int exp_t2_run(exp_t2 *t, const machine_config *mc, int jobs, char *err, size_t errlen) {
    memset(t, 0, sizeof *t);
    for (int si = 0; si < EXP_T2_NSCENES; si++) {
        scene_options so = {.source = exp_t2_scenes[si], .ground = -1};
        if (scene_load(&so, &t->scenes[si], err, errlen)) {
            exp_t2_free(t);
            return -1;
        }
    }
    for (int si = 0; si < EXP_T2_NSCENES; si++)
        for (int ki = 0; ki < EXP_T2_NSCHEMES; ki++)
            for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
                exp_cell *c = exp_t2_cell(t, si, ki, pi);
                c->s = &t->scenes[si];
                c->scene_name = exp_t2_scenes[si];
                c->scheme = exp_t2_schemes[ki];
                c->procs = exp_paper_procs[pi];
            }
    for (int k = 0; k < EXP_PAPER_NLIMITS; k++) {
        exp_cell *c = &t->limits[k];
        c->s = &t->scenes[scene_index(exp_paper_limits[k].scene)];
        c->scene_name = exp_paper_limits[k].scene;
        c->scheme = exp_paper_limits[k].scheme;
        c->procs = exp_paper_limits[k].procs;
    }
    t->machine = mc->name;
    if (exp_run_cells(t->cells, EXP_T2_NCELLS, mc, jobs, "table2 ", false))
        return failed_cell(t->cells, EXP_T2_NCELLS, err, errlen);
    if (exp_run_cells(t->limits, EXP_PAPER_NLIMITS, mc, jobs, "table2 (memory limits) ", true))
        return failed_cell(t->limits, EXP_PAPER_NLIMITS, err, errlen);
    return 0;
}

/* Whether a cell gets a band: a scheme of the paper's Table 2. */
static bool is_banded(const exp_cell *c) {
    return !strcmp(c->scheme, "dpfl") || !strcmp(c->scheme, "dpfsl");
}

/* The bands of every cell (experiments.h). */
int exp_t2_bands(exp_t2 *t, const machine_config *mc, const exp_bands *spec, int jobs, char *err,
                 size_t errlen) {
    t->bands = *spec;
    /* the paper's schemes only: the cells Table 2 has */
    static exp_cell cells[EXP_T2_NCELLS];
    static exp_cell_band band[EXP_T2_NCELLS];
    int idx[EXP_T2_NCELLS], n = 0;
    for (int i = 0; i < EXP_T2_NCELLS; i++) {
        t->band[i] = (exp_cell_band){0, 0, -1, -1};
        if (is_banded(&t->cells[i])) {
            idx[n] = i;
            cells[n++] = t->cells[i];
        }
    }
    if (exp_bands_run(&t->bands, mc, cells, n, jobs, false, band, err, errlen)) return -1;
    for (int k = 0; k < n; k++) t->band[idx[k]] = band[k];
    t->banded = true;
    return 0;
}

/* Free the scenes. */
void exp_t2_free(exp_t2 *t) {
    for (int si = 0; si < EXP_T2_NSCENES; si++) scene_free(&t->scenes[si]);
}

/* The summary (experiments.h). */
void exp_t2_summarize(exp_t2 *t, exp_t2_summary *s) {
    memset(s, 0, sizeof *s);
    double sum = 0, sum_scene[EXP_T2_NSCENES] = {0};
    for (int si = 0; si < EXP_T2_NSCENES; si++)
        for (int ki = 0; ki < EXP_T2_NSCHEMES; ki++)
            for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
                const exp_cell *c = exp_t2_cell(t, si, ki, pi);
                double p;
                if (exp_paper_cell(c->scene_name, c->scheme, c->procs, &p) != EXP_PAPER_RATE)
                    continue;
                if (!c->r.fits) {
                    s->rates_not_fitting++;
                    continue;
                }
                double e = fabs(exp_cell_rate(c) / p - 1.0);
                sum += e;
                sum_scene[si] += e;
                if (e > s->max_abs) s->max_abs = e;
                if (e > s->max_scene[si]) s->max_scene[si] = e;
                s->n++;
                s->n_scene[si]++;
            }
    s->mean_abs = s->n ? sum / s->n : 0;
    for (int si = 0; si < EXP_T2_NSCENES; si++)
        s->mean_scene[si] = s->n_scene[si] ? sum_scene[si] / s->n_scene[si] : 0;
    for (int k = 0; k < EXP_PAPER_NLIMITS; k++) s->limits_held += !t->limits[k].r.fits;
}

/* Rate of a cell in thousands of triangles/s as text, "-" if it does not
 * fit. */
static void rate_text(const exp_cell *c, char *buf, size_t len) {
    if (!c->r.fits) snprintf(buf, len, "-");
    else snprintf(buf, len, "%.0fK", exp_cell_rate(c) / 1e3);
}

/* One row of the table: a label and seven cells, as text or Markdown. */
static void row(FILE *f, bool md, const char *label, char cells[][24]) {
    fprintf(f, md ? "| %s |" : "%-14s", label);
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) fprintf(f, md ? " %s |" : "%9s", cells[pi]);
    fputc('\n', f);
}

/* The paper's row and the error row under a scheme the paper gives. */
static void paper_rows(exp_t2 *t, FILE *f, bool md, int si, int ki) {
    char cells[EXP_PAPER_NPROCS][24], label[48];
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
        double p;
        exp_paper_kind k =
            exp_paper_cell(exp_t2_scenes[si], exp_t2_schemes[ki], exp_paper_procs[pi], &p);
        if (k == EXP_PAPER_RATE) snprintf(cells[pi], 24, "%.0fK", p / 1e3);
        else snprintf(cells[pi], 24, "%s", k == EXP_PAPER_NO_FIT ? "-" : "");
    }
    snprintf(label, sizeof label, "%s  paper", md ? "" : "  ");
    row(f, md, label, cells);
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
        const exp_cell *c = exp_t2_cell(t, si, ki, pi);
        double p;
        exp_paper_kind k = exp_paper_cell(c->scene_name, c->scheme, c->procs, &p);
        if (k == EXP_PAPER_NO_FIT) snprintf(cells[pi], 24, c->r.fits ? "fits" : "as paper");
        else if (k != EXP_PAPER_RATE) cells[pi][0] = '\0';
        else if (!c->r.fits) snprintf(cells[pi], 24, "no fit");
        else snprintf(cells[pi], 24, "%+.1f%%", 100.0 * (exp_cell_rate(c) / p - 1.0));
    }
    snprintf(label, sizeof label, "%s  error", md ? "" : "  ");
    row(f, md, label, cells);
}

/* The summary sentences under the table. */
static void summary_text(exp_t2 *t, FILE *f) {
    exp_t2_summary s;
    exp_t2_summarize(t, &s);
    fprintf(f,
            "Against the paper: %d rates, mean |error| %.2f%%, max |error| %.2f%% "
            "(Teapot %d: mean %.2f%%, max %.2f%%; Tree %d: mean %.2f%%, max %.2f%%).\n",
            s.n, 100 * s.mean_abs, 100 * s.max_abs, s.n_scene[0], 100 * s.mean_scene[0],
            100 * s.max_scene[0], s.n_scene[1], 100 * s.mean_scene[1], 100 * s.max_scene[1]);
    fprintf(f, "Memory: %d of the paper's %d limits hold (", s.limits_held, EXP_PAPER_NLIMITS);
    for (int k = 0; k < EXP_PAPER_NLIMITS; k++)
        fprintf(f, "%s%s %s at %d %s", k ? ", " : "", exp_paper_limits[k].scene,
                exp_paper_limits[k].scheme, exp_paper_limits[k].procs,
                t->limits[k].r.fits ? "fits" : "does not fit");
    fprintf(f, "); %s.\n",
            s.rates_not_fitting ? "some configurations the paper gives a rate for do not fit"
                                : "every configuration the paper gives a rate for fits");
    fputs("Rates in thousands of triangles per second (K); \"-\": does not fit the nodes' "
          "memory; error: simulated / paper - 1.\n",
          f);
}

/* The table, as text or Markdown. */
static void print_table(exp_t2 *t, FILE *f, bool md) {
    if (t->with_auto && t->unknown[0])
        fprintf(f, "auto: schemes the model does not know: %s\n", t->unknown);
    char cells[EXP_PAPER_NPROCS][24];
    for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++)
        snprintf(cells[pi], 24, "%d", exp_paper_procs[pi]);
    row(f, md, "#Procs", cells);
    if (md) {
        fputs("|---|", f);
        for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) fputs("---:|", f);
        fputc('\n', f);
    }
    for (int si = 0; si < EXP_T2_NSCENES; si++) {
        if (md) fprintf(f, "| **%s** |%s\n", scene_titles[si], "  |  |  |  |  |  |  |");
        else fprintf(f, "%s\n", scene_titles[si]);
        for (int ki = 0; ki < EXP_T2_NSCHEMES; ki++) {
            char label[48];
            bool any_paper = false;
            for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
                rate_text(exp_t2_cell(t, si, ki, pi), cells[pi], 24);
                any_paper |= exp_paper_cell(exp_t2_scenes[si], exp_t2_schemes[ki],
                                            exp_paper_procs[pi], NULL) != EXP_PAPER_NONE;
            }
            snprintf(label, sizeof label, "%s%s", md ? "" : "  ", scheme_titles[ki]);
            row(f, md, label, cells);
            if (any_paper) paper_rows(t, f, md, si, ki);
        }
        if (t->with_auto) auto_rows(t, f, md, si, cells);
    }
    fputc('\n', f);
    summary_text(t, f);
}

/* The auto rows of scene si: the simulated rates of the chosen schemes,
 * their names, and the model's rates. */
static void auto_rows(exp_t2 *t, FILE *f, bool md, int si, char cells[][24]) {
    const char *label[3] = {md ? "auto" : "  auto", md ? "chosen" : "    chosen",
                            md ? "model" : "    model"};
    for (int k = 0; k < 3; k++) {
        for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
            const exp_cell *c = &t->autos[si * EXP_PAPER_NPROCS + pi];
            if (k == 0) rate_text(c, cells[pi], 24);
            else if (k == 1) snprintf(cells[pi], 24, "%s", c->scheme);
            else snprintf(cells[pi], 24, "%.1fK", c->s->ntris / c->model_frame_s / 1000);
        }
        row(f, md, label[k], cells);
    }
}

/* The key of band j without its section, or "-". */
static const char *band_key_name(const exp_t2 *t, int j) {
    if (j < 0) return "-";
    const char *dot = strchr(t->bands.keys[j].name, '.');
    return dot ? dot + 1 : t->bands.keys[j].name;
}

/* The bands after the table: one line (text) or row (Markdown) a cell. */
static void print_bands(exp_t2 *t, FILE *f, bool md) {
    fprintf(f,
            "\n%sBands: each number of %s moved to both ends of its range, one at a "
            "time (thousands of triangles per second).\n\n",
            md ? "" : "",
            strrchr(t->bands.path, '/') ? strrchr(t->bands.path, '/') + 1 : t->bands.path);
    if (md)
        fputs("| scene | scheme | procs | simulated | band | widest key | fit flips with |\n"
              "|---|---|---:|---:|---:|---|---|\n",
              f);
    else
        fprintf(f, "%-7s %-6s %5s %10s %19s  %-22s %s\n", "scene", "scheme", "procs", "simulated",
                "band", "widest key", "fit flips with");
    for (int i = 0; i < EXP_T2_NCELLS; i++) {
        const exp_cell *c = &t->cells[i];
        const exp_cell_band *b = &t->band[i];
        if (!is_banded(c)) continue;
        char sim[24], band[48];
        rate_text(c, sim, sizeof sim);
        if (b->hi > 0) snprintf(band, sizeof band, "%.0fK-%.0fK", b->lo / 1e3, b->hi / 1e3);
        else snprintf(band, sizeof band, "-");
        const char *flip = b->fit_flip < 0 ? "" : band_key_name(t, b->fit_flip);
        if (md)
            fprintf(f, "| %s | %s | %d | %s | %s | %s | %s |\n", c->scene_name, c->scheme, c->procs,
                    sim, band, band_key_name(t, b->widest), flip);
        else
            fprintf(f, "%-7s %-6s %5d %10s %19s  %-22s %s\n", c->scene_name, c->scheme, c->procs,
                    sim, band, band_key_name(t, b->widest), flip);
    }
}

/* Plain-text table (experiments.h). */
void exp_t2_print_text(exp_t2 *t, FILE *f) {
    print_table(t, f, false);
    if (t->banded) print_bands(t, f, false);
}

/* Markdown table (experiments.h). */
void exp_t2_print_markdown(exp_t2 *t, FILE *f) {
    print_table(t, f, true);
    if (t->banded) print_bands(t, f, true);
}

/* Print a time column: seconds at full precision, empty if it does not
 * fit. */
static void time_col(FILE *f, const exp_cell *c, sim_time ps) {
    fputc(',', f);
    if (c->r.fits) io_csv_number(f, exp_seconds(ps));
}

/* One CSV row per cell (experiments.h). */
/* A cell's CSV row (banded: with the band of i >= 0; the auto columns
 * when the table has them). */
static void csv_row(exp_t2 *t, FILE *f, const exp_cell *c, int i) {
    fprintf(f, "%s,%s,%d,", c->scene_name, c->auto_pick ? "auto" : c->scheme, c->procs);
    if (c->r.fits) io_csv_number(f, exp_cell_rate(c));
    time_col(f, c, c->r.frame_ps);
    time_col(f, c, c->r.render_ps);
    time_col(f, c, c->r.compose_ps);
    fprintf(f, ",%s,", c->r.fits ? "yes" : "no");
    io_csv_field(f, t->machine);
    if (t->banded && (i < 0 || !is_banded(c))) {
        fputs(",,,,", f);
    } else if (t->banded) {
        const exp_cell_band *b = &t->band[i];
        if (b->hi > 0) {
            fputc(',', f);
            io_csv_number(f, b->lo);
            fputc(',', f);
            io_csv_number(f, b->hi);
        } else {
            fputs(",,", f);
        }
        fprintf(f, ",%s,%s", b->widest < 0 ? "" : t->bands.keys[b->widest].name,
                b->fit_flip < 0 ? "" : t->bands.keys[b->fit_flip].name);
    }
    if (t->with_auto) {
        fprintf(f, ",%s,", c->auto_pick ? c->scheme : "");
        if (c->auto_pick) io_csv_number(f, c->model_frame_s);
    }
    fputc('\n', f);
}

/* One CSV row per cell (experiments.h). */
void exp_t2_print_csv(exp_t2 *t, FILE *f) {
    fputs("scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits,machine", f);
    if (t->banded) fputs(",tri_per_s_lo,tri_per_s_hi,widest_key,fit_flip_key", f);
    fputs(t->with_auto ? ",chosen,model_frame_s\n" : "\n", f);
    for (int i = 0; i < EXP_T2_NCELLS; i++) csv_row(t, f, &t->cells[i], i);
    for (int i = 0; t->with_auto && i < EXP_T2_NSCENES * EXP_PAPER_NPROCS; i++)
        csv_row(t, f, &t->autos[i], -1);
}
