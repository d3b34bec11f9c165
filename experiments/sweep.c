/* sweep.c: a grid of simulated frames, values of one machine key x
 * schemes x processor counts (experiments.h, exp_sweep_build).
 *
 * Results come out in a fixed order (values, then schemes, then processor
 * counts, each as given) whatever order the cells finish in.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/experiments.h"
#include "experiments/model.h"
#include "io/csv.h"

/* A comma list given to option opt split in place into items; 0, or -1
 * with "sweep: OPT 'TEXT': why" in err (an empty item, too many). */
static int split(const char *opt, char *text, const char **items, int *n, char *err,
                 size_t errlen) {
    char whole[256];
    snprintf(whole, sizeof whole, "%s", text);
    *n = 0;
    for (char *tok = text;;) {
        char *comma = strchr(tok, ',');
        if (comma) *comma = '\0';
        if (!*tok || *n == EXP_SWEEP_MAX_LIST) {
            if (*tok)
                snprintf(err, errlen, "sweep: %s '%s': more than %d items", opt, whole,
                         EXP_SWEEP_MAX_LIST);
            else snprintf(err, errlen, "sweep: %s '%s': an empty item", opt, whole);
            return -1;
        }
        items[(*n)++] = tok;
        if (!comma) return 0;
        tok = comma + 1;
    }
}

/* See experiments.h. */
int exp_sweep_lists(exp_sweep_spec *sp, const char *schemes, const char *procs,
                    const char *set_sweep, char *err, size_t errlen) {
    snprintf(sp->text[0], sizeof sp->text[0], "%s", schemes);
    snprintf(sp->text[1], sizeof sp->text[1], "%s", procs);
    const char *p[EXP_SWEEP_MAX_LIST];
    int np;
    if (split("--schemes", sp->text[0], sp->schemes, &sp->nschemes, err, errlen) ||
        split("--procs", sp->text[1], p, &np, err, errlen))
        return -1;
    for (int i = 0; i < np; i++) {
        char *end;
        long v = strtol(p[i], &end, 10);
        if (*end || end == p[i] || v < 1 || v > MACHINE_MAX_NODES) {
            snprintf(err, errlen, "sweep: --procs item '%s': expected a whole number from 1 to %d",
                     p[i], MACHINE_MAX_NODES);
            return -1;
        }
        sp->procs[i] = (int)v;
    }
    sp->nprocs = np;
    sp->set_key = NULL;
    if (!set_sweep) return 0;
    snprintf(sp->text[2], sizeof sp->text[2], "%s", set_sweep);
    char *eq = strchr(sp->text[2], '=');
    if (!eq || eq == sp->text[2]) {
        snprintf(err, errlen, "sweep: --set-sweep '%s': expected SECTION.KEY=V1,V2,...", set_sweep);
        return -1;
    }
    *eq = '\0';
    sp->set_key = sp->text[2];
    return split("--set-sweep", eq + 1, sp->set_values, &sp->nvalues, err, errlen);
}

/* See experiments.h. */
const char *exp_scheme_variant(const char *item, comp_options *opt) {
    size_t n = strlen(item), suffix = strlen("+rle");
    bool rle = n > suffix && !strcmp(item + n - suffix, "+rle");
    if (rle) n -= suffix;
    for (int i = 0; i < comp_scheme_count(); i++) {
        const char *name = comp_scheme_name(i);
        if (strlen(name) == n && !strncmp(name, item, n)) {
            opt->rle = opt->rle || rle;
            return name;
        }
    }
    return NULL;
}

static int build_cells(exp_sweep *sw, const exp_sweep_spec *spec, const exp_mstats *st, char *err,
                       size_t errlen);

/* See experiments.h. */
int exp_sweep_build(exp_sweep *sw, const exp_sweep_spec *spec, const machine_config *mc, char *err,
                    size_t errlen) {
    memset(sw, 0, sizeof *sw);
    sw->spec = *spec;
    int nv = spec->set_key ? spec->nvalues : 1;
    sw->ncells = nv * spec->nschemes * spec->nprocs;
    sw->mcs = calloc((size_t)nv, sizeof *sw->mcs);
    sw->cells = calloc((size_t)(sw->ncells ? sw->ncells : 1), sizeof *sw->cells);
    if (!sw->mcs || !sw->cells) {
        snprintf(err, errlen, "out of memory for %d cells", sw->ncells);
        exp_sweep_free(sw);
        return -1;
    }
    for (int v = 0; v < nv; v++) {
        sw->mcs[v] = *mc;
        if (spec->set_key && (machine_config_set(&sw->mcs[v], spec->set_key, spec->set_values[v],
                                                 "--set-sweep", err, errlen) ||
                              comp_check_machine(&sw->mcs[v], err, errlen))) {
            exp_sweep_free(sw);
            return -1;
        }
    }
    exp_mstats st;
    for (int k = 0; k < spec->nschemes; k++) sw->has_auto |= !strcmp(spec->schemes[k], "auto");
    if (sw->has_auto && exp_mstats_measure(spec->s, spec->width, spec->height, &st, err, errlen)) {
        exp_sweep_free(sw);
        return -1;
    }
    int rc = build_cells(sw, spec, sw->has_auto ? &st : NULL, err, errlen);
    if (sw->has_auto) exp_mstats_free(&st);
    if (rc) exp_sweep_free(sw);
    return rc;
}

/* The cells of exp_sweep_build (st: the serial pass, for "auto", whose
 * cells run the model's choice under the label "auto"). */
static int build_cells(exp_sweep *sw, const exp_sweep_spec *spec, const exp_mstats *st, char *err,
                       size_t errlen) {
    int nv = spec->set_key ? spec->nvalues : 1;
    exp_cell *c = sw->cells;
    for (int v = 0; v < nv; v++)
        for (int k = 0; k < spec->nschemes; k++)
            for (int p = 0; p < spec->nprocs; p++, c++) {
                comp_options opt = spec->opt;
                const char *item = spec->schemes[k], *name = exp_scheme_variant(item, &opt);
                *c = (exp_cell){.s = spec->s,
                                .scene_name = spec->s->name,
                                .scheme = name ? name : item,
                                .label = name && strcmp(name, item) ? item : NULL,
                                .procs = spec->procs[p],
                                .deal = spec->deal,
                                .width = spec->width,
                                .height = spec->height,
                                .opt = opt,
                                .mc = &sw->mcs[v]};
                if (machine_choose_shape(&sw->mcs[v], c->procs, NULL, &c->rows, &c->cols, err,
                                         errlen))
                    return -1;
                if (st && !strcmp(item, "auto")) {
                    exp_model m;
                    if (exp_model_auto(st, c->mc, c->rows, c->cols, c->deal, &c->opt, &m,
                                       sw->unknown, sizeof sw->unknown, err, errlen))
                        return -1;
                    for (int i = 0; i < comp_scheme_count(); i++)
                        if (!strcmp(comp_scheme_name(i), m.scheme)) c->scheme = comp_scheme_name(i);
                    c->label = "auto";
                    c->auto_pick = true;
                    c->model_frame_s = m.frame_s;
                }
                if (!comp_scheme_accepts(c->scheme, c->rows, c->cols, err, errlen)) return -1;
            }
    return 0;
}

/* See experiments.h. */
int exp_sweep_run(exp_sweep *sw, int jobs, char *err, size_t errlen) {
    if (!exp_run_cells(sw->cells, sw->ncells, &sw->mcs[0], jobs, "sweep: ", false)) return 0;
    int failed = 0;
    size_t at = 0;
    err[0] = '\0';
    for (int i = 0; i < sw->ncells; i++) {
        const exp_cell *c = &sw->cells[i];
        if (!c->r.status) continue;
        failed++;
        if (at < errlen)
            at += (size_t)snprintf(err + at, errlen - at, "%s P=%d: %s; ", exp_cell_name(c),
                                   c->procs, c->r.note);
    }
    if (at < errlen) snprintf(err + at, errlen - at, "%d of %d cells failed", failed, sw->ncells);
    return -1;
}

/* The swept value of cell i, or NULL without a swept key. */
static const char *value_of(const exp_sweep *sw, int i) {
    if (!sw->spec.set_key) return NULL;
    return sw->spec.set_values[i / (sw->spec.nschemes * sw->spec.nprocs)];
}

/* See experiments.h. The scheme column is 8 wide, or as wide as the
 * longest name ("hybrid+rle"). */
void exp_sweep_print_text(const exp_sweep *sw, FILE *f) {
    const char *key = sw->spec.set_key;
    int w = 8;
    for (int i = 0; i < sw->ncells; i++) {
        int n = (int)strlen(exp_cell_name(&sw->cells[i]));
        w = n > w ? n : w;
    }
    if (key) fprintf(f, "%-24s ", key);
    fprintf(f, "%-*s %6s %7s %14s %12s %12s %12s %12s %9s %12s %5s%s\n", w, "scheme", "procs",
            "mesh", "tri_per_s", "frame_s", "render_s", "compose_s", "idle_s", "messages", "bytes",
            "fits", sw->has_auto ? "   chosen  model_frame_s" : "");
    for (int i = 0; i < sw->ncells; i++) {
        const exp_cell *c = &sw->cells[i];
        char mesh[24];
        snprintf(mesh, sizeof mesh, "%dx%d", c->r.rows, c->r.cols);
        if (key) fprintf(f, "%-24s ", value_of(sw, i));
        if (c->r.status) { /* the finished cells are kept; this one says it failed */
            fprintf(f, "%-*s %6d %7s %14s %12s %12s %12s %12s %9s %12s %5s\n", w, exp_cell_name(c),
                    c->procs, "-", "-", "-", "-", "-", "-", "-", "-", "failed");
            continue;
        }
        fprintf(f, "%-*s %6d %7s %14.0f %12.6f %12.6f %12.6f %12.6f %9llu %12llu %5s", w,
                exp_cell_name(c), c->procs, mesh, exp_cell_rate(c), exp_seconds(c->r.frame_ps),
                exp_seconds(c->r.render_ps), exp_seconds(c->r.compose_ps),
                exp_seconds(c->r.idle_ps), (unsigned long long)c->r.messages,
                (unsigned long long)c->r.bytes, c->r.fits ? "yes" : "no");
        if (c->auto_pick) fprintf(f, " %8s %14.6f", c->scheme, c->model_frame_s);
        fputc('\n', f);
    }
    if (sw->unknown[0]) fprintf(f, "auto: schemes the model does not know: %s\n", sw->unknown);
}

/* A number column: ",V" in the shortest form that reads back, or "," when
 * the cell has no such number. */
static void number_col(FILE *f, bool have, double v) {
    fputc(',', f);
    if (have) io_csv_number(f, v);
}

/* See experiments.h: Table 2's columns first, as `table2 --csv` writes
 * them, then the machine with its overrides, the swept key and the
 * sweep's own columns. */
void exp_sweep_print_csv_header(const exp_sweep *sw, FILE *f) {
    const char *key = sw->spec.set_key;
    fputs("scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits,machine,", f);
    if (key) {
        io_csv_field(f, key);
        fputc(',', f);
    }
    fputs(sw->has_auto ? "mesh,idle_s,messages,bytes,chosen,model_frame_s\n"
                       : "mesh,idle_s,messages,bytes\n",
          f);
}

/* See experiments.h: a cell that does not fit has no rate or times; a
 * failed one says so in `fits`. */
void exp_sweep_print_csv_row(const exp_sweep *sw, int i, FILE *f) {
    const exp_cell *c = &sw->cells[i];
    bool ran = c->r.status == 0, fits = ran && c->r.fits;
    io_csv_field(f, c->scene_name);
    fprintf(f, ",%s,%d", exp_cell_name(c), c->procs);
    number_col(f, fits, exp_cell_rate(c));
    number_col(f, fits, exp_seconds(c->r.frame_ps));
    number_col(f, fits, exp_seconds(c->r.render_ps));
    number_col(f, fits, exp_seconds(c->r.compose_ps));
    fprintf(f, ",%s,", !ran ? "failed" : fits ? "yes" : "no");
    io_csv_field(f, c->mc->name);
    if (sw->spec.set_key) {
        fputc(',', f);
        io_csv_field(f, value_of(sw, i));
    }
    if (!ran) { /* no numbers: the cell failed (exp_sweep_run names why) */
        fputs(",,,,", f);
    } else {
        fprintf(f, ",%dx%d", c->r.rows, c->r.cols);
        number_col(f, true, exp_seconds(c->r.idle_ps));
        fprintf(f, ",%llu,%llu", (unsigned long long)c->r.messages, (unsigned long long)c->r.bytes);
    }
    if (sw->has_auto) {
        fprintf(f, ",%s", c->auto_pick ? c->scheme : "");
        number_col(f, c->auto_pick, c->model_frame_s);
    }
    fputc('\n', f);
}

/* See experiments.h. */
void exp_sweep_print_csv(const exp_sweep *sw, FILE *f) {
    exp_sweep_print_csv_header(sw, f);
    for (int i = 0; i < sw->ncells; i++) exp_sweep_print_csv_row(sw, i, f);
}

/* See experiments.h: as many of the largest frames as there are workers. */
uint64_t exp_sweep_host_bytes(const exp_sweep *sw, int jobs) {
    uint64_t most = 0;
    for (int i = 0; i < sw->ncells; i++) {
        const exp_cell *c = &sw->cells[i];
        uint64_t b = exp_run_host_bytes(c->procs, c->rows, c->cols, c->scheme, &c->opt, c->s,
                                        c->width, c->height);
        if (b > most) most = b;
    }
    return most * (uint64_t)(jobs < sw->ncells ? jobs : sw->ncells);
}

/* See experiments.h. */
void exp_sweep_free(exp_sweep *sw) {
    free(sw->cells);
    free(sw->mcs);
    sw->cells = NULL;
    sw->mcs = NULL;
    sw->ncells = 0;
}
