/* radixk.c: radix-k composition (Peterka, Goodell, Ross, Shen, Thakur,
 * SC 2009), sparse, on any number of nodes.
 *
 * P = k_0 k_1 ... k_{m-1} (the factor vector: comp_options.k, or chosen
 * from the mesh shape, comp_factors_default). A rank's digits in this
 * mixed radix (digit i = (rank / s_i) mod k_i, s_0 = 1, s_{i+1} = s_i k_i)
 * name its groups: in round i the k_i nodes that differ only in digit i
 * hold the same rectangle, which is cut into k_i pieces across its longer
 * side (x on a tie) at floor(j n / k_i); the member of digit j keeps piece
 * j. Each member sends every other member the active pixels of that
 * member's piece (a direct send within the group, empty messages too) and
 * Z-merges the k_i - 1 messages it receives. sum_i (k_i - 1) messages a
 * node; binary swap is k_i = 2 every round, and then every number is
 * bswap's. The rendering, the sparse lists and the costs are bswap's
 * (bswap.c, sparse.c).
 */
#include <stdio.h>
#include <stdlib.h>

#include "compose/scheme.h"

/* The factor vector of the frame into k; returns their count, or -1 with
 * a reason when their product is not P. */
static int factors(const comp_shared *sh, int *k, char *err, size_t n) {
    int nk = sh->opt.nk;
    if (nk) {
        for (int i = 0; i < nk; i++) k[i] = sh->opt.k[i];
    } else {
        nk = comp_factors_default(sh->rows, sh->cols, k);
    }
    int64_t prod = 1;
    for (int i = 0; i < nk && prod <= sh->procs; i++) prod *= k[i];
    if (prod != sh->procs) {
        char list[256] = "";
        size_t used = 0;
        for (int i = 0; i < nk && used < sizeof list; i++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%d", i ? "," : "", k[i]);
        snprintf(err, n, "radixk: --k %s: the factors' product must be the %d nodes (mesh %dx%d)",
                 list, sh->procs, sh->rows, sh->cols);
        return -1;
    }
    return nk;
}

/* The rectangle `rank` ends with. */
static comp_rect final_rect(int rank, const int *k, int nk, int w, int h) {
    comp_rect cur = {0, 0, w, h};
    for (int i = 0, s = 1; i < nk; s *= k[i], i++)
        cur = comp_rect_piece(cur, k[i], rank / s % k[i]);
    return cur;
}

/* The final map: every rank's rectangle. */
static int radixk_regions(const comp_shared *sh, rast_regions *final, char *err, size_t n) {
    int k[COMP_MAX_FACTORS];
    int nk = factors(sh, k, err, n);
    if (nk < 0) return -1;
    comp_rect *rs = malloc((size_t)sh->procs * sizeof *rs);
    if (!rs) {
        snprintf(err, n, "out of memory for the region map");
        return -1;
    }
    for (int i = 0; i < sh->procs; i++) rs[i] = final_rect(i, k, nk, sh->width, sh->height);
    int rc = comp_map_rects(sh, rs, final, err, n);
    free(rs);
    return rc;
}

/* Whether a final owner is me. */
static bool is_me(int owner, const void *arg) { return owner == ((const comp_node *)arg)->rank; }

/* Which piece of k each column (horizontal cut) or row of cur falls in,
 * into piece[0 .. side). */
static void piece_of(comp_rect cur, int k, int *piece, bool *across_x) {
    *across_x = cur.x1 - cur.x0 >= cur.y1 - cur.y0;
    int side = *across_x ? cur.x1 - cur.x0 : cur.y1 - cur.y0;
    for (int j = 0; j < k; j++) {
        comp_rect p = comp_rect_piece(cur, k, j);
        int a = *across_x ? p.x0 - cur.x0 : p.y0 - cur.y0;
        int b = *across_x ? p.x1 - cur.x0 : p.y1 - cur.y0;
        for (int t = a; t < b && t < side; t++) piece[t] = j;
    }
}

/* Free a plain block a node program owns. */
static void free_block(void *obj, size_t n) { (void)n, free(obj); }

/* The radix-k node program. */
static void radixk_node(comp_node *cn) {
    comp_shared *sh = cn->sh;
    int W = sh->width, H = sh->height, k[COMP_MAX_FACTORS], kmax = 1;
    char err[256];
    int nk = factors(sh, k, err, sizeof err);
    if (nk < 0) comp_fail(cn, err);
    for (int i = 0; i < nk; i++) kmax = k[i] > kmax ? k[i] : kmax;
    uint64_t npix;
    nx_mem_charge(cn->nx, comp_frame_bytes(cn, (uint64_t)W * H), "full frame");
    rast_regions whole = {0};
    rast_pixbuf tmp, list;
    rast_pixbuf_init(&tmp);
    rast_pixbuf_init(&list);
    comp_own_map(cn, &whole);
    comp_own_pixbuf(cn, &tmp);
    comp_own_pixbuf(cn, &list);
    rast_pixbuf *parts = comp_own_bufs(cn, (size_t)kmax);
    /* piece of every column or row, then each member's rank, then whether
     * it is sent to: one block, owned */
    size_t side = (size_t)(W > H ? W : H);
    int *piece = malloc((side + (size_t)kmax) * sizeof *piece + (size_t)kmax * sizeof(bool));
    if (piece) comp_own(cn, free_block, piece, 0);
    if (!parts || !piece || rast_regions_blocks(&whole, W, H, 1, 1) ||
        comp_frame_cover(&cn->region, &sh->final, is_me, cn, &npix))
        comp_fail(cn, "out of host memory");
    int *dest = piece + side;
    bool *send = (bool *)(dest + kmax);

    comp_render_full(cn, &whole, &list);

    comp_rect cur = {0, 0, W, H};
    for (int i = 0, s = 1; i < nk; s *= k[i], i++) {
        int self = cn->rank / s % k[i];
        bool across_x;
        piece_of(cur, k[i], piece, &across_x);
        for (int j = 0; j < k[i]; j++) {
            parts[j].n = 0;
            dest[j] = cn->rank + (j - self) * s;
            send[j] = j != self;
        }
        for (size_t q = 0; q < list.n; q++) {
            const rast_pixel *p = &list.px[q];
            rast_pixbuf *b = &parts[piece[across_x ? p->x - cur.x0 : p->y - cur.y0]];
            if (rast_pixbuf_reserve(b, 1)) comp_fail(cn, "out of host memory");
            b->px[b->n++] = *p;
        }
        list.n = 0;
        comp_swap_round(cn, i + 1, k[i], self, dest, send, k[i] - 1, parts, &tmp);
        rast_pixbuf t = list;
        list = parts[self];
        parts[self] = t;
        cur = comp_rect_piece(cur, k[i], self);
    }
    comp_frame_put(&cn->region, list.px, list.n);
    comp_own_free(cn);
}

const comp_scheme comp_scheme_radixk = {
    .name = "radixk",
    .summary = "radix-k, sparse: rounds of direct send in groups of k (--k 4,4,...), any P",
    .check = NULL,
    .regions = radixk_regions,
    .node = radixk_node,
};
