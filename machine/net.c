/* net.c: wormhole channels, lanes, worms and their events (model in net.h).
 *
 * Each lane (a virtual channel of a physical channel) has at most one
 * holder whose release time is not yet known, or none and a time `free_at`
 * from which it is free. A worm's release time on a channel becomes known
 * as soon as its header has taken every channel whose buffers the worm
 * could still need (net.h's window), so a header that finds a lane with a
 * known release simply books it from that time on, and one that finds
 * every lane held waits in the channel's FIFO until a holder's release is
 * known. Grants are processed from a work list, never by recursion, so
 * chains of waiting worms cost no stack.
 */
#include "machine/net.h"
#include "machine/pool.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>

typedef struct worm worm;
typedef struct flow flow;

struct worm {
    flow *f;
    worm *next_wait;   /* in a channel's FIFO                       */
    worm *next_grant;  /* in the network's work list                */
    sim_time req_at;   /* when its header asked for route[k]        */
    sim_time grant_at; /* when it got route[k]                      */
    sim_time stream;   /* S: the worm at the bottleneck bandwidth   */
    sim_time last_rel; /* release of channel released - 1           */
    uint64_t wire;     /* bytes on the wire, header included        */
    int k;             /* index in the route of the channel it wants or holds */
    int released;      /* channels [0, released) have their release */
    int window;        /* nmax: further channels whose buffers it may fill */
    bool behind;       /* its header waits behind another's tail    */
    int dq_head, dq_tail;
    unsigned mask; /* the rings below hold route index k at k & mask */
    /* per route index, in the flow's block, as rings: a worm only ever
     * uses the indices from the oldest channel it has not released
     * (at least k - 2 - window) to k, so a ring of window + 3 entries or
     * more (or of the route's length) holds them all: */
    sim_time *grant;     /* G_k, when the header took route[k]        */
    int *dq;             /* window maximum: indices, values decreasing */
    unsigned char *lane; /* lane held on route[k]                   */
};

/* One transfer's private part: its route and its worms. */
struct flow {
    net_transfer *t;
    uint64_t stream_bw; /* bottleneck bandwidth, bytes/s             */
    sim_time flit_ps;   /* one flit at stream_bw                     */
    sim_time buffer_ps; /* one lane's buffer at stream_bw            */
    sim_time injected_max, delivered_max;
    int to_inject, to_deliver; /* worms whose tail has not yet ...  */
    int len;                   /* channels in the route: hops + 2           */
    int ring;                  /* entries of each worm's rings (a power of 2) */
    /* the XY route, worked out per step (route_at) rather than stored:
     * its channels are src's injection, |dc| hops along the row, |dr|
     * along the column, dst's ejection, as slots (slot_of): the row's
     * from slot h0 on, the column's from v0 on, in steps of +-1 */
    int inj, ej, ncol;      /* slots of the end channels; ncol = |dc|   */
    int h0, v0;             /* slots of the first hop of each leg        */
    int col_step, row_step; /* +1 or -1                                  */
    worm *worms;
    flow *heap_prev, *heap_next; /* malloc()ed flows in flight       */
};

/* A lane passes from worm to worm when a tail has crossed its link (net.h):
 * the next header may enter its buffer behind that tail, but leaves it
 * only after the tail has. */
typedef struct lane {
    worm *holder;      /* granted it, its tail's crossing not known */
    sim_time free_at;  /* free from then on, when holder == NULL     */
    sim_time acq_at;   /* when the current holder got it            */
    worm *drainer;     /* has its tail in the buffer, leaving unknown */
    worm *follower;    /* holds it behind the drainer's tail         */
    sim_time drain_at; /* the last tail left the buffer then         */
    sim_time pending;  /* the follower's crossing, waiting for the
                          drainer (-1: none)                         */
} lane;

/* A channel with its first lane: one record of two cache lines, since
 * every step reads both (a large mesh's tables are far bigger than the
 * cache, and a worm walks them in order: slot_at); further lanes, when
 * there are any, in a table of their own. */
typedef struct channel {
    worm *wait_head, *wait_tail;
    sim_time link_free_at; /* the last released tail passed then     */
    net_channel_stats st;
    lane lane0;
    char pad_[128 - 3 * 8 - sizeof(net_channel_stats) - sizeof(lane)];
} channel;
_Static_assert(sizeof(channel) == 128, "a channel is two cache lines");

/* The idle-network time of a transfer depends on its hops and bytes
 * alone: net_send remembers the last few in a direct-mapped table of this
 * many entries (a power of two), since most of a frame's transfers repeat
 * a handful of sizes (empty last messages, full buffers). */
#define IDLE_MEMO 1024

typedef struct idle_memo {
    int hops; /* -1: empty */
    uint64_t bytes;
    sim_time done;
} idle_memo;

/* One-packet flows come from a pool per ring size up to 2^(this - 1)
 * entries: any route of a 128 x 128 mesh (256 channels). */
#define POOLED_RINGS 10

struct net {
    sim_engine *eng;
    net_done_fn on_injected, on_delivered; /* net_set_callbacks */
    void *owner;
    machine_config cfg;
    mesh m;
    int lanes_per; /* virtual channels per channel              */
    channel *ch;
    lane *lanes; /* lanes_per - 1 per channel: those after lane0 */
    worm *grant_head, *grant_tail;
    bool granting;
    net_totals tot;
    uint64_t in_flight;
    pool flows[POOLED_RINGS]; /* one-packet flows by log2 of the ring (size
                                 0: not used yet) */
    flow *heap_flows;         /* the others in flight, to free at the end */
    idle_memo idle[IDLE_MEMO];
};

static void process_grants(net *n);

/* Where channel (rank, port) lives in the tables: by port, and within a
 * port by rank along the rows for the row ports, the injection and the
 * ejection, and along the columns for the column ports. A worm then walks
 * its channels and lanes in memory order on both legs of its route, one
 * after the next, where ids (rank * ports + port) would put each hop on
 * a line of its own, and a large mesh's tables are far bigger than the
 * cache (host speed only: every figure is the same). */
static inline int slot_at(const mesh *m, int rank, mesh_port port) {
    int nodes = mesh_nodes(m);
    if (port == MESH_SOUTH || port == MESH_NORTH)
        return (int)port * nodes + mesh_col(m, rank) * m->rows + mesh_row(m, rank);
    return (int)port * nodes + rank;
}

/* The slot of channel id (mesh_channel's numbering). */
static inline int slot_of(const mesh *m, int id) {
    return slot_at(m, id / MESH_NPORTS, (mesh_port)(id % MESH_NPORTS));
}

/* The slot of channel k of f's route (what mesh_route lists). */
static inline int route_at(const flow *f, int k) {
    if (k == 0) return f->inj;
    if (k == f->len - 1) return f->ej;
    int h = k - 1;
    if (h < f->ncol) return f->h0 + h * f->col_step;
    return f->v0 + (h - f->ncol) * f->row_step;
}

/* Build the channel table for the partition. */
net *net_create(sim_engine *eng, const machine_config *cfg, int rows, int cols) {
    if (rows <= 0 || cols <= 0 || rows > cfg->mesh.rows || cols > cfg->mesh.cols) return NULL;
    if (cfg->net.virtual_channels < 1 || cfg->net.virtual_channels > MACHINE_MAX_LANES) return NULL;
    net *n = calloc(1, sizeof *n);
    if (!n) return NULL;
    n->eng = eng;
    n->cfg = *cfg;
    n->m = (mesh){rows, cols};
    n->lanes_per = cfg->net.virtual_channels;
    size_t nch = (size_t)mesh_channels(&n->m);
    n->ch = aligned_alloc(64, nch * sizeof *n->ch);
    size_t extra = nch * (size_t)(n->lanes_per - 1);
    n->lanes = calloc(extra ? extra : 1, sizeof *n->lanes);
    if (!n->ch || !n->lanes) {
        free(n->ch);
        free(n->lanes);
        free(n);
        return NULL;
    }
    memset(n->ch, 0, nch * sizeof *n->ch);
    for (size_t i = 0; i < nch; i++) n->ch[i].lane0.pending = -1;
    for (size_t i = 0; i < extra; i++) n->lanes[i].pending = -1;
    for (int i = 0; i < IDLE_MEMO; i++) n->idle[i].hops = -1;
    return n;
}

/* See net.h. */
void net_set_callbacks(net *n, net_done_fn injected, net_done_fn delivered, void *owner) {
    n->on_injected = injected;
    n->on_delivered = delivered;
    n->owner = owner;
}

/* Free everything, flows still in flight too (the engine that still
 * holds events for them must not be run again). */
void net_destroy(net *n) {
    if (!n) return;
    while (n->heap_flows) {
        flow *f = n->heap_flows;
        n->heap_flows = f->heap_next;
        free(f);
    }
    for (int r = 0; r < POOLED_RINGS; r++)
        if (n->flows[r].size) pool_free(&n->flows[r]);
    free(n->lanes);
    free(n->ch);
    free(n);
}

/* Delay paid once route index k is held, before asking for k+1: the
 * network interface's at the injection channel, the router's at each mesh
 * channel, nothing at the ejection channel. */
static sim_time step_delay(const net *n, int len, int k) {
    if (k == 0) return n->cfg.net.interface_delay_ps;
    return k <= len - 2 ? n->cfg.net.router_delay_ps : 0;
}

/* Put w on the work list: its next step runs from there. */
static void queue_grant(net *n, worm *w) {
    w->next_grant = NULL;
    if (n->grant_tail) n->grant_tail->next_grant = w;
    else n->grant_head = w;
    n->grant_tail = w;
}

/* Lane v of channel id. */
static lane *lane_of(net *n, int id, int v) {
    if (v == 0) return &n->ch[id].lane0;
    return &n->lanes[(size_t)id * (size_t)(n->lanes_per - 1) + (size_t)(v - 1)];
}

/* Give lane v of channel c to worm w from time `at`: it drains the
 * buffer next, at once or behind the tail still in it. */
static void take(net *n, channel *c, int v, worm *w, sim_time at) {
    lane *l = lane_of(n, (int)(c - n->ch), v);
    l->holder = w;
    l->acq_at = at;
    if (!l->drainer) l->drainer = w;
    else l->follower = w;
    c->st.wait_ps += at - w->req_at;
    w->grant_at = at;
    w->lane[(unsigned)w->k & w->mask] = (unsigned char)v;
    queue_grant(n, w);
}

/* The header of w asks for route[w->k] at `at` (now, or within the
 * header window after it): the free lane that frees first (the lowest at
 * a tie), else the channel's FIFO. A lane is only ever free while the
 * FIFO is empty (a release hands it to the head). */
static void request(net *n, worm *w, sim_time at) {
    channel *c = &n->ch[route_at(w->f, w->k)];
    w->req_at = at;
    if (!c->wait_head) {
        int id = (int)(c - n->ch), best = -1;
        sim_time best_at = 0;
        for (int v = 0; v < n->lanes_per; v++) {
            const lane *l = lane_of(n, id, v);
            if (!l->holder && (best < 0 || l->free_at < best_at)) best = v, best_at = l->free_at;
        }
        if (best >= 0) {
            sim_time f = best_at;
            take(n, c, best, w, f > w->req_at ? f : w->req_at);
            return;
        }
    }
    w->next_wait = NULL;
    if (c->wait_tail) c->wait_tail->next_wait = w;
    else c->wait_head = w;
    c->wait_tail = w;
}

/* Event: a header reaches the router where it asks for its next channel. */
static void ev_request(sim_engine *eng, void *arg, uint64_t data) {
    net *n = arg;
    request(n, (worm *)(uintptr_t)data, sim_now(eng));
    process_grants(n);
}

/* w's header asks for its next channel at q (>= now): at once when q is
 * within the header window of now (net.h; always at q == now), else in an
 * event at q. */
static void step(net *n, worm *w, sim_time q) {
    if (q - sim_now(n->eng) <= n->cfg.sim.header_window_ps) {
        request(n, w, q);
        return;
    }
    /* what the step will read, fetched now: by then dozens of events have
     * run, too few to evict it, while on a large mesh the channel has long
     * left the cache (a hint only) */
    const flow *f = w->f;
    int next = route_at(f, w->k);
    __builtin_prefetch(&n->ch[next], 1);
    __builtin_prefetch(lane_of(n, next, 0), 1);
    /* and the channels whose release that grant will work out (advance:
     * j = w->k - 1 - window, and j + 1) */
    int j = w->k - 1 - w->window;
    if (j >= w->released - 1 && j + 1 < f->len) {
        int after = route_at(f, j + 1);
        __builtin_prefetch(&n->ch[after], 1);
        __builtin_prefetch(lane_of(n, after, 0), 1);
        if (j >= 0) __builtin_prefetch(lane_of(n, route_at(f, j), 0), 1);
    }
    sim_schedule(n->eng, q, ev_request, n, (uint64_t)(uintptr_t)w);
}

/* Event: the last tail left the source. */
static void ev_injected(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    net *n = arg;
    net_transfer *t = (net_transfer *)(uintptr_t)data;
    if (n->on_injected) n->on_injected(t, t->injected_at, n->owner);
}

/* Bytes of one worm's part of a flow with rings of `ring` entries. */
static size_t worm_bytes(int ring) {
    size_t per_worm = sizeof(worm) + (size_t)ring * (sizeof(sim_time) + sizeof(int) + 1);
    return (per_worm + 7) & ~(size_t)7;
}

/* Bytes of a flow of `count` worms with rings of `ring` entries: the
 * flow, the worms, then per worm its grants, window and lanes. */
static size_t flow_bytes(int ring, int count) {
    return sizeof(flow) + (size_t)count * worm_bytes(ring);
}

/* log2 of a ring's entries, when it is a pooled size, else -1. */
static int ring_pool(int ring, int count) {
    if (count != 1) return -1;
    int r = __builtin_ctz((unsigned)ring);
    return r < POOLED_RINGS ? r : -1;
}

/* A flow of `len` channels and `count` worms with rings of `ring`
 * entries: a one-packet flow from the pool of its ring size (a run sends
 * hundreds of thousands, far fewer at once), any other from malloc.
 * Exits when out of host memory. */
static flow *take_flow(net *n, int len, int ring, int count) {
    flow *f;
    int r = ring_pool(ring, count);
    if (r >= 0) {
        if (!n->flows[r].size) pool_init(&n->flows[r], flow_bytes(ring, 1));
        f = pool_take(&n->flows[r]);
    } else {
        f = malloc(flow_bytes(ring, count));
        if (f) {
            f->heap_prev = NULL;
            f->heap_next = n->heap_flows;
            if (n->heap_flows) n->heap_flows->heap_prev = f;
            n->heap_flows = f;
        }
    }
    if (!f) sim_no_memory("a worm of %d channels", len);
    return f;
}

/* Lay a taken flow's parts out in its block. */
static void carve_flow(flow *f, int ring, int count) {
    char *p = (char *)(f + 1);
    size_t per_worm = worm_bytes(ring);
    f->worms = (worm *)p;
    char *arrays = p + (size_t)count * sizeof(worm);
    size_t arrays_each = per_worm - sizeof(worm);
    for (int i = 0; i < count; i++) {
        worm *w = &f->worms[i];
        char *a = arrays + (size_t)i * arrays_each;
        w->grant = (sim_time *)a;
        w->dq = (int *)(a + (size_t)ring * sizeof(sim_time));
        w->lane = (unsigned char *)(w->dq + ring);
    }
}

/* Give a finished flow back (to its pool, or to malloc). */
static void release_flow(net *n, flow *f) {
    int r = ring_pool(f->ring, f->t->packets);
    if (r >= 0) {
        pool_give(&n->flows[r], f);
        return;
    }
    if (f->heap_prev) f->heap_prev->heap_next = f->heap_next;
    else n->heap_flows = f->heap_next;
    if (f->heap_next) f->heap_next->heap_prev = f->heap_prev;
    free(f);
}

/* Event: the last tail reached the destination; the flow is finished. */
static void ev_delivered(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    net *n = arg;
    net_transfer *t = (net_transfer *)(uintptr_t)data;
    n->in_flight--;
    if (n->on_delivered) n->on_delivered(t, t->delivered_at, n->owner);
}

/* The window's term for T_j: the latest time the tail can leave channel
 * j's buffer that the grants of channels j+1 .. j+1+window allow (net.h),
 * from the maximum of G_m - m * buffer at the front of the deque. */
static sim_time window_term(const flow *f, const worm *w, int j) {
    int m = w->dq[(unsigned)w->dq_head & w->mask];
    return w->grant[(unsigned)m & w->mask] - (sim_time)(m - j - 1) * f->buffer_ps + w->stream -
           f->flit_ps;
}

/* Lane l of channel c is free from `at`: it passes to the FIFO's head. */
static void free_lane(net *n, channel *c, lane *l, int v, sim_time at) {
    c->st.busy_ps += at - l->acq_at;
    l->holder = NULL;
    l->free_at = at;
    worm *next = c->wait_head;
    if (next) {
        c->wait_head = next->next_wait;
        if (!c->wait_head) c->wait_tail = NULL;
        take(n, c, v, next, at > next->req_at ? at : next->req_at);
    }
}

/* w's tail has crossed the link of route[j] at `at`: the lane can pass
 * on, unless the tail before w's is still in its buffer (then it passes
 * when that one leaves). */
static void crossed(net *n, worm *w, int j, sim_time at) {
    flow *f = w->f;
    channel *c = &n->ch[route_at(f, j)];
    lane *l = lane_of(n, route_at(f, j), w->lane[(unsigned)j & w->mask]);
    assert(l->holder == w);
    c->st.bytes += w->wire;
    c->st.worms++;
    if (j < f->len - 1 && at > c->link_free_at) c->link_free_at = at;
    if (l->drainer != w) {
        l->pending = at;
    } else {
        if (l->drain_at + f->flit_ps > at) at = l->drain_at + f->flit_ps;
        at += n->cfg.net.lane_reuse_ps;
        free_lane(n, c, l, w->lane[(unsigned)j & w->mask], at);
    }
    if (j == 0) {
        if (at > f->injected_max) f->injected_max = at;
        if (--f->to_inject == 0) {
            f->t->injected_at = f->injected_max;
            sim_schedule(n->eng, f->injected_max, ev_injected, n, (uint64_t)(uintptr_t)f->t);
        }
    }
}

/* w's tail has left the buffer of route[j] at `at`: the header behind it
 * may go on. */
static void drained(net *n, worm *w, int j, sim_time at) {
    flow *f = w->f;
    lane *l = lane_of(n, route_at(f, j), w->lane[(unsigned)j & w->mask]);
    assert(l->drainer == w);
    l->drain_at = at;
    worm *g = l->follower;
    l->drainer = g;
    l->follower = NULL;
    if (!g) return;
    if (g->behind) {
        g->behind = false;
        sim_time q = g->grant_at + step_delay(n, g->f->len, g->k - 1);
        if (at + g->f->flit_ps > q) q = at + g->f->flit_ps;
        /* (a step that could run now still takes an event when there is
         * no window: the order the network has always had) */
        if (n->cfg.sim.header_window_ps > 0) step(n, g, q);
        else sim_schedule(n->eng, q, ev_request, n, (uint64_t)(uintptr_t)g);
    }
    if (l->pending >= 0) {
        sim_time p = l->pending > at + g->f->flit_ps ? l->pending : at + g->f->flit_ps;
        p += n->cfg.net.lane_reuse_ps;
        l->pending = -1;
        free_lane(n, &n->ch[route_at(f, j)], l, w->lane[(unsigned)j & w->mask], p);
    }
}

/* T_j of w (j = w->released - 1, from -1): when its tail leaves channel
 * j's buffer (for j = -1: when it is all in the injection channel's; for
 * the ejection channel: when the node has it). Then it drains channel j
 * and crosses the link of j + 1 a flit later. */
static void release(net *n, worm *w, int j) {
    flow *f = w->f;
    sim_time t;
    if (j == f->len - 1) {
        /* the node takes a flit a cycle: after the worm before */
        channel *ej = &n->ch[route_at(f, j)];
        t = w->grant[(unsigned)j & w->mask] + w->stream;
        if (w->last_rel + f->flit_ps > t) t = w->last_rel + f->flit_ps;
        if (ej->link_free_at + w->stream > t) t = ej->link_free_at + w->stream;
        ej->link_free_at = t;
    } else {
        while (w->dq[(unsigned)w->dq_head & w->mask] < j + 1) w->dq_head++;
        t = window_term(f, w, j);
        if (j >= 0 && w->last_rel + step_delay(n, f->len, j) > t)
            t = w->last_rel + step_delay(n, f->len, j);
        /* worms sharing a physical channel cross it one after the other */
        const channel *next = &n->ch[route_at(f, j + 1)];
        if (next->link_free_at + w->stream - f->flit_ps > t)
            t = next->link_free_at + w->stream - f->flit_ps;
    }
    if (t < w->grant_at) t = w->grant_at; /* never before the latest grant */
    w->last_rel = t;
    w->released = j + 2;
    if (j >= 0) drained(n, w, j, t);
    if (j + 1 < f->len) crossed(n, w, j + 1, t + f->flit_ps);
}

/* The header of w has just taken route[m]: record the grant in the
 * window, and work out what it makes known (everything once m is the
 * ejection channel). w->released - 1 is the next j of T_j. */
static void advance(net *n, worm *w, int m) {
    flow *f = w->f;
    unsigned mask = w->mask;
    w->grant[(unsigned)m & mask] = w->grant_at;
    sim_time v = w->grant_at - (sim_time)m * f->buffer_ps;
    while (w->dq_tail > w->dq_head) {
        int last = w->dq[(unsigned)(w->dq_tail - 1) & mask];
        if (w->grant[(unsigned)last & mask] - (sim_time)last * f->buffer_ps > v) break;
        w->dq_tail--;
    }
    w->dq[(unsigned)w->dq_tail++ & mask] = m;
    if (m < f->len - 1) {
        if (m - 1 - w->window >= w->released - 1) release(n, w, w->released - 1);
        return;
    }
    while (w->released - 1 < f->len) release(n, w, w->released - 1);
    n->tot.worms++;
    sim_time done = w->last_rel + n->cfg.net.interface_delay_ps;
    if (done > f->delivered_max) f->delivered_max = done;
    if (--f->to_deliver == 0) {
        net_transfer *t = f->t;
        t->delivered_at = f->delivered_max;
        n->tot.contention_ps += t->delivered_at - t->start - t->ideal_ps;
        /* nothing reads the flow again: only the transfer's callback */
        release_flow(n, f);
        sim_schedule(n->eng, t->delivered_at, ev_delivered, n, (uint64_t)(uintptr_t)t);
    }
}

/* Run the work list: each granted worm records its grant, then, unless it
 * got its ejection channel, moves its header on to ask for the next one. */
static void process_grants(net *n) {
    if (n->granting) return;
    n->granting = true;
    while (n->grant_head) {
        worm *w = n->grant_head;
        n->grant_head = w->next_grant;
        if (!n->grant_head) n->grant_tail = NULL;
        flow *f = w->f;
        int k = w->k;
        bool last = k == f->len - 1; /* read first: advance then gives the flow back */
        advance(n, w, k);
        if (last) continue;
        const lane *l = lane_of(n, route_at(f, k), w->lane[(unsigned)k & w->mask]);
        w->k++;
        if (l->drainer != w) { /* behind another tail: drained() goes on */
            w->behind = true;
            continue;
        }
        sim_time q = w->grant_at + step_delay(n, f->len, k);
        if (l->drain_at + f->flit_ps > q && l->drain_at > 0) q = l->drain_at + f->flit_ps;
        step(n, w, q);
    }
    n->granting = false;
}

/* How many packets (worms) carry a transfer of `bytes`: ceil(bytes /
 * packet_bytes), at least one; one when packet_bytes is 0 (whole-message
 * worms). Capped at INT32_MAX. */
static int packet_count(const net *n, uint64_t bytes) {
    uint64_t pb = n->cfg.net.packet_bytes;
    if (!pb || bytes <= pb) return 1;
    uint64_t c = (bytes + pb - 1) / pb;
    return c > (uint64_t)INT32_MAX ? INT32_MAX : (int)c;
}

/* Bytes of payload in packet i of the `count` (packet_count) of a
 * transfer: packet_bytes each, the rest in the last; all of `bytes` when
 * packet_bytes is 0. */
static uint64_t packet_payload(const net *n, uint64_t bytes, int i, int count) {
    uint64_t pb = n->cfg.net.packet_bytes;
    if (count == 1) return bytes;
    return i < count - 1 ? pb : bytes - pb * (uint64_t)(count - 1);
}

/* The bandwidth a worm streams at over `hops` mesh channels: the slowest
 * channel's, or less when a lane's buffer does not cover a router delay
 * (a flit can enter a buffer only once the flit a buffer ahead has left
 * it, a router delay downstream: net.h). */
static uint64_t bottleneck(const net *n, int hops) {
    uint64_t bw = n->cfg.net.injection_bandwidth;
    if (n->cfg.net.ejection_bandwidth < bw) bw = n->cfg.net.ejection_bandwidth;
    if (hops > 0 && n->cfg.net.channel_bandwidth < bw) bw = n->cfg.net.channel_bandwidth;
    sim_time d = n->cfg.net.router_delay_ps;
    uint64_t buf = n->cfg.net.flit_bytes * n->cfg.net.buffer_flits;
    if (hops > 0 && d > 0 && machine_stream_ps(buf, bw) < d) {
        unsigned __int128 lim = (unsigned __int128)buf * 1000000000000ull / (uint64_t)d;
        bw = lim ? (uint64_t)lim : 1;
    }
    return bw;
}

/* Flits of a worm of `wire` bytes, at least one; and its window: the
 * channels past one it holds whose buffers its other flits can fill,
 * floor((flits - 1) / buffer_flits). */
static int worm_window(const net *n, uint64_t wire) {
    uint64_t fb = n->cfg.net.flit_bytes;
    uint64_t flits = wire ? (wire + fb - 1) / fb : 1;
    uint64_t win = (flits - 1) / n->cfg.net.buffer_flits;
    return win > (uint64_t)INT32_MAX ? INT32_MAX : (int)win;
}

/* Closed form on an idle network (net.h): the rules of release(),
 * crossed() and drained() applied in order to the worms of one transfer on
 * a path of its own, worm i on lane i mod lanes. */
sim_time net_idle_time(const net *n, int hops, uint64_t bytes, sim_time *injected) {
    enum { SMALL = 48 };
    int len = hops + 2, count = packet_count(n, bytes), v = n->lanes_per;
    uint64_t bw = bottleneck(n, hops);
    sim_time flit = machine_stream_ps(n->cfg.net.flit_bytes, bw);
    sim_time buf = machine_stream_ps(n->cfg.net.flit_bytes * n->cfg.net.buffer_flits, bw);
    /* per lane, the latest worm's T (tail leaves) and R (lane passes on)
     * by channel; link[j]: the latest crossing of j (delivery for the
     * ejection channel); g: this worm's grants */
    sim_time small[SMALL * 8], *mem = small;
    size_t need = (size_t)(2 * v + 2) * (size_t)(len + 1);
    if (need > sizeof small / sizeof *small) {
        mem = calloc(need, sizeof *mem);
        if (!mem) sim_no_memory("an idle-time table of %d channels", len);
    } else {
        memset(small, 0, sizeof small);
    }
    sim_time *tail = mem, *pass = mem + (size_t)v * (size_t)(len + 1);
    sim_time *link = pass + (size_t)v * (size_t)(len + 1), *g = link + len + 1;
    sim_time inj = 0, done = 0;
    for (int i = 0; i < count; i++) {
        uint64_t wire = packet_payload(n, bytes, i, count) + n->cfg.net.header_bytes;
        sim_time s = machine_stream_ps(wire, bw);
        int win = worm_window(n, wire);
        bool prev = i >= v; /* a worm before on this lane */
        sim_time *mt = tail + (size_t)(i % v) * (size_t)(len + 1) + 1; /* mt[-1] = T_-1 */
        sim_time *mr = pass + (size_t)(i % v) * (size_t)(len + 1);
        for (int k = 0; k < len; k++) {
            sim_time ask = 0;
            if (k) {
                ask = g[k - 1] + step_delay(n, len, k - 1);
                if (prev && mt[k - 1] + flit > ask) ask = mt[k - 1] + flit;
            }
            g[k] = prev && mr[k] > ask ? mr[k] : ask;
        }
        sim_time last = 0;
        for (int j = -1; j < len; j++) {
            sim_time t;
            if (j == len - 1) {
                t = g[j] + s;
                if (last + flit > t) t = last + flit;
                if (i > 0 && link[j] + s > t) t = link[j] + s;
                link[j] = t;
            } else {
                t = INT64_MIN;
                for (int m = j + 1; m < len && m - j - 1 <= win; m++) {
                    sim_time x = g[m] - (sim_time)(m - j - 1) * buf + s - flit;
                    if (x > t) t = x;
                }
                if (j >= 0 && last + step_delay(n, len, j) > t) t = last + step_delay(n, len, j);
                if (i > 0 && link[j + 1] + s - flit > t) t = link[j + 1] + s - flit;
            }
            sim_time latest = g[win < len - 2 - j ? j + 1 + win : len - 1];
            if (t < latest) t = latest;
            sim_time old_t = j + 1 < len ? mt[j + 1] : 0; /* the lane's last drain */
            last = t;
            mt[j] = t;
            if (j + 1 < len) {
                sim_time r = t + flit;
                if (prev && old_t + flit > r) r = old_t + flit;
                r += n->cfg.net.lane_reuse_ps;
                if (j + 1 < len - 1 && t + flit > link[j + 1]) link[j + 1] = t + flit;
                mr[j + 1] = r;
                if (j == -1 && t + flit > inj) inj = t + flit;
            }
        }
        if (last + n->cfg.net.interface_delay_ps > done)
            done = last + n->cfg.net.interface_delay_ps;
    }
    if (mem != small) free(mem);
    if (injected) *injected = inj;
    return done;
}

/* net_idle_time(n, hops, bytes, NULL), from the table when it was asked
 * before (the same figure: the closed form is a pure function of these). */
static sim_time idle_time_memo(net *n, int hops, uint64_t bytes) {
    uint64_t h = (bytes * 0x9E3779B97F4A7C15ull) ^ ((uint64_t)hops * 0xC2B2AE3D27D4EB4Full);
    idle_memo *e = &n->idle[(h >> 32) & (IDLE_MEMO - 1)];
    if (e->hops != hops || e->bytes != bytes) {
        e->hops = hops;
        e->bytes = bytes;
        e->done = net_idle_time(n, hops, bytes, NULL);
    }
    return e->done;
}

/* Split the transfer into worms and queue them at the injection channel. */
void net_send(net *n, net_transfer *t) {
    int hops = mesh_hops(&n->m, t->src, t->dst);
    int len = hops + 2;
    int count = packet_count(n, t->bytes);
    /* the rings: window + 3 entries for the largest packet (the first),
     * one more to spare, never more than the route's channels */
    int64_t need =
        (int64_t)worm_window(n, packet_payload(n, t->bytes, 0, count) + n->cfg.net.header_bytes) +
        4;
    if (need > len) need = len;
    int ring = 1;
    while (ring < need) ring *= 2;
    flow *f = take_flow(n, len, ring, count);
    carve_flow(f, ring, count);
    f->t = t;
    f->len = len;
    f->ring = ring;
    f->stream_bw = bottleneck(n, hops);
    f->flit_ps = machine_stream_ps(n->cfg.net.flit_bytes, f->stream_bw);
    f->buffer_ps = machine_stream_ps(n->cfg.net.flit_bytes * n->cfg.net.buffer_flits, f->stream_bw);
    f->injected_max = f->delivered_max = 0;
    f->to_inject = f->to_deliver = count;
    const mesh *m = &n->m;
    int dc = mesh_col(m, t->dst) - mesh_col(m, t->src);
    int dr = mesh_row(m, t->dst) - mesh_row(m, t->src);
    f->inj = slot_at(m, t->src, MESH_INJECT);
    f->ej = slot_at(m, t->dst, MESH_EJECT);
    f->ncol = dc < 0 ? -dc : dc;
    f->col_step = dc < 0 ? -1 : 1;
    f->row_step = dr < 0 ? -1 : 1;
    f->h0 = slot_at(m, t->src, dc < 0 ? MESH_WEST : MESH_EAST);
    /* the column leg starts where the row leg ends: src's row, dst's column */
    f->v0 = slot_at(m, mesh_rank(m, mesh_row(m, t->src), mesh_col(m, t->dst)),
                    dr < 0 ? MESH_NORTH : MESH_SOUTH);

    t->start = sim_now(n->eng);
    t->hops = hops;
    t->packets = count;
    t->ideal_ps = idle_time_memo(n, hops, t->bytes);
    t->wire_bytes = t->bytes + (uint64_t)count * n->cfg.net.header_bytes;
    t->injected_at = t->delivered_at = 0;
    n->tot.transfers++;
    n->tot.wire_bytes += t->wire_bytes;
    n->in_flight++;

    for (int i = 0; i < count; i++) {
        worm *w = &f->worms[i];
        sim_time *grant = w->grant;
        int *dq = w->dq;
        unsigned char *lanes = w->lane;
        memset(w, 0, sizeof *w);
        w->grant = grant;
        w->dq = dq;
        w->lane = lanes;
        w->mask = (unsigned)ring - 1;
        w->f = f;
        w->wire = packet_payload(n, t->bytes, i, count) + n->cfg.net.header_bytes;
        w->stream = machine_stream_ps(w->wire, f->stream_bw);
        w->window = worm_window(n, w->wire);
        request(n, w, t->start);
    }
    process_grants(n);
}

const mesh *net_mesh(const net *n) { return &n->m; }
const net_channel_stats *net_channel(const net *n, int id) { return &n->ch[slot_of(&n->m, id)].st; }
const net_totals *net_stats(const net *n) { return &n->tot; }
uint64_t net_in_flight(const net *n) { return n->in_flight; }
