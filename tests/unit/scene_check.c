/* scene_check.c: the scene tests' shared checks (scene_check.h). */
#include "tests/unit/scene_check.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>

#include "scenes/nff.h"

/* See scene_check.h. */
void test_load_fixture(scene *s, const char *name) {
    char path[256], err[256] = "";
    snprintf(path, sizeof path, "tests/fixtures/%s", name);
    cr_assert_eq(scene_nff_read_file(path, false, s, err, sizeof err), 0, "%s", err);
}

/* See scene_check.h. */
void test_build(scene *s, int (*build)(scene_builder *b, int size), int size, const char *what) {
    scene_builder b;
    scene_build_init(&b, s, (size_t)-1);
    int rc = build(&b, size);
    if (rc) scene_build_abort(&b);
    cr_assert_eq(rc, 0, "%s size %d", what, size);
}

/* See scene_check.h. */
void test_same_tris(const scene_tri *a, const scene_tri *b, size_t n, const char *what) {
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) {
                cr_assert(fabsf(a[i].p[k][d] - b[i].p[k][d]) <= TEST_SCENE_TOL,
                          "%s: triangle %zu vertex %d position[%d]: %g vs %g", what, i, k, d,
                          a[i].p[k][d], b[i].p[k][d]);
                cr_assert(fabsf(a[i].n[k][d] - b[i].n[k][d]) <= TEST_SCENE_TOL,
                          "%s: triangle %zu vertex %d normal[%d]: %g vs %g", what, i, k, d,
                          a[i].n[k][d], b[i].n[k][d]);
            }
}

/* See scene_check.h. */
void test_same_setting(const scene *a, const scene *b, bool sides) {
    cr_assert_eq(a->nmats, b->nmats);
    for (size_t i = 0; i < a->nmats; i++) {
        const scene_material *x = &a->mats[i], *y = &b->mats[i];
        for (int d = 0; d < 3; d++) cr_assert_float_eq(x->color[d], y->color[d], 1e-6);
        cr_assert_float_eq(x->kd, y->kd, 1e-6);
        cr_assert_float_eq(x->ks, y->ks, 1e-6);
        cr_assert_float_eq(x->shine, y->shine, 1e-3);
        cr_assert_float_eq(x->transmittance, y->transmittance, 1e-6);
        if (sides) {
            cr_assert_float_eq(x->ior, y->ior, 1e-6);
            cr_assert_eq(x->two_sided, y->two_sided, "material %zu", i);
        }
    }
    for (size_t i = 0; i < a->ntris; i++) cr_assert_eq(a->tris[i].material, b->tris[i].material);
    cr_assert_eq(a->nlights, b->nlights);
    for (size_t i = 0; i < a->nlights; i++)
        for (int d = 0; d < 3; d++) {
            cr_assert_float_eq(a->lights[i].pos[d], b->lights[i].pos[d], 1e-5);
            cr_assert_float_eq(a->lights[i].color[d], b->lights[i].color[d], 1e-6);
        }
    for (int d = 0; d < 3; d++) {
        cr_assert_float_eq(a->background[d], b->background[d], 1e-6);
        cr_assert_float_eq(a->view.from[d], b->view.from[d], 1e-6);
        cr_assert_float_eq(a->view.at[d], b->view.at[d], 1e-6);
        cr_assert_float_eq(a->view.up[d], b->view.up[d], 1e-6);
    }
    cr_assert_float_eq(a->view.angle_deg, b->view.angle_deg, 1e-6);
    cr_assert_float_eq(a->view.hither, b->view.hither, 1e-6);
    cr_assert_eq(a->view.width, b->view.width);
    cr_assert_eq(a->view.height, b->view.height);
}
