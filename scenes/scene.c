/* scene.c: scene_load's dispatch (generator or NFF file), the options'
 * checks, and the small queries on a loaded scene. */
#include "scenes/scene.h"

#include <stdlib.h>
#include <string.h>

#include "scenes/nff.h"
#include "scenes/scene_build.h"
#include "scenes/teapot.h"
#include "scenes/tree.h"

/* 64 n^2 - 8 n: 2 n^2 triangles a patch, less n on each of the 8 patches
 * whose first row is a point on the axis. */
size_t scene_teapot_triangles(int size) {
    if (size < 1 || size > SCENE_TEAPOT_MAX_SIZE) return 0;
    size_t n = (size_t)size;
    return 64 * n * n - 8 * n;
}

/* 208 (2^(s+1) - 1): a cone (16) and a sphere (192) a branch. */
size_t scene_tree_triangles(int size) {
    if (size < 0 || size > SCENE_TREE_MAX_SIZE) return 0;
    return 208 * (((size_t)2 << size) - 1);
}

/* Load the scene the options select (see scene.h). */
int scene_load(const scene_options *o, scene *s, char *err, size_t errlen) {
    memset(s, 0, sizeof *s);
    if (!o || !o->source || !o->source[0]) {
        snprintf(err, errlen, "no scene given (teapot, tree or an .nff file)");
        return -1;
    }
    if (o->deal < 0) {
        snprintf(err, errlen, "dealing granularity %d: expected 1 or more", o->deal);
        return -1;
    }
    bool teapot = !strcmp(o->source, "teapot"), tree = !strcmp(o->source, "tree");
    if (!teapot && !tree) {
        /* ground 0 (off) is accepted everywhere: a zeroed options struct
         * must load any scene. */
        if (o->size || o->board || o->ground == 1) {
            snprintf(err, errlen, "%s only applies to the teapot and tree generators",
                     o->size ? "--size" : o->board ? "--board" : "--ground");
            return -1;
        }
        return scene_nff_read_file(o->source, o->two_sided, s, err, errlen);
    }
    if (teapot && o->ground == 1) {
        snprintf(err, errlen, "--ground applies to the tree only (the teapot has --board)");
        return -1;
    }
    if (tree && o->board) {
        snprintf(err, errlen, "--board applies to the teapot only (the tree has --ground)");
        return -1;
    }
    int size = o->size ? o->size : teapot ? SCENE_TEAPOT_DEFAULT_SIZE : SCENE_TREE_DEFAULT_SIZE;
    int max = teapot ? SCENE_TEAPOT_MAX_SIZE : SCENE_TREE_MAX_SIZE;
    if (size < 1 || size > max) {
        snprintf(err, errlen, "%s size %d is out of range: expected 1..%d", o->source, size, max);
        return -1;
    }
    scene_builder b;
    scene_build_init(&b, s, (size_t)-1);
    int rc = teapot ? scene_teapot_build(&b, size, o->board)
                    : scene_tree_build(&b, size, o->ground == 1);
    if (rc) {
        scene_build_abort(&b);
        snprintf(err, errlen, "%s size %d: out of memory", o->source, size);
        return -1;
    }
    if (o->two_sided)
        for (size_t i = 0; i < s->nmats; i++) s->mats[i].two_sided = true;
    return 0;
}

/* Free a scene's arrays and zero it; safe on a zeroed scene. */
void scene_free(scene *s) {
    if (!s) return;
    free(s->tris);
    free(s->mats);
    free(s->lights);
    memset(s, 0, sizeof *s);
}

/* Bounds over every vertex (see scene.h). */
void scene_bounds(const scene *s, float lo[3], float hi[3]) {
    for (int d = 0; d < 3; d++) lo[d] = hi[d] = 0;
    for (size_t i = 0; i < s->ntris; i++)
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) {
                float v = s->tris[i].p[k][d];
                if ((i == 0 && k == 0) || v < lo[d]) lo[d] = v;
                if ((i == 0 && k == 0) || v > hi[d]) hi[d] = v;
            }
}
