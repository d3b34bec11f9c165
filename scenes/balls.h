/* balls.h: SPD's balls (Eric Haines's sphereflake), tessellated as
 * `balls -s N -t` writes it. */
#ifndef SCENE_BALLS_H
#define SCENE_BALLS_H

#include "scenes/scene_build.h"

/* Sizes are SPD's -s N (1 up). Size s has (9^(s+1) - 1) / 8 spheres of
 * 108 triangles each, plus the 2 triangles of the ground square. */
#define SCENE_BALLS_DEFAULT_SIZE 3 /* 88,560 triangles (+2), nearest 100K-500K */
#define SCENE_BALLS_MAX_SIZE     5 /* 7,174,440 (+2); size 6 passes 2^24         */

/* Triangles of the spheres alone (the scene's nobject_tris; the ground
 * square adds 2): 108 (9^(s+1) - 1) / 8. Sizes out of 1 ..
 * SCENE_BALLS_MAX_SIZE give 0. */
size_t scene_balls_triangles(int size);

/* Fill the builder's scene with SPD's tessellated balls at size s (1 ..
 * SCENE_BALLS_MAX_SIZE; others fail): view, 3 lights, background, the
 * ground square first (as SPD writes it, a `p 4` fan with its Newell
 * normal), then every sphere in SPD's order as 108 triangles with unit
 * normals. Both materials are one-sided and opaque. Returns 0, or -1
 * when memory runs out or the size is out of range. */
int scene_balls_build(scene_builder *b, int size);

#endif
