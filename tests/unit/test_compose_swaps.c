/* test_compose_swaps.c: the swap schemes after binary swap (radixk,
 * swap23) on mesh shapes and node counts that are not powers of two: the
 * serial image pixel for pixel, the messages and bytes of
 * docs/compose.md's closed forms, and radix-k's factor vectors.
 */
#include <criterion/criterion.h>
#include <stdlib.h>
#include <string.h>

#include "compose/compose.h"
#include "tests/unit/compose_check.h"
#include "tests/unit/scratch.h"

#define W 96
#define H 80

static machine_config mc;
static scene teapot, tree;
static rast_frame ref_teapot, ref_tree;

/* The machine file, two small scenes and their serial images. */
static void setup(void) { cc_load(&mc, &teapot, &tree, &ref_teapot, &ref_tree, 0, 0, W, H); }

static void teardown(void) { cc_free(&teapot, &tree, &ref_teapot, &ref_tree); }

/* One frame of `scheme` on rows x cols with options o (the image when img
 * is not NULL); asserts it ran. */
static void run(const scene *s, const char *scheme, int rows, int cols, comp_options o,
                comp_result *r, rast_frame *img) {
    cc_run(s, &mc, scheme, rows, cols, W, H, o, r, img);
}

/* Options with the factor vector `k` ("" for the default). */
static comp_options factors(const char *k) {
    comp_options o = {0};
    char err[256];
    if (*k) cr_assert_eq(comp_factors_parse(k, &o, err, sizeof err), 0, "%s", err);
    return o;
}

/* The shapes the image checks run on, with radix-k factor vectors for
 * each ("" the default from the mesh). */
static const struct {
    int rows, cols;
    const char *k[3];
} shapes[] = {
    {3, 4, {"", "2,3,2", "12"}}, {4, 6, {"", "4,6", "2,2,2,3"}}, {1, 7, {"", "7", NULL}},
    {5, 5, {"", "5,5", "25"}},   {5, 7, {"", "35", NULL}},       {2, 4, {"2,2,2", "8", "4,2"}},
    {6, 1, {"", "3,2", NULL}},
};
#define NSHAPES (sizeof shapes / sizeof shapes[0])

/* Every shape, every factor vector, both scenes: the serial image. */
Test(swaps, radixk_matches_serial_on_any_shape, .init = setup, .fini = teardown) {
    for (size_t i = 0; i < NSHAPES; i++)
        for (int f = 0; f < 3 && shapes[i].k[f]; f++)
            for (int sc = 0; sc < 2; sc++) {
                comp_result r;
                rast_frame img;
                run(sc ? &tree : &teapot, "radixk", shapes[i].rows, shapes[i].cols,
                    factors(shapes[i].k[f]), &r, &img);
                cr_expect(cc_same(&img, sc ? &ref_tree : &ref_teapot), "radixk %dx%d --k '%s' %s",
                          shapes[i].rows, shapes[i].cols, shapes[i].k[f], sc ? "tree" : "teapot");
                rast_frame_free(&img);
                comp_result_free(&r);
            }
}

/* Messages: P sum (k_i - 1); bytes: record_bytes x packed, and what is
 * packed is merged once. */
Test(swaps, radixk_messages_and_bytes_follow_the_closed_form, .init = setup, .fini = teardown) {
    for (size_t i = 0; i < NSHAPES; i++)
        for (int f = 0; f < 3 && shapes[i].k[f]; f++) {
            comp_options o = factors(shapes[i].k[f]);
            int P = shapes[i].rows * shapes[i].cols;
            if (!o.nk) o.nk = comp_factors_default(shapes[i].rows, shapes[i].cols, o.k);
            uint64_t per_node = 0;
            for (int j = 0; j < o.nk; j++) per_node += (uint64_t)o.k[j] - 1;
            comp_result r;
            run(&tree, "radixk", shapes[i].rows, shapes[i].cols, o, &r, NULL);
            cr_expect_eq(r.messages, (uint64_t)P * per_node, "%dx%d --k '%s'", shapes[i].rows,
                         shapes[i].cols, shapes[i].k[f]);
            for (int n = 0; n < P; n++) cr_expect_eq(r.nodes[n].msgs_sent, per_node);
            cr_expect_eq(r.bytes, mc.pix.record_bytes * r.total.pix_packed);
            cr_expect_eq(r.total.r.pix_merged, r.total.pix_packed);
            cr_expect_gt(r.bytes, 0);
            comp_result_free(&r);
        }
}

/* Radix-k with k = 2 every round is binary swap, number for number. */
Test(swaps, radixk_of_twos_is_binary_swap, .init = setup, .fini = teardown) {
    static const struct {
        int rows, cols;
        const char *k;
    } c[] = {{2, 4, "2,2,2"}, {4, 4, "2,2,2,2"}, {8, 8, "2,2,2,2,2,2"}};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        comp_result a, b;
        rast_frame ia, ib;
        run(&teapot, "bswap", c[i].rows, c[i].cols, (comp_options){0}, &a, &ia);
        run(&teapot, "radixk", c[i].rows, c[i].cols, factors(c[i].k), &b, &ib);
        cr_expect_eq(a.frame_ps, b.frame_ps, "%s", c[i].k);
        cr_expect_eq(a.messages, b.messages);
        cr_expect_eq(a.bytes, b.bytes);
        cr_expect(!memcmp(&a.total, &b.total, sizeof a.total), "%s: counts", c[i].k);
        for (int n = 0; n < a.procs; n++)
            cr_expect(a.nodes[n].finish_ps == b.nodes[n].finish_ps &&
                          a.nodes[n].mem_peak == b.nodes[n].mem_peak,
                      "%s node %d", c[i].k, n);
        cr_expect(cc_same(&ia, &ib));
        rast_frame_free(&ia);
        rast_frame_free(&ib);
        comp_result_free(&a);
        comp_result_free(&b);
    }
}

/* The default factors: C's then R's, primes joined while <= 4. */
Test(swaps, radixk_default_factors) {
    static const struct {
        int rows, cols;
        int k[8], nk;
    } c[] = {{16, 32, {4, 4, 2, 4, 4}, 5},
             {3, 4, {4, 3}, 2},
             {4, 6, {2, 3, 4}, 3},
             {5, 7, {7, 5}, 2},
             {1, 1, {0}, 0},
             {2, 9, {3, 3, 2}, 3}};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        int k[COMP_MAX_FACTORS];
        int nk = comp_factors_default(c[i].rows, c[i].cols, k);
        cr_expect_eq(nk, c[i].nk, "%dx%d", c[i].rows, c[i].cols);
        for (int j = 0; j < nk && j < c[i].nk; j++)
            cr_expect_eq(k[j], c[i].k[j], "%dx%d factor %d", c[i].rows, c[i].cols, j);
    }
}

/* A bad factor vector is bad input with its value named. */
Test(swaps, radixk_bad_factors, .init = setup, .fini = teardown) {
    comp_options o;
    char err[256];
    static const char *bad[] = {"", "1", "4,", ",4", "4,,2", "x", "4.5", "-4", "+4", "65537"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        cr_expect_eq(comp_factors_parse(bad[i], &o, err, sizeof err), -1, "'%s'", bad[i]);
        cr_expect(strstr(err, "--k") != NULL, "%s", err);
    }
    cr_expect_eq(comp_factors_parse("4,4,2", &o, err, sizeof err), 0);
    cr_expect(o.nk == 3 && o.k[0] == 4 && o.k[1] == 4 && o.k[2] == 2);
    comp_config c = test_comp_config(&teapot, &mc, "radixk", 2, 4, W, H);
    c.opt = factors("3,2");
    comp_result r;
    cr_expect_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_BAD_INPUT);
    cr_expect(strstr(err, "product") != NULL, "%s", err);
}

/* 2-3 swap on every shape, both scenes: the serial image. */
Test(swaps, swap23_matches_serial_on_any_shape, .init = setup, .fini = teardown) {
    static const int more[][2] = {{1, 2}, {1, 3}, {1, 5}, {2, 3}, {3, 3}, {1, 11}, {3, 9}};
    for (size_t i = 0; i < NSHAPES + sizeof more / sizeof more[0]; i++)
        for (int sc = 0; sc < 2; sc++) {
            int R = i < NSHAPES ? shapes[i].rows : more[i - NSHAPES][0];
            int C = i < NSHAPES ? shapes[i].cols : more[i - NSHAPES][1];
            comp_result r;
            rast_frame img;
            run(sc ? &tree : &teapot, "swap23", R, C, (comp_options){0}, &r, &img);
            cr_expect(cc_same(&img, sc ? &ref_tree : &ref_teapot), "swap23 %dx%d %s", R, C,
                      sc ? "tree" : "teapot");
            cr_expect_eq(r.bytes, mc.pix.record_bytes * r.total.pix_packed);
            cr_expect_eq(r.total.r.pix_merged, r.total.pix_packed);
            rast_frame_free(&img);
            comp_result_free(&r);
        }
}

/* Messages as docs/compose.md counts them: a leaf of n, n (n - 1); a
 * group of m equal subgroups, n (m - 1) (2^a nodes: a P, binary swap's;
 * 3^b: 2 b P); the five of 2 + 3 exchange 8, the seven of 3 + 4 12. */
Test(swaps, swap23_messages_follow_the_closed_form, .init = setup, .fini = teardown) {
    static const struct {
        int rows, cols;
        uint64_t messages;
    } c[] = {{1, 2, 2},  {1, 3, 6},      {2, 2, 8},  {1, 5, 2 + 6 + 8},
             {2, 3, 18}, {1, 7, 26},     {2, 4, 24}, {3, 3, 9 * 2 * 2},
             {3, 4, 48}, {3, 9, 27 * 6}, {4, 4, 64}, {16, 32, 512 * 9}};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        comp_result r;
        run(&teapot, "swap23", c[i].rows, c[i].cols, (comp_options){0}, &r, NULL);
        cr_expect_eq(r.messages, c[i].messages, "%dx%d: %llu", c[i].rows, c[i].cols,
                     (unsigned long long)r.messages);
        comp_result_free(&r);
    }
}
