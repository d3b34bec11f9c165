/* spd_lib.h: what the newer SPD generators (mount, balls) take from SPD's
 * library as this SPD checkout has it: the rotation about an axis for row
 * vectors (libvec.c) and the sphere as `-t` tessellates it (libply.c, at
 * lib.h's OUTPUT_RESOLUTION of 3).
 *
 * The sphere is a cube projected onto it: per face a 4 x 4 grid of
 * points, 3 x 3 cells, two triangles a cell, 108 a sphere, each vertex's
 * normal its unit direction. Its faces, cells and vertex order are not
 * those of SPD v3.4's rule in tess.h (resolution 4), which the tree and
 * the NFF reader keep.
 */
#ifndef SCENE_SPD_LIB_H
#define SCENE_SPD_LIB_H

#include "scenes/scene.h"

#define SCENE_SPD_SPHERE_RES  3 /* lib.h OUTPUT_RESOLUTION, the -t default */
#define SCENE_SPD_SPHERE_TRIS (12 * SCENE_SPD_SPHERE_RES * SCENE_SPD_SPHERE_RES)

typedef double scene_mat3[3][3];

/* The rotation by angle about the unit axis a, for row vectors (p' = p m),
 * as SPD's lib_create_axis_rotate_matrix computes it. */
void scene_spd_axis_rotation(const double a[3], double angle, scene_mat3 m);

/* out = v m (row vector); out may be v. */
void scene_spd_row_times(const double v[3], const scene_mat3 m, double out[3]);

/* The unit sphere's triangles in SPD's order (vertex = normal). */
typedef struct scene_spd_sphere {
    double v[SCENE_SPD_SPHERE_TRIS][3][3];
} scene_spd_sphere;

/* Fill t: the +Z grid point (i, j) is normalize(x_i x y_j), x_i the X
 * axis turned about Y and y_j the Y axis turned about X, each by
 * (pi/4)(2 i/3 - 1); face f is the previous face's grid turned a quarter
 * in plane (f + 2) mod 3 (xy, yz, xz; face 0 already turned once), so
 * the faces come -X, -Y, -Z, +X, +Y, +Z; per face, cell (u, v), u outer,
 * gives (u,v)(u,v+1)(u+1,v+1) and (u+1,v+1)(u+1,v)(u,v). */
void scene_spd_sphere_init(scene_spd_sphere *t);

/* Write the SCENE_SPD_SPHERE_TRIS triangles of the sphere (c, r) to out:
 * t scaled and shifted, its normals kept. Materials are left as they
 * are. */
void scene_spd_sphere_write(const scene_spd_sphere *t, const double c[3], double r, scene_tri *out);

#endif
