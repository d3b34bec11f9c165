/* rast.c: the pipeline: per-triangle fetch, Gouraud lighting of every
 * vertex (four-lane vectors), MVP transform, frustum codes, back-face
 * culling, clipping, fixed-point projection, edge and gradient set-up and
 * the scanline loop into a frame or through a region map (docs/render.md
 * has the conventions and the order).
 *
 * Everything after the float transform that decides a pixel is integer or
 * plain IEEE double arithmetic in a fixed order, and depends only on the
 * triangle and the full image size, never on the target: a rectangle, a
 * set of scanlines or a routed target gets exactly the full frame's pixels.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cglm/cglm.h>
#if defined(__SSE__)
#include <xmmintrin.h>
#elif defined(__aarch64__) && defined(__ARM_NEON)
#include <arm_neon.h>
#endif

#include "render/rast.h"

#define SUB    (1 << RAST_SUBPIXEL_BITS) /* fixed-point units a pixel    */
#define HALF   (SUB / 2)                 /* a pixel centre's offset      */
#define AFRAC  16                        /* fraction bits of attributes  */
#define SPEC_N 1024                      /* specular table intervals     */

/* Outcode bits: frustum planes, then the guard band. */
enum {
    OC_LEFT = 1,
    OC_RIGHT = 2,
    OC_BOTTOM = 4,
    OC_TOP = 8,
    OC_NEAR = 16,
    OC_FAR = 32,
    OC_GLEFT = 64,
    OC_GRIGHT = 128,
    OC_GBOTTOM = 256,
    OC_GTOP = 512,
    OC_FRUSTUM = 63,
    OC_CLIP = OC_NEAR | OC_FAR | 64 | 128 | 256 | 512
};
/* Per-triangle flags computed once in rast_prepare. */
enum { TF_FLIP = 1, TF_DEGENERATE = 2, TF_TWO_SIDED = 4 };

/* Four-lane vectors (GCC and clang vector extensions; see lighting). */
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));
typedef uint32_t v4u __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef int64_t v4l __attribute__((vector_size(32)));

/* Lane-wise square root, correctly rounded (as IEEE 754 requires of both
 * sqrtps / fsqrt and sqrtf), hence equal to sqrtf in every lane. */
static inline v4f v4_sqrt(v4f x) {
#if defined(__SSE__)
    return (v4f)_mm_sqrt_ps((__m128)x);
#elif defined(__aarch64__) && defined(__ARM_NEON)
    return (v4f)vsqrtq_f32((float32x4_t)x);
#else
    return (v4f){sqrtf(x[0]), sqrtf(x[1]), sqrtf(x[2]), sqrtf(x[3])};
#endif
}

/* x where mask m is set, +0 elsewhere. */
static inline v4f v4_and(v4i m, v4f x) { return (v4f)(m & (v4i)x); }

static inline v4f v4_splat(float x) { return (v4f){x, x, x, x}; }

/* bits where mask m is set, 0 elsewhere. */
static inline v4i v4_bits(v4i m, int32_t bits) { return m & (v4i){bits, bits, bits, bits}; }

static inline v4i v4i_splat(int32_t x) { return (v4i){x, x, x, x}; }
/* Lane-wise least and greatest (SSE2 has no pminsd). */
static inline v4i v4i_min(v4i a, v4i b) {
    const v4i m = a < b;
    return (a & m) | (b & ~m);
}
static inline v4i v4i_max(v4i a, v4i b) {
    const v4i m = a > b;
    return (a & m) | (b & ~m);
}

typedef struct rast_mat {
    float kdc[3]; /* Kd x colour               */
    float ks;
    bool spec;       /* Ks > 0: specular term on  */
    float *spec_tab; /* powf(i / SPEC_N, shine)   */
} rast_mat;

struct rast_ctx {
    const scene *s;
    int width, height;
    float mx[4], my[4], mw[4]; /* rows x, y, w of projection x view */
    v4f mvec[12];              /* the same, each entry in four lanes */
    float nearf, farf;         /* near, far as the outcodes see them */
    double near, far, dscale;  /* dscale = far / (far - near)      */
    float gbx, gby;            /* guard band half-extent, NDC units */
    double xs, ys;             /* NDC -> fixed point scale          */
    float eye[3];
    int nlights;
    v4f lvec[6 * RAST_MAX_LIGHTS]; /* per light: position x, y, z and
                                      colour / sqrt(number of lights)
                                      r, g, b, each in all four lanes */
    rast_mat *mats;
    uint8_t *tflags;
    rast_counts floor; /* what every triangle adds at least */
};

/* A vertex after clip-space transform (doubles from here on). */
typedef struct cvert {
    double x, y, w;
    float c[3];
} cvert;

/* A projected vertex: fixed-point position, depth, colour in 0..1. */
typedef struct svert {
    int32_t x, y;
    uint32_t z;
    float c[3];
} svert;

/* The part of the image a draw may produce: columns [x0, x1), rows
 * y0, y0 + ystep, ... < y1. */
typedef struct trect {
    int x0, x1, y0, y1, ystep;
} trect;

/* floor(v + 0.5) as int64 without a libm call (exact for |v| < 2^62). */
static inline int64_t fround(double v) {
    double t = v + 0.5;
    int64_t i = (int64_t)t;
    return i - ((double)i > t);
}

/* floor(a / b) and ceil(a / b) for b > 0. */
static inline int64_t floor_div(int64_t a, int64_t b) {
    int64_t q = a / b;
    return q - ((a % b) < 0);
}
/* ceil(a / b) for b > 0. */
static inline int64_t ceil_div(int64_t a, int64_t b) {
    int64_t q = a / b;
    return q + ((a % b) > 0);
}

/* v limited to [-lim, lim], so that fixed-point conversions stay in range. */
static inline double clampd(double v, double lim) { return v > lim ? lim : v < -lim ? -lim : v; }

/* Whether all three components are finite. */
static bool finite3(const float v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* Whether the scene can be drawn at width x height (both resolved): the
 * size, the view, the lights and every triangle's material. 0, or -1
 * with the reason in err. */
static int check_input(const scene *s, int width, int height, char *err, size_t errlen) {
    const scene_view *v = &s->view;
    if (width < 1 || height < 1 || width > RAST_MAX_SIDE || height > RAST_MAX_SIDE) {
        snprintf(err, errlen, "image size %d x %d: expected 1..%d on each side", width, height,
                 RAST_MAX_SIDE);
        return -1;
    }
    if (!finite3(v->from) || !finite3(v->at) || !finite3(v->up)) {
        snprintf(err, errlen, "view: from, at and up must be finite");
        return -1;
    }
    if (!(v->angle_deg > 0.0f && v->angle_deg < 180.0f)) {
        snprintf(err, errlen, "view: angle %g: expected 0 < angle < 180 degrees",
                 (double)v->angle_deg);
        return -1;
    }
    if (!(v->hither > 0.0f) || !isfinite(v->hither)) {
        snprintf(err, errlen, "view: hither %g: expected a positive distance", (double)v->hither);
        return -1;
    }
    float dir[3] = {v->at[0] - v->from[0], v->at[1] - v->from[1], v->at[2] - v->from[2]};
    float dl = sqrtf(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    float ul = sqrtf(v->up[0] * v->up[0] + v->up[1] * v->up[1] + v->up[2] * v->up[2]);
    float cr[3] = {dir[1] * v->up[2] - dir[2] * v->up[1], dir[2] * v->up[0] - dir[0] * v->up[2],
                   dir[0] * v->up[1] - dir[1] * v->up[0]};
    float cl = sqrtf(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    if (!(dl > 0.0f) || !(ul > 0.0f) || !(cl > 1e-6f * dl * ul)) {
        snprintf(err, errlen, "view: %s",
                 !(dl > 0.0f)   ? "from and at coincide"
                 : !(ul > 0.0f) ? "up is the zero vector"
                                : "up is parallel to the line of sight");
        return -1;
    }
    if (s->nlights > RAST_MAX_LIGHTS) {
        snprintf(err, errlen, "%zu lights: at most %d are supported", s->nlights, RAST_MAX_LIGHTS);
        return -1;
    }
    for (size_t i = 0; i < s->ntris; i++)
        if (s->tris[i].material >= s->nmats) {
            snprintf(err, errlen, "triangle %zu: material %u of %zu", i, s->tris[i].material,
                     s->nmats);
            return -1;
        }
    return 0;
}

/* The near and far planes, the projection x view matrix (as rows and as
 * four-lane vectors), the guard band and the fixed-point scale. The far
 * plane: 1000 (as the reference pictures) or twice the farthest vertex
 * from the eye, whichever is larger, so nothing in front of the camera is
 * lost to it. */
static void set_projection(rast_ctx *c, const scene *s) {
    const scene_view *v = &s->view;
    double far = 1000.0, maxd2 = 0.0;
    for (size_t i = 0; i < s->ntris; i++)
        for (int k = 0; k < 3; k++) {
            double dx = (double)s->tris[i].p[k][0] - v->from[0];
            double dy = (double)s->tris[i].p[k][1] - v->from[1];
            double dz = (double)s->tris[i].p[k][2] - v->from[2];
            double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 > maxd2) maxd2 = d2;
        }
    if (2.0 * sqrt(maxd2) > far) far = 2.0 * sqrt(maxd2);
    if (far < 2.0 * v->hither) far = 2.0 * v->hither;
    c->near = v->hither;
    c->far = (double)(float)far;
    c->dscale = c->far / (c->far - c->near);

    mat4 view, proj, mvp;
    vec3 eye = {v->from[0], v->from[1], v->from[2]};
    vec3 at = {v->at[0], v->at[1], v->at[2]};
    vec3 up = {v->up[0], v->up[1], v->up[2]};
    glm_lookat(eye, at, up, view);
    glm_perspective(glm_rad(v->angle_deg), (float)c->width / (float)c->height, v->hither,
                    (float)c->far, proj);
    glm_mat4_mul(proj, view, mvp);
    for (int i = 0; i < 4; i++) { /* cglm is column-major: m[col][row] */
        c->mx[i] = mvp[i][0];
        c->my[i] = mvp[i][1];
        c->mw[i] = mvp[i][3];
    }
    for (int i = 0; i < 4; i++) {
        c->mvec[i] = v4_splat(c->mx[i]);
        c->mvec[4 + i] = v4_splat(c->my[i]);
        c->mvec[8 + i] = v4_splat(c->mw[i]);
    }
    c->nearf = (float)c->near;
    c->farf = (float)c->far;
    c->gbx = 1.0f + 2.0f * RAST_GUARD_BAND / (float)c->width;
    c->gby = 1.0f + 2.0f * RAST_GUARD_BAND / (float)c->height;
    c->xs = (double)c->width * (SUB / 2);
    c->ys = (double)c->height * (SUB / 2);
}

/* The lights in four lanes, each colour scaled by 1 / sqrt(lights); the
 * materials with their diffuse colour and specular table. 0, or -1 out of
 * memory. */
static int set_shading(rast_ctx *c, const scene *s) {
    c->nlights = (int)s->nlights;
    float li = s->nlights ? 1.0f / sqrtf((float)s->nlights) : 0.0f;
    for (int l = 0; l < c->nlights; l++)
        for (int k = 0; k < 3; k++) {
            c->lvec[6 * l + k] = v4_splat(s->lights[l].pos[k]);
            c->lvec[6 * l + 3 + k] = v4_splat(s->lights[l].color[k] * li);
        }
    c->mats = calloc(s->nmats ? s->nmats : 1, sizeof *c->mats);
    if (!c->mats) return -1;
    for (size_t m = 0; m < s->nmats; m++) {
        const scene_material *sm = &s->mats[m];
        rast_mat *rm = &c->mats[m];
        for (int k = 0; k < 3; k++) rm->kdc[k] = sm->kd * sm->color[k];
        rm->ks = sm->ks;
        rm->spec = sm->ks > 0.0f && c->nlights > 0;
        if (rm->spec) {
            rm->spec_tab = malloc((SPEC_N + 2) * sizeof *rm->spec_tab);
            if (!rm->spec_tab) return -1;
            for (int i = 0; i <= SPEC_N + 1; i++)
                rm->spec_tab[i] = powf((float)(i > SPEC_N ? SPEC_N : i) / SPEC_N, sm->shine);
        }
    }
    return 0;
}

/* Every triangle's flags (which side faces, degenerate, two-sided), and
 * the counts rast_draw adds for any triangle before its fate is known.
 * The front of a triangle is the side its vertex normals point to,
 * whatever its winding (SPD's cones are wound against them). 0, or -1
 * out of memory. */
static int set_facing(rast_ctx *c, const scene *s) {
    c->tflags = malloc(s->ntris ? s->ntris : 1);
    if (!c->tflags) return -1;
    bool any_degenerate = false;
    for (size_t i = 0; i < s->ntris; i++) {
        const scene_tri *t = &s->tris[i];
        float e1[3], e2[3], ng[3], ns[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = t->p[1][k] - t->p[0][k];
            e2[k] = t->p[2][k] - t->p[0][k];
            ns[k] = t->n[0][k] + t->n[1][k] + t->n[2][k];
        }
        ng[0] = e1[1] * e2[2] - e1[2] * e2[1];
        ng[1] = e1[2] * e2[0] - e1[0] * e2[2];
        ng[2] = e1[0] * e2[1] - e1[1] * e2[0];
        float len = sqrtf(ng[0] * ng[0] + ng[1] * ng[1] + ng[2] * ng[2]);
        uint8_t fl = s->mats[t->material].two_sided ? TF_TWO_SIDED : 0;
        if (ng[0] * ns[0] + ng[1] * ns[1] + ng[2] * ns[2] < 0.0f) fl |= TF_FLIP;
        if (!(len > 0.0f) || !isfinite(len)) fl |= TF_DEGENERATE;
        c->tflags[i] = fl;
        any_degenerate |= (fl & TF_DEGENERATE) != 0;
    }
    /* fetched; unless degenerate, transformed (lighting waits for the
     * facing test, so a triangle may be culled unlit: see rast_draw) */
    c->floor.tris_in = 1;
    if (!any_degenerate && s->ntris) c->floor.verts_transformed = 3;
    return 0;
}

/* Prepare a context (see rast.h). */
rast_ctx *rast_prepare(const scene *s, int width, int height, char *err, size_t errlen) {
    if (width == 0 && height == 0) {
        width = s->view.width;
        height = s->view.height;
    }
    if (check_input(s, width, height, err, errlen)) return NULL;
    /* aligned for the vectors it holds */
    rast_ctx *c = aligned_alloc(_Alignof(rast_ctx), sizeof *c);
    if (c) {
        memset(c, 0, sizeof *c);
        c->s = s;
        c->width = width;
        c->height = height;
        memcpy(c->eye, s->view.from, sizeof c->eye);
        set_projection(c, s);
    }
    if (!c || set_shading(c, s) || set_facing(c, s)) {
        snprintf(err, errlen, "out of memory preparing the renderer");
        rast_ctx_free(c);
        return NULL;
    }
    return c;
}

/* Release a context (safe on NULL). */
void rast_ctx_free(rast_ctx *c) {
    if (!c) return;
    if (c->mats)
        for (size_t m = 0; m < c->s->nmats; m++) free(c->mats[m].spec_tab);
    free(c->mats);
    free(c->tflags);
    free(c);
}

/* See rast.h: the facing flags of rast_prepare. */
size_t rast_ctx_heap_bytes(const scene *s) { return s->ntris ? s->ntris : 1; }

int rast_ctx_width(const rast_ctx *c) { return c->width; }
int rast_ctx_height(const rast_ctx *c) { return c->height; }
double rast_ctx_far(const rast_ctx *c) { return c->far; }

/* ------------------------------------------------------------ lighting
 *
 * Four-lane float vectors. The lanes are
 * the three vertices of a triangle (the fourth repeats vertex 0 and is
 * ignored), so each lane runs exactly the scalar computation, light after
 * light in the scene's order: every lane's sums are rounded in the same
 * order as a scalar loop would round them, whatever the number of lights.
 * Only lane-wise IEEE + - * / and a correctly rounded square root are used
 * (no reassociation, no contraction: -ffp-contract=off), so every build
 * computes the same bits.
 */

/* x > 1 ? 1 : x < 0 ? 0 : x, lane-wise (NaN and -0 kept, as the scalar
 * expression keeps them). */
static inline v4f v4_clamp01(v4f x) {
    const v4f one = v4_splat(1.0f);
    const v4i big = x > one, neg = x < v4_splat(0.0f);
    return (v4f)((big & (v4i)one) | (~big & ~neg & (v4i)x));
}

/* 1 / sqrt(q) where q > 0, else 0 (the scalar code's guard). */
static inline v4f v4_inv_len(v4f q) {
    v4f one = v4_splat(1.0f);
    return v4_and(q > v4_splat(0.0f), one / v4_sqrt(q));
}

/* Specular power by table, lane-wise: linear interpolation of
 * powf(x, shine) at x in [0, 1] (the scalar spec_pow of every lane). */
static inline v4f v4_spec_pow(const rast_mat *m, v4f x) {
    v4f t = x * v4_splat((float)SPEC_N);
    v4i i = __builtin_convertvector(t, v4i); /* truncation, as (int) */
    v4i top = (v4i){SPEC_N - 1, SPEC_N - 1, SPEC_N - 1, SPEC_N - 1};
    v4i over = i >= top;
    i = (over & top) | (~over & i);
    v4f f = t - __builtin_convertvector(i, v4f);
    const float *tab = m->spec_tab;
    v4f a = {tab[i[0]], tab[i[1]], tab[i[2]], tab[i[3]]};
    v4f b = {tab[i[0] + 1], tab[i[1] + 1], tab[i[2] + 1], tab[i[3] + 1]};
    return a + f * (b - a);
}

/* Light the three vertices of triangle t from the side `sign` (+1: the
 * side the normals point to, -1: the other): Kd colour times the sum over
 * lights with N.L > 0 of I (N.L), plus Ks times the sum over those with
 * also R.V > 0 of I (R.V)^shine, clamped to 0..1. A light a lane skips
 * adds +0 to that lane's sums; x + (+0) == x for every x but -0, and a sum
 * that starts at +0 is never -0 (rounding to nearest, x + y is -0 only when
 * both are), so the sums are bit for bit those of a loop that skips it. */
static inline void light_tri(const rast_ctx *c, const scene_tri *t, float sign, v4f px, v4f py,
                             v4f pz, float out[3][3]) {
    const rast_mat *m = &c->mats[t->material];
    const float(*n)[3] = t->n;
    const v4f sg = v4_splat(sign);
    const v4f nx = sg * (v4f){n[0][0], n[1][0], n[2][0], n[0][0]};
    const v4f ny = sg * (v4f){n[0][1], n[1][1], n[2][1], n[0][1]};
    const v4f nz = sg * (v4f){n[0][2], n[1][2], n[2][2], n[0][2]};
    const v4f zero = v4_splat(0.0f);
    v4f vx = zero, vy = zero, vz = zero;
    if (m->spec) {
        vx = v4_splat(c->eye[0]) - px;
        vy = v4_splat(c->eye[1]) - py;
        vz = v4_splat(c->eye[2]) - pz;
        v4f inv = v4_inv_len(vx * vx + vy * vy + vz * vz);
        vx *= inv;
        vy *= inv;
        vz *= inv;
    }
    v4f d0 = zero, d1 = zero, d2 = zero, s0 = zero, s1 = zero, s2 = zero;
    for (int l = 0; l < c->nlights; l++) {
        const v4f *lv = c->lvec + 6 * l; /* x, y, z, r, g, b splatted */
        const v4f lx = lv[0] - px, ly = lv[1] - py, lz = lv[2] - pz;
        const v4f inv = v4_inv_len(lx * lx + ly * ly + lz * lz);
        const v4f ndl = (nx * lx + ny * ly + nz * lz) * inv;
        const v4i lit = ndl > zero; /* false for NaN, as !(ndl > 0) */
        const v4f r = lv[3], g = lv[4], b = lv[5];
        d0 += v4_and(lit, ndl * r);
        d1 += v4_and(lit, ndl * g);
        d2 += v4_and(lit, ndl * b);
        if (m->spec) {
            /* R = 2 (N.L) N - L; the term is (R.V)^shine. */
            const v4f t2 = v4_splat(2.0f) * ndl;
            const v4f rv =
                (t2 * nx - lx * inv) * vx + (t2 * ny - ly * inv) * vy + (t2 * nz - lz * inv) * vz;
            const v4i on = lit & (rv > zero);
            /* min(rv, 1) where on (rv > 0 there), 0 elsewhere (keeps the
             * table index in range) */
            const v4f x = v4_and(on, v4_clamp01(rv));
            const v4f sp = v4_spec_pow(m, x);
            s0 += v4_and(on, sp * r);
            s1 += v4_and(on, sp * g);
            s2 += v4_and(on, sp * b);
        }
    }
    const v4f ks = v4_splat(m->ks);
    const v4f col[3] = {v4_clamp01(v4_splat(m->kdc[0]) * d0 + ks * s0),
                        v4_clamp01(v4_splat(m->kdc[1]) * d1 + ks * s1),
                        v4_clamp01(v4_splat(m->kdc[2]) * d2 + ks * s2)};
    for (int v = 0; v < 3; v++)
        for (int k = 0; k < 3; k++) out[v][k] = col[k][v];
}

/* The positions of a triangle's vertices, one vertex a lane (the fourth
 * lane repeats vertex 0). */
static inline void load_pos(const scene_tri *t, v4f *px, v4f *py, v4f *pz) {
    const float(*p)[3] = t->p;
    *px = (v4f){p[0][0], p[1][0], p[2][0], p[0][0]};
    *py = (v4f){p[0][1], p[1][1], p[2][1], p[0][1]};
    *pz = (v4f){p[0][2], p[1][2], p[2][2], p[0][2]};
}

/* The clip-space x, y and w of a triangle's vertices (one a lane, as
 * load_pos gives them): the one transform rast_draw and the pixel bounds
 * both use, so that both see the same floats. */
static inline void to_clip(const rast_ctx *c, v4f px, v4f py, v4f pz, v4f *X, v4f *Y, v4f *W) {
    *X = c->mvec[0] * px + c->mvec[1] * py + c->mvec[2] * pz + c->mvec[3];
    *Y = c->mvec[4] * px + c->mvec[5] * py + c->mvec[6] * pz + c->mvec[7];
    *W = c->mvec[8] * px + c->mvec[9] * py + c->mvec[10] * pz + c->mvec[11];
}

/* The colours rast_draw gives the vertices of triangle tri (see rast.h). */
int rast_light_tri(const rast_ctx *c, size_t tri, bool back, float rgb[3][3]) {
    if (tri >= c->s->ntris) return -1;
    v4f px, py, pz;
    load_pos(&c->s->tris[tri], &px, &py, &pz);
    light_tri(c, &c->s->tris[tri], back ? -1.0f : 1.0f, px, py, pz, rgb);
    return 0;
}

/* Fixed-point screen position of a clip-space vertex with w >= near (the
 * same function for clipped and unclipped vertices); 1 / w goes to *inv. */
static inline void project_xy(const rast_ctx *c, double x, double y, double w, svert *o,
                              double *inv) {
    double iw = 1.0 / w;
    o->x = (int32_t)fround((x * iw + 1.0) * c->xs);
    o->y = (int32_t)fround((1.0 - y * iw) * c->ys);
    *inv = iw;
}

/* Window depth far / (far - near) (1 - near / w) as a uint32 fixed-point
 * value (0: near plane, 2^32 - 1: far plane), from inv = 1 / w. */
static inline uint32_t depth_of(const rast_ctx *c, double inv) {
    double d = c->dscale * (1.0 - c->near * inv);
    int64_t z = fround(d * 4294967295.0);
    return (uint32_t)(z < 0 ? 0 : z > 0xffffffffll ? 0xffffffffll : z);
}

/* Position and depth of a clip-space vertex with w >= near. */
static inline void project(const rast_ctx *c, double x, double y, double w, svert *o) {
    double inv;
    project_xy(c, x, y, w, o, &inv);
    o->z = depth_of(c, inv);
}

/* Fixed-point positions and 1 / w of vertices that need no clipping
 * (w >= near, inside the guard band, so every coordinate fits an int32
 * with room to spare), one a lane: project_xy lane-wise, the same double
 * operations, so a vertex gets the same position here and as the
 * unclipped vertex of a clipped triangle. A lane whose vertex does need
 * clipping gets meaningless values, never used. */
static inline void project4(const rast_ctx *c, v4f x, v4f y, v4f w, v4i *ox, v4i *oy, v4d *oiw) {
    const v4d one = {1.0, 1.0, 1.0, 1.0}, half = {0.5, 0.5, 0.5, 0.5};
    const v4d xs = {c->xs, c->xs, c->xs, c->xs}, ys = {c->ys, c->ys, c->ys, c->ys};
    const v4d iw = one / __builtin_convertvector(w, v4d);
    const v4d tx = (__builtin_convertvector(x, v4d) * iw + one) * xs + half;
    const v4d ty = (one - __builtin_convertvector(y, v4d) * iw) * ys + half;
    /* fround: floor(t) = trunc(t) - (t < trunc(t)). t - trunc(t) is exact
     * (Sterbenz), +0 when t is whole, and its sign survives the rounding
     * to float (a tiny negative becomes -0): the sign bit says t < trunc. */
    v4i ix = __builtin_convertvector(tx, v4i), iy = __builtin_convertvector(ty, v4i);
    const v4d fx = tx - __builtin_convertvector(ix, v4d);
    const v4d fy = ty - __builtin_convertvector(iy, v4d);
    *ox = ix + ((v4i) __builtin_convertvector(fx, v4f) >> 31);
    *oy = iy + ((v4i) __builtin_convertvector(fy, v4f) >> 31);
    *oiw = iw;
}

/* The pixel centres [*bx0, *bx1) x [*by0, *by1) of the target inside the
 * fixed-point box [xmin, xmax] x [ymin, ymax]; false when there is none. */
static inline bool box_of(int32_t xmin, int32_t xmax, int32_t ymin, int32_t ymax, const trect *r,
                          int *bx0, int *bx1, int *by0, int *by1) {
    /* pixel p's centre is p * SUB + HALF */
    int x0 = (int)ceil_div(xmin - HALF, SUB), x1 = (int)floor_div(xmax - HALF, SUB) + 1;
    int y0 = (int)ceil_div(ymin - HALF, SUB), y1 = (int)floor_div(ymax - HALF, SUB) + 1;
    if (x0 < r->x0) x0 = r->x0;
    if (x1 > r->x1) x1 = r->x1;
    if (y0 < r->y0) y0 = r->y0;
    if (y1 > r->y1) y1 = r->y1;
    if (r->ystep > 1) { /* first held row at or after y0 */
        int m = (y0 - r->y0) % r->ystep;
        if (m) y0 += r->ystep - m;
    }
    *bx0 = x0;
    *bx1 = x1;
    *by0 = y0;
    *by1 = y1;
    return x0 < x1 && y0 < y1;
}

/* The least and the greatest of three. */
static inline int32_t min3(int32_t a, int32_t b, int32_t c) {
    int32_t m = a < b ? a : b;
    return m < c ? m : c;
}
static inline int32_t max3(int32_t a, int32_t b, int32_t c) {
    int32_t m = a > b ? a : b;
    return m > c ? m : c;
}

/* Sample-centre bounding box of a triangle, cut to the target; false
 * when it holds no pixel centre. */
static inline bool sample_box(const svert v[3], const trect *r, int *bx0, int *bx1, int *by0,
                              int *by1) {
    return box_of(min3(v[0].x, v[1].x, v[2].x), max3(v[0].x, v[1].x, v[2].x),
                  min3(v[0].y, v[1].y, v[2].y), max3(v[0].y, v[1].y, v[2].y), r, bx0, bx1, by0,
                  by1);
}

/* Interpolation state of one triangle: values at the reference pixel
 * centre (pxr, pyr) and steps per pixel, fixed point with AFRAC bits. */
typedef struct interp {
    int64_t ref[4], gx[4], gy[4]; /* z, r, g, b */
    int pxr, pyr;
    int64_t zlo, zhi;
} interp;

/* Gradients of depth and colour on the oriented triangle (area2 > 0). */
static void setup_interp(const svert v[3], int64_t area2, interp *ip) {
    int64_t dx1 = v[1].x - v[0].x, dy1 = v[1].y - v[0].y;
    int64_t dx2 = v[2].x - v[0].x, dy2 = v[2].y - v[0].y;
    double da = (double)area2;
    ip->pxr = (int)floor_div(v[0].x, SUB);
    ip->pyr = (int)floor_div(v[0].y, SUB);
    double ox = (double)((int64_t)ip->pxr * SUB + HALF - v[0].x);
    double oy = (double)((int64_t)ip->pyr * SUB + HALF - v[0].y);
    double a[3][4];
    for (int k = 0; k < 3; k++) {
        a[k][0] = (double)v[k].z * (double)(1 << AFRAC);
        for (int j = 0; j < 3; j++)
            a[k][j + 1] = (double)v[k].c[j] * (255.0 * (1 << AFRAC)) + (1 << (AFRAC - 1));
    }
    for (int j = 0; j < 4; j++) {
        double d1 = a[1][j] - a[0][j], d2 = a[2][j] - a[0][j];
        double gx = (d1 * (double)dy2 - d2 * (double)dy1) / da;
        double gy = (d2 * (double)dx1 - d1 * (double)dx2) / da;
        double ref = a[0][j] + gx * ox + gy * oy;
        ip->gx[j] = fround(clampd(gx * SUB, 0x1p44));
        ip->gy[j] = fround(clampd(gy * SUB, 0x1p44));
        ip->ref[j] = fround(clampd(ref, 0x1p50));
    }
    uint32_t zlo = v[0].z, zhi = v[0].z;
    for (int k = 1; k < 3; k++) {
        if (v[k].z < zlo) zlo = v[k].z;
        if (v[k].z > zhi) zhi = v[k].z;
    }
    ip->zlo = (int64_t)zlo << AFRAC;
    ip->zhi = ((int64_t)zhi << AFRAC) | ((1 << AFRAC) - 1);
}

#define CMAX ((255ll << AFRAC) | ((1 << AFRAC) - 1))
/* An interpolated colour channel (AFRAC fraction bits) clamped to 0..255. */
static inline uint32_t chan(int64_t v) {
    v = v < 0 ? 0 : v > CMAX ? CMAX : v;
    return (uint32_t)(v >> AFRAC);
}

/* Z-test the pixels [xa, xb) of one row into key/colour rows kb/cb
 * (indexed by image column); returns how many were written. */
static inline uint64_t span_ztest(uint64_t *kb, uint32_t *cb, int xa, int xb, const int64_t a0[4],
                                  const interp *ip, uint32_t tri) {
    int64_t z = a0[0], r = a0[1], g = a0[2], b = a0[3];
    const int64_t gz = ip->gx[0], gr = ip->gx[1], gg = ip->gx[2], gb = ip->gx[3];
    const int64_t zlo = ip->zlo, zhi = ip->zhi;
    uint64_t w = 0;
    for (int x = xa; x < xb; x++) {
        int64_t zc = z < zlo ? zlo : z > zhi ? zhi : z;
        uint64_t key = ((uint64_t)zc >> AFRAC) << 32 | tri;
        if (key < kb[x]) {
            kb[x] = key;
            cb[x] = chan(r) | chan(g) << 8 | chan(b) << 16 | 0xff000000u;
            w++;
        }
        z += gz;
        r += gr;
        g += gg;
        b += gb;
    }
    return w;
}

/* Append the pixels [xa, xb) of row y to buf, without Z-test. */
static inline int span_append(rast_pixbuf *buf, int y, int xa, int xb, const int64_t a0[4],
                              const interp *ip, uint32_t tri) {
    if (rast_pixbuf_reserve(buf, (size_t)(xb - xa))) return -1;
    rast_pixel *p = buf->px + buf->n;
    int64_t z = a0[0], r = a0[1], g = a0[2], b = a0[3];
    for (int x = xa; x < xb; x++, p++) {
        int64_t zc = z < ip->zlo ? ip->zlo : z > ip->zhi ? ip->zhi : z;
        p->x = (uint16_t)x;
        p->y = (uint16_t)y;
        p->key = ((uint64_t)zc >> AFRAC) << 32 | tri;
        p->color = chan(r) | chan(g) << 8 | chan(b) << 16 | 0xff000000u;
        z += ip->gx[0];
        r += ip->gx[1];
        g += ip->gx[2];
        b += ip->gx[3];
    }
    buf->n += (size_t)(xb - xa);
    return 0;
}

/* Attribute values at pixel (x, y) from the row values at column pxr. */
static inline void attrs_at(const int64_t row[4], const interp *ip, int x, int64_t out[4]) {
    int64_t dx = x - ip->pxr;
    for (int j = 0; j < 4; j++) out[j] = row[j] + dx * ip->gx[j];
}

/* One edge a -> b of the oriented triangle, for the scanline bounds. */
typedef struct edge {
    int64_t a, b, c; /* E(PX, PY) = a PX + b PY + c, inside > 0 */
    int kind;        /* 1 lower bound (left), -1 upper (right), 0 flat */
    bool top;        /* flat edge: inclusive (top edge)        */
} edge;

/* Edge a -> b of an oriented (area2 > 0, y down) triangle, with the
 * top-left rule: left edges (E grows with x) and top edges are inclusive. */
static inline void edge_setup(const svert *va, const svert *vb, edge *e) {
    e->a = (int64_t)va->y - vb->y;
    e->b = (int64_t)vb->x - va->x;
    e->c = -e->a * va->x - e->b * va->y;
    e->kind = e->a > 0 ? 1 : e->a < 0 ? -1 : 0;
    e->top = e->b > 0;
}

/* What an unclipped triangle still needs before its first span: its
 * colours (lit from side `sign`) and its vertices' depth from 1 / w, in
 * the order of the oriented vertices (swapped: 1 and 2 exchanged). The
 * host computes them only for a triangle that produces a span; the counts
 * are those of the modelled order all the same (docs/render.md, "Order of
 * the stages"). */
typedef struct finish_job {
    const rast_ctx *c;
    const scene_tri *st;
    float sign;
    v4f px, py, pz;
    double inv[3];
    bool swapped;
} finish_job;

static inline void light_tri(const rast_ctx *c, const scene_tri *t, float sign, v4f px, v4f py,
                             v4f pz, float out[3][3]);
static inline uint32_t depth_of(const rast_ctx *c, double inv);

/* Colours and depths of the oriented vertices v from job j. */
static void finish_vertices(const finish_job *j, svert v[3]) {
    float col[3][3];
    light_tri(j->c, j->st, j->sign, j->px, j->py, j->pz, col);
    const int o1 = j->swapped ? 2 : 1, o2 = j->swapped ? 1 : 2;
    v[0].z = depth_of(j->c, j->inv[0]);
    v[1].z = depth_of(j->c, j->inv[o1]);
    v[2].z = depth_of(j->c, j->inv[o2]);
    memcpy(v[0].c, col[0], sizeof v[0].c);
    memcpy(v[1].c, col[o1], sizeof v[1].c);
    memcpy(v[2].c, col[o2], sizeof v[2].c);
}

/* Boxes at most this many pixels wide find a row's span by testing its
 * pixel centres; wider ones divide (the same span either way). */
#define NARROW 8

/* The span [*xl, *xr) of row centre py (fixed point) inside the three
 * edges and the columns [bx0, bx1); false when it is empty. Each edge
 * bounds the row on one side: a PX + c >= 0 for a left edge (a > 0),
 * a PX + c > 0 for a right one (a < 0), a flat edge takes or leaves the
 * whole row. A narrow box tests the centres from its ends inwards (a
 * 64-bit division costs tens of cycles; the teapot's boxes are one to
 * three pixels wide); the bound is the same as the division's, the first
 * centre inside, or the box's end. */
static inline bool row_span(const edge e[3], int64_t py, int64_t bx0, int64_t bx1, int64_t *xl,
                            int64_t *xr) {
    int64_t lo = bx0, hi = bx1;
    const bool narrow = bx1 - bx0 <= NARROW;
    for (int k = 0; k < 3; k++) {
        const int64_t a = e[k].a, c = e[k].b * py + e[k].c; /* E = a PX + c */
        if (e[k].kind > 0) {
            if (narrow) {
                while (lo < hi && a * (lo * SUB + HALF) + c < 0) lo++;
            } else {
                int64_t b = ceil_div(-(a * HALF + c), a * SUB);
                if (b > lo) lo = b;
            }
        } else if (e[k].kind < 0) {
            if (narrow) {
                while (hi > lo && a * ((hi - 1) * SUB + HALF) + c <= 0) hi--;
            } else {
                int64_t b = ceil_div(c + a * HALF, -a * SUB);
                if (b < hi) hi = b;
            }
        } else if (!(c > 0 || (c == 0 && e[k].top))) {
            return false;
        }
    }
    *xl = lo;
    *xr = hi;
    return lo < hi;
}

/* Set up and scan-convert an oriented triangle (area2 > 0) whose sample
 * box in the target is [bx0, bx1) x [by0, by1). With a job, the vertices'
 * colours and depths are computed by it at the first span and written
 * into v (a triangle with no span needs neither), else they are set in v
 * already; v is the caller's, used in place (a copy here cost the teapot
 * 5%: its records were just written field by field, and a wider load of
 * them waits for the stores). Returns the number of spans produced, or -1
 * when a buffer could not grow. */
static int64_t raster(svert v[3], int64_t area2, uint32_t tri, const rast_target *t,
                      const trect *tr, int bx0, int bx1, int by0, int by1, rast_counts *cnt,
                      const finish_job *job) {
    interp ip;
    bool ready = false; /* ip set up */
    edge e[3];
    edge_setup(&v[0], &v[1], &e[0]);
    edge_setup(&v[1], &v[2], &e[1]);
    edge_setup(&v[2], &v[0], &e[2]);
    rast_frame *f = t->frame;
    const rast_regions *reg = t->regions;
    int64_t spans = 0;
    for (int y = by0; y < by1; y += tr->ystep) {
        int64_t py = (int64_t)y * SUB + HALF;
        int64_t xl, xr;
        if (!row_span(e, py, bx0, bx1, &xl, &xr)) continue;
        if (!ready) {
            if (job) finish_vertices(job, v);
            setup_interp(v, area2, &ip);
            ready = true;
        }
        int64_t row[4];
        int64_t dy = y - ip.pyr;
        for (int j = 0; j < 4; j++) row[j] = ip.ref[j] + dy * ip.gy[j];
        int64_t a0[4];
        if (!reg) {
            size_t r = (size_t)f->rowidx[y] * f->stride - f->x0;
            attrs_at(row, &ip, (int)xl, a0);
            cnt->pix_written +=
                span_ztest(f->key + r, f->color + r, (int)xl, (int)xr, a0, &ip, tri);
            cnt->pix_tested += (uint64_t)(xr - xl);
            spans++;
            continue;
        }
        /* routed: cut the span at the region map's column boundaries */
        const int32_t *own = reg->owner + (size_t)y * reg->ncols;
        int x = (int)xl;
        while (x < xr) {
            int j = reg->colblock[x];
            int xe = reg->xcut[j + 1] < xr ? reg->xcut[j + 1] : (int)xr;
            int o = own[j];
            attrs_at(row, &ip, x, a0);
            spans++;
            if (o == t->self) {
                if (f && f->rowidx[y] >= 0) {
                    int xa = x > f->x0 ? x : f->x0, xb = xe < f->x1 ? xe : f->x1;
                    if (xa < xb) {
                        size_t r = (size_t)f->rowidx[y] * f->stride - f->x0;
                        if (xa != x) attrs_at(row, &ip, xa, a0);
                        cnt->pix_written +=
                            span_ztest(f->key + r, f->color + r, xa, xb, a0, &ip, tri);
                        cnt->pix_tested += (uint64_t)(xb - xa);
                    }
                }
            } else {
                if (span_append(&t->bufs[o], y, x, xe, a0, &ip, tri)) return -1;
                cnt->pix_appended += (uint64_t)(xe - x);
            }
            x = xe;
        }
    }
    return spans;
}

/* Intersection of edge (in, out) with a plane: always interpolated from
 * the inside vertex, so both triangles sharing the edge get the same point. */
static void clip_lerp(const cvert *in, const cvert *out, double din, double dout, cvert *o) {
    double s = din / (din - dout);
    o->x = in->x + s * (out->x - in->x);
    o->y = in->y + s * (out->y - in->y);
    o->w = in->w + s * (out->w - in->w);
    for (int k = 0; k < 3; k++)
        o->c[k] = (float)((double)in->c[k] + s * ((double)out->c[k] - (double)in->c[k]));
}

/* Signed distance of v to clip plane p (inside >= 0). */
static double plane_dist(const rast_ctx *c, int p, const cvert *v) {
    switch (p) {
    case 0: return v->w - c->near;
    case 1: return c->far - v->w;
    case 2: return v->x + (double)c->gbx * v->w;
    case 3: return (double)c->gbx * v->w - v->x;
    case 4: return v->y + (double)c->gby * v->w;
    default: return (double)c->gby * v->w - v->y;
    }
}

/* Sutherland-Hodgman against the planes whose codes are in `codes`
 * (near first, so later planes see w > 0). Returns the vertex count. */
static int clip_poly(const rast_ctx *c, int codes, cvert *poly, int n) {
    static const int bit[6] = {OC_NEAR, OC_FAR, OC_GLEFT, OC_GRIGHT, OC_GBOTTOM, OC_GTOP};
    cvert tmp[12];
    for (int p = 0; p < 6 && n >= 3; p++) {
        if (!(codes & bit[p])) continue;
        int m = 0;
        for (int i = 0; i < n; i++) {
            const cvert *a = &poly[i], *b = &poly[(i + 1) % n];
            double da = plane_dist(c, p, a), db = plane_dist(c, p, b);
            if (da >= 0) tmp[m++] = *a;
            if ((da >= 0) != (db >= 0)) {
                if (da >= 0) clip_lerp(a, b, da, db, &tmp[m++]);
                else clip_lerp(b, a, db, da, &tmp[m++]);
            }
        }
        memcpy(poly, tmp, (size_t)m * sizeof *tmp);
        n = m;
    }
    return n;
}

/* Outcodes of clip-space vertices, one a lane. The float comparisons are
 * those of a scalar test of each vertex (-(g w) == (-g) w exactly). */
static inline v4i outcode4(const rast_ctx *c, v4f x, v4f y, v4f w) {
    const v4f nw = -w, gx = v4_splat(c->gbx) * w, gy = v4_splat(c->gby) * w;
    const v4f ngx = -gx, ngy = -gy;
    return v4_bits(x < nw, OC_LEFT) | v4_bits(x > w, OC_RIGHT) | v4_bits(y < nw, OC_BOTTOM) |
           v4_bits(y > w, OC_TOP) | v4_bits(w < v4_splat(c->nearf), OC_NEAR) |
           v4_bits(w > v4_splat(c->farf), OC_FAR) | v4_bits(x < ngx, OC_GLEFT) |
           v4_bits(x > gx, OC_GRIGHT) | v4_bits(y < ngy, OC_GBOTTOM) | v4_bits(y > gy, OC_GTOP);
}

/* Twice the signed area of a projected triangle (> 0: clockwise on the
 * y-down screen, i.e. counter-clockwise in NDC is < 0). */
static inline int64_t area2_of(const svert *a, const svert *b, const svert *c) {
    return ((int64_t)b->x - a->x) * ((int64_t)c->y - a->y) -
           ((int64_t)c->x - a->x) * ((int64_t)b->y - a->y);
}

/* Orient, box and raster one projected triangle whose colours are set;
 * counts set-up and rasterized. Returns 1 drawn, 0 nothing, -1 no memory. */
static int draw_projected(svert v[3], uint32_t tri, const rast_target *t, const trect *tr,
                          rast_counts *cnt) {
    int64_t a2 = area2_of(&v[0], &v[1], &v[2]);
    if (a2 == 0) return 0;
    if (a2 < 0) {
        svert s = v[1];
        v[1] = v[2];
        v[2] = s;
        a2 = -a2;
    }
    int bx0, bx1, by0, by1;
    if (!sample_box(v, tr, &bx0, &bx1, &by0, &by1)) return 0;
    cnt->tris_setup++;
    int64_t sp = raster(v, a2, tri, t, tr, bx0, bx1, by0, by1, cnt, NULL);
    if (sp < 0) return -1;
    cnt->spans += (uint64_t)sp;
    cnt->tris_rasterized += sp > 0;
    return 1;
}

/* Homogeneous determinant det[x y w] of the three clip-space vertices:
 * > 0 when they run counter-clockwise in NDC, correct even when w changes
 * sign (the facing test of triangles that need clipping). */
static inline double clip_det(v4f cx, v4f cy, v4f cw) {
    return (double)cx[0] * ((double)cy[1] * cw[2] - (double)cw[1] * cy[2]) -
           (double)cy[0] * ((double)cx[1] * cw[2] - (double)cw[1] * cx[2]) +
           (double)cw[0] * ((double)cx[1] * cy[2] - (double)cy[1] * cx[2]);
}

/* Clip a lit triangle that crosses the near or far plane or the guard
 * band against the planes in `codes`, fan the polygon and draw each piece.
 * Returns 0, or -1 when a pixel buffer could not grow. Never inlined: its
 * polygon arrays would otherwise spread draw_one's frame from 0.4 to 1.5
 * KB, and a simulated node that draws one triangle per turn finds every
 * line of that frame gone from the cache (cachegrind: a quarter of the
 * 512-node DPFSL run's data misses). */
static __attribute__((noinline)) int draw_clipped(const rast_ctx *c, v4f cx, v4f cy, v4f cw,
                                                  const float col[3][3], int codes, uint32_t tri,
                                                  const rast_target *t, const trect *tr,
                                                  rast_counts *cnt) {
    cvert poly[12];
    for (int k = 0; k < 3; k++) {
        poly[k].x = cx[k];
        poly[k].y = cy[k];
        poly[k].w = cw[k];
        memcpy(poly[k].c, col[k], sizeof poly[k].c);
    }
    int n = clip_poly(c, codes, poly, 3);
    svert sv[12];
    for (int k = 0; k < n; k++) {
        project(c, poly[k].x, poly[k].y, poly[k].w, &sv[k]);
        memcpy(sv[k].c, poly[k].c, sizeof sv[k].c);
    }
    for (int k = 1; k + 1 < n; k++) {
        svert v[3] = {sv[0], sv[k], sv[k + 1]};
        if (draw_projected(v, tri, t, tr, cnt) < 0) return -1;
    }
    return 0;
}

/* See rast.h. */
void rast_floor_counts(const rast_ctx *c, rast_counts *floor) { *floor = c->floor; }

/* An upper bound on the pixels rast_draw can give triangle idx in any
 * target: 0 when it is degenerate or its screen box misses the image,
 * every pixel when a vertex is nearer than the near plane (there rast_draw
 * clips or rejects), else the pixel centres of its screen box, widened by
 * a margin that covers the float projection here against the double one
 * and the fixed-point rounding there. Culling, the far plane and the
 * guard band are not looked at: clipping only ever cuts the triangle, so
 * its pixels stay in its box. */
static inline uint32_t pixel_bound(const rast_ctx *c, size_t idx) {
    if (c->tflags[idx] & TF_DEGENERATE) return 0;
    v4f px, py, pz, X, Y, W;
    load_pos(&c->s->tris[idx], &px, &py, &pz);
    to_clip(c, px, py, pz, &X, &Y, &W);
    if (!(W[0] >= c->nearf && W[1] >= c->nearf && W[2] >= c->nearf))
        return (uint32_t)c->width * (uint32_t)c->height;
    /* pixel coordinates less the centre's 0.5: centre of pixel p at p */
    const v4f hw = v4_splat(0.5f * (float)c->width), hh = v4_splat(0.5f * (float)c->height);
    const v4f one = v4_splat(1.0f), iw = one / W;
    v4f u = (X * iw + one) * hw - v4_splat(0.5f), v = (one - Y * iw) * hh - v4_splat(0.5f);
    float umin = u[0], umax = u[0], vmin = v[0], vmax = v[0];
    for (int k = 1; k < 3; k++) {
        umin = u[k] < umin ? u[k] : umin;
        umax = u[k] > umax ? u[k] : umax;
        vmin = v[k] < vmin ? v[k] : vmin;
        vmax = v[k] > vmax ? v[k] : vmax;
    }
    /* widened by a margin (pixels; the errors are below 0.01), then cut to
     * the image before rounding, so the integers stay small; floor and
     * ceiling by truncation (no libm call) */
    const float m = 0.125f, wmax = (float)c->width, hmax = (float)c->height;
    float a0 = umin - m, a1 = umax + m, b0 = vmin - m, b1 = vmax + m;
    if (a1 < 0.0f || b1 < 0.0f || a0 >= wmax || b0 >= hmax) return 0;
    a0 = a0 < 0.0f ? 0.0f : a0;
    b0 = b0 < 0.0f ? 0.0f : b0;
    a1 = a1 > wmax ? wmax : a1;
    b1 = b1 > hmax ? hmax : b1;
    int x0 = (int)a0, y0 = (int)b0; /* ceil of a non-negative value */
    x0 += (float)x0 < a0;
    y0 += (float)y0 < b0;
    int x1 = (int)a1 + 1, y1 = (int)b1 + 1; /* floor + 1, non-negative */
    if (x1 > c->width) x1 = c->width;
    if (y1 > c->height) y1 = c->height;
    if (x0 >= x1 || y0 >= y1) return 0;
    return (uint32_t)(x1 - x0) * (uint32_t)(y1 - y0);
}

/* See rast.h. */
void rast_pixel_bounds(const rast_ctx *c, uint16_t *bound) {
    for (size_t i = 0; i < c->s->ntris; i++) {
        uint32_t b = pixel_bound(c, i);
        bound[i] = (uint16_t)(b < UINT16_MAX ? b : UINT16_MAX);
    }
}

/* See rast.h. A scene_tri spans two cache lines at most; its flags and
 * material are small tables that stay cached. */
void rast_prefetch(const rast_ctx *c, size_t tri) {
    if (tri >= c->s->ntris) return;
    const char *p = (const char *)&c->s->tris[tri];
    __builtin_prefetch(p);
    __builtin_prefetch(p + sizeof(scene_tri) - 1);
    __builtin_prefetch(&c->tflags[tri]);
}

/* Orient, set up and scan an unclipped triangle that is lit and whose
 * sample box [bx0, bx1) x [by0, by1) holds pixel centres: fixed-point
 * vertices x, y, 1 / w in inv, twice its signed area a2 (not zero), lit
 * from side sign. Returns 0, or -1 when a pixel buffer could not grow. */
static int draw_setup(const rast_ctx *c, size_t idx, const int32_t x[3], const int32_t y[3],
                      const double inv[3], int64_t a2, float sign, int bx0, int bx1, int by0,
                      int by1, const rast_target *t, const trect *tr, rast_counts *cnt) {
    /* orient: area2 > 0 for the edge functions (vertices 1 and 2
     * exchanged when it is negative; colours and depths follow) */
    const bool swapped = a2 < 0;
    const int o1 = swapped ? 2 : 1, o2 = swapped ? 1 : 2;
    svert v[3] = {{x[0], y[0], 0, {0}}, {x[o1], y[o1], 0, {0}}, {x[o2], y[o2], 0, {0}}};
    cnt->tris_setup++;
    const scene_tri *st = &c->s->tris[idx];
    finish_job job = {c, st, sign, {0}, {0}, {0}, {inv[0], inv[1], inv[2]}, swapped};
    load_pos(st, &job.px, &job.py, &job.pz);
    int64_t sp = raster(v, swapped ? -a2 : a2, (uint32_t)idx, t, tr, bx0, bx1, by0, by1, cnt, &job);
    if (sp < 0) return -1;
    cnt->spans += (uint64_t)sp;
    cnt->tris_rasterized += sp > 0;
    return 0;
}

/* The rest of the pipeline for an unclipped triangle, once projected:
 * facing and back-face cull from twice its fixed-point area, the lighting
 * counts, the sample box, the set-up and scan. */
static int draw_projected_tri(const rast_ctx *c, size_t idx, uint8_t fl, const int32_t x[3],
                              const int32_t y[3], const double inv[3], const rast_target *t,
                              const trect *tr, rast_counts *cnt) {
    const int64_t a2 = ((int64_t)x[1] - x[0]) * ((int64_t)y[2] - y[0]) -
                       ((int64_t)x[2] - x[0]) * ((int64_t)y[1] - y[0]);
    const bool two = (fl & TF_TWO_SIDED) != 0;
    const bool front = (a2 < 0) != ((fl & TF_FLIP) != 0);
    if (a2 == 0) {
        cnt->tris_rejected++;
        return 0;
    }
    if (!front && !two) {
        cnt->tris_culled++;
        return 0;
    }
    /* The triangle is lit from here on (the counts say so); the host
     * computes the colours only where they can reach a pixel: at the
     * first span (raster). A triangle with no span would have been lit
     * for nothing, and its colours can change no pixel (docs/render.md,
     * "Order of the stages"). */
    const uint64_t la = 3 * (uint64_t)c->nlights;
    cnt->verts_lit += 3;
    cnt->light_apps += la;
    if (c->mats[c->s->tris[idx].material].spec) cnt->light_spec_apps += la;
    int bx0, bx1, by0, by1;
    if (!box_of(min3(x[0], x[1], x[2]), max3(x[0], x[1], x[2]), min3(y[0], y[1], y[2]),
                max3(y[0], y[1], y[2]), tr, &bx0, &bx1, &by0, &by1)) {
        cnt->tris_rejected++;
        return 0;
    }
    return draw_setup(c, idx, x, y, inv, a2, two && !front ? -1.0f : 1.0f, bx0, bx1, by0, by1, t,
                      tr, cnt);
}

/* One triangle through the whole pipeline (docs/render.md, "Order of the
 * stages"). Returns 0, or -1 when a pixel buffer could not grow. */
static int draw_one(const rast_ctx *c, size_t idx, const rast_target *t, const trect *tr,
                    rast_counts *cnt) {
    cnt->tris_in++;
    const uint8_t fl = c->tflags[idx];
    if (fl & TF_DEGENERATE) {
        cnt->tris_rejected++;
        return 0;
    }
    const scene_tri *st = &c->s->tris[idx];
    v4f px, py, pz, X, Y, W;
    load_pos(st, &px, &py, &pz);
    to_clip(c, px, py, pz, &X, &Y, &W);
    const v4i oc = outcode4(c, X, Y, W);
    const int oand = oc[0] & oc[1] & oc[2], oor = oc[0] | oc[1] | oc[2];
    cnt->verts_transformed += 3;
    if (oand & OC_FRUSTUM) {
        cnt->tris_rejected++;
        return 0;
    }
    if (!(oor & OC_CLIP)) {
        v4i ix, iy;
        v4d iw;
        project4(c, X, Y, W, &ix, &iy, &iw);
        const int32_t x[3] = {ix[0], ix[1], ix[2]}, y[3] = {iy[0], iy[1], iy[2]};
        const double inv[3] = {iw[0], iw[1], iw[2]};
        return draw_projected_tri(c, idx, fl, x, y, inv, t, tr, cnt);
    }
    /* to be clipped: facing from the homogeneous determinant (det > 0:
     * counter-clockwise in NDC, the winding's front is seen), lit before
     * the clipper */
    const double det = clip_det(X, Y, W);
    const bool two = (fl & TF_TWO_SIDED) != 0;
    const bool front = (det > 0.0) != ((fl & TF_FLIP) != 0);
    if (det == 0.0) {
        cnt->tris_rejected++;
        return 0;
    }
    if (!front && !two) {
        cnt->tris_culled++;
        return 0;
    }
    const uint64_t la = 3 * (uint64_t)c->nlights;
    cnt->verts_lit += 3;
    cnt->light_apps += la;
    if (c->mats[st->material].spec) cnt->light_spec_apps += la;
    float col[3][3];
    light_tri(c, st, two && !front ? -1.0f : 1.0f, px, py, pz, col);
    cnt->tris_clipped++;
    return draw_clipped(c, X, Y, W, (const float(*)[3])col, oor, (uint32_t)idx, t, tr, cnt);
}

/* Four triangles (valid indices id) through the pipeline, in order, with
 * the fetch, transform, outcodes and projection done for all four at once,
 * one triangle a lane: three passes of four-lane arithmetic (one per
 * vertex) where one triangle at a time takes four passes with a lane to
 * spare. Each lane computes exactly what draw_one computes, so every
 * triangle gets the same bits; a degenerate one, one outside a frustum
 * plane or one to be clipped is left to draw_one. Returns 0, or -1 when a
 * pixel buffer could not grow. */
static int draw_quad(const rast_ctx *c, const size_t id[4], const rast_target *t, const trect *tr,
                     rast_counts *cnt) {
    const scene_tri *st[4];
    for (int j = 0; j < 4; j++) st[j] = &c->s->tris[id[j]];
    v4i ix[3], iy[3], oand = {-1, -1, -1, -1}, oor = {0, 0, 0, 0};
    v4d iw[3];
    for (int k = 0; k < 3; k++) {
        const v4f px = {st[0]->p[k][0], st[1]->p[k][0], st[2]->p[k][0], st[3]->p[k][0]};
        const v4f py = {st[0]->p[k][1], st[1]->p[k][1], st[2]->p[k][1], st[3]->p[k][1]};
        const v4f pz = {st[0]->p[k][2], st[1]->p[k][2], st[2]->p[k][2], st[3]->p[k][2]};
        v4f X, Y, W;
        to_clip(c, px, py, pz, &X, &Y, &W);
        const v4i oc = outcode4(c, X, Y, W);
        oand &= oc;
        oor |= oc;
        project4(c, X, Y, W, &ix[k], &iy[k], &iw[k]);
    }
    /* Classify the four at once. For a lane that needs no clipping every
     * coordinate is below 2^22 in magnitude, so twice the area, computed
     * in double from the integer positions, is exact (products below
     * 2^46), and the sample box is box_of's with SUB's divisions as
     * shifts (ceil(a / 256) = (a + 255) >> 8, floor(a / 256) = a >> 8).
     * Lanes that need clipping hold meaningless values and are not
     * classified here (unsigned arithmetic: no signed overflow on them). */
    v4i flv, spec;
    for (int j = 0; j < 4; j++) {
        flv[j] = c->tflags[id[j]];
        spec[j] = c->mats[st[j]->material].spec ? -1 : 0;
    }
    const v4i zero4 = {0, 0, 0, 0};
    const v4i simple = ((flv & TF_DEGENERATE) == zero4) & ((oand & OC_FRUSTUM) == zero4) &
                       ((oor & OC_CLIP) == zero4);
    const v4i dx1 = (v4i)((v4u)ix[1] - (v4u)ix[0]), dy1 = (v4i)((v4u)iy[1] - (v4u)iy[0]);
    const v4i dx2 = (v4i)((v4u)ix[2] - (v4u)ix[0]), dy2 = (v4i)((v4u)iy[2] - (v4u)iy[0]);
    const v4d a2d = __builtin_convertvector(dx1, v4d) * __builtin_convertvector(dy2, v4d) -
                    __builtin_convertvector(dx2, v4d) * __builtin_convertvector(dy1, v4d);
    const v4d dzero = {0.0, 0.0, 0.0, 0.0};
    const v4i zero = __builtin_convertvector((v4l)(a2d == dzero), v4i);
    const v4i neg = __builtin_convertvector((v4l)(a2d < dzero), v4i);
    const v4i front = neg ^ ((flv & TF_FLIP) != zero4);
    const v4i shown = front | ((flv & TF_TWO_SIDED) != zero4);
    const v4i lit = simple & ~zero & shown, culled = simple & ~zero & ~shown;
    const v4i xmin = v4i_min(v4i_min(ix[0], ix[1]), ix[2]),
              xmax = v4i_max(v4i_max(ix[0], ix[1]), ix[2]);
    const v4i ymin = v4i_min(v4i_min(iy[0], iy[1]), iy[2]),
              ymax = v4i_max(v4i_max(iy[0], iy[1]), iy[2]);
    const v4u up = (v4u){SUB - 1 - HALF, SUB - 1 - HALF, SUB - 1 - HALF, SUB - 1 - HALF};
    const v4u dn = (v4u){HALF, HALF, HALF, HALF};
    const v4i bx0 = v4i_max((v4i)((v4u)xmin + up) >> RAST_SUBPIXEL_BITS, v4i_splat(tr->x0));
    const v4i bx1 = v4i_min(((v4i)((v4u)xmax - dn) >> RAST_SUBPIXEL_BITS) + 1, v4i_splat(tr->x1));
    const v4i by0 = v4i_max((v4i)((v4u)ymin + up) >> RAST_SUBPIXEL_BITS, v4i_splat(tr->y0));
    const v4i by1 = v4i_min(((v4i)((v4u)ymax - dn) >> RAST_SUBPIXEL_BITS) + 1, v4i_splat(tr->y1));
    /* with interleaved rows (ystep > 1) the box's first row moves: the
     * scalar box_of decides for every lit lane */
    const v4i inbox = tr->ystep > 1 ? v4i_splat(-1) : (bx0 < bx1) & (by0 < by1);
    const v4i draw = lit & inbox;
    /* the counts of the four (sums: the order does not matter) */
    const uint64_t la = 3 * (uint64_t)c->nlights;
    int nsimple = 0, nlit = 0, nspec = 0, nculled = 0, nrej = 0;
    for (int j = 0; j < 4; j++) {
        nsimple -= simple[j];
        nlit -= lit[j];
        nspec -= lit[j] & spec[j];
        nculled -= culled[j];
        nrej -= (simple[j] & zero[j]) | (lit[j] & ~inbox[j]);
    }
    cnt->tris_in += (uint64_t)nsimple;
    cnt->verts_transformed += 3 * (uint64_t)nsimple;
    cnt->tris_culled += (uint64_t)nculled;
    cnt->tris_rejected += (uint64_t)nrej;
    cnt->verts_lit += 3 * (uint64_t)nlit;
    cnt->light_apps += la * (uint64_t)nlit;
    cnt->light_spec_apps += la * (uint64_t)nspec;
    /* then, in order, the ones that draw and the ones left to draw_one */
    for (int j = 0; j < 4; j++) {
        if (!simple[j]) {
            if (draw_one(c, id[j], t, tr, cnt)) return -1;
            continue;
        }
        if (!draw[j]) continue;
        const int32_t x[3] = {ix[0][j], ix[1][j], ix[2][j]}, y[3] = {iy[0][j], iy[1][j], iy[2][j]};
        int b0, b1, c0, c1;
        if (!box_of(xmin[j], xmax[j], ymin[j], ymax[j], tr, &b0, &b1, &c0, &c1)) {
            cnt->tris_rejected++; /* interleaved rows only */
            continue;
        }
        const int64_t a2 = ((int64_t)x[1] - x[0]) * ((int64_t)y[2] - y[0]) -
                           ((int64_t)x[2] - x[0]) * ((int64_t)y[1] - y[0]);
        const double inv[3] = {iw[0][j], iw[1][j], iw[2][j]};
        const bool two = (flv[j] & TF_TWO_SIDED) != 0;
        if (draw_setup(c, id[j], x, y, inv, a2, two && !front[j] ? -1.0f : 1.0f, b0, b1, c0, c1, t,
                       tr, cnt))
            return -1;
    }
    return 0;
}

/* Render a list of triangles into a target (see rast.h): four at a time
 * while four valid indices follow, then one at a time (an invalid index
 * ends the call there, with the triangles before it drawn). */
int rast_draw(const rast_ctx *c, const uint32_t *tris, size_t n, const rast_target *t,
              rast_counts *cnt) {
    trect tr;
    if (t->regions) {
        if (t->regions->width != c->width || t->regions->height != c->height) return -1;
        tr = (trect){0, c->width, 0, c->height, 1};
    } else {
        const rast_frame *f = t->frame;
        if (!f || f->width != c->width || f->height != c->height) return -1;
        tr = (trect){f->x0, f->x1, f->y0, f->y1, f->ystep};
    }
    const size_t ntris = c->s->ntris;
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        size_t id[4];
        bool ok = true;
        for (int j = 0; j < 4; j++) {
            id[j] = tris ? tris[i + j] : i + j;
            ok &= id[j] < ntris;
        }
        if (!ok) break;
        if (draw_quad(c, id, t, &tr, cnt)) return -1;
    }
    for (; i < n; i++) {
        size_t idx = tris ? tris[i] : i;
        if (idx >= ntris) return -1;
        if (draw_one(c, idx, t, &tr, cnt)) return -1;
    }
    return 0;
}
