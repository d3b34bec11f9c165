/* test_render.c: the rasterizer: watertightness and the fill rule, the Z
 * total order, clipping without out-of-bounds writes, facing and culling,
 * targets (rectangles, scanlines, routed) against the full frame, merge
 * and scan, counts, determinism. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render/rast.h"
#include "scenes/scene.h"
#include "tests/unit/render_support.h"

/* ------------------------------------------------------------ helpers */

/* A scene built by hand: one material, lights, a view. */
static void hand_scene(scene *s, size_t cap, bool two_sided) {
    memset(s, 0, sizeof *s);
    strcpy(s->name, "hand");
    s->tris = calloc(cap, sizeof *s->tris);
    s->mats = calloc(2, sizeof *s->mats);
    s->lights = calloc(2, sizeof *s->lights);
    cr_assert(s->tris && s->mats && s->lights);
    s->nmats = 2;
    for (int m = 0; m < 2; m++) {
        s->mats[m] = (scene_material){{1.0f, 0.5f, 0.25f}, 0.8f, 0.2f, 10.0f, 0, 1, two_sided};
    }
    s->mats[1].color[0] = 0.2f; /* a second colour to tell triangles apart */
    s->mats[1].color[2] = 0.9f;
    s->nlights = 1;
    s->lights[0] = (scene_light){{0, 0, 10}, {1, 1, 1}};
    s->view = (scene_view){{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 45.0f, 1.0f, 64, 64};
}

/* Append a triangle with one normal for all three vertices. */
static size_t add_tri(scene *s, const float a[3], const float b[3], const float c[3],
                      const float n[3], uint32_t mat) {
    scene_tri *t = &s->tris[s->ntris];
    memcpy(t->p[0], a, 12);
    memcpy(t->p[1], b, 12);
    memcpy(t->p[2], c, 12);
    for (int k = 0; k < 3; k++) memcpy(t->n[k], n, 12);
    t->material = mat;
    s->nobject_tris = s->ntris + 1;
    return s->ntris++;
}

/* The hand scene (room for 4 triangles) with a square from pixel corner
 * (16, 16) to (32, 32) of a 64 x 64 view, split on its diagonal into two
 * triangles (materials 0 and 1) facing the eye. */
static void square_scene(scene *s) {
    hand_scene(s, 4, false);
    float n[3] = {0, 0, 1};
    float a[3] = {-0.5f, 0.5f, 0}, b[3] = {0, 0.5f, 0}, c[3] = {0, 0, 0}, d[3] = {-0.5f, 0, 0};
    add_tri(s, a, d, c, n, 0);
    add_tri(s, a, c, b, n, 1);
    s->view = (scene_view){{0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 90.0f, 0.5f, 64, 64};
}

/* Append triangle with per-vertex normals = unit positions (a sphere). */
static void add_sphere_tri(scene *s, const float a[3], const float b[3], const float c[3]) {
    scene_tri *t = &s->tris[s->ntris++];
    const float *v[3] = {a, b, c};
    for (int k = 0; k < 3; k++) {
        memcpy(t->p[k], v[k], 12);
        float l = sqrtf(v[k][0] * v[k][0] + v[k][1] * v[k][1] + v[k][2] * v[k][2]);
        for (int j = 0; j < 3; j++) t->n[k][j] = v[k][j] / l;
    }
    s->nobject_tris = s->ntris;
}

/* A welded icosphere: shared vertex array, subdivided `levels` times,
 * counter-clockwise seen from outside. */
static void icosphere(scene *s, int levels, float radius) {
    const float t = 1.6180339887f;
    float vs[4096][3];
    int nv = 0;
    float base[12][3] = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    int faces[20 * 256][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                              {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                              {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                              {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    int nf = 20;
    for (int i = 0; i < 12; i++) {
        float l =
            sqrtf(base[i][0] * base[i][0] + base[i][1] * base[i][1] + base[i][2] * base[i][2]);
        for (int k = 0; k < 3; k++) vs[nv][k] = base[i][k] / l;
        nv++;
    }
    for (int lv = 0; lv < levels; lv++) {
        int nf2 = 0;
        static int f2[20 * 256][3];
        /* midpoint cache by brute force (small meshes) */
        static int ea[8192], eb[8192], em[8192];
        int ne = 0;
        for (int f = 0; f < nf; f++) {
            int mid[3];
            for (int e = 0; e < 3; e++) {
                int a = faces[f][e], b = faces[f][(e + 1) % 3];
                int lo = a < b ? a : b, hi = a < b ? b : a, m = -1;
                for (int i = 0; i < ne; i++)
                    if (ea[i] == lo && eb[i] == hi) m = em[i];
                if (m < 0) {
                    float p[3], l = 0;
                    for (int k = 0; k < 3; k++) {
                        p[k] = vs[a][k] + vs[b][k];
                        l += p[k] * p[k];
                    }
                    l = sqrtf(l);
                    for (int k = 0; k < 3; k++) vs[nv][k] = p[k] / l;
                    m = nv++;
                    ea[ne] = lo;
                    eb[ne] = hi;
                    em[ne++] = m;
                }
                mid[e] = m;
            }
            int a = faces[f][0], b = faces[f][1], c = faces[f][2];
            int nw[4][3] = {{a, mid[0], mid[2]},
                            {b, mid[1], mid[0]},
                            {c, mid[2], mid[1]},
                            {mid[0], mid[1], mid[2]}};
            memcpy(&f2[nf2], nw, sizeof nw);
            nf2 += 4;
        }
        memcpy(faces, f2, (size_t)nf2 * sizeof faces[0]);
        nf = nf2;
    }
    for (int i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) vs[i][k] *= radius;
    for (int f = 0; f < nf; f++)
        add_sphere_tri(s, vs[faces[f][0]], vs[faces[f][1]], vs[faces[f][2]]);
}

/* Render triangles 0..n-1 of ctx into a new full frame. */
static void render_full(const rast_ctx *ctx, size_t n, rast_frame *f, rast_counts *c) {
    cr_assert_eq(rast_frame_init(f, rast_ctx_width(ctx), rast_ctx_height(ctx)), 0);
    rast_target t = {.frame = f};
    cr_assert_eq(rast_draw(ctx, NULL, n, &t, c), 0);
}

/* Fragments per pixel: route every fragment to one buffer (no frame). */
static int *fragment_counts(const rast_ctx *ctx, size_t n, rast_counts *c) {
    int w = rast_ctx_width(ctx), h = rast_ctx_height(ctx);
    rast_regions r;
    cr_assert_eq(rast_regions_lines(&r, w, h, 1, 1), 0);
    rast_pixbuf b;
    rast_pixbuf_init(&b);
    rast_target t = {.regions = &r, .self = -1, .bufs = &b};
    cr_assert_eq(rast_draw(ctx, NULL, n, &t, c), 0);
    int *cnt = calloc((size_t)w * h, sizeof *cnt);
    for (size_t i = 0; i < b.n; i++) {
        cr_assert(b.px[i].x < w && b.px[i].y < h);
        cnt[(size_t)b.px[i].y * w + b.px[i].x]++;
    }
    cr_assert_eq(c->pix_appended, b.n);
    rast_pixbuf_free(&b);
    rast_regions_free(&r);
    return cnt;
}

/* Pixel-by-pixel equality of sub-frame g with full frame f where g holds. */
static void expect_same_pixels(const rast_frame *f, const rast_frame *g) {
    size_t held = 0;
    for (int y = 0; y < f->height; y++)
        for (int x = 0; x < f->width; x++) {
            size_t i, j;
            if (!rast_frame_holds(g, x, y, &j)) continue;
            cr_assert(rast_frame_holds(f, x, y, &i));
            cr_assert_eq(g->key[j], f->key[i], "key differs at (%d, %d)", x, y);
            cr_assert_eq(g->color[j], f->color[i], "colour differs at (%d, %d)", x, y);
            held++;
        }
    cr_assert_eq(held, (size_t)g->nrows * g->stride);
}

/* Same colours and keys everywhere. */
static void expect_same_frame(const rast_frame *a, const rast_frame *b) {
    cr_assert_eq(a->nrows * a->stride, b->nrows * b->stride);
    size_t n = (size_t)a->nrows * a->stride;
    for (size_t i = 0; i < n; i++) {
        cr_assert_eq(a->key[i], b->key[i], "key differs at pixel %zu", i);
        cr_assert_eq(a->color[i], b->color[i], "colour differs at pixel %zu", i);
    }
}

static size_t active(const rast_frame *f) {
    size_t n = 0;
    for (size_t i = 0; i < (size_t)f->nrows * f->stride; i++) n += f->key[i] != RAST_KEY_EMPTY;
    return n;
}

/* The test teapot: SPD's at size 8 with its checkerboard, two-sided. */
static void load_teapot(scene *s, int size, bool board) {
    scene_options o = {
        .source = "teapot", .size = size, .board = board, .ground = -1, .two_sided = true};
    char err[256];
    cr_assert_eq(scene_load(&o, s, err, sizeof err), 0, "%s", err);
}

/* The teapot (size, with its board), prepared at w x h and drawn whole
 * into *ref with its counts in *c: the reference most tests compare with. */
static rast_ctx *teapot_reference(scene *s, int size, int w, int h, rast_frame *ref,
                                  rast_counts *c) {
    load_teapot(s, size, true);
    rast_ctx *ctx = test_prepare(s, w, h);
    render_full(ctx, s->ntris, ref, c);
    return ctx;
}

/* ------------------------------------------------------------ fill rule */

Test(render, icosphere_watertight_one_sided) {
    scene s;
    hand_scene(&s, 20 * 256, false);
    icosphere(&s, 3, 1.0f);
    /* camera off-axis so that edges cross pixel rows at all slopes */
    s.view =
        (scene_view){{1.3f, 2.1f, 4.7f}, {0.02f, -0.03f, 0.01f}, {0, 1, 0}, 40.0f, 1.0f, 96, 96};
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    rast_counts c = {0};
    int *cnt = fragment_counts(ctx, s.ntris, &c);
    /* the silhouette: a circle of angular radius asin(r / d) */
    double d = sqrt(1.3 * 1.3 + 2.1 * 2.1 + 4.7 * 4.7);
    double rpix = tan(asin(1.0 / d)) / tan(20.0 * M_PI / 180.0) * 48.0;
    size_t inside = 0;
    for (int y = 0; y < 96; y++)
        for (int x = 0; x < 96; x++) {
            int k = cnt[y * 96 + x];
            cr_assert(k <= 1, "pixel (%d, %d) written %d times by front faces", x, y, k);
            /* the centre of the view is not exactly the sphere's centre:
             * measure from the projected centre, found as the mean below */
            (void)k;
        }
    /* projected centre: mean of covered pixels */
    double mx = 0, my = 0, n = 0;
    for (int y = 0; y < 96; y++)
        for (int x = 0; x < 96; x++)
            if (cnt[y * 96 + x]) {
                mx += x + 0.5;
                my += y + 0.5;
                n++;
            }
    cr_assert(n > 1000);
    mx /= n;
    my /= n;
    for (int y = 0; y < 96; y++)
        for (int x = 0; x < 96; x++) {
            double r = hypot(x + 0.5 - mx, y + 0.5 - my);
            /* icosphere level 3 deviates from the sphere by < 1% of r */
            if (r < rpix * 0.97 - 1.0) {
                cr_assert_eq(cnt[y * 96 + x], 1, "hole at (%d, %d)", x, y);
                inside++;
            }
            if (r > rpix + 1.5) cr_assert_eq(cnt[y * 96 + x], 0, "outside (%d, %d)", x, y);
        }
    cr_assert(inside > 1000);
    cr_assert(c.tris_culled > s.ntris / 3, "culled %llu", (unsigned long long)c.tris_culled);
    free(cnt);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, icosphere_two_sided_covers_twice) {
    scene s;
    hand_scene(&s, 20 * 256, true);
    icosphere(&s, 2, 1.0f);
    s.view = (scene_view){{0.4f, -0.7f, 4.0f}, {0, 0, 0}, {0, 1, 0}, 45.0f, 1.0f, 64, 64};
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    rast_counts c = {0};
    int *cnt = fragment_counts(ctx, s.ntris, &c);
    size_t twice = 0;
    for (int i = 0; i < 64 * 64; i++) {
        cr_assert(cnt[i] == 0 || cnt[i] == 2, "pixel %d covered %d times", i, cnt[i]);
        twice += cnt[i] == 2;
    }
    cr_assert(twice > 500);
    cr_assert_eq(c.tris_culled, 0);
    free(cnt);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, fan_and_grid_cover_each_centre_once) {
    /* A fan of 24 triangles round a vertex, and a grid whose vertices sit
     * on pixel corners and centres: every centre on a shared edge or vertex
     * must be drawn once. The camera looks down -z; 90 degrees at 64 x 64
     * maps x in [-1, 1] to 64 pixels. */
    scene s;
    hand_scene(&s, 2000, false);
    float n[3] = {0, 0, 1};
    float c0[3] = {-0.5f + 1.0f / 64, 0.25f + 1.0f / 64, 0};
    for (int i = 0; i < 24; i++) {
        double a0 = 2 * M_PI * i / 24, a1 = 2 * M_PI * (i + 1) / 24;
        float p0[3] = {c0[0] + 0.4f * (float)cos(a0), c0[1] + 0.3f * (float)sin(a0), 0};
        float p1[3] = {c0[0] + 0.4f * (float)cos(a1), c0[1] + 0.3f * (float)sin(a1), 0};
        add_tri(&s, c0, p0, p1, n, (uint32_t)(i & 1));
    }
    /* grid on x in [0.1, 0.85], y in [-0.9, -0.15], cells of 3/64 */
    for (int i = 0; i < 16; i++)
        for (int j = 0; j < 16; j++) {
            float x0 = 0.1f + i * 3.0f / 64, x1 = x0 + 3.0f / 64;
            float y0 = -0.9f + j * 3.0f / 64, y1 = y0 + 3.0f / 64;
            float a[3] = {x0, y0, 0}, b[3] = {x1, y0, 0}, cc[3] = {x1, y1, 0}, d[3] = {x0, y1, 0};
            if ((i + j) & 1) {
                add_tri(&s, a, b, cc, n, 0);
                add_tri(&s, a, cc, d, n, 1);
            } else {
                add_tri(&s, a, b, d, n, 0);
                add_tri(&s, b, cc, d, n, 1);
            }
        }
    s.view = (scene_view){{0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 90.0f, 0.5f, 64, 64};
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    rast_counts c = {0};
    int *cnt = fragment_counts(ctx, s.ntris, &c);
    for (int y = 0; y < 64; y++)
        for (int x = 0; x < 64; x++) {
            double wx = (x + 0.5) / 32.0 - 1.0, wy = 1.0 - (y + 0.5) / 32.0;
            int k = cnt[y * 64 + x];
            cr_assert(k <= 1, "(%d, %d) drawn %d times", x, y, k);
            double ex = (wx - c0[0]) / 0.4, ey = (wy - c0[1]) / 0.3;
            if (ex * ex + ey * ey < 0.85) cr_assert_eq(k, 1, "fan hole at (%d, %d)", x, y);
            if (wx > 0.1 + 1e-3 && wx < 0.85 - 1e-3 && wy > -0.9 + 1e-3 && wy < -0.15 - 1e-3)
                cr_assert_eq(k, 1, "grid hole at (%d, %d)", x, y);
        }
    cr_assert_eq(c.tris_culled, 0);
    free(cnt);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, top_left_rule_on_pixel_aligned_square) {
    /* A square from pixel corner (16, 16) to (32, 32) split on its
     * diagonal. With exact corners, the pixels whose centres are inside
     * are exactly columns and rows 16..31: 256 pixels, none twice. The
     * view maps world x = X / 32 - 1 with 90 degrees; to be exact in fixed
     * point we place the square well inside and count. */
    scene s;
    square_scene(&s);
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    rast_counts c = {0};
    int *cnt = fragment_counts(ctx, s.ntris, &c);
    size_t total = 0;
    for (int i = 0; i < 64 * 64; i++) {
        cr_assert(cnt[i] <= 1);
        total += cnt[i];
    }
    cr_assert_eq(total, 256, "square covers %zu pixels", total);
    for (int y = 16; y < 32; y++)
        for (int x = 16; x < 32; x++) cr_assert_eq(cnt[y * 64 + x], 1, "(%d, %d)", x, y);
    cr_assert_eq(c.pix_appended, 256);
    cr_assert_eq(c.tris_setup, 2);
    cr_assert_eq(c.tris_rasterized, 2);
    free(cnt);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* ------------------------------------------------------------ Z order */

Test(render, nearer_wins_in_either_order) {
    scene s;
    hand_scene(&s, 4, false);
    float n[3] = {0, 0, 1};
    float a[3] = {-1, -1, 0}, b[3] = {1, -1, 0}, c2[3] = {0, 1, 0};
    float a2[3] = {-1, -1, 0.5f}, b2[3] = {1, -1, 0.5f}, c3[3] = {0, 1, 0.5f};
    add_tri(&s, a, b, c2, n, 0);   /* far, colour 0 */
    add_tri(&s, a2, b2, c3, n, 1); /* near, colour 1 */
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    rast_frame f1, f2;
    rast_counts c = {0};
    render_full(ctx, 2, &f1, &c);
    cr_assert_eq(rast_frame_init(&f2, 64, 64), 0);
    uint32_t rev[2] = {1, 0};
    rast_target t = {.frame = &f2};
    cr_assert_eq(rast_draw(ctx, rev, 2, &t, &c), 0);
    expect_same_frame(&f1, &f2);
    size_t i;
    cr_assert(rast_frame_holds(&f1, 32, 40, &i));
    cr_assert_eq(rast_key_tri(f1.key[i]), 1, "the nearer triangle wins");
    /* every pixel the near one covers has its index */
    size_t near_px = 0;
    for (size_t k = 0; k < 64 * 64; k++)
        near_px += f1.key[k] != RAST_KEY_EMPTY && rast_key_tri(f1.key[k]) == 1;
    cr_assert(near_px > 100);
    rast_frame_free(&f1);
    rast_frame_free(&f2);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, equal_depth_breaks_by_triangle_index) {
    scene s;
    hand_scene(&s, 4, false);
    float n[3] = {0, 0, 1};
    float a[3] = {-1, -1, 0}, b[3] = {1, -1, 0}, c2[3] = {0, 1, 0};
    add_tri(&s, a, b, c2, n, 1);
    add_tri(&s, a, b, c2, n, 0); /* the same triangle again, other colour */
    add_tri(&s, a, b, c2, n, 1);
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    uint32_t orders[3][3] = {{0, 1, 2}, {2, 1, 0}, {1, 2, 0}};
    rast_frame ref;
    rast_counts c = {0};
    render_full(ctx, 3, &ref, &c);
    for (size_t k = 0; k < 64 * 64; k++)
        if (ref.key[k] != RAST_KEY_EMPTY) cr_assert_eq(rast_key_tri(ref.key[k]), 0);
    cr_assert(active(&ref) > 200);
    for (int o = 0; o < 3; o++) {
        rast_frame f;
        cr_assert_eq(rast_frame_init(&f, 64, 64), 0);
        rast_target t = {.frame = &f};
        cr_assert_eq(rast_draw(ctx, orders[o], 3, &t, &c), 0);
        expect_same_frame(&ref, &f);
        rast_frame_free(&f);
    }
    rast_frame_free(&ref);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, shuffled_order_gives_identical_frame) {
    scene s;
    rast_frame ref, f;
    rast_counts c1 = {0}, c2 = {0};
    rast_ctx *ctx = teapot_reference(&s, 6, 128, 96, &ref, &c1);
    uint32_t *perm = malloc(s.ntris * sizeof *perm);
    for (size_t i = 0; i < s.ntris; i++) perm[i] = (uint32_t)i;
    uint64_t st = 12345;
    for (size_t i = s.ntris - 1; i > 0; i--) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        size_t j = (size_t)((st >> 33) % (i + 1));
        uint32_t tmp = perm[i];
        perm[i] = perm[j];
        perm[j] = tmp;
    }
    cr_assert_eq(rast_frame_init(&f, 128, 96), 0);
    rast_target t = {.frame = &f};
    cr_assert_eq(rast_draw(ctx, perm, s.ntris, &t, &c2), 0);
    expect_same_frame(&ref, &f);
    cr_assert_eq(rast_frame_hash(&ref), rast_frame_hash(&f));
    /* per-triangle counts do not depend on the order; writes do */
    cr_assert_eq(c1.pix_tested, c2.pix_tested);
    cr_assert_eq(c1.tris_setup, c2.tris_setup);
    cr_assert_eq(c1.spans, c2.spans);
    /* nothing is clipped here: every triangle is culled, rejected or set up */
    cr_assert_eq(c1.tris_clipped, 0);
    cr_assert_eq(c1.tris_in, c1.tris_culled + c1.tris_rejected + c1.tris_setup);
    /* every non-degenerate triangle is transformed, in any order; those
     * that pass the facing and area tests are lit, whether or not their
     * set-up finds a pixel centre */
    cr_assert_eq(c1.verts_transformed, 3 * test_nondegenerate(&s, NULL, s.ntris));
    cr_assert_eq(c1.verts_lit, c2.verts_lit);
    cr_assert_eq(c1.light_apps, 2 * c1.verts_lit);
    cr_assert(c1.verts_lit <= 3 * (c1.tris_in - c1.tris_culled));
    cr_assert(c1.verts_lit >= 3 * c1.tris_setup);
    free(perm);
    rast_frame_free(&ref);
    rast_frame_free(&f);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* ------------------------------------------------------------ clipping */

#define PAD      4096
#define CANARY_C 0xdeadbeefu
#define CANARY_K 0x0123456789abcdefull

/* A frame whose arrays sit between canary pads. */
typedef struct padded {
    rast_frame f;
    uint32_t *cbase;
    uint64_t *kbase;
    int32_t *rbase;
} padded;

static void padded_init(padded *p, int w, int h, int x0, int y0, int x1, int y1, int step) {
    rast_frame tmp;
    cr_assert_eq(step == 1 ? rast_frame_init_rect(&tmp, w, h, x0, y0, x1, y1)
                           : rast_frame_init_lines(&tmp, w, h, y0, step),
                 0);
    size_t npix = (size_t)tmp.nrows * tmp.stride;
    p->cbase = malloc((npix + 2 * PAD) * 4);
    p->kbase = malloc((npix + 2 * PAD) * 8);
    p->rbase = malloc(((size_t)h + 2 * PAD) * 4);
    for (size_t i = 0; i < npix + 2 * PAD; i++) {
        p->cbase[i] = CANARY_C;
        p->kbase[i] = CANARY_K;
    }
    for (size_t i = 0; i < (size_t)h + 2 * PAD; i++) p->rbase[i] = -7;
    p->f = tmp;
    p->f.color = p->cbase + PAD;
    p->f.key = p->kbase + PAD;
    p->f.rowidx = p->rbase + PAD;
    memcpy(p->f.color, tmp.color, npix * 4);
    memcpy(p->f.key, tmp.key, npix * 8);
    memcpy(p->f.rowidx, tmp.rowidx, (size_t)h * 4);
    rast_frame_free(&tmp);
}

static void padded_check_free(padded *p) {
    size_t npix = (size_t)p->f.nrows * p->f.stride;
    for (size_t i = 0; i < PAD; i++) {
        cr_assert_eq(p->cbase[i], CANARY_C, "colour canary before, %zu", i);
        cr_assert_eq(p->cbase[PAD + npix + i], CANARY_C, "colour canary after, %zu", i);
        cr_assert_eq(p->kbase[i], CANARY_K);
        cr_assert_eq(p->kbase[PAD + npix + i], CANARY_K);
    }
    free(p->cbase);
    free(p->kbase);
    free(p->rbase);
}

/* Triangles crossing the near plane, reaching far past the screen edges,
 * lying behind the eye; a ground plane under the camera. */
static void clip_scene(scene *s) {
    hand_scene(s, 64, false);
    float up[3] = {0, 1, 0}, toward[3] = {0, 0, 1};
    /* ground y = -1 from behind the eye to far ahead */
    float g0[3] = {-500, -1, 50}, g1[3] = {500, -1, 50}, g2[3] = {500, -1, -500},
          g3[3] = {-500, -1, -500};
    add_tri(s, g0, g1, g2, up, 0);
    add_tri(s, g0, g2, g3, up, 1);
    /* a huge wall at z = -20 covering far beyond the guard band */
    float w0[3] = {-1e6f, -1e6f, -20}, w1[3] = {1e6f, -1e6f, -20}, w2[3] = {0, 1e6f, -20};
    add_tri(s, w0, w1, w2, toward, 1);
    /* a triangle through the eye's plane, close */
    float n0[3] = {-0.3f, 0.1f, 5.5f}, n1[3] = {0.4f, -0.2f, 4.2f}, n2[3] = {0.1f, 0.5f, 3.0f};
    add_tri(s, n0, n1, n2, toward, 0);
    /* entirely behind the eye */
    float b0[3] = {-1, 0, 8}, b1[3] = {1, 0, 8}, b2[3] = {0, 1, 8}, away[3] = {0, 0, -1};
    add_tri(s, b0, b1, b2, away, 0);
    /* a sliver from far left off-screen to far right, on screen rows */
    float s0[3] = {-3000, 0.2f, 0}, s1[3] = {3000, 0.25f, 0}, s2[3] = {-3000, 0.3f, 0};
    add_tri(s, s0, s1, s2, toward, 0);
    s->view = (scene_view){{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 60.0f, 0.5f, 80, 60};
}

Test(render, clipping_stays_in_bounds_and_matches_targets) {
    scene s;
    clip_scene(&s);
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    padded full;
    padded_init(&full, 80, 60, 0, 0, 80, 60, 1);
    rast_counts c = {0};
    rast_target t = {.frame = &full.f};
    cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &t, &c), 0);
    cr_assert(c.tris_clipped >= 4, "clipped %llu", (unsigned long long)c.tris_clipped);
    cr_assert(c.tris_rejected >= 1, "the triangle behind the eye");
    /* the wall covers every pixel not covered by something nearer */
    cr_assert_eq(active(&full.f), 80 * 60);
    /* the bottom row shows the ground, which passes under the eye */
    size_t i;
    cr_assert(rast_frame_holds(&full.f, 40, 59, &i));
    cr_assert(rast_key_tri(full.f.key[i]) <= 1, "ground at the bottom, got %u",
              rast_key_tri(full.f.key[i]));
    /* sub-targets inside canaries: rectangles at the edges, scanlines */
    int rects[4][4] = {{0, 0, 13, 7}, {70, 50, 80, 60}, {33, 0, 34, 60}, {0, 29, 80, 31}};
    for (int r = 0; r < 4; r++) {
        padded p;
        padded_init(&p, 80, 60, rects[r][0], rects[r][1], rects[r][2], rects[r][3], 1);
        rast_target tp = {.frame = &p.f};
        rast_counts cp = {0};
        cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &tp, &cp), 0);
        expect_same_pixels(&full.f, &p.f);
        padded_check_free(&p);
    }
    for (int first = 0; first < 3; first++) {
        padded p;
        padded_init(&p, 80, 60, 0, first, 80, 60, 3);
        rast_target tp = {.frame = &p.f};
        rast_counts cp = {0};
        cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &tp, &cp), 0);
        expect_same_pixels(&full.f, &p.f);
        padded_check_free(&p);
    }
    padded_check_free(&full);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* 3,000 random two-sided triangles seen at 50 x 40 from a seed: mostly
 * near the view, some huge, some behind the eye, and with slivers some
 * tiny ones too. */
static void random_scene(scene *s, uint64_t seed, bool slivers) {
    hand_scene(s, 3000, true);
    uint64_t st = seed;
    for (int i = 0; i < 3000; i++) {
        float p[3][3];
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++) {
                st = st * 6364136223846793005ull + 1442695040888963407ull;
                double u = (double)(st >> 11) / 9007199254740992.0;
                double scale = (i % 7 == 0)              ? 1e5
                               : (i % 5 == 0)            ? 30
                               : (slivers && i % 3 == 0) ? 0.05
                                                         : 3;
                p[k][j] = (float)((u * 2 - 1) * scale);
            }
        float n[3] = {0, 0, 1};
        add_tri(s, p[0], p[1], p[2], n, (uint32_t)(i & 1));
    }
    s->view = (scene_view){{0.3f, 0.2f, 4}, {0, 0, 0}, {0, 1, 0}, 50.0f, 0.7f, 50, 40};
}

Test(render, random_triangles_never_write_out_of_bounds) {
    scene s;
    random_scene(&s, 99, false);
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    padded full;
    padded_init(&full, 50, 40, 0, 0, 50, 40, 1);
    rast_target t = {.frame = &full.f};
    rast_counts c = {0};
    cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &t, &c), 0);
    cr_assert(c.tris_clipped > 100);
    padded p;
    padded_init(&p, 50, 40, 7, 5, 31, 22, 1);
    rast_target tp = {.frame = &p.f};
    cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &tp, &c), 0);
    expect_same_pixels(&full.f, &p.f);
    padded_check_free(&p);
    padded_check_free(&full);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* ------------------------------------------------------------ facing */

/* The order of the stages: a triangle is fetched and transformed, then
 * tested against the view, for zero area and for its facing; only what
 * survives is lit, and then set up (where a triangle that covers no
 * pixel centre is rejected after its lighting). */
Test(render, lighting_waits_for_the_view_and_facing_tests) {
    scene s;
    hand_scene(&s, 8, false);
    float toward[3] = {0, 0, 1}, away[3] = {0, 0, -1};
    float a[3] = {-1, -1, 0}, b[3] = {1, -1, 0}, c2[3] = {0, 1, 0};
    add_tri(&s, a, b, c2, toward, 0); /* 0: drawn               */
    add_tri(&s, a, b, c2, away, 0);   /* 1: back face, culled   */
    float fa[3] = {40, 40, 0}, fb[3] = {42, 40, 0}, fc[3] = {41, 42, 0};
    add_tri(&s, fa, fb, fc, toward, 0); /* 2: outside the view    */
    /* 3: a sliver between pixel centres: passes every test, then its
     * set-up finds no centre */
    float sa[3] = {0.001f, 0.001f, 0}, sb[3] = {0.004f, 0.001f, 0}, sc[3] = {0.002f, 0.004f, 0};
    add_tri(&s, sa, sb, sc, toward, 0);
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    const uint64_t lit[4] = {3, 0, 0, 3}, culled[4] = {0, 1, 0, 0};
    const uint64_t rejected[4] = {0, 0, 1, 1}, setup[4] = {1, 0, 0, 0};
    for (uint32_t i = 0; i < 4; i++) {
        rast_frame f;
        cr_assert_eq(rast_frame_init(&f, 64, 64), 0);
        rast_counts c = {0};
        cr_assert_eq(rast_draw(ctx, &i, 1, &(rast_target){.frame = &f}, &c), 0);
        cr_assert_eq(c.verts_transformed, 3, "triangle %u", i);
        cr_assert_eq(c.verts_lit, lit[i], "triangle %u lit", i);
        cr_assert_eq(c.light_apps, lit[i], "one light");
        cr_assert_eq(c.tris_culled, culled[i], "triangle %u", i);
        cr_assert_eq(c.tris_rejected, rejected[i], "triangle %u", i);
        cr_assert_eq(c.tris_setup, setup[i], "triangle %u", i);
        rast_frame_free(&f);
    }
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, front_follows_vertex_normals_not_winding) {
    scene s;
    hand_scene(&s, 4, false);
    float a[3] = {-1, -1, 0}, b[3] = {1, -1, 0}, c2[3] = {0, 1, 0};
    float toward[3] = {0, 0, 1}, away[3] = {0, 0, -1};
    add_tri(&s, a, b, c2, toward, 0); /* CCW, normals to the eye: drawn   */
    add_tri(&s, a, c2, b, toward, 0); /* CW, normals to the eye: drawn    */
    add_tri(&s, a, b, c2, away, 0);   /* CCW, normals away: culled        */
    add_tri(&s, a, c2, b, away, 0);   /* CW, normals away: culled         */
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    for (uint32_t i = 0; i < 4; i++) {
        rast_frame f;
        cr_assert_eq(rast_frame_init(&f, 64, 64), 0);
        rast_target t = {.frame = &f};
        rast_counts c = {0};
        cr_assert_eq(rast_draw(ctx, &i, 1, &t, &c), 0);
        if (i < 2) {
            cr_assert(active(&f) > 200, "triangle %u drawn", i);
            cr_assert_eq(c.tris_culled, 0);
        } else {
            cr_assert_eq(active(&f), 0, "triangle %u culled", i);
            cr_assert_eq(c.tris_culled, 1);
            /* transformed, then culled before lighting */
            cr_assert_eq(c.verts_lit, 0);
            cr_assert_eq(c.light_apps, 0);
            cr_assert_eq(c.verts_transformed, 3);
            cr_assert_eq(c.tris_setup, 0);
        }
        rast_frame_free(&f);
    }
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, two_sided_lit_from_the_side_facing_the_eye) {
    scene s;
    hand_scene(&s, 4, true);
    s.mats[0].ks = 0; /* diffuse only: the colour is kd * colour * N.L */
    float a[3] = {-1, -1, 0}, b[3] = {1, -1, 0}, c2[3] = {0, 1, 0};
    float toward[3] = {0, 0, 1}, away[3] = {0, 0, -1};
    add_tri(&s, a, b, c2, toward, 0);
    add_tri(&s, a, b, c2, away, 0);
    s.lights[0].pos[2] = 1e4f; /* light straight in front: N.L ~ 1 */
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    uint32_t col[2];
    for (uint32_t i = 0; i < 2; i++) {
        rast_frame f;
        cr_assert_eq(rast_frame_init(&f, 64, 64), 0);
        rast_target t = {.frame = &f};
        rast_counts c = {0};
        cr_assert_eq(rast_draw(ctx, &i, 1, &t, &c), 0);
        size_t k;
        cr_assert(rast_frame_holds(&f, 32, 36, &k));
        cr_assert_neq(f.key[k], RAST_KEY_EMPTY);
        col[i] = f.color[k];
        rast_frame_free(&f);
    }
    cr_assert_eq(col[0], col[1], "both sides lit alike: %08x %08x", col[0], col[1]);
    /* kd 0.8 x (1, 0.5, 0.25) x 1 light at N.L ~ 1 */
    cr_assert_eq(col[0] & 0xff, 204);
    cr_assert_eq((col[0] >> 8) & 0xff, 102);
    cr_assert_eq((col[0] >> 16) & 0xff, 51);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* ------------------------------------------------------------ targets */

Test(render, routed_targets_merge_back_to_the_full_frame) {
    scene s;
    const int W = 96, H = 80;
    rast_frame ref;
    rast_counts cref = {0};
    rast_ctx *ctx = teapot_reference(&s, 8, W, H, &ref, &cref);
    cr_assert(active(&ref) > 2000);

    for (int kind = 0; kind < 2; kind++) {
        rast_regions r;
        int nown;
        if (kind == 0) {
            nown = 6;
            cr_assert_eq(rast_regions_blocks(&r, W, H, 3, 2), 0);
        } else {
            nown = 7;
            cr_assert_eq(rast_regions_lines(&r, W, H, 7, 2), 0);
        }
        /* P = 5 nodes, each renders its dealt triangles routed to the
         * nown destinations; destination d's own pixels stay local. */
        const int P = 5;
        rast_pixbuf bufs[8];
        for (int d = 0; d < nown; d++) rast_pixbuf_init(&bufs[d]);
        rast_frame local[8];
        for (int d = 0; d < nown; d++) cr_assert_eq(rast_frame_init(&local[d], W, H), 0);
        uint32_t *idx = malloc(s.ntris * sizeof *idx);
        rast_counts c = {0};
        for (int node = 0; node < P; node++) {
            size_t n = scene_deal(s.ntris, P, 3, node, idx);
            int self = node % nown;
            rast_target t = {.frame = &local[self], .regions = &r, .self = self, .bufs = bufs};
            cr_assert_eq(rast_draw(ctx, idx, n, &t, &c), 0);
        }
        /* every appended pixel is in its destination's region */
        for (int d = 0; d < nown; d++)
            for (size_t i = 0; i < bufs[d].n; i++)
                cr_assert_eq(rast_regions_owner(&r, bufs[d].px[i].x, bufs[d].px[i].y), d);
        /* local frames hold only their own region */
        for (int d = 0; d < nown; d++)
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++)
                    if (local[d].key[y * W + x] != RAST_KEY_EMPTY)
                        cr_assert_eq(rast_regions_owner(&r, x, y), d);
        /* compose: scan the locals, merge everything into one frame */
        rast_frame out;
        cr_assert_eq(rast_frame_init(&out, W, H), 0);
        rast_counts cm = {0};
        size_t merged = 0;
        for (int d = 0; d < nown; d++) {
            rast_pixbuf sc;
            rast_pixbuf_init(&sc);
            cr_assert_eq(rast_frame_scan(&local[d], &sc, &cm), 0);
            cr_assert_eq(rast_merge(&out, sc.px, sc.n, &cm), 0);
            merged += sc.n;
            /* merge appended records in reverse order: order must not matter */
            for (size_t i = bufs[d].n; i-- > 0;) rast_merge(&out, &bufs[d].px[i], 1, &cm);
            merged += bufs[d].n;
            rast_pixbuf_free(&sc);
        }
        cr_assert_eq(cm.pix_merged, merged);
        cr_assert_eq(cm.pix_scanned, (uint64_t)nown * W * H);
        expect_same_frame(&ref, &out);
        /* the routed pieces tested or appended exactly the full frame's fragments */
        cr_assert_eq(c.pix_tested + c.pix_appended, cref.pix_tested);
        cr_assert(c.pix_appended > 0);
        rast_frame_free(&out);
        for (int d = 0; d < nown; d++) {
            rast_frame_free(&local[d]);
            rast_pixbuf_free(&bufs[d]);
        }
        free(idx);
        rast_regions_free(&r);
    }
    rast_frame_free(&ref);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, block_and_line_frames_equal_the_full_frame) {
    scene s;
    const int W = 96, H = 80;
    rast_frame ref;
    rast_counts cref = {0};
    rast_ctx *ctx = teapot_reference(&s, 8, W, H, &ref, &cref);
    /* a 4 x 3 tiling: the pixels tested add up to the full frame's */
    uint64_t tested = 0;
    for (int by = 0; by < 3; by++)
        for (int bx = 0; bx < 4; bx++) {
            rast_frame f;
            cr_assert_eq(rast_frame_init_rect(&f, W, H, bx * W / 4, by * H / 3, (bx + 1) * W / 4,
                                              (by + 1) * H / 3),
                         0);
            rast_target t = {.frame = &f};
            rast_counts c = {0};
            cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &t, &c), 0);
            expect_same_pixels(&ref, &f);
            tested += c.pix_tested;
            rast_frame_free(&f);
        }
    cr_assert_eq(tested, cref.pix_tested);
    tested = 0;
    for (int first = 0; first < 4; first++) {
        rast_frame f;
        cr_assert_eq(rast_frame_init_lines(&f, W, H, first, 4), 0);
        rast_target t = {.frame = &f};
        rast_counts c = {0};
        cr_assert_eq(rast_draw(ctx, NULL, s.ntris, &t, &c), 0);
        expect_same_pixels(&ref, &f);
        tested += c.pix_tested;
        rast_frame_free(&f);
    }
    cr_assert_eq(tested, cref.pix_tested);
    rast_frame_free(&ref);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, routed_scan_sends_each_pixel_to_its_owner) {
    scene s;
    load_teapot(&s, 4, false);
    rast_ctx *ctx = test_prepare(&s, 64, 64);
    rast_frame f;
    rast_counts c = {0};
    render_full(ctx, s.ntris, &f, &c);
    rast_regions r;
    cr_assert_eq(rast_regions_blocks(&r, 64, 64, 2, 3), 0);
    rast_pixbuf b[6];
    for (int d = 0; d < 6; d++) rast_pixbuf_init(&b[d]);
    rast_counts cs = {0};
    cr_assert_eq(rast_frame_scan_routed(&f, &r, b, &cs), 0);
    cr_assert_eq(cs.pix_scanned, 64 * 64);
    size_t total = 0;
    for (int d = 0; d < 6; d++) {
        for (size_t i = 0; i < b[d].n; i++)
            cr_assert_eq(rast_regions_owner(&r, b[d].px[i].x, b[d].px[i].y), d);
        total += b[d].n;
    }
    cr_assert_eq(total, active(&f));
    cr_assert_eq(cs.pix_appended, total);
    rast_frame g;
    cr_assert_eq(rast_frame_init(&g, 64, 64), 0);
    rast_counts cc = {0};
    rast_frame_clear(&g, &cc);
    cr_assert_eq(cc.pix_cleared, 64 * 64);
    for (int d = 5; d >= 0; d--) rast_merge(&g, b[d].px, b[d].n, &cc);
    cr_assert_eq(cc.pix_merged, total);
    expect_same_frame(&f, &g);
    for (int d = 0; d < 6; d++) rast_pixbuf_free(&b[d]);
    rast_frame_free(&f);
    rast_frame_free(&g);
    rast_regions_free(&r);
    rast_ctx_free(ctx);
    scene_free(&s);
}

Test(render, merge_skips_records_outside_the_frame) {
    rast_frame f;
    cr_assert_eq(rast_frame_init_rect(&f, 32, 32, 8, 8, 16, 16), 0);
    rast_pixel px[3] = {{9, 9, 0xff0000ffu, 5}, {3, 9, 1, 1}, {9, 20, 1, 1}};
    rast_counts c = {0};
    cr_assert_eq(rast_merge(&f, px, 3, &c), 2);
    cr_assert_eq(c.pix_merged, 1);
    size_t i;
    cr_assert(rast_frame_holds(&f, 9, 9, &i));
    cr_assert_eq(f.key[i], 5);
    rast_pixel worse = {9, 9, 7, 6};
    rast_merge(&f, &worse, 1, &c);
    cr_assert_eq(f.color[i], 0xff0000ffu, "a larger key loses");
    rast_frame_free(&f);
}

/* ------------------------------------------------------------ counts */

Test(render, counts_of_one_square) {
    scene s;
    square_scene(&s);
    const scene_tri *upper = &s.tris[1];
    float away[3] = {0, 0, -1};
    add_tri(&s, upper->p[0], upper->p[1], upper->p[2], away, 1); /* culled, unlit */
    s.nlights = 2;
    s.lights[1] = (scene_light){{5, 5, 5}, {1, 1, 1}};
    rast_ctx *ctx = test_prepare(&s, 0, 0);
    rast_frame f;
    rast_counts c = {0};
    render_full(ctx, 3, &f, &c);
    cr_assert_eq(c.tris_in, 3);
    cr_assert_eq(c.tris_culled, 1);
    cr_assert_eq(c.verts_transformed, 9);
    cr_assert_eq(c.verts_lit, 6, "the culled triangle is not lit");
    cr_assert_eq(c.light_apps, 12);
    cr_assert_eq(c.light_spec_apps, 12, "Ks 0.2: every application is specular");
    cr_assert_eq(c.tris_setup, 2);
    cr_assert_eq(c.tris_rasterized, 2);
    /* the diagonal is a left edge of the upper-right triangle, which
     * takes the centres on it: the lower-left one has nothing on row 16 */
    cr_assert_eq(c.spans, 31);
    cr_assert_eq(c.pix_tested, 256);
    cr_assert_eq(c.pix_written, 256);
    cr_assert_eq(active(&f), 256);
    /* a second pass draws the same pixels and writes none: keys are equal */
    rast_counts again = {0};
    rast_target t = {.frame = &f};
    cr_assert_eq(rast_draw(ctx, NULL, 3, &t, &again), 0);
    cr_assert_eq(again.pix_tested, 256);
    cr_assert_eq(again.pix_written, 0);
    rast_counts sum = c;
    rast_counts_add(&sum, &again);
    cr_assert_eq(sum.pix_tested, 512);
    rast_frame_free(&f);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* Every field of a counts struct is a uint64_t (costs.c reads them so). */
#define NCOUNTS (sizeof(rast_counts) / sizeof(uint64_t))

Test(render, floor_counts_bound_every_triangle) {
    /* the teapot with its board, every triangle drawn alone: each adds at
     * least the floor in every field */
    scene s;
    rast_frame ref;
    rast_counts whole = {0}, floor;
    rast_ctx *ctx = teapot_reference(&s, 6, 96, 72, &ref, &whole);
    rast_floor_counts(ctx, &floor);
    cr_assert_eq(floor.tris_in, 1);
    rast_frame f;
    cr_assert_eq(rast_frame_init(&f, 96, 72), 0);
    rast_target t = {.frame = &f};
    for (uint32_t i = 0; i < s.ntris; i++) {
        rast_counts one = {0};
        cr_assert_eq(rast_draw(ctx, &i, 1, &t, &one), 0);
        const uint64_t *a = (const uint64_t *)&one, *b = (const uint64_t *)&floor;
        for (size_t k = 0; k < NCOUNTS; k++)
            cr_assert_geq(a[k], b[k], "triangle %u, count %zu: %llu < floor %llu", i, k,
                          (unsigned long long)a[k], (unsigned long long)b[k]);
    }
    rast_frame_free(&f);
    rast_frame_free(&ref);
    rast_ctx_free(ctx);
    scene_free(&s);

    /* the square (no degenerate triangle, both materials specular, two
     * lights): the transform is in the floor, lighting is not (a triangle
     * can be culled or rejected before it is lit) */
    square_scene(&s);
    s.nlights = 2;
    s.lights[1] = (scene_light){{5, 5, 5}, {1, 1, 1}};
    ctx = test_prepare(&s, 0, 0);
    rast_floor_counts(ctx, &floor);
    cr_assert_eq(floor.tris_in, 1);
    cr_assert_eq(floor.verts_transformed, 3);
    cr_assert_eq(floor.verts_lit + floor.light_apps + floor.light_spec_apps, 0);
    cr_assert_eq(floor.tris_setup + floor.spans + floor.pix_tested, 0,
                 "culling and rejection can skip everything after the transform");
    rast_ctx_free(ctx);

    /* a degenerate triangle is only fetched: the floor drops to that */
    float p[3] = {0.1f, 0.1f, 0}, n[3] = {0, 0, 1};
    add_tri(&s, p, p, p, n, 0);
    ctx = test_prepare(&s, 0, 0);
    rast_floor_counts(ctx, &floor);
    cr_assert_eq(floor.tris_in, 1);
    cr_assert_eq(floor.verts_transformed + floor.light_apps + floor.light_spec_apps, 0);
    rast_counts c = {0};
    uint32_t last = (uint32_t)s.ntris - 1;
    cr_assert_eq(rast_frame_init(&f, 64, 64), 0);
    cr_assert_eq(rast_draw(ctx, &last, 1, &t, &c), 0);
    cr_assert_eq(c.tris_in, 1);
    cr_assert_eq(c.verts_transformed, 0);
    rast_frame_free(&f);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* Every triangle of s drawn alone at w x h, into the full frame and into a
 * routed target of four strips owned by two owners: what it gives never
 * exceeds its pixel bound. Returns the sum of the bounds (saturated ones
 * excepted) and counts in *full those of the whole image or more. */
static uint64_t check_pixel_bounds(const scene *s, int w, int h, uint64_t *produced, size_t *full) {
    rast_ctx *ctx = test_prepare(s, w, h);
    uint16_t *bound = malloc(s->ntris * sizeof *bound);
    cr_assert_not_null(bound);
    rast_pixel_bounds(ctx, bound);
    rast_frame f;
    cr_assert_eq(rast_frame_init(&f, w, h), 0);
    rast_regions map;
    int cut[3] = {0, w / 3, w};
    int32_t *own = malloc((size_t)h * 2 * sizeof *own);
    for (int y = 0; y < h; y++) {
        own[2 * y] = y % 2;
        own[2 * y + 1] = 1 - y % 2;
    }
    cr_assert_eq(rast_regions_init(&map, w, h, 2, cut, own), 0);
    rast_frame mine;
    cr_assert_eq(rast_frame_init(&mine, w, h), 0);
    rast_pixbuf bufs[2];
    rast_pixbuf_init(&bufs[0]);
    rast_pixbuf_init(&bufs[1]);
    uint64_t sum = 0;
    *produced = 0;
    *full = 0;
    for (uint32_t i = 0; i < s->ntris; i++) {
        rast_counts a = {0}, b = {0};
        rast_target whole = {.frame = &f};
        rast_target routed = {.frame = &mine, .regions = &map, .self = 0, .bufs = bufs};
        cr_assert_eq(rast_draw(ctx, &i, 1, &whole, &a), 0);
        cr_assert_eq(rast_draw(ctx, &i, 1, &routed, &b), 0);
        bufs[1].n = 0;
        if (bound[i] >= (uint32_t)w * (uint32_t)h) (*full)++;
        if (bound[i] == UINT16_MAX) continue;
        cr_assert_leq(a.pix_tested, bound[i], "triangle %u: %llu pixels, bound %u", i,
                      (unsigned long long)a.pix_tested, bound[i]);
        cr_assert_leq(b.pix_tested + b.pix_appended, bound[i], "triangle %u routed", i);
        sum += bound[i];
        *produced += a.pix_tested;
    }
    rast_pixbuf_free(&bufs[0]);
    rast_pixbuf_free(&bufs[1]);
    rast_frame_free(&mine);
    rast_regions_free(&map);
    free(own);
    rast_frame_free(&f);
    free(bound);
    rast_ctx_free(ctx);
    return sum;
}

Test(render, pixel_bounds_hold_for_every_triangle) {
    /* the teapot with its board, a few pixels a triangle */
    scene s;
    uint64_t produced;
    size_t sat;
    load_teapot(&s, 6, true);
    uint64_t sum = check_pixel_bounds(&s, 96, 72, &produced, &sat);
    cr_assert_gt(produced, 0);
    cr_assert_lt(sum, 20 * produced + 16 * (uint64_t)s.ntris,
                 "bounds %llu for %llu pixels: too loose to be of use", (unsigned long long)sum,
                 (unsigned long long)produced);
    scene_free(&s);
    /* random triangles, two-sided: huge ones, clipped ones, ones behind
     * the eye or off the image, slivers on the edges */
    random_scene(&s, 7, true);
    check_pixel_bounds(&s, 50, 40, &produced, &sat);
    cr_assert_gt(produced, 0);
    cr_assert_gt(sat, 0, "some triangles need clipping: every pixel is their bound");
    cr_assert_lt(sat, s.ntris / 2);
    scene_free(&s);
}

Test(render, deterministic_frame_and_counts) {
    scene s;
    rast_frame a, b;
    rast_counts ca = {0}, cb = {0};
    rast_ctx *ctx = teapot_reference(&s, 6, 80, 80, &a, &ca);
    rast_ctx *ctx2 = test_prepare(&s, 80, 80);
    render_full(ctx2, s.ntris, &b, &cb);
    expect_same_frame(&a, &b);
    cr_assert_eq(memcmp(&ca, &cb, sizeof ca), 0);
    rast_frame_free(&a);
    rast_frame_free(&b);
    rast_ctx_free(ctx);
    rast_ctx_free(ctx2);
    scene_free(&s);
}

/* rast_prefetch is a hint only: drawing one triangle at a time with a
 * prefetch of the next (in range or not) gives the frame and counts of
 * one call over them all. */
Test(render, prefetch_changes_nothing) {
    scene s;
    rast_frame a, b;
    rast_counts ca = {0}, cb = {0};
    rast_ctx *ctx = teapot_reference(&s, 6, 80, 80, &a, &ca);
    cr_assert_eq(rast_frame_init(&b, 80, 80), 0);
    rast_target t = {.frame = &b};
    for (uint32_t i = 0; i < s.ntris; i++) {
        rast_prefetch(ctx, (size_t)i + 1); /* the last one is out of range */
        rast_prefetch(ctx, SIZE_MAX);
        cr_assert_eq(rast_draw(ctx, &i, 1, &t, &cb), 0);
    }
    expect_same_frame(&a, &b);
    cr_assert_eq(memcmp(&ca, &cb, sizeof ca), 0);
    rast_frame_free(&a);
    rast_frame_free(&b);
    rast_ctx_free(ctx);
    scene_free(&s);
}

/* rast_draw takes four triangles at a time where four valid indices
 * follow, and one at a time otherwise (degenerate, off the view, to be
 * clipped, the tail of a list): random triangles (huge, clipped, behind
 * the eye, slivers), two-sided and then one-sided, in a shuffled order,
 * give the frame and every count of drawing each triangle alone; an
 * invalid index ends a call at that triangle with those before it drawn. */
Test(render, four_at_a_time_equals_one_at_a_time) {
    for (int one_sided = 0; one_sided < 2; one_sided++) {
        scene s;
        random_scene(&s, 11, true);
        for (size_t m = 0; m < s.nmats; m++) s.mats[m].two_sided = !one_sided;
        rast_ctx *ctx = test_prepare(&s, 0, 0);
        uint32_t *idx = malloc(s.ntris * sizeof *idx);
        cr_assert(idx);
        uint64_t st = 5;
        for (uint32_t i = 0; i < s.ntris; i++) idx[i] = i;
        for (size_t i = s.ntris - 1; i > 0; i--) { /* Fisher-Yates */
            st = st * 6364136223846793005ull + 1442695040888963407ull;
            size_t j = (size_t)((st >> 33) % (i + 1));
            uint32_t k = idx[i];
            idx[i] = idx[j];
            idx[j] = k;
        }
        rast_frame a, b;
        cr_assert_eq(rast_frame_init(&a, 50, 40), 0);
        cr_assert_eq(rast_frame_init(&b, 50, 40), 0);
        rast_target ta = {.frame = &a}, tb = {.frame = &b};
        rast_counts ca = {0}, cb = {0};
        cr_assert_eq(rast_draw(ctx, idx, s.ntris, &ta, &ca), 0);
        for (size_t i = 0; i < s.ntris; i++) cr_assert_eq(rast_draw(ctx, &idx[i], 1, &tb, &cb), 0);
        expect_same_frame(&a, &b);
        cr_assert_eq(memcmp(&ca, &cb, sizeof ca), 0);
        cr_assert(ca.tris_clipped > 100 && ca.tris_setup > 1000);
        cr_assert(one_sided ? ca.tris_culled > 200 : ca.tris_culled == 0, "culled %llu",
                  (unsigned long long)ca.tris_culled);
        /* an invalid index in the second group of four */
        uint32_t bad[8] = {idx[0], idx[1], idx[2], idx[3], idx[4], idx[5], (uint32_t)s.ntris,
                           idx[6]};
        rast_counts cc = {0}, cd = {0};
        rast_frame_clear(&a, &cc);
        rast_frame_clear(&b, &cd);
        cr_assert_eq(rast_draw(ctx, bad, 8, &ta, &cc), -1);
        cr_assert_eq(rast_draw(ctx, idx, 6, &tb, &cd), 0);
        expect_same_frame(&a, &b);
        cr_assert_eq(memcmp(&cc, &cd, sizeof cc), 0);
        cr_assert_eq(cc.tris_in, 6);
        free(idx);
        rast_frame_free(&a);
        rast_frame_free(&b);
        rast_ctx_free(ctx);
        scene_free(&s);
    }
}

Test(render, bad_views_are_refused) {
    scene s;
    hand_scene(&s, 1, false);
    char err[128];
    scene_view good = s.view;
    s.view.angle_deg = 0;
    cr_assert_null(rast_prepare(&s, 0, 0, err, sizeof err));
    cr_assert(strstr(err, "angle"), "%s", err);
    s.view = good;
    s.view.hither = 0;
    cr_assert_null(rast_prepare(&s, 0, 0, err, sizeof err));
    s.view = good;
    memcpy(s.view.up, s.view.from, 12); /* up along the line of sight */
    cr_assert_null(rast_prepare(&s, 0, 0, err, sizeof err));
    cr_assert(strstr(err, "parallel"), "%s", err);
    s.view = good;
    memcpy(s.view.at, s.view.from, 12);
    cr_assert_null(rast_prepare(&s, 0, 0, err, sizeof err));
    s.view = good;
    cr_assert_null(rast_prepare(&s, 0, RAST_MAX_SIDE + 1, err, sizeof err));
    rast_ctx *ok = rast_prepare(&s, 0, 0, err, sizeof err);
    cr_assert_not_null(ok, "%s", err);
    rast_ctx_free(ok);
    scene_free(&s);
}
