/* pixmsg.c: pixel messages.
 *
 * A message's host payload is an array of rast_pixel records (16 bytes on
 * the host); its simulated size is n * [pixels] record_bytes from the
 * machine file and nothing else: the type says what it is (phase, stage,
 * last of a phase), NX's envelope says who sent it. Sends are asynchronous
 * (isend) and hand the payload over (NX_GIVE); the node memory a send
 * buffer occupies stays declared until the send completes. Received
 * payloads are declared while the node holds them.
 *
 * With comp_options.rle a message travels run-length encoded: each run of
 * records that are consecutive along a scanline (same y, x one more than
 * the last record's) costs [pixels] rle_run_bytes, each record
 * rle_pixel_bytes; the sender counts the runs and records it encodes, the
 * receiver those it decodes (the host payload stays the records). Node
 * memory still holds records (the buffers are packed, then encoded as
 * they go out; a receiver decodes into records).
 */
#include <stdlib.h>

#include "compose/scheme.h"

/* Simulated bytes of n records. */
uint64_t comp_pixel_bytes(const comp_node *cn, size_t n) {
    return (uint64_t)n * cn->sh->mc->pix.record_bytes;
}

/* Runs of consecutive pixels along a scanline in px[0 .. n). */
static uint64_t count_runs(const rast_pixel *px, size_t n) {
    uint64_t runs = n > 0;
    for (size_t i = 1; i < n; i++) runs += px[i].y != px[i - 1].y || px[i].x != px[i - 1].x + 1;
    return runs;
}

/* See scheme.h. */
uint64_t comp_wire_bytes(const comp_node *cn, const rast_pixel *px, size_t n, uint64_t *runs) {
    const machine_config *mc = cn->sh->mc;
    if (!cn->sh->opt.rle) {
        *runs = 0;
        return comp_pixel_bytes(cn, n);
    }
    *runs = count_runs(px, n);
    return *runs * mc->pix.rle_run_bytes + (uint64_t)n * mc->pix.rle_pixel_bytes;
}

/* Wait for the oldest send in flight and release its memory. */
static void wait_oldest(comp_node *cn) {
    comp_pending *p = &cn->pend[cn->pend_head];
    nx_msgwait(cn->nx, p->id);
    if (p->mem) nx_mem_release(cn->nx, p->mem);
    cn->pend_head = (cn->pend_head + 1) % cn->pend_cap;
    cn->npend--;
}

/* Append a send to the FIFO (a ring that doubles when full). */
static void push_pending(comp_node *cn, long id, uint64_t mem) {
    if (cn->npend == cn->pend_cap) {
        size_t cap = cn->pend_cap ? 2 * cn->pend_cap : 16;
        comp_pending *q = malloc(cap * sizeof *q);
        if (!q) comp_fail(cn, "out of host memory for the send queue");
        for (size_t i = 0; i < cn->npend; i++) q[i] = cn->pend[(cn->pend_head + i) % cn->pend_cap];
        free(cn->pend);
        cn->pend = q;
        cn->pend_cap = cap;
        cn->pend_head = 0;
    }
    cn->pend[(cn->pend_head + cn->npend) % cn->pend_cap] = (comp_pending){id, mem};
    cn->npend++;
}

/* See scheme.h. */
void comp_send(comp_node *cn, long type, int dest, rast_pixel *px, size_t n, uint64_t mem,
               size_t max_pending) {
    uint64_t runs, wire = comp_wire_bytes(cn, px, n, &runs);
    cn->cnt.msgs_handled++;
    if (cn->sh->opt.rle) {
        cn->cnt.rle_runs_encoded += runs;
        cn->cnt.rle_pix_encoded += n;
    }
    comp_charge(cn);
    if (!n) {
        free(px);
        px = NULL;
    }
    long id = nx_isendx(cn->nx, type, px, n * sizeof *px, wire, dest, NX_GIVE);
    push_pending(cn, id, mem);
    while (max_pending && cn->npend > max_pending) wait_oldest(cn);
}

/* See scheme.h. */
void comp_send_buf(comp_node *cn, long type, int dest, rast_pixbuf *b, uint64_t mem,
                   size_t max_pending) {
    rast_pixel *px = b->px;
    size_t n = b->n;
    rast_pixbuf_init(b);
    comp_send(cn, type, dest, px, n, mem, max_pending);
}

/* See scheme.h. */
void comp_wait_sends(comp_node *cn) {
    while (cn->npend) wait_oldest(cn);
}

/* Simulated bytes of n screen-space triangles. */
static uint64_t tri_bytes(const comp_node *cn, size_t n) {
    return (uint64_t)n * cn->sh->mc->pix.screen_triangle_bytes;
}

/* See scheme.h. */
void comp_send_tris(comp_node *cn, long type, int dest, uint32_t *tris, size_t n) {
    uint64_t wire = tri_bytes(cn, n);
    cn->cnt.msgs_handled++;
    comp_charge(cn);
    if (!n) {
        free(tris);
        tris = NULL;
    }
    nx_mem_charge(cn->nx, wire, "triangle messages");
    long id = nx_isendx(cn->nx, type, tris, n * sizeof *tris, wire, dest, NX_GIVE);
    push_pending(cn, id, wire);
}

/* See scheme.h. */
uint32_t *comp_recv_tris(comp_node *cn, long type, size_t *n) {
    size_t host = 0;
    uint32_t *t = nx_crecv_take(cn->nx, type, &host);
    if (host % sizeof *t) comp_fail(cn, "a triangle message of a partial record");
    *n = host / sizeof *t;
    nx_mem_charge(cn->nx, tri_bytes(cn, *n), "received triangles");
    cn->cnt.msgs_handled++;
    comp_charge(cn);
    return t;
}

/* See scheme.h. */
void comp_recv_tris_done(comp_node *cn, uint32_t *tris, size_t n) {
    nx_mem_release(cn->nx, tri_bytes(cn, n));
    free(tris);
}

/* See scheme.h. */
rast_pixel *comp_recv(comp_node *cn, long type, size_t *n, long *type_out, int *src) {
    size_t host = 0;
    rast_pixel *px = nx_crecv_take(cn->nx, type, &host);
    if (host % sizeof *px) comp_fail(cn, "a pixel message of a partial record");
    *n = host / sizeof *px;
    if (type_out) *type_out = nx_infotype(cn->nx);
    if (src) *src = nx_infonode(cn->nx);
    nx_mem_charge(cn->nx, comp_pixel_bytes(cn, *n), "received pixels");
    cn->cnt.msgs_handled++;
    if (cn->sh->opt.rle) {
        cn->cnt.rle_runs_decoded += count_runs(px, *n);
        cn->cnt.rle_pix_decoded += *n;
    }
    comp_charge(cn);
    return px;
}

/* Free a received payload and release its node memory. */
void comp_recv_done(comp_node *cn, rast_pixel *px, size_t n) {
    nx_mem_release(cn->nx, comp_pixel_bytes(cn, n));
    free(px);
}

/* See scheme.h. */
void comp_merge(comp_node *cn, rast_frame *f, const rast_pixel *px, size_t n) {
    if (!n) return;
    if (rast_merge(f, px, n, &cn->cnt.r)) comp_fail(cn, "a merged pixel lies outside the region");
    comp_charge(cn);
}

/* See scheme.h. */
rast_pixbuf *comp_bufs_new(size_t n) {
    rast_pixbuf *b = calloc(n ? n : 1, sizeof *b);
    if (!b) return NULL;
    for (size_t i = 0; i < n; i++) rast_pixbuf_init(&b[i]);
    return b;
}

/* See scheme.h. */
void comp_bufs_free(rast_pixbuf *b, size_t n) {
    if (!b) return;
    for (size_t i = 0; i < n; i++) rast_pixbuf_free(&b[i]);
    free(b);
}
