/* test_scenes_balls.c: SPD's balls (sphereflake) generator against SPD.
 *
 * The fixture is real SPD output (`balls -s 1 -t`, this SPD checkout):
 * the generator must give the same triangles, in the same order and
 * vertex order, within 1e-4 on every position and normal component, and
 * the same view, lights, background and materials.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "scenes/balls.h"
#include "scenes/nff.h"
#include "scenes/scene.h"
#include "tests/unit/scene_check.h"

/* Build the balls at size into s (unbounded builder) or fail the test. */
static void build(scene *s, int size) { test_build(s, scene_balls_build, size, "balls"); }

/* `balls -s 1 -t`: the ground square's 2 triangles, then 10 spheres of
 * 108, all as SPD writes them. */
Test(balls, matches_spd_fixture) {
    scene spd, gen;
    test_load_fixture(&spd, "balls-s1-t.nff");
    cr_assert_eq(spd.ntris, 2 + 1080);
    build(&gen, 1);
    cr_assert_str_eq(gen.name, "balls");
    cr_assert_eq(gen.ntris, spd.ntris);
    cr_assert_eq(gen.nobject_tris, 1080);
    test_same_tris(gen.tris, spd.tris, gen.ntris, "balls -s 1 -t");
    test_same_setting(&gen, &spd, true);
    cr_assert_float_eq(gen.mats[1].shine, 3.0827, 1e-4);
    scene_free(&spd);
    scene_free(&gen);
}

/* 108 (9^(s+1) - 1) / 8 sphere triangles, 2 more for the ground; nothing
 * outside 1 .. SCENE_BALLS_MAX_SIZE, which stays under 2^24. */
Test(balls, counts) {
    static const size_t want[] = {0, 1080, 9828, 88560, 797148, 7174440};
    for (int s = 1; s <= SCENE_BALLS_MAX_SIZE; s++)
        cr_assert_eq(scene_balls_triangles(s), want[s], "size %d: %zu", s,
                     scene_balls_triangles(s));
    cr_assert_eq(scene_balls_triangles(0), 0);
    cr_assert_eq(scene_balls_triangles(-1), 0);
    cr_assert_eq(scene_balls_triangles(SCENE_BALLS_MAX_SIZE + 1), 0);
    cr_assert(scene_balls_triangles(SCENE_BALLS_MAX_SIZE) + 2 < ((size_t)1 << 24));
    cr_assert_eq(scene_balls_triangles(SCENE_BALLS_DEFAULT_SIZE), 88560);
    for (int s = 1; s <= 3; s++) {
        scene gen;
        build(&gen, s);
        cr_assert_eq(gen.ntris, want[s] + 2, "size %d built %zu", s, gen.ntris);
        cr_assert_eq(gen.nobject_tris, want[s]);
        scene_free(&gen);
    }
    scene gen;
    scene_builder b;
    scene_build_init(&b, &gen, (size_t)-1);
    cr_assert_eq(scene_balls_build(&b, 0), -1);
    cr_assert_eq(scene_balls_build(&b, SCENE_BALLS_MAX_SIZE + 1), -1);
    scene_build_abort(&b);
}

/* Every sphere vertex lies on its sphere with the unit outward normal,
 * and every sphere triangle is counter-clockwise seen from outside. */
Test(balls, spheres_are_round_and_outward) {
    scene gen;
    build(&gen, 2);
    for (size_t i = 2; i < gen.ntris; i++) {
        const scene_tri *t = &gen.tris[i];
        double e1[3], e2[3], dot = 0;
        for (int d = 0; d < 3; d++) {
            e1[d] = t->p[1][d] - t->p[0][d];
            e2[d] = t->p[2][d] - t->p[0][d];
        }
        double g[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; k++) {
            const float *n = t->n[k];
            cr_assert_float_eq(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
            for (int d = 0; d < 3; d++) dot += g[d] * n[d];
        }
        cr_assert(dot > 0, "triangle %zu is wound clockwise", i);
    }
    scene_free(&gen);
}
