/* sparse.c: what the swap schemes (radixk, swap23) share: rectangles and
 * intervals of the image, their final maps, sorted active-pixel lists and
 * the exchange round within a group (scheme.h, "sparse.c").
 */
#include <stdio.h>
#include <stdlib.h>

#include "compose/scheme.h"

/* See scheme.h. */
comp_rect comp_rect_piece(comp_rect r, int k, int j) {
    comp_rect p = r;
    if (r.x1 - r.x0 >= r.y1 - r.y0) {
        int64_t w = r.x1 - r.x0;
        p.x0 = r.x0 + (int)(j * w / k);
        p.x1 = r.x0 + (int)((j + 1) * w / k);
    } else {
        int64_t h = r.y1 - r.y0;
        p.y0 = r.y0 + (int)(j * h / k);
        p.y1 = r.y0 + (int)((j + 1) * h / k);
    }
    return p;
}

/* Compare ints for qsort. */
static int cmp_int(const void *a, const void *b) {
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Sort cuts[0..n) and drop repeats; returns the count left. */
static int unique_cuts(int *cuts, int n) {
    qsort(cuts, (size_t)n, sizeof *cuts, cmp_int);
    int u = 0;
    for (int i = 0; i < n; i++)
        if (!u || cuts[i] != cuts[u - 1]) cuts[u++] = cuts[i];
    return u;
}

/* See scheme.h. */
int comp_map_rects(const comp_shared *sh, const comp_rect *rs, rast_regions *final, char *err,
                   size_t n) {
    int P = sh->procs, W = sh->width, H = sh->height;
    int *cuts = malloc((size_t)(2 * P + 2) * sizeof *cuts);
    int32_t *own = NULL;
    int rc = -1;
    if (cuts) {
        int nc = 0;
        cuts[nc++] = 0;
        cuts[nc++] = W;
        for (int i = 0; i < P; i++)
            if (rs[i].x0 < rs[i].x1 && rs[i].y0 < rs[i].y1) {
                cuts[nc++] = rs[i].x0;
                cuts[nc++] = rs[i].x1;
            }
        int ncols = unique_cuts(cuts, nc) - 1;
        own = malloc((size_t)H * ncols * sizeof *own);
        if (own) {
            for (size_t i = 0; i < (size_t)H * ncols; i++) own[i] = -1;
            for (int i = 0; i < P; i++)
                for (int y = rs[i].y0; y < rs[i].y1; y++)
                    for (int j = 0; j < ncols; j++)
                        if (cuts[j] >= rs[i].x0 && cuts[j + 1] <= rs[i].x1)
                            own[(size_t)y * ncols + j] = i;
            rc = rast_regions_init(final, W, H, ncols, cuts, own);
        }
    }
    if (rc) snprintf(err, n, "out of memory for the region map");
    free(own);
    free(cuts);
    return rc;
}

/* See scheme.h. */
void comp_interval(int64_t npix, int n, int t, int64_t *lo, int64_t *hi) {
    *lo = (int64_t)t * npix / n;
    *hi = (int64_t)(t + 1) * npix / n;
}

/* See scheme.h. */
int comp_map_intervals(const comp_shared *sh, const int *order, rast_regions *final, char *err,
                       size_t n) {
    int P = sh->procs, W = sh->width, H = sh->height;
    int64_t N = (int64_t)W * H;
    int *cuts = malloc((size_t)(P + 2) * sizeof *cuts);
    int32_t *own = NULL;
    int rc = -1;
    if (cuts) {
        int nc = 0;
        cuts[nc++] = 0;
        cuts[nc++] = W;
        for (int t = 0; t < P; t++) cuts[nc++] = (int)((int64_t)t * N / P % W);
        int ncols = unique_cuts(cuts, nc) - 1;
        own = malloc((size_t)H * ncols * sizeof *own);
        if (own) {
            /* cells in position order, each owned by the interval holding
             * its first pixel (the cuts hold every interval's start) */
            int t = 0;
            for (int y = 0; y < H; y++)
                for (int j = 0; j < ncols; j++) {
                    int64_t p = (int64_t)y * W + cuts[j];
                    while ((int64_t)(t + 1) * N / P <= p) t++;
                    own[(size_t)y * ncols + j] = order[t];
                }
            rc = rast_regions_init(final, W, H, ncols, cuts, own);
        }
    }
    if (rc) snprintf(err, n, "out of memory for the region map");
    free(own);
    free(cuts);
    return rc;
}

/* Position of a record in row-major order. */
static inline int64_t pos(const rast_pixel *p, int w) { return (int64_t)p->y * w + p->x; }

/* See scheme.h. */
void comp_sorted_merge(comp_node *cn, rast_pixbuf *a, const rast_pixel *b, size_t nb,
                       rast_pixbuf *tmp) {
    int w = cn->sh->width;
    tmp->n = 0;
    if (rast_pixbuf_reserve(tmp, a->n + nb)) comp_fail(cn, "out of host memory merging");
    size_t i = 0, j = 0;
    rast_pixel *out = tmp->px;
    while (i < a->n || j < nb) {
        if (j == nb || (i < a->n && pos(&a->px[i], w) < pos(&b[j], w))) {
            *out++ = a->px[i++];
        } else if (i == a->n || pos(&b[j], w) < pos(&a->px[i], w)) {
            *out++ = b[j++];
        } else {
            *out++ = b[j].key < a->px[i].key ? b[j] : a->px[i];
            i++;
            j++;
        }
    }
    tmp->n = (size_t)(out - tmp->px);
    rast_pixbuf t = *a;
    *a = *tmp;
    *tmp = t;
}

/* Area of the bounding rectangle of a list's records (0 for none). */
static uint64_t bbox_area(const rast_pixbuf *b) {
    if (!b->n) return 0;
    int x0 = b->px[0].x, x1 = x0 + 1, y0 = b->px[0].y, y1 = y0 + 1;
    for (size_t i = 1; i < b->n; i++) {
        const rast_pixel *p = &b->px[i];
        if (p->x < x0) x0 = p->x;
        if (p->x + 1 > x1) x1 = p->x + 1;
        if (p->y < y0) y0 = p->y;
        if (p->y + 1 > y1) y1 = p->y + 1;
    }
    return (uint64_t)(x1 - x0) * (uint64_t)(y1 - y0);
}

/* See scheme.h. The order of charges, sends and receives is binary swap's
 * (bswap.c), so that a round of two is priced as its round is. */
void comp_swap_round(comp_node *cn, long type, int n, int self, const int *dest, const bool *send,
                     int nrecv, rast_pixbuf *parts, rast_pixbuf *tmp) {
    uint64_t packed = 0, scanned = 0;
    for (int j = 0; j < n; j++) {
        if (j == self) continue;
        if (!send[j] && parts[j].n) comp_fail(cn, "pixels for a member sent nothing");
        packed += parts[j].n;
        scanned += bbox_area(&parts[j]);
    }
    nx_set_state(cn->nx, COMP_STATE_RENDER);
    cn->cnt.r.pix_scanned += scanned;
    cn->cnt.pix_packed += packed;
    comp_charge(cn);
    nx_mem_charge(cn->nx, comp_pixel_bytes(cn, packed), "swap buffers");

    nx_set_state(cn->nx, COMP_STATE_COMPOSE);
    for (int i = 1; i < n; i++) {
        int j = (self + i) % n;
        if (send[j])
            comp_send_buf(cn, type, dest[j], &parts[j], comp_pixel_bytes(cn, parts[j].n), 0);
    }
    for (int i = 0; i < nrecv; i++) {
        size_t m;
        rast_pixel *px = comp_recv(cn, type, &m, NULL, NULL);
        comp_sorted_merge(cn, &parts[self], px, m, tmp);
        cn->cnt.r.pix_merged += m;
        comp_charge(cn);
        comp_recv_done(cn, px, m);
    }
    comp_wait_sends(cn);
}
