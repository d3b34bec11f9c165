/* rast.c: the pipeline: per-triangle fetch, early back-face test, MVP
 * transform, frustum codes, clipping, fixed-point projection, culling,
 * Gouraud lighting, edge and gradient set-up and the scanline loop into a
 * frame or through a region map (docs/render.md has the conventions).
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

#include "render/rast.h"

#define SUB (1 << RAST_SUBPIXEL_BITS)   /* fixed-point units a pixel    */
#define HALF (SUB / 2)                   /* a pixel centre's offset      */
#define AFRAC 16                         /* fraction bits of attributes  */
#define SPEC_N 1024                      /* specular table intervals     */
#define EARLY_EPS2 (1.0f / 4096.0f)      /* (1/64)^2: see early_back()   */

/* Outcode bits: frustum planes, then the guard band. */
enum {
    OC_LEFT = 1, OC_RIGHT = 2, OC_BOTTOM = 4, OC_TOP = 8, OC_NEAR = 16,
    OC_FAR = 32, OC_GLEFT = 64, OC_GRIGHT = 128, OC_GBOTTOM = 256, OC_GTOP = 512,
    OC_FRUSTUM = 63, OC_CLIP = OC_NEAR | OC_FAR | 64 | 128 | 256 | 512
};
/* Per-triangle flags computed once in rast_prepare. */
enum { TF_FLIP = 1, TF_DEGENERATE = 2, TF_TWO_SIDED = 4 };

typedef struct rast_mat {
    float kdc[3];        /* Kd x colour               */
    float ks;
    bool spec;           /* Ks > 0: specular term on  */
    float *spec_tab;     /* powf(i / SPEC_N, shine)   */
} rast_mat;

struct rast_ctx {
    const scene *s;
    int width, height;
    float mx[4], my[4], mw[4];   /* rows x, y, w of projection x view */
    double near, far, dscale;    /* dscale = far / (far - near)      */
    float gbx, gby;              /* guard band half-extent, NDC units */
    double xs, ys;               /* NDC -> fixed point scale          */
    float eye[3];
    int nlights;
    float lpos[RAST_MAX_LIGHTS][3];
    float lcol[RAST_MAX_LIGHTS][3];  /* colour / sqrt(number of lights) */
    rast_mat *mats;
    float (*plane)[4];           /* unit front normal, offset          */
    uint8_t *tflags;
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
static inline int64_t ceil_div(int64_t a, int64_t b) {
    int64_t q = a / b;
    return q + ((a % b) > 0);
}

static inline double clampd(double v, double lim) {
    return v > lim ? lim : v < -lim ? -lim : v;
}

/* Whether all three components are finite. */
static bool finite3(const float v[3]) {
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* Prepare a context (see rast.h). */
rast_ctx *rast_prepare(const scene *s, int width, int height, char *err,
                       size_t errlen) {
    const scene_view *v = &s->view;
    if (width == 0 && height == 0) {
        width = v->width;
        height = v->height;
    }
    if (width < 1 || height < 1 || width > RAST_MAX_SIDE || height > RAST_MAX_SIDE) {
        snprintf(err, errlen, "image size %d x %d: expected 1..%d on each side",
                 width, height, RAST_MAX_SIDE);
        return NULL;
    }
    if (!finite3(v->from) || !finite3(v->at) || !finite3(v->up)) {
        snprintf(err, errlen, "view: from, at and up must be finite");
        return NULL;
    }
    if (!(v->angle_deg > 0.0f && v->angle_deg < 180.0f)) {
        snprintf(err, errlen, "view: angle %g: expected 0 < angle < 180 degrees",
                 (double)v->angle_deg);
        return NULL;
    }
    if (!(v->hither > 0.0f) || !isfinite(v->hither)) {
        snprintf(err, errlen, "view: hither %g: expected a positive distance",
                 (double)v->hither);
        return NULL;
    }
    float dir[3] = {v->at[0] - v->from[0], v->at[1] - v->from[1], v->at[2] - v->from[2]};
    float dl = sqrtf(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    float ul = sqrtf(v->up[0] * v->up[0] + v->up[1] * v->up[1] + v->up[2] * v->up[2]);
    float cr[3] = {dir[1] * v->up[2] - dir[2] * v->up[1],
                   dir[2] * v->up[0] - dir[0] * v->up[2],
                   dir[0] * v->up[1] - dir[1] * v->up[0]};
    float cl = sqrtf(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    if (!(dl > 0.0f) || !(ul > 0.0f) || !(cl > 1e-6f * dl * ul)) {
        snprintf(err, errlen, "view: %s", !(dl > 0.0f) ? "from and at coincide"
                 : !(ul > 0.0f) ? "up is the zero vector"
                 : "up is parallel to the line of sight");
        return NULL;
    }
    if (s->nlights > RAST_MAX_LIGHTS) {
        snprintf(err, errlen, "%zu lights: at most %d are supported",
                 s->nlights, RAST_MAX_LIGHTS);
        return NULL;
    }
    for (size_t i = 0; i < s->ntris; i++)
        if (s->tris[i].material >= s->nmats) {
            snprintf(err, errlen, "triangle %zu: material %u of %zu", i,
                     s->tris[i].material, s->nmats);
            return NULL;
        }

    rast_ctx *c = calloc(1, sizeof *c);
    if (!c) goto oom;
    c->s = s;
    c->width = width;
    c->height = height;
    memcpy(c->eye, v->from, sizeof c->eye);

    /* Far plane: 1000 (as the reference pictures) or twice the farthest
     * vertex from the eye, whichever is larger, so nothing in front of
     * the camera is lost to it. */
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
    glm_perspective(glm_rad(v->angle_deg), (float)width / (float)height,
                    v->hither, (float)c->far, proj);
    glm_mat4_mul(proj, view, mvp);
    for (int i = 0; i < 4; i++) {   /* cglm is column-major: m[col][row] */
        c->mx[i] = mvp[i][0];
        c->my[i] = mvp[i][1];
        c->mw[i] = mvp[i][3];
    }
    c->gbx = 1.0f + 2.0f * RAST_GUARD_BAND / (float)width;
    c->gby = 1.0f + 2.0f * RAST_GUARD_BAND / (float)height;
    c->xs = (double)width * (SUB / 2);
    c->ys = (double)height * (SUB / 2);

    c->nlights = (int)s->nlights;
    float li = s->nlights ? 1.0f / sqrtf((float)s->nlights) : 0.0f;
    for (int l = 0; l < c->nlights; l++)
        for (int k = 0; k < 3; k++) {
            c->lpos[l][k] = s->lights[l].pos[k];
            c->lcol[l][k] = s->lights[l].color[k] * li;
        }

    c->mats = calloc(s->nmats ? s->nmats : 1, sizeof *c->mats);
    if (!c->mats) goto oom;
    for (size_t m = 0; m < s->nmats; m++) {
        const scene_material *sm = &s->mats[m];
        rast_mat *rm = &c->mats[m];
        for (int k = 0; k < 3; k++) rm->kdc[k] = sm->kd * sm->color[k];
        rm->ks = sm->ks;
        rm->spec = sm->ks > 0.0f && c->nlights > 0;
        if (rm->spec) {
            rm->spec_tab = malloc((SPEC_N + 2) * sizeof *rm->spec_tab);
            if (!rm->spec_tab) goto oom;
            for (int i = 0; i <= SPEC_N + 1; i++)
                rm->spec_tab[i] = powf((float)(i > SPEC_N ? SPEC_N : i) / SPEC_N,
                                       sm->shine);
        }
    }

    /* Facing data: the front of a triangle is the side its vertex normals
     * point to, whatever its winding (SPD's cones are wound against them). */
    c->plane = malloc((s->ntris ? s->ntris : 1) * sizeof *c->plane);
    c->tflags = malloc(s->ntris ? s->ntris : 1);
    if (!c->plane || !c->tflags) goto oom;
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
        if (!(len > 0.0f) || !isfinite(len)) {
            fl |= TF_DEGENERATE;
            len = 1.0f;
        }
        float sgn = (fl & TF_FLIP) ? -1.0f : 1.0f;
        for (int k = 0; k < 3; k++) c->plane[i][k] = sgn * ng[k] / len;
        c->plane[i][3] = c->plane[i][0] * t->p[0][0] + c->plane[i][1] * t->p[0][1] +
                         c->plane[i][2] * t->p[0][2];
        c->tflags[i] = fl;
    }
    return c;
oom:
    snprintf(err, errlen, "out of memory preparing the renderer");
    rast_ctx_free(c);
    return NULL;
}

/* Release a context (safe on NULL). */
void rast_ctx_free(rast_ctx *c) {
    if (!c) return;
    if (c->mats)
        for (size_t m = 0; m < c->s->nmats; m++) free(c->mats[m].spec_tab);
    free(c->mats);
    free(c->plane);
    free(c->tflags);
    free(c);
}

int rast_ctx_width(const rast_ctx *c) { return c->width; }
int rast_ctx_height(const rast_ctx *c) { return c->height; }
double rast_ctx_far(const rast_ctx *c) { return c->far; }

/* Early back-face test, before any transform: the eye is clearly behind
 * the front side's plane (its distance exceeds 1/64 of its distance to
 * the triangle). Nearly edge-on triangles go on to the exact fixed-point
 * test, so this never disagrees with it but for tiny slivers. */
static inline bool early_back(const rast_ctx *c, size_t i) {
    const float *pl = c->plane[i];
    float sd = pl[0] * c->eye[0] + pl[1] * c->eye[1] + pl[2] * c->eye[2] - pl[3];
    if (sd >= 0.0f) return false;
    const float *p = c->s->tris[i].p[0];
    float dx = c->eye[0] - p[0], dy = c->eye[1] - p[1], dz = c->eye[2] - p[2];
    return sd * sd > EARLY_EPS2 * (dx * dx + dy * dy + dz * dz);
}

/* Specular power by table: linear interpolation of powf(x, shine). */
static inline float spec_pow(const rast_mat *m, float x) {
    float t = x * SPEC_N;
    int i = (int)t;
    if (i >= SPEC_N) i = SPEC_N - 1;
    float f = t - (float)i;
    return m->spec_tab[i] + f * (m->spec_tab[i + 1] - m->spec_tab[i]);
}

/* Light the three vertices of triangle t from the side `sign` (+1: the
 * side the normals point to, -1: the other): Kd colour times the sum of
 * diffuse terms plus Ks times the Phong specular terms, clamped to 0..1. */
static void light_tri(const rast_ctx *c, const scene_tri *t, float sign,
                      float out[3][3]) {
    const rast_mat *m = &c->mats[t->material];
    for (int v = 0; v < 3; v++) {
        const float *p = t->p[v];
        float nx = sign * t->n[v][0], ny = sign * t->n[v][1], nz = sign * t->n[v][2];
        float vx = 0, vy = 0, vz = 0;
        if (m->spec) {
            vx = c->eye[0] - p[0];
            vy = c->eye[1] - p[1];
            vz = c->eye[2] - p[2];
            float vl = vx * vx + vy * vy + vz * vz;
            float inv = vl > 0.0f ? 1.0f / sqrtf(vl) : 0.0f;
            vx *= inv;
            vy *= inv;
            vz *= inv;
        }
        float d[3] = {0, 0, 0}, sp[3] = {0, 0, 0};
        for (int l = 0; l < c->nlights; l++) {
            float lx = c->lpos[l][0] - p[0], ly = c->lpos[l][1] - p[1],
                  lz = c->lpos[l][2] - p[2];
            float ll = lx * lx + ly * ly + lz * lz;
            float inv = ll > 0.0f ? 1.0f / sqrtf(ll) : 0.0f;
            float ndl = (nx * lx + ny * ly + nz * lz) * inv;
            if (!(ndl > 0.0f)) continue;
            d[0] += ndl * c->lcol[l][0];
            d[1] += ndl * c->lcol[l][1];
            d[2] += ndl * c->lcol[l][2];
            if (m->spec) {
                /* R = 2 (N.L) N - L; the term is (R.V)^shine. */
                float t2 = 2.0f * ndl;
                float rv = (t2 * nx - lx * inv) * vx + (t2 * ny - ly * inv) * vy +
                           (t2 * nz - lz * inv) * vz;
                if (rv > 0.0f) {
                    float s = spec_pow(m, rv > 1.0f ? 1.0f : rv);
                    sp[0] += s * c->lcol[l][0];
                    sp[1] += s * c->lcol[l][1];
                    sp[2] += s * c->lcol[l][2];
                }
            }
        }
        for (int k = 0; k < 3; k++) {
            float col = m->kdc[k] * d[k] + m->ks * sp[k];
            out[v][k] = col > 1.0f ? 1.0f : col < 0.0f ? 0.0f : col;
        }
    }
}

/* Fixed-point screen position of a clip-space vertex with w >= near (the
 * same function for clipped and unclipped vertices); 1 / w goes to *inv. */
static inline void project_xy(const rast_ctx *c, double x, double y, double w,
                              svert *o, double *inv) {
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
static inline void project(const rast_ctx *c, double x, double y, double w,
                           svert *o) {
    double inv;
    project_xy(c, x, y, w, o, &inv);
    o->z = depth_of(c, inv);
}

/* Sample-centre bounding box of an oriented triangle, cut to the target;
 * false when it holds no pixel centre. */
static inline bool sample_box(const svert v[3], const trect *r, int *bx0,
                              int *bx1, int *by0, int *by1) {
    int32_t xmin = v[0].x, xmax = v[0].x, ymin = v[0].y, ymax = v[0].y;
    for (int k = 1; k < 3; k++) {
        if (v[k].x < xmin) xmin = v[k].x;
        if (v[k].x > xmax) xmax = v[k].x;
        if (v[k].y < ymin) ymin = v[k].y;
        if (v[k].y > ymax) ymax = v[k].y;
    }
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

/* Interpolation state of one triangle: values at the reference pixel
 * centre (pxr, pyr) and steps per pixel, fixed point with AFRAC bits. */
typedef struct interp {
    int64_t ref[4], gx[4], gy[4];   /* z, r, g, b */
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
static inline uint32_t chan(int64_t v) {
    v = v < 0 ? 0 : v > CMAX ? CMAX : v;
    return (uint32_t)(v >> AFRAC);
}

/* Z-test the pixels [xa, xb) of one row into key/colour rows kb/cb
 * (indexed by image column); returns how many were written. */
static inline uint64_t span_ztest(uint64_t *kb, uint32_t *cb, int xa, int xb,
                                  const int64_t a0[4], const interp *ip,
                                  uint32_t tri) {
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
static inline int span_append(rast_pixbuf *buf, int y, int xa, int xb,
                              const int64_t a0[4], const interp *ip,
                              uint32_t tri) {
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
static inline void attrs_at(const int64_t row[4], const interp *ip, int x,
                            int64_t out[4]) {
    int64_t dx = x - ip->pxr;
    for (int j = 0; j < 4; j++) out[j] = row[j] + dx * ip->gx[j];
}

/* One edge a -> b of the oriented triangle, for the scanline bounds. */
typedef struct edge {
    int64_t a, b, c;   /* E(PX, PY) = a PX + b PY + c, inside > 0 */
    int kind;          /* 1 lower bound (left), -1 upper (right), 0 flat */
    bool top;          /* flat edge: inclusive (top edge)        */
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

/* Set up and scan-convert an oriented triangle (area2 > 0) whose sample
 * box in the target is [bx0, bx1) x [by0, by1). Returns the number of
 * spans produced, or -1 when a buffer could not grow. */
static int64_t raster(const svert v[3], int64_t area2, uint32_t tri,
                      const rast_target *t, const trect *tr, int bx0, int bx1,
                      int by0, int by1, rast_counts *cnt) {
    interp ip;
    setup_interp(v, area2, &ip);
    edge e[3];
    edge_setup(&v[0], &v[1], &e[0]);
    edge_setup(&v[1], &v[2], &e[1]);
    edge_setup(&v[2], &v[0], &e[2]);
    rast_frame *f = t->frame;
    const rast_regions *reg = t->regions;
    int64_t spans = 0;
    for (int y = by0; y < by1; y += tr->ystep) {
        int64_t py = (int64_t)y * SUB + HALF;
        int64_t xl = bx0, xr = bx1;
        bool empty = false;
        for (int k = 0; k < 3; k++) {
            int64_t c = e[k].b * py + e[k].c;   /* E = a PX + c */
            if (e[k].kind > 0) {               /* a PX + c >= 0 */
                int64_t lo = ceil_div(-(e[k].a * HALF + c), e[k].a * SUB);
                if (lo > xl) xl = lo;
            } else if (e[k].kind < 0) {        /* a PX + c > 0, a < 0 */
                int64_t hi = ceil_div(c + e[k].a * HALF, -e[k].a * SUB);
                if (hi < xr) xr = hi;
            } else if (!(c > 0 || (c == 0 && e[k].top))) {
                empty = true;
            }
        }
        if (empty || xl >= xr) continue;
        int64_t row[4];
        int64_t dy = y - ip.pyr;
        for (int j = 0; j < 4; j++) row[j] = ip.ref[j] + dy * ip.gy[j];
        int64_t a0[4];
        if (!reg) {
            size_t r = (size_t)f->rowidx[y] * f->stride - f->x0;
            attrs_at(row, &ip, (int)xl, a0);
            cnt->pix_written += span_ztest(f->key + r, f->color + r, (int)xl,
                                           (int)xr, a0, &ip, tri);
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
                        cnt->pix_written += span_ztest(f->key + r, f->color + r,
                                                       xa, xb, a0, &ip, tri);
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
static void clip_lerp(const cvert *in, const cvert *out, double din, double dout,
                      cvert *o) {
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

/* Outcode of a clip-space vertex. */
static inline int outcode(const rast_ctx *c, float x, float y, float w) {
    int oc = 0;
    if (x < -w) oc |= OC_LEFT;
    if (x > w) oc |= OC_RIGHT;
    if (y < -w) oc |= OC_BOTTOM;
    if (y > w) oc |= OC_TOP;
    if (w < (float)c->near) oc |= OC_NEAR;
    if (w > (float)c->far) oc |= OC_FAR;
    if (x < -c->gbx * w) oc |= OC_GLEFT;
    if (x > c->gbx * w) oc |= OC_GRIGHT;
    if (y < -c->gby * w) oc |= OC_GBOTTOM;
    if (y > c->gby * w) oc |= OC_GTOP;
    return oc;
}

/* Twice the signed area of a projected triangle (> 0: clockwise on the
 * y-down screen, i.e. counter-clockwise in NDC is < 0). */
static inline int64_t area2_of(const svert *a, const svert *b, const svert *c) {
    return ((int64_t)b->x - a->x) * ((int64_t)c->y - a->y) -
           ((int64_t)c->x - a->x) * ((int64_t)b->y - a->y);
}

/* Orient, box and raster one projected triangle whose colours are set;
 * counts set-up and rasterized. Returns 1 drawn, 0 nothing, -1 no memory. */
static int draw_projected(svert v[3], uint32_t tri, const rast_target *t,
                          const trect *tr, rast_counts *cnt) {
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
    int64_t sp = raster(v, a2, tri, t, tr, bx0, bx1, by0, by1, cnt);
    if (sp < 0) return -1;
    cnt->spans += (uint64_t)sp;
    cnt->tris_rasterized += sp > 0;
    return 1;
}

/* A triangle that crosses the near or far plane or the guard band: facing
 * from the homogeneous determinant, light, clip, fan and draw each piece. */
static int draw_clipped(const rast_ctx *c, const scene_tri *st, uint8_t fl,
                        const float cx[3], const float cy[3], const float cw[3],
                        int codes, uint32_t tri, const rast_target *t,
                        const trect *tr, rast_counts *cnt) {
    double det = (double)cx[0] * ((double)cy[1] * cw[2] - (double)cw[1] * cy[2]) -
                 (double)cy[0] * ((double)cx[1] * cw[2] - (double)cw[1] * cx[2]) +
                 (double)cw[0] * ((double)cx[1] * cy[2] - (double)cy[1] * cx[2]);
    if (det == 0.0) {
        cnt->tris_rejected++;
        return 0;
    }
    /* det > 0: counter-clockwise in NDC, the winding's front is seen */
    bool front = (det > 0.0) != ((fl & TF_FLIP) != 0);
    if (!front && !(fl & TF_TWO_SIDED)) {
        cnt->tris_culled++;
        return 0;
    }
    cnt->tris_clipped++;
    float col[3][3];
    light_tri(c, st, front ? 1.0f : -1.0f, col);
    cnt->verts_lit += 3;
    cnt->light_apps += 3 * (uint64_t)c->nlights;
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

/* Render a list of triangles into a target (see rast.h). */
int rast_draw(const rast_ctx *c, const uint32_t *tris, size_t n,
              const rast_target *t, rast_counts *cnt) {
    trect tr;
    if (t->regions) {
        if (t->regions->width != c->width || t->regions->height != c->height)
            return -1;
        tr = (trect){0, c->width, 0, c->height, 1};
    } else {
        const rast_frame *f = t->frame;
        if (!f || f->width != c->width || f->height != c->height) return -1;
        tr = (trect){f->x0, f->x1, f->y0, f->y1, f->ystep};
    }
    const scene *s = c->s;
    for (size_t i = 0; i < n; i++) {
        size_t idx = tris ? tris[i] : i;
        if (idx >= s->ntris) return -1;
        cnt->tris_in++;
        uint8_t fl = c->tflags[idx];
        if (fl & TF_DEGENERATE) {
            cnt->tris_rejected++;
            continue;
        }
        if (!(fl & TF_TWO_SIDED) && early_back(c, idx)) {
            cnt->tris_culled++;
            continue;
        }
        const scene_tri *st = &s->tris[idx];
        float cx[3], cy[3], cw[3];
        int oand = -1, oor = 0;
        for (int k = 0; k < 3; k++) {
            const float *p = st->p[k];
            cx[k] = c->mx[0] * p[0] + c->mx[1] * p[1] + c->mx[2] * p[2] + c->mx[3];
            cy[k] = c->my[0] * p[0] + c->my[1] * p[1] + c->my[2] * p[2] + c->my[3];
            cw[k] = c->mw[0] * p[0] + c->mw[1] * p[1] + c->mw[2] * p[2] + c->mw[3];
            int oc = outcode(c, cx[k], cy[k], cw[k]);
            oand &= oc;
            oor |= oc;
        }
        cnt->verts_transformed += 3;
        if (oand & OC_FRUSTUM) {
            cnt->tris_rejected++;
            continue;
        }
        if (oor & OC_CLIP) {
            if (draw_clipped(c, st, fl, cx, cy, cw, oor, (uint32_t)idx, t, &tr, cnt))
                return -1;
            continue;
        }
        svert v[3];
        double inv[3];
        for (int k = 0; k < 3; k++) project_xy(c, cx[k], cy[k], cw[k], &v[k], &inv[k]);
        int64_t a2 = area2_of(&v[0], &v[1], &v[2]);
        if (a2 == 0) {
            cnt->tris_rejected++;
            continue;
        }
        bool front = (a2 < 0) != ((fl & TF_FLIP) != 0);
        if (!front && !(fl & TF_TWO_SIDED)) {
            cnt->tris_culled++;
            continue;
        }
        bool swapped = a2 < 0;
        if (swapped) {   /* orient: area2 > 0 for the edge functions */
            svert sw = v[1];
            v[1] = v[2];
            v[2] = sw;
            a2 = -a2;
        }
        int bx0, bx1, by0, by1;
        if (!sample_box(v, &tr, &bx0, &bx1, &by0, &by1)) {
            cnt->tris_rejected++;
            continue;
        }
        v[0].z = depth_of(c, inv[0]);
        v[1].z = depth_of(c, inv[swapped ? 2 : 1]);
        v[2].z = depth_of(c, inv[swapped ? 1 : 2]);
        float col[3][3];
        light_tri(c, st, front ? 1.0f : -1.0f, col);
        cnt->verts_lit += 3;
        cnt->light_apps += 3 * (uint64_t)c->nlights;
        /* the colours follow their vertices through the orientation swap */
        memcpy(v[0].c, col[0], sizeof v[0].c);
        memcpy(v[1].c, col[swapped ? 2 : 1], sizeof v[1].c);
        memcpy(v[2].c, col[swapped ? 1 : 2], sizeof v[2].c);
        cnt->tris_setup++;
        int64_t sp = raster(v, a2, (uint32_t)idx, t, &tr, bx0, bx1, by0, by1, cnt);
        if (sp < 0) return -1;
        cnt->spans += (uint64_t)sp;
        cnt->tris_rasterized += sp > 0;
    }
    return 0;
}
