/* test_model.c: the performance model's terms on closed cases (one
 * triangle, one and two nodes), its serial pass, and its choice.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "compose/costs.h"
#include "experiments/model.h"
#include "scenes/nff.h"

#define HEAD                                                                                       \
    "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 48\n"                    \
    "l 0 0 5\nf 1 0.5 0 0.7 0.3 20 0 1\n"

static machine_config mc;

/* The Delta's machine file. */
static void setup(void) {
    char err[512];
    cr_assert_eq(machine_config_load("machine/delta.ini", &mc, err, sizeof err), 0, "%s", err);
}

/* A scene from NFF text, measured. */
static void measure(const char *text, scene *s, exp_mstats *st) {
    char err[512];
    cr_assert_eq(scene_nff_read_mem("m.nff", text, strlen(text), false, s, err, sizeof err), 0,
                 "%s", err);
    cr_assert_eq(exp_mstats_measure(s, 0, 0, st, err, sizeof err), 0, "%s", err);
}

/* The price of a count in cycles. */
static double cyc(const char *count) {
    machine_mcycles p[64];
    char err[256];
    cr_assert_eq(comp_costs_resolve(&mc, p, err, sizeof err), 0, "%s", err);
    return comp_count_price(p, count) / 1000.0;
}

/* A model that must succeed. */
static exp_model eval(const exp_mstats *st, const char *scheme, int rows, int cols) {
    exp_model m;
    char err[512];
    cr_assert_eq(exp_model_eval(st, &mc, scheme, rows, cols, 0, NULL, &m, err, sizeof err), 0,
                 "%s %dx%d: %s", scheme, rows, cols, err);
    return m;
}

static const char one_tri[] = HEAD "p 3\n-1 -1 0\n1 -1 0\n0 1 0\n";
/* triangle 0 (node 0's) on the right half, triangle 1 (node 1's) on the
 * left: on a 1 x 2 mesh each node owns the other's pixels */
static const char two_tris[] = HEAD "p 3\n0.5 0 0\n1.5 0 0\n1 1 0\n"
                                    "p 3\n-1.5 -1 0\n-0.5 -1 0\n-1 0 0\n";

Test(model, serial_pass_of_one_triangle, .init = setup) {
    scene s;
    exp_mstats st;
    measure(one_tri, &s, &st);
    cr_assert_eq(st.ntris, 1);
    cr_assert_eq(st.width, 64);
    cr_assert_eq(st.height, 48);
    cr_assert_eq(st.tri[0].verts, 3);
    cr_assert_eq(st.tri[0].setups, 1);
    cr_assert_gt(st.tri[0].frags, 100);
    /* one triangle: every fragment on its own pixel */
    cr_assert_eq(st.fragments, st.tri[0].frags);
    cr_assert_eq(st.active, st.tri[0].frags);
    cr_assert_eq(st.max_depth, 1);
    cr_assert_lt(st.bx0, st.bx1);
    exp_mstats_free(&st);
    scene_free(&s);
}

/* One node, one triangle: the frame is the sum of the counted work at the
 * machine's prices, nothing sent. */
Test(model, one_node_is_the_priced_render, .init = setup) {
    scene s;
    exp_mstats st;
    measure(one_tri, &s, &st);
    const exp_mtri *t = &st.tri[0];
    double WH = 64.0 * 48, f = t->frags;
    double geo = cyc("tris_in") + cyc("verts_transformed") * t->verts +
                 cyc("light_apps") * t->lights + cyc("light_spec_apps") * t->specs +
                 cyc("tris_setup") * t->setups + cyc("spans") * t->spans;
    double full = cyc("tris_walked") + cyc("pix_cleared") * WH + geo +
                  f * (cyc("pix_tested") + cyc("pix_written"));
    double s_cyc = 1.0 / (double)mc.cpu.clock_hz;
    exp_model dpf = eval(&st, "dpf", 1, 1);
    /* DPF scans the full frame, then its strip (here the same frame) */
    double want = (full + 2 * cyc("pix_scanned") * WH) * s_cyc;
    cr_assert_float_eq(dpf.frame_s, want, 1e-12, "%.9g, not %.9g", dpf.frame_s, want);
    cr_assert_float_eq(dpf.compose_s, 0, 1e-15);
    cr_assert_eq(dpf.messages, 0);
    cr_assert_eq(dpf.bytes, 0);
    /* DPFS alone: its region is the frame, no polls, nothing appended */
    exp_model dpfs = eval(&st, "dpfs", 1, 1);
    cr_assert_float_eq(dpfs.render_s, full * s_cyc, 1e-12);
    exp_mstats_free(&st);
    scene_free(&s);
}

/* Two nodes: every two-phase scheme sends one message each way, binary
 * swap one round, and the frame is the render plus at least a message's
 * NX software. */
Test(model, two_nodes_send_one_message_each, .init = setup) {
    scene s;
    exp_mstats st;
    measure(two_tris, &s, &st);
    double s_cyc = 1.0 / (double)mc.cpu.clock_hz;
    double nx = (mc.nx.send_overhead + mc.nx.recv_overhead) / 1000.0 * s_cyc;
    const char *names[] = {"dpf", "dpfl", "direct", "bswap", "dpfs", "dpfsl", "radixk", "swap23"};
    for (int i = 0; i < 8; i++) {
        exp_model m = eval(&st, names[i], 1, 2);
        cr_assert_eq(m.messages, 2, "%s: %g messages", names[i], m.messages);
        cr_assert_gt(m.compose_s, nx, "%s: compose %g s", names[i], m.compose_s);
        double sum = 0;
        for (int k = 0; k < m.nterms; k++) sum += m.term[k].seconds;
        cr_assert_float_eq(sum, m.frame_s, 1e-12, "%s: the terms add up", names[i]);
        cr_assert(m.fits);
    }
    /* each node holds one triangle, big, in the other's half: every one
     * of its pixels is sent, once */
    double all = (double)st.fragments * mc.pix.record_bytes;
    exp_model d = eval(&st, "direct", 1, 2);
    cr_assert_float_eq(d.bytes, all, 1e-6, "direct: %g bytes, not %g", d.bytes, all);
    exp_model p = eval(&st, "dpf", 1, 2);
    cr_assert_float_eq(p.bytes, all, 1e-6, "dpf: %g bytes, not %g", p.bytes, all);
    exp_mstats_free(&st);
    scene_free(&s);
}

/* auto is the fastest of the schemes the model knows, which are all the
 * registered ones; a name it does not know is refused. */
Test(model, auto_is_the_fastest_and_every_scheme_is_known, .init = setup) {
    scene s;
    exp_mstats st;
    char err[512], unknown[256];
    scene_options o = {.source = "teapot", .size = 6, .ground = -1};
    cr_assert_eq(scene_load(&o, &s, err, sizeof err), 0, "%s", err);
    cr_assert_eq(exp_mstats_measure(&s, 96, 96, &st, err, sizeof err), 0, "%s", err);
    for (int i = 0; i < comp_scheme_count(); i++)
        cr_assert(exp_model_known(comp_scheme_name(i)), "%s", comp_scheme_name(i));
    int shapes[][2] = {{2, 4}, {4, 4}, {1, 8}, {3, 5}};
    for (int k = 0; k < 4; k++) {
        exp_model best;
        cr_assert_eq(exp_model_auto(&st, &mc, shapes[k][0], shapes[k][1], 0, NULL, &best, unknown,
                                    sizeof unknown, err, sizeof err),
                     0, "%s", err);
        cr_assert_str_empty(unknown);
        for (int i = 0; i < comp_scheme_count(); i++) {
            exp_model m;
            if (exp_model_eval(&st, &mc, comp_scheme_name(i), shapes[k][0], shapes[k][1], 0, NULL,
                               &m, err, sizeof err))
                continue; /* bswap on 15 nodes */
            if (m.fits == best.fits) cr_assert_leq(best.frame_s, m.frame_s, "%s", m.scheme);
        }
    }
    exp_model m;
    cr_assert_eq(exp_model_eval(&st, &mc, "nope", 2, 4, 0, NULL, &m, err, sizeof err),
                 EXP_MODEL_ERROR);
    cr_assert(strstr(err, "nope"), "%s", err);
    cr_assert_eq(exp_model_eval(&st, &mc, "bswap", 3, 5, 0, NULL, &m, err, sizeof err),
                 EXP_MODEL_ERROR);
    cr_assert(!exp_model_known("nope"));
    exp_mstats_free(&st);
    scene_free(&s);
}

/* More nodes render less: the model's render falls with P for a scene
 * of many triangles, and a full-frame scheme never beats its own clear
 * and scan. */
Test(model, render_falls_with_p, .init = setup) {
    scene s;
    exp_mstats st;
    char err[512];
    scene_options o = {.source = "teapot", .size = 6, .ground = -1};
    cr_assert_eq(scene_load(&o, &s, err, sizeof err), 0, "%s", err);
    cr_assert_eq(exp_mstats_measure(&s, 96, 96, &st, err, sizeof err), 0, "%s", err);
    double prev = INFINITY,
           floor_s = (cyc("pix_cleared") + cyc("pix_scanned")) * 96 * 96 / (double)mc.cpu.clock_hz;
    int shapes[][2] = {{1, 1}, {1, 2}, {2, 2}, {2, 4}, {4, 4}};
    for (int k = 0; k < 5; k++) {
        exp_model m = eval(&st, "dpfl", shapes[k][0], shapes[k][1]);
        cr_assert_lt(m.render_s, prev, "%dx%d", shapes[k][0], shapes[k][1]);
        cr_assert_gt(m.render_s, floor_s);
        prev = m.render_s;
    }
    exp_mstats_free(&st);
    scene_free(&s);
}

/* A model with options that must succeed. */
static exp_model eval_opt(const exp_mstats *st, const char *scheme, int rows, int cols,
                          const comp_options *o) {
    exp_model m;
    char err[512];
    cr_assert_eq(exp_model_eval(st, &mc, scheme, rows, cols, 0, o, &m, err, sizeof err), 0,
                 "%s %dx%d: %s", scheme, rows, cols, err);
    return m;
}

/* Radix-k with k = 2 at every round is binary swap, term for term; other
 * factor vectors send sum (k_i - 1) messages a node, on any shape, and a
 * vector whose product is not P is refused. */
Test(model, radixk_of_twos_is_bswap, .init = setup) {
    scene s;
    exp_mstats st;
    char err[512];
    scene_options o = {.source = "teapot", .size = 6, .ground = -1};
    cr_assert_eq(scene_load(&o, &s, err, sizeof err), 0, "%s", err);
    cr_assert_eq(exp_mstats_measure(&s, 96, 96, &st, err, sizeof err), 0, "%s", err);
    comp_options twos = {.nk = 4, .k = {2, 2, 2, 2}};
    exp_model r = eval_opt(&st, "radixk", 4, 4, &twos), b = eval(&st, "bswap", 4, 4);
    cr_assert_float_eq(r.frame_s, b.frame_s, 1e-12 * b.frame_s, "%.12g vs %.12g", r.frame_s,
                       b.frame_s);
    cr_assert_float_eq(r.bytes, b.bytes, 1e-9 * b.bytes);
    cr_assert_eq(r.messages, b.messages);
    /* 3 x 4 by default: k = 4, 3 (the columns', then the rows'), 3 + 2
     * messages a node */
    exp_model d = eval(&st, "radixk", 3, 4);
    cr_assert_eq(d.messages, 12 * 5, "%g", d.messages);
    comp_options one = {.nk = 1, .k = {12}};
    exp_model ds = eval_opt(&st, "radixk", 3, 4, &one);
    cr_assert_eq(ds.messages, 12 * 11, "%g", ds.messages);
    comp_options bad = {.nk = 2, .k = {4, 4}};
    exp_model m;
    cr_assert_eq(exp_model_eval(&st, &mc, "radixk", 3, 4, 0, &bad, &m, err, sizeof err),
                 EXP_MODEL_ERROR);
    cr_assert(strstr(err, "12 nodes"), "%s", err);
    /* 2-3 swap on 12: groups 3, 6, 12; the hybrid: DPF's messages and one
     * triangle message beside each of phase 1's */
    exp_model w = eval(&st, "swap23", 3, 4);
    cr_assert_gt(w.messages, 12, "%g", w.messages);
    cr_assert_lt(w.messages, 12 * 11, "%g", w.messages);
    exp_model h = eval(&st, "hybrid", 3, 4), p = eval(&st, "dpf", 3, 4);
    cr_assert_eq(h.messages, 12 * (2 * 3 + 2), "%g", h.messages);
    cr_assert_eq(p.messages, 12 * (3 + 2), "%g", p.messages);
    comp_options box = {.hybrid_box = 64};
    cr_assert_eq(exp_model_eval(&st, &mc, "hybrid", 3, 4, 0, &box, &m, err, sizeof err),
                 EXP_MODEL_ERROR);
    exp_mstats_free(&st);
    scene_free(&s);
}

/* --rle: two nodes, each holding one triangle in the other's half (left
 * and right: 2-3 swap's halves are top and bottom), send all of its
 * pixels; a triangle's spans are its runs, so the bytes are a run header
 * a span and a run pixel a fragment, fewer than the records' bytes. */
Test(model, rle_bytes_are_runs_and_pixels, .init = setup) {
    scene s;
    exp_mstats st;
    measure(two_tris, &s, &st);
    double spans = st.tri[0].spans + st.tri[1].spans;
    double want = spans * mc.pix.rle_run_bytes + (double)st.fragments * mc.pix.rle_pixel_bytes;
    comp_options rle = {.rle = true};
    const char *names[] = {"direct", "dpf", "bswap", "radixk"};
    for (int i = 0; i < 4; i++) {
        exp_model r = eval_opt(&st, names[i], 1, 2, &rle), p = eval(&st, names[i], 1, 2);
        cr_assert_float_eq(r.bytes, want, 1e-6 * want, "%s: %g bytes, not %g", names[i], r.bytes,
                           want);
        cr_assert_lt(r.bytes, p.bytes, "%s", names[i]);
    }
    exp_mstats_free(&st);
    scene_free(&s);
}
