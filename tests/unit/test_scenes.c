/* test_scenes.c: the teapot and tree generators against SPD.
 *
 * The fixtures are real SPD output (teapot -s 6, tree -s 3 -t); the
 * generators must give the same triangles, in the same order and vertex
 * order, within 1e-4 on every position and normal component.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "scenes/balls.h"
#include "scenes/gears.h"
#include "scenes/mount.h"
#include "scenes/nff.h"
#include "scenes/scene.h"
#include "tests/unit/scene_check.h"

/* Load a generated scene or fail the test. */
static void load(scene *s, const char *src, int size, bool board, int ground) {
    scene_options o = {.source = src, .size = size, .board = board, .ground = ground};
    char err[256] = "";
    cr_assert_eq(scene_load(&o, s, err, sizeof err), 0, "%s", err);
}

Test(scenes, teapot_counts) {
    static const struct {
        int n;
        size_t tris;
    } cases[] = {{1, 56}, {2, 240}, {3, 552}, {6, 2256}, {12, 9120}, {50, 159600}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        scene s;
        load(&s, "teapot", cases[c].n, false, -1);
        cr_assert_eq(s.ntris, cases[c].tris, "size %d: %zu triangles", cases[c].n, s.ntris);
        cr_assert_eq(s.nobject_tris, cases[c].tris);
        cr_assert_eq(scene_teapot_triangles(cases[c].n), cases[c].tris);
        scene_free(&s);
        load(&s, "teapot", cases[c].n, true, -1);
        size_t board = 2 * (size_t)cases[c].n * cases[c].n;
        cr_assert_eq(s.ntris, cases[c].tris + board);
        cr_assert_eq(s.nobject_tris, cases[c].tris);
        scene_free(&s);
    }
}

Test(scenes, teapot_default_is_the_papers) {
    scene s;
    load(&s, "teapot", 0, false, -1);
    cr_assert_eq(s.ntris, 159600);
    cr_assert_eq(s.ntris * SCENE_TRIANGLE_BYTES, 7660800);
    cr_assert_str_eq(s.name, "teapot");
    cr_assert_eq(s.nlights, 2);
    cr_assert_eq(s.view.width, 512);
    cr_assert_eq(s.view.height, 512);
    float lo[3], hi[3];
    scene_bounds(&s, lo, hi);
    cr_assert_float_eq(lo[0], -3.0, 1e-4);
    cr_assert_float_eq(lo[1], -2.0, 1e-4);
    cr_assert_float_eq(hi[1], 2.0, 1e-4);
    cr_assert_float_eq(lo[2], 0.0, 1e-4);
    cr_assert_float_eq(hi[2], 3.15, 1e-4);
    cr_assert(hi[0] > 3.4 && hi[0] <= 3.525);
    scene_free(&s);
}

Test(scenes, tree_counts) {
    static const int sizes[] = {1, 2, 3, 5, 8, 10};
    for (size_t c = 0; c < sizeof sizes / sizeof sizes[0]; c++) {
        int size = sizes[c];
        scene s;
        load(&s, "tree", size, false, -1);
        size_t want = 208 * (((size_t)2 << size) - 1);
        cr_assert_eq(s.ntris, want, "size %d: %zu triangles", size, s.ntris);
        cr_assert_eq(s.nobject_tris, want);
        cr_assert_eq(scene_tree_triangles(size), want);
        if (size == 10) cr_assert_eq(s.ntris, 425776);
        scene_free(&s);
    }
    cr_assert_eq(scene_tree_triangles(11), 851760); /* SPD's default size */
    cr_assert_eq(scene_tree_triangles(SCENE_TREE_MAX_SIZE + 1), 0);
    scene s;
    load(&s, "tree", 0, false, -1); /* default: the paper's size 10, no ground */
    cr_assert_eq(s.ntris, 425776);
    cr_assert_eq(s.nmats, 1);
    scene_free(&s);
    load(&s, "tree", 4, false, 1);
    cr_assert_eq(s.ntris, 208 * 31 + 2);
    cr_assert_eq(s.nobject_tris, 208 * 31);
    scene_free(&s);
}

Test(scenes, teapot_matches_spd_fixture) {
    scene spd, gen, bare;
    test_load_fixture(&spd, "teapot-s6.nff");
    cr_assert_eq(spd.ntris, 72 + 2256);
    load(&gen, "teapot", 6, true, -1);
    cr_assert_eq(gen.ntris, spd.ntris);
    test_same_tris(gen.tris, spd.tris, gen.ntris, "teapot -s 6 with board");
    test_same_setting(&gen, &spd, false);
    /* Without the board the object is the same triangles, from index 0. */
    load(&bare, "teapot", 6, false, -1);
    cr_assert_eq(bare.ntris, 2256);
    test_same_tris(bare.tris, spd.tris + 72, bare.ntris, "teapot -s 6");
    scene_free(&spd);
    scene_free(&gen);
    scene_free(&bare);
}

Test(scenes, tree_matches_spd_fixture) {
    scene spd, gen, bare;
    test_load_fixture(&spd, "tree-s3.nff");
    cr_assert_eq(spd.ntris, 2 + 3120);
    load(&gen, "tree", 3, false, 1);
    cr_assert_eq(gen.ntris, spd.ntris);
    test_same_tris(gen.tris, spd.tris, gen.ntris, "tree -s 3 -t with ground");
    test_same_setting(&gen, &spd, false);
    load(&bare, "tree", 3, false, 0);
    cr_assert_eq(bare.ntris, 3120);
    test_same_tris(bare.tris, spd.tris + 2, bare.ntris, "tree -s 3 -t");
    scene_free(&spd);
    scene_free(&gen);
    scene_free(&bare);
}

/* Centre and radius of a cone's ring: the mean of its 8 points (vertex
 * `which` of the even triangles: 0 = base ring, 1 = apex ring). */
static void ring(const scene_tri *cone, int which, double c[3], double *r) {
    for (int d = 0; d < 3; d++) c[d] = 0;
    for (int k = 0; k < 8; k++)
        for (int d = 0; d < 3; d++) c[d] += cone[2 * k].p[which][d] / 8.0;
    double r2 = 0;
    for (int d = 0; d < 3; d++) r2 += (cone[0].p[which][d] - c[d]) * (cone[0].p[which][d] - c[d]);
    *r = sqrt(r2);
}

Test(scenes, tree_check_values_at_size_2) {
    scene s;
    load(&s, "tree", 2, false, 0);
    cr_assert_eq(s.ntris, 7 * 208);
    double c[3], r;
    /* Preorder: trunk (branch 0), its child 0 (branch 1), child 1 (branch 4). */
    ring(&s.tris[0], 0, c, &r);
    cr_assert(fabs(c[0]) < 1e-5 && fabs(c[1]) < 1e-5 && fabs(c[2]) < 1e-5);
    cr_assert_float_eq(r, 0.15, 1e-5);
    ring(&s.tris[0], 1, c, &r);
    cr_assert(fabs(c[0]) < 1e-5 && fabs(c[1]) < 1e-5 && fabs(c[2] - 1) < 1e-5);
    cr_assert_float_eq(r, 0.1005, 1e-5);
    static const double ends[2][3] = {{0.417812, 0, 1.49793}, {-0.226621, 0.190158, 1.63442}};
    static const size_t branch[2] = {1, 4};
    for (int i = 0; i < 2; i++) {
        const scene_tri *cone = &s.tris[branch[i] * 208];
        ring(cone, 0, c, &r);
        cr_assert(fabs(c[0]) < 1e-5 && fabs(c[1]) < 1e-5 && fabs(c[2] - 1) < 1e-5);
        cr_assert_float_eq(r, 0.1005, 1e-5);
        ring(cone, 1, c, &r);
        for (int d = 0; d < 3; d++)
            cr_assert_float_eq(c[d], ends[i][d], 1e-5, "child %d end[%d] = %g", i, d, c[d]);
        cr_assert_float_eq(r, 0.067335, 1e-6);
        /* The sphere sits on the apex with the apex radius. */
        const scene_tri *sph = cone + 16;
        for (int t = 0; t < 192; t++)
            for (int k = 0; k < 3; k++) {
                double q = 0;
                for (int d = 0; d < 3; d++) q += pow(sph[t].p[k][d] - ends[i][d], 2);
                cr_assert_float_eq(sqrt(q), 0.067335, 1e-5);
            }
    }
    scene_free(&s);
}

/* Sign of (geometric normal . mean vertex normal) of a triangle. */
static int winding(const scene_tri *t) {
    double e1[3], e2[3], g[3], dot = 0;
    for (int d = 0; d < 3; d++) {
        e1[d] = t->p[1][d] - t->p[0][d];
        e2[d] = t->p[2][d] - t->p[0][d];
    }
    g[0] = e1[1] * e2[2] - e1[2] * e2[1];
    g[1] = e1[2] * e2[0] - e1[0] * e2[2];
    g[2] = e1[0] * e2[1] - e1[1] * e2[0];
    for (int d = 0; d < 3; d++) dot += g[d] * (t->n[0][d] + t->n[1][d] + t->n[2][d]);
    return dot > 0 ? 1 : dot < 0 ? -1 : 0;
}

Test(scenes, tree_winding_as_spd) {
    scene s;
    load(&s, "tree", 3, false, 0);
    for (size_t i = 0; i < s.ntris; i++) {
        bool cone = i % 208 < 16;
        cr_assert_eq(
            winding(&s.tris[i]), cone ? -1 : 1,
            "triangle %zu: cones are clockwise from their normals, spheres counter-clockwise", i);
    }
    scene_free(&s);
}

Test(scenes, teapot_normals_and_axis_rule) {
    scene s;
    load(&s, "teapot", 8, false, -1);
    for (size_t i = 0; i < s.ntris; i++) {
        int on_axis = 0;
        for (int k = 0; k < 3; k++) {
            const float *p = s.tris[i].p[k], *n = s.tris[i].n[k];
            double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            cr_assert_float_eq(len, 1.0, 1e-5, "triangle %zu vertex %d normal length %g", i, k,
                               len);
            if (fabsf(p[0]) < 1e-4f && fabsf(p[1]) < 1e-4f) {
                on_axis++;
                cr_assert(n[0] == 0 && n[1] == 0 && n[2] == (p[2] > 1.5f ? 1.0f : -1.0f));
            }
        }
        cr_assert(on_axis <= 1, "triangle %zu has %d vertices on the axis", i, on_axis);
    }
    scene_free(&s);
}

Test(scenes, sidedness) {
    scene s;
    load(&s, "teapot", 4, true, -1);
    cr_assert_eq(s.nmats, 3);
    cr_assert(!s.mats[0].two_sided && !s.mats[1].two_sided, "the board is one-sided");
    cr_assert(s.mats[2].two_sided, "the teapot is two-sided");
    scene_free(&s);
    load(&s, "tree", 2, false, 1);
    for (size_t i = 0; i < s.nmats; i++) cr_assert(!s.mats[i].two_sided);
    scene_free(&s);
    scene_options o = {.source = "tree", .size = 2, .ground = 1, .two_sided = true};
    char err[256];
    cr_assert_eq(scene_load(&o, &s, err, sizeof err), 0);
    for (size_t i = 0; i < s.nmats; i++) cr_assert(s.mats[i].two_sided);
    scene_free(&s);
}

/* scene_load with o must fail, leave s zeroed, and say `want`. */
static void load_fails(const scene_options *o, const char *want) {
    scene s;
    memset(&s, 0xab, sizeof s);
    char err[256] = "";
    cr_assert_eq(scene_load(o, &s, err, sizeof err), -1, "%s loaded", o->source);
    cr_assert_null(s.tris);
    cr_assert_null(s.mats);
    cr_assert_null(s.lights);
    cr_assert_eq(s.ntris, 0);
    cr_assert(strstr(err, want), "message '%s' lacks '%s'", err, want);
}

/* SPD's tetra: 4^s flat one-sided triangles, the same vertices, order,
 * view, light and material as `tetra -s 4` writes. */
Test(scenes, tetra_matches_spd_fixture) {
    scene spd, gen;
    test_load_fixture(&spd, "tetra-s4.nff");
    cr_assert_eq(spd.ntris, 256);
    load(&gen, "tetra", 4, false, -1);
    cr_assert_eq(gen.ntris, spd.ntris);
    cr_assert_eq(gen.nobject_tris, 256);
    test_same_tris(gen.tris, spd.tris, gen.ntris, "tetra -s 4");
    test_same_setting(&gen, &spd, false);
    cr_assert_not(gen.mats[0].two_sided);
    for (int s = 1; s <= 6; s++) cr_assert_eq(scene_tetra_triangles(s), (size_t)1 << (2 * s));
    cr_assert_eq(scene_tetra_triangles(0), 0);
    cr_assert_eq(scene_tetra_triangles(SCENE_TETRA_MAX_SIZE + 1), 0);
    scene_free(&spd);
    scene_free(&gen);
    load(&gen, "tetra", 0, false, -1);
    cr_assert_eq(gen.ntris, 262144, "the default is the published Delta figure's size 9");
    scene_free(&gen);
}

Test(scenes, bad_sizes_and_options) {
    load_fails(&(scene_options){.source = "teapot", .size = -1, .ground = -1},
               "teapot size -1 is out of range: expected 1..256");
    load_fails(
        &(scene_options){.source = "teapot", .size = SCENE_TEAPOT_MAX_SIZE + 1, .ground = -1},
        "out of range");
    load_fails(&(scene_options){.source = "teapot", .size = 1000000, .ground = -1},
               "teapot size 1000000");
    load_fails(&(scene_options){.source = "tree", .size = 30, .ground = -1},
               "tree size 30 is out of range: expected 1..14");
    load_fails(&(scene_options){.source = "tree", .size = -2, .ground = -1}, "tree size -2");
    load_fails(&(scene_options){.source = "tree", .board = true, .ground = -1}, "--board");
    load_fails(&(scene_options){.source = "teapot", .ground = 1}, "--ground");
    load_fails(&(scene_options){.source = "tetra", .size = 11, .ground = -1},
               "tetra size 11 is out of range: expected 1..10");
    load_fails(&(scene_options){.source = "tetra", .board = true, .ground = -1},
               "--board applies to the teapot only");
    load_fails(&(scene_options){.source = "tetra", .ground = 1},
               "--ground applies to the tree only");
    /* A zeroed options struct (ground 0, off) loads every scene. */
    scene s;
    char err[256];
    cr_assert_eq(scene_load(&(scene_options){.source = "teapot", .size = 2}, &s, err, sizeof err),
                 0, "%s", err);
    scene_free(&s);
    cr_assert_eq(
        scene_load(&(scene_options){.source = "tests/fixtures/tree-s3.nff"}, &s, err, sizeof err),
        0, "%s", err);
    scene_free(&s);
    load_fails(&(scene_options){.source = "tests/fixtures/tree-s3.nff", .size = 3, .ground = -1},
               "--size");
    load_fails(&(scene_options){.source = "no/such/file.nff", .ground = -1},
               "no/such/file.nff: cannot open");
    load_fails(&(scene_options){.source = NULL, .ground = -1}, "no scene");
}

Test(scenes, generators_are_deterministic) {
    scene a, b;
    load(&a, "tree", 5, false, 1);
    load(&b, "tree", 5, false, 1);
    cr_assert_eq(a.ntris, b.ntris);
    cr_assert(memcmp(a.tris, b.tris, a.ntris * sizeof *a.tris) == 0);
    scene_free(&a);
    scene_free(&b);
    load(&a, "teapot", 10, true, -1);
    load(&b, "teapot", 10, true, -1);
    cr_assert(memcmp(a.tris, b.tris, a.ntris * sizeof *a.tris) == 0);
    scene_free(&a);
    scene_free(&b);
}

/* Every generator by name through scene_load, at sizes whose counts its
 * own function gives; the list the messages and help show is the table. */
Test(scenes, every_generator_by_name) {
    cr_assert_str_eq(scene_generator_names(), "teapot, tree, tetra, mount, balls, gears");
    static const struct {
        const char *name;
        int size;
        size_t (*count)(int size);
        size_t extra; /* triangles besides the count: SPD's ground */
    } cases[] = {
        {"tetra", 3, scene_tetra_triangles, 0},   {"mount", 3, scene_mount_triangles, 0},
        {"balls", 1, scene_balls_triangles, 2},   {"gears", 2, scene_gears_triangles, 0},
        {"teapot", 4, scene_teapot_triangles, 0}, {"tree", 2, scene_tree_triangles, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        scene s;
        load(&s, cases[i].name, cases[i].size, false, -1);
        cr_assert_eq(s.ntris, cases[i].count(cases[i].size) + cases[i].extra, "%s -s %d: %zu",
                     cases[i].name, cases[i].size, s.ntris);
        cr_assert_str_eq(s.name, cases[i].name);
        scene_free(&s);
    }
    char err[256] = "";
    scene s;
    scene_options none = {.source = NULL, .ground = -1};
    cr_assert_eq(scene_load(&none, &s, err, sizeof err), -1);
    cr_assert(strstr(err, "(teapot, tree, tetra, mount, balls, gears or an .nff file)"), "%s", err);
}
