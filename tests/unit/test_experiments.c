/* test_experiments.c: the experiments layer (experiments/experiments.h).
 *
 * Cells run by the worker pool give what comp_run gives, whatever the
 * number of workers; failures and frames that do not fit are told apart;
 * sweeps refuse bad grids before anything runs and name the machine each
 * value made; the paper's numbers; Table 2's summary and the fit's errors
 * on hand-made results; the fit finding a cost planted in its rates; the
 * bands and fit files, good and bad; the bands of a few cells; the serial
 * frame; the network's benchmarks.
 *
 * Small scenes and images throughout (teapot size 3, tree size 2, 64 x 64)
 * so that the whole file runs in a few seconds.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "experiments/experiments.h"
#include "tests/unit/scratch.h"

#define W 64
#define H 64

static machine_config mc;
static scene teapot, tree;

/* The machine file, two small scenes and a scratch directory per test. */
static void setup(void) {
    test_load_small(&mc, &teapot, &tree);
    test_scratch_begin("exp");
}

static void teardown(void) {
    scene_free(&teapot);
    scene_free(&tree);
    test_scratch_end();
}

/* A cell of s at W x H (rows, cols 0: the machine's default shape). */
static exp_cell cell(const scene *s, const char *scheme, int procs, int rows, int cols) {
    return (exp_cell){.s = s,
                      .scene_name = s->name,
                      .scheme = scheme,
                      .procs = procs,
                      .rows = rows,
                      .cols = cols,
                      .width = W,
                      .height = H};
}

/* Write text into the file `name` of the scratch directory; the path into buf. */
static const char *write_file(char *buf, size_t len, const char *name, const char *text) {
    test_in_scratch(buf, len, name);
    FILE *f = fopen(buf, "w");
    cr_assert_not_null(f, "%s", buf);
    fputs(text, f);
    cr_assert_eq(fclose(f), 0);
    return buf;
}

/* Whether two results hold the same numbers (and notes). */
static void expect_same_result(const exp_result *a, const exp_result *b, const char *what) {
    cr_expect_eq(a->status, b->status, "%s: status", what);
    cr_expect_eq(a->rows, b->rows, "%s: rows", what);
    cr_expect_eq(a->cols, b->cols, "%s: cols", what);
    cr_expect_eq(a->fits, b->fits, "%s: fits", what);
    cr_expect_eq(a->ntris, b->ntris, "%s: ntris", what);
    cr_expect_eq(a->frame_ps, b->frame_ps, "%s: frame_ps", what);
    cr_expect_eq(a->render_ps, b->render_ps, "%s: render_ps", what);
    cr_expect_eq(a->compose_ps, b->compose_ps, "%s: compose_ps", what);
    cr_expect_eq(a->idle_ps, b->idle_ps, "%s: idle_ps", what);
    cr_expect_eq(a->render_max_ps, b->render_max_ps, "%s: render_max_ps", what);
    cr_expect_eq(a->compose_max_ps, b->compose_max_ps, "%s: compose_max_ps", what);
    cr_expect_eq(a->messages, b->messages, "%s: messages", what);
    cr_expect_eq(a->bytes, b->bytes, "%s: bytes", what);
    cr_expect_eq(a->events, b->events, "%s: events", what);
    cr_expect_str_eq(a->note, b->note, "%s: note", what);
}

#define NCELLS 5

/* A few cells of both scenes, default and explicit shapes. */
static void some_cells(exp_cell *c) {
    c[0] = cell(&teapot, "dpfl", 4, 0, 0);
    c[1] = cell(&teapot, "dpfsl", 8, 0, 0);
    c[2] = cell(&tree, "dpf", 2, 0, 0);
    c[3] = cell(&tree, "dpfs", 4, 1, 4);
    c[4] = cell(&teapot, "bswap", 8, 2, 4);
}

/* A cell run by the pool holds what comp_run gives for the same frame,
 * and its rate is its triangles over its frame time. */
Test(experiments, cells_give_what_comp_run_gives, .init = setup, .fini = teardown) {
    exp_cell c[NCELLS];
    some_cells(c);
    cr_assert_eq(exp_run_cells(c, NCELLS, &mc, 1, NULL, true), 0);
    for (int i = 0; i < NCELLS; i++) {
        int rows = c[i].rows, cols = c[i].cols;
        if (!rows) cr_assert(machine_default_shape(&mc, c[i].procs, &rows, &cols));
        comp_config cfg = {.s = c[i].s,
                           .mc = &mc,
                           .rows = rows,
                           .cols = cols,
                           .scheme = c[i].scheme,
                           .width = W,
                           .height = H};
        comp_result res;
        char err[512];
        cr_assert_eq(comp_run(&cfg, &res, NULL, err, sizeof err), COMP_OK, "%s", err);
        const exp_result *r = &c[i].r;
        cr_expect_eq(r->status, 0, "%s: %s", c[i].scheme, r->note);
        cr_expect_eq(r->rows, rows);
        cr_expect_eq(r->cols, cols);
        cr_expect_eq(r->fits, res.fits);
        cr_expect_eq(r->ntris, res.ntris);
        cr_expect_eq(r->frame_ps, res.frame_ps, "%s: frame_ps", c[i].scheme);
        cr_expect_eq(r->render_ps, res.render_ps);
        cr_expect_eq(r->compose_ps, res.compose_ps);
        cr_expect_eq(r->idle_ps, res.idle_ps);
        cr_expect_eq(r->render_max_ps, res.render_max_ps);
        cr_expect_eq(r->compose_max_ps, res.compose_max_ps);
        cr_expect_eq(r->messages, res.messages);
        cr_expect_eq(r->bytes, res.bytes);
        cr_expect_eq(r->events, res.events);
        cr_expect_gt(r->frame_ps, 0);
        double rate = (double)res.ntris / ((double)res.frame_ps / 1e12);
        cr_expect_float_eq(exp_cell_rate(&c[i]), rate, 1e-9 * rate);
        comp_result_free(&res);
    }
}

/* One worker or two, cells in either order: every result lands in its
 * own cell's slot, the same to the picosecond. */
Test(experiments, the_pool_is_deterministic, .init = setup, .fini = teardown) {
    exp_cell one[NCELLS], two[NCELLS], rev[NCELLS];
    some_cells(one);
    some_cells(two);
    some_cells(rev);
    for (int i = 0; i < NCELLS; i++) rev[i] = one[NCELLS - 1 - i];
    cr_assert_eq(exp_run_cells(one, NCELLS, &mc, 1, NULL, true), 0);
    cr_assert_eq(exp_run_cells(two, NCELLS, &mc, 2, NULL, true), 0);
    cr_assert_eq(exp_run_cells(rev, NCELLS, &mc, 2, "rev ", true), 0);
    for (int i = 0; i < NCELLS; i++) {
        char what[64];
        snprintf(what, sizeof what, "cell %d (%s)", i, one[i].scheme);
        expect_same_result(&one[i].r, &two[i].r, what);
        expect_same_result(&one[i].r, &rev[NCELLS - 1 - i].r, what);
    }
    /* more workers than cells */
    exp_cell few[2];
    some_cells(rev);
    few[0] = rev[0];
    few[1] = rev[1];
    cr_assert_eq(exp_run_cells(few, 2, &mc, 8, NULL, true), 0);
    expect_same_result(&few[0].r, &one[0].r, "few 0");
    expect_same_result(&few[1].r, &one[1].r, "few 1");
}

/* A cell that cannot run fails alone, saying why; the others run; the
 * call says something failed, with one worker or two. */
Test(experiments, a_failing_cell_is_reported_and_the_rest_run, .init = setup, .fini = teardown) {
    for (int jobs = 1; jobs <= 2; jobs++) {
        exp_cell c[4] = {cell(&teapot, "dpfl", 4, 0, 0), cell(&teapot, "nosuch", 4, 0, 0),
                         cell(&teapot, "dpfl", 3, 0, 0), cell(&tree, "dpfsl", 2, 0, 0)};
        cr_expect_eq(exp_run_cells(c, 4, &mc, jobs, NULL, true), -1, "jobs=%d", jobs);
        cr_expect_eq(c[0].r.status, 0, "jobs=%d: %s", jobs, c[0].r.note);
        cr_expect_gt(c[0].r.frame_ps, 0);
        cr_expect_eq(c[3].r.status, 0, "jobs=%d: %s", jobs, c[3].r.note);
        cr_expect_gt(c[3].r.frame_ps, 0);
        cr_expect_eq(c[1].r.status, COMP_BAD_INPUT, "jobs=%d", jobs);
        cr_expect(strstr(c[1].r.note, "nosuch"), "jobs=%d: %s", jobs, c[1].r.note);
        cr_expect_eq(c[2].r.status, COMP_BAD_INPUT, "jobs=%d", jobs);
        cr_expect(strstr(c[2].r.note, "no default shape for 3"), "jobs=%d: %s", jobs, c[2].r.note);
        cr_expect_eq(exp_cell_rate(&c[1]), 0.0);
        cr_expect_eq(exp_cell_rate(&c[2]), 0.0);
    }
}

/* A cell on its own machine (here one whose nodes have 1000 bytes to
 * spare) runs on it, not on the run's: it does not fit, which is no
 * failure; its note says so and it has no rate. */
Test(experiments, a_cell_that_does_not_fit_has_run, .init = setup, .fini = teardown) {
    machine_config small = mc;
    char err[512], value[32];
    snprintf(value, sizeof value, "%llu",
             (unsigned long long)(mc.mem.node_bytes - mc.mem.reserve_bytes - 1000));
    cr_assert_eq(machine_config_set(&small, "memory.program_bytes", value, "test", err, sizeof err),
                 0, "%s", err);
    for (int jobs = 1; jobs <= 2; jobs++) {
        exp_cell c[2] = {cell(&teapot, "dpfl", 4, 0, 0), cell(&teapot, "dpfl", 4, 0, 0)};
        c[1].mc = &small;
        cr_assert_eq(exp_run_cells(c, 2, &mc, jobs, NULL, true), 0, "jobs=%d", jobs);
        cr_expect(c[0].r.fits);
        cr_expect_str_eq(c[0].r.note, "");
        cr_expect_gt(exp_cell_rate(&c[0]), 0);
        cr_expect_eq(c[1].r.status, 0);
        cr_expect_not(c[1].r.fits, "jobs=%d: the cell's own machine is used", jobs);
        cr_expect_neq(c[1].r.note[0], '\0', "a does-not-fit sentence");
        cr_expect_eq(exp_cell_rate(&c[1]), 0.0);
    }
}

/* Grids with an unknown scheme, an unknown or badly set machine key, a
 * processor count the machine has no shape for, or a shape the scheme
 * cannot use are refused before anything runs, with a message. */
Test(experiments, a_bad_sweep_is_refused, .init = setup, .fini = teardown) {
    static const struct {
        const char *scheme;
        int procs;
        const char *key, *value, *expect;
    } bad[] = {
        {"nosuch", 4, NULL, NULL, "nosuch"},
        {"dpfl", 4, "network.nosuch_key", "3", "nosuch_key: unknown key"},
        {"dpfl", 4, "nosection.key", "3", "[nosection]"},
        {"dpfl", 4, "network.header_bytes", "lots", "header_bytes: 'lots' is not a number"},
        {"dpfl", 4, "pixels.record_bytes", "0", "record_bytes: must be positive"},
        {"dpfl", 3, NULL, NULL, "names no shape for it"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        exp_sweep_spec spec = {.s = &teapot, .width = W, .height = H, .nschemes = 2, .nprocs = 2};
        spec.schemes[0] = "dpfsl";
        spec.schemes[1] = bad[i].scheme;
        spec.procs[0] = 2;
        spec.procs[1] = bad[i].procs;
        if (bad[i].key) {
            spec.set_key = bad[i].key;
            spec.set_values[0] = "16"; /* fine for the real keys */
            spec.set_values[1] = bad[i].value;
            spec.nvalues = 2;
        }
        exp_sweep sw;
        char err[512] = "";
        cr_expect_eq(exp_sweep_build(&sw, &spec, &mc, err, sizeof err), -1, "case %zu", i);
        cr_expect(strstr(err, bad[i].expect), "case %zu: '%s' not in '%s'", i, bad[i].expect, err);
        cr_expect_null(sw.cells, "case %zu: nothing kept", i);
        cr_expect_null(sw.mcs, "case %zu: nothing kept", i);
    }
    /* a scheme that refuses a shape: whichever registered scheme does */
    char why[256];
    for (int k = 0; k < comp_scheme_count(); k++) {
        if (comp_scheme_accepts(comp_scheme_name(k), 1, 2, why, sizeof why)) continue;
        exp_sweep_spec spec = {.s = &teapot, .nschemes = 1, .nprocs = 1};
        spec.schemes[0] = comp_scheme_name(k);
        spec.procs[0] = 2; /* 1x2 in delta.ini */
        exp_sweep sw;
        char err[512] = "";
        cr_expect_eq(exp_sweep_build(&sw, &spec, &mc, err, sizeof err), -1, "%s",
                     comp_scheme_name(k));
        cr_expect_neq(err[0], '\0');
    }
}

/* A sweep of pixels.record_bytes: one machine per value, named by its
 * setting; cells in the order values, schemes, processor counts; twice
 * the record size gives exactly twice the bytes and the same messages;
 * the CSV has the swept key's column. */
Test(experiments, a_sweep_over_a_machine_key, .init = setup, .fini = teardown) {
    exp_sweep_spec spec = {.s = &teapot,
                           .width = W,
                           .height = H,
                           .nschemes = 2,
                           .nprocs = 2,
                           .set_key = "pixels.record_bytes",
                           .nvalues = 2};
    spec.schemes[0] = "dpfl";
    spec.schemes[1] = "dpfsl";
    spec.procs[0] = 2;
    spec.procs[1] = 4;
    spec.set_values[0] = "8";
    spec.set_values[1] = "16";
    exp_sweep sw;
    char err[1024];
    cr_assert_eq(exp_sweep_build(&sw, &spec, &mc, err, sizeof err), 0, "%s", err);
    cr_assert_eq(sw.ncells, 8);
    cr_expect(strstr(sw.mcs[0].name, "[pixels.record_bytes=8]"), "%s", sw.mcs[0].name);
    cr_expect(strstr(sw.mcs[1].name, "[pixels.record_bytes=16]"), "%s", sw.mcs[1].name);
    cr_expect_eq(sw.mcs[0].pix.record_bytes, 8);
    cr_expect_eq(sw.mcs[1].pix.record_bytes, 16);
    cr_expect_eq(mc.pix.record_bytes, 12, "the given machine is left alone");
    for (int v = 0, i = 0; v < 2; v++)
        for (int k = 0; k < 2; k++)
            for (int p = 0; p < 2; p++, i++) {
                cr_expect_eq(sw.cells[i].mc, &sw.mcs[v], "cell %d", i);
                cr_expect_str_eq(sw.cells[i].scheme, spec.schemes[k], "cell %d", i);
                cr_expect_eq(sw.cells[i].procs, spec.procs[p], "cell %d", i);
            }
    cr_assert_eq(exp_sweep_run(&sw, 2, err, sizeof err), 0, "%s", err);
    for (int i = 0; i < 4; i++) {
        const exp_result *a = &sw.cells[i].r, *b = &sw.cells[i + 4].r;
        cr_expect_gt(a->bytes, 0);
        cr_expect_eq(b->bytes, 2 * a->bytes, "cell %d: %llu vs %llu", i,
                     (unsigned long long)b->bytes, (unsigned long long)a->bytes);
        cr_expect_eq(a->messages, b->messages, "cell %d", i);
        cr_expect_gt(b->frame_ps, a->frame_ps, "cell %d: more bytes take longer", i);
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    exp_sweep_print_csv(&sw, f);
    fclose(f);
    static const char head[] = "scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits,"
                               "machine,pixels.record_bytes,mesh,idle_s,messages,bytes\n";
    cr_expect(!strncmp(buf, head, sizeof head - 1), "Table 2's columns, then the sweep's: %s", buf);
    int lines = 0;
    for (char *p = buf; *p; p++) lines += *p == '\n';
    cr_expect_eq(lines, 9, "a header and 8 rows");
    /* the row of dpfsl on 4 nodes with 16-byte records: the machine with
     * its setting, then the value, then the mesh */
    char *row = NULL;
    for (char *p = strstr(buf, "\nteapot,dpfsl,4,"); p && !row;
         p = strstr(p + 1, "\nteapot,dpfsl,4,"))
        if (strstr(p, "record_bytes=16],16,2x2,") &&
            strstr(p, "record_bytes=16],16,2x2,") < strchr(p + 1, '\n'))
            row = p + 1;
    cr_expect_not_null(row, "%s", buf);
    if (row) cr_expect(strstr(row, ",yes,"), "the cell fits: %.120s", row);
    free(buf);
    exp_sweep_free(&sw);
    cr_expect_null(sw.cells);
}

/* The paper's Table 2 and memory limits as the paper prints them. */
Test(experiments, the_papers_numbers) {
    static const int procs[EXP_PAPER_NPROCS] = {8, 16, 32, 64, 128, 256, 512};
    for (int i = 0; i < EXP_PAPER_NPROCS; i++) cr_expect_eq(exp_paper_procs[i], procs[i]);
    static const double teapot_dpfsl[EXP_PAPER_NPROCS] = {109e3,  213e3,  404e3, 771e3,
                                                          1438e3, 2574e3, 3893e3};
    for (int i = 0; i < EXP_PAPER_NPROCS; i++) {
        double r = -1;
        cr_expect_eq(exp_paper_cell("teapot", "dpfsl", procs[i], &r), EXP_PAPER_RATE);
        cr_expect_eq(r, teapot_dpfsl[i], "teapot dpfsl P=%d: %g", procs[i], r);
        cr_expect_eq(exp_paper_rate("teapot", "dpfsl", procs[i]), teapot_dpfsl[i]);
    }
    cr_expect_eq(exp_paper_rate("teapot", "dpfl", 32), 415.6e3, "the misprint read as 415.6K");
    cr_expect_eq(exp_paper_rate("teapot", "dpfl", 8), 115e3);
    cr_expect_eq(exp_paper_rate("tree", "dpfl", 512), 3871e3);
    cr_expect_eq(exp_paper_rate("tree", "dpfsl", 8), 139e3);
    cr_expect_eq(exp_paper_cell("teapot", "dpfl", 32, NULL), EXP_PAPER_RATE, "rate may be NULL");
    /* the "-----" cells and the limit the text states */
    double r = -1;
    cr_expect_eq(exp_paper_cell("tree", "dpfl", 8, &r), EXP_PAPER_NO_FIT);
    cr_expect_eq(exp_paper_cell("tree", "dpfl", 16, &r), EXP_PAPER_NO_FIT);
    cr_expect_eq(exp_paper_cell("tree", "dpfsl", 4, &r), EXP_PAPER_NO_FIT);
    cr_expect_eq(r, -1, "no rate written for a cell that does not fit");
    cr_expect_eq(exp_paper_rate("tree", "dpfl", 8), 0.0);
    cr_expect_eq(exp_paper_cell("tree", "dpfl", 32, &r), EXP_PAPER_RATE);
    cr_expect_eq(r, 555e3);
    /* what the paper does not give */
    cr_expect_eq(exp_paper_cell("teapot", "dpf", 8, NULL), EXP_PAPER_NONE);
    cr_expect_eq(exp_paper_cell("teapot", "dpfs", 64, NULL), EXP_PAPER_NONE);
    cr_expect_eq(exp_paper_cell("teapot", "dpfsl", 4, NULL), EXP_PAPER_NONE);
    cr_expect_eq(exp_paper_cell("teapot", "dpfsl", 24, NULL), EXP_PAPER_NONE);
    cr_expect_eq(exp_paper_cell("tetra", "dpfsl", 8, NULL), EXP_PAPER_NONE);
    cr_expect_eq(exp_paper_rate("teapot", "dpf", 8), 0.0);
    /* the limits, each one a NO_FIT cell */
    for (int k = 0; k < EXP_PAPER_NLIMITS; k++)
        cr_expect_eq(exp_paper_cell(exp_paper_limits[k].scene, exp_paper_limits[k].scheme,
                                    exp_paper_limits[k].procs, NULL),
                     EXP_PAPER_NO_FIT, "limit %d", k);
    cr_expect_str_eq(exp_paper_limits[2].scene, "tree");
    cr_expect_str_eq(exp_paper_limits[2].scheme, "dpfsl");
    cr_expect_eq(exp_paper_limits[2].procs, 4);
}

/* The error a hand-made cell was given (rate = paper x (1 + e)). */
static double planted_error(int si, int ki, int pi) {
    return ((si * 13 + ki * 5 + pi * 3) % 11 - 5) / 100.0;
}

/* exp_t2_summarize on a hand-made table: the mean and max |error| over
 * the cells the paper gives a rate for (each scene too), the rates whose
 * cell does not fit counted apart, DPF, DPFS and the "-----" cells left
 * out, the limits that hold; the text and CSV say the same. */
Test(experiments, table2_summary_of_a_hand_made_table) {
    static exp_t2 t;
    memset(&t, 0, sizeof t);
    t.machine = "hand made";
    double sum = 0, sum_scene[2] = {0}, mx = 0, mx_scene[2] = {0};
    int n = 0, n_scene[2] = {0};
    for (int si = 0; si < EXP_T2_NSCENES; si++)
        for (int ki = 0; ki < EXP_T2_NSCHEMES; ki++)
            for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
                exp_cell *c = exp_t2_cell(&t, si, ki, pi);
                c->scene_name = exp_t2_scenes[si];
                c->scheme = exp_t2_schemes[ki];
                c->procs = exp_paper_procs[pi];
                c->r.fits = true;
                c->r.ntris = 1000000;
                double p = exp_paper_rate(c->scene_name, c->scheme, c->procs);
                double e = planted_error(si, ki, pi);
                double rate = p > 0 ? p * (1 + e) : 7e6; /* far off where none counts */
                c->r.frame_ps = (sim_time)llround(1e6 * 1e12 / rate);
                if (si == 0 && ki == 0 && pi == 3) { /* teapot dpfl 64 does not fit */
                    c->r.fits = false;
                    continue;
                }
                if (p <= 0) continue;
                double a = fabs(e);
                sum += a;
                sum_scene[si] += a;
                n++;
                n_scene[si]++;
                if (a > mx) mx = a;
                if (a > mx_scene[si]) mx_scene[si] = a;
            }
    cr_assert_eq(n, 25, "the paper's 26 rates but one");
    t.limits[0].r.fits = false;
    t.limits[1].r.fits = true;
    t.limits[2].r.fits = false;
    exp_t2_summary s;
    exp_t2_summarize(&t, &s);
    cr_expect_eq(s.n, 25);
    cr_expect_eq(s.n_scene[0], 13);
    cr_expect_eq(s.n_scene[1], 12);
    cr_expect_float_eq(s.mean_abs, sum / n, 1e-9);
    cr_expect_float_eq(s.max_abs, mx, 1e-9);
    for (int si = 0; si < 2; si++) {
        cr_expect_float_eq(s.mean_scene[si], sum_scene[si] / n_scene[si], 1e-9, "scene %d", si);
        cr_expect_float_eq(s.max_scene[si], mx_scene[si], 1e-9, "scene %d", si);
    }
    cr_expect_eq(s.limits_held, 2);
    cr_expect_eq(s.rates_not_fitting, 1);

    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    exp_t2_print_text(&t, f);
    fclose(f);
    char line[160];
    snprintf(line, sizeof line,
             "Against the paper: 25 rates, mean |error| %.2f%%, max |error| "
             "%.2f%%",
             100 * sum / n, 100 * mx);
    cr_expect(strstr(buf, line), "'%s' not in\n%s", line, buf);
    cr_expect(strstr(buf, "Memory: 2 of the paper's 3 limits hold"), "%s", buf);
    cr_expect(strstr(buf, "some configurations the paper gives a rate for do not fit"), "%s", buf);
    free(buf);

    buf = NULL;
    f = open_memstream(&buf, &len);
    exp_t2_print_csv(&t, f);
    fclose(f);
    cr_expect(!strncmp(buf,
                       "scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits,"
                       "machine\n",
                       66),
              "%s", buf);
    cr_expect(strstr(buf, "\nteapot,dpfl,64,,,,,no,hand made\n"), "%s", buf);
    int lines = 0;
    for (char *p = buf; *p; p++) lines += *p == '\n';
    cr_expect_eq(lines, 1 + EXP_T2_NCELLS);
    free(buf);

    buf = NULL;
    f = open_memstream(&buf, &len);
    exp_t2_print_markdown(&t, f);
    fclose(f);
    cr_expect(strstr(buf, "| **Teapot** |") && strstr(buf, "| **Tree** |"), "%s", buf);
    free(buf);
}

/* The fit's cells are Table 2's rates of the scenes added (26 for both),
 * and their errors are |simulated / paper - 1|, 1 for a cell that does
 * not fit or did not run. */
Test(experiments, fit_cells_and_their_errors, .init = setup, .fini = teardown) {
    static exp_fit_cells fc;
    memset(&fc, 0, sizeof fc);
    exp_fit_cells_add(&fc, &teapot, "teapot");
    cr_expect_eq(fc.n, 14);
    exp_fit_cells_add(&fc, &tree, "tree");
    cr_assert_eq(fc.n, 26);
    for (int i = 0; i < fc.n; i++) {
        const exp_cell *c = &fc.cell[i];
        cr_expect(!strcmp(c->scheme, "dpfl") || !strcmp(c->scheme, "dpfsl"), "%s", c->scheme);
        cr_expect_eq(c->s, i < 14 ? &teapot : &tree);
        cr_expect_eq(fc.paper[i], exp_paper_rate(c->scene_name, c->scheme, c->procs), "cell %d", i);
        cr_expect_gt(fc.paper[i], 0);
    }
    double sum = 0, mx = 0;
    for (int i = 0; i < fc.n; i++) {
        exp_cell *c = &fc.cell[i];
        double e = ((i * 7) % 9 - 4) / 100.0;
        c->r.fits = true;
        c->r.ntris = 500000;
        c->r.frame_ps = (sim_time)llround(500000 * 1e12 / (fc.paper[i] * (1 + e)));
        if (i == 5) c->r.fits = false;
        if (i == 17) c->r.status = COMP_FAILED;
        double a = i == 5 || i == 17 ? 1.0 : fabs(e);
        sum += a;
        if (a > mx) mx = a;
    }
    double mean, max;
    exp_fit_cells_errors(&fc, &mean, &max);
    cr_expect_float_eq(mean, sum / fc.n, 1e-9);
    cr_expect_float_eq(max, mx, 1e-9);
    cr_expect_eq(max, 1.0);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    exp_fit_cells_print(&fc, f, "  ");
    fclose(f);
    char line[128];
    snprintf(line, sizeof line, "  mean |error| %.2f%%, max |error| 100.00%% (26 rates)\n",
             100 * sum / fc.n);
    cr_expect(strstr(buf, line), "'%s' not in\n%s", line, buf);
    free(buf);
    static exp_fit_cells none;
    memset(&none, 0, sizeof none);
    exp_fit_cells_errors(&none, &mean, &max);
    cr_expect_eq(mean, 0.0);
    cr_expect_eq(max, 0.0);
}

/* The fit finds a planted cost: rates simulated with the vertex
 * transform at 300 cycles stand for the paper's, the fit starts from the
 * count (200) with a weak pull toward it, and lands near 300; the cells
 * are left as the fitted machine runs them, and exp_fit_apply puts the
 * cost in the machine file's place. */
Test(experiments, the_fit_finds_a_planted_cost, .init = setup, .fini = teardown, .timeout = 60) {
    char path[300], err[1024] = "";
    write_file(path, sizeof path, "fit.ini",
               "[fit]\nrate_error = 0.0001\n\n[vertex_transform_cycles]\nmin = 80\n"
               "count = 200\nmax = 500\n");
    static exp_fit_spec spec;
    cr_assert_eq(exp_fit_read(path, &mc, &spec, err, sizeof err), 0, "%s", err);
    machine_mcycles before = machine_cost_find(&mc, "vertex_transform_cycles")->value;
    machine_config truth = mc;
    cr_assert_eq(
        machine_config_set(&truth, "costs.vertex_transform_cycles", "300", "test", err, sizeof err),
        0, "%s", err);
    static exp_fit_cells fc;
    memset(&fc, 0, sizeof fc);
    fc.n = 3;
    fc.cell[0] = cell(&teapot, "dpfl", 2, 0, 0);
    fc.cell[1] = cell(&teapot, "dpfsl", 4, 0, 0);
    fc.cell[2] = cell(&tree, "dpfl", 8, 0, 0);
    cr_assert_eq(exp_fit_cells_run(&fc, &truth, 2), 0);
    for (int i = 0; i < fc.n; i++) {
        fc.paper[i] = exp_cell_rate(&fc.cell[i]);
        cr_assert_gt(fc.paper[i], 0);
    }
    double mean, max;
    cr_assert_eq(exp_fit_cells_run(&fc, &mc, 2), 0);
    exp_fit_cells_errors(&fc, &mean, &max);
    cr_assert_gt(mean, 0.05, "the machine's own cost is far off: %g", mean);
    exp_fit_outcome out;
    cr_assert_eq(exp_fit(&spec, &mc, &fc, 2, 30, "fit test", &out, err, sizeof err), 0, "%s", err);
    cr_expect(fabs(out.cost[0] - 300) < 1, "fitted %.3f cycles", out.cost[0]);
    cr_expect_not(out.at_bound[0]);
    cr_expect_geq(out.iterations, 1);
    cr_expect_geq(out.runs, 2 * fc.n * out.iterations);
    cr_expect_eq(out.cost[0], llround(out.cost[0] * 1000) / 1000.0, "to a thousandth");
    exp_fit_cells_errors(&fc, &mean, &max);
    cr_expect_lt(max, 0.01, "the cells hold the fitted run: %g", max);
    machine_config fitted;
    exp_fit_apply(&spec, &out, &mc, &fitted);
    const machine_cost *c = machine_cost_find(&fitted, "vertex_transform_cycles");
    cr_assert_not_null(c);
    cr_expect_eq(c->value, (machine_mcycles)llround(out.cost[0] * 1000));
    cr_expect_eq(machine_cost_find(&mc, "vertex_transform_cycles")->value, before,
                 "the base machine is left alone");
}

/* machine/bands.ini reads whole; bad bands files are refused with the
 * file and the line. */
Test(experiments, bands_files_good_and_bad, .init = setup, .fini = teardown) {
    static exp_bands b;
    char err[1024] = "";
    cr_assert_eq(exp_bands_read("machine/bands.ini", &mc, &b, err, sizeof err), 0, "%s", err);
    cr_expect_eq(b.nkeys, 20);
    cr_expect_str_eq(b.keys[0].name, "memory.reserve_bytes");
    cr_expect_str_eq(b.keys[0].lo, "1048576");
    cr_expect_str_eq(b.keys[0].hi, "3145728");
    cr_expect_eq(b.keys[0].line, 11);
    cr_expect_str_eq(b.keys[1].name, "memory.frame_pixel_bytes");
    cr_expect_eq(b.keys[1].line, 16);
    cr_expect_str_eq(b.keys[b.nkeys - 1].name, "pixels.record_bytes");
    cr_expect_str_eq(b.path, "machine/bands.ini");

    static const struct {
        const char *text, *expect;
    } bad[] = {
        {"[network.header_bytes]\nmin = 8\nfoo = 3\n",
         ":3: [network.header_bytes] foo: unknown key"},
        {"[network.header_bytes]\nmin = 8\n\n[nx.probe_cycles]\nmin = 40\nmax = 400\n",
         ":1: [network.header_bytes]: needs min and max"},
        {"; why\n[nx.probe_cycles]\nmax = 400\n", ":2: [nx.probe_cycles]: needs min and max"},
        {"[network.header_bytes]\nmin = 8\nmax = lots\n",
         ":3: [network] header_bytes: 'lots' is not a number"},
        {"[network.no_such_key]\nmin = 1\nmax = 2\n", ":2: [network] no_such_key: unknown key"},
        {"[pixels.record_bytes]\nmin = 0\nmax = 16\n",
         ":2: [pixels] record_bytes: must be positive"},
        {"[network.header_bytes]\nmin = 8\nmax = 16\nthis line is not ini\n", ":4: expected"},
        {"; nothing but a comment\n", ": no keys"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char path[300], name[32], want[400];
        snprintf(name, sizeof name, "bad%zu.ini", i);
        write_file(path, sizeof path, name, bad[i].text);
        err[0] = '\0';
        cr_expect_eq(exp_bands_read(path, &mc, &b, err, sizeof err), -1, "case %zu", i);
        snprintf(want, sizeof want, "%s%s", path, bad[i].expect);
        cr_expect(!strncmp(err, want, strlen(want)), "case %zu: expected '%s...', got '%s'", i,
                  want, err);
    }
    char missing[300];
    snprintf(missing, sizeof missing, "%s/none.ini", test_scratch);
    cr_expect_eq(exp_bands_read(missing, &mc, &b, err, sizeof err), -1);
    cr_expect(strstr(err, missing) && strstr(err, "cannot open a bands file"), "%s", err);
}

/* machine/calibrate.ini reads whole; bad fit files are refused with the
 * file and the line. */
Test(experiments, fit_files_good_and_bad, .init = setup, .fini = teardown) {
    static exp_fit_spec s;
    char err[1024] = "";
    cr_assert_eq(exp_fit_read("machine/calibrate.ini", &mc, &s, err, sizeof err), 0, "%s", err);
    cr_expect_eq(s.nkeys, 8);
    cr_expect_float_eq(s.rate_error, 0.02, 1e-15);
    cr_expect_str_eq(s.keys[0].key, "vertex_transform_cycles");
    cr_expect_eq(s.keys[0].lo, 80);
    cr_expect_eq(s.keys[0].count, 200);
    cr_expect_eq(s.keys[0].hi, 500);
    cr_expect_eq(s.keys[0].line, 22);
    cr_expect_str_eq(s.keys[7].key, "pixel_merge_cycles");
    for (int j = 0; j < s.nkeys; j++) {
        cr_expect(s.keys[j].lo < s.keys[j].count && s.keys[j].count < s.keys[j].hi, "%s",
                  s.keys[j].key);
        machine_config probe = mc;
        cr_expect_not_null(machine_cycles_field(&probe, s.keys[j].key), "%s", s.keys[j].key);
    }

    static const struct {
        const char *text, *expect;
    } bad[] = {
        {"[pixel_merge_cycles]\nmin = 6\ncount = 15\nmax = 40\n", ": [fit] rate_error: missing"},
        {"[fit]\nrate_error = 1.5\n", ":2: [fit] rate_error: '1.5'"},
        {"[fit]\nspeed = 3\n", ":2: [fit] speed: unknown key"},
        {"[fit]\nrate_error = 0.02\n", ": no free keys"},
        {"[fit]\nrate_error = 0.02\n\n[pixel_merge_cycles]\nmin = 20\ncount = 15\nmax = 40\n",
         ":4: [pixel_merge_cycles]: needs min < count < max"},
        {"[fit]\nrate_error = 0.02\n[pixel_merge_cycles]\nmin = 6\nmax = 40\n",
         ":3: [pixel_merge_cycles]: needs min < count < max"},
        {"[fit]\nrate_error = 0.02\n[pixel_merge_cycles]\nmin = -6\n",
         ":4: [pixel_merge_cycles] min: '-6' (expected a positive number"},
        {"[fit]\nrate_error = 0.02\n[pixel_merge_cycles]\nmin = 6\nspeed = 3\n",
         ":5: [pixel_merge_cycles] speed: unknown key"},
        {"[fit]\nrate_error = 0.02\n\n\n[header_bytes]\nmin = 6\n",
         ":5: [header_bytes]: not a _cycles key"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char path[300], name[32], want[400];
        snprintf(name, sizeof name, "fit%zu.ini", i);
        write_file(path, sizeof path, name, bad[i].text);
        err[0] = '\0';
        cr_expect_eq(exp_fit_read(path, &mc, &s, err, sizeof err), -1, "case %zu", i);
        snprintf(want, sizeof want, "%s%s", path, bad[i].expect);
        cr_expect(!strncmp(err, want, strlen(want)), "case %zu: expected '%s...', got '%s'", i,
                  want, err);
    }
    char missing[300];
    snprintf(missing, sizeof missing, "%s/none.ini", test_scratch);
    cr_expect_eq(exp_fit_read(missing, &mc, &s, err, sizeof err), -1);
    cr_expect(strstr(err, missing) && strstr(err, "cannot open a fit file"), "%s", err);
}

/* The bands of three cells for two keys: the record size moves every
 * rate (smaller records, faster frames) and is the widest key; the
 * program size at its top end leaves no memory, which flips the fit but
 * gives no rate. */
Test(experiments, bands_of_a_few_cells, .init = setup, .fini = teardown) {
    char path[300], text[256], err[1024] = "";
    snprintf(text, sizeof text,
             "[memory.program_bytes]\nmin = %llu\nmax = %llu\n\n"
             "[pixels.record_bytes]\nmin = 8\nmax = 16\n",
             (unsigned long long)mc.mem.program_bytes,
             (unsigned long long)(mc.mem.node_bytes - mc.mem.reserve_bytes - 1000));
    write_file(path, sizeof path, "bands.ini", text);
    static exp_bands b;
    cr_assert_eq(exp_bands_read(path, &mc, &b, err, sizeof err), 0, "%s", err);
    cr_assert_eq(b.nkeys, 2);
    exp_cell c[3] = {cell(&teapot, "dpfl", 4, 0, 0), cell(&teapot, "dpfsl", 8, 0, 0),
                     cell(&tree, "dpfl", 2, 0, 0)};
    cr_assert_eq(exp_run_cells(c, 3, &mc, 2, NULL, true), 0);
    exp_cell_band band[3];
    cr_assert_eq(exp_bands_run(&b, &mc, c, 3, 2, true, band, err, sizeof err), 0, "%s", err);
    for (int i = 0; i < 3; i++) {
        double nominal = exp_cell_rate(&c[i]);
        cr_expect_gt(nominal, 0);
        cr_expect_lt(band[i].lo, nominal, "cell %d: 16-byte records are slower", i);
        cr_expect_gt(band[i].hi, nominal, "cell %d: 8-byte records are faster", i);
        cr_expect_eq(band[i].widest, 1, "cell %d: the record size", i);
        cr_expect_eq(band[i].fit_flip, 0, "cell %d: the program size flips the fit", i);
        /* the band's ends are the runs at 8 and 16 bytes */
        machine_config v = mc;
        cr_assert_eq(machine_config_set(&v, "pixels.record_bytes", "16", "test", err, sizeof err),
                     0, "%s", err);
        exp_cell one = c[i];
        one.mc = &v;
        cr_assert_eq(exp_run_cells(&one, 1, &mc, 1, NULL, true), 0);
        cr_expect_eq(band[i].lo, exp_cell_rate(&one), "cell %d", i);
    }
    /* a key's value that the machine refuses at run time is an error */
    static exp_bands worse;
    worse = b;
    snprintf(worse.keys[1].hi, sizeof worse.keys[1].hi, "none");
    cr_expect_eq(exp_bands_run(&worse, &mc, c, 3, 1, true, band, err, sizeof err), -1);
    cr_expect(strstr(err, "record_bytes: 'none' is not a number"), "%s", err);
}

/* exp_render draws what the renderer draws on its own (same hash, counts,
 * far plane, active pixels), keeps the aspect ratio given one side, and
 * refuses sizes out of range. */
Test(experiments, the_serial_frame_is_the_renderers, .init = setup, .fini = teardown) {
    const scene *sc[2] = {&teapot, &tree};
    char err[512];
    for (int k = 0; k < 2; k++) {
        exp_serial out;
        cr_assert_eq(exp_render(sc[k], W, H, &out, err, sizeof err), 0, "%s", err);
        rast_ctx *ctx = rast_prepare(sc[k], W, H, err, sizeof err);
        cr_assert_not_null(ctx, "%s", err);
        rast_frame f;
        cr_assert_eq(rast_frame_init(&f, W, H), 0);
        rast_counts cnt;
        memset(&cnt, 0, sizeof cnt);
        rast_frame_clear(&f, &cnt);
        rast_target t = {.frame = &f};
        cr_assert_eq(rast_draw(ctx, NULL, sc[k]->ntris, &t, &cnt), 0);
        cr_expect_eq(out.hash, rast_frame_hash(&f), "%s", sc[k]->name);
        cr_expect_eq(out.hash, rast_frame_hash(&out.frame));
        cr_expect_eq(memcmp(&out.counts, &cnt, sizeof cnt), 0, "%s: counts", sc[k]->name);
        cr_expect_eq(out.far, rast_ctx_far(ctx));
        size_t active = 0;
        for (int i = 0; i < W * H; i++) active += f.key[i] != RAST_KEY_EMPTY;
        cr_expect_eq(out.active, active);
        cr_expect_gt(active, 0);
        cr_expect_lt(active, (size_t)W * H);
        cr_expect_geq(out.host_seconds, 0);
        rast_ctx_free(ctx);
        rast_frame_free(&f);
        rast_frame_free(&out.frame);
    }
    /* one side given: the view's aspect ratio, rounded */
    exp_serial out;
    const scene_view *v = &teapot.view;
    cr_assert_eq(exp_render(&teapot, 50, 0, &out, err, sizeof err), 0, "%s", err);
    cr_expect_eq(out.frame.width, 50);
    cr_expect_eq(out.frame.height, (int)(((long long)50 * v->height + v->width / 2) / v->width));
    rast_frame_free(&out.frame);
    cr_assert_eq(exp_render(&teapot, 0, 30, &out, err, sizeof err), 0, "%s", err);
    cr_expect_eq(out.frame.height, 30);
    cr_expect_eq(out.frame.width, (int)(((long long)30 * v->width + v->height / 2) / v->height));
    rast_frame_free(&out.frame);
    err[0] = '\0';
    cr_expect_eq(exp_render(&teapot, RAST_MAX_SIDE + 1, 10, &out, err, sizeof err), -2);
    cr_expect(strstr(err, "image size"), "%s", err);
    cr_expect_eq(exp_render(&teapot, -4, 10, &out, err, sizeof err), -2);
    /* the heap a frame asks for grows with the nodes and the image */
    size_t one = exp_run_heap_bytes(1, &teapot, W, H);
    cr_expect_gt(exp_run_heap_bytes(8, &teapot, W, H), one);
    cr_expect_gt(exp_run_heap_bytes(1, &teapot, 2 * W, 2 * H), one);
    cr_expect_eq(exp_run_heap_bytes(1, &teapot, 0, 0),
                 exp_run_heap_bytes(1, &teapot, v->width, v->height));
}

/* The host estimate counts the messages a node of the scheme can hold:
 * P - 1 for direct send, the rounds' k - 1 for radix-k given its factors,
 * R + C for the DPF family, so that a 16,384-node DPFSL frame fits the default 4 GiB
 * and a 16,384-node direct send does not. */
Test(experiments, the_host_estimate_counts_what_a_scheme_holds, .init = setup, .fini = teardown) {
    const uint64_t gib = (uint64_t)1 << 30;
    comp_options none = {0}, k = {.nk = 2, .k = {128, 128}}, all = {.nk = 1, .k = {16384}};
    uint64_t dpfsl = exp_run_host_bytes(16384, 128, 128, "dpfsl", &none, &teapot, 512, 512);
    uint64_t direct = exp_run_host_bytes(16384, 128, 128, "direct", &none, &teapot, 512, 512);
    cr_expect_lt(dpfsl, 4 * gib);
    cr_expect_gt(direct, 32 * gib);
    /* radix-k: the rounds' k - 1 summed (one round of P is direct send) */
    cr_expect_eq(exp_run_host_bytes(16384, 128, 128, "radixk", &all, &teapot, 512, 512), direct);
    cr_expect_lt(exp_run_host_bytes(16384, 128, 128, "radixk", &k, &teapot, 512, 512), dpfsl);
    cr_expect_eq(exp_run_host_bytes(16384, 128, 128, "radixk", &none, &teapot, 512, 512), dpfsl);
    /* an unchosen shape counts the widest default one (C = 2R: 3 sqrt(P / 2)) */
    cr_expect_geq(exp_run_host_bytes(8192, 0, 0, "dpfsl", &none, &teapot, 512, 512),
                  exp_run_host_bytes(8192, 64, 128, "dpfsl", &none, &teapot, 512, 512));
    cr_expect_geq(exp_run_host_bytes(8192, 64, 128, "dpfsl", &none, &teapot, 512, 512),
                  exp_run_host_bytes(8192, 64, 128, "bswap", &none, &teapot, 512, 512));
}

/* Ping-pong: one-way times grow with the message and, by exactly the
 * router delay a hop, with the distance; the exchange's phases take time,
 * with cols - 1 and rows - 1 partners, and load some mesh channel. */
Test(experiments, the_networks_benchmarks, .init = setup, .fini = teardown) {
    const uint64_t sizes[3] = {0, 1024, 65536};
    sim_time near[3], far[3];
    char err[1024];
    cr_assert_eq(exp_pingpong(&mc, 1, sizes, 3, near, err, sizeof err), 0, "%s", err);
    cr_assert_eq(exp_pingpong(&mc, 4, sizes, 3, far, err, sizeof err), 0, "%s", err);
    for (int s = 0; s < 3; s++) {
        cr_expect_gt(near[s], 0);
        if (s) cr_expect_gt(near[s], near[s - 1], "size %d", s);
        cr_expect_eq(far[s] - near[s], 3 * mc.net.router_delay_ps, "size %llu: %lld",
                     (unsigned long long)sizes[s], (long long)(far[s] - near[s]));
    }
    /* a slower network, slower ping-pong */
    machine_config slow = mc;
    cr_assert_eq(
        machine_config_set(&slow, "network.router_delay_ps", "150000", "test", err, sizeof err), 0,
        "%s", err);
    sim_time slow_far[3];
    cr_assert_eq(exp_pingpong(&slow, 4, sizes, 3, slow_far, err, sizeof err), 0, "%s", err);
    cr_expect_eq(slow_far[0] - far[0], 4 * 50000);

    exp_exchange x;
    cr_assert_eq(exp_exchange_run(&mc, 2, 4, 4096, &x, err, sizeof err), 0, "%s", err);
    cr_expect_eq(x.partners[0], 3);
    cr_expect_eq(x.partners[1], 1);
    cr_expect_gt(x.span[0], 0);
    cr_expect_gt(x.span[1], 0);
    cr_expect_gt(x.span[0], x.span[1], "three partners take longer than one");
    cr_expect_str_neq(x.busiest, "none");
    cr_expect_gt(x.busiest_ps, 0);
    cr_expect_geq(x.end_ps, x.span[0] + x.span[1]);
    cr_expect_gt(x.events, 0);
    exp_exchange y;
    cr_assert_eq(exp_exchange_run(&mc, 2, 4, 4096, &y, err, sizeof err), 0, "%s", err);
    cr_expect_eq(memcmp(&x, &y, sizeof x), 0, "the same run twice");
}

/* A sweep's scheme item NAME+rle is NAME with --rle, named so in its
 * outputs; an unknown name or variant is none. */
Test(experiments, scheme_variants) {
    comp_options o = {0};
    cr_expect_str_eq(exp_scheme_variant("bswap", &o), "bswap");
    cr_expect(!o.rle);
    cr_expect_str_eq(exp_scheme_variant("hybrid+rle", &o), "hybrid");
    cr_expect(o.rle);
    comp_options p = {0};
    cr_expect_null(exp_scheme_variant("bswap+zip", &p));
    cr_expect_null(exp_scheme_variant("+rle", &p));
    cr_expect_null(exp_scheme_variant("nosuch+rle", &p));
    cr_expect(!p.rle);
}
