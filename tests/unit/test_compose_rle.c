/* test_compose_rle.c: run-length-encoded pixel messages (--rle) on every
 * scheme: the serial image, the messages of the plain run, and bytes on
 * the wire as the encoding counts them (docs/compose.md, "--rle").
 */
#include <criterion/criterion.h>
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

/* One frame on machine m with or without --rle; asserts it ran. */
static void run(const machine_config *m, const scene *s, const char *scheme, int rows, int cols,
                bool rle, comp_result *r, rast_frame *img) {
    cc_run(s, m, scheme, rows, cols, W, H, (comp_options){.rle = rle}, r, img);
}

static const int shapes[][2] = {{2, 4}, {3, 4}, {1, 7}, {4, 6}, {5, 5}, {8, 8}};
#define NSHAPES (sizeof shapes / sizeof shapes[0])

/* Every scheme with --rle, on every shape it takes, both scenes: the
 * serial image; the messages of the run without it; bytes = run bytes x
 * runs + pixel bytes x pixels (+ the hybrid's triangles), every run and pixel encoded once decoded
 * once; without --rle nothing is encoded. */
Test(rle, every_scheme_matches_serial_and_counts_its_bytes, .init = setup, .fini = teardown,
     .timeout = 60) {
    for (int k = 0; k < comp_scheme_count(); k++)
        for (size_t i = 0; i < NSHAPES; i++)
            for (int sc = 0; sc < 2; sc++) {
                const char *name = comp_scheme_name(k);
                int R = shapes[i][0], C = shapes[i][1];
                if (!comp_scheme_accepts(name, R, C, NULL, 0)) continue;
                const scene *s = sc ? &tree : &teapot;
                comp_result a, b;
                rast_frame img;
                run(&mc, s, name, R, C, false, &a, NULL);
                run(&mc, s, name, R, C, true, &b, &img);
                cr_expect(cc_same(&img, sc ? &ref_tree : &ref_teapot), "%s %dx%d --rle: the image",
                          name, R, C);
                const comp_counts *t = &b.total;
                cr_expect_eq(b.messages, a.messages, "%s %dx%d", name, R, C);
                /* the hybrid's triangle messages are not encoded */
                uint64_t tri = t->tris_sent * mc.pix.screen_triangle_bytes;
                cr_expect_eq(t->tris_sent, a.total.tris_sent, "%s", name);
                cr_expect_eq(b.bytes,
                             t->rle_runs_encoded * mc.pix.rle_run_bytes +
                                 t->rle_pix_encoded * mc.pix.rle_pixel_bytes + tri,
                             "%s %dx%d: bytes", name, R, C);
                cr_expect_eq(t->rle_pix_encoded, (a.bytes - tri) / mc.pix.record_bytes, "%s", name);
                cr_expect_eq(t->rle_runs_decoded, t->rle_runs_encoded, "%s", name);
                cr_expect_eq(t->rle_pix_decoded, t->rle_pix_encoded, "%s", name);
                cr_expect(t->rle_runs_encoded > 0 && t->rle_runs_encoded <= t->rle_pix_encoded,
                          "%s %dx%d: %llu runs", name, R, C,
                          (unsigned long long)t->rle_runs_encoded);
                cr_expect_eq(a.total.rle_runs_encoded + a.total.rle_pix_encoded +
                                 a.total.rle_runs_decoded + a.total.rle_pix_decoded,
                             0, "%s: nothing encoded without --rle", name);
                rast_frame_free(&img);
                comp_result_free(&a);
                comp_result_free(&b);
            }
}

/* The runs are the scanline segments of what travels: with every
 * triangle dealt to node 0 of two, binary swap sends node 1 the right
 * half of the serial image, whose segments of active pixels the test
 * counts itself. */
Test(rle, runs_are_the_scanline_segments, .init = setup, .fini = teardown) {
    char err[4096];
    comp_config c = test_comp_config(&teapot, &mc, "bswap", 1, 2, W, H);
    c.opt.rle = true;
    c.deal = (int)teapot.ntris; /* one run of every triangle: node 0's */
    comp_result r;
    cr_assert_eq(comp_run(&c, &r, NULL, err, sizeof err), COMP_OK, "%s", err);
    uint64_t segments = 0, pixels = 0;
    for (int y = 0; y < H; y++)
        for (int x = W / 2; x < W; x++) {
            size_t i;
            cr_assert(rast_frame_holds(&ref_teapot, x, y, &i));
            bool on = ref_teapot.key[i] != RAST_KEY_EMPTY;
            size_t left;
            bool prev = x > W / 2 && rast_frame_holds(&ref_teapot, x - 1, y, &left) &&
                        ref_teapot.key[left] != RAST_KEY_EMPTY;
            pixels += on;
            segments += on && !prev;
        }
    cr_expect_gt(segments, 0);
    cr_expect_eq(r.nodes[0].msgs_sent, 1);
    cr_expect_eq(r.total.rle_pix_encoded, pixels);
    cr_expect_eq(r.total.rle_runs_encoded, segments);
    cr_expect_eq(r.nodes[0].bytes_sent,
                 segments * mc.pix.rle_run_bytes + pixels * mc.pix.rle_pixel_bytes);
    cr_expect_eq(r.nodes[1].bytes_sent, 0);
    comp_result_free(&r);
}

/* The encode and decode keys price what they count: raising each by 1000
 * cycles moves the frame with --rle and leaves it alone without. */
Test(rle, encode_and_decode_are_charged, .init = setup, .fini = teardown) {
    static const char *keys[] = {"rle_encode_run_cycles", "rle_encode_pixel_cycles",
                                 "rle_decode_run_cycles", "rle_decode_pixel_cycles"};
    comp_result base, plain;
    run(&mc, &teapot, "radixk", 3, 4, true, &base, NULL);
    run(&mc, &teapot, "radixk", 3, 4, false, &plain, NULL);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        machine_config slow = mc;
        *machine_cycles_field(&slow, keys[i]) += 1000000; /* a thousand cycles */
        comp_result r, q;
        run(&slow, &teapot, "radixk", 3, 4, true, &r, NULL);
        run(&slow, &teapot, "radixk", 3, 4, false, &q, NULL);
        cr_expect_gt(r.frame_ps, base.frame_ps, "%s", keys[i]);
        cr_expect_eq(q.frame_ps, plain.frame_ps, "%s without --rle", keys[i]);
        comp_result_free(&r);
        comp_result_free(&q);
    }
    comp_result_free(&base);
    comp_result_free(&plain);
}
