/* scheme.h: what a composition scheme is and what the framework gives it
 * (docs/compose.md, "Adding a scheme").
 *
 * A scheme is a row of the table in registry.c: a name, a shape check, a
 * final region map (who owns each pixel at the end of the frame) and a
 * node program. The framework (frame.c) prepares the shared read-only
 * rasterizer context, deals the triangles, builds the machine, runs the
 * node programs, gathers the image from each node's `region` frame by the
 * final map, and collects the results. The shared parts live here once:
 * region maps and frames (regions.c), the fast frame scan (scan.c), pixel
 * messages with their memory and pending sends (pixmsg.c), the cost
 * charging (costs.c).
 */
#ifndef COMPOSE_SCHEME_H
#define COMPOSE_SCHEME_H

#include "compose/compose.h"
#include "machine/nx.h"

#define COMP_MAX_COST_ROWS 48 /* rows of costs.c's table, at most */

typedef struct comp_shared comp_shared;
typedef struct comp_node comp_node;

struct comp_scheme {
    const char *name;
    const char *summary;
    /* Whether the scheme runs on rows x cols; 0, or -1 with a reason. NULL:
     * any shape. */
    int (*check)(int rows, int cols, char *err, size_t errlen);
    /* Build the final owner map (owner = rank = row * cols + col) into
     * *final; 0, or -1 with a reason (e.g. an image too small). */
    int (*regions)(const comp_shared *sh, rast_regions *final, char *err, size_t errlen);
    /* The node program: render the node's triangles (comp_tri), compose,
     * leave the node's final pixels in cn->region. */
    void (*node)(comp_node *cn);
    /* Whether node programs read sh->pixel_bounds (computed for them). */
    bool pixel_bounds;
    /* Whether node programs read sh->screen_boxes (always computed). */
    bool screen_boxes;
};

/* What every node of a frame shares (read-only in node programs, except
 * the scratch frame). */
struct comp_shared {
    const scene *s;
    const rast_ctx *ctx;
    const machine_config *mc;
    /* mc's price of each row of costs.c's table (comp_costs_resolve), and
     * of a poll, which comp_charge_poll charges alone */
    machine_mcycles price[COMP_MAX_COST_ROWS];
    machine_mcycles poll_price;
    const comp_scheme *scheme;
    int rows, cols, procs, width, height;
    int deal;            /* the triangles' dealing granularity g     */
    comp_options opt;    /* defaults filled in                      */
    rast_regions final;  /* owner (rank) of every pixel             */
    rast_regions phase1; /* owner's column: first-phase partner     */
    rast_regions phase2; /* owner's row: second-phase partner       */
    /* One full host frame, always left clear, lent to a node for a stretch
     * of work that does not yield (render, then scan and pack). */
    rast_frame scratch;
    bool scratch_busy;
    comp_node *nodes;
    /* Per scene triangle, a bound on the pixels it can produce
     * (rast_pixel_bounds), for schemes that ask, on more than one node;
     * else NULL. Host work, not simulated: what a node may use to bound
     * how soon it could send. */
    uint16_t *pixel_bounds;
    /* The same bounds (each triangle's screen box in pixels, saturated at
     * 65535) for a scheme whose simulated work depends on them (hybrid);
     * else NULL. */
    uint16_t *screen_boxes;
};

/* Storage a node program owns (see owned.c): what frees it, and it. */
typedef struct comp_owned {
    void (*free_fn)(void *obj, size_t n);
    void *obj;
    size_t n;
} comp_owned;
#define COMP_MAX_OWNED 8

/* A send in flight: its id and the node memory it holds until done. */
typedef struct comp_pending {
    long id;
    uint64_t mem;
} comp_pending;

/* Line-aligned, with what a DPFS node's every turn touches first (the
 * array of nodes is allocated line-aligned): hundreds of nodes take turns,
 * so each finds its own descriptor cold. */
struct comp_node {
    _Alignas(64) comp_shared *sh;
    nx_node *nx;
    size_t ntris;        /* dealt to it (comp_tri gives them)       */
    size_t walked;       /* scene triangles its loop has stepped
                            through so far (comp_walk_to)           */
    uint64_t charged_mc; /* mcycles of cnt already charged          */
    int rank, row, col;
    comp_counts cnt;    /* cumulative                              */
    rast_frame region;  /* holds the node's final region           */
    comp_pending *pend; /* FIFO of sends in flight                 */
    size_t npend, pend_head, pend_cap;
    comp_owned owned[COMP_MAX_OWNED]; /* the program's own storage  */
    int nowned;
};

/* The k-th triangle dealt to the node (k < ntris), as scene_deal lists
 * them: computed, so that a node's turn loads no list (which the other
 * nodes' turns would have pushed out of the cache). */
static inline uint32_t comp_tri(const comp_node *cn, size_t k) {
    return (uint32_t)scene_deal_nth(cn->sh->procs, cn->sh->deal, cn->rank, k);
}

/* The node's k-th triangle as its loop over the scene reaches it. The
 * Delta's node program steps through the whole scene's triangle sequence
 * every frame and draws the triangles dealt to it (docs/reproduction.md,
 * "The walk"): the triangles stepped through since the last call, the
 * others' and this one, are counted in cnt.tris_walked. Calls come in
 * increasing k. */
uint32_t comp_walk_to(comp_node *cn, size_t k);
/* The loop's end: the rest of the scene is stepped through and counted. */
void comp_walk_end(comp_node *cn);

/* Node memory of npix frame pixels ([memory] frame_pixel_bytes each). */
uint64_t comp_frame_bytes(const comp_node *cn, uint64_t npix);

/* State labels (static strings: nx_set_state keeps the pointer). */
extern const char COMP_STATE_RENDER[];
extern const char COMP_STATE_COMPOSE[];

/* ---- costs.c ------------------------------------------------------------ */
/* Charge the node for whatever cnt gained since the last call. */
void comp_charge(comp_node *cn);
/* Count one poll and charge it, for a node whose counts are all charged
 * (just after comp_charge): the same as cnt.polls++ then comp_charge,
 * without pricing the whole table again (a DPFS node polls after every
 * triangle). */
void comp_charge_poll(comp_node *cn);

/* ---- regions.c ---------------------------------------------------------- */
/* Final maps. Blocks: R bands of rows by C strips of columns (cuts at
 * floor(i n / k)), owner = band * C + strip. Lines: row y belongs to rank
 * ((y / C) mod R) * C + y mod C. Column-banded lines: row y to column
 * y mod C; the rows of column c cut into R near-equal contiguous bands in y
 * order. 0, or -1 with a reason. */
int comp_map_blocks(const comp_shared *sh, rast_regions *m, char *err, size_t n);
int comp_map_lines(const comp_shared *sh, rast_regions *m, char *err, size_t n);
int comp_map_column_bands(const comp_shared *sh, rast_regions *m, char *err, size_t n);
/* A map with the cuts of `src` and owner f(src owner, arg). 0 or -1. */
int comp_map_derive(const rast_regions *src, rast_regions *dst,
                    int (*f)(int owner, const void *arg), const void *arg);
/* Allocate f to hold every pixel whose owner in map satisfies
 * keep(owner, arg): the columns spanning them, on the shortest arithmetic
 * progression of rows holding them. *npix gets the number of such pixels.
 * An empty set gives a frame of no rows (color and key NULL). Cleared on
 * the host, nothing counted. 0, or -1 out of memory. */
int comp_frame_cover(rast_frame *f, const rast_regions *map,
                     bool (*keep)(int owner, const void *arg), const void *arg, uint64_t *npix);
/* Pixels a frame holds. */
uint64_t comp_frame_pixels(const rast_frame *f);

/* ---- scan.c ------------------------------------------------------------- */
/* Append every active pixel of f to bufs[owner by map], except those whose
 * owner is `skip` (-1: none); with `reset`, mark each active pixel empty
 * again. Counts nothing (the scheme counts what the node would do); host
 * work is proportional to the rows and the active pixels. 0 or -1 (out of
 * memory). */
int comp_scan(rast_frame *f, const rast_regions *map, int skip, rast_pixbuf *bufs, bool reset);
/* Host-only copy of records into a frame (no counts). */
void comp_frame_put(rast_frame *f, const rast_pixel *px, size_t n);

/* ---- frame.c ------------------------------------------------------------ */
/* Lend the shared scratch frame (clear); the node must hand it back clear
 * with comp_scratch_return before it next yields. */
rast_frame *comp_scratch_take(comp_node *cn);
void comp_scratch_return(comp_node *cn);
/* The render of the full-frame schemes (DPF, direct send, binary swap):
 * all of cn's triangles into the scratch frame, cleared first (the clear
 * and the drawing counted and charged, in the Render state), then the
 * frame scanned into bufs[owner] by map and the scratch handed back clear.
 * The scan is not counted: the scheme counts pix_scanned and pix_packed as
 * its own pass does. */
void comp_render_full(comp_node *cn, const rast_regions *map, rast_pixbuf *bufs);
/* Stop the run (out of host memory, a broken invariant): sim_abort. */
void comp_fail(comp_node *cn, const char *what) __attribute__((noreturn));

/* ---- pixmsg.c ----------------------------------------------------------- */
/* Simulated bytes of n pixel records: n * [pixels] record_bytes. */
uint64_t comp_pixel_bytes(const comp_node *cn, size_t n);
/* Simulated bytes a message of records px[0 .. n) takes on the wire:
 * comp_pixel_bytes, or with --rle rle_run_bytes a run of consecutive
 * pixels along a scanline and rle_pixel_bytes a pixel; *runs gets the
 * runs (0 without --rle). */
uint64_t comp_wire_bytes(const comp_node *cn, const rast_pixel *px, size_t n, uint64_t *runs);
/* Send n records (px malloc'ed or NULL; ownership passes) to rank dest as
 * message `type`, asynchronously; one message handled. `mem` bytes of node
 * memory are released when the send completes. With more than max_pending
 * sends in flight the oldest is waited for. */
void comp_send(comp_node *cn, long type, int dest, rast_pixel *px, size_t n, uint64_t mem,
               size_t max_pending);
/* Send the records of b (then emptied) with comp_send. */
void comp_send_buf(comp_node *cn, long type, int dest, rast_pixbuf *b, uint64_t mem,
                   size_t max_pending);
/* n empty pixel buffers (no storage until their first record, see
 * rast_pixbuf_reserve). NULL out of memory. */
rast_pixbuf *comp_bufs_new(size_t n);
void comp_bufs_free(rast_pixbuf *b, size_t n);
/* Wait for every send in flight and release its memory. */
void comp_wait_sends(comp_node *cn);
/* Send n screen-space triangles (their scene indices in tris, malloc'ed
 * or NULL; ownership passes) to rank dest as message `type`, as comp_send
 * sends pixels: one message handled, n * [pixels] screen_triangle_bytes
 * simulated, held in node memory until the send completes. */
void comp_send_tris(comp_node *cn, long type, int dest, uint32_t *tris, size_t n);
/* Blocking receive of a triangle message of `type`; one message handled,
 * its size held in node memory until comp_recv_tris_done. */
uint32_t *comp_recv_tris(comp_node *cn, long type, size_t *n);
void comp_recv_tris_done(comp_node *cn, uint32_t *tris, size_t n);
/* Blocking receive of a pixel message of `type` (NX_ANY: any); one message
 * handled; its simulated size is held in node memory until comp_recv_done.
 * *n gets the record count, *type_out and *src (may be NULL) what came. */
rast_pixel *comp_recv(comp_node *cn, long type, size_t *n, long *type_out, int *src);
void comp_recv_done(comp_node *cn, rast_pixel *px, size_t n);
/* Z-merge records into a frame, counting them; every record must be in the
 * frame (a broken region map otherwise stops the run). */
void comp_merge(comp_node *cn, rast_frame *f, const rast_pixel *px, size_t n);

/* ---- owned.c -------------------------------------------------------------- */
/* A node program's own storage (buffers, maps, pixel lists), which it
 * frees at its end, outlives it when the run stops first (a deadlock, the
 * time limit, an abort: the program never resumes). Registered here, it
 * is freed by comp_own_free: the program's own call at its end, or the
 * framework's once the run is over (the program's stack, where `obj` may
 * live, is still there then). At most COMP_MAX_OWNED a node. */
void comp_own(comp_node *cn, void (*free_fn)(void *obj, size_t n), void *obj, size_t n);
/* Forget obj without freeing it (its ownership moves elsewhere). */
void comp_disown(comp_node *cn, const void *obj);
/* Free everything registered, newest first. */
void comp_own_free(comp_node *cn);
/* The usual kinds, registered: n empty pixel buffers (comp_bufs_new; NULL
 * out of memory), a region map, a pixel list, a frame. */
rast_pixbuf *comp_own_bufs(comp_node *cn, size_t n);
void comp_own_map(comp_node *cn, rast_regions *m);
void comp_own_pixbuf(comp_node *cn, rast_pixbuf *b);
void comp_own_frame(comp_node *cn, rast_frame *f);

/* ---- runahead.c ---------------------------------------------------------- */
/* The host-speed machinery of a node that polls between triangles (quiet
 * promises from pixel bounds, the next triangle prefetched): one call at
 * the top of its triangle loop. It changes no simulated number; with
 * comp_options.no_run_ahead it does nothing (runahead.c). */
typedef struct comp_ahead {
    comp_node *cn;
    const rast_pixbuf *bufs; /* the node's send buffers                 */
    size_t nbufs, cap;       /* how many, records each when full        */
    bool on;
    uint64_t tri_floor_mc; /* the least any triangle costs to draw     */
    uint64_t poll_mc;      /* a poll and its probe                     */
    uint64_t append_mc;    /* one pixel appended to a buffer           */
    size_t fill_max;       /* records in the fullest buffer, or more   */
    uint64_t seen_appended, seen_packed, seen_handled; /* counts then     */
    /* The quiet window: triangles [i, ahead) of the node's list can give
     * at most ahead_pixels < ahead_room pixels together (their pixel
     * bounds), so no buffer with ahead_room free records fills before
     * triangle `ahead` is drawn. */
    size_t ahead;
    uint64_t ahead_pixels;
    size_t ahead_room;
} comp_ahead;

/* Prepare for a loop over cn's triangles that appends to bufs[0..nbufs)
 * and ships each buffer when it holds cap records. */
void comp_ahead_init(comp_ahead *a, comp_node *cn, const rast_pixbuf *bufs, size_t nbufs,
                     size_t cap);
/* Before the node's i-th triangle (calls in increasing i, one each). */
void comp_ahead_next(comp_ahead *a, size_t i);

/* ---- sparse.c ------------------------------------------------------------- */
/* The sparse images of the swap schemes (radixk, swap23): a node's image
 * is the list of its active pixels sorted by position y * W + x. */
typedef struct comp_rect {
    int x0, y0, x1, y1; /* x1, y1 exclusive */
} comp_rect;
/* Piece j of k of r cut across its longer side (x on a tie) at
 * floor(i n / k): piece 0 is the left or top. */
comp_rect comp_rect_piece(comp_rect r, int k, int j);
/* A final map from one rectangle per rank (empty ones own nothing; the
 * rectangles must tile the image). 0, or -1 with a reason. */
int comp_map_rects(const comp_shared *sh, const comp_rect *rs, rast_regions *final, char *err,
                   size_t n);
/* Interval t of n of the positions y * W + x of a W x H image:
 * [floor(t N / n), floor((t + 1) N / n)), N = W H, into *lo, *hi. */
void comp_interval(int64_t npix, int n, int t, int64_t *lo, int64_t *hi);
/* A final map from the P intervals comp_interval cuts, interval t owned by
 * rank order[t]. 0, or -1 with a reason. */
int comp_map_intervals(const comp_shared *sh, const int *order, rast_regions *final, char *err,
                       size_t n);
/* Merge sorted list b (nb records) into sorted list *a, the smaller key
 * winning where both hold a position; *tmp is scratch, swapped with *a.
 * Host work only (the scheme counts the merge). */
void comp_sorted_merge(comp_node *cn, rast_pixbuf *a, const rast_pixel *b, size_t nb,
                       rast_pixbuf *tmp);
/* Send each group member its part of a sorted list and merge what comes
 * back: the round the swap schemes share. parts[j] holds the records for
 * member j (parts[self] is what the node keeps; the list is sorted), dest[j]
 * its rank, send[j] whether a message goes to it (empty ones too), nrecv
 * the messages to take. Counts the scan (each non-empty part's active
 * bounding rectangle, as bswap) and the packing as Render, then sends in the order self + 1, self +
 * 2, ... (mod n) with type `type`, receives nrecv messages of that type in arrival order, merges
 * each into parts[self] (counted) and waits for the sends. On return parts[self] holds the node's
 * list; the others are empty. */
void comp_swap_round(comp_node *cn, long type, int n, int self, const int *dest, const bool *send,
                     int nrecv, rast_pixbuf *parts, rast_pixbuf *tmp);

/* ---- the schemes' node programs, for their variants ---------------------- */
void comp_dpf_node(comp_node *cn);
void comp_dpfs_node(comp_node *cn);

#endif
