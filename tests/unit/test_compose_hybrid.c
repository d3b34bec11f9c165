/* test_compose_hybrid.c: the sort-middle / sort-last hybrid: the serial
 * image at every threshold and shape, its messages and bytes against
 * docs/compose.md's closed forms, geometry counted once, and DPF's pixels
 * when no triangle is big.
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

/* One frame with threshold `box` (0: the default); asserts it ran. */
static void run(const scene *s, const char *scheme, int rows, int cols, int box, bool rle,
                comp_result *r, rast_frame *img) {
    cc_run(s, &mc, scheme, rows, cols, W, H, (comp_options){.hybrid_box = box, .rle = rle}, r, img);
}

static const int shapes[][2] = {{2, 4}, {3, 4}, {1, 7}, {4, 6}, {5, 5}, {7, 1}};
static const int boxes[] = {1, 4, 0, 1 << 20};
#define NSHAPES (sizeof shapes / sizeof shapes[0])
#define NBOXES  (sizeof boxes / sizeof boxes[0])

/* Every shape and threshold, with and without --rle, both scenes: the
 * serial image; 2 (C - 1) + (R - 1) messages a node; bytes = record_bytes
 * x packed + screen_triangle_bytes x triangles sent (without --rle). */
Test(hybrid, matches_serial_with_the_closed_forms, .init = setup, .fini = teardown) {
    for (size_t i = 0; i < NSHAPES; i++)
        for (size_t b = 0; b < NBOXES; b++)
            for (int v = 0; v < 4; v++) {
                int R = shapes[i][0], C = shapes[i][1], P = R * C;
                bool rle = v & 1;
                const scene *s = v & 2 ? &tree : &teapot;
                comp_result r;
                rast_frame img;
                run(s, "hybrid", R, C, boxes[b], rle, &r, &img);
                cr_expect(cc_same(&img, v & 2 ? &ref_tree : &ref_teapot), "%dx%d box %d rle %d", R,
                          C, boxes[b], rle);
                cr_expect_eq(r.messages, (uint64_t)P * (2 * (C - 1) + (R - 1)));
                const comp_counts *t = &r.total;
                uint64_t tri = mc.pix.screen_triangle_bytes * t->tris_sent;
                if (!rle)
                    cr_expect_eq(r.bytes, mc.pix.record_bytes * t->pix_packed + tri, "%dx%d box %d",
                                 R, C, boxes[b]);
                else
                    cr_expect_eq(r.bytes, mc.pix.rle_run_bytes * t->rle_runs_encoded +
                                              mc.pix.rle_pixel_bytes * t->rle_pix_encoded + tri);
                cr_expect_eq(t->r.pix_merged, t->pix_packed);
                if (boxes[b] == 1 && C > 1) cr_expect_gt(t->tris_sent, 0, "%dx%d", R, C);
                if (boxes[b] == 1 << 20) cr_expect_eq(t->tris_sent, 0);
                rast_frame_free(&img);
                comp_result_free(&r);
            }
}

/* Geometry is paid once, by the triangle's own node, whatever goes
 * sort-middle; no big triangle: DPF's pixels and bytes, and C - 1 empty
 * triangle messages a node more. */
Test(hybrid, geometry_once_and_dpf_without_big_triangles, .init = setup, .fini = teardown) {
    for (size_t i = 0; i < NSHAPES; i++) {
        int R = shapes[i][0], C = shapes[i][1], P = R * C;
        comp_result d, all, none;
        run(&tree, "dpf", R, C, 0, false, &d, NULL);
        run(&tree, "hybrid", R, C, 1, false, &all, NULL);
        run(&tree, "hybrid", R, C, 1 << 20, false, &none, NULL);
        const rast_counts *a = &d.total.r, *b = &all.total.r;
        cr_expect(a->verts_transformed == b->verts_transformed && a->light_apps == b->light_apps &&
                      a->light_spec_apps == b->light_spec_apps && a->tris_in == b->tris_in &&
                      a->tris_clipped == b->tris_clipped,
                  "%dx%d: the geometry once", R, C);
        for (int n = 0; n < P; n++)
            cr_expect_eq(all.nodes[n].counts.r.tris_in, d.nodes[n].counts.r.tris_in,
                         "node %d fetches its own triangles", n);
        cr_expect_eq(none.bytes, d.bytes, "%dx%d", R, C);
        cr_expect_eq(none.total.pix_packed, d.total.pix_packed);
        cr_expect_eq(none.messages, d.messages + (uint64_t)P * (C - 1));
        if (C > 1) cr_expect_lt(all.total.pix_packed, d.total.pix_packed, "%dx%d", R, C);
        comp_result_free(&d);
        comp_result_free(&all);
        comp_result_free(&none);
    }
}
