/* scene_build.c: growing a scene's arrays while it is generated or read. */
#include "scenes/scene_build.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes/polygon.h"

/* Zero s and attach it to a fresh builder bounded at max_tris triangles. */
void scene_build_init(scene_builder *b, scene *s, size_t max_tris) {
    memset(s, 0, sizeof *s);
    memset(b, 0, sizeof *b);
    b->s = s;
    b->max_tris = max_tris;
}

/* Grow *p (of *cap elements of size sz) to hold at least need elements,
 * doubling. Returns 0, or -1 without touching *p when allocation fails. */
static int grow(void **p, size_t *cap, size_t need, size_t sz) {
    if (need <= *cap) return 0;
    size_t ncap = *cap ? *cap : 16;
    while (ncap < need) {
        if (ncap > SIZE_MAX / 2 / sz) {
            ncap = need;
            break;
        }
        ncap *= 2;
    }
    if (ncap > SIZE_MAX / sz) return -1;
    void *q = realloc(*p, ncap * sz);
    if (!q) return -1;
    *p = q;
    *cap = ncap;
    return 0;
}

/* Room for n more triangles; fails past max_tris or when memory runs out. */
int scene_build_reserve(scene_builder *b, size_t n) {
    scene *s = b->s;
    if (n > b->max_tris || s->ntris > b->max_tris - n) return -1;
    void *p = s->tris;
    if (grow(&p, &b->tri_cap, s->ntris + n, sizeof *s->tris)) return -1;
    s->tris = p;
    return 0;
}

/* Append one triangle using the last material; NULL on failure. */
scene_tri *scene_build_tri(scene_builder *b) {
    scene *s = b->s;
    if (s->ntris == b->tri_cap && scene_build_reserve(b, 1)) return NULL;
    if (s->ntris >= b->max_tris) return NULL;
    scene_tri *t = &s->tris[s->ntris++];
    t->material = s->nmats ? (uint32_t)(s->nmats - 1) : 0;
    return t;
}

/* Append a material; its index, or -1 when memory runs out. */
long scene_build_material(scene_builder *b, const scene_material *m) {
    scene *s = b->s;
    void *p = s->mats;
    if (grow(&p, &b->mat_cap, s->nmats + 1, sizeof *s->mats)) return -1;
    s->mats = p;
    s->mats[s->nmats] = *m;
    return (long)s->nmats++;
}

/* Append a light; 0, or -1 when memory runs out. */
int scene_build_light(scene_builder *b, const float pos[3], const float color[3]) {
    scene *s = b->s;
    void *p = s->lights;
    if (grow(&p, &b->light_cap, s->nlights + 1, sizeof *s->lights)) return -1;
    s->lights = p;
    memcpy(s->lights[s->nlights].pos, pos, sizeof(float[3]));
    memcpy(s->lights[s->nlights].color, color, sizeof(float[3]));
    s->nlights++;
    return 0;
}

/* View, SPD's background and white lights (scene_build.h). */
int scene_build_spd_setting(scene_builder *b, const scene_view *view, const float (*pos)[3],
                            size_t n) {
    static const float spd_background[3] = {0.078f, 0.361f, 0.753f};
    static const float white[3] = {1, 1, 1};
    b->s->view = *view;
    memcpy(b->s->background, spd_background, sizeof spd_background);
    for (size_t i = 0; i < n; i++)
        if (scene_build_light(b, pos[i], white)) return -1;
    return 0;
}

/* Append a polygon, triangulated, with its own or its Newell normal on
 * every vertex (scene_build.h). */
int scene_build_polygon_normals(scene_builder *b, const double (*v)[3], const double (*vn)[3],
                                size_t n, char *why, size_t whylen) {
    if (why && whylen) why[0] = '\0';
    if (n < 3) return 0;
    double nrm[3];
    scene_polygon_newell(v, n, nrm);
    double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (len > 0 && isfinite(len)) {
        for (int d = 0; d < 3; d++) nrm[d] /= len;
    } else {
        nrm[0] = nrm[1] = 0;
        nrm[2] = 1;
    }
    /* Up to SCENE_POLYGON_STACK_VERTICES everything stays on the stack;
     * past it one block holds the triangles and the scratch (none past
     * SCENE_POLYGON_MAX_CONCAVE: only a convex polygon, cut without it,
     * is accepted there). */
    size_t stack_tri[SCENE_POLYGON_STACK_VERTICES - 2][3];
    size_t(*tri)[3] = stack_tri;
    void *block = NULL, *scratch = NULL;
    if (n > SCENE_POLYGON_STACK_VERTICES) {
        size_t tri_bytes = (n - 2) * sizeof *tri;
        size_t scratch_bytes = n <= SCENE_POLYGON_MAX_CONCAVE ? scene_polygon_scratch_bytes(n) : 0;
        if (n > SIZE_MAX / 64 || !(block = malloc(tri_bytes + scratch_bytes))) {
            if (why && whylen) snprintf(why, whylen, "out of memory");
            return -1;
        }
        tri = block;
        if (scratch_bytes) scratch = (char *)block + tri_bytes; /* tri_bytes: a multiple of 8 */
    }
    size_t k;
    int rc = 0;
    if (scene_polygon_triangulate(v, n, tri, &k, scratch, why, whylen)) rc = -2;
    else if (scene_build_reserve(b, k)) {
        if (why && whylen) snprintf(why, whylen, "out of memory");
        rc = -1;
    }
    for (size_t t = 0; rc == 0 && t < k; t++) {
        scene_tri *out = scene_build_tri(b);
        for (int m = 0; m < 3; m++) {
            const double *p = v[tri[t][m]], *q = vn ? vn[tri[t][m]] : nrm;
            for (int d = 0; d < 3; d++) {
                out->p[m][d] = (float)p[d];
                out->n[m][d] = (float)q[d];
            }
        }
    }
    free(block);
    return rc;
}

/* A polygon with its Newell normal; any failure is -1 (scene_build.h). */
int scene_build_polygon(scene_builder *b, const double (*v)[3], size_t n) {
    return scene_build_polygon_normals(b, v, NULL, n, NULL, 0) ? -1 : 0;
}

/* Free every array and zero the scene. */
void scene_build_abort(scene_builder *b) {
    scene_free(b->s);
    b->tri_cap = b->mat_cap = b->light_cap = 0;
}

/* Copy a name into the scene, truncated to its buffer. */
void scene_set_name(scene *s, const char *src) {
    size_t n = strlen(src);
    if (n >= sizeof s->name) n = sizeof s->name - 1;
    memcpy(s->name, src, n);
    s->name[n] = '\0';
}
