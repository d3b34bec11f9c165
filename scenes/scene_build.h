/* scene_build.h: filling a scene piece by piece (generators, NFF reader).
 *
 * A builder owns the growing arrays of a scene under construction. Every
 * call that allocates reports failure by its return value, and
 * scene_build_abort() releases everything, so a failed load leaves nothing
 * allocated.
 */
#ifndef SCENE_BUILD_H
#define SCENE_BUILD_H

#include "scenes/scene.h"

typedef struct scene_builder {
    scene *s;
    size_t tri_cap, mat_cap, light_cap;
    size_t max_tris; /* refuse to grow past this many triangles */
} scene_builder;

/* Start filling s (zeroed first). max_tris bounds the triangle list. */
void scene_build_init(scene_builder *b, scene *s, size_t max_tris);

/* Make room for n more triangles at once. Returns 0, or -1 when memory
 * runs out or the total would pass max_tris. */
int scene_build_reserve(scene_builder *b, size_t n);

/* Append one triangle (room grows as needed) and return it for filling,
 * or NULL as scene_build_reserve fails. Its material is the last one
 * added. */
scene_tri *scene_build_tri(scene_builder *b);

/* Append a material; returns its index or -1 when memory runs out. */
long scene_build_material(scene_builder *b, const scene_material *m);

/* Append a light; returns 0 or -1 when memory runs out. */
int scene_build_light(scene_builder *b, const float pos[3], const float color[3]);

/* The setting an SPD generator writes: its view, the SPD library's
 * background colour (0.078 0.361 0.753) and n white lights at pos[].
 * Returns 0 or -1 when memory runs out. */
int scene_build_spd_setting(scene_builder *b, const scene_view *view, const float (*pos)[3],
                            size_t n);

/* Append a planar polygon of n vertices, convex or concave, as triangles
 * (scenes/polygon.h): a convex one as the fan (v0, vi, vi+1), any other
 * simple one by ear clipping, every triangle wound as the polygon is. Each
 * vertex carries its own normal vn[i] when vn is not NULL, else the
 * polygon's Newell normal (+Z when it has no area). Returns 0 (n < 3
 * appends nothing); -1 as scene_build_reserve fails, why "out of memory";
 * -2 when the polygon is not simple or has no area, with why saying so
 * (polygon.h's phrase, such as "edges 1-2 and 3-4 crossing"), nothing
 * appended. why may be NULL. */
int scene_build_polygon_normals(scene_builder *b, const double (*v)[3], const double (*vn)[3],
                                size_t n, char *why, size_t whylen);

/* The same with the Newell normal on every vertex, for generators:
 * returns 0, or -1 when memory runs out, max_tris is passed or the
 * polygon is not simple. */
int scene_build_polygon(scene_builder *b, const double (*v)[3], size_t n);

/* Release everything built so far and zero the scene. */
void scene_build_abort(scene_builder *b);

/* Copy src into a fixed-size name buffer, truncating. */
void scene_set_name(scene *s, const char *src);

#endif
