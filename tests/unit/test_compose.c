/* test_compose.c: the composition schemes end to end on small scenes.
 *
 * The strongest check: the image every scheme composites equals the serial
 * render pixel for pixel (colour and key) for P = 1 .. 512 and several mesh
 * shapes. Then conservation of pixels, determinism, message counts, the
 * time breakdown, the cost table, memory, and bad configurations.
 */
#include <criterion/criterion.h>
#include <stdlib.h>
#include <string.h>

#include "compose/compose.h"
#include "compose/costs.h"
#include "tests/unit/compose_check.h"
#include "tests/unit/scratch.h"

#define W 96
#define H 96

static machine_config mc;
static scene teapot, tree;
static rast_frame ref_teapot, ref_tree;

/* Load the machine file and two small scenes once per test. */
static void setup(void) { cc_load(&mc, &teapot, &tree, &ref_teapot, &ref_tree, 5, 3, W, H); }

static void teardown(void) { cc_free(&teapot, &tree, &ref_teapot, &ref_tree); }

/* One frame with options o; asserts it ran. The image is gathered when
 * img != NULL. */
static void run_opt(const scene *s, const char *scheme, int rows, int cols, comp_options o,
                    comp_result *r, rast_frame *img) {
    cc_run(s, &mc, scheme, rows, cols, W, H, o, r, img);
}

/* The same with the default options. */
static void run(const scene *s, const char *scheme, int rows, int cols, comp_result *r,
                rast_frame *img) {
    run_opt(s, scheme, rows, cols, (comp_options){0}, r, img);
}

/* Every registered scheme: a scheme added to the table is tested here
 * without a line more. */
#define NALL      ((size_t)comp_scheme_count())
#define SCHEME(k) comp_scheme_name((int)(k))

/* Every scheme, every power of two up to 512 (the machine file's default
 * shapes), both scenes: the serial image exactly. Direct send stops at 256
 * here (its 261,632 messages at 512 take two host seconds; the command-line
 * test runs it once). */
Test(compose, every_scheme_every_p_matches_serial, .init = setup, .fini = teardown,
     .timeout = 120) {
    static const int P[] = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512};
    for (size_t k = 0; k < NALL; k++)
        for (size_t i = 0; i < sizeof P / sizeof P[0]; i++) {
            if (!strcmp(SCHEME(k), "direct") && P[i] > 256) continue;
            int rows, cols;
            char err[256];
            cr_assert_eq(machine_choose_shape(&mc, P[i], NULL, &rows, &cols, err, sizeof err), 0);
            for (int sc = 0; sc < 2; sc++) {
                comp_result r;
                rast_frame img;
                run(sc ? &tree : &teapot, SCHEME(k), rows, cols, &r, &img);
                cr_expect(cc_same(&img, sc ? &ref_tree : &ref_teapot),
                          "%s P=%d %s: the image differs from the serial render", SCHEME(k), P[i],
                          sc ? "tree" : "teapot");
                rast_frame_free(&img);
                comp_result_free(&r);
            }
        }
}

/* Other mesh shapes: rows only, columns only, odd sizes. */
Test(compose, other_shapes_match_serial, .init = setup, .fini = teardown, .timeout = 60) {
    static const int shape[][2] = {{1, 8}, {8, 1},  {4, 2},  {2, 8}, {3, 5},
                                   {5, 3}, {16, 1}, {1, 32}, {7, 9}};
    for (size_t k = 0; k < NALL; k++)
        for (size_t i = 0; i < sizeof shape / sizeof shape[0]; i++) {
            char why[256];
            if (!comp_scheme_accepts(SCHEME(k), shape[i][0], shape[i][1], why, sizeof why))
                continue;
            comp_result r;
            rast_frame img;
            run(&teapot, SCHEME(k), shape[i][0], shape[i][1], &r, &img);
            cr_expect(cc_same(&img, &ref_teapot), "%s %dx%d: the image differs", SCHEME(k),
                      shape[i][0], shape[i][1]);
            rast_frame_free(&img);
            comp_result_free(&r);
        }
}

/* Every record sent is merged exactly once (or re-packed by DPFS and sent
 * again): bytes = record_bytes x (appended + packed), plus the hybrid's
 * screen_triangle_bytes a triangle sent; merged = appended for
 * the DPFS family (whose appends are its first sends and whose re-packs
 * are received once more), merged = packed for the others. */
Test(compose, pixels_are_conserved, .init = setup, .fini = teardown) {
    static const int shape[][2] = {{2, 4}, {4, 4}, {8, 8}, {4, 16}};
    for (size_t k = 0; k < NALL; k++)
        for (size_t i = 0; i < sizeof shape / sizeof shape[0]; i++) {
            comp_result r;
            run(&tree, SCHEME(k), shape[i][0], shape[i][1], &r, NULL);
            const comp_counts *c = &r.total;
            bool dpfs = !strncmp(SCHEME(k), "dpfs", 4);
            cr_expect_eq(r.bytes,
                         mc.pix.record_bytes * (c->r.pix_appended + c->pix_packed) +
                             mc.pix.screen_triangle_bytes * c->tris_sent,
                         "%s %dx%d: bytes", SCHEME(k), shape[i][0], shape[i][1]);
            if (dpfs) {
                cr_expect_eq(c->r.pix_merged, c->r.pix_appended, "%s: merged vs appended",
                             SCHEME(k));
                cr_expect_gt(c->r.pix_appended, 0);
            } else {
                cr_expect_eq(c->r.pix_appended, 0, "%s: appends", SCHEME(k));
                cr_expect_eq(c->r.pix_merged, c->pix_packed, "%s: merged vs packed", SCHEME(k));
            }
            comp_result_free(&r);
        }
}

/* Same inputs, same times, counts and image. */
Test(compose, runs_are_deterministic, .init = setup, .fini = teardown) {
    for (size_t k = 0; k < NALL; k++) {
        comp_result a, b;
        rast_frame ia, ib;
        run(&teapot, SCHEME(k), 4, 8, &a, &ia);
        run(&teapot, SCHEME(k), 4, 8, &b, &ib);
        cr_expect_eq(a.frame_ps, b.frame_ps, "%s", SCHEME(k));
        cr_expect_eq(a.events, b.events, "%s", SCHEME(k));
        cr_expect_eq(rast_frame_hash(&ia), rast_frame_hash(&ib));
        for (int i = 0; i < a.procs; i++) {
            cr_expect_eq(a.nodes[i].render_ps, b.nodes[i].render_ps);
            cr_expect_eq(a.nodes[i].compose_ps, b.nodes[i].compose_ps);
            cr_expect_eq(a.nodes[i].finish_ps, b.nodes[i].finish_ps);
            cr_expect(!memcmp(&a.nodes[i].counts, &b.nodes[i].counts, sizeof a.nodes[i].counts));
        }
        rast_frame_free(&ia);
        rast_frame_free(&ib);
        comp_result_free(&a);
        comp_result_free(&b);
    }
}

/* The host-speed machinery (quiet promises, pixel bounds, prefetch,
 * the machine's run-ahead) changes no simulated number: every scheme,
 * with and without it, gives the same times per node, counts, messages,
 * memory and image; only the engine's events may differ. */
Test(compose, no_run_ahead_gives_the_same_results, .init = setup, .fini = teardown, .timeout = 60) {
    static const int shape[][2] = {{1, 2}, {2, 4}, {4, 4}, {8, 16}};
    for (size_t k = 0; k < NALL; k++)
        for (size_t i = 0; i < sizeof shape / sizeof shape[0]; i++)
            for (int sc = 0; sc < 2; sc++) {
                comp_result a, b;
                rast_frame ia, ib;
                const scene *s = sc ? &tree : &teapot;
                int R = shape[i][0], C = shape[i][1];
                run_opt(s, SCHEME(k), R, C, (comp_options){0}, &a, &ia);
                run_opt(s, SCHEME(k), R, C, (comp_options){.no_run_ahead = true}, &b, &ib);
                cr_expect_eq(a.frame_ps, b.frame_ps, "%s %dx%d", SCHEME(k), R, C);
                cr_expect_eq(a.messages, b.messages, "%s %dx%d", SCHEME(k), R, C);
                cr_expect_eq(a.bytes, b.bytes, "%s %dx%d", SCHEME(k), R, C);
                cr_expect(!memcmp(&a.total, &b.total, sizeof a.total), "%s: counts", SCHEME(k));
                for (int n = 0; n < a.procs; n++) {
                    const comp_node_result *x = &a.nodes[n], *y = &b.nodes[n];
                    cr_expect(x->render_ps == y->render_ps && x->compose_ps == y->compose_ps &&
                                  x->idle_ps == y->idle_ps && x->finish_ps == y->finish_ps &&
                                  x->mem_peak == y->mem_peak && x->msgs_recv == y->msgs_recv,
                              "%s %dx%d node %d", SCHEME(k), R, C, n);
                }
                cr_expect(cc_same(&ia, &ib), "%s %dx%d: the image", SCHEME(k), R, C);
                if (!strncmp(SCHEME(k), "dpfs", 4) && R * C > 8)
                    cr_expect_lt(a.events, b.events, "%s: run-ahead saves turns", SCHEME(k));
                rast_frame_free(&ia);
                rast_frame_free(&ib);
                comp_result_free(&a);
                comp_result_free(&b);
            }
}

/* Message counts per scheme, and the time breakdown adds up. */
Test(compose, messages_and_breakdown, .init = setup, .fini = teardown) {
    int R = 4, C = 8, P = R * C;
    for (size_t k = 0; k < NALL; k++) {
        comp_result r;
        run(&teapot, SCHEME(k), R, C, &r, NULL);
        cr_expect_gt(r.messages, 0, "%s", SCHEME(k));
        cr_expect_gt(r.bytes, 0, "%s", SCHEME(k));
        uint64_t two_phase = (uint64_t)P * ((C - 1) + (R - 1));
        if (!strcmp(SCHEME(k), "dpf") || !strcmp(SCHEME(k), "dpfl"))
            cr_expect_eq(r.messages, two_phase, "%s", SCHEME(k));
        else if (!strcmp(SCHEME(k), "direct")) cr_expect_eq(r.messages, (uint64_t)P * (P - 1));
        else if (!strcmp(SCHEME(k), "bswap") || !strcmp(SCHEME(k), "swap23"))
            cr_expect_eq(r.messages, (uint64_t)P * 5, "%s", SCHEME(k));
        else if (!strcmp(SCHEME(k), "hybrid")) /* triangles and pixels, then pixels */
            cr_expect_eq(r.messages, (uint64_t)P * (2 * (C - 1) + (R - 1)));
        else if (!strcmp(SCHEME(k), "radixk")) /* factors 4, 2 (C) and 4 (R) */
            cr_expect_eq(r.messages, (uint64_t)P * (3 + 1 + 3));
        else cr_expect_geq(r.messages, two_phase, "%s", SCHEME(k));
        sim_time fmax = 0;
        for (int i = 0; i < P; i++) {
            const comp_node_result *n = &r.nodes[i];
            cr_expect_eq(n->render_ps + n->compose_ps + n->idle_ps, r.frame_ps);
            cr_expect_geq(n->idle_ps, 0);
            cr_expect_gt(n->render_ps, 0);
            if (n->finish_ps > fmax) fmax = n->finish_ps;
        }
        cr_expect_eq(fmax, r.frame_ps, "%s: frame = the slowest finish", SCHEME(k));
        cr_expect_eq(r.render_ps + r.compose_ps + r.idle_ps, r.frame_ps);
        comp_result_free(&r);
    }
}

/* One node alone sends nothing. */
Test(compose, one_node_sends_nothing, .init = setup, .fini = teardown) {
    for (size_t k = 0; k < NALL; k++) {
        comp_result r;
        run(&teapot, SCHEME(k), 1, 1, &r, NULL);
        cr_expect_eq(r.messages, 0, "%s", SCHEME(k));
        cr_expect_eq(r.total.polls, 0, "%s", SCHEME(k));
        comp_result_free(&r);
    }
}

/* DPFS polls once between every two triangles. */
Test(compose, dpfs_polls_per_triangle, .init = setup, .fini = teardown) {
    comp_result r;
    run(&teapot, "dpfsl", 2, 4, &r, NULL);
    cr_expect_eq(r.total.polls, teapot.ntris);
    comp_result_free(&r);
}

/* Every count field has a row in the cost table, exactly once, and the
 * charged compute is the table applied to the counts. */
Test(compose, cost_table_is_exhaustive) {
    size_t nfields = sizeof(comp_counts) / sizeof(uint64_t);
    cr_assert_eq(comp_cost_rows, nfields);
    for (size_t f = 0; f < nfields; f++) {
        int seen = 0;
        for (size_t i = 0; i < comp_cost_rows; i++)
            seen += comp_cost_table[i].count_off == f * sizeof(uint64_t);
        cr_expect_eq(seen, 1, "count slot %zu appears %d times", f, seen);
    }
    for (size_t i = 0; i < comp_cost_rows; i++)
        cr_expect(comp_cost_table[i].key || comp_cost_table[i].note, "%s: a free row says why",
                  comp_cost_table[i].count);
    machine_config m;
    memset(&m, 0, sizeof m);
    m.costs.count = 2;
    m.costs.at[0] = (machine_cost){.key = "vertex_light_cycles", .value = 150000};
    m.costs.at[1] = (machine_cost){.key = "poll_cycles", .value = 40000};
    comp_counts c;
    memset(&c, 0, sizeof c);
    c.r.light_apps = 3;
    c.r.verts_lit = 1000; /* documented zero: paid through light_apps */
    c.polls = 2;
    cr_expect_eq(comp_cost_mcycles(&m, &c), 3 * 150000 + 2 * 40000);
    /* and every count is added by comp_counts_add */
    comp_counts ones, sum = {0};
    memset(&ones, 0, sizeof ones);
    for (size_t i = 0; i < comp_cost_rows; i++)
        *(uint64_t *)((char *)&ones + comp_cost_table[i].count_off) = i + 1;
    comp_counts_add(&sum, &ones);
    comp_counts_add(&sum, &ones);
    for (size_t i = 0; i < comp_cost_rows; i++)
        cr_expect_eq(*(uint64_t *)((char *)&sum + comp_cost_table[i].count_off), 2 * (i + 1), "%s",
                     comp_cost_table[i].count);
}

/* The machine file prices every counted operation and nothing else: an
 * unknown, missing or zero cost is bad input, named by its file and line
 * or by its setting, and comp_run refuses it as well. */
Test(compose, the_machine_prices_every_count, .init = setup, .fini = teardown) {
    char err[512];
    cr_assert_eq(comp_check_machine(&mc, err, sizeof err), 0, "%s", err);
    machine_config m = mc;
    cr_assert_eq(
        machine_config_set(&m, "costs.pixel_swizzle_cycles", "3", "--set", err, sizeof err), 0,
        "%s", err);
    cr_assert_eq(comp_check_machine(&m, err, sizeof err), -1);
    cr_expect_str_eq(err, "--set: [costs] pixel_swizzle_cycles: unknown key (no counted "
                          "operation is priced by it)");
    comp_config c = {
        .s = &teapot, .mc = &m, .rows = 1, .cols = 2, .scheme = "dpfsl", .width = W, .height = H};
    comp_result r;
    cr_expect_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_BAD_INPUT);
    cr_expect(strstr(err, "pixel_swizzle_cycles") != NULL, "%s", err);
    m = mc;
    cr_assert_eq(machine_config_set(&m, "costs.span_cycles", "0", "--set", err, sizeof err), 0);
    cr_assert_eq(comp_check_machine(&m, err, sizeof err), -1);
    cr_expect_str_eq(err, "--set: [costs] span_cycles: must be positive, got '0'");
    m = mc;
    cr_assert_eq(
        machine_config_set(&m, "costs.triangle_walk_cycles", "0", "--set", err, sizeof err), 0);
    cr_expect_eq(comp_check_machine(&m, err, sizeof err), 0, "the walk may be free: %s", err);
    m = mc;
    m.costs.count--; /* the last entry of the file gone */
    cr_assert_eq(comp_check_machine(&m, err, sizeof err), -1);
    cr_expect(strstr(err, "machine/delta.ini:") == err && strstr(err, ": missing key"), "%s", err);
}

/* Node compute is the cost table applied to the node's counts (render
 * time alone cannot be smaller). */
Test(compose, compute_follows_counts, .init = setup, .fini = teardown) {
    comp_result r;
    run(&tree, "dpfl", 1, 1, &r, NULL);
    uint64_t mc1 = comp_cost_mcycles(&mc, &r.nodes[0].counts);
    sim_time ps = machine_mcycles_to_ps(&mc, mc1);
    cr_expect_eq(r.frame_ps, ps, "one node: the frame is exactly its compute");
    cr_expect_eq(r.nodes[0].counts.r.pix_cleared, (uint64_t)W * H);
    cr_expect_eq(r.nodes[0].counts.r.pix_scanned, 2ull * W * H); /* frame, then strip */
    comp_result_free(&r);
}

/* A node too small for its triangles is a result, not an error. */
Test(compose, does_not_fit_is_a_result, .init = setup, .fini = teardown) {
    machine_config small = mc;
    small.mem.node_bytes = small.mem.reserve_bytes + small.mem.program_bytes + 100000;
    char err[4096];
    comp_config c = {
        .s = &tree, .mc = &small, .rows = 1, .cols = 2, .scheme = "dpfsl", .width = W, .height = H};
    comp_result r;
    cr_assert_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_OK, "%s", err);
    cr_expect(!r.fits);
    cr_expect(strstr(r.does_not_fit, "does not fit") != NULL, "%s", r.does_not_fit);
    comp_result_free(&r);
    run(&tree, "dpfsl", 1, 2, &r, NULL);
    cr_expect(r.fits);
    cr_expect_eq(r.does_not_fit[0], '\0');
    comp_result_free(&r);
}

/* Bad configurations are refused with a reason. */
Test(compose, bad_configurations, .init = setup, .fini = teardown) {
    char err[4096];
    comp_result r;
    comp_config c = {
        .s = &teapot, .mc = &mc, .rows = 2, .cols = 3, .scheme = "bswap", .width = W, .height = H};
    cr_expect_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_BAD_INPUT);
    cr_expect(strstr(err, "power-of-two") != NULL, "%s", err);
    c.scheme = "nosuch";
    cr_expect_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_BAD_INPUT);
    cr_expect(strstr(err, "dpfsl") != NULL, "the list of known schemes: %s", err);
    c.scheme = "dpf";
    c.rows = 16;
    c.cols = 32;
    c.width = c.height = 8;
    cr_expect_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_BAD_INPUT);
    cr_expect(strstr(err, "cannot be cut") != NULL, "%s", err);
    cr_expect(!comp_scheme_accepts("bswap", 3, 1, err, sizeof err));
    cr_expect(comp_scheme_accepts("dpfsl", 3, 1, err, sizeof err));
}

/* Small DPFS buffers send many more messages, the image unchanged. */
Test(compose, dpfs_buffer_capacity, .init = setup, .fini = teardown) {
    char err[4096];
    comp_result a, b;
    rast_frame ia, ib;
    comp_config c = {.s = &teapot,
                     .mc = &mc,
                     .rows = 2,
                     .cols = 4,
                     .scheme = "dpfs",
                     .width = W,
                     .height = H,
                     .want_image = true};
    cr_assert_eq(comp_run(&c, &a, &ia, err, sizeof err), COMP_OK, "%s", err);
    c.opt.buffer_pixels = 8;
    c.opt.max_pending = 1;
    cr_assert_eq(comp_run(&c, &b, &ib, err, sizeof err), COMP_OK, "%s", err);
    cr_expect_gt(b.messages, 4 * a.messages);
    cr_expect_eq(a.bytes, b.bytes, "the same pixels travel");
    cr_expect(cc_same(&ia, &ib));
    cr_expect(cc_same(&ib, &ref_teapot));
    rast_frame_free(&ia);
    rast_frame_free(&ib);
    comp_result_free(&a);
    comp_result_free(&b);
}

/* Every node's loop steps through the whole scene once a frame, whatever
 * the scheme, the shape and the dealing (docs/reproduction.md, "The
 * walk"), and the walk costs what the machine file says. */
Test(compose, every_node_walks_the_scene_once, .init = setup, .fini = teardown) {
    const int shapes[][2] = {{1, 1}, {2, 4}, {4, 4}, {1, 8}};
    for (size_t k = 0; k < NALL; k++)
        for (size_t s = 0; s < sizeof shapes / sizeof shapes[0]; s++)
            for (int deal = 1; deal <= 7; deal += 6) {
                if (!comp_scheme_accepts(SCHEME(k), shapes[s][0], shapes[s][1], NULL, 0)) continue;
                char err[4096];
                comp_config c = {.s = &tree,
                                 .mc = &mc,
                                 .rows = shapes[s][0],
                                 .cols = shapes[s][1],
                                 .scheme = SCHEME(k),
                                 .deal = deal,
                                 .width = W,
                                 .height = H};
                comp_result r;
                cr_assert_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_OK, "%s", err);
                for (int n = 0; n < r.procs; n++)
                    cr_expect_eq(r.nodes[n].counts.tris_walked, tree.ntris, "%s %dx%d g=%d node %d",
                                 SCHEME(k), shapes[s][0], shapes[s][1], deal, n);
                comp_result_free(&r);
            }
    machine_config slow = mc;
    *machine_cycles_field(&slow, "triangle_walk_cycles") += 2000; /* two more cycles a
                                                                     scene triangle */
    comp_config c = {
        .s = &tree, .mc = &slow, .rows = 1, .cols = 1, .scheme = "dpfsl", .width = W, .height = H};
    comp_result a, b;
    char err[4096];
    cr_assert_eq(comp_run(&c, &a, NULL, err, sizeof err), COMP_OK, "%s", err);
    c.mc = &mc;
    cr_assert_eq(comp_run(&c, &b, NULL, err, sizeof err), COMP_OK, "%s", err);
    cr_expect_eq(a.frame_ps - b.frame_ps, machine_cycles_to_ps(&mc, 2 * tree.ntris));
    cr_expect_eq(a.render_ps - b.render_ps, a.frame_ps - b.frame_ps, "the walk is Render");
    comp_result_free(&a);
    comp_result_free(&b);
}

/* What a node holds comes from the machine file: bytes per triangle dealt
 * and per frame pixel (a full frame for DPFL, its region for DPFSL). */
Test(compose, node_memory_follows_the_machine_file, .init = setup, .fini = teardown) {
    struct {
        const char *scheme;
        uint64_t frame;
    } cases[] = {{"dpfl", (uint64_t)W * H}, {"dpfsl", (uint64_t)W * H / 8}};
    for (size_t k = 0; k < 2; k++) {
        machine_config more = mc;
        more.mem.triangle_bytes += 100;
        more.mem.frame_pixel_bytes += 4;
        char err[4096];
        comp_config c = {.s = &teapot,
                         .mc = &mc,
                         .rows = 2,
                         .cols = 4,
                         .scheme = cases[k].scheme,
                         .width = W,
                         .height = H};
        comp_result a, b;
        cr_assert_eq(comp_run(&c, &a, NULL, err, sizeof err), COMP_OK, "%s", err);
        c.mc = &more;
        cr_assert_eq(comp_run(&c, &b, NULL, err, sizeof err), COMP_OK, "%s", err);
        /* node 0 holds its triangles and its frame when it peaks */
        uint64_t grew = b.nodes[0].mem_peak - a.nodes[0].mem_peak;
        cr_expect_eq(grew, 100 * a.nodes[0].ntris + 4 * cases[k].frame, "%s: %llu", cases[k].scheme,
                     (unsigned long long)grew);
        comp_result_free(&a);
        comp_result_free(&b);
    }
}
