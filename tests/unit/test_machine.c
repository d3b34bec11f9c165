/* test_machine.c: node programs on the simulated machine: NX calls,
 * their software costs, gsync, states, memory and the deadlock report. */
#include <criterion/criterion.h>
#include <stdlib.h>
#include <string.h>

#include "machine/nx.h"

static machine_config load_delta(void) {
    machine_config c;
    char err[512] = "";
    cr_assert_eq(machine_config_load("machine/delta.ini", &c, err, sizeof err), 0, "%s", err);
    return c;
}

/* A machine on a fresh engine; free with done(). */
typedef struct rig {
    sim_engine *eng;
    machine *m;
    machine_config cfg;
} rig;

static rig make_with(const machine_config *c, int rows, int cols, const sim_config *sc) {
    rig r = {.cfg = *c};
    r.eng = sim_create(sc);
    r.m = machine_create(r.eng, c, rows, cols);
    cr_assert_not_null(r.m);
    return r;
}

static rig make(const machine_config *c, int rows, int cols) {
    return make_with(c, rows, cols, NULL);
}

static void done(rig *r) {
    machine_destroy(r->m);
    sim_destroy(r->eng);
}

/* ---- csend / crecv closed form ------------------------------------- */

typedef struct pp {
    int peer;
    uint64_t bytes;
    sim_time recv_done; /* receiver's clock after crecv */
    sim_time send_done; /* sender's clock after csend   */
    char buf[64];
} pp;

static void one_way(nx_node *me, void *arg) {
    pp *p = arg;
    char *data = calloc(1, p->bytes + 1);
    if (nx_mynode(me) == 0) {
        memcpy(data, "hello", p->bytes < 5 ? p->bytes : 5);
        nx_csendx(me, 7, data, p->bytes < 5 ? p->bytes : 5, p->bytes, p->peer, NX_COPY);
        p->send_done = nx_clock(me);
    } else if (nx_mynode(me) == p->peer) {
        size_t got = nx_crecv(me, 7, p->buf, sizeof p->buf);
        p->recv_done = nx_clock(me);
        cr_assert_eq(got, p->bytes < 5 ? p->bytes : 5);
        cr_assert_eq(nx_infocount(me), p->bytes);
        cr_assert_eq(nx_infonode(me), 0);
        cr_assert_eq(nx_infotype(me), 7);
    }
    free(data);
}

/* cyc(send) + hops * delay + stream(bytes + header) + cyc(recv), exactly */
static sim_time closed_form(const machine_config *c, int hops, uint64_t bytes) {
    sim_time s = machine_mcycles_to_ps(c, c->nx.send_overhead + c->nx.send_byte * bytes);
    sim_time r = machine_mcycles_to_ps(c, c->nx.recv_overhead + c->nx.recv_byte * bytes);
    return s + hops * c->net.router_delay_ps +
           machine_stream_ps(bytes + c->net.header_bytes, c->net.channel_bandwidth) + r;
}

Test(machine_nx, csend_crecv_closed_form) {
    machine_config c = load_delta();
    const uint64_t sizes[] = {0, 64, 1024, 16384, 131072, 1048576};
    const int hops[] = {1, 12, 31};
    for (size_t i = 0; i < 6; i++)
        for (size_t h = 0; h < 3; h++) {
            rig r = make(&c, 1, 32);
            pp p = {.peer = hops[h], .bytes = sizes[i]};
            cr_assert_eq(machine_run(r.m, one_way, &p), SIM_DONE, "%s", sim_report(r.eng));
            sim_time want = closed_form(&c, hops[h], sizes[i]);
            cr_assert_eq(p.recv_done, want, "%llu bytes %d hops: %lld, want %lld",
                         (unsigned long long)sizes[i], hops[h], (long long)p.recv_done,
                         (long long)want);
            sim_time sw = machine_mcycles_to_ps(&c, c.nx.send_overhead + c.nx.send_byte * sizes[i]);
            sim_time st = machine_stream_ps(sizes[i] + 16, 25000000);
            /* the tail has crossed into the router: the hops are ahead */
            cr_assert_eq(p.send_done, sw + st, "csend returns at injection");
            if (sizes[i] >= 5) cr_assert_eq(memcmp(p.buf, "hello", 5), 0);
            const nx_stats *s0 = nx_node_stats(machine_node(r.m, 0));
            cr_assert_eq(s0->msgs_sent, 1);
            cr_assert_eq(s0->bytes_sent, sizes[i]);
            done(&r);
        }
}

Test(machine_nx, packets_keep_the_closed_form_with_pipelining) {
    machine_config c = load_delta();
    c.net.packet_bytes = 4096;
    rig r = make(&c, 1, 32);
    pp p = {.peer = 9, .bytes = 10000}; /* 4096 + 4096 + 1808 */
    cr_assert_eq(machine_run(r.m, one_way, &p), SIM_DONE);
    sim_time s1 = machine_stream_ps(4096 + 16, 25000000),
             s3 = machine_stream_ps(1808 + 16, 25000000);
    sim_time want = machine_mcycles_to_ps(&c, c.nx.send_overhead + c.nx.send_byte * 10000) +
                    2 * s1 + 9 * c.net.router_delay_ps + s3 +
                    machine_mcycles_to_ps(&c, c.nx.recv_overhead + c.nx.recv_byte * 10000);
    cr_assert_eq(p.recv_done, want);
    done(&r);
}

/* ---- asynchronous calls, probing, hand-over ------------------------ */

static void async_prog(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 0) {
        int *v = malloc(4 * sizeof *v);
        for (int i = 0; i < 4; i++) v[i] = 10 + i;
        long id = nx_isendx(me, 3, v, 4 * sizeof *v, 1000, 1, NX_GIVE);
        int polls = 0;
        while (!nx_msgdone(me, id)) polls++;
        cr_assert_gt(polls, 0, "a 1000-byte send takes a while");
        long id2 = nx_isend(me, 4, "xyz", 4, 1);
        nx_msgwait(me, id2);
        nx_csend(me, 5, "late", 5, 1);
    } else {
        /* wait for the type-4 message to arrive before asking for anything */
        while (!nx_iprobe(me, 4)) {}
        cr_assert_eq(nx_infotype(me), 4);
        cr_assert_eq(nx_infocount(me), 4);
        /* type 3 arrived first and is buffered */
        size_t hb;
        int *v = nx_crecv_take(me, 3, &hb);
        cr_assert_eq(hb, 4 * sizeof(int));
        cr_assert_eq(nx_infocount(me), 1000);
        for (int i = 0; i < 4; i++) cr_assert_eq(v[i], 10 + i);
        free(v);
        char buf[8];
        long id = nx_irecv(me, NX_ANY, buf, sizeof buf);
        nx_msgwait(me, id);
        cr_assert_str_eq(buf, "xyz");
        long id3 = nx_irecv_take(me, 5);
        while (!nx_msgdone(me, id3)) {}
        size_t n;
        char *late = nx_take_payload(me, &n);
        cr_assert_eq(n, 5);
        cr_assert_str_eq(late, "late");
        free(late);
        cr_assert_eq(nx_node_stats(me)->msgs_recv, 3);
        cr_assert_gt(nx_node_stats(me)->probes, 1);
        cr_assert_eq(nx_node_stats(me)->probes_found, 1);
    }
}

Test(machine_nx, isend_irecv_probe_msgdone_take) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, async_prog, NULL), SIM_DONE, "%s", sim_report(r.eng));
    const nx_stats *s1 = nx_node_stats(machine_node(r.m, 1));
    cr_assert_eq(s1->unexpected_bytes, 0);
    cr_assert_eq(s1->unexpected_peak, 1004, "types 3 and 4 waited together");
    done(&r);
}

/* ---- gsync ----------------------------------------------------------- */

static void gsync_prog(nx_node *me, void *arg) {
    sim_time *out = arg;
    if (nx_mynode(me) == 1) nx_charge_cycles(me, 4000); /* node 1 arrives late */
    nx_gsync(me);
    out[nx_mynode(me)] = nx_clock(me);
}

Test(machine_nx, gsync_two_nodes_exact) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    sim_time out[2];
    cr_assert_eq(machine_run(r.m, gsync_prog, out), SIM_DONE);
    sim_time g = machine_mcycles_to_ps(&c, c.nx.gsync_stage);
    sim_time hop = c.net.router_delay_ps + machine_stream_ps(c.net.header_bytes, 25000000);
    sim_time late = machine_cycles_to_ps(&c, 4000);
    cr_assert_eq(out[0], late + g + hop + g + g, "node 0 leaves after sending down");
    cr_assert_eq(out[1], late + g + hop + g + g + hop + g);
    cr_assert_eq(nx_node_stats(machine_node(r.m, 0))->blocked_ps[NX_CALL_GSYNC], late + g + hop);
    done(&r);
}

static void gsync_many(nx_node *me, void *arg) {
    sim_time *out = arg;
    nx_charge_cycles(me, 100 * (uint64_t)(nx_mynode(me) % 7));
    for (int i = 0; i < 3; i++) nx_gsync(me);
    out[nx_mynode(me)] = nx_clock(me);
}

Test(machine_nx, gsync_is_a_barrier_on_the_whole_delta) {
    machine_config c = load_delta();
    rig r = make(&c, 16, 32);
    sim_time *out = calloc(512, sizeof *out);
    cr_assert_eq(machine_run(r.m, gsync_many, out), SIM_DONE, "%s", sim_report(r.eng));
    /* nobody leaves the last gsync before the latest arrival at the first */
    sim_time last_arrival = machine_cycles_to_ps(&c, 600);
    for (int i = 0; i < 512; i++) cr_assert_gt(out[i], last_arrival);
    cr_assert_eq(nx_node_stats(machine_node(r.m, 0))->sys_msgs, 3 * 4);
    free(out);
    done(&r);
}

/* ---- states ------------------------------------------------------------ */

static void states_prog(nx_node *me, void *arg) {
    (void)arg;
    nx_set_state(me, "render");
    nx_charge_cycles(me, 1000);
    nx_set_state(me, "compose");
    nx_charge_work(me, 10, 50500); /* 10 x 50.5 cycles */
    nx_set_state(me, "render");
    nx_charge_mcycles(me, 1500);
}

Test(machine_nx, state_times_accumulate) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 1);
    cr_assert_eq(machine_run(r.m, states_prog, NULL), SIM_DONE);
    nx_node *n = machine_node(r.m, 0);
    cr_assert_eq(machine_state_count(r.m), 2);
    cr_assert_eq(nx_state_ps_by_label(n, "render"), 1001500LL * 25);
    cr_assert_eq(nx_state_ps_by_label(n, "compose"), 505000LL * 25);
    cr_assert_eq(nx_node_stats(n)->compute_ps, (1001500LL + 505000) * 25);
    cr_assert_eq(machine_end_time(r.m), (1001500LL + 505000) * 25);
    done(&r);
}

/* Node 0 works 200 cycles before its first mark, then 1000 in render;
 * node 1 marks at once and renders 3000. */
static void late_mark_prog(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 0) nx_charge_cycles(me, 200);
    nx_set_state(me, "render");
    nx_charge_cycles(me, nx_mynode(me) == 0 ? 1000 : 3000);
}

/* Every picosecond of a node's run is in a state, before its first mark
 * (unlabelled_ps) or after its finish: the three add up to the end. */
Test(machine_nx, time_outside_every_state_is_measured) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, late_mark_prog, NULL), SIM_DONE);
    sim_time end = machine_end_time(r.m);
    cr_assert_eq(end, machine_cycles_to_ps(&c, 3000));
    for (int i = 0; i < 2; i++) {
        nx_node *n = machine_node(r.m, i);
        const nx_stats *st = nx_node_stats(n);
        cr_expect_eq(st->unlabelled_ps, machine_cycles_to_ps(&c, i == 0 ? 200 : 0));
        cr_expect_eq(nx_state_ps_by_label(n, "render") + st->unlabelled_ps + (end - st->finish),
                     end, "node %d", i);
    }
    cr_expect_eq(nx_node_stats(machine_node(r.m, 0))->finish, machine_cycles_to_ps(&c, 1200));
    done(&r);
}

/* ---- memory ------------------------------------------------------------ */

static void mem_prog(nx_node *me, void *arg) {
    uint64_t *mb = arg;
    nx_mem_charge(me, 4u << 20, "frame buffer");
    cr_assert(nx_mem_fits(me));
    nx_mem_charge(me, mb[nx_mynode(me)] << 20, "triangles");
    cr_assert_eq(nx_mem_fits(me), 2 + 4 + mb[nx_mynode(me)] <= 16);
    nx_mem_release(me, mb[nx_mynode(me)] << 20);
}

Test(machine_nx, memory_limit_is_recorded_not_fatal) {
    machine_config c = load_delta();
    c.mem.reserve_bytes = 2u << 20;
    c.mem.program_bytes = 0;
    rig r = make(&c, 1, 3);
    uint64_t mb[3] = {10, 11, 9}; /* node 1: 2 + 4 + 11 = 17 MB */
    cr_assert_eq(machine_run(r.m, mem_prog, mb), SIM_DONE);
    cr_assert_not(machine_fits(r.m));
    char buf[200];
    cr_assert_eq(machine_fit_report(r.m, buf, sizeof buf), 1);
    cr_assert(strstr(buf, "does not fit: node 1 needs 17.0 MB"), "%s", buf);
    cr_assert(strstr(buf, "triangles"), "%s", buf);
    cr_assert_eq(nx_node_stats(machine_node(r.m, 0))->mem_peak, 16u << 20);
    cr_assert_eq(nx_node_stats(machine_node(r.m, 1))->mem_used, 6u << 20);
    done(&r);
    mb[1] = 10;
    r = make(&c, 1, 3);
    cr_assert_eq(machine_run(r.m, mem_prog, mb), SIM_DONE);
    cr_assert(machine_fits(r.m));
    cr_assert_eq(machine_fit_report(r.m, buf, sizeof buf), -1);
    done(&r);
}

static void idle_prog(nx_node *me, void *arg) {
    (void)me;
    (void)arg;
}

Test(machine_nx, a_node_starts_with_the_reserve_and_the_program) {
    machine_config c = load_delta();
    c.mem.reserve_bytes = 3u << 20;
    c.mem.program_bytes = 5u << 20;
    rig r = make(&c, 1, 1);
    cr_assert_eq(machine_run(r.m, idle_prog, NULL), SIM_DONE);
    const nx_stats *s = nx_node_stats(machine_node(r.m, 0));
    cr_assert_eq(s->mem_used, 8u << 20);
    cr_assert_eq(s->mem_peak, 8u << 20);
    cr_assert_str_eq(s->mem_peak_what, "reserve and program");
    cr_assert(machine_fits(r.m));
    done(&r);
}

static void flood_prog(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 0) {
        for (int i = 0; i < 3; i++) nx_csendx(me, 1, NULL, 0, 5u << 20, 1, NX_COPY);
    } else {
        nx_charge_cycles(me, 40000000ull * 10); /* 10 s: everything has arrived */
        for (int i = 0; i < 3; i++) nx_crecv(me, 1, NULL, 0);
    }
}

Test(machine_nx, unexpected_messages_count_in_memory) {
    machine_config c = load_delta();
    c.mem.reserve_bytes = 2u << 20;
    c.mem.program_bytes = 0;
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, flood_prog, NULL), SIM_DONE);
    const nx_stats *s = nx_node_stats(machine_node(r.m, 1));
    cr_assert_eq(s->mem_peak, (2u << 20) + (15u << 20));
    cr_assert_str_eq(s->mem_peak_what, "unexpected messages");
    cr_assert_eq(s->mem_used, 2u << 20);
    cr_assert_not(machine_fits(r.m));
    done(&r);
}

/* ---- deadlock ------------------------------------------------------------ */

static void stuck_prog(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 2) return;
    nx_crecv(me, 40 + nx_mynode(me), NULL, 0);
}

Test(machine_nx, deadlock_report_names_nodes_in_crecv) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 3);
    cr_assert_eq(machine_run(r.m, stuck_prog, NULL), SIM_DEADLOCK);
    const char *rep = sim_report(r.eng);
    cr_assert(strstr(rep, "node 0 (0,0)"), "%s", rep);
    cr_assert(strstr(rep, "crecv(type 40)"), "%s", rep);
    cr_assert(strstr(rep, "node 1 (0,1)"), "%s", rep);
    cr_assert(strstr(rep, "crecv(type 41)"), "%s", rep);
    cr_assert_null(strstr(rep, "node 2 (0,2)"), "%s", rep);
    done(&r);
}

static void wait_forever(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 0) {
        long id = nx_irecv(me, 9, NULL, 0);
        nx_msgwait(me, id);
    } else {
        nx_gsync(me);
    }
}

Test(machine_nx, deadlock_report_names_msgwait_and_gsync) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, wait_forever, NULL), SIM_DEADLOCK);
    const char *rep = sim_report(r.eng);
    cr_assert(strstr(rep, "msgwait(id 1: irecv(type 9))"), "%s", rep);
    cr_assert(strstr(rep, "gsync (fan-out, waiting for node 0)"), "%s", rep);
    done(&r);
}

static void poll_forever(nx_node *me, void *arg) {
    (void)arg;
    while (!nx_iprobe(me, 1)) {}
}

Test(machine_nx, polling_forever_is_a_livelock) {
    machine_config c = load_delta();
    sim_config sc = {.livelock_window = 2 * SIM_MS};
    rig r = make_with(&c, 1, 2, &sc);
    cr_assert_eq(machine_run(r.m, poll_forever, NULL), SIM_LIVELOCK);
    cr_assert(strstr(sim_report(r.eng), "iprobe(type 1)"), "%s", sim_report(r.eng));
    done(&r);
}

static void bad_recv(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 0) nx_csend(me, 1, "0123456789", 10, 1);
    else {
        char small[4];
        nx_crecv(me, 1, small, sizeof small);
    }
}

Test(machine_nx, too_small_buffer_aborts_with_a_message) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, bad_recv, NULL), SIM_ABORTED);
    cr_assert(strstr(sim_report(r.eng), "10 bytes"), "%s", sim_report(r.eng));
    done(&r);
}

/* ---- ordering and the stats add up -------------------------------------- */

typedef struct traffic {
    int k;
} traffic;

static void all_to_all(nx_node *me, void *arg) {
    traffic *t = arg;
    int p = nx_numnodes(me), r = nx_mynode(me);
    long *ids = malloc(sizeof(long) * (size_t)p * (size_t)t->k);
    int n = 0;
    for (int j = 0; j < t->k; j++)
        for (int d = 0; d < p; d++) {
            int v[2] = {r, j};
            ids[n++] =
                nx_isendx(me, 2, v, sizeof v, 100 + 37 * (uint64_t)((r + d + j) % 11), d, NX_COPY);
        }
    int last[64];
    for (int s = 0; s < p; s++) last[s] = -1;
    for (int i = 0; i < p * t->k; i++) {
        int v[2];
        nx_crecv(me, 2, v, sizeof v);
        cr_assert_eq(nx_infonode(me), v[0]);
        cr_assert_eq(v[1], last[v[0]] + 1, "messages from one node arrive in order");
        last[v[0]] = v[1];
    }
    for (int i = 0; i < n; i++) nx_msgwait(me, ids[i]);
    free(ids);
}

Test(machine_nx, all_to_all_in_order_and_bytes_add_up) {
    machine_config c = load_delta();
    rig r = make(&c, 4, 8);
    traffic t = {.k = 3};
    cr_assert_eq(machine_run(r.m, all_to_all, &t), SIM_DONE, "%s", sim_report(r.eng));
    uint64_t sent = 0, recv = 0;
    for (int i = 0; i < 32; i++) {
        const nx_stats *s = nx_node_stats(machine_node(r.m, i));
        sent += s->bytes_sent;
        recv += s->bytes_recv;
        cr_assert_eq(s->msgs_recv, 32 * 3);
    }
    cr_assert_eq(sent, recv);
    cr_assert_eq(net_stats(machine_net(r.m))->transfers, 32 * 32 * 3);
    done(&r);
}

/* ---- quiet promises ------------------------------------------------- */

#include "machine/quiet.h"

/* The tree's minimum is the brute-force minimum after every update. */
Test(machine_quiet, tree_minimum_follows_every_update) {
    enum { N = 37 };
    quiet_tree q;
    cr_assert_eq(quiet_init(&q, N), 0);
    sim_time v[N] = {0};
    cr_assert_eq(quiet_min(&q), 0);
    uint64_t r = 12345;
    for (int step = 0; step < 5000; step++) {
        r = r * 6364136223846793005ull + 1442695040888963407ull;
        int i = (int)((r >> 33) % N);
        sim_time t = (sim_time)((r >> 13) % 1000);
        if (step % 97 == 0) t = SIM_NEVER;
        quiet_set(&q, i, t);
        v[i] = t;
        sim_time m = SIM_NEVER;
        for (int k = 0; k < N; k++)
            if (v[k] < m) m = v[k];
        cr_assert_eq(quiet_min(&q), m, "step %d", step);
        cr_assert_eq(quiet_of(&q, i), t);
    }
    quiet_free(&q);
}

/* Nodes 1..3 do units of work and poll after each, promising the quiet
 * their next unit gives; node 0 promises quiet until its one send to node
 * 2. What every poll sees, and when, is the same whether the machine
 * answers polls ahead of the clock (no hooks) or every poll takes a turn
 * (a hook installed): only the number of events differs. */
typedef struct poll_log {
    sim_time at[4][64];
    int found[4][64];
    int n[4];
} poll_log;

static void promise_prog(nx_node *me, void *arg) {
    poll_log *log = arg;
    int r = nx_mynode(me);
    if (r == 0) {
        nx_quiet_for(me, 900 * 1000);
        nx_charge_cycles(me, 900);
        nx_csend(me, 5, "x", 1, 2);
        return;
    }
    for (int u = 0; u < 40; u++) {
        nx_quiet_for(me, (uint64_t)(2000 + 10 * u) * 1000);
        nx_charge_cycles(me, (uint64_t)(37 + 11 * r + u % 7));
        int k = log->n[r]++;
        log->at[r][k] = nx_clock(me);
        log->found[r][k] = nx_iprobe(me, NX_ANY);
        char byte;
        if (log->found[r][k]) nx_crecv(me, 5, &byte, 1);
    }
}

static void quiet_state(void *ud, const sim_proc *p, sim_time t, const char *label) {
    (void)ud, (void)p, (void)t, (void)label;
}

/* How a promise run is made: polls answered ahead, every poll a turn
 * because a hook is installed, or because run-ahead is off. */
typedef enum { AHEAD, HOOKED, NO_RUN_AHEAD } promise_mode;

/* Run prog on a 1 x cols Delta the given way, its log (of `size` bytes)
 * cleared first; returns the engine's events. */
static uint64_t run_mode(nx_program prog, void *log, size_t size, int cols, promise_mode mode) {
    machine_config c = load_delta();
    rig r = make(&c, 1, cols);
    if (mode == NO_RUN_AHEAD) machine_set_run_ahead(r.m, false);
    if (mode == HOOKED) {
        sim_hooks h = {.state = quiet_state};
        sim_set_hooks(r.eng, &h);
    }
    memset(log, 0, size);
    cr_assert_eq(machine_run(r.m, prog, log), SIM_DONE, "%s", sim_report(r.eng));
    uint64_t events = sim_events_executed(r.eng);
    done(&r);
    return events;
}

/* Run prog the three ways into logs[0..2] (each `size` bytes), their
 * events into ev[AHEAD], ev[HOOKED], ev[NO_RUN_AHEAD]; the logs must agree. */
static void run_three_ways(nx_program prog, void *logs, size_t size, int cols, uint64_t ev[3]) {
    char *l = logs;
    for (int m = AHEAD; m <= NO_RUN_AHEAD; m++)
        ev[m] = run_mode(prog, l + (size_t)m * size, size, cols, (promise_mode)m);
    cr_assert_eq(memcmp(l, l + size, size), 0, "ahead and with every turn: the same");
    cr_assert_eq(memcmp(l, l + 2 * size, size), 0, "ahead and without run-ahead: the same");
}

Test(machine_quiet, polls_answered_ahead_see_what_turns_see) {
    static poll_log logs[3];
    uint64_t ev[3];
    run_three_ways(promise_prog, logs, sizeof *logs, 4, ev);
    const poll_log *ahead = &logs[AHEAD];
    uint64_t e_ahead = ev[AHEAD], e_turns = ev[HOOKED], e_off = ev[NO_RUN_AHEAD];
    cr_assert_eq(e_off, e_turns, "without run-ahead every poll is a turn");
    int found = 0;
    for (int k = 0; k < ahead->n[2]; k++) found += ahead->found[2][k];
    cr_assert_eq(found, 1, "node 2 finds the message once");
    cr_assert_lt(e_ahead, e_turns, "some polls were answered without a turn");
}

/* A send inside a promised quiet period is a program error. */
static void breaks_promise(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) != 0) return;
    nx_quiet_for(me, 1000 * 1000);
    nx_charge_cycles(me, 10);
    nx_csend(me, 1, NULL, 0, 1);
}

Test(machine_quiet, a_send_inside_the_promise_aborts) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, breaks_promise, NULL), SIM_ABORTED);
    const char *rep = sim_report(r.eng);
    cr_assert(strstr(rep, "inside the quiet period it promised"), "%s", rep);
    done(&r);
}

/* A message that reaches a node ends its promise: it may answer at once. */
static void answers_at_once(nx_node *me, void *arg) {
    (void)arg;
    if (nx_mynode(me) == 0) {
        nx_csend(me, 1, NULL, 0, 1);
        nx_crecv(me, 2, NULL, 0);
    } else {
        nx_quiet_for(me, 100000000ull * 1000);
        nx_crecv(me, 1, NULL, 0);
        nx_csend(me, 2, NULL, 0, 0);
    }
}

Test(machine_quiet, a_message_received_ends_the_promise) {
    machine_config c = load_delta();
    rig r = make(&c, 1, 2);
    cr_assert_eq(machine_run(r.m, answers_at_once, NULL), SIM_DONE, "%s", sim_report(r.eng));
    done(&r);
}

/* ---- a skipped turn (skip_sync, settle) --------------------------- */

typedef struct lag_log {
    nx_stats st[3];
    sim_time clock[3];
} lag_log;

/* Node 2 of the skipped-turn tests: `count` messages of 2,000 bytes to
 * node 0, 10 ms apart (the first at once). */
static void send_every_10ms(nx_node *me, int count, char *data) {
    for (int k = 0; k < count; k++) {
        nx_csend(me, 9, data, 2000, 0);
        nx_charge_cycles(me, 400 * 1000);
    }
}

/* A skipped-turn test's node records its counters and clock at its end. */
static void log_end(lag_log *log, nx_node *me) {
    log->st[nx_mynode(me)] = *nx_node_stats(me);
    log->clock[nx_mynode(me)] = nx_clock(me);
}

/* Run a skipped-turn test's program the three ways on 1 x 3 (their
 * counters and clocks must agree); the log of the run ahead. */
static const lag_log *run_lag(nx_program prog, uint64_t ev[3]) {
    static lag_log logs[3];
    run_three_ways(prog, logs, sizeof *logs, 3, ev);
    return &logs[AHEAD];
}

/* Node 0 sends, computes past the send's injection, waits for it (done
 * already: no turn needed), then declares memory while node 2's messages
 * arrive into its memory as unexpected ones; the declaration must happen
 * at the time it would have with the turn, or the peak moves. */
static void lag_prog(nx_node *me, void *arg) {
    lag_log *log = arg;
    int r = nx_mynode(me);
    char data[2000] = {0};
    if (r == 0) {
        long a = nx_isend(me, 3, data, 1000, 1);
        long b = nx_isend(me, 3, data, 10, 1);
        long c = nx_isend(me, 3, data, 10, 1);
        long d = nx_isend(me, 3, data, 10, 1);
        nx_charge_cycles(me, 1000 * 1000);  /* 25 ms: all four long injected */
        nx_crecv(me, 9, data, sizeof data); /* a turn: the engine sees that */
        nx_charge_cycles(me, 400 * 1000);   /* 10 ms more, past node 2's fourth */
        nx_msgwait(me, a);                  /* no turn: the engine stays at 25 ms */
        while (!nx_msgdone(me, b)) continue;
        nx_mem_charge(me, 5000, "a test buffer"); /* at 35 ms, as with the turn */
        nx_charge_cycles(me, 1000);
        nx_mem_release(me, 5000);
        nx_msgwait(me, c); /* no turn, twice: the crecv takes the one */
        nx_msgwait(me, d);
        for (int k = 1; k < 4; k++) nx_crecv(me, 9, data, sizeof data);
    } else if (r == 1) {
        for (int k = 0; k < 4; k++) nx_crecv(me, 3, data, sizeof data);
    } else {
        send_every_10ms(me, 4, data);
    }
    log_end(log, me);
}

Test(machine_nx, a_wait_on_a_completed_send_skips_its_turn_and_changes_nothing) {
    uint64_t ev[3];
    const lag_log *ahead = run_lag(lag_prog, ev);
    uint64_t e_ahead = ev[AHEAD], e_turns = ev[HOOKED], e_off = ev[NO_RUN_AHEAD];
    /* declared where the skipped turn would have been, at 35 ms, the
     * buffer overlaps node 2's second, third and fourth messages, waiting
     * unexpected (declared at the engine's 25 ms, it would miss the
     * fourth: where the skipped turn was matters) */
    machine_config c = load_delta();
    cr_assert_eq(ahead->st[0].mem_peak, c.mem.reserve_bytes + c.mem.program_bytes + 5000 + 3 * 2000,
                 "peak %llu", (unsigned long long)ahead->st[0].mem_peak);
    cr_assert_eq(e_off, e_turns);
    cr_assert_lt(e_ahead, e_turns, "the waits took no turn");
}

/* ---- a receive of a message already there (no turn) --------------- */

/* Node 0 wakes for node 1's type-5 message with node 1's type-3 one
 * already waiting beside it, computes 35 ms ahead of the engine, then
 * takes the type-3 message (it is there: no turn), declares and frees a
 * buffer, and waits for node 1's type-7 message (sent at 45 ms), while
 * node 2's five messages arrive into its memory as unexpected ones at
 * about 0, 10, 20, 30 and 40 ms. With the turn, the buffer is declared at
 * 35 ms over the first four and freed before the fifth. Declared where
 * the engine stands (before node 2's second) the peak would be lower;
 * left until the node's next change (after the fifth) it would be higher:
 * the place of the node's changes is its skipped turn's. */
static void early_recv_prog(nx_node *me, void *arg) {
    lag_log *log = arg;
    int r = nx_mynode(me);
    char data[2000] = {0};
    if (r == 0) {
        nx_crecv(me, 5, data, sizeof data); /* a turn, a wait */
        nx_charge_cycles(me, 1400 * 1000);  /* 35 ms */
        nx_crecv(me, 3, data, sizeof data); /* there already: no turn */
        nx_mem_charge(me, 5000, "a test buffer");
        nx_charge_cycles(me, 1000);
        nx_mem_release(me, 5000);
        nx_crecv(me, 7, data, sizeof data); /* a turn, a wait past the fifth */
        for (int k = 0; k < 5; k++) nx_crecv(me, 9, data, sizeof data);
    } else if (r == 1) {
        nx_csend(me, 3, data, 100, 0);
        nx_csend(me, 5, data, 10, 0);
        nx_charge_cycles(me, 1800 * 1000); /* 45 ms */
        nx_csend(me, 7, data, 10, 0);
    } else {
        send_every_10ms(me, 5, data);
    }
    log_end(log, me);
}

Test(machine_nx, a_receive_of_a_message_already_there_skips_its_turn_and_changes_nothing) {
    uint64_t ev[3];
    const lag_log *ahead = run_lag(early_recv_prog, ev);
    machine_config c = load_delta();
    uint64_t base = c.mem.reserve_bytes + c.mem.program_bytes;
    cr_assert_eq(ahead->st[0].mem_peak, base + 5000 + 4 * 2000, "peak %llu",
                 (unsigned long long)ahead->st[0].mem_peak);
    cr_assert_str_eq(ahead->st[0].mem_peak_what, "a test buffer");
    cr_assert_eq(ahead->st[0].mem_used, base);
    cr_assert_eq(ahead->st[0].unexpected_peak, 5 * 2000, "unexpected peak %llu",
                 (unsigned long long)ahead->st[0].unexpected_peak);
    cr_assert_eq(ev[NO_RUN_AHEAD], ev[HOOKED]);
    cr_assert_lt(ev[AHEAD], ev[HOOKED], "the receives took no turn");
}

/* ---- a send made ahead of the engine (no turn) ---------------------- */

typedef struct ahead_log {
    int from[2];     /* node 1: who sent the first and the second */
    sim_time got[2]; /* node 1's clock after each receive         */
    sim_time clock[3];
} ahead_log;

/* Nodes 0 and 2 send to node 1 between them at the same simulated time,
 * both after computing ahead of the engine: node 0 with an isend (handed
 * to the network in an event at the place its sync would have had; its
 * crecv's sync, later, does not carry it), node 2 with a csend (a turn). By the tie rule node 0 (spawned first) reaches the network
 * first, and its message holds node 1's ejection channel while node 2's
 * waits; handed over anywhere else in the order, node 2's would come
 * first. */
static void send_ahead_prog(nx_node *me, void *arg) {
    ahead_log *log = arg;
    int r = nx_mynode(me);
    char data[2000] = {0};
    nx_charge_cycles(me, 100);
    if (r == 0) {
        long id = nx_isend(me, 3, data, 2000, 1);
        nx_charge_cycles(me, 10);
        nx_crecv(me, 4, data, sizeof data);
        nx_msgwait(me, id);
    } else if (r == 2) {
        nx_csend(me, 3, data, 2000, 1);
    } else {
        for (int k = 0; k < 2; k++) {
            nx_crecv(me, 3, data, sizeof data);
            log->from[k] = nx_infonode(me);
            log->got[k] = nx_clock(me);
        }
        nx_csend(me, 4, data, 0, 0);
    }
    log->clock[r] = nx_clock(me);
}

Test(machine_nx, an_isend_ahead_of_the_engine_reaches_the_network_where_its_turn_would) {
    static ahead_log logs[3];
    uint64_t ev[3];
    run_three_ways(send_ahead_prog, logs, sizeof *logs, 3, ev);
    const ahead_log *ahead = &logs[AHEAD];
    cr_assert_eq(ahead->from[0], 0, "node 0's message first");
    cr_assert_eq(ahead->from[1], 2);
    cr_assert_lt(ahead->got[0], ahead->got[1]);
    cr_assert_leq(ev[AHEAD], ev[HOOKED], "%llu events ahead, %llu with every turn",
                  (unsigned long long)ev[AHEAD], (unsigned long long)ev[HOOKED]);
}
