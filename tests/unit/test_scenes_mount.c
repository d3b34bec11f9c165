/* test_scenes_mount.c: SPD's mount generator against SPD's own output.
 *
 * The fixtures are real output of this SPD checkout's `mount -s 4 -t` and
 * `mount -s 5 -t`; the generator must give the same triangles, in the same
 * order and vertex order, within 1e-4 on every position and normal
 * component, and the same view, light, background and materials.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "scenes/mount.h"
#include "scenes/nff.h"
#include "scenes/scene.h"
#include "scenes/scene_build.h"
#include "tests/unit/scene_check.h"

/* Build the mount at `size` into s or fail the test. */
static void build(scene *s, int size) { test_build(s, scene_mount_build, size, "mount"); }

/* The generator at `size` against SPD's `mount -s size -t` in `file`. */
static void matches_fixture(int size, const char *file) {
    scene spd, gen;
    test_load_fixture(&spd, file);
    build(&gen, size);
    size_t want = scene_mount_triangles(size);
    cr_assert_eq(spd.ntris, want, "%s: %zu triangles", file, spd.ntris);
    cr_assert_eq(gen.ntris, want);
    cr_assert_eq(gen.nobject_tris, want);
    cr_assert_str_eq(gen.name, "mount");
    char what[64];
    snprintf(what, sizeof what, "mount -s %d -t", size);
    test_same_tris(gen.tris, spd.tris, gen.ntris, what);
    test_same_setting(&gen, &spd, true);
    /* Glass spheres first (432 triangles), then the rock. */
    cr_assert_eq(gen.nmats, 2);
    cr_assert(gen.mats[0].two_sided && !gen.mats[1].two_sided);
    for (size_t i = 0; i < gen.ntris; i++) cr_assert_eq(gen.tris[i].material, i < 432 ? 0u : 1u);
    scene_free(&spd);
    scene_free(&gen);
}

Test(mount, matches_spd_s4) { matches_fixture(4, "mount-s4-t.nff"); }

Test(mount, matches_spd_s5) { matches_fixture(5, "mount-s5-t.nff"); }

Test(mount, counts) {
    /* 2 * 4^s mountain triangles and 4 spheres of 108 */
    static const size_t want[SCENE_MOUNT_MAX_SIZE + 1] = {
        0, 440, 464, 560, 944, 2480, 8624, 33200, 131504, 524720, 2097584, 8389040,
    };
    for (int s = 0; s <= SCENE_MOUNT_MAX_SIZE; s++)
        cr_assert_eq(scene_mount_triangles(s), want[s], "size %d", s);
    cr_assert_eq(scene_mount_triangles(-1), 0);
    cr_assert_eq(scene_mount_triangles(SCENE_MOUNT_MAX_SIZE + 1), 0);
    cr_assert(scene_mount_triangles(SCENE_MOUNT_MAX_SIZE) < (size_t)1 << 24);
    cr_assert_eq(scene_mount_triangles(SCENE_MOUNT_DEFAULT_SIZE), 131504);
    for (int s = 1; s <= 6; s++) {
        scene gen;
        build(&gen, s);
        cr_assert_eq(gen.ntris, want[s], "size %d: %zu triangles", s, gen.ntris);
        scene_free(&gen);
    }
}

Test(mount, out_of_range_adds_nothing) {
    static const int bad[] = {0, -3, SCENE_MOUNT_MAX_SIZE + 1, 1000};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        scene s;
        scene_builder b;
        scene_build_init(&b, &s, SCENE_NFF_MAX_TRIANGLES);
        cr_assert_eq(scene_mount_build(&b, bad[i]), -1, "size %d", bad[i]);
        cr_assert_null(s.tris);
        cr_assert_null(s.mats);
        cr_assert_null(s.lights);
        cr_assert_eq(s.ntris, 0);
    }
}

Test(mount, spheres_and_grid) {
    scene s;
    build(&s, 3);
    /* Every sphere vertex is 0.17 from its sphere's centre along its unit
     * normal: vertex - 0.17 normal is the same point over each sphere. */
    for (size_t i = 0; i < 432; i++)
        for (int k = 0; k < 3; k++) {
            double len = 0;
            for (int d = 0; d < 3; d++) len += (double)s.tris[i].n[k][d] * s.tris[i].n[k][d];
            cr_assert_float_eq(sqrt(len), 1.0, 1e-6);
            const scene_tri *first = &s.tris[i / 108 * 108];
            for (int d = 0; d < 3; d++)
                cr_assert_float_eq(s.tris[i].p[k][d] - 0.17 * s.tris[i].n[k][d],
                                   first->p[0][d] - 0.17 * first->n[0][d], 1e-6);
        }
    /* The mountain's vertices lie on the 8 x 8 grid over [-1, 1]^2. */
    for (size_t i = 432; i < s.ntris; i++)
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 2; d++) {
                float c = s.tris[i].p[k][d];
                cr_assert(c >= -1.0f && c <= 1.0f);
                cr_assert_float_eq(c * 4.0f, roundf(c * 4.0f), 1e-5, "on the 1/4 grid");
            }
    /* It starts at the lower left corner, which stays at height 0. */
    cr_assert_float_eq(s.tris[432].p[0][0], -1.0, 1e-7);
    cr_assert_float_eq(s.tris[432].p[0][1], -1.0, 1e-7);
    cr_assert_float_eq(s.tris[432].p[0][2], 0.0, 1e-7);
    scene_free(&s);
}

Test(mount, deterministic) {
    scene a, b;
    build(&a, 6);
    build(&b, 6);
    cr_assert_eq(a.ntris, b.ntris);
    cr_assert(memcmp(a.tris, b.tris, a.ntris * sizeof *a.tris) == 0);
    scene_free(&a);
    scene_free(&b);
}
