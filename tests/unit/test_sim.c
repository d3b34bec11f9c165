/* test_sim.c: the event engine without processes: ordering, the tie rule,
 * cancellation, draining, contract violations, hooks. */
#include <criterion/criterion.h>

#include <stdlib.h>
#include <string.h>

#include "sim/sim.h"

/* A log of executed events: (time, tag). */
typedef struct evlog {
    int n;
    sim_time t[20000];
    uint64_t tag[20000];
} evlog;

static void log_event(sim_engine *eng, void *arg, uint64_t data) {
    evlog *l = arg;
    cr_assert_lt(l->n, 20000);
    l->t[l->n] = sim_now(eng);
    l->tag[l->n] = data;
    l->n++;
}

static uint64_t rng_state;
static uint64_t splitmix(void) {
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

Test(sim, events_run_in_time_order) {
    static evlog l;
    l.n = 0;
    sim_engine *eng = sim_create(NULL);
    rng_state = 1;
    for (int i = 0; i < 5000; i++)
        sim_schedule(eng, (sim_time)(splitmix() % 100000), log_event, &l, (uint64_t)i);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(l.n, 5000);
    cr_assert_eq(sim_events_executed(eng), 5000);
    for (int i = 1; i < l.n; i++) {
        cr_assert_leq(l.t[i - 1], l.t[i]);
        if (l.t[i - 1] == l.t[i])
            cr_assert_lt(l.tag[i - 1], l.tag[i],
                         "tie broken against "
                         "insertion order at %d",
                         i);
    }
    cr_assert_eq(sim_now(eng), l.t[l.n - 1]);
    sim_destroy(eng);
}

Test(sim, equal_times_run_in_insertion_order) {
    static evlog l;
    l.n = 0;
    sim_engine *eng = sim_create(NULL);
    /* Interleave two times so the heap has to reorder. */
    for (int i = 0; i < 1000; i++)
        sim_schedule(eng, (i % 2) ? 7 * SIM_NS : 3 * SIM_NS, log_event, &l, (uint64_t)i);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(l.n, 1000);
    for (int i = 0; i < 500; i++) {
        cr_assert_eq(l.t[i], 3 * SIM_NS);
        cr_assert_eq(l.tag[i], (uint64_t)(2 * i));
        cr_assert_eq(l.t[500 + i], 7 * SIM_NS);
        cr_assert_eq(l.tag[500 + i], (uint64_t)(2 * i + 1));
    }
    sim_destroy(eng);
}

/* Schedules a follower at the current time: it must run after everything
 * already scheduled for this instant. */
static evlog chain_log;
static void chain(sim_engine *eng, void *arg, uint64_t data) {
    log_event(eng, arg, data);
    if (data == 0) sim_schedule(eng, sim_now(eng), chain, arg, 100);
}

Test(sim, event_scheduled_now_runs_after_pending_ones) {
    chain_log.n = 0;
    sim_engine *eng = sim_create(NULL);
    sim_schedule(eng, 5, chain, &chain_log, 0);
    sim_schedule(eng, 5, chain, &chain_log, 1);
    sim_schedule(eng, 5, chain, &chain_log, 2);
    sim_schedule(eng, 6, chain, &chain_log, 3);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    uint64_t want[] = {0, 1, 2, 100, 3};
    cr_assert_eq(chain_log.n, 5);
    for (int i = 0; i < 5; i++) cr_assert_eq(chain_log.tag[i], want[i]);
    cr_assert_eq(chain_log.t[3], 5);
    sim_destroy(eng);
}

Test(sim, cancel_pending_ran_and_bogus) {
    static evlog l;
    l.n = 0;
    sim_engine *eng = sim_create(NULL);
    sim_event_id a = sim_schedule(eng, 10, log_event, &l, 1);
    sim_event_id b = sim_schedule(eng, 20, log_event, &l, 2);
    sim_event_id c = sim_schedule(eng, 30, log_event, &l, 3);
    cr_assert_neq(a, 0);
    cr_assert_neq(a, b);
    cr_assert(sim_cancel(eng, b));
    cr_assert_not(sim_cancel(eng, b), "second cancel must fail");
    cr_assert_not(sim_cancel(eng, 0));
    cr_assert_not(sim_cancel(eng, 0xFFFFFFFFull));
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(l.n, 2);
    cr_assert_eq(l.tag[0], 1);
    cr_assert_eq(l.tag[1], 3);
    cr_assert_eq(sim_events_executed(eng), 2);
    cr_assert_not(sim_cancel(eng, a), "cancel after it ran must fail");
    cr_assert_not(sim_cancel(eng, c));
    /* A reused slot must not accept the old id. */
    sim_event_id d = sim_schedule(eng, 40, log_event, &l, 4);
    cr_assert_neq(d, a);
    cr_assert_not(sim_cancel(eng, a));
    cr_assert_not(sim_cancel(eng, c));
    cr_assert(sim_cancel(eng, d));
    sim_destroy(eng);
}

/* Many random schedules and cancels checked against a sorted reference;
 * enough cancels to trigger the heap rebuild. */
static int cmp_ref(const void *a, const void *b) {
    const uint64_t *x = a, *y = b; /* [time, order scheduled] pairs */
    if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
    return x[1] < y[1] ? -1 : (x[1] > y[1]);
}

Test(sim, random_cancels_match_reference) {
    static evlog l;
    static sim_event_id ids[12000];
    static uint64_t ref[12000][2];
    static bool cancelled[12000];
    l.n = 0;
    memset(cancelled, 0, sizeof cancelled);
    sim_engine *eng = sim_create(NULL);
    rng_state = 99;
    int n = 12000;
    for (int i = 0; i < n; i++)
        ids[i] = sim_schedule(eng, (sim_time)(splitmix() % 5000), log_event, &l, (uint64_t)i);
    for (int i = 0; i < n; i++)
        if (splitmix() % 3 != 0) {
            cr_assert(sim_cancel(eng, ids[i]));
            cancelled[i] = true;
        }
    int m = 0;
    rng_state = 99;
    for (int i = 0; i < n; i++) {
        uint64_t t = splitmix() % 5000;
        if (!cancelled[i]) {
            ref[m][0] = t;
            ref[m][1] = (uint64_t)i;
            m++;
        }
    }
    qsort(ref, (size_t)m, sizeof ref[0], cmp_ref);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(l.n, m);
    for (int i = 0; i < m; i++) {
        cr_assert_eq((uint64_t)l.t[i], ref[i][0]);
        cr_assert_eq(l.tag[i], ref[i][1]);
    }
    for (int i = 0; i < n; i++) cr_assert_not(sim_cancel(eng, ids[i]));
    sim_destroy(eng);
}

Test(sim, events_without_processes_drain_to_done) {
    static evlog l;
    l.n = 0;
    sim_engine *eng = sim_create(NULL);
    sim_schedule(eng, 3 * SIM_MS, log_event, &l, 9);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(sim_now(eng), 3 * SIM_MS);
    cr_assert_eq(l.n, 1);
    cr_assert(strstr(sim_report(eng), "done") != NULL);
    /* The engine can be run again with more work. */
    sim_schedule(eng, 4 * SIM_MS, log_event, &l, 10);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(l.n, 2);
    sim_destroy(eng);
}

Test(sim, empty_engine_is_done) {
    sim_engine *eng = sim_create(NULL);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(sim_now(eng), 0);
    sim_destroy(eng);
}

static void late(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    (void)data;
    sim_schedule(eng, sim_now(eng) - 1, late, NULL, 0);
}

Test(sim, scheduling_in_the_past_exits_1, .exit_code = 1) {
    sim_engine *eng = sim_create(NULL);
    sim_schedule(eng, 10, late, NULL, 0);
    sim_run(eng);
}

static void stopper(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    sim_stop(eng, "callback %llu gave up", (unsigned long long)data);
}

Test(sim, stop_from_a_callback) {
    static evlog l;
    l.n = 0;
    sim_engine *eng = sim_create(NULL);
    sim_schedule(eng, 1, log_event, &l, 1);
    sim_schedule(eng, 2, stopper, NULL, 7);
    sim_schedule(eng, 3, log_event, &l, 3);
    cr_assert_eq(sim_run(eng), SIM_ABORTED);
    cr_assert_eq(l.n, 1);
    cr_assert(strstr(sim_report(eng), "callback 7 gave up") != NULL, "report: %s", sim_report(eng));
    sim_destroy(eng);
}

Test(sim, event_time_limit) {
    static evlog l;
    l.n = 0;
    sim_config cfg = {.time_limit = 5 * SIM_US};
    sim_engine *eng = sim_create(&cfg);
    sim_schedule(eng, 5 * SIM_US, log_event, &l, 1); /* at the limit: runs */
    sim_schedule(eng, 5 * SIM_US + 1, log_event, &l, 2);
    cr_assert_eq(sim_run(eng), SIM_TIME_LIMIT);
    cr_assert_eq(l.n, 1);
    cr_assert(strstr(sim_report(eng), "time limit") != NULL);
    sim_destroy(eng);
}

Test(sim, status_names) {
    cr_assert_str_eq(sim_status_name(SIM_DONE), "done");
    cr_assert_str_eq(sim_status_name(SIM_DEADLOCK), "deadlock");
    cr_assert_str_eq(sim_status_name(SIM_LIVELOCK), "livelock");
    cr_assert_str_eq(sim_status_name(SIM_TIME_LIMIT), "time limit");
    cr_assert_str_eq(sim_status_name(SIM_ABORTED), "aborted");
}

Test(sim, default_time_limit_is_one_hour) {
    static evlog l;
    l.n = 0;
    sim_engine *eng = sim_create(NULL);
    sim_schedule(eng, 3600 * SIM_SEC, log_event, &l, 1);
    sim_schedule(eng, 3600 * SIM_SEC + 1, log_event, &l, 2);
    cr_assert_eq(sim_run(eng), SIM_TIME_LIMIT);
    cr_assert_eq(l.n, 1);
    sim_destroy(eng);
}

Test(sim, time_spans_are_read_exactly) {
    static const struct {
        const char *text;
        sim_time from, to;
    } good[] = {
        {"10:20", 10 * SIM_MS, 20 * SIM_MS},
        {"1.5ms:2ms", 1500 * SIM_US, 2 * SIM_MS},
        {"150us:300us", 150 * SIM_US, 300 * SIM_US},
        {"0:1s", 0, SIM_SEC},
        {"0.0000000001:1ps", 0, 1}, /* below a picosecond is cut */
        {"0.000000001:2ps", 1, 2},  /* a millionth of a microsecond: 1 ps */
        {"7ns:8ns", 7 * SIM_NS, 8 * SIM_NS},
        {"0.1:0.3", 100 * SIM_US, 300 * SIM_US},
    };
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        sim_time w[2] = {-1, -1};
        cr_assert_eq(sim_time_span_parse(good[i].text, w), 0, "%s", good[i].text);
        cr_expect_eq(w[0], good[i].from, "%s: from %lld", good[i].text, (long long)w[0]);
        cr_expect_eq(w[1], good[i].to, "%s: to %lld", good[i].text, (long long)w[1]);
    }
    static const char *const bad[] = {"",      ":",       "10",           "10:",  ":20",
                                      "20:10", "10:10",   "1x:2",         "-1:3", "1:2min",
                                      "a:b",   "1e3:2e3", "99999999999:1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sim_time w[2];
        cr_expect_eq(sim_time_span_parse(bad[i], w), -1, "'%s' taken", bad[i]);
    }
}
