/* hybrid.c: a sort-middle / sort-last hybrid (the paper's closing
 * proposal) on DPF's two phases and coherent blocks.
 *
 * After geometry, a triangle of the node whose screen box holds at least
 * comp_options.hybrid_box pixels (sh->screen_boxes) is big: it is not
 * rasterized here but sent, as a screen-space triangle, to the node of my
 * row that owns each column strip its pixels fall in (sort-middle); that
 * node rasterizes it into its strip. The node rasterizes its other
 * triangles into a full frame (cleared first), scans it and packs the
 * active pixels by column (sort-last). Phase 1, stage j = 1 .. C-1, along
 * my row: send column (c + j) mod C its triangles (a message of their
 * own, empty ones too) and its pixels, take what column (c - j) mod C
 * sends me, Z-merge the pixels and rasterize the triangles into my strip.
 * Phase 2 is DPF's: scan my strip by final row and exchange along my
 * column. 2 (C - 1) + (R - 1) messages a node.
 *
 * Counting: the sender pays a big triangle's geometry (fetch, transform,
 * lighting, clipping: what rast_draw counts whatever the target) and its
 * packing (triangle_pack_cycles a copy sent); the node that rasterizes it
 * pays the set-up, spans and pixels. Which strips a big triangle reaches
 * is found on the host by routing it through the column map at no counted
 * cost (a node would cut its box against the strips' bounds).
 */
#include <stdlib.h>

#include "compose/scheme.h"

/* Message types: DPF's phase * 65536 + stage for pixels, phase 3 for the
 * first phase's triangles. */
static long hybrid_type(int phase, int stage) { return (long)phase * 65536 + stage; }

/* A growing list of scene triangle indices. */
typedef struct trilist {
    uint32_t *t;
    size_t n, cap;
} trilist;

/* Append v to l; 0 or -1 out of memory. */
static int tl_push(trilist *l, uint32_t v) {
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 64;
        uint32_t *t = realloc(l->t, cap * sizeof *t);
        if (!t) return -1;
        l->t = t;
        l->cap = cap;
    }
    l->t[l->n++] = v;
    return 0;
}

/* Free n lists (owned storage). */
static void tl_free(void *obj, size_t n) {
    trilist *l = obj;
    for (size_t i = 0; l && i < n; i++) free(l[i].t);
    free(l);
}

/* The counts rast_draw adds whatever the target: the sender's part. */
static void add_geometry(rast_counts *to, const rast_counts *c) {
    to->verts_transformed += c->verts_transformed;
    to->verts_lit += c->verts_lit;
    to->light_apps += c->light_apps;
    to->light_spec_apps += c->light_spec_apps;
    to->tris_in += c->tris_in;
    to->tris_culled += c->tris_culled;
    to->tris_clipped += c->tris_clipped;
}

/* The target's part: what the node that rasterizes a sent triangle pays. */
static void add_raster(rast_counts *to, const rast_counts *c) {
    to->tris_rejected += c->tris_rejected;
    to->tris_setup += c->tris_setup;
    to->tris_rasterized += c->tris_rasterized;
    to->spans += c->spans;
    to->pix_tested += c->pix_tested;
    to->pix_written += c->pix_written;
}

/* Rasterize n sent triangles into my strip, as Render; the node then
 * goes on in state `after`. */
static void draw_sent(comp_node *cn, const uint32_t *tris, size_t n, const char *after) {
    if (!n) return;
    rast_counts c = {0};
    rast_target t = {.frame = &cn->region};
    nx_set_state(cn->nx, COMP_STATE_RENDER);
    if (rast_draw(cn->sh->ctx, tris, n, &t, &c)) comp_fail(cn, "rasterization failed");
    add_raster(&cn->cnt.r, &c);
    comp_charge(cn);
    nx_set_state(cn->nx, after);
}

/* Whether a final owner lies in my column (my first-phase strip). */
static bool in_my_column(int owner, const void *arg) {
    const comp_node *cn = arg;
    return owner % cn->sh->cols == cn->col;
}

/* Records in every buffer but `skip`. */
static uint64_t records(const rast_pixbuf *b, int n, int skip) {
    uint64_t t = 0;
    for (int i = 0; i < n; i++)
        if (i != skip) t += b[i].n;
    return t;
}

/* Render: the big triangles sorted into tl by column, the others drawn
 * into the scratch frame, which is then scanned into b1 by column. */
static void render(comp_node *cn, rast_pixbuf *b1, rast_pixbuf *route, trilist *tl) {
    comp_shared *sh = cn->sh;
    int C = sh->cols;
    nx_set_state(cn->nx, COMP_STATE_RENDER);
    rast_frame *f = comp_scratch_take(cn);
    cn->cnt.r.pix_cleared += (uint64_t)sh->width * sh->height;
    comp_charge(cn);
    rast_target tf = {.frame = f};
    rast_target tr = {.regions = &sh->phase1, .self = -1, .bufs = route};
    uint32_t idx[256]; /* small triangles, a batch at a time */
    size_t m = 0;
    for (size_t k = 0; k < cn->ntris; k++) {
        uint32_t tri = comp_walk_to(cn, k);
        if (sh->screen_boxes[tri] < sh->opt.hybrid_box) {
            idx[m++] = tri;
            if (m == sizeof idx / sizeof idx[0]) {
                if (rast_draw(sh->ctx, idx, m, &tf, &cn->cnt.r)) comp_fail(cn, "rasterization");
                m = 0;
            }
            continue;
        }
        rast_counts g = {0};
        if (rast_draw(sh->ctx, &tri, 1, &tr, &g)) comp_fail(cn, "out of host memory routing");
        add_geometry(&cn->cnt.r, &g);
        for (int c = 0; c < C; c++)
            if (route[c].n) {
                route[c].n = 0;
                if (tl_push(&tl[c], tri)) comp_fail(cn, "out of host memory");
            }
    }
    if (m && rast_draw(sh->ctx, idx, m, &tf, &cn->cnt.r)) comp_fail(cn, "rasterization failed");
    comp_walk_end(cn);
    comp_charge(cn);
    if (comp_scan(f, &sh->phase1, -1, b1, true)) comp_fail(cn, "out of host memory scanning");
    comp_scratch_return(cn);
}

/* Phase 1: triangles and pixels along my row. */
static void phase1(comp_node *cn, rast_pixbuf *b1, trilist *tl) {
    int C = cn->sh->cols;
    for (int j = 1; j < C; j++) {
        int to = (cn->col + j) % C, dest = nx_node_at(cn->nx, cn->row, to);
        comp_send_tris(cn, hybrid_type(3, j), dest, tl[to].t, tl[to].n);
        tl[to] = (trilist){0};
        comp_send_buf(cn, hybrid_type(1, j), dest, &b1[to], comp_pixel_bytes(cn, b1[to].n), 0);
        size_t n;
        rast_pixel *px = comp_recv(cn, hybrid_type(1, j), &n, NULL, NULL);
        comp_merge(cn, &cn->region, px, n);
        comp_recv_done(cn, px, n);
        uint32_t *tris = comp_recv_tris(cn, hybrid_type(3, j), &n);
        draw_sent(cn, tris, n, COMP_STATE_COMPOSE);
        comp_recv_tris_done(cn, tris, n);
        comp_wait_sends(cn);
    }
}

/* Phase 2 (DPF's): my strip's pixels along my column. */
static void phase2(comp_node *cn, rast_pixbuf *b2, uint64_t strip_pix) {
    int R = cn->sh->rows;
    nx_set_state(cn->nx, COMP_STATE_RENDER);
    if (comp_scan(&cn->region, &cn->sh->phase2, cn->row, b2, false))
        comp_fail(cn, "out of host memory scanning");
    uint64_t packed = records(b2, R, cn->row);
    cn->cnt.r.pix_scanned += strip_pix;
    cn->cnt.pix_packed += packed;
    comp_charge(cn);
    nx_mem_charge(cn->nx, comp_pixel_bytes(cn, packed), "second-phase buffers");
    nx_set_state(cn->nx, COMP_STATE_COMPOSE);
    for (int j = 1; j < R; j++) {
        int to = (cn->row + j) % R, dest = nx_node_at(cn->nx, to, cn->col);
        comp_send_buf(cn, hybrid_type(2, j), dest, &b2[to], comp_pixel_bytes(cn, b2[to].n), 0);
        size_t n;
        rast_pixel *px = comp_recv(cn, hybrid_type(2, j), &n, NULL, NULL);
        comp_merge(cn, &cn->region, px, n);
        comp_recv_done(cn, px, n);
        comp_wait_sends(cn);
    }
}

/* The hybrid node program. */
static void hybrid_node(comp_node *cn) {
    comp_shared *sh = cn->sh;
    int R = sh->rows, C = sh->cols;
    uint64_t full = (uint64_t)sh->width * sh->height, strip_pix;
    nx_mem_charge(cn->nx, comp_frame_bytes(cn, full), "full frame");
    if (comp_frame_cover(&cn->region, &sh->final, in_my_column, cn, &strip_pix))
        comp_fail(cn, "out of host memory for the strip");
    rast_pixbuf *b1 = comp_own_bufs(cn, (size_t)C), *b2 = comp_own_bufs(cn, (size_t)R);
    rast_pixbuf *route = comp_own_bufs(cn, (size_t)C);
    trilist *tl = calloc((size_t)C, sizeof *tl);
    if (tl) comp_own(cn, tl_free, tl, (size_t)C);
    if (!b1 || !b2 || !route || !tl) comp_fail(cn, "out of host memory for the buffers");

    render(cn, b1, route, tl);
    uint64_t packed = records(b1, C, cn->col);
    cn->cnt.r.pix_scanned += full;
    cn->cnt.pix_packed += packed;
    for (int c = 0; c < C; c++)
        if (c != cn->col) cn->cnt.tris_sent += tl[c].n;
    comp_charge(cn);
    nx_mem_charge(cn->nx, comp_pixel_bytes(cn, packed), "first-phase buffers");
    comp_frame_put(&cn->region, b1[cn->col].px, b1[cn->col].n);
    rast_pixbuf_free(&b1[cn->col]);
    /* my own big ones into my strip */
    draw_sent(cn, tl[cn->col].t, tl[cn->col].n, COMP_STATE_RENDER);

    nx_set_state(cn->nx, COMP_STATE_COMPOSE);
    phase1(cn, b1, tl);
    phase2(cn, b2, strip_pix);
    comp_own_free(cn);
}

const comp_scheme comp_scheme_hybrid = {
    .name = "hybrid",
    .summary = "sort-middle for triangles with big screen boxes (--hybrid-box N), sort-last "
               "(DPF) for the rest",
    .check = NULL,
    .regions = comp_map_blocks,
    .node = hybrid_node,
    .screen_boxes = true,
};
