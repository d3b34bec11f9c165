/* balls.c: SPD's sphereflake, `balls -s N -t` (balls.h).
 *
 * A sphere of centre c and radius r, heading along the unit direction d,
 * is written, then (while levels remain) nine children of radius r / 3:
 * child k sits at c + r (1 + 1/3) (o_k M), where M is the rotation taking
 * +Z to d and o_k the k-th of nine fixed unit directions, and heads along
 * (its centre - c) / (r (1 + 1/3)). SPD starts from c = 0, r = 1/2,
 * d = +Z. Row vectors throughout: p' = p M.
 *
 * With -t SPD's library writes each sphere as a cube projected onto it,
 * 108 triangles (spd_lib.h).
 */
#include "scenes/balls.h"

#include <math.h>
#include <stddef.h>

#include "scenes/spd_lib.h"

#define SPHERE_TRIS SCENE_SPD_SPHERE_TRIS

/* The scene, from SPD's balls.c. */
#define RADIUS      1.0       /* of the sphere enclosing the whole object */
#define CHILD_RATIO (1.0 / 3) /* child radius / parent radius */
#define GROUND_HALF 12.0      /* the floor square's half side, times RADIUS */
#define NEAR_AXIS   0.9999    /* |d.z| at which d is taken as +-Z (SPD's epsilon) */

typedef struct balls_ctx {
    scene_builder *b;
    const scene_spd_sphere *sphere;
    double dirs[9][3]; /* the nine child directions about +Z */
    uint32_t material;
} balls_ctx;

/* v scaled to unit length (left alone when zero). */
static void normalize(double v[3]) {
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (len > 0)
        for (int d = 0; d < 3; d++) v[d] /= len;
}

/* The nine child directions (SPD's balls.c): the trio (h, h, 0),
 * (h, 0, -h), (0, h, -h), h = 1/sqrt 2, turned about (1, -1, 0) by
 * asin(2 / sqrt 6); set s of three is that trio turned about Z by
 * 2 pi s / 3. */
static void child_directions(double out[9][3]) {
    double h = 1.0 / sqrt(2.0);
    double trio[3][3] = {{h, h, 0}, {h, 0, -h}, {0, h, -h}};
    double axis[3] = {1, -1, 0};
    normalize(axis);
    scene_mat3 m;
    scene_spd_axis_rotation(axis, asin(2.0 / sqrt(6.0)), m);
    for (int k = 0; k < 3; k++) scene_spd_row_times(trio[k], m, trio[k]);
    static const double zaxis[3] = {0, 0, 1};
    for (int s = 0; s < 3; s++) {
        scene_spd_axis_rotation(zaxis, s * 2.0 * M_PI / 3.0, m);
        for (int k = 0; k < 3; k++) scene_spd_row_times(trio[k], m, out[3 * s + k]);
    }
}

/* Append the sphere (c, r): the unit sphere scaled and shifted, its
 * normals kept. Room was reserved by the caller. */
static void emit_sphere(balls_ctx *x, const double c[3], double r) {
    scene *s = x->b->s;
    scene_tri *out = &s->tris[s->ntris];
    scene_spd_sphere_write(x->sphere, c, r, out);
    for (size_t k = 0; k < SPHERE_TRIS; k++) out[k].material = x->material;
    s->ntris += SPHERE_TRIS;
}

/* The rotation taking +Z to the unit direction d, as SPD picks it: none
 * when d is within NEAR_AXIS of +Z, half a turn about Y near -Z, else
 * about normalize(Z x d) by acos(d.z). */
static void rotation_to(const double d[3], scene_mat3 m) {
    static const double yaxis[3] = {0, 1, 0};
    if (d[2] >= NEAR_AXIS) {
        scene_spd_axis_rotation(yaxis, 0.0, m); /* exactly the identity */
    } else if (d[2] <= -NEAR_AXIS) {
        scene_spd_axis_rotation(yaxis, M_PI, m);
    } else {
        double axis[3] = {-d[1], d[0], 0}; /* (0, 0, 1) x d */
        normalize(axis);
        scene_spd_axis_rotation(axis, acos(d[2]), m);
    }
}

/* One sphere and, for depth > 0, its nine children one level down, in
 * SPD's order (the sphere, then each child's whole flake in turn). */
static void flake(balls_ctx *x, int depth, const double c[3], double r, const double dir[3]) {
    emit_sphere(x, c, r);
    if (depth == 0) return;
    scene_mat3 m;
    rotation_to(dir, m);
    double scale = r * (1.0 + CHILD_RATIO);
    for (int k = 0; k < 9; k++) {
        double p[3], cc[3], cd[3];
        scene_spd_row_times(x->dirs[k], m, p);
        for (int d = 0; d < 3; d++) {
            cc[d] = p[d] * scale + c[d];
            cd[d] = (cc[d] - c[d]) / scale; /* not p itself: SPD's rounding */
        }
        flake(x, depth - 1, cc, r * CHILD_RATIO, cd);
    }
}

/* 108 (1 + 9 + ... + 9^s) = 108 (9^(s+1) - 1) / 8. */
size_t scene_balls_triangles(int size) {
    if (size < 1 || size > SCENE_BALLS_MAX_SIZE) return 0;
    size_t spheres = 0, level = 1;
    for (int k = 0; k <= size; k++, level *= 9) spheres += level;
    return SPHERE_TRIS * spheres;
}

/* Build the balls scene (see balls.h). */
int scene_balls_build(scene_builder *b, int size) {
    size_t n = scene_balls_triangles(size);
    if (n == 0) return -1;
    scene_set_name(b->s, "balls");
    /* SPD's balls.c: view, hither 0.01, lights; NFF lights are white */
    const scene_view view = {{2.1f, 1.3f, 1.7f}, {0, 0, 0}, {0, 0, 1}, 45.0f, 0.01f, 512, 512};
    static const float light[3][3] = {{4, 3, 2}, {1, -4, 4}, {-3, 1, 5}};
    /* beige floor: kd 0.8, ks 0, no highlight (SPD writes shine 100000) */
    static const scene_material floor = {{1, 0.75f, 0.33f}, 0.8f, 0, 100000, 0, 1, false};
    /* mirrored balls: kd 0.5, ks 0.5, highlight half-angle 37 degrees, which
     * SPD turns into the Phong exponent log(1/2) / log(cos 37 deg) */
    scene_material ball = {{1, 0.9f, 0.7f}, 0.5f, 0.5f, 0, 0, 1, false};
    ball.shine = (float)(log(0.5) / log(cos(37.0 * M_PI / 180.0)));
    if (scene_build_spd_setting(b, &view, light, 3) || scene_build_reserve(b, n + 2) ||
        scene_build_material(b, &floor) < 0)
        return -1;
    /* the square below the flake, listed as SPD's p 4 lists it */
    const double g = GROUND_HALF * RADIUS, z = -RADIUS / 2.0;
    const double square[4][3] = {{g, g, z}, {-g, g, z}, {-g, -g, z}, {g, -g, z}};
    if (scene_build_polygon(b, square, 4)) return -1;
    long mat = scene_build_material(b, &ball);
    if (mat < 0) return -1;
    scene_spd_sphere sphere; /* 7.8 KB */
    scene_spd_sphere_init(&sphere);
    balls_ctx x = {.b = b, .sphere = &sphere, .material = (uint32_t)mat};
    child_directions(x.dirs);
    const double centre[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    flake(&x, size, centre, RADIUS / 2.0, up);
    b->s->nobject_tris = n;
    return b->s->ntris == n + 2 ? 0 : -1;
}
