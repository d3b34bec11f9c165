/* compose_check.c: the composition tests' scenes and comparison
 * (compose_check.h). */
#include "tests/unit/compose_check.h"

#include <criterion/criterion.h>
#include <string.h>

#include "tests/unit/scratch.h"

/* See compose_check.h. */
void cc_serial(const scene *s, int w, int h, rast_frame *f) {
    char err[256];
    rast_ctx *ctx = rast_prepare(s, w, h, err, sizeof err);
    cr_assert_not_null(ctx, "%s", err);
    cr_assert_eq(rast_frame_init(f, w, h), 0);
    rast_counts c;
    memset(&c, 0, sizeof c);
    rast_target t = {.frame = f};
    cr_assert_eq(rast_draw(ctx, NULL, s->ntris, &t, &c), 0);
    rast_ctx_free(ctx);
}

/* See compose_check.h. */
void cc_load(machine_config *mc, scene *teapot, scene *tree, rast_frame *ref_teapot,
             rast_frame *ref_tree, int teapot_size, int tree_size, int w, int h) {
    if (!teapot_size && !tree_size) {
        test_load_small(mc, teapot, tree);
    } else {
        char err[512];
        cr_assert_eq(machine_config_load("machine/delta.ini", mc, err, sizeof err), 0, "%s", err);
        scene_options o = {.source = "teapot", .size = teapot_size, .ground = -1};
        cr_assert_eq(scene_load(&o, teapot, err, sizeof err), 0, "%s", err);
        scene_options t = {.source = "tree", .size = tree_size, .ground = -1};
        cr_assert_eq(scene_load(&t, tree, err, sizeof err), 0, "%s", err);
    }
    cc_serial(teapot, w, h, ref_teapot);
    cc_serial(tree, w, h, ref_tree);
}

/* See compose_check.h. */
void cc_free(scene *teapot, scene *tree, rast_frame *ref_teapot, rast_frame *ref_tree) {
    rast_frame_free(ref_teapot);
    rast_frame_free(ref_tree);
    scene_free(teapot);
    scene_free(tree);
}

/* See compose_check.h. */
void cc_run(const scene *s, const machine_config *mc, const char *scheme, int rows, int cols, int w,
            int h, comp_options o, comp_result *r, rast_frame *img) {
    char err[4096];
    comp_config c = test_comp_config(s, mc, scheme, rows, cols, w, h);
    c.opt = o;
    c.want_image = img != NULL;
    cr_assert_eq(comp_run(&c, r, img, err, sizeof err), COMP_OK, "%s %dx%d: %s", scheme, rows, cols,
                 err);
}

/* See compose_check.h. */
bool cc_same(const rast_frame *a, const rast_frame *b) {
    size_t n = (size_t)a->nrows * a->stride;
    return a->nrows == b->nrows && a->stride == b->stride &&
           !memcmp(a->key, b->key, n * sizeof *a->key) &&
           !memcmp(a->color, b->color, n * sizeof *a->color);
}
