/* scene.c: scene_load's dispatch (generator or NFF file), the options'
 * checks, and the small queries on a loaded scene. */
#include "scenes/scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes/balls.h"
#include "scenes/gears.h"
#include "scenes/mount.h"
#include "scenes/nff.h"
#include "scenes/scene_build.h"
#include "scenes/teapot.h"
#include "scenes/tetra.h"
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

/* 4^s. */
size_t scene_tetra_triangles(int size) {
    if (size < 1 || size > SCENE_TETRA_MAX_SIZE) return 0;
    return (size_t)1 << (2 * size);
}

/* Build the tetra (no extras: it takes only --size). */
static int tetra_build(scene_builder *b, int size, const scene_options *o) {
    (void)o;
    return scene_tetra_build(b, size);
}
/* Build SPD's fractal mountain (only --size). */
static int mount_build(scene_builder *b, int size, const scene_options *o) {
    (void)o;
    return scene_mount_build(b, size);
}
/* Build SPD's sphereflake (only --size: SPD always writes its ground). */
static int balls_build(scene_builder *b, int size, const scene_options *o) {
    (void)o;
    return scene_balls_build(b, size);
}
/* Build SPD's gears (only --size). */
static int gears_build(scene_builder *b, int size, const scene_options *o) {
    (void)o;
    return scene_gears_build(b, size);
}
/* Build the teapot with its optional board. */
static int teapot_build(scene_builder *b, int size, const scene_options *o) {
    return scene_teapot_build(b, size, o->board);
}
/* Build the tree with its optional ground. */
static int tree_build(scene_builder *b, int size, const scene_options *o) {
    return scene_tree_build(b, size, o->ground == 1);
}

/* The generators: name, sizes, the extra each takes, the builder. */
static const struct generator {
    const char *name;
    int min_size, default_size, max_size;
    bool board, ground; /* whether --board / --ground on apply */
    int (*build)(scene_builder *b, int size, const scene_options *o);
} generators[] = {
    {"teapot", 1, SCENE_TEAPOT_DEFAULT_SIZE, SCENE_TEAPOT_MAX_SIZE, true, false, teapot_build},
    {"tree", 1, SCENE_TREE_DEFAULT_SIZE, SCENE_TREE_MAX_SIZE, false, true, tree_build},
    {"tetra", 1, SCENE_TETRA_DEFAULT_SIZE, SCENE_TETRA_MAX_SIZE, false, false, tetra_build},
    {"mount", SCENE_MOUNT_MIN_SIZE, SCENE_MOUNT_DEFAULT_SIZE, SCENE_MOUNT_MAX_SIZE, false, false,
     mount_build},
    {"balls", 1, SCENE_BALLS_DEFAULT_SIZE, SCENE_BALLS_MAX_SIZE, false, false, balls_build},
    {"gears", 1, SCENE_GEARS_DEFAULT_SIZE, SCENE_GEARS_MAX_SIZE, false, false, gears_build},
};
#define NGENERATORS (sizeof generators / sizeof generators[0])

/* See scene.h. */
const char *scene_generator_names(void) {
    static char names[256];
    if (!names[0])
        for (size_t i = 0; i < NGENERATORS; i++)
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                     generators[i].name);
    return names;
}

/* Load the scene the options select (see scene.h). */
int scene_load(const scene_options *o, scene *s, char *err, size_t errlen) {
    memset(s, 0, sizeof *s);
    if (!o || !o->source || !o->source[0]) {
        snprintf(err, errlen, "no scene given (%s or an .nff file)", scene_generator_names());
        return -1;
    }
    if (o->deal < 0) {
        snprintf(err, errlen, "dealing granularity %d: expected 1 or more", o->deal);
        return -1;
    }
    const struct generator *g = NULL;
    for (size_t i = 0; i < NGENERATORS; i++)
        if (!strcmp(o->source, generators[i].name)) g = &generators[i];
    if (!g) {
        /* ground 0 (off) is accepted everywhere: a zeroed options struct
         * must load any scene. */
        if (o->size || o->board || o->ground == 1) {
            snprintf(err, errlen, "%s only applies to the generators (%s)",
                     o->size    ? "--size"
                     : o->board ? "--board"
                                : "--ground",
                     scene_generator_names());
            return -1;
        }
        return scene_nff_read_file(o->source, o->two_sided, s, err, errlen);
    }
    if (o->ground == 1 && !g->ground) {
        snprintf(err, errlen, "--ground applies to the tree only%s",
                 g->board ? " (the teapot has --board)" : "");
        return -1;
    }
    if (o->board && !g->board) {
        snprintf(err, errlen, "--board applies to the teapot only%s",
                 g->ground ? " (the tree has --ground)" : "");
        return -1;
    }
    int size = o->size ? o->size : g->default_size;
    if (size < g->min_size || size > g->max_size) {
        snprintf(err, errlen, "%s size %d is out of range: expected %d..%d", o->source, size,
                 g->min_size, g->max_size);
        return -1;
    }
    scene_builder b;
    scene_build_init(&b, s, (size_t)-1);
    int rc = g->build(&b, size, o);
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
