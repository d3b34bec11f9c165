/* mount.c: SPD's fractal mountain and its four glass spheres (mount.h).
 *
 * The mountain is the square [-1, 1]^2 split recursively into four: at
 * each level the four edge midpoints and the centre are raised from the
 * mean of their corners by a Gaussian deviate times the half side times a
 * roughness set by the fractal dimension, the centre by sqrt 2 more. The
 * deviates come from SPD's own portable generator (Numerical Recipes'
 * GASDEV over a linear congruential sequence), seeded for each point by
 * SPD's original ("faulty", CG&A 1987) hash of its grid coordinates and
 * the size, so the mountain is the same on every machine. Each grid cell
 * becomes two triangles, (ll, lr, ur) and (ur, ul, ll), in the order of a
 * depth-first walk: lower left, lower right, upper right, upper left.
 *
 * The spheres are written first, as SPD does, tessellated as `-t` does
 * it (spd_lib.h: 108 triangles a sphere).
 */
#include "scenes/mount.h"

#include <math.h>
#include <stdint.h>

#include "scenes/spd_lib.h"

/* SPD's constants (src/mount.c, src/def.h, src/libvec.c, src/lib.h). */
#define SPD_PI            3.141592653589793 /* def.h                        */
#define FRACTAL_DIMENSION 2.2               /* mount.c                      */
#define MOUNTAIN_NO       21                /* mount.c: which mountain      */
#define CORNER            (-1.0)            /* mount.c X_CORNER, Y_CORNER   */
#define WIDTH             2.0               /* mount.c                      */
#define GAUSS_M           134456            /* libvec.c M1                  */
#define GAUSS_A           8121              /* libvec.c IA1                 */
#define GAUSS_C           28411             /* libvec.c IC1                 */
#define SPHERE_TRIS       SCENE_SPD_SPHERE_TRIS
#define NSPHERES          4

/* Triangles at size s: the grid's 2 * 4^s and the spheres (mount.h). */
size_t scene_mount_triangles(int size) {
    if (size < SCENE_MOUNT_MIN_SIZE || size > SCENE_MOUNT_MAX_SIZE) return 0;
    return ((size_t)2 << (2 * size)) + (size_t)NSPHERES * SPHERE_TRIS;
}

/* SPD's original seed hash of grid point (a, b) at size c, in the 64-bit
 * unsigned long of the machines SPD is built on today. Above size 7 the
 * last shift count goes negative, which C leaves undefined; x86-64 (where
 * the fixtures were made) takes the count mod 64, so that term's bits all
 * land above the 16 kept: reproduced here with a well-defined shift. */
static unsigned spd_hash(int a, int b, int c) {
    uint64_t ua = (uint64_t)a, ub = (uint64_t)b;
    uint64_t h = (ua << ((23 - c) & 63)) + (ub << ((15 - c) & 63)) + (ua << ((7 - c) & 63));
    return (unsigned)(h & 0xffff);
}

/* SPD's lib_gauss_rand: a standard normal deviate from the seed, by the
 * polar method over the sequence x' = (C + A x) mod M. */
static double spd_gauss(long seed) {
    long ix1, ix2 = seed;
    double v1, v2, r;
    do {
        ix1 = (GAUSS_C + ix2 * GAUSS_A) % GAUSS_M;
        ix2 = (GAUSS_C + ix1 * GAUSS_A) % GAUSS_M;
        /* SPD writes ix * 2.0 * RM1 with RM1 a bare 1.0/M1: a division */
        v1 = ix1 * 2.0 / GAUSS_M - 1.0;
        v2 = ix2 * 2.0 / GAUSS_M - 1.0;
        r = v1 * v1 + v2 * v2;
    } while (r >= 1.0);
    return v1 * sqrt(-2.0 * log(r) / r);
}

/* The deviate SPD draws for grid point (x, y) at size `size`. */
static double deviate(int x, int y, int size) {
    return spd_gauss(MOUNTAIN_NO + (long)spd_hash(x, y, size));
}

typedef struct mountain {
    scene_builder *b;
    int size;         /* SPD's size factor: it seeds the hash      */
    double npts;      /* grid cells a side, 2^size                 */
    double roughness; /* rise per unit of half side                */
} mountain;

/* The square of `width` cells with lower left grid corner (x, y) and
 * corner heights z = {ll, lr, ur, ul}: two triangles at width 1, else its
 * four quarters, raised as SPD does, in SPD's order. */
static int grow(const mountain *m, int width, int x, int y, const double z[4]) {
    if (width == 1) {
        double lx = CORNER + (double)x * WIDTH / m->npts;
        double rx = CORNER + (double)(x + 1) * WIDTH / m->npts;
        double ly = CORNER + (double)y * WIDTH / m->npts;
        double uy = CORNER + (double)(y + 1) * WIDTH / m->npts;
        const double c[4][3] = {{lx, ly, z[0]}, {rx, ly, z[1]}, {rx, uy, z[2]}, {lx, uy, z[3]}};
        for (int t = 0; t < 2; t++) {
            double tri[3][3];
            for (int k = 0; k < 3; k++)
                for (int d = 0; d < 3; d++) tri[k][d] = c[(k + 2 * t) % 4][d];
            if (scene_build_polygon(m->b, (const double(*)[3])tri, 3)) return -1;
        }
        return 0;
    }
    int h = width / 2;
    double rise = (double)h * WIDTH / m->npts * m->roughness;
    double lower = (z[0] + z[1]) / 2.0 + rise * deviate(x + h, y, m->size);
    double right = (z[1] + z[2]) / 2.0 + rise * deviate(x + width, y + h, m->size);
    double upper = (z[2] + z[3]) / 2.0 + rise * deviate(x + h, y + width, m->size);
    double left = (z[3] + z[0]) / 2.0 + rise * deviate(x, y + h, m->size);
    /* 1.4142136: SPD's literal, not sqrt(2) */
    double middle =
        (z[0] + z[1] + z[2] + z[3]) / 4.0 + 1.4142136 * rise * deviate(x + h, y + h, m->size);
    const double q0[4] = {z[0], lower, middle, left};
    const double q1[4] = {lower, z[1], right, middle};
    const double q2[4] = {middle, right, z[2], upper};
    const double q3[4] = {left, middle, upper, z[3]};
    if (grow(m, h, x, y, q0) || grow(m, h, x + h, y, q1) || grow(m, h, x + h, y + h, q2) ||
        grow(m, h, x, y + h, q3))
        return -1;
    return 0;
}

/* Append the sphere (c, r). 0, or -1 when memory runs out. */
static int sphere(scene_builder *b, const scene_spd_sphere *g, const double c[3], double r) {
    if (scene_build_reserve(b, SPHERE_TRIS)) return -1;
    scene *s = b->s;
    scene_spd_sphere_write(g, c, r, &s->tris[s->ntris]);
    for (size_t k = 0; k < SPHERE_TRIS; k++)
        s->tris[s->ntris + k].material = (uint32_t)(s->nmats - 1);
    s->ntris += SPHERE_TRIS;
    return 0;
}

/* p' = p M for SPD's rotation by angle about the unit axis. */
static void turn(const double p[3], const double axis[3], double angle, double out[3]) {
    scene_mat3 m;
    scene_spd_axis_rotation(axis, angle, m);
    scene_spd_row_times(p, m, out);
}

/* SPD's pyramid of four spheres of radius r on centre c: one above c by
 * r sqrt(3/2), then that offset tipped by the tetrahedral angle acos(-1/3)
 * about (1, 1, 0) and turned by 0, 120 and 240 degrees about Z. */
static int spheres(scene_builder *b, const double c[3], double r) {
    scene_spd_sphere g;
    scene_spd_sphere_init(&g);
    const double top[3] = {0, 0, r * sqrt(3.0 / 2.0)};
    const double centre[3] = {c[0] + top[0], c[1] + top[1], c[2] + top[2]};
    if (sphere(b, &g, centre, r)) return -1;
    double axis[3] = {1, 1, 0}, len = sqrt(2.0), tipped[3];
    for (int d = 0; d < 3; d++) axis[d] /= len;
    turn(top, axis, acos(-1.0 / 3.0), tipped);
    static const double zaxis[3] = {0, 0, 1};
    for (int i = 0; i < 3; i++) {
        double p[3];
        turn(tipped, zaxis, (double)i * 2.0 * SPD_PI / 3.0, p);
        for (int d = 0; d < 3; d++) p[d] += c[d];
        if (sphere(b, &g, p, r)) return -1;
    }
    return 0;
}

/* Build the mount scene (see mount.h). */
int scene_mount_build(scene_builder *b, int size) {
    size_t n = scene_mount_triangles(size);
    if (n == 0) return -1;
    scene_set_name(b->s, "mount");
    const scene_view view = {{-1.6f, 1.6f, 1.7f}, {0, 0, 0}, {0, 0, 1}, 45.0f, 0.01f, 512, 512};
    static const float light[1][3] = {{-100, -100, 100}};
    /* SPD's lib_output_color turns the highlight angle (6.7 degrees for the
     * glass, 0 for the rock) into the Phong power log 0.5 / log cos a. */
    const float glass_shine = (float)(log(0.5) / log(cos(SPD_PI * 6.7 / 180.0)));
    const scene_material glass = {{1, 1, 1}, 0.1f, 0.1f, glass_shine, 0.9f, 1.5f, true};
    static const scene_material rock = {{0.5f, 0.45f, 0.35f}, 1, 0, 100000, 0, 0, false};
    if (scene_build_spd_setting(b, &view, light, 1) || scene_build_reserve(b, n) ||
        scene_build_material(b, &glass) < 0)
        return -1;
    const double centre[3] = {-0.8, 0.8, 1.0};
    if (spheres(b, centre, 0.17) || scene_build_material(b, &rock) < 0) return -1;
    /* ratio = 2 / 2^(1 / (D - 1)); roughness = sqrt(ratio^2 - 1) */
    double ratio = 2.0 / exp(log(2.0) / (FRACTAL_DIMENSION - 1.0));
    const mountain m = {b, size, (double)(1 << size), sqrt(ratio * ratio - 1.0)};
    const double flat[4] = {0, 0, 0, 0};
    if (grow(&m, 1 << size, 0, 0, flat)) return -1;
    b->s->nobject_tris = n;
    return b->s->ntris == n ? 0 : -1;
}
