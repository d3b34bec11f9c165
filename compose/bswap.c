/* bswap.c: binary swap (Ma, Painter, Hansen, Krogh 1994), sparse, a
 * baseline for P a power of two.
 *
 * Every node renders all its triangles into a full frame (cleared first).
 * Round k = 0 .. log2 P - 1: the node and its partner rank XOR 2^k hold
 * the same rectangle; it is halved across its longer side (x on a tie),
 * the lower rank keeps the first half (left or top), the other the second.
 * Each sends its partner the active pixels of the half it gives away,
 * found by scanning that half's part of the node's active bounding
 * rectangle (kept while rasterizing and merging, at no counted cost), and
 * Z-merges what it receives. log2 P messages a node; the final regions
 * are the rectangles of this k-d split.
 *
 * On the host a node's image is its sorted list of active pixels (not a
 * 512 x 512 frame per node); the counts are those of the frame the node
 * would hold.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compose/scheme.h"

typedef comp_rect rect; /* x1, y1 exclusive */

/* Halve r across its longer side: lo is the left or top half. */
static void halve(rect r, rect *lo, rect *hi) {
    *lo = *hi = r;
    if (r.x1 - r.x0 >= r.y1 - r.y0) lo->x1 = hi->x0 = r.x0 + (r.x1 - r.x0) / 2;
    else lo->y1 = hi->y0 = r.y0 + (r.y1 - r.y0) / 2;
}

/* log2 of a power of two. */
static int log2i(int p) {
    int k = 0;
    while ((1 << k) < p) k++;
    return k;
}

/* The rectangle rank ends with. */
static rect final_rect(int rank, int procs, int w, int h) {
    rect cur = {0, 0, w, h}, lo, hi;
    for (int k = 0; k < log2i(procs); k++) {
        halve(cur, &lo, &hi);
        cur = (rank >> k) & 1 ? hi : lo;
    }
    return cur;
}

/* The final map: the k-d rectangles, as blocks between every distinct x
 * boundary (comp_map_rects). */
static int bswap_regions(const comp_shared *sh, rast_regions *final, char *err, size_t n) {
    int P = sh->procs;
    rect *rs = malloc((size_t)P * sizeof *rs);
    if (!rs) {
        snprintf(err, n, "out of memory for the region map");
        return -1;
    }
    for (int i = 0; i < P; i++) rs[i] = final_rect(i, P, sh->width, sh->height);
    int rc = comp_map_rects(sh, rs, final, err, n);
    free(rs);
    return rc;
}

/* P must be a power of two. */
static int bswap_check(int rows, int cols, char *err, size_t n) {
    int p = rows * cols;
    if (p & (p - 1)) {
        snprintf(err, n, "bswap needs a power-of-two number of processors, not %d", p);
        return -1;
    }
    return 0;
}

/* Position of a record in row-major order. */
static inline int64_t pos(const rast_pixel *p, int w) { return (int64_t)p->y * w + p->x; }

/* Whether a record lies in r (x1 and y1 exclusive). */
static inline bool inside(const rast_pixel *p, rect r) {
    return p->x >= r.x0 && p->x < r.x1 && p->y >= r.y0 && p->y < r.y1;
}

/* Merge sorted lists a and b (positions unique in each) into out, the
 * smaller key winning where both have a pixel. */
static void merge_sorted(const rast_pixbuf *a, const rast_pixel *b, size_t nb, int w,
                         rast_pixbuf *out) {
    size_t i = 0, j = 0;
    while (i < a->n || j < nb) {
        if (j == nb || (i < a->n && pos(&a->px[i], w) < pos(&b[j], w))) {
            out->px[out->n++] = a->px[i++];
        } else if (i == a->n || pos(&b[j], w) < pos(&a->px[i], w)) {
            out->px[out->n++] = b[j++];
        } else {
            out->px[out->n++] = b[j].key < a->px[i].key ? b[j] : a->px[i];
            i++;
            j++;
        }
    }
}

/* Whether a final owner is me. */
static bool is_me(int owner, const void *arg) { return owner == ((const comp_node *)arg)->rank; }

/* The binary-swap node program. */
static void bswap_node(comp_node *cn) {
    comp_shared *sh = cn->sh;
    int W = sh->width, H = sh->height;
    uint64_t full = (uint64_t)W * H, npix;
    nx_mem_charge(cn->nx, comp_frame_bytes(cn, full), "full frame");
    rast_regions whole = {0};
    rast_pixbuf list, keep, give, next;
    rast_pixbuf_init(&list);
    rast_pixbuf_init(&keep);
    rast_pixbuf_init(&give);
    rast_pixbuf_init(&next);
    comp_own_map(cn, &whole);
    comp_own_pixbuf(cn, &list);
    comp_own_pixbuf(cn, &keep);
    comp_own_pixbuf(cn, &give);
    comp_own_pixbuf(cn, &next);
    if (rast_regions_blocks(&whole, W, H, 1, 1) ||
        comp_frame_cover(&cn->region, &sh->final, is_me, cn, &npix))
        comp_fail(cn, "out of host memory");

    comp_render_full(cn, &whole, &list);

    rect cur = {0, 0, W, H};
    for (int k = 0; (1 << k) < sh->procs; k++) {
        rect lo, hi;
        halve(cur, &lo, &hi);
        bool upper = (cn->rank >> k) & 1;
        rect mine = upper ? hi : lo;
        keep.n = give.n = 0;
        if (rast_pixbuf_reserve(&keep, list.n) || rast_pixbuf_reserve(&give, list.n))
            comp_fail(cn, "out of host memory");
        rect bb = {W, H, 0, 0};
        for (size_t i = 0; i < list.n; i++) {
            const rast_pixel *p = &list.px[i];
            if (inside(p, mine)) {
                keep.px[keep.n++] = *p;
                continue;
            }
            give.px[give.n++] = *p;
            if (p->x < bb.x0) bb.x0 = p->x;
            if (p->y < bb.y0) bb.y0 = p->y;
            if (p->x + 1 > bb.x1) bb.x1 = p->x + 1;
            if (p->y + 1 > bb.y1) bb.y1 = p->y + 1;
        }
        nx_set_state(cn->nx, COMP_STATE_RENDER);
        if (give.n) cn->cnt.r.pix_scanned += (uint64_t)(bb.x1 - bb.x0) * (bb.y1 - bb.y0);
        cn->cnt.pix_packed += give.n;
        comp_charge(cn);
        uint64_t mem = comp_pixel_bytes(cn, give.n);
        nx_mem_charge(cn->nx, mem, "swap buffer");

        nx_set_state(cn->nx, COMP_STATE_COMPOSE);
        int partner = cn->rank ^ (1 << k);
        comp_send_buf(cn, k + 1, partner, &give, mem, 0);
        size_t n;
        rast_pixel *px = comp_recv(cn, k + 1, &n, NULL, NULL);
        next.n = 0;
        if (rast_pixbuf_reserve(&next, keep.n + n)) comp_fail(cn, "out of host memory");
        merge_sorted(&keep, px, n, W, &next);
        cn->cnt.r.pix_merged += n;
        comp_charge(cn);
        comp_recv_done(cn, px, n);
        comp_wait_sends(cn);
        rast_pixbuf tmp = list;
        list = next;
        next = tmp;
        cur = mine;
    }
    comp_frame_put(&cn->region, list.px, list.n);
    comp_own_free(cn);
}

const comp_scheme comp_scheme_bswap = {
    .name = "bswap",
    .summary = "binary swap, sparse (active bounding rectangle), P a power of two",
    .check = bswap_check,
    .regions = bswap_regions,
    .node = bswap_node,
};
