/* test_machine_net.c: XY routes and wormhole timing on the bare network.
 *
 * Transfers are offered from events at chosen times; their delivery times
 * are compared with the closed form of net.h, exactly in picoseconds.
 */
#include <criterion/criterion.h>
#include <stdlib.h>
#include <string.h>

#include "machine/config.h"
#include "machine/mesh.h"
#include "machine/net.h"
#include "sim/sim.h"

static machine_config load_delta(void) {
    machine_config c;
    char err[512] = "";
    cr_assert_eq(machine_config_load("machine/delta.ini", &c, err, sizeof err), 0, "%s", err);
    return c;
}

/* ---- routes --------------------------------------------------------- */

Test(machine_mesh, xy_routes_at_every_pair_of_3x4) {
    mesh m = {3, 4};
    int chan[64];
    for (int s = 0; s < 12; s++)
        for (int d = 0; d < 12; d++) {
            int len = mesh_route(&m, s, d, chan, 64);
            cr_assert_eq(len, mesh_hops(&m, s, d) + 2, "%d->%d", s, d);
            cr_assert_eq(chan[0], mesh_channel(s, MESH_INJECT));
            cr_assert_eq(chan[len - 1], mesh_channel(d, MESH_EJECT));
            int at = s;
            bool in_y = false;
            for (int k = 1; k < len - 1; k++) {
                cr_assert(mesh_channel_exists(&m, chan[k]));
                cr_assert_eq(chan[k] / MESH_NPORTS, at, "%d->%d: channel %d leaves %d, not %d", s,
                             d, k, chan[k] / MESH_NPORTS, at);
                mesh_port p = (mesh_port)(chan[k] % MESH_NPORTS);
                bool y = p == MESH_SOUTH || p == MESH_NORTH;
                cr_assert(!(in_y && !y), "%d->%d: an X move after a Y move", s, d);
                in_y = y;
                int next = mesh_neighbor(&m, at, p);
                cr_assert_geq(next, 0);
                /* every step gets closer */
                cr_assert_eq(mesh_hops(&m, next, d), mesh_hops(&m, at, d) - 1);
                at = next;
            }
            cr_assert_eq(at, d);
        }
}

Test(machine_mesh, ranks_rows_and_edges) {
    mesh m = {2, 4};
    cr_assert_eq(mesh_rank(&m, 1, 2), 6);
    cr_assert_eq(mesh_row(&m, 6), 1);
    cr_assert_eq(mesh_col(&m, 6), 2);
    cr_assert_eq(mesh_neighbor(&m, 3, MESH_EAST), -1);
    cr_assert_eq(mesh_neighbor(&m, 3, MESH_SOUTH), 7);
    cr_assert_eq(mesh_neighbor(&m, 0, MESH_NORTH), -1);
    cr_assert_not(mesh_channel_exists(&m, mesh_channel(0, MESH_WEST)));
    cr_assert(mesh_channel_exists(&m, mesh_channel(0, MESH_INJECT)));
    char buf[32];
    mesh_channel_name(&m, mesh_channel(1, MESH_SOUTH), buf, sizeof buf);
    cr_assert_str_eq(buf, "(0,1)->(1,1)");
}

/* ---- a harness: transfers offered at given times ------------------- */

typedef struct offer {
    net_transfer t; /* first: the callbacks cast back */
    net *n;
    sim_time at;
    int delivered, injected;
} offer;

static void on_inj(net_transfer *t, sim_time at, void *owner) {
    (void)owner;
    offer *o = (offer *)t;
    cr_assert_eq(at, t->injected_at);
    o->injected++;
}

static void on_del(net_transfer *t, sim_time at, void *owner) {
    (void)owner;
    offer *o = (offer *)t;
    cr_assert_eq(at, t->delivered_at);
    cr_assert_eq(o->injected, 1, "delivered before injected");
    o->delivered++;
}

static void ev_offer(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    (void)data;
    offer *o = arg;
    net_send(o->n, &o->t);
}

/* Offer transfers o[0..k) (src, dst, bytes, at set) and run to the end. */
static void run_offers(sim_engine *eng, net *n, offer *o, int k) {
    net_set_callbacks(n, on_inj, on_del, NULL);
    for (int i = 0; i < k; i++) {
        o[i].n = n;
        sim_schedule(eng, o[i].at, ev_offer, &o[i], 0);
    }
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    for (int i = 0; i < k; i++) cr_assert_eq(o[i].delivered, 1);
    cr_assert_eq(net_in_flight(n), 0);
}

/* Deliver one transfer on an idle r x c network; returns delivered - start. */
static sim_time idle_one(const machine_config *c, int rows, int cols, int src, int dst,
                         uint64_t bytes, sim_time *inj) {
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, c, rows, cols);
    offer o = {.t = {.src = src, .dst = dst, .bytes = bytes}, .at = 5 * SIM_US};
    run_offers(eng, n, &o, 1);
    sim_time d = o.t.delivered_at - o.t.start;
    if (inj) *inj = o.t.injected_at - o.t.start;
    cr_assert_eq(o.t.start, 5 * SIM_US);
    cr_assert_eq(o.t.ideal_ps, d, "net_idle_time agrees with the simulation");
    cr_assert_eq(o.t.hops, mesh_hops(net_mesh(n), src, dst));
    net_destroy(n);
    sim_destroy(eng);
    return d;
}

Test(machine_net, idle_closed_form_one_worm) {
    machine_config c = load_delta();
    c.net.packet_bytes = 0;
    const uint64_t sizes[] = {0, 1, 64, 1000, 16384, 131072, 1048576};
    const int hops[] = {0, 1, 5, 12, 31};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++)
        for (size_t h = 0; h < sizeof hops / sizeof *hops; h++) {
            sim_time inj;
            sim_time got = idle_one(&c, 1, 32, 0, hops[h], sizes[i], &inj);
            uint64_t bw = 25000000;
            sim_time s =
                (sim_time)(((sizes[i] + c.net.header_bytes) * 1000000000000ull + bw - 1) / bw);
            sim_time want = hops[h] * c.net.router_delay_ps + s;
            cr_assert_eq(got, want, "%llu bytes, %d hops: %lld ps, want %lld",
                         (unsigned long long)sizes[i], hops[h], (long long)got, (long long)want);
            /* the tail has crossed the injection channel once the whole
             * worm has streamed (its buffers cover the hops behind the
             * header) */
            cr_assert_eq(inj, s);
        }
}

Test(machine_net, idle_closed_form_packets) {
    machine_config c = load_delta();
    c.net.packet_bytes = 1024;
    c.net.channel_bandwidth = 28000000; /* rounding shows per packet */
    c.net.injection_bandwidth = 30000000;
    c.net.ejection_bandwidth = 26000000;
    const uint64_t sizes[] = {0, 100, 1024, 1025, 5000, 65536};
    const int hops[] = {1, 7, 20};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++)
        for (size_t h = 0; h < sizeof hops / sizeof *hops; h++) {
            uint64_t bytes = sizes[i];
            uint64_t np = bytes <= 1024 ? 1 : (bytes + 1023) / 1024;
            sim_time hd = hops[h] * c.net.router_delay_ps, start = 0, s = 0;
            /* one lane: each worm follows the tail before it, a stream
             * time later (lanes pass on when a tail has crossed) */
            for (uint64_t p = 0; p < np; p++) {
                uint64_t pay = np == 1 ? bytes : p < np - 1 ? 1024 : bytes - 1024 * (np - 1);
                s = (sim_time)(((pay + 16) * 1000000000000ull + 26000000 - 1) / 26000000);
                if (p < np - 1) start += s;
            }
            sim_time want = start + hd + s;
            sim_time got = idle_one(&c, 4, 32, 0, hops[h] <= 31 ? hops[h] : 0, bytes, NULL);
            cr_assert_eq(got, want, "%llu bytes, %d hops, packets: %lld ps, want %lld",
                         (unsigned long long)bytes, hops[h], (long long)got, (long long)want);
        }
}

Test(machine_net, distance_costs_the_same_at_every_size) {
    machine_config c = load_delta();
    const uint64_t sizes[] = {0, 64, 4096, 1048576};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
        /* 1 hop along a row, 12 hops along a row then a column */
        sim_time a = idle_one(&c, 16, 32, 0, 1, sizes[i], NULL);
        sim_time b = idle_one(&c, 16, 32, 0, mesh_rank(&(mesh){16, 32}, 4, 8), sizes[i], NULL);
        cr_assert_eq(b - a, 11 * c.net.router_delay_ps, "%llu bytes", (unsigned long long)sizes[i]);
    }
}

Test(machine_net, shared_channel_serializes) {
    machine_config c = load_delta();
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 1, 4);
    /* 0->3 and 1->3 share (0,1)->(0,2), (0,2)->(0,3) and node 3's ejection */
    offer o[2] = {
        {.t = {.src = 0, .dst = 3, .bytes = 10000}},
        {.t = {.src = 1, .dst = 3, .bytes = 10000}},
    };
    run_offers(eng, n, o, 2);
    sim_time s = machine_stream_ps(10000 + c.net.header_bytes, 25000000);
    sim_time d = c.net.router_delay_ps;
    /* 1->3 takes (0,1)->(0,2) at 0, before 0->3's header gets there at d;
     * its tail has crossed it at s */
    cr_assert_eq(o[1].t.delivered_at, 2 * d + s);
    cr_assert_eq(o[0].t.delivered_at, 2 * s + 2 * d);
    cr_assert_eq(o[0].t.delivered_at - o[1].t.delivered_at, s, "one after the other");
    const net_channel_stats *st = net_channel(n, mesh_channel(1, MESH_EAST));
    cr_assert_eq(st->worms, 2);
    cr_assert_eq(st->wait_ps, s - d, "0->3 waited at (0,1) from d until s");
    cr_assert_eq(net_stats(n)->contention_ps, o[0].t.delivered_at - o[0].t.ideal_ps);
    net_destroy(n);
    sim_destroy(eng);
}

Test(machine_net, disjoint_and_opposite_paths_run_side_by_side) {
    machine_config c = load_delta();
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 1, 4);
    offer o[4] = {
        {.t = {.src = 0, .dst = 1, .bytes = 50000}},
        {.t = {.src = 2, .dst = 3, .bytes = 50000}},
        {.t = {.src = 1, .dst = 0, .bytes = 50000}}, /* the other channel of link 0-1 */
        {.t = {.src = 3, .dst = 2, .bytes = 50000}},
    };
    run_offers(eng, n, o, 4);
    sim_time want = c.net.router_delay_ps + machine_stream_ps(50016, 25000000);
    for (int i = 0; i < 4; i++) cr_assert_eq(o[i].t.delivered_at, want, "transfer %d", i);
    cr_assert_eq(net_stats(n)->contention_ps, 0);
    net_destroy(n);
    sim_destroy(eng);
}

Test(machine_net, hot_spot_ejection_serializes) {
    machine_config c = load_delta();
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 3, 3);
    int src[4] = {1, 3, 5, 7}; /* N, W, E, S neighbours of the centre */
    offer o[4];
    memset(o, 0, sizeof o);
    for (int i = 0; i < 4; i++) o[i].t = (net_transfer){.src = src[i], .dst = 4, .bytes = 2000};
    run_offers(eng, n, o, 4);
    sim_time s = machine_stream_ps(2016, 25000000), d = c.net.router_delay_ps;
    for (int i = 0; i < 4; i++)
        cr_assert_eq(o[i].t.delivered_at, d + (i + 1) * s, "arrival %d: FIFO in request order", i);
    net_destroy(n);
    sim_destroy(eng);
}

Test(machine_net, blocked_worm_holds_its_channels) {
    /* head-of-line: A = 0->3 is blocked at node 3's ejection by B = 2->3;
     * C = 0->1 offered later must wait for A's tail on (0,0)->(0,1). */
    machine_config c = load_delta();
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 1, 4);
    offer o[3] = {
        {.t = {.src = 2, .dst = 3, .bytes = 100000}},
        {.t = {.src = 0, .dst = 3, .bytes = 1000}, .at = 1000},
        {.t = {.src = 1, .dst = 2, .bytes = 1000}, .at = 2 * SIM_US},
    };
    run_offers(eng, n, o, 3);
    sim_time d = c.net.router_delay_ps, flit = machine_stream_ps(1, 25000000);
    sim_time sb = machine_stream_ps(100016, 25000000), sa = machine_stream_ps(1016, 25000000);
    cr_assert_eq(o[0].t.delivered_at, d + sb);
    /* A takes (0,2)->(0,3) when B's tail has crossed it (sb), node 3's
     * ejection a hop later, when B's tail has crossed that */
    cr_assert_eq(o[1].t.delivered_at, d + sb + sa, "A streams once B has left the ejection");
    /* C needs (0,1)->(0,2), held by A, longer than the buffers of its
     * path, until A's tail leaves its buffer (sb + sa - flit); C's
     * header, right behind it, goes on a flit later */
    sim_time rel = sb + sa - flit;
    cr_assert_eq(o[2].t.delivered_at, rel + flit + sa);
    net_destroy(n);
    sim_destroy(eng);
}

/* Random heavy traffic on the whole Delta: everything arrives, bytes are
 * conserved on every injection and ejection channel. */
Test(machine_net, random_heavy_traffic_completes_and_conserves_bytes) {
    machine_config c = load_delta();
    c.net.packet_bytes = 4096;
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 16, 32);
    enum { K = 6000 };
    offer *o = calloc(K, sizeof *o);
    uint64_t x = 12345, want_wire = 0;
    uint64_t inj[512] = {0}, ej[512] = {0};
    for (int i = 0; i < K; i++) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        int s = (int)((x >> 33) % 512);
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        int d = (int)((x >> 33) % 512);
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        uint64_t b = (x >> 33) % 20000;
        o[i].t = (net_transfer){.src = s, .dst = d, .bytes = b};
        o[i].at = (sim_time)((x >> 20) % 2000) * SIM_US;
        uint64_t w = b + (b <= 4096 ? 1 : (b + 4095) / 4096) * 16;
        want_wire += w;
        inj[s] += w;
        ej[d] += w;
    }
    run_offers(eng, n, o, K);
    cr_assert_eq(net_stats(n)->wire_bytes, want_wire);
    uint64_t sum_ej = 0;
    for (int r = 0; r < 512; r++) {
        cr_assert_eq(net_channel(n, mesh_channel(r, MESH_INJECT))->bytes, inj[r]);
        cr_assert_eq(net_channel(n, mesh_channel(r, MESH_EJECT))->bytes, ej[r]);
        sum_ej += ej[r];
    }
    cr_assert_eq(sum_ej, want_wire);
    for (int i = 0; i < K; i++) cr_assert_geq(o[i].t.delivered_at - o[i].t.start, o[i].t.ideal_ps);
    cr_assert_gt(net_stats(n)->contention_ps, 0, "heavy traffic must contend");
    free(o);
    net_destroy(n);
    sim_destroy(eng);
}

/* ---- buffers, lanes, interfaces (net.h) ------------------------------- */

/* The BookSim2 reference file: one-byte flits, 8-flit buffers, one lane,
 * interface delays and lane reuse. */
static machine_config load_booksim(void) {
    machine_config c;
    char err[512] = "";
    cr_assert_eq(machine_config_load("machine/booksim-mesh16.ini", &c, err, sizeof err), 0, "%s",
                 err);
    return c;
}

Test(machine_net, zero_load_is_interfaces_hops_and_stream) {
    machine_config c = load_booksim();
    sim_time cyc = machine_stream_ps(1, c.net.channel_bandwidth);
    cr_assert_eq(c.net.router_delay_ps, 5 * cyc);
    const uint64_t sizes[] = {1, 16, 64, 1000};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++)
        for (int h = 0; h <= 15; h += 5) {
            sim_time got = idle_one(&c, 1, 16, 0, h, sizes[i], NULL);
            /* P + 6 + 5h cycles: P flits, 3 cycles at each interface */
            sim_time want = (sim_time)sizes[i] * cyc + 6 * cyc + 5 * h * cyc;
            cr_assert_eq(got, want, "%llu flits, %d hops", (unsigned long long)sizes[i], h);
        }
}

Test(machine_net, packets_on_one_lane_follow_a_reuse_apart) {
    machine_config c = load_booksim();
    c.net.packet_bytes = 16;
    sim_time cyc = machine_stream_ps(1, c.net.channel_bandwidth), x = c.net.lane_reuse_ps;
    for (int h = 1; h <= 9; h += 4) {
        /* five 16-flit worms: each a stream plus the reuse after the one
         * before it */
        sim_time got = idle_one(&c, 1, 16, 0, h, 80, NULL);
        cr_assert_eq(got, 4 * (16 * cyc + x) + 16 * cyc + 6 * cyc + 5 * h * cyc, "%d hops", h);
    }
}

/* A = 0->5 (16 flits) waits for node 5's ejection behind a long worm;
 * C = 1->2, offered later, crosses (0,1)->(0,2), which A's header has
 * passed. How long C takes beyond its idle time. */
static sim_time blocked_short_worm(uint64_t buffer_flits, int lanes, int c_src, int c_dst) {
    machine_config c = load_booksim();
    c.net.buffer_flits = buffer_flits;
    c.net.virtual_channels = lanes;
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 1, 6);
    offer o[3] = {
        {.t = {.src = 4, .dst = 5, .bytes = 20000}},
        {.t = {.src = 0, .dst = 5, .bytes = 16}, .at = 100000},
        {.t = {.src = c_src, .dst = c_dst, .bytes = 16}, .at = 40 * SIM_US},
    };
    run_offers(eng, n, o, 3);
    cr_assert_gt(o[1].t.delivered_at, o[0].t.delivered_at, "A waited for the long worm");
    sim_time late = o[2].t.delivered_at - o[2].t.start - o[2].t.ideal_ps;
    net_destroy(n);
    sim_destroy(eng);
    return late;
}

Test(machine_net, a_blocked_short_worm_frees_the_channels_behind_its_tail) {
    /* 8-flit buffers: A's 16 flits fit in the two channels before node
     * 5; with 1-flit buffers it still spans (0,1)->(0,2) */
    cr_assert_eq(blocked_short_worm(8, 1, 1, 2), 0);
    cr_assert_gt(blocked_short_worm(1, 1, 1, 2), 10 * SIM_US);
}

Test(machine_net, a_second_lane_passes_a_blocked_worm) {
    /* C = 3->4 needs (0,3)->(0,4), where A's tail waits: on one lane C
     * waits for A, on two it goes by */
    cr_assert_gt(blocked_short_worm(8, 1, 3, 4), 10 * SIM_US);
    cr_assert_eq(blocked_short_worm(8, 2, 3, 4), 0);
}

Test(machine_net, lanes_share_the_channel_bandwidth) {
    /* 0->2 and 1->2 on two lanes each: (0,1)->(0,2) carries both streams,
     * one after the other, even though neither waits for a lane */
    machine_config c = load_booksim();
    c.net.virtual_channels = 2;
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 1, 3);
    offer o[2] = {
        {.t = {.src = 0, .dst = 2, .bytes = 4000}},
        {.t = {.src = 1, .dst = 2, .bytes = 4000}},
    };
    run_offers(eng, n, o, 2);
    sim_time s = machine_stream_ps(4000, c.net.channel_bandwidth);
    sim_time last =
        o[0].t.delivered_at > o[1].t.delivered_at ? o[0].t.delivered_at : o[1].t.delivered_at;
    cr_assert_geq(last, 2 * s, "two streams through one channel take twice as long");
    cr_assert_lt(last, 2 * s + 20 * c.net.router_delay_ps);
    net_destroy(n);
    sim_destroy(eng);
}

Test(machine_net, a_shallow_buffer_throttles_the_stream) {
    /* one 40 ns flit of buffer against a 100 ns hop: a flit per hop delay */
    machine_config c = load_delta();
    c.net.buffer_flits = 1;
    sim_time got = idle_one(&c, 1, 32, 0, 3, 100000, NULL);
    sim_time per_byte = c.net.router_delay_ps; /* 10 MB/s */
    cr_assert_geq(got, (100000 + 16) * per_byte);
    cr_assert_lt(got, (100000 + 16) * per_byte + 10 * per_byte);
    c.net.buffer_flits = 3;
    cr_assert_eq(idle_one(&c, 1, 32, 0, 3, 100000, NULL),
                 3 * c.net.router_delay_ps + machine_stream_ps(100016, 25000000));
}

/* ---- the header window ([simulation] header_window_ps) --------------- */

Test(machine_net, a_header_window_keeps_the_idle_closed_form) {
    machine_config c = load_delta();
    c.sim.header_window_ps = 64 * c.net.router_delay_ps; /* longer than any route here */
    c.net.packet_bytes = 1024;
    const uint64_t sizes[] = {0, 1, 1000, 5000};
    const int dsts[] = {0, 1, 9, 63};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++)
        for (size_t d = 0; d < sizeof dsts / sizeof *dsts; d++)
            (void)idle_one(&c, 8, 8, 0, dsts[d], sizes[i], NULL); /* asserts ideal == actual */
}

/* Every node of an 8 x 8 mesh sends to every other at once (empty and
 * short messages, the composition's burst), with the header window given;
 * returns the sum over transfers of delivered - start, and the events. */
static sim_time burst_all_to_all(sim_time window, uint64_t *events, sim_time *last) {
    machine_config c = load_delta();
    c.sim.header_window_ps = window;
    sim_engine *eng = sim_create(NULL);
    net *n = net_create(eng, &c, 8, 8);
    enum { P = 64, K = P * (P - 1) };
    offer *o = calloc(K, sizeof *o);
    int k = 0;
    for (int s = 0; s < P; s++)
        for (int j = 1; j < P; j++) {
            o[k].t = (net_transfer){.src = s, .dst = (s + j) % P, .bytes = (uint64_t)(j % 3) * 40};
            o[k].at = (sim_time)(s % 4) * SIM_US;
            k++;
        }
    run_offers(eng, n, o, K);
    sim_time sum = 0;
    *last = 0;
    for (int i = 0; i < K; i++) {
        cr_assert_geq(o[i].t.delivered_at - o[i].t.start, o[i].t.ideal_ps);
        sum += o[i].t.delivered_at - o[i].t.start;
        if (o[i].t.delivered_at > *last) *last = o[i].t.delivered_at;
    }
    for (int ch = 0; ch < P * MESH_NPORTS; ch++)
        if (mesh_channel_exists(net_mesh(n), ch))
            cr_assert_geq(net_channel(n, ch)->wait_ps, 0, "a grant before its request");
    *events = sim_events_executed(eng);
    free(o);
    net_destroy(n);
    sim_destroy(eng);
    return sum;
}

Test(machine_net, a_header_window_takes_fewer_events_and_stays_close) {
    uint64_t ev0, ev1, ev2, ev_long;
    sim_time last0, last1, last2, last_long;
    sim_time d = load_delta().net.router_delay_ps;
    sim_time sum0 = burst_all_to_all(0, &ev0, &last0);
    sim_time sum1 = burst_all_to_all(16 * d, &ev1, &last1); /* the large meshes' window */
    sim_time sum2 = burst_all_to_all(16 * d, &ev2, &last2);
    cr_assert_eq(sum1, sum2, "a run is a pure function of its inputs");
    cr_assert_eq(last1, last2);
    cr_assert_eq(ev1, ev2);
    cr_assert_lt(ev1 * 3, ev0 * 2, "%llu events with the window against %llu without",
                 (unsigned long long)ev1, (unsigned long long)ev0);
    /* the order inside a window moves this burst's times: a few per cent
     * either way (as any change of order does in a burst this contended),
     * with no bias in the mean */
    double d_sum = (double)(sum1 - sum0) / (double)sum0;
    double d_last = (double)(last1 - last0) / (double)last0;
    cr_assert_lt(d_sum < 0 ? -d_sum : d_sum, 0.03, "mean latency moved by %.4f", d_sum);
    cr_assert_lt(d_last < 0 ? -d_last : d_last, 0.10, "the last delivery moved by %.4f", d_last);
    /* a window of whole routes serves each channel in the order worms
     * were sent, and the burst's mean latency grows: why the window is
     * kept short (docs/machine.md) */
    sim_time sum_long = burst_all_to_all(256 * d, &ev_long, &last_long);
    cr_assert_gt((double)(sum_long - sum0) / (double)sum0, 0.2);
}
