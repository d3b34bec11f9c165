/* nx.c: the machine object and the NX-style calls (semantics in nx.h).
 *
 * Every call that looks at shared state first brings the engine to the
 * node's local clock (catch_up), so that what it sees is the network at
 * the simulated time of the call; sim_wait does not yield when the clock
 * equals now, so "check, then wait" cannot miss a wake-up; a call whose
 * answer is known already skips it (skip_sync), and so does an isend,
 * whose message reaches the network in an event at the skipped sync's
 * place (start_send). Network callbacks (delivery at the receiver,
 * injection at the sender) run in events and only move messages between
 * queues, mark requests done and signal the node's condition.
 */
#include "machine/nx.h"
#include "machine/pool.h"
#include "machine/quiet.h"

#include <inttypes.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_STATES 32
/* Sends a node may make ahead of the engine before it takes a turn again
 * (start_send): each is a message the host holds from the call on, where
 * with the turn it would hold it from the engine's arrival there. More
 * saves few turns and costs host memory (a 16,384-node Tree DPFSL frame:
 * 812 MB at 4, 838 MB at 8, 1.2 GB unbounded; docs/performance.md). */
#define SENDS_AHEAD 4

typedef struct nx_msg nx_msg;
typedef struct nx_req nx_req;

enum { TAG_UP = 0, TAG_DOWN = 1 }; /* gsync's message kinds */

struct nx_msg {
    net_transfer xfer; /* first: the callbacks cast back         */
    long type;
    bool sys;        /* gsync's own; never matches user calls  */
    bool live;       /* taken and not yet freed (machine_destroy) */
    int32_t send_id; /* the isend's id (0: csend, gsync)       */
    void *payload;
    size_t host_bytes; /* the simulated bytes are xfer.bytes      */
    nx_req *send_req;  /* completed at injection, if any         */
    nx_msg *next;      /* in a node's unexpected queue           */
    uint64_t seq;      /* for the observer (0 without one)       */
};
/* A large mesh holds millions of these at once: 128 bytes, not 192. */
_Static_assert(sizeof(nx_msg) <= 128, "nx_msg grew past 128 bytes");

enum { REQ_FREE = 0, REQ_SEND, REQ_RECV };

/* 48 bytes: a large mesh's nodes hold millions of these at once (every
 * isend's until its msgwait), so a send's and a receive's own fields
 * share their space. */
struct nx_req {
    unsigned char kind;
    bool done;
    bool take; /* receive: hand the payload over          */
    bool sys;
    union {
        int from; /* receive: -1 any                        */
        int peer; /* send: its destination, for reports     */
    };
    long type;
    union {
        uint64_t sim_bytes; /* send, for reports                   */
        struct {            /* receive                             */
            void *buf;
            size_t maxbytes;
            nx_msg *msg;  /* the matched message                    */
            nx_req *next; /* in the posted list                     */
        };
    };
};
_Static_assert(sizeof(nx_req) <= 48, "nx_req grew past 48 bytes");

/* The node's own changes of memory made at one place while its code ran
 * ahead of the engine (a skipped sync): summed, with the highest the
 * running sum reached (the first change that reached it), since nothing
 * else can come between changes at one place. */
typedef struct mem_step {
    sim_place at;
    int64_t mem, unexpected; /* net change                          */
    int64_t rise;            /* highest running sum of mem changes  */
    const char *rise_what;   /* the change that first reached it    */
} mem_step;

/* A polling node touches its descriptor on every turn, and with hundreds
 * of nodes taking turns the descriptor is cold each time: what a turn uses
 * (probe, state mark, charge) comes first, in the first lines of a
 * line-aligned struct (nx_stats begins with its per-turn counters). */
struct nx_node {
    _Alignas(64) machine *m;
    sim_proc *proc;
    nx_msg *unexp_head, *unexp_tail;
    sim_time state_since;
    int state; /* index into machine labels, -1 none     */
    int rank;
    long probe_why_type; /* the type probe_why was formatted for   */
    uint64_t declared;   /* nx_mem_charge minus release            */
    nx_stats st;
    sim_time state_ps[MAX_STATES];
    nx_program prog;
    void *arg;
    sim_cond cond;
    nx_req *posted_head, *posted_tail;
    sim_time lag_to; /* a sync skipped at this clock (skip_sync): where
                        the node's code would be running, until settled */
    mem_step *ahead; /* memory changes made ahead of the engine, in
                        order, not yet reached by it (mem_change): those
                        in [ahead_head, nahead) */
    int ahead_head, nahead, ahead_cap;
    nx_req **ids;       /* id - 1 -> request (NULL: free; &completed_send:
                           a send done, its record given back)     */
    const nx_req *held; /* the request msgwait/msgdone is in, kept whole */
    long nids, ids_cap;
    int32_t *free_ids; /* indices < ids_cap, which stays below 2^31 */
    long nfree;
    long info_type;
    int info_node;
    uint64_t info_count;
    size_t info_host;
    void *take_buf;
    void *giving;           /* an NX_GIVE payload while its send catches up */
    int sends_ahead;        /* made ahead and maybe not yet handed over, */
    sim_time ahead_sent_at; /* the latest of them at this clock          */
    size_t take_bytes;
    char probe_why[48]; /* "iprobe(...)", formatted once for a
                           polling loop (see probe_why_type)      */
};

struct machine {
    sim_engine *eng;
    machine_config cfg;
    mesh me;
    net *net;
    nx_node *nodes;
    int n;
    uint64_t ps_per_mc; /* exact ps of a thousandth cycle, or 0   */
    const char *labels[MAX_STATES];
    int nlabels;
    uint64_t live;          /* messages sent and not yet freed */
    pool msgs;              /* message records                        */
    pool reqs;              /* request records (ids)                  */
    quiet_tree quiet;       /* the nodes' quiet promises              */
    sim_time send_floor_ps; /* least time from a send call to its
                               message's arrival: the send software   */
    bool no_run_ahead;      /* machine_set_run_ahead(m, false)        */
    nx_observer obs;        /* machine_set_observer, or NULL          */
    void *obs_ud;
    uint64_t obs_seq;
};

/* ---- machine -------------------------------------------------------- */

/* The network's callbacks (below). */
static void on_injected(net_transfer *t, sim_time at, void *owner);
static void on_delivered(net_transfer *t, sim_time at, void *owner);
static void settle(nx_node *n);
static void memory_reached(nx_node *n, const sim_place *before);

/* Allocate the nodes and the network (nx.h). */
machine *machine_create(sim_engine *eng, const machine_config *cfg, int rows, int cols) {
    if (rows < 1 || cols < 1 || (uint64_t)rows * (uint64_t)cols > MACHINE_MAX_NODES) return NULL;
    machine *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->eng = eng;
    m->cfg = *cfg;
    m->me = (mesh){rows, cols};
    uint64_t d = cfg->cpu.clock_hz <= UINT64_MAX / MACHINE_MCYCLES_PER_CYCLE
                     ? cfg->cpu.clock_hz * MACHINE_MCYCLES_PER_CYCLE
                     : 0;
    m->ps_per_mc = d && 1000000000000ull % d == 0 ? 1000000000000ull / d : 0;
    m->net = net_create(eng, cfg, rows, cols);
    if (m->net) net_set_callbacks(m->net, on_injected, on_delivered, m);
    m->n = rows * cols;
    pool_init(&m->msgs, sizeof(nx_msg));
    pool_init(&m->reqs, sizeof(nx_req));
    m->nodes = m->net ? aligned_alloc(_Alignof(nx_node), (size_t)m->n * sizeof *m->nodes) : NULL;
    if (m->nodes) memset(m->nodes, 0, (size_t)m->n * sizeof *m->nodes);
    if (!m->nodes || quiet_init(&m->quiet, m->n)) {
        free(m->nodes);
        net_destroy(m->net);
        free(m);
        return NULL;
    }
    machine_mcycles floor =
        cfg->nx.send_overhead < cfg->nx.gsync_stage ? cfg->nx.send_overhead : cfg->nx.gsync_stage;
    m->send_floor_ps = machine_mcycles_to_ps(cfg, floor);
    for (int i = 0; i < m->n; i++) {
        nx_node *n = &m->nodes[i];
        n->m = m;
        n->rank = i;
        n->state = -1;
        n->info_node = -1;
        n->info_type = -1;
        n->probe_why_type = LONG_MIN; /* no type: format at the first probe */
        sim_cond_init(&n->cond);
        n->st.mem_used = n->st.mem_peak = cfg->mem.reserve_bytes + cfg->mem.program_bytes;
        n->st.mem_peak_what = "reserve and program";
    }
    return m;
}

/* A zeroed message record from the pool (a run sends tens of thousands
 * and holds a fraction at once); NULL when out of memory. */
static nx_msg *new_msg(machine *m) {
    nx_msg *msg = pool_take(&m->msgs);
    if (msg) memset(msg, 0, sizeof *msg);
    return msg;
}

/* Free a message's payload and give the record back to the pool, marked
 * no longer live (machine_destroy walks the pool for the live ones). */
static void free_msg(machine *m, nx_msg *msg) {
    m->live--;
    free(msg->payload);
    msg->live = false;
    pool_give(&m->msgs, msg);
}

/* pool_each's visit: the payload of a message still live. */
static void free_live_payload(void *rec, void *ud) {
    (void)ud;
    nx_msg *msg = rec;
    if (msg->live) free(msg->payload);
}

/* Free everything (nx.h). */
void machine_destroy(machine *m) {
    if (!m) return;
    pool_each(&m->msgs, free_live_payload, NULL);
    pool_free(&m->msgs);
    for (int i = 0; i < m->n; i++) {
        nx_node *n = &m->nodes[i];
        free(n->ids);
        free(n->ahead);
        free(n->free_ids);
        free(n->take_buf);
        free(n->giving);
    }
    pool_free(&m->reqs);
    free(m->nodes);
    quiet_free(&m->quiet);
    net_destroy(m->net);
    free(m);
}

/* Close the node's current state at its local clock. */
static void close_state(nx_node *n, sim_time now) {
    if (n->state >= 0) n->state_ps[n->state] += now - n->state_since;
    else n->st.unlabelled_ps += now - n->state_since;
}

/* A node's process: the program, then the bookkeeping of its end. */
static void node_body(sim_proc *p, void *arg) {
    nx_node *n = arg;
    (void)p;
    n->prog(n, n->arg);
    close_state(n, sim_clock(n->proc));
    n->state = -1;
    n->st.finish = sim_clock(n->proc);
    n->st.finished = true;
    quiet_set(&n->m->quiet, n->rank, SIM_NEVER); /* sends nothing more */
}

/* Spawn one node's process (nx.h); a second spawn on a node is ignored. */
void machine_spawn_node(machine *m, int rank, nx_program prog, void *arg) {
    if (rank < 0 || rank >= m->n || m->nodes[rank].proc) return;
    nx_node *n = &m->nodes[rank];
    char name[64];
    snprintf(name, sizeof name, "node %d (%d,%d)", rank, mesh_row(&m->me, rank),
             mesh_col(&m->me, rank));
    n->prog = prog;
    n->arg = arg;
    n->proc = sim_spawn(m->eng, name, node_body, n, 0);
}

/* Spawn prog on every node (nx.h); a node already spawned keeps its own. */
void machine_spawn(machine *m, nx_program prog, void *arg) {
    for (int i = 0; i < m->n; i++) machine_spawn_node(m, i, prog, arg);
}

/* Spawn prog everywhere and run the engine; returns sim_run's status. */
sim_status machine_run(machine *m, nx_program prog, void *arg) {
    machine_spawn(m, prog, arg);
    sim_status st = sim_run(m->eng);
    /* what the nodes did ahead comes after every arrival there was */
    for (int i = 0; i < m->n; i++) memory_reached(&m->nodes[i], NULL);
    return st;
}

/* The machine's own copy of the configuration. */
const machine_config *machine_cfg(const machine *m) { return &m->cfg; }
/* The partition's shape. */
const mesh *machine_mesh(const machine *m) { return &m->me; }
/* Number of nodes in the partition. */
int machine_nodes(const machine *m) { return m->n; }
/* The engine the machine runs on. */
sim_engine *machine_engine(const machine *m) { return m->eng; }
/* The machine's network (for its channel statistics). */
const net *machine_net(const machine *m) { return m->net; }
/* The node of a rank, or NULL outside the partition. */
nx_node *machine_node(machine *m, int rank) {
    return rank >= 0 && rank < m->n ? &m->nodes[rank] : NULL;
}

/* ---- results -------------------------------------------------------- */

/* The name of a call ("csend", ...), or "?" for an unknown one. */
const char *nx_call_name(nx_call c) {
    static const char *const names[] = {"csend", "crecv", "msgwait", "gsync"};
    return (unsigned)c < NX_NCALLS ? names[c] : "?";
}

/* A node's counters, owned by the machine: at the engine's place, or, for
 * the node itself, at its own (a skipped sync settled). */
const nx_stats *nx_node_stats(nx_node *n) {
    if (n->proc && sim_current(n->m->eng) == n->proc) {
        settle(n);
        memory_reached(n, NULL);
    }
    return &n->st;
}

/* Whether no node's memory peak went above node_bytes. */
bool machine_fits(const machine *m) {
    for (int i = 0; i < m->n; i++)
        if (m->nodes[i].st.mem_peak > m->cfg.mem.node_bytes) return false;
    return true;
}

/* Describe the worst node above the limit (nx.h). */
int machine_fit_report(const machine *m, char *buf, size_t len) {
    int worst = -1;
    for (int i = 0; i < m->n; i++) {
        uint64_t peak = m->nodes[i].st.mem_peak;
        if (peak > m->cfg.mem.node_bytes && (worst < 0 || peak > m->nodes[worst].st.mem_peak))
            worst = i;
    }
    if (len) buf[0] = '\0';
    if (worst < 0) return -1;
    const nx_stats *s = &m->nodes[worst].st;
    snprintf(buf, len,
             "does not fit: node %d needs %.1f MB (%.1f MB per node; "
             "peak reached with %s)",
             worst, (double)s->mem_peak / 1048576.0, (double)m->cfg.mem.node_bytes / 1048576.0,
             s->mem_peak_what);
    return worst;
}

/* The latest finish over the nodes that finished; 0 when none did. */
sim_time machine_end_time(const machine *m) {
    sim_time end = 0;
    for (int i = 0; i < m->n; i++)
        if (m->nodes[i].st.finished && m->nodes[i].st.finish > end) end = m->nodes[i].st.finish;
    return end;
}

/* Number of state labels used so far. */
int machine_state_count(const machine *m) { return m->nlabels; }
/* State label i, in order of first use; NULL out of range. */
const char *machine_state_label(const machine *m, int i) {
    return i >= 0 && i < m->nlabels ? m->labels[i] : NULL;
}
/* Time a node spent in state i; 0 out of range. */
sim_time nx_state_ps(const nx_node *n, int i) {
    return i >= 0 && i < MAX_STATES ? n->state_ps[i] : 0;
}
/* The same by label; 0 for a label never used. */
sim_time nx_state_ps_by_label(const nx_node *n, const char *label) {
    for (int i = 0; i < n->m->nlabels; i++)
        if (!strcmp(n->m->labels[i], label)) return n->state_ps[i];
    return 0;
}

/* See nx.h. */
void machine_set_observer(machine *m, nx_observer fn, void *ud) {
    m->obs = fn;
    m->obs_ud = ud;
}

/* See nx.h. */
void machine_set_run_ahead(machine *m, bool on) { m->no_run_ahead = !on; }

/* Tell the observer (which must be set) about msg. */
static void observe(machine *m, nx_event_kind kind, const nx_msg *msg, sim_time t) {
    nx_event ev = {kind,      msg->seq,        msg->xfer.src, msg->xfer.dst,
                   msg->type, msg->xfer.bytes, msg->sys,      t};
    m->obs(m->obs_ud, &ev);
}

/* ---- accessors and shared internals --------------------------------- */

/* This node's rank. */
int nx_mynode(const nx_node *n) { return n->rank; }
/* Number of nodes in the partition. */
int nx_numnodes(const nx_node *n) { return n->m->n; }
/* This node's row in the partition. */
int nx_myrow(const nx_node *n) { return mesh_row(&n->m->me, n->rank); }
/* This node's column in the partition. */
int nx_mycol(const nx_node *n) { return mesh_col(&n->m->me, n->rank); }
/* Rows of the partition. */
int nx_rows(const nx_node *n) { return n->m->me.rows; }
/* Columns of the partition. */
int nx_cols(const nx_node *n) { return n->m->me.cols; }
/* The rank at (row, col); the caller keeps them inside the partition. */
int nx_node_at(const nx_node *n, int row, int col) { return mesh_rank(&n->m->me, row, col); }
/* The machine's configuration, read-only. */
const machine_config *nx_config(const nx_node *n) { return &n->m->cfg; }
/* The node's simulated process. */
sim_proc *nx_proc(nx_node *n) { return n->proc; }
/* The node's local clock. */
sim_time nx_clock(const nx_node *n) { return sim_clock(n->proc); }

/* Bring the engine to the node's clock before looking at shared state. */
static void catch_up(nx_node *n) {
    if (sim_clock(n->proc) > sim_now(n->m->eng)) sim_sync(n->proc);
}

/* Whether a call whose answer is already known (a request completed
 * before now, a message arrived) may skip its catch_up: the node then runs
 * on ahead of the engine, as under sim_run_ahead, and remembers where the
 * skipped sync would have left it, the place of its memory changes
 * (mem_change). Not with observers, which see every call in time order,
 * nor without run-ahead. */
static bool skip_sync(nx_node *n) {
    machine *m = n->m;
    if (m->no_run_ahead || m->obs || !sim_run_ahead(n->proc, SIM_NEVER)) return false;
    n->lag_to = sim_clock(n->proc);
    return true;
}

/* Bring the engine to where a skipped sync would have left the node, for
 * an answer that depends on what arrives until then (nx_mem_fits). */
static void settle(nx_node *n) {
    if (n->lag_to > sim_now(n->m->eng)) sim_sync_to(n->proc, n->lag_to);
}

/* Apply one step of changes made ahead to the node's counters: first the
 * peak, if the step's running sum went above it, then the net change. */
static void apply_step(nx_node *n, const mem_step *s) {
    int64_t used = (int64_t)n->st.mem_used;
    if (s->rise != INT64_MIN && used + s->rise > (int64_t)n->st.mem_peak) {
        n->st.mem_peak = (uint64_t)(used + s->rise);
        n->st.mem_peak_what = s->rise_what;
    }
    n->st.mem_used = (uint64_t)(used + s->mem);
    n->st.unexpected_bytes = (uint64_t)((int64_t)n->st.unexpected_bytes + s->unexpected);
}

/* Apply one change at the engine's place: the peak if it adds above it
 * (for `what`), the counters. */
static void apply_now(nx_node *n, int64_t mem, int64_t unexpected, const char *what) {
    mem_step now = {.mem = mem, .unexpected = unexpected, .rise = mem, .rise_what = what};
    apply_step(n, &now);
}

/* Apply, in order, the changes made ahead whose place comes before
 * `before` (all of them when it is NULL): the counters are then those of
 * that place, and an arrival there adds to them. */
static void memory_reached(nx_node *n, const sim_place *before) {
    while (n->ahead_head < n->nahead &&
           (!before || sim_place_before(n->ahead[n->ahead_head].at, *before)))
        apply_step(n, &n->ahead[n->ahead_head++]);
    if (n->ahead_head == n->nahead) n->ahead_head = n->nahead = 0;
}

/* A change of the node's memory (and of its unexpected bytes) by its own
 * call, for `what` when it adds: applied at once when the node's code runs
 * at the engine's place, else kept with the place of the skipped sync it
 * runs ahead of, so that arrivals until then still come first, as they
 * would have with the turn (the peak, and what reached it, unchanged). */
static void mem_change(nx_node *n, int64_t mem, int64_t unexpected, const char *what) {
    if (n->lag_to > sim_now(n->m->eng)) {
        /* nothing to keep (an empty message's): it could not raise the
         * peak, nor change what an arrival adds to */
        if (!mem && !unexpected) return;
        sim_place at = sim_place_sync(n->proc, n->lag_to);
        mem_step *s = n->nahead > n->ahead_head ? &n->ahead[n->nahead - 1] : NULL;
        if (!s || s->at.t != at.t || s->at.rank != at.rank) {
            if (n->ahead_head > 0 && n->nahead == n->ahead_cap) {
                n->nahead -= n->ahead_head;
                memmove(n->ahead, n->ahead + n->ahead_head, (size_t)n->nahead * sizeof *n->ahead);
                n->ahead_head = 0;
            }
            if (n->nahead == n->ahead_cap) {
                int cap = n->ahead_cap ? 2 * n->ahead_cap : 4;
                mem_step *a = realloc(n->ahead, (size_t)cap * sizeof *a);
                if (!a) sim_no_memory("node %d's memory changes", n->rank);
                n->ahead = a;
                n->ahead_cap = cap;
            }
            s = &n->ahead[n->nahead++];
            *s = (mem_step){.at = at, .rise = INT64_MIN};
        }
        s->mem += mem;
        s->unexpected += unexpected;
        if (s->mem > s->rise) {
            s->rise = s->mem;
            s->rise_what = what;
        }
        return;
    }
    memory_reached(n, NULL);
    apply_now(n, mem, unexpected, what);
}

/* machine_mcycles_to_ps, without its 128-bit division when the clock
 * makes a thousandth of a cycle a whole number of picoseconds (40 MHz: 25
 * ps): then the rounded quotient is exactly mc times that number. Nodes
 * convert a charge or two per triangle. */
static inline sim_time mc_ps(const machine *m, uint64_t mc) {
    if (m->ps_per_mc && mc <= (uint64_t)INT64_MAX / m->ps_per_mc)
        return (sim_time)(mc * m->ps_per_mc);
    return machine_mcycles_to_ps(&m->cfg, mc);
}

/* Charge NX software time. */
static void nx_cpu(nx_node *n, machine_mcycles mc) {
    sim_time ps = mc_ps(n->m, mc);
    sim_charge(n->proc, ps);
    n->st.nx_cpu_ps += ps;
}

/* Block until *flag is set (the node must have caught up), timing it
 * against `call`; `why` is what a deadlock report shows. */
static void wait_flag(nx_node *n, const bool *flag, nx_call call, const char *why) {
    sim_time t0 = sim_clock(n->proc);
    while (!*flag) sim_wait(n->proc, &n->cond, SIM_NEVER, why);
    n->st.blocked_ps[call] += sim_clock(n->proc) - t0;
}

/* "type 7" or "any type", for reports. */
static const char *type_text(long type, char *buf, size_t len) {
    if (type == NX_ANY) snprintf(buf, len, "any type");
    else snprintf(buf, len, "type %ld", type);
    return buf;
}

/* ---- requests and ids ----------------------------------------------- */

/* What the id of an isend maps to once the send is done and nobody holds
 * its request: the record goes back to the pool at injection, since a
 * frame's sends are waited for only at its end, and a large mesh would
 * hold millions of them (never written: release_id leaves it alone). */
static nx_req completed_send = {.kind = REQ_SEND, .done = true};

/* A fresh request with an id (> 0). */
static nx_req *alloc_req(nx_node *n, long *id) {
    long k;
    if (n->nfree) {
        k = n->free_ids[--n->nfree];
        if (!n->ids[k]) {
            n->ids[k] = pool_take(&n->m->reqs);
            if (!n->ids[k]) sim_no_memory("node %d's requests", n->rank);
        }
    } else {
        if (n->nids == n->ids_cap) {
            long cap = n->ids_cap ? n->ids_cap * 2 : 16;
            if (cap > INT32_MAX) sim_no_memory("node %d's request ids", n->rank);
            nx_req **ids = realloc(n->ids, (size_t)cap * sizeof *ids);
            int32_t *fr = realloc(n->free_ids, (size_t)cap * sizeof *fr);
            if (!ids || !fr) sim_no_memory("node %d's request ids", n->rank);
            n->ids = ids;
            n->free_ids = fr;
            n->ids_cap = cap;
        }
        k = n->nids++;
        n->ids[k] = pool_take(&n->m->reqs);
        if (!n->ids[k]) sim_no_memory("node %d's requests", n->rank);
    }
    memset(n->ids[k], 0, sizeof(nx_req));
    *id = k + 1;
    return n->ids[k];
}

/* The request of an id, or abort the run for an id not in use. */
static nx_req *lookup(nx_node *n, long id, const char *call) {
    if (id < 1 || id > n->nids || !n->ids[id - 1] || n->ids[id - 1]->kind == REQ_FREE)
        sim_abort(n->proc, "%s: node %d has no message id %ld", call, n->rank, id);
    return n->ids[id - 1];
}

/* Free an id (of a completed request) for reuse. */
static void release_id(nx_node *n, long id) {
    if (n->ids[id - 1] == &completed_send) n->ids[id - 1] = NULL; /* no record */
    else n->ids[id - 1]->kind = REQ_FREE;
    n->free_ids[n->nfree++] = (int32_t)(id - 1);
}

/* Whether msg suits a receive of `type` (NX_ANY: any) from `from` (-1:
 * any), gsync's own messages only matching gsync's receives. */
static bool matches(long type, int from, bool sys, const nx_msg *msg) {
    return msg->sys == sys && (type == NX_ANY || type == msg->type) &&
           (from < 0 || from == msg->xfer.src);
}

/* The earliest arrived unexpected message that matches, and the one
 * before it in the queue (NULL: it is the first) in *prev. */
static nx_msg *find_unexpected(const nx_node *n, long type, int from, bool sys, nx_msg **prev) {
    *prev = NULL;
    for (nx_msg *msg = n->unexp_head; msg; *prev = msg, msg = msg->next)
        if (matches(type, from, sys, msg)) return msg;
    return NULL;
}

/* Unlink msg (found after prev) from the unexpected queue and release its
 * memory. */
static void take_unexpected(nx_node *n, nx_msg *msg, nx_msg *prev) {
    if (prev) prev->next = msg->next;
    else n->unexp_head = msg->next;
    if (n->unexp_tail == msg) n->unexp_tail = prev;
    if (!msg->sys) mem_change(n, -(int64_t)msg->xfer.bytes, -(int64_t)msg->xfer.bytes, NULL);
}

/* Append a receive to the node's posted list (matched in posting order). */
static void post(nx_node *n, nx_req *r) {
    r->next = NULL;
    if (n->posted_tail) n->posted_tail->next = r;
    else n->posted_head = r;
    n->posted_tail = r;
}

/* ---- network callbacks (events) ------------------------------------- */

/* The last byte left the sender: a csend returns, an isend completes. */
static void on_injected(net_transfer *t, sim_time at, void *owner) {
    (void)at;
    machine *m = owner;
    nx_msg *msg = (nx_msg *)t;
    nx_req *r = msg->send_req;
    msg->send_req = NULL;
    if (r) {
        r->done = true;
        nx_node *n = &m->nodes[t->src];
        if (msg->send_id && n->held != r) {
            n->ids[msg->send_id - 1] = &completed_send;
            pool_give(&m->reqs, r);
        }
        sim_signal_all(m->eng, &n->cond);
    }
}

/* The message is at the receiver: hand it to the first matching posted
 * receive, or queue it as unexpected (counted in memory). */
static void on_delivered(net_transfer *t, sim_time at, void *owner) {
    nx_msg *msg = (nx_msg *)t;
    machine *m = owner;
    nx_node *n = &m->nodes[t->dst];
    m->nodes[t->src].st.contention_ps += at - t->start - t->ideal_ps;
    /* a promise holds only until a message reaches the node */
    if (quiet_of(&m->quiet, t->dst)) quiet_set(&m->quiet, t->dst, 0);
    if (m->obs) observe(m, NX_EV_ARRIVE, msg, at);
    nx_req *prev = NULL;
    for (nx_req *r = n->posted_head; r; prev = r, r = r->next) {
        if (!matches(r->type, r->from, r->sys, msg)) continue;
        if (prev) prev->next = r->next;
        else n->posted_head = r->next;
        if (n->posted_tail == r) n->posted_tail = prev;
        r->msg = msg;
        r->done = true;
        sim_signal_all(m->eng, &n->cond);
        return;
    }
    /* what the node did ahead at places before this one comes first */
    if (n->ahead_head < n->nahead) {
        sim_place here = sim_place_now(m->eng);
        memory_reached(n, &here);
    }
    msg->next = NULL;
    if (n->unexp_tail) n->unexp_tail->next = msg;
    else n->unexp_head = msg;
    n->unexp_tail = msg;
    if (!msg->sys) {
        apply_now(n, (int64_t)msg->xfer.bytes, (int64_t)msg->xfer.bytes, "unexpected messages");
        if (n->st.unexpected_bytes > n->st.unexpected_peak)
            n->st.unexpected_peak = n->st.unexpected_bytes;
    }
}

/* ---- sends ---------------------------------------------------------- */

/* Offer a message to the network now: from then on it is live (iprobe's
 * "no message anywhere" counts it). */
static void hand_over(machine *m, nx_msg *msg) {
    m->live++;
    net_send(m->net, &msg->xfer);
}

/* Event: a send made ahead of the engine reaches the network, at the
 * place of the sync it skipped (start_send). */
static void ev_hand_over(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    hand_over(arg, (nx_msg *)(uintptr_t)data);
}

/* Charge the send software, catch up, and offer the message to the
 * network; `r` (may be NULL) completes at injection. */
static void start_send(nx_node *n, nx_req *r, long id, long type, void *buf, size_t host_bytes,
                       uint64_t sim_bytes, int dest, int flags, bool sys, const char *call) {
    machine *m = n->m;
    if (dest < 0 || dest >= m->n)
        sim_abort(n->proc,
                  "%s: node %d sends to node %d, outside the %d-node "
                  "partition",
                  call, n->rank, dest, m->n);
    if (type < 0)
        sim_abort(n->proc, "%s: node %d: message type %ld is negative", call, n->rank, type);
    if (host_bytes && !buf)
        sim_abort(n->proc, "%s: node %d: %zu payload bytes at NULL", call, n->rank, host_bytes);
    if (sim_clock(n->proc) < quiet_of(&m->quiet, n->rank))
        sim_abort(n->proc,
                  "%s: node %d sends at %lld ps, inside the quiet period "
                  "it promised (to %lld ps)",
                  call, n->rank, (long long)sim_clock(n->proc),
                  (long long)quiet_of(&m->quiet, n->rank));
    if (sys) nx_cpu(n, m->cfg.nx.gsync_stage);
    else nx_cpu(n, m->cfg.nx.send_overhead + m->cfg.nx.send_byte * sim_bytes);
    /* The send reads nothing the network has done: an isend ahead of the
     * engine hands the message over in an event at the place the node's
     * sync would have resumed it, and the node goes on without the turn
     * (a csend waits at once, and takes the turn then). Otherwise the
     * machine holds a given payload from the call on: a run stopped while
     * the send catches up frees it with the machine. */
    if (sim_now(m->eng) >= n->ahead_sent_at) n->sends_ahead = 0; /* all handed over */
    bool ahead =
        id && n->sends_ahead < SENDS_AHEAD && sim_clock(n->proc) > sim_now(m->eng) && skip_sync(n);
    if (ahead) {
        n->sends_ahead++;
        n->ahead_sent_at = sim_clock(n->proc);
    } else {
        n->giving = flags & NX_GIVE ? buf : NULL;
        catch_up(n);
        n->giving = NULL;
    }

    nx_msg *msg = new_msg(m);
    if (!msg) sim_no_memory("a message of node %d", n->rank);
    msg->live = true;
    msg->type = type;
    msg->sys = sys;
    msg->host_bytes = host_bytes;
    if (host_bytes) {
        if (flags & NX_GIVE) {
            msg->payload = buf;
        } else {
            msg->payload = malloc(host_bytes);
            if (!msg->payload) sim_no_memory("a message's %zu payload bytes", host_bytes);
            memcpy(msg->payload, buf, host_bytes);
        }
    } else if (flags & NX_GIVE) {
        free(buf);
    }

    if (r) {
        r->kind = REQ_SEND;
        r->done = false;
        r->type = type;
        r->peer = dest;
        r->sim_bytes = sim_bytes;
    }
    msg->send_req = r;
    msg->send_id = (int32_t)id;
    msg->xfer.src = n->rank;
    msg->xfer.dst = dest;
    msg->xfer.bytes = sim_bytes;
    if (sys) {
        n->st.sys_msgs++;
    } else {
        n->st.msgs_sent++;
        n->st.bytes_sent += sim_bytes;
    }
    if (m->obs) {
        msg->seq = ++m->obs_seq;
        observe(m, NX_EV_SEND, msg, sim_clock(n->proc));
    }
    if (ahead) sim_schedule_ahead(n->proc, ev_hand_over, m, (uint64_t)(uintptr_t)msg);
    else hand_over(m, msg);
}

/* Blocking send with separate host and simulated sizes (NX_COPY/NX_GIVE);
 * aborts the run on a bad destination, type or buffer. */
void nx_csendx(nx_node *n, long type, void *buf, size_t host_bytes, uint64_t sim_bytes, int dest,
               int flags) {
    nx_req r = {0};
    start_send(n, &r, 0, type, buf, host_bytes, sim_bytes, dest, flags, false, "csend");
    char why[96];
    snprintf(why, sizeof why, "csend(type %ld, %" PRIu64 " bytes to node %d)", type, sim_bytes,
             dest);
    wait_flag(n, &r.done, NX_CALL_CSEND, why);
}

/* Blocking send of a copy of buf; aborts as nx_csendx. */
void nx_csend(nx_node *n, long type, const void *buf, size_t bytes, int dest) {
    nx_csendx(n, type, (void *)buf, bytes, bytes, dest, NX_COPY);
}

/* nx_csendx without the wait: returns the id that completes at injection;
 * aborts as nx_csendx. */
long nx_isendx(nx_node *n, long type, void *buf, size_t host_bytes, uint64_t sim_bytes, int dest,
               int flags) {
    long id;
    nx_req *r = alloc_req(n, &id);
    start_send(n, r, id, type, buf, host_bytes, sim_bytes, dest, flags, false, "isend");
    return id;
}

/* Asynchronous send of a copy of buf; returns its id; aborts as nx_csendx. */
long nx_isend(nx_node *n, long type, const void *buf, size_t bytes, int dest) {
    return nx_isendx(n, type, (void *)buf, bytes, bytes, dest, NX_COPY);
}

/* ---- receives ------------------------------------------------------- */

/* Hand the payload of the last _take receive over to the caller. */
void *nx_take_payload(nx_node *n, size_t *host_bytes) {
    void *p = n->take_buf;
    if (host_bytes) *host_bytes = n->take_bytes;
    n->take_buf = NULL;
    n->take_bytes = 0;
    return p;
}

/* Finish a receive of msg: charge the receive software, record the info,
 * copy or hand over the payload, free the message. Returns host bytes. */
static size_t complete_recv(nx_node *n, nx_msg *msg, void *buf, size_t maxbytes, bool take,
                            const char *call) {
    machine *m = n->m;
    size_t host = msg->host_bytes;
    if (m->obs) observe(m, NX_EV_RECV, msg, sim_clock(n->proc));
    if (msg->sys) {
        nx_cpu(n, m->cfg.nx.gsync_stage);
        n->st.sys_msgs++;
        free_msg(m, msg);
        return 0;
    }
    nx_cpu(n, m->cfg.nx.recv_overhead + m->cfg.nx.recv_byte * msg->xfer.bytes);
    n->info_type = msg->type;
    n->info_node = msg->xfer.src;
    n->info_count = msg->xfer.bytes;
    n->info_host = host;
    n->st.msgs_recv++;
    n->st.bytes_recv += msg->xfer.bytes;
    if (take) {
        free(n->take_buf);
        n->take_buf = msg->payload;
        n->take_bytes = host;
        msg->payload = NULL;
    } else if (host) {
        if (host > maxbytes)
            sim_abort(n->proc,
                      "%s: node %d: a message of %zu bytes (type %ld from "
                      "node %d) does not fit a buffer of %zu bytes",
                      call, n->rank, host, msg->type, msg->xfer.src, maxbytes);
        memcpy(buf, msg->payload, host);
    }
    free_msg(m, msg);
    return host;
}

/* A blocking receive: an arrived message, or post and wait for one. A
 * NULL `why` stands for "crecv(TYPE)", written only when the call waits. */
static size_t recv_blocking(nx_node *n, long type, int from, bool sys, void *buf, size_t maxbytes,
                            bool take, nx_call call, const char *why) {
    /* A message that has arrived already is the one a catch_up would find
     * first, after the same one (arrivals only append): the node takes it
     * on ahead, or after the turn when it may not skip it. */
    nx_msg *prev = NULL, *msg = NULL;
    if (sim_clock(n->proc) > sim_now(n->m->eng) && n->unexp_head)
        msg = find_unexpected(n, type, from, sys, &prev);
    if (!msg || !skip_sync(n)) {
        catch_up(n);
        if (!msg) msg = find_unexpected(n, type, from, sys, &prev);
    }
    if (msg) {
        take_unexpected(n, msg, prev);
    } else {
        char text[64], t[32];
        if (!why) {
            snprintf(text, sizeof text, "crecv(%s)", type_text(type, t, sizeof t));
            why = text;
        }
        nx_req r = {0};
        r.kind = REQ_RECV;
        r.type = type;
        r.from = from;
        r.sys = sys;
        post(n, &r);
        wait_flag(n, &r.done, call, why);
        msg = r.msg;
    }
    return complete_recv(n, msg, buf, maxbytes, take, nx_call_name(call));
}

/* Check a receive's type argument. */
static void check_recv_type(nx_node *n, long type, const char *call) {
    if (type < NX_ANY)
        sim_abort(n->proc,
                  "%s: node %d: message type %ld (expected >= 0 or -1 "
                  "for any)",
                  call, n->rank, type);
}

/* Blocking receive into buf; returns the host bytes; aborts the run on a
 * bad type or a payload larger than maxbytes. */
size_t nx_crecv(nx_node *n, long type, void *buf, size_t maxbytes) {
    check_recv_type(n, type, "crecv");
    return recv_blocking(n, type, -1, false, buf, maxbytes, false, NX_CALL_CRECV, NULL);
}

/* Blocking receive that hands the payload over (the caller frees it);
 * aborts the run on a bad type. */
void *nx_crecv_take(nx_node *n, long type, size_t *host_bytes) {
    check_recv_type(n, type, "crecv");
    recv_blocking(n, type, -1, false, NULL, 0, true, NX_CALL_CRECV, NULL);
    return nx_take_payload(n, host_bytes);
}

/* Post an asynchronous receive, matched at once if it has arrived. */
static long irecv_common(nx_node *n, long type, void *buf, size_t maxbytes, bool take) {
    check_recv_type(n, type, "irecv");
    nx_cpu(n, n->m->cfg.nx.irecv_post);
    catch_up(n);
    long id;
    nx_req *r = alloc_req(n, &id);
    r->kind = REQ_RECV;
    r->type = type;
    r->from = -1;
    r->buf = buf;
    r->maxbytes = maxbytes;
    r->take = take;
    nx_msg *prev, *msg = find_unexpected(n, type, -1, false, &prev);
    if (msg) {
        take_unexpected(n, msg, prev);
        r->msg = msg;
        r->done = true;
    } else {
        post(n, r);
    }
    return id;
}

/* Post an asynchronous receive into buf; returns its id; aborts the run
 * on a bad type. */
long nx_irecv(nx_node *n, long type, void *buf, size_t maxbytes) {
    return irecv_common(n, type, buf, maxbytes, false);
}

/* Post an asynchronous receive whose payload nx_take_payload hands over;
 * returns its id; aborts on a bad type. */
long nx_irecv_take(nx_node *n, long type) { return irecv_common(n, type, NULL, 0, true); }

/* Complete a done request and free its id. */
static void finish_req(nx_node *n, nx_req *r, long id, const char *call) {
    if (r->kind == REQ_RECV) complete_recv(n, r->msg, r->buf, r->maxbytes, r->take, call);
    release_id(n, id);
}

/* Describe what an id waits for. */
static void req_text(const nx_req *r, long id, char *buf, size_t len) {
    char t[32];
    if (r->kind == REQ_SEND)
        snprintf(buf, len, "id %ld: isend(type %ld, %" PRIu64 " bytes to node %d)", id, r->type,
                 r->sim_bytes, r->peer);
    else snprintf(buf, len, "id %ld: irecv(%s)", id, type_text(r->type, t, sizeof t));
}

/* Poll an id: 1 (completed and released) or 0; aborts the run for an id
 * not in use. */
int nx_msgdone(nx_node *n, long id) {
    nx_req *r = lookup(n, id, "msgdone");
    sim_time cost = machine_mcycles_to_ps(&n->m->cfg, n->m->cfg.nx.msgdone);
    n->st.msgdone_polls++;
    n->held = r; /* its injection must not give it back under us */
    if (!(r->done && skip_sync(n))) catch_up(n);
    n->held = NULL;
    if (r->done) {
        sim_charge(n->proc, cost);
        n->st.nx_cpu_ps += cost;
        finish_req(n, r, id, "msgdone");
        return 1;
    }
    char why[96], what[80];
    req_text(r, id, what, sizeof what);
    snprintf(why, sizeof why, "msgdone(%s)", what);
    n->st.nx_cpu_ps += cost;
    sim_poll_charge(n->proc, cost, why);
    return 0;
}

/* Wait for an id, complete and release it; aborts the run for an id not
 * in use. */
void nx_msgwait(nx_node *n, long id) {
    nx_req *r = lookup(n, id, "msgwait");
    nx_cpu(n, n->m->cfg.nx.msgwait);
    n->held = r; /* its injection must not give it back under us */
    if (!(r->done && skip_sync(n))) catch_up(n);
    char why[96] = "", what[80];
    if (!r->done) { /* the text only matters to a wait */
        req_text(r, id, what, sizeof what);
        snprintf(why, sizeof why, "msgwait(%s)", what);
    }
    wait_flag(n, &r->done, NX_CALL_MSGWAIT, why);
    n->held = NULL;
    finish_req(n, r, id, "msgwait");
}

/* Poll for an arrived message of a type: 1 (the info calls describe it)
 * or 0; aborts the run on a bad type. */
int nx_iprobe(nx_node *n, long type) {
    check_recv_type(n, type, "iprobe");
    sim_time cost = mc_ps(n->m, n->m->cfg.nx.probe);
    n->st.probes++;
    /* No message anywhere, and none can be sent before the earliest
     * promise: none can arrive before it plus the send software, and a
     * probe before then finds nothing, from here, without a turn. */
    machine *m = n->m;
    if (sim_clock(n->proc) > sim_now(m->eng)) {
        sim_time q = quiet_min(&m->quiet);
        sim_time safe = q > SIM_NEVER - m->send_floor_ps ? SIM_NEVER : q + m->send_floor_ps;
        bool ahead = !m->no_run_ahead && m->live == 0 && sim_run_ahead(n->proc, safe);
        if (!ahead) sim_sync(n->proc);
    }
    /* with no message anywhere, none is waiting here either */
    nx_msg *prev, *msg = m->live > 0 ? find_unexpected(n, type, -1, false, &prev) : NULL;
    n->st.nx_cpu_ps += cost;
    if (msg) {
        sim_charge(n->proc, cost);
        n->st.probes_found++;
        if (n->m->obs) observe(n->m, NX_EV_PROBE, msg, sim_clock(n->proc));
        n->info_type = msg->type;
        n->info_node = msg->xfer.src;
        n->info_count = msg->xfer.bytes;
        n->info_host = msg->host_bytes;
        return 1;
    }
    if (n->probe_why_type != type) {
        char t[32];
        snprintf(n->probe_why, sizeof n->probe_why, "iprobe(%s)", type_text(type, t, sizeof t));
        n->probe_why_type = type;
    }
    /* no yield: the node has just caught up, and its next call will */
    sim_poll_charge(n->proc, cost, n->probe_why);
    return 0;
}

/* Promise no send for the next `mcycles` of the node's own compute (nx.h). */
void nx_quiet_for(nx_node *n, uint64_t mcycles) {
    machine *m = n->m;
    if (m->no_run_ahead || !m->ps_per_mc) return;
    if (mcycles > (uint64_t)(SIM_NEVER / 2) / m->ps_per_mc) return;
    sim_time until = sim_clock(n->proc) + (sim_time)(mcycles * m->ps_per_mc);
    if (until > quiet_of(&m->quiet, n->rank)) quiet_set(&m->quiet, n->rank, until);
}

/* Simulated bytes of the last message received or probed. */
uint64_t nx_infocount(const nx_node *n) { return n->info_count; }
/* Host payload bytes of the last message received or probed. */
size_t nx_infohostbytes(const nx_node *n) { return n->info_host; }
/* Sender of the last message received or probed; -1 before any. */
int nx_infonode(const nx_node *n) { return n->info_node; }
/* Type of the last message received or probed; -1 before any. */
long nx_infotype(const nx_node *n) { return n->info_type; }

/* ---- gsync ---------------------------------------------------------- */

/* Receive gsync's message of kind `tag` from node `from`. */
static void gsync_recv(nx_node *n, int tag, int from) {
    char why[64];
    snprintf(why, sizeof why, "gsync (%s, waiting for node %d)",
             tag == TAG_UP ? "fan-in" : "fan-out", from);
    recv_blocking(n, tag, from, true, NULL, 0, false, NX_CALL_GSYNC, why);
}

/* Binary tree over the ranks: children report up, node 0 releases down. */
void nx_gsync(nx_node *n) {
    int r = n->rank, p = n->m->n;
    int child[2] = {2 * r + 1, 2 * r + 2};
    for (int i = 0; i < 2; i++)
        if (child[i] < p) gsync_recv(n, TAG_UP, child[i]);
    if (r > 0) {
        int parent = (r - 1) / 2;
        start_send(n, NULL, 0, TAG_UP, NULL, 0, 0, parent, NX_COPY, true, "gsync");
        gsync_recv(n, TAG_DOWN, parent);
    }
    for (int i = 0; i < 2; i++)
        if (child[i] < p)
            start_send(n, NULL, 0, TAG_DOWN, NULL, 0, 0, child[i], NX_COPY, true, "gsync");
}

/* ---- compute, states, memory ---------------------------------------- */

/* Charge compute time in thousandths of a cycle. */
void nx_charge_mcycles(nx_node *n, uint64_t mcycles) {
    sim_time ps = mc_ps(n->m, mcycles);
    sim_charge(n->proc, ps);
    n->st.compute_ps += ps;
}

/* Charge compute time in whole cycles. */
void nx_charge_cycles(nx_node *n, uint64_t cycles) {
    sim_time ps = machine_cycles_to_ps(&n->m->cfg, cycles);
    sim_charge(n->proc, ps);
    n->st.compute_ps += ps;
}

/* Charge count operations of `cost` mcycles each; aborts the run when the
 * product overflows. */
void nx_charge_work(nx_node *n, uint64_t count, machine_mcycles cost) {
    unsigned __int128 mc = (unsigned __int128)count * cost;
    if (mc > UINT64_MAX)
        sim_abort(n->proc, "node %d: %" PRIu64 " operations of %" PRIu64 " mcycles overflow",
                  n->rank, count, cost);
    nx_charge_mcycles(n, (uint64_t)mc);
}

/* Find or add a label in the machine's table (nx.h). */
void nx_set_state(nx_node *n, const char *label) {
    machine *m = n->m;
    int i;
    /* callers pass the same few label constants over and over: by address
     * first, then by text */
    for (i = 0; i < m->nlabels; i++)
        if (m->labels[i] == label) break;
    if (i == m->nlabels)
        for (i = 0; i < m->nlabels; i++)
            if (!strcmp(m->labels[i], label)) break;
    if (i == m->nlabels) {
        if (m->nlabels == MAX_STATES)
            sim_abort(n->proc, "nx_set_state: more than %d state labels", MAX_STATES);
        m->labels[m->nlabels++] = label;
    }
    sim_time now = sim_clock(n->proc);
    close_state(n, now);
    n->state = i;
    n->state_since = now;
    sim_mark_state(n->proc, label);
}

/* Declare bytes in use for `what` (going above node_bytes is recorded,
 * not an error). */
void nx_mem_charge(nx_node *n, uint64_t bytes, const char *what) {
    n->declared += bytes;
    mem_change(n, (int64_t)bytes, 0, what);
}

/* Whether the node's memory in use fits node_bytes at its place: an
 * answer that waits for the engine to reach it. */
bool nx_mem_fits(nx_node *n) {
    settle(n);
    memory_reached(n, NULL);
    return n->st.mem_used <= n->m->cfg.mem.node_bytes;
}

/* Free declared bytes; aborts the run when releasing more than declared. */
void nx_mem_release(nx_node *n, uint64_t bytes) {
    if (bytes > n->declared)
        sim_abort(n->proc,
                  "nx_mem_release: node %d releases %" PRIu64 " bytes, "
                  "only %" PRIu64 " declared",
                  n->rank, bytes, n->declared);
    n->declared -= bytes;
    mem_change(n, -(int64_t)bytes, 0, NULL);
}
