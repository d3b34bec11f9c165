/* gears.c: SPD's gears (gears.h), after Eric Haines's gears.c v2.2.
 *
 * The s^3 gears sit on an s x s x s grid inside the cube [-1, 1]^2 x
 * [0, 1]; each is a flat disc of thickness t with 36 teeth. Its top face
 * is one concave polygon of 144 points, four a tooth: two on the outer
 * radius at the tooth's angle -+ 0.19 of a tooth pitch, two on the inner
 * radius at +0.3 and +0.7. The sides are one quad for each edge of the top
 * face, going down by t; the bottom face is the same outline at z - t
 * walked the other way round (angles and pitch negated), so that both
 * faces are counter-clockwise from outside. Neighbouring gears are turned
 * half a pitch apart so that their teeth mesh.
 *
 * Every value is computed in double as SPD computes it, in its order, so
 * the vertices agree with its output to the digits it prints.
 */
#include "scenes/gears.h"

#include <math.h>

/* From SPD's def.h. */
#define SPD_PI 3.141592653589793

/* From SPD's gears.c: teeth a gear, the outer radius a little short of the
 * full one (so that meshing gears never share a surface), the inner
 * radius, and the thickness as a ratio of the whole. */
#define TEETH            36
#define OUTER_EDGE_RATIO 0.995
#define INNER_EDGE_RATIO 0.9
#define EDGE_DIFF        (1.0 - INNER_EDGE_RATIO)
#define DEPTH_RATIO      0.1

/* Triangles a gear: two faces of 144 - 2 and 144 side quads of 2. */
#define GEAR_TRIS (2 * (SCENE_GEARS_FACE_VERTICES - 2) + 2 * SCENE_GEARS_FACE_VERTICES)

/* 572 s^3 + 2 (gears.h). */
size_t scene_gears_triangles(int size) {
    if (size < 1 || size > SCENE_GEARS_MAX_SIZE) return 0;
    size_t s = (size_t)size;
    return 2 + GEAR_TRIS * s * s * s;
}

/* The four outline points of one tooth (SPD's create_tooth): radius r_out
 * at gear_angle -+ 0.19 pitch, r_in at +0.3 and +0.7 pitch, around c, at
 * height z above c (0 for the top face, -t for the bottom). */
static void tooth(double gear_angle, double pitch, const double c[3], double r_out, double r_in,
                  double z, double out[4][3]) {
    static const double at[4] = {-0.19, 0.19, 0.3, 0.7};
    for (int k = 0; k < 4; k++) {
        double r = k < 2 ? r_out : r_in;
        /* SPD writes gear_angle - 0.19 pitch for the first; negating the
         * constant is exact, so this is the same double */
        double a = gear_angle + at[k] * pitch;
        out[k][0] = r * cos(a) + c[0];
        out[k][1] = r * sin(a) + c[1];
        out[k][2] = z + c[2];
    }
}

/* One face outline: the 36 teeth from offset_angle, turning by +pitch
 * (top) or -pitch (bottom). */
static void face(double offset_angle, int dir, const double c[3], double r_out, double r_in,
                 double z, double out[SCENE_GEARS_FACE_VERTICES][3]) {
    double pitch = dir * (2.0 * SPD_PI / (double)TEETH);
    for (int k = 0; k < TEETH; k++) {
        double gear_angle = offset_angle + dir * (2.0 * SPD_PI * (double)k / (double)TEETH);
        tooth(gear_angle, pitch, c, r_out, r_in, z, &out[4 * k]);
    }
}

/* One gear (SPD's create_gear): top face, side quads, bottom face. */
static int gear(const scene_gears_sink *sink, const double c[3], double offset_angle, double r_out,
                double r_in, double t) {
    double top[SCENE_GEARS_FACE_VERTICES][3], bottom[SCENE_GEARS_FACE_VERTICES][3];
    face(offset_angle, 1, c, r_out, r_in, 0.0, top);
    if (sink->polygon(sink->ctx, (const double(*)[3])top, SCENE_GEARS_FACE_VERTICES)) return -1;
    for (int i = 0; i < SCENE_GEARS_FACE_VERTICES; i++) {
        const double *a = top[i], *b = top[(i + 1) % SCENE_GEARS_FACE_VERTICES];
        const double side[4][3] = {
            {a[0], a[1], a[2]}, {a[0], a[1], a[2] - t}, {b[0], b[1], b[2] - t}, {b[0], b[1], b[2]}};
        if (sink->polygon(sink->ctx, side, 4)) return -1;
    }
    face(offset_angle, -1, c, r_out, r_in, -t, bottom);
    return sink->polygon(sink->ctx, (const double(*)[3])bottom, SCENE_GEARS_FACE_VERTICES) ? -1 : 0;
}

/* x - (int)x: SPD's FRACTION. */
static double fraction(double x) { return x - (int)x; }

/* The colour and finish of gear (ix, iy, iz), from SPD's gears.c main():
 * its "pseudo-random" hue,
 * scaled to a maximum component of 1; one gear in five (by ix 4 + iy 2 +
 * iz) is Kd 0.2 with transmission 0.8 and index 1.1, the rest Kd 1. No
 * highlight: SPD's angle 0 gives the Phong exponent 100000. The clear ones
 * are two-sided, as the NFF reader makes every T > 0 material. */
static scene_material gear_material(int ix, int iy, int iz) {
    double rgb[3] = {0.01 + fraction((double)(ix * 3 + iy * 2 + iz + 1) * 5.0 / 7.0),
                     0.01 + fraction((double)(iy * 3 + iz * 2 + ix + 1) * 3.0 / 7.0),
                     0.01 + fraction((double)(iz * 3 + ix * 2 + iy + 1) * 2.0 / 7.0)};
    double top = fmax(fmax(rgb[0], rgb[1]), rgb[2]);
    bool clear = (ix * 4 + iy * 2 + iz) % 5 == 0;
    scene_material m = {
        .color = {(float)(rgb[0] / top), (float)(rgb[1] / top), (float)(rgb[2] / top)},
        .kd = clear ? 0.2f : 1.0f,
        .ks = 0.0f,
        .shine = 100000.0f,
        .transmittance = clear ? 0.8f : 0.0f,
        .ior = clear ? 1.1f : 0.0f,
        .two_sided = clear};
    return m;
}

/* Walk the scene's records in SPD's order (gears.h). */
int scene_gears_polygons(int size, const scene_gears_sink *sink) {
    if (scene_gears_triangles(size) == 0) return -1;
    /* The ground, from SPD's gears.c main(): off-white, Kd 0.3, Ks 0.6,
     * highlight angle 37 degrees, which SPD's lib_output_color (libpr1.c)
     * turns into the exponent log(1/2) / log(cos angle). */
    const scene_material ground = {.color = {1.0f, 0.85f, 0.7f},
                                   .kd = 0.3f,
                                   .ks = 0.6f,
                                   .shine = (float)(log(0.5) / log(cos(SPD_PI * 37.0 / 180.0)))};
    static const double square[4][3] = {{2, 2, 0}, {-2, 2, 0}, {-2, -2, 0}, {2, -2, 0}};
    if (sink->material(sink->ctx, &ground) || sink->polygon(sink->ctx, square, 4)) return -1;

    /* The layout, from SPD's gears.c main(): s gears across 2 units,
     * each overlapping its neighbour by the tooth depth, so (2 -
     * EDGE_DIFF) R apart with R = 1 / (s - (s - 1) EDGE_DIFF / 2); the
     * layers 1 / s apart going down from z = 1. */
    double s = (double)size;
    double radius = 1.0 / (s - (double)(size - 1) * EDGE_DIFF / 2.0);
    double first[3] = {-1.0 + radius, -1.0 + radius, 1.0};
    double step[3] = {radius * (2.0 - EDGE_DIFF), radius * (2.0 - EDGE_DIFF), -1.0 / s};
    double thickness = fmin(DEPTH_RATIO, 1.0 / (2.0 * s));
    for (int iz = 0; iz < size; iz++)
        for (int iy = 0; iy < size; iy++)
            for (int ix = 0; ix < size; ix++) {
                double c[3] = {first[0] + (double)ix * step[0], first[1] + (double)iy * step[1],
                               first[2] + (double)iz * step[2]};
                scene_material m = gear_material(ix, iy, iz);
                if (sink->material(sink->ctx, &m)) return -1;
                double angle = SPD_PI * (double)((ix + iy + iz) % 2) / (double)TEETH;
                if (gear(sink, c, angle, OUTER_EDGE_RATIO * radius, (1.0 - EDGE_DIFF) * radius,
                         thickness))
                    return -1;
            }
    return 0;
}

/* Sink callback: append the material to the scene_builder ctx. */
static int add_material(void *ctx, const scene_material *m) {
    return scene_build_material(ctx, m) < 0 ? -1 : 0;
}

/* Sink callback: triangulate the polygon into the scene_builder ctx, as
 * the NFF reader does a `p` record (no vertex normals: the polygon's). */
static int add_polygon(void *ctx, const double (*v)[3], size_t n) {
    return scene_build_polygon(ctx, v, n);
}

/* Build the gears scene (gears.h). */
int scene_gears_build(scene_builder *b, int size) {
    scene_set_name(b->s, "gears");
    size_t n = scene_gears_triangles(size);
    /* View and lights from SPD's gears.c main(). */
    const scene_view view = {{-1.1f, -2.1f, 2.6f}, {0, 0, 0}, {0, 0, 1}, 45.0f, 1.0f, 512, 512};
    /* The last light is just behind the eye. */
    static const float lights[5][3] = {
        {2, 4, 4}, {-2, 4, 3}, {2, -2.5f, 2.5f}, {-1, -4, 2}, {-1.111f, -2.121f, 2.626f}};
    if (n == 0 || scene_build_spd_setting(b, &view, lights, 5) || scene_build_reserve(b, n))
        return -1;
    const scene_gears_sink sink = {b, add_material, add_polygon};
    if (scene_gears_polygons(size, &sink)) return -1;
    b->s->nobject_tris = b->s->ntris;
    return b->s->ntris == n ? 0 : -1;
}
