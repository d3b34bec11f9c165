/* test_scenes_gears.c: the gears generator against SPD's gears.
 *
 * The fixture is real SPD output (gears -s 2). The generator must give
 * the same polygons (vertex lists, in order, within 1e-4: SPD prints six
 * digits) and, through scene_build_polygon as the NFF reader's `p`
 * records go, the same triangles, materials, view and lights. The counts
 * are those SPD's gears wrote at sizes 1 to 12.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes/gears.h"
#include "scenes/nff.h"
#include "scenes/scene.h"
#include "tests/unit/scene_check.h"

/* Build the generator at size into s or fail the test. */
static void build(scene *s, int size) { test_build(s, scene_gears_build, size, "gears"); }

/* A list of polygons (vertex lists) and the material index of each. */
typedef struct poly_list {
    size_t npolys, nverts, nmats;
    size_t *start, *count, *mat; /* per polygon: first vertex, vertices, material */
    double (*v)[3];
    size_t poly_cap, vert_cap;
} poly_list;

/* Append a polygon of n vertices to l, under its last material. */
static void list_add(poly_list *l, const double (*v)[3], size_t n) {
    if (l->npolys == l->poly_cap) {
        l->poly_cap = l->poly_cap ? 2 * l->poly_cap : 256;
        l->start = realloc(l->start, l->poly_cap * sizeof *l->start);
        l->count = realloc(l->count, l->poly_cap * sizeof *l->count);
        l->mat = realloc(l->mat, l->poly_cap * sizeof *l->mat);
        cr_assert(l->start && l->count && l->mat);
    }
    while (l->nverts + n > l->vert_cap) {
        l->vert_cap = l->vert_cap ? 2 * l->vert_cap : 1024;
        l->v = realloc(l->v, l->vert_cap * sizeof *l->v);
        cr_assert(l->v);
    }
    cr_assert(l->nmats > 0, "a polygon before any material");
    l->start[l->npolys] = l->nverts;
    l->count[l->npolys] = n;
    l->mat[l->npolys] = l->nmats - 1;
    memcpy(l->v + l->nverts, v, n * sizeof *v);
    l->nverts += n;
    l->npolys++;
}

/* Release a polygon list. */
static void list_free(poly_list *l) {
    free(l->start);
    free(l->count);
    free(l->mat);
    free(l->v);
    memset(l, 0, sizeof *l);
}

/* Sink callback: count a material in the poly_list ctx. */
static int rec_material(void *ctx, const scene_material *m) {
    (void)m;
    ((poly_list *)ctx)->nmats++;
    return 0;
}

/* Sink callback: record a polygon in the poly_list ctx. */
static int rec_polygon(void *ctx, const double (*v)[3], size_t n) {
    list_add(ctx, v, n);
    return 0;
}

/* The `f` and `p` records of an SPD NFF file, parsed here on their own
 * (not by the NFF reader): the file must hold nothing else after the
 * view but lights. */
static void parse_fixture_polygons(const char *name, poly_list *l) {
    char path[256], line[256];
    snprintf(path, sizeof path, "tests/fixtures/%s", name);
    FILE *f = fopen(path, "r");
    cr_assert(f, "%s", path);
    double(*v)[3] = malloc(SCENE_GEARS_FACE_VERTICES * sizeof *v);
    cr_assert(v);
    while (fgets(line, sizeof line, f)) {
        int n;
        if (line[0] == 'f' && line[1] == ' ') {
            l->nmats++;
        } else if (sscanf(line, "p %d", &n) == 1) {
            cr_assert(n >= 3 && n <= SCENE_GEARS_FACE_VERTICES, "p %d", n);
            for (int i = 0; i < n; i++) {
                cr_assert(fgets(line, sizeof line, f));
                cr_assert_eq(sscanf(line, "%lf %lf %lf", &v[i][0], &v[i][1], &v[i][2]), 3);
            }
            list_add(l, (const double(*)[3])v, (size_t)n);
        }
    }
    free(v);
    fclose(f);
}

Test(gears, counts_as_spd) {
    /* Polygons (p 4 and p 144 records) and triangles (n - 2 each) of
     * SPD's gears -s N, counted from its output. */
    static const struct {
        int size;
        size_t polys, tris;
    } spd[] = {{1, 147, 574},        {2, 1169, 4578},      {3, 3943, 15446},
               {4, 9345, 36610},     {5, 18251, 71502},    {6, 31537, 123554},
               {7, 50079, 196198},   {8, 74753, 292866},   {9, 106435, 416990},
               {10, 146001, 572002}, {11, 194327, 761334}, {12, 252289, 988418}};
    for (size_t c = 0; c < sizeof spd / sizeof spd[0]; c++) {
        int s = spd[c].size;
        cr_assert_eq(scene_gears_triangles(s), spd[c].tris, "size %d", s);
        poly_list l = {0};
        const scene_gears_sink sink = {&l, rec_material, rec_polygon};
        cr_assert_eq(scene_gears_polygons(s, &sink), 0);
        cr_assert_eq(l.npolys, spd[c].polys, "size %d: %zu polygons", s, l.npolys);
        cr_assert_eq(l.nmats, 1 + (size_t)(s * s * s));
        cr_assert_eq(l.nverts - 2 * l.npolys, spd[c].tris, "size %d", s);
        list_free(&l);
    }
    /* Built scenes hold exactly the counted triangles. */
    for (int s = 1; s <= 4; s++) {
        scene g;
        build(&g, s);
        cr_assert_eq(g.ntris, scene_gears_triangles(s), "size %d: %zu triangles", s, g.ntris);
        cr_assert_eq(g.nobject_tris, g.ntris);
        cr_assert_eq(g.nmats, 1 + (size_t)(s * s * s));
        scene_free(&g);
    }
    cr_assert_eq(scene_gears_triangles(SCENE_GEARS_DEFAULT_SIZE), 292866);
    cr_assert_eq(scene_gears_triangles(SCENE_GEARS_MAX_SIZE), 15444002);
    cr_assert(scene_gears_triangles(SCENE_GEARS_MAX_SIZE) < SCENE_NFF_MAX_TRIANGLES);
    cr_assert(572 * 31 * 31 * 31 + 2 > SCENE_NFF_MAX_TRIANGLES); /* the next size would pass */
    cr_assert_eq(scene_gears_triangles(0), 0);
    cr_assert_eq(scene_gears_triangles(-1), 0);
    cr_assert_eq(scene_gears_triangles(SCENE_GEARS_MAX_SIZE + 1), 0);
}

Test(gears, out_of_range_builds_nothing) {
    scene g;
    scene_builder b;
    scene_build_init(&b, &g, SCENE_NFF_MAX_TRIANGLES);
    cr_assert_eq(scene_gears_build(&b, 0), -1);
    cr_assert_eq(g.ntris, 0);
    scene_build_abort(&b);
    scene_build_init(&b, &g, SCENE_NFF_MAX_TRIANGLES);
    cr_assert_eq(scene_gears_build(&b, SCENE_GEARS_MAX_SIZE + 1), -1);
    cr_assert_eq(g.ntris, 0);
    scene_build_abort(&b);
    poly_list l = {0};
    const scene_gears_sink sink = {&l, rec_material, rec_polygon};
    cr_assert_eq(scene_gears_polygons(0, &sink), -1);
    cr_assert_eq(l.npolys + l.nmats, 0);
}

/* A sink that stops at the third polygon. */
static int stop_third(void *ctx, const double (*v)[3], size_t n) {
    (void)v;
    (void)n;
    return ++*(int *)ctx == 3;
}

/* A sink callback that ignores materials. */
static int no_material(void *ctx, const scene_material *m) {
    (void)ctx;
    (void)m;
    return 0;
}

Test(gears, a_callback_stops_the_walk) {
    int seen = 0;
    const scene_gears_sink sink = {&seen, no_material, stop_third};
    cr_assert_eq(scene_gears_polygons(2, &sink), -1);
    cr_assert_eq(seen, 3);
}

Test(gears, triangles_match_spd_fixture) {
    scene spd, gen;
    test_load_fixture(&spd, "gears-s2.nff");
    cr_assert_eq(spd.ntris, 4578);
    build(&gen, 2);
    cr_assert_str_eq(gen.name, "gears");
    cr_assert_eq(gen.ntris, spd.ntris);
    cr_assert_eq(gen.nobject_tris, spd.nobject_tris);
    test_same_tris(gen.tris, spd.tris, gen.ntris, "gears -s 2");
    test_same_setting(&gen, &spd, true);
    /* 9 materials: the ground and 8 gears, two of them clear (T 0.8),
     * which the reader makes two-sided. */
    cr_assert_eq(gen.nmats, 9);
    int clear = 0;
    for (size_t i = 0; i < gen.nmats; i++) clear += gen.mats[i].transmittance > 0;
    cr_assert_eq(clear, 2);
    scene_free(&spd);
    scene_free(&gen);
}

Test(gears, polygons_match_spd_fixture) {
    poly_list spd = {0}, gen = {0};
    parse_fixture_polygons("gears-s2.nff", &spd);
    const scene_gears_sink sink = {&gen, rec_material, rec_polygon};
    cr_assert_eq(scene_gears_polygons(2, &sink), 0);
    cr_assert_eq(gen.npolys, spd.npolys);
    cr_assert_eq(gen.npolys, 1169);
    cr_assert_eq(gen.nmats, spd.nmats);
    cr_assert_eq(gen.nverts, spd.nverts);
    for (size_t p = 0; p < gen.npolys; p++) {
        cr_assert_eq(gen.count[p], spd.count[p], "polygon %zu", p);
        cr_assert_eq(gen.mat[p], spd.mat[p], "polygon %zu", p);
        cr_assert_eq(gen.start[p], spd.start[p]);
        for (size_t i = 0; i < gen.count[p]; i++)
            for (int d = 0; d < 3; d++) {
                double a = gen.v[gen.start[p] + i][d], b = spd.v[spd.start[p] + i][d];
                cr_assert(fabs(a - b) <= TEST_SCENE_TOL,
                          "polygon %zu vertex %zu [%d]: %.9g vs SPD's %g", p, i, d, a, b);
            }
    }
    /* The layout: ground, then per gear top face, 144 sides, bottom face. */
    cr_assert_eq(gen.count[0], 4);
    for (size_t p = 1; p < gen.npolys; p++) {
        size_t k = (p - 1) % (2 + SCENE_GEARS_FACE_VERTICES);
        bool face = k == 0 || k == 1 + SCENE_GEARS_FACE_VERTICES;
        cr_assert_eq(gen.count[p], face ? SCENE_GEARS_FACE_VERTICES : 4, "polygon %zu", p);
    }
    list_free(&spd);
    list_free(&gen);
}

/* Shortest edge seen, over every polygon. */
static int min_edge(void *ctx, const double (*v)[3], size_t n) {
    double *shortest = ctx;
    for (size_t i = 0; i < n; i++) {
        const double *a = v[i], *b = v[(i + 1) % n];
        double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2]));
        if (d < *shortest) *shortest = d;
    }
    return 0;
}

/* SPD's lib_output_polygon merges neighbouring vertices closer than its
 * EPSILON2 (1e-6) before writing; the generator does not, which is exact
 * only while no edge gets that short. The edges shrink with the size, so
 * the largest size is the one to check. */
Test(gears, no_edge_spd_would_merge) {
    int sizes[] = {1, 2, SCENE_GEARS_MAX_SIZE};
    for (size_t c = 0; c < sizeof sizes / sizeof sizes[0]; c++) {
        double shortest = INFINITY;
        const scene_gears_sink sink = {&shortest, no_material, min_edge};
        cr_assert_eq(scene_gears_polygons(sizes[c], &sink), 0);
        cr_assert(shortest > 1e-4, "size %d: an edge of %g", sizes[c], shortest);
    }
}
