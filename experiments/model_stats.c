/* model_stats.c: the performance model's one serial pass (model.h).
 *
 * Every triangle is drawn alone through a routed target whose one region
 * belongs to nobody drawing: each fragment is appended, none Z-tested, so
 * the counts are the triangle's own whatever was drawn before, and the
 * appended records say where its fragments land (the depth map).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/model.h"
#include "render/rast.h"

/* See model.h. */
void exp_mstats_free(exp_mstats *st) {
    free(st->tri);
    free(st->depth);
    free(st->big);
    free(st->adj);
    free(st->smid);
    memset(st, 0, sizeof *st);
}

/* Record one triangle's counts (the increase of c over before). */
static void take_counts(exp_mtri *t, const rast_counts *c, const rast_counts *b) {
    t->verts = (uint32_t)(c->verts_transformed - b->verts_transformed);
    t->lights = (uint32_t)(c->light_apps - b->light_apps);
    t->specs = (uint32_t)(c->light_spec_apps - b->light_spec_apps);
    t->clips = (uint32_t)(c->tris_clipped - b->tris_clipped);
    t->setups = (uint32_t)(c->tris_setup - b->tris_setup);
    t->spans = (uint32_t)(c->spans - b->spans);
    t->frags = (uint32_t)(c->pix_appended - b->pix_appended);
}

/* The totals of the depth map: fragments, active pixels, deepest, box. */
static void depth_totals(exp_mstats *st) {
    int W = st->width, H = st->height;
    st->bx0 = W, st->by0 = H, st->bx1 = 0, st->by1 = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint32_t d = st->depth[(size_t)y * W + x];
            if (!d) continue;
            st->fragments += d;
            st->active++;
            if (d > st->max_depth) st->max_depth = d;
            if (x < st->bx0) st->bx0 = x;
            if (y < st->by0) st->by0 = y;
            if (x + 1 > st->bx1) st->bx1 = x + 1;
            if (y + 1 > st->by1) st->by1 = y + 1;
        }
}

/* See model.h. */
int exp_mstats_measure(const scene *s, int width, int height, exp_mstats *st, char *err,
                       size_t errlen) {
    memset(st, 0, sizeof *st);
    rast_ctx *ctx = rast_prepare(s, width, height, err, errlen);
    if (!ctx) return -1;
    st->ntris = s->ntris;
    st->width = rast_ctx_width(ctx);
    st->height = rast_ctx_height(ctx);
    int W = st->width, cut[2] = {0, W}, rc = -1;
    int32_t *own = malloc((size_t)st->height * sizeof *own);
    rast_regions map = {0};
    rast_pixbuf buf[2];
    rast_pixbuf_init(&buf[0]);
    rast_pixbuf_init(&buf[1]);
    st->tri = calloc(s->ntris ? s->ntris : 1, sizeof *st->tri);
    st->depth = calloc((size_t)W * st->height, sizeof *st->depth);
    st->big = calloc((size_t)W * st->height, sizeof *st->big);
    st->adj = calloc((size_t)W * st->height, sizeof *st->adj);
    st->smid = calloc((size_t)W * st->height, sizeof *st->smid);
    uint16_t *box = malloc((s->ntris ? s->ntris : 1) * sizeof *box);
    if (!own || !st->tri || !st->depth || !st->big || !st->adj || !st->smid || !box) goto out;
    st->hybrid_box = COMP_DEFAULT_HYBRID_BOX;
    rast_pixel_bounds(ctx, box);
    double big_at = EXP_MODEL_BIG_SHARE * W * st->height;
    for (int y = 0; y < st->height; y++) own[y] = 1; /* owner 1: not self */
    if (rast_regions_init(&map, W, st->height, 1, cut, own)) goto out;
    rast_target t = {.frame = NULL, .regions = &map, .self = 0, .bufs = buf};
    rast_counts c = {0};
    for (size_t i = 0; i < s->ntris; i++) {
        rast_counts before = c;
        uint32_t idx = (uint32_t)i;
        buf[1].n = 0;
        if (rast_draw(ctx, &idx, 1, &t, &c)) goto out;
        take_counts(&st->tri[i], &c, &before);
        bool big = st->tri[i].frags >= big_at, sent = box[i] >= st->hybrid_box;
        exp_mtri *tr = &st->tri[i];
        tr->box = box[i];
        tr->x0 = UINT16_MAX, tr->x1 = 0;
        for (size_t k = 0; k < buf[1].n; k++) {
            const rast_pixel *q = &buf[1].px[k];
            size_t at = (size_t)q->y * W + q->x;
            st->depth[at]++;
            st->smid[at] += sent;
            /* the rasterizer appends a span left to right */
            st->adj[at] += k > 0 && q[-1].y == q->y && q[-1].x + 1 == q->x;
            if (big && !st->big[at]) st->big[at] = (uint32_t)i + 1;
            if (q->x < tr->x0) tr->x0 = q->x;
            if (q->x + 1 > tr->x1) tr->x1 = (uint16_t)(q->x + 1);
            if (k == buf[1].n / 2) tr->y = q->y;
        }
        if (!buf[1].n) tr->x0 = 0;
    }
    depth_totals(st);
    rc = 0;
out:
    if (rc) snprintf(err, errlen, "out of memory for the model's serial pass");
    rast_pixbuf_free(&buf[0]);
    rast_pixbuf_free(&buf[1]);
    rast_regions_free(&map);
    free(own);
    free(box);
    rast_ctx_free(ctx);
    if (rc) exp_mstats_free(st);
    return rc;
}
