/* swap23.c: 2-3 swap (after Yu, Wang and Ma, SC 2008), sparse, on any
 * number of nodes.
 *
 * The image is the sequence of its N = W H positions y * W + x, and a
 * node's share at every stage an interval of it. The P ranks form a tree
 * of groups: a group of n <= 3 ranks is a leaf, whose members start with
 * the whole image; a larger one is cut into 3 near-equal runs of ranks
 * when n is an odd multiple of 3, else into 2 (so every leaf holds 2 or
 * 3 ranks). A group composes once its subgroups have: its n members then
 * hold the n intervals comp_interval cuts, given out in the order of the
 * members' current intervals (start, then subgroup), so that a member's
 * new interval lies in or beside its current one; every member sends
 * every other whose new interval meets its current one the active pixels
 * of that overlap (empty messages too) and Z-merges what it receives.
 * With P a power of two this is binary swap over intervals, with 3^k a
 * ternary swap; a group of 2 and 3 (five nodes) exchanges where the halves
 * and thirds meet the fifths. Rendering, lists, costs: bswap's (sparse.c).
 */
#include <stdio.h>
#include <stdlib.h>

#include "compose/scheme.h"

/* One group on the node's way from its leaf to the root: its ranks
 * [a, a + n), its depth (the root's is 0), each member's interval before
 * it composes ([lo, hi)) and its position in the new order. */
typedef struct level {
    int a, n, depth;
    int64_t *lo, *hi;
    int *pos;
} level;

#define SWAP23_MAX_LEVELS 48

/* The groups of one rank (all of them, when rank < 0: for the map). */
typedef struct plan {
    int rank;
    int64_t npix;
    level lv[SWAP23_MAX_LEVELS]; /* leaf first */
    int nlv;
    bool oom;
} plan;

/* Subgroups of a group of n > 3. */
static int parts_of(int n) { return n % 2 && n % 3 == 0 ? 3 : 2; }

/* A member's key for the new order. */
typedef struct member {
    int64_t lo;
    int sub, idx;
} member;

/* Order by current start, then subgroup. */
static int cmp_member(const void *x, const void *y) {
    const member *a = x, *b = y;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    return (a->sub > b->sub) - (a->sub < b->sub);
}

/* Compose group [a, a + n) at `depth` in the plan: pos[i] gets rank
 * a + i's position among the group's intervals. Records the group when
 * it holds the plan's rank. */
static void solve(plan *pl, int a, int n, int depth, int *pos) {
    int m = n <= 3 ? n : parts_of(n);
    int64_t *lo = malloc((size_t)n * sizeof *lo), *hi = malloc((size_t)n * sizeof *hi);
    member *mem = malloc((size_t)n * sizeof *mem);
    if (!lo || !hi || !mem) {
        pl->oom = true;
        free(lo), free(hi), free(mem);
        return;
    }
    for (int j = 0; j < m; j++) {
        int b = (int)((int64_t)j * n / m), s = (int)((int64_t)(j + 1) * n / m) - b;
        if (s == 1) pos[b] = 0;
        else solve(pl, a + b, s, depth + 1, pos + b);
        for (int i = b; i < b + s; i++) {
            comp_interval(pl->npix, s, pos[i], &lo[i], &hi[i]);
            mem[i] = (member){lo[i], j, i};
        }
    }
    qsort(mem, (size_t)n, sizeof *mem, cmp_member);
    for (int t = 0; t < n; t++) pos[mem[t].idx] = t;
    free(mem);
    bool mine = pl->rank >= a && pl->rank < a + n;
    int *copy = mine && n > 1 ? malloc((size_t)n * sizeof *copy) : NULL;
    if (copy && pl->nlv < SWAP23_MAX_LEVELS) {
        for (int i = 0; i < n; i++) copy[i] = pos[i];
        pl->lv[pl->nlv++] = (level){a, n, depth, lo, hi, copy};
        return;
    }
    if (mine && n > 1) pl->oom = true;
    free(copy), free(lo), free(hi);
}

/* Free what a plan holds. */
static void plan_free(void *obj, size_t n) {
    plan *pl = obj;
    (void)n;
    for (int i = 0; i < pl->nlv; i++) free(pl->lv[i].lo), free(pl->lv[i].hi), free(pl->lv[i].pos);
    pl->nlv = 0;
}

/* Whether [a0, a1) and [b0, b1) share a position. */
static bool meet(int64_t a0, int64_t a1, int64_t b0, int64_t b1) {
    return a0 < b1 && b0 < a1 && a0 < a1 && b0 < b1;
}

/* The final map: rank r holds the root's interval of position pos[r]. */
static int swap23_regions(const comp_shared *sh, rast_regions *final, char *err, size_t n) {
    int P = sh->procs;
    int *pos = malloc((size_t)P * sizeof *pos), *order = malloc((size_t)P * sizeof *order);
    plan pl = {.rank = -1, .npix = (int64_t)sh->width * sh->height};
    int rc = -1;
    if (pos && order) {
        if (P == 1) pos[0] = 0;
        else solve(&pl, 0, P, 0, pos);
        if (!pl.oom) {
            for (int r = 0; r < P; r++) order[pos[r]] = r;
            rc = comp_map_intervals(sh, order, final, err, n);
        }
    }
    if (rc && (!pos || !order || pl.oom)) snprintf(err, n, "out of memory for the region map");
    free(pos);
    free(order);
    return rc;
}

/* Whether a final owner is me. */
static bool is_me(int owner, const void *arg) { return owner == ((const comp_node *)arg)->rank; }

/* Position of a record in row-major order. */
static inline int64_t pos_of(const rast_pixel *p, int w) { return (int64_t)p->y * w + p->x; }

/* Free a plain block a node program owns. */
static void free_block(void *obj, size_t n) { (void)n, free(obj); }

/* One group's exchange: list (sorted, inside my current interval) cut by
 * the members' new intervals and swapped. */
static void compose_level(comp_node *cn, const level *L, rast_pixbuf *list, rast_pixbuf *parts,
                          int *scratch, bool *send, rast_pixbuf *tmp) {
    int64_t N = (int64_t)cn->sh->width * cn->sh->height;
    int n = L->n, self = cn->rank - L->a, nrecv = 0, *dest = scratch, *order = scratch + n;
    int64_t nlo, nhi, slo, shi;
    comp_interval(N, n, L->pos[self], &slo, &shi);
    for (int j = 0; j < n; j++) {
        dest[j] = L->a + j;
        order[L->pos[j]] = j;
        comp_interval(N, n, L->pos[j], &nlo, &nhi);
        send[j] = j != self && meet(L->lo[self], L->hi[self], nlo, nhi);
        nrecv += j != self && meet(L->lo[j], L->hi[j], slo, shi);
        parts[j].n = 0;
    }
    /* the new intervals in position order cut the sorted list in runs */
    int t = 0;
    for (size_t q = 0; q < list->n; q++) {
        int64_t p = pos_of(&list->px[q], cn->sh->width);
        while ((int64_t)(t + 1) * N / n <= p) t++;
        rast_pixbuf *b = &parts[order[t]];
        if (rast_pixbuf_reserve(b, 1)) comp_fail(cn, "out of host memory");
        b->px[b->n++] = list->px[q];
    }
    list->n = 0;
    comp_swap_round(cn, L->depth + 1, n, self, dest, send, nrecv, parts, tmp);
    rast_pixbuf x = *list;
    *list = parts[self];
    parts[self] = x;
}

/* The 2-3 swap node program. */
static void swap23_node(comp_node *cn) {
    comp_shared *sh = cn->sh;
    int W = sh->width, H = sh->height, P = sh->procs;
    uint64_t npix;
    nx_mem_charge(cn->nx, comp_frame_bytes(cn, (uint64_t)W * H), "full frame");
    plan pl = {.rank = cn->rank, .npix = (int64_t)W * H};
    rast_regions whole = {0};
    rast_pixbuf tmp, list;
    rast_pixbuf_init(&tmp);
    rast_pixbuf_init(&list);
    comp_own(cn, plan_free, &pl, 0);
    comp_own_map(cn, &whole);
    comp_own_pixbuf(cn, &tmp);
    comp_own_pixbuf(cn, &list);
    rast_pixbuf *parts = comp_own_bufs(cn, (size_t)P);
    int *scratch = malloc((size_t)P * (2 * sizeof(int) + sizeof(bool)) + sizeof(int));
    if (scratch) comp_own(cn, free_block, scratch, 0);
    if (P > 1 && scratch) solve(&pl, 0, P, 0, scratch);
    if (!parts || !scratch || pl.oom || rast_regions_blocks(&whole, W, H, 1, 1) ||
        comp_frame_cover(&cn->region, &sh->final, is_me, cn, &npix))
        comp_fail(cn, "out of host memory");
    bool *send = (bool *)(scratch + 2 * P);

    comp_render_full(cn, &whole, &list);
    for (int i = 0; i < pl.nlv; i++)
        compose_level(cn, &pl.lv[i], &list, parts, scratch, send, &tmp);
    comp_frame_put(&cn->region, list.px, list.n);
    comp_own_free(cn);
}

const comp_scheme comp_scheme_swap23 = {
    .name = "swap23",
    .summary = "2-3 swap, sparse: groups of 2 and 3 composed up a tree over intervals, any P",
    .check = NULL,
    .regions = swap23_regions,
    .node = swap23_node,
};
