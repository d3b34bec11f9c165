/* spd_lib.c: SPD's rotation and `-t` sphere, as its newer generators use
 * them (spd_lib.h). */
#include "scenes/spd_lib.h"

#include <math.h>
#include <stddef.h>

/* See spd_lib.h: m[i][j] = a_i a_j (1 - cos) + delta_ij cos + eps_ijk a_k
 * sin, the diagonal kept as a_i^2 + (1 - a_i^2) cos, as SPD computes it. */
void scene_spd_axis_rotation(const double a[3], double angle, scene_mat3 m) {
    double c = cos(angle), s = sin(angle), omc = 1.0 - c;
    for (int i = 0; i < 3; i++) {
        m[i][i] = a[i] * a[i] + (1.0 - a[i] * a[i]) * c;
        int j = (i + 1) % 3, k = (i + 2) % 3; /* eps_ijk = +1, eps_ikj = -1 */
        m[i][j] = a[i] * a[j] * omc + a[k] * s;
        m[i][k] = a[i] * a[k] * omc - a[j] * s;
    }
}

/* See spd_lib.h. */
void scene_spd_row_times(const double v[3], const scene_mat3 m, double out[3]) {
    double r[3];
    for (int j = 0; j < 3; j++) r[j] = v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j];
    for (int j = 0; j < 3; j++) out[j] = r[j];
}

/* A quarter turn of p in the plane of two axes, (p_a, p_b) -> (-p_b, p_a),
 * plane k = 0: xy, 1: yz, 2: xz (lib_rotate_cube_face). Exact, so it may
 * be applied again and again. */
static void quarter_turn(double p[3], int k) {
    static const int plane[3][2] = {{0, 1}, {1, 2}, {0, 2}};
    int a = plane[k][0], b = plane[k][1];
    double t = p[a];
    p[a] = -p[b];
    p[b] = t;
}

/* See spd_lib.h. */
void scene_spd_sphere_init(scene_spd_sphere *t) {
    enum { RES = SCENE_SPD_SPHERE_RES };
    double g[RES + 1][RES + 1][3];
    for (int i = 0; i <= RES; i++)
        for (int j = 0; j <= RES; j++) {
            double ai = (M_PI / 4.0) * (2.0 * i / RES - 1.0);
            double aj = (M_PI / 4.0) * (2.0 * j / RES - 1.0);
            double x[3] = {cos(ai), 0, -sin(ai)}, y[3] = {0, cos(aj), sin(aj)};
            double *p = g[i][j];
            p[0] = x[1] * y[2] - x[2] * y[1];
            p[1] = x[2] * y[0] - x[0] * y[2];
            p[2] = x[0] * y[1] - x[1] * y[0];
            double len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            for (int d = 0; d < 3; d++) p[d] /= len;
        }
    size_t n = 0;
    for (int f = 0; f < 6; f++) {
        for (int i = 0; i <= RES; i++)
            for (int j = 0; j <= RES; j++) quarter_turn(g[i][j], (f + 2) % 3);
        for (int u = 0; u < RES; u++)
            for (int v = 0; v < RES; v++) {
                const double *c[6] = {g[u][v],         g[u][v + 1], g[u + 1][v + 1],
                                      g[u + 1][v + 1], g[u + 1][v], g[u][v]};
                for (int h = 0; h < 2; h++, n++)
                    for (int m = 0; m < 3; m++)
                        for (int d = 0; d < 3; d++) t->v[n][m][d] = c[3 * h + m][d];
            }
    }
}

/* See spd_lib.h. */
void scene_spd_sphere_write(const scene_spd_sphere *t, const double c[3], double r,
                            scene_tri *out) {
    for (size_t k = 0; k < SCENE_SPD_SPHERE_TRIS; k++)
        for (int m = 0; m < 3; m++)
            for (int d = 0; d < 3; d++) {
                double nv = t->v[k][m][d];
                out[k].p[m][d] = (float)(nv * r + c[d]);
                out[k].n[m][d] = (float)nv;
            }
}
