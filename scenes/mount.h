/* mount.h: SPD's mount, a fractal mountain (Carpenter's midpoint
 * displacement on a square grid) with a pyramid of four glass spheres in
 * front of it, as `mount -s N -t` writes it (every sphere tessellated). */
#ifndef SCENE_MOUNT_H
#define SCENE_MOUNT_H

#include <stddef.h>

#include "scenes/scene_build.h"

/* Sizes are SPD's -s N. The mountain is 2 * 4^N triangles, the spheres 4 x
 * 108 (SPD's default tessellation resolution 3: 6 faces of 3 x 3 cells). */
#define SCENE_MOUNT_MIN_SIZE     1
#define SCENE_MOUNT_DEFAULT_SIZE 8  /* 131,504 triangles               */
#define SCENE_MOUNT_MAX_SIZE     11 /* 8,389,040 triangles (< 2^24)    */

/* Triangles of SPD's mount at size s: 2 * 4^s + 432, or 0 when s is
 * outside SCENE_MOUNT_MIN_SIZE .. SCENE_MOUNT_MAX_SIZE. */
size_t scene_mount_triangles(int size);

/* Fill the builder's scene with `mount -s size -t`: view, one light,
 * background, the four spheres (432 triangles with vertex normals, a
 * two-sided glass material, T = 0.9) and then the mountain (flat
 * one-sided triangles, Newell normals), all in SPD's order and vertex
 * order. Returns 0, or -1 when the size is out of range (nothing is
 * added then) or memory runs out (scene_build_abort cleans up). */
int scene_mount_build(scene_builder *b, int size);

#endif
