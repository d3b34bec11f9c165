/* traffic.c: one offered load of synthetic traffic, at the network
 * interface or through NX (traffic.h).
 *
 * Each source draws its packets from its own random stream (SplitMix64,
 * seeded from the seed and the rank), one Bernoulli trial per channel
 * cycle against a 64-bit threshold, and its destinations from the same
 * stream; so both modes see the same packets, on every host. At the
 * network interface a source is one event per packet, which offers the
 * packet to the network (whose injection channel queues it); with NX each
 * node runs a program that csends its packets at their creation times
 * (or as soon after as its software lets it) and polls for arrivals with
 * iprobe between them.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/traffic.h"
#include "machine/mesh.h"
#include "machine/net.h"
#include "machine/nx.h"
#include "machine/pool.h"

/* SplitMix64: small, fast, and the same on every host. */
static uint64_t next_random(uint64_t *state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

typedef struct source {
    uint64_t rng;
    uint64_t cycle; /* of its next packet                           */
} source;

typedef struct traffic traffic;

typedef struct packet {
    net_transfer t; /* first: the callback casts back */
    sim_time created;
    bool measured;
} packet;

struct traffic {
    const machine_config *mc;
    const exp_traffic_opts *o;
    sim_engine *eng;
    net *n;
    source *src;
    int nodes;
    sim_time cycle;
    uint64_t threshold;   /* a trial succeeds below it               */
    uint64_t flits;       /* per packet on the wire                  */
    uint64_t w0, w1, end; /* window [w0, w1), creation until end     */
    uint64_t created_window, flits_delivered_window;
    uint64_t measured, measured_delivered, measured_late;
    sim_time *lat;
    size_t nlat, cap;
    pool packets;
    bool stop;
};

/* The cycle of the source's next packet after `after` (or `end`). */
static uint64_t next_packet(traffic *tr, source *s, uint64_t after) {
    uint64_t c = after;
    while (c < tr->end && next_random(&s->rng) >= tr->threshold) c++;
    return c;
}

/* A packet delivered at `at` (created at `created`): count it. */
static void count_delivery(traffic *tr, sim_time created, sim_time at, bool measured) {
    sim_time w0 = (sim_time)tr->w0 * tr->cycle, w1 = (sim_time)tr->w1 * tr->cycle;
    if (at >= w0 && at < w1) tr->flits_delivered_window += tr->flits;
    if (!measured) return;
    if (tr->nlat == tr->cap) {
        tr->cap = tr->cap * 2 + 1024;
        tr->lat = realloc(tr->lat, tr->cap * sizeof *tr->lat);
        if (!tr->lat) sim_no_memory("traffic latencies");
    }
    tr->lat[tr->nlat++] = at - created;
    tr->measured_delivered++;
    if (at > (sim_time)tr->end * tr->cycle) tr->measured_late++;
}

/* The network delivered a packet (network-interface mode). */
static void on_delivered(net_transfer *t, sim_time at, void *owner) {
    packet *p = (packet *)t;
    traffic *tr = owner;
    count_delivery(tr, p->created, at, p->measured);
    pool_give(&tr->packets, p);
    if (tr->measured_delivered == tr->measured && at >= (sim_time)tr->w1 * tr->cycle)
        tr->stop = true; /* every measured packet is in: creation ends */
    if (at > (sim_time)tr->end * tr->cycle && !tr->stop)
        sim_stop(tr->eng, "the drain ended with measured packets in flight");
}

/* Whether a packet created at `cycle` is measured (and count it). */
static bool measure(traffic *tr, uint64_t cycle) {
    bool m = cycle >= tr->w0 && cycle < tr->w1;
    if (m) {
        tr->measured++;
        tr->created_window += tr->flits;
    }
    return m;
}

/* Event: source `data` creates its packet now and draws the next. */
static void ev_create(sim_engine *eng, void *arg, uint64_t data) {
    traffic *tr = arg;
    int rank = (int)data;
    source *s = &tr->src[rank];
    if (tr->stop) return;
    packet *p = pool_take(&tr->packets);
    if (!p) sim_no_memory("a traffic packet");
    memset(p, 0, sizeof *p);
    p->created = sim_now(eng);
    p->measured = measure(tr, s->cycle);
    p->t.src = rank;
    p->t.dst = exp_pattern_dest(tr->o, rank, next_random(&s->rng));
    p->t.bytes = tr->o->bytes;
    net_send(tr->n, &p->t);
    s->cycle = next_packet(tr, s, s->cycle + 1);
    if (s->cycle < tr->end) sim_schedule(eng, (sim_time)s->cycle * tr->cycle, ev_create, tr, data);
}

/* ---- NX mode ------------------------------------------------------------ */

/* A packet's message: its creation time, as the receiver's host payload. */
typedef struct nx_packet {
    sim_time created;
    uint64_t cycle;
} nx_packet;

/* Receive one arrived (or awaited) packet and count it. */
static void nx_take_one(nx_node *me, traffic *tr) {
    nx_packet msg;
    nx_crecv(me, 1, &msg, sizeof msg);
    count_delivery(tr, msg.created, nx_clock(me), msg.cycle >= tr->w0 && msg.cycle < tr->w1);
}

typedef struct nx_plan {
    traffic *tr;
    uint64_t *expect; /* packets each node will receive            */
} nx_plan;

/* The node program: csend each packet at its creation time, poll for
 * arrivals between them, then receive what is still to come. */
static void nx_source(nx_node *me, void *arg) {
    nx_plan *plan = arg;
    traffic *tr = plan->tr;
    int rank = nx_mynode(me);
    source *s = &tr->src[rank];
    uint64_t got = 0, want = plan->expect[rank];
    while (s->cycle < tr->end) {
        sim_time at = (sim_time)s->cycle * tr->cycle;
        if (nx_clock(me) >= at) {
            nx_packet msg = {at, s->cycle};
            measure(tr, s->cycle);
            int dst = exp_pattern_dest(tr->o, rank, next_random(&s->rng));
            nx_csendx(me, 1, &msg, sizeof msg, tr->o->bytes, dst, NX_COPY);
            s->cycle = next_packet(tr, s, s->cycle + 1);
        } else if (got < want && nx_iprobe(me, 1)) {
            nx_take_one(me, tr);
            got++;
        } else if (got >= want) {
            sim_sleep_until(nx_proc(me), at);
        }
    }
    for (; got < want; got++) nx_take_one(me, tr);
}

/* Every node's receive count, from a replay of every source's stream. */
static int nx_expect(traffic *tr, uint64_t *expect) {
    for (int r = 0; r < tr->nodes; r++) {
        source s = tr->src[r];
        while (s.cycle < tr->end) {
            expect[exp_pattern_dest(tr->o, r, next_random(&s.rng))]++;
            s.cycle = next_packet(tr, &s, s.cycle + 1);
        }
    }
    return 0;
}

/* ---- one load ------------------------------------------------------------ */

/* Ascending order of latencies. */
static int by_time(const void *a, const void *b) {
    sim_time x = *(const sim_time *)a, y = *(const sim_time *)b;
    return (x > y) - (x < y);
}

/* The q-quantile by nearest rank (ceil(q n)-th smallest). */
static sim_time quantile(const sim_time *v, size_t n, double q) {
    size_t k = (size_t)(q * (double)n);
    if ((double)k < q * (double)n) k++;
    return v[k ? k - 1 : 0];
}

/* Fill pt from the counts of a finished run. */
static void summarize(traffic *tr, double load, exp_traffic_point *pt) {
    double cycles = (double)(tr->w1 - tr->w0) * tr->nodes;
    pt->load = load;
    pt->offered = (double)tr->created_window / cycles;
    pt->accepted = (double)tr->flits_delivered_window / cycles;
    pt->measured = tr->measured;
    pt->delivered = tr->measured_delivered - tr->measured_late;
    qsort(tr->lat, tr->nlat, sizeof *tr->lat, by_time);
    double sum = 0;
    for (size_t i = 0; i < tr->nlat; i++) sum += (double)tr->lat[i];
    pt->mean_ps = tr->nlat ? (sim_time)(sum / (double)tr->nlat + 0.5) : 0;
    pt->p50_ps = tr->nlat ? quantile(tr->lat, tr->nlat, 0.5) : 0;
    pt->p99_ps = tr->nlat ? quantile(tr->lat, tr->nlat, 0.99) : 0;
    pt->lat_mean = tr->nlat ? sum / (double)tr->nlat / (double)tr->cycle : 0;
    pt->lat_p50 = (double)pt->p50_ps / (double)tr->cycle;
    pt->lat_p99 = (double)pt->p99_ps / (double)tr->cycle;
    pt->stable = tr->measured > 0 && pt->delivered == tr->measured && pt->lat_mean < pt->limit;
    pt->events = sim_events_executed(tr->eng);
}

/* The stability limit in cycles: the option, or 500 (with NX, plus the
 * software of an idle csend and crecv of a packet). */
static double latency_limit(const machine_config *mc, const exp_traffic_opts *o, sim_time cycle) {
    if (o->latency_limit > 0) return o->latency_limit;
    if (!o->nx) return 500;
    machine_mcycles sw = mc->nx.send_overhead + mc->nx.recv_overhead +
                         (mc->nx.send_byte + mc->nx.recv_byte) * o->bytes;
    return 500 + (double)machine_mcycles_to_ps(mc, sw) / (double)cycle;
}

/* Set up the run's state; 0, or -1 with a message. */
static int traffic_init(traffic *tr, const machine_config *mc, const exp_traffic_opts *o,
                        double load, char *err, size_t errlen) {
    memset(tr, 0, sizeof *tr);
    tr->mc = mc;
    tr->o = o;
    tr->nodes = o->rows * o->cols;
    tr->cycle = exp_traffic_cycle_ps(mc);
    tr->flits = exp_traffic_packet_flits(mc, o->bytes);
    double p = load / (double)tr->flits;
    if (!(load > 0) || load > 1 || tr->cycle <= 0) {
        snprintf(err, errlen, "load %g: expected more than 0 and at most 1 flit per cycle", load);
        return -1;
    }
    tr->threshold = p >= 1 ? UINT64_MAX : (uint64_t)ldexp(p, 64);
    tr->w0 = o->warmup;
    tr->w1 = o->warmup + o->window;
    tr->end = tr->w1 + o->drain;
    tr->src = calloc((size_t)tr->nodes, sizeof *tr->src);
    if (!tr->src) sim_no_memory("traffic sources");
    for (int r = 0; r < tr->nodes; r++) {
        /* each stream starts at a hash of (seed, rank): SplitMix64 steps
         * every state by one constant, so states a constant apart would
         * give the same stream shifted (and bursts in step) */
        uint64_t h = o->seed;
        next_random(&h);
        uint64_t start = next_random(&h) ^ (uint64_t)r;
        tr->src[r].rng = start;
        tr->src[r].rng = next_random(&start) ^ next_random(&start);
        tr->src[r].cycle = next_packet(tr, &tr->src[r], 0);
    }
    /* the measured packets' latencies: room for the expected count */
    double expect = p * (double)tr->nodes * (double)o->window;
    tr->cap = expect < 1e8 ? (size_t)(1.25 * expect) + 1024 : (size_t)1e8;
    tr->lat = malloc(tr->cap * sizeof *tr->lat);
    if (!tr->lat) sim_no_memory("traffic latencies");
    return 0;
}

/* Run one load (traffic.h). */
int exp_traffic_run(const machine_config *mc, const exp_traffic_opts *o, double load,
                    exp_traffic_point *pt, char *err, size_t errlen) {
    traffic tr;
    memset(pt, 0, sizeof *pt);
    if (exp_pattern_check(o->pattern, o->rows, o->cols, err, errlen)) return -1;
    if (traffic_init(&tr, mc, o, load, err, errlen)) return -1;
    pt->limit = latency_limit(mc, o, tr.cycle);
    int rc = 0;
    tr.eng = sim_create(NULL);
    if (!tr.eng) sim_no_memory("an engine");
    if (!o->nx) {
        tr.n = net_create(tr.eng, mc, o->rows, o->cols);
        if (tr.n) net_set_callbacks(tr.n, NULL, on_delivered, &tr);
        if (!tr.n) {
            snprintf(err, errlen, "cannot build a %dx%d network", o->rows, o->cols);
            rc = -1;
        } else {
            pool_init(&tr.packets, sizeof(packet));
            for (int r = 0; r < tr.nodes; r++)
                if (tr.src[r].cycle < tr.end)
                    sim_schedule(tr.eng, (sim_time)tr.src[r].cycle * tr.cycle, ev_create, &tr,
                                 (uint64_t)r);
            sim_status st = sim_run(tr.eng);
            if (st != SIM_DONE && st != SIM_ABORTED) {
                snprintf(err, errlen, "traffic run stopped (%s)", sim_status_name(st));
                rc = -1;
            }
            summarize(&tr, load, pt);
            net_destroy(tr.n);
            pool_free(&tr.packets);
        }
    } else {
        machine *m = machine_create(tr.eng, mc, o->rows, o->cols);
        uint64_t *expect = calloc((size_t)tr.nodes, sizeof *expect);
        if (!m || !expect) {
            snprintf(err, errlen, "cannot build a %dx%d machine", o->rows, o->cols);
            rc = -1;
        } else {
            nx_expect(&tr, expect);
            nx_plan plan = {&tr, expect};
            sim_status st = machine_run(m, nx_source, &plan);
            if (st != SIM_DONE) {
                snprintf(err, errlen, "traffic run stopped (%s):\n%s", sim_status_name(st),
                         sim_report(tr.eng));
                rc = -1;
            }
            summarize(&tr, load, pt);
        }
        free(expect);
        machine_destroy(m);
    }
    sim_destroy(tr.eng);
    free(tr.src);
    free(tr.lat);
    return rc;
}

/* The knee (traffic.h). */
int exp_traffic_knee(const exp_traffic_point *pts, int n) {
    int k = -1;
    for (int i = 0; i < n && pts[i].stable; i++) k = i;
    return k;
}
