/* mosaic.c: the nodes' sub-images tiled as the mesh beside the composited
 * frame (observers.h). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "observers/digits.h"
#include "observers/observers.h"
#include "render/image_io.h"

enum { MARGIN = 8, GAP = 4, SEPARATION = 24 };
#define CANVAS_GREY 0x606060u

/* See observers.h. */
int obs_mosaic_layout(int rows, int cols, int width, int height, int max_width, int *w, int *h,
                      int *tw, int *th) {
    if (max_width <= 0) max_width = OBS_MOSAIC_DEFAULT_WIDTH;
    if (rows < 1 || cols < 1 || width < 1 || height < 1) return -1;
    for (int x = width; x >= 1; x--) {
        int y = (int)(((long long)x * height + width / 2) / width);
        if (y < 1) y = 1;
        if (y > height) y = height;
        long long gw = (long long)cols * x + (long long)(cols - 1) * GAP;
        long long gh = (long long)rows * y + (long long)(rows - 1) * GAP;
        long long fh = gh < height ? gh : height;
        long long fw = (fh * width + height / 2) / height;
        if (fw < 1) fw = 1;
        long long total = 2 * MARGIN + gw + SEPARATION + fw;
        if (total <= max_width && 2 * MARGIN + gh <= RAST_MAX_SIDE) {
            *w = (int)total;
            *h = (int)(2 * MARGIN + gh);
            *tw = x;
            *th = y;
            return 0;
        }
    }
    return -1;
}

/* 0..255 of a 0..1 background component. */
static uint32_t byte_of(float v) {
    if (!(v > 0)) return 0;
    if (v >= 1) return 255;
    return (uint32_t)(v * 255.0f + 0.5f);
}

/* Paint full frame f scaled to dw x dh (area average; dw <= width, dh <=
 * height) at (ox, oy) of the canvas; undrawn pixels are bg. */
static void paint(rast_frame *canvas, const rast_frame *f, uint32_t bg, int ox, int oy, int dw,
                  int dh) {
    int W = f->width, H = f->height;
    for (int y = 0; y < dh; y++) {
        int ya = (int)((long long)y * H / dh), yb = (int)((long long)(y + 1) * H / dh);
        for (int x = 0; x < dw; x++) {
            int xa = (int)((long long)x * W / dw), xb = (int)((long long)(x + 1) * W / dw);
            uint64_t sum[3] = {0, 0, 0}, n = 0;
            for (int sy = ya; sy < yb; sy++)
                for (int sx = xa; sx < xb; sx++) {
                    size_t i = (size_t)sy * (size_t)f->stride + (size_t)sx;
                    uint32_t c = f->key[i] == RAST_KEY_EMPTY ? bg : f->color[i];
                    sum[0] += c & 0xff;
                    sum[1] += (c >> 8) & 0xff;
                    sum[2] += (c >> 16) & 0xff;
                    n++;
                }
            uint32_t px = 0xff000000u;
            for (int k = 0; k < 3; k++) px |= (uint32_t)((sum[k] + n / 2) / n) << (8 * k);
            canvas->color[(size_t)(oy + y) * (size_t)canvas->stride + (size_t)(ox + x)] = px;
        }
    }
}

/* Whether f is a full width x height frame. */
static bool full_frame(const rast_frame *f, int width, int height) {
    return f->width == width && f->height == height && f->x0 == 0 && f->x1 == width && f->y0 == 0 &&
           f->ystep == 1 && f->nrows == height && f->color && f->key;
}

/* See observers.h. */
int obs_mosaic_write(const scene *s, const rast_ctx *ctx, int rows, int cols, int deal,
                     const rast_frame *final, int max_width, const char *path, char *err,
                     size_t errlen) {
    int W = rast_ctx_width(ctx), H = rast_ctx_height(ctx);
    int w, h, tw, th;
    if (!full_frame(final, W, H)) {
        snprintf(err, errlen, "%s: the composited frame is not a full %d x %d frame", path, W, H);
        return -1;
    }
    if (obs_mosaic_layout(rows, cols, W, H, max_width, &w, &h, &tw, &th)) {
        snprintf(err, errlen, "%s: %d x %d tiles do not fit %d pixels across", path, rows, cols,
                 max_width > 0 ? max_width : OBS_MOSAIC_DEFAULT_WIDTH);
        return -1;
    }
    int P = rows * cols, g = deal > 0 ? deal : SCENE_DEAL_DEFAULT;
    uint32_t bg = byte_of(s->background[0]) | byte_of(s->background[1]) << 8 |
                  byte_of(s->background[2]) << 16 | 0xff000000u;
    rast_frame canvas, node;
    uint32_t *tris = malloc((s->ntris / (size_t)P + (size_t)g + 1) * sizeof *tris);
    if (!tris || rast_frame_init(&canvas, w, h)) {
        free(tris);
        snprintf(err, errlen, "%s: out of memory for a %d x %d mosaic", path, w, h);
        return -1;
    }
    if (rast_frame_init(&node, W, H)) {
        free(tris);
        rast_frame_free(&canvas);
        snprintf(err, errlen, "%s: out of memory for a node's frame", path);
        return -1;
    }
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        canvas.color[i] = CANVAS_GREY | 0xff000000u;
        canvas.key[i] = 0; /* every canvas pixel is "drawn" */
    }
    int rc = 0;
    rast_counts cnt = {0};
    for (int r = 0; r < P && !rc; r++) {
        size_t n = scene_deal(s->ntris, P, g, r, NULL);
        scene_deal(s->ntris, P, g, r, tris);
        rast_frame_clear(&node, &cnt);
        rast_target t = {.frame = &node};
        if (rast_draw(ctx, tris, n, &t, &cnt)) {
            snprintf(err, errlen, "%s: rendering node %d's triangles failed", path, r);
            rc = -1;
            break;
        }
        int ox = MARGIN + (r % cols) * (tw + GAP), oy = MARGIN + (r / cols) * (th + GAP);
        paint(&canvas, &node, bg, ox, oy, tw, th);
        /* the node's number in the tile's corner, as large as a sixth of
         * the tile allows, at least one pixel a font pixel */
        int scale = th / 42 < 1 ? 1 : th / 42 > 4 ? 4 : th / 42;
        obs_digits_paint(&canvas, ox, oy, r, scale, 0xffffffffu, 0xff202020u);
    }
    if (!rc) {
        int gw = cols * tw + (cols - 1) * GAP, gh = rows * th + (rows - 1) * GAP;
        int fh = gh < H ? gh : H;
        int fw = (int)(((long long)fh * W + H / 2) / H);
        if (fw < 1) fw = 1;
        if (fw > W) fw = W;
        paint(&canvas, final, bg, MARGIN + gw + SEPARATION, MARGIN + (gh - fh) / 2, fw, fh);
        float none[3] = {0, 0, 0};
        if (img_write_png(path, &canvas, none, err, errlen)) rc = -1;
    }
    free(tris);
    rast_frame_free(&node);
    rast_frame_free(&canvas);
    return rc;
}

/* See observers.h. */
int obs_mosaic_run_write(const scene *s, const machine_config *mc, const char *scheme, int rows,
                         int cols, int max_width, const char *path, char *err, size_t errlen) {
    comp_config cc = {
        .s = s, .mc = mc, .rows = rows, .cols = cols, .scheme = scheme, .want_image = true};
    comp_result res;
    rast_frame img;
    if (comp_run(&cc, &res, &img, err, errlen) != COMP_OK) return -1;
    comp_result_free(&res);
    rast_ctx *ctx = rast_prepare(s, img.width, img.height, err, errlen);
    int rc = ctx ? obs_mosaic_write(s, ctx, rows, cols, 0, &img, max_width, path, err, errlen) : -1;
    rast_ctx_free(ctx);
    rast_frame_free(&img);
    return rc;
}
