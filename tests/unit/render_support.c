/* render_support.c: set-up the renderer's unit tests share (no tests). */
#include <criterion/criterion.h>
#include <math.h>

#include "tests/unit/render_support.h"

/* See render_support.h. */
rast_ctx *test_prepare(const scene *s, int w, int h) {
    char err[256];
    rast_ctx *ctx = rast_prepare(s, w, h, err, sizeof err);
    cr_assert(ctx, "%s", err);
    return ctx;
}

/* See render_support.h. */
uint64_t test_nondegenerate(const scene *s, const uint32_t *idx, size_t n) {
    uint64_t k = 0;
    for (size_t i = 0; i < n; i++) {
        const scene_tri *t = &s->tris[idx ? idx[i] : i];
        float e1[3], e2[3];
        for (int j = 0; j < 3; j++) {
            e1[j] = t->p[1][j] - t->p[0][j];
            e2[j] = t->p[2][j] - t->p[0][j];
        }
        float x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2],
              z = e1[0] * e2[1] - e1[1] * e2[0];
        float len = sqrtf(x * x + y * y + z * z);
        k += len > 0.0f && isfinite(len);
    }
    return k;
}
