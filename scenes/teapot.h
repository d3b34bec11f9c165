/* teapot.h: SPD's teapot, the Newell teapot as Bezier patches. */
#ifndef SCENE_TEAPOT_H
#define SCENE_TEAPOT_H

#include <stdbool.h>

#include "scenes/scene_build.h"

/* Fill the builder's scene with SPD's teapot at size n (1 ..
 * SCENE_TEAPOT_MAX_SIZE, checked by the caller): view, lights, background,
 * the optional n x n checkerboard first (as SPD writes it), then the
 * 64 n^2 - 8 n teapot triangles. Returns 0, or -1 when memory runs out. */
int scene_teapot_build(scene_builder *b, int n, bool board);

#endif
