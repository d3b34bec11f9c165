/* gears.h: SPD's gears (Eric Haines, 1987), a block of s^3 meshing gears
 * over a ground square, written as polygons only. */
#ifndef SCENE_GEARS_H
#define SCENE_GEARS_H

#include <stddef.h>

#include "scenes/scene_build.h"

/* Sizes: SPD's -s N (N^3 gears, 572 triangles each, plus 2 of ground).
 * The default is the size in the middle of 100K-500K triangles; the
 * maximum keeps the count under 2^24 (size 31 gives 17,040,454). */
#define SCENE_GEARS_DEFAULT_SIZE 8  /* 292,866 triangles */
#define SCENE_GEARS_MAX_SIZE     30 /* 15,444,002 triangles */

/* Vertices of a gear face: 4 a tooth, 36 teeth (SPD's TEETH). */
#define SCENE_GEARS_FACE_VERTICES 144

/* Triangles of the scene at size s once every polygon is triangulated
 * (an n-gon gives n - 2): 2 for the ground square, then per gear two
 * faces of 142 and 144 side quads of 2, so 572 s^3 + 2. 0 when s is out
 * of 1 .. SCENE_GEARS_MAX_SIZE. */
size_t scene_gears_triangles(int size);

/* Where scene_gears_polygons sends SPD's records, in its output order.
 * Either callback returning non-zero stops the walk. */
typedef struct scene_gears_sink {
    void *ctx;
    /* An `f` record: the material of the polygons that follow, with its
     * fields as the NFF reader stores them (two-sided when T > 0). */
    int (*material)(void *ctx, const scene_material *m);
    /* A `p` record: n vertices in SPD's order (v is only valid during
     * the call). */
    int (*polygon)(void *ctx, const double (*v)[3], size_t n);
} scene_gears_sink;

/* Walk SPD's gears at size s (1 .. SCENE_GEARS_MAX_SIZE): the ground's
 * material and square, then for each gear (z outermost, then y, then x)
 * its material, top face, 144 side quads and bottom face. Returns 0, or
 * -1 when s is out of range or a callback stopped the walk. */
int scene_gears_polygons(int size, const scene_gears_sink *sink);

/* Fill the builder's scene with SPD's gears at size s (1 ..
 * SCENE_GEARS_MAX_SIZE): view, 5 lights, background, 1 + s^3 materials
 * and every polygon of scene_gears_polygons through scene_build_polygon,
 * as the NFF reader's `p` records go, so scene_gears_triangles(s)
 * triangles, all counted as the object's (the ground is part of SPD's
 * scene, not an option). Returns 0, or -1 when s is out of range,
 * memory runs out or scene_build_polygon refuses a polygon (none of SPD's
 * is refused: each is simple and has an area). */
int scene_gears_build(scene_builder *b, int size);

#endif
