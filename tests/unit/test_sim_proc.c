/* test_sim_proc.c: simulated processes: clocks, sync, sleep, conditions,
 * timeouts, hooks, many processes. */
#include <criterion/criterion.h>

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sim/sim.h"
#include "sim/stack.h"

/* ---- clocks and sync ------------------------------------------------ */

static int shared_counter;
static sim_time seen_now[8], seen_clock[8];

static void charger(sim_proc *p, void *arg) {
    (void)arg;
    sim_engine *eng = sim_proc_engine(p);
    cr_assert_eq(sim_current(eng), p);
    cr_assert_eq(sim_clock(p), 2 * SIM_NS);
    sim_charge(p, 10 * SIM_NS);
    shared_counter++; /* no yield: nobody else ran in between */
    seen_now[0] = sim_now(eng);
    seen_clock[0] = sim_clock(p);
    sim_sync(p);
    seen_now[1] = sim_now(eng);
    seen_clock[1] = sim_clock(p);
    sim_sleep_until(p, 5 * SIM_NS); /* in the past: no-op */
    cr_assert_eq(sim_clock(p), 12 * SIM_NS);
    sim_sleep_until(p, 40 * SIM_NS);
    seen_now[2] = sim_now(eng);
    sim_charge(p, 3 * SIM_NS); /* finishing syncs to the local clock */
}

Test(sim_proc, charge_sync_and_sleep) {
    shared_counter = 0;
    sim_engine *eng = sim_create(NULL);
    sim_proc *p = sim_spawn(eng, "charger", charger, NULL, 2 * SIM_NS);
    cr_assert_eq(sim_proc_index(p), 0);
    cr_assert_str_eq(sim_proc_name(p), "charger");
    cr_assert_eq(sim_proc_count(eng), 1);
    cr_assert_eq(sim_proc_at(eng, 0), p);
    cr_assert_null(sim_proc_at(eng, 1));
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(seen_now[0], 2 * SIM_NS);
    cr_assert_eq(seen_clock[0], 12 * SIM_NS);
    cr_assert_eq(seen_now[1], 12 * SIM_NS);
    cr_assert_eq(seen_clock[1], 12 * SIM_NS);
    cr_assert_eq(seen_now[2], 40 * SIM_NS);
    cr_assert_eq(sim_now(eng), 43 * SIM_NS);
    cr_assert(sim_proc_finished(p));
    cr_assert_null(sim_current(eng));
    sim_destroy(eng);
}

/* Order log shared by the next tests: "A1 B1 ...". */
static char order[4096];
static void note(const char *s) {
    strcat(order, s);
    strcat(order, " ");
}

static void event_note(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    (void)data;
    note(arg);
}

static void sync_at_now(sim_proc *p, void *arg) {
    (void)arg;
    sim_engine *eng = sim_proc_engine(p);
    sim_schedule(eng, sim_now(eng), event_note, "E", 0);
    note("P1");
    sim_sync(p); /* clock == now, still goes through the queue */
    note("P2");
}

Test(sim_proc, sync_at_now_lets_pending_events_run_first) {
    order[0] = 0;
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "p", sync_at_now, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_str_eq(order, "P1 E P2 ");
    sim_destroy(eng);
}

/* sim_place: the place a process is told a sync at t would resume it at
 * is the place it then runs at; an event scheduled for t earlier comes
 * before it, one scheduled at t itself after it. */
static sim_place seen_first, seen_later;
static void place_event(sim_engine *eng, void *arg, uint64_t data) {
    (void)data;
    *(sim_place *)arg = sim_place_now(eng);
}

static void placed(sim_proc *p, void *arg) {
    sim_place *told = arg;
    sim_engine *eng = sim_proc_engine(p);
    sim_schedule(eng, 10, place_event, &seen_first, 0);
    sim_charge(p, 10);
    *told = sim_place_sync(p, 10);
    sim_sync(p);
    cr_assert(sim_place_now(eng).t == told->t && sim_place_now(eng).rank == told->rank,
              "resumed where it was told");
    sim_schedule(eng, 10, place_event, &seen_later, 0);
    sim_sync(p); /* at now: after the event just scheduled */
}

Test(sim_proc, a_sync_resumes_at_the_place_it_was_told) {
    sim_engine *eng = sim_create(NULL);
    sim_place told;
    sim_spawn(eng, "p", placed, &told, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert(sim_place_before(seen_first, told));
    cr_assert(sim_place_before(told, seen_later));
    cr_assert_not(sim_place_before(told, told));
    sim_destroy(eng);
}

/* sim_schedule_ahead: b's events at 10 run where its sync at 10 would
 * resume it (after a, index 0, before c, index 2; after an event
 * scheduled for 10 earlier, before one scheduled at 10 itself), in the
 * order made; b's sync right after them at the same clock carries the
 * last one (one event fewer); one made at 15 and left behind by a sync
 * at 20 runs at 15 on its own. */
static void ahead_a(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 10);
    sim_sync(p);
    note("a");
    sim_schedule(sim_proc_engine(p), 10, event_note, "s", 0);
}

static void ahead_b(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 10);
    sim_schedule_ahead(p, event_note, "b1", 0);
    sim_schedule_ahead(p, event_note, "b2", 0);
    sim_sync(p);
    note("b");
    sim_charge(p, 5);
    sim_schedule_ahead(p, event_note, "b15", 0);
    sim_charge(p, 5);
    sim_sync(p);
    note("b20");
}

static void ahead_c(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 10);
    sim_sync(p);
    note("c");
}

Test(sim_proc, events_scheduled_ahead_run_at_the_place_of_the_sync) {
    order[0] = 0;
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "a", ahead_a, NULL, 0);
    sim_spawn(eng, "b", ahead_b, NULL, 0);
    sim_spawn(eng, "c", ahead_c, NULL, 0);
    sim_schedule(eng, 10, event_note, "e", 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_str_eq(order, "e a b1 b2 b c s b15 b20 ");
    /* 3 starts, e, a, b1, b (with b2), c, s, b15, b20 */
    cr_assert_eq(sim_events_executed(eng), 11, "the sync carried b2: %llu events",
                 (unsigned long long)sim_events_executed(eng));
    sim_destroy(eng);
}

static void ahead_at_now(sim_proc *p, void *arg) {
    (void)arg;
    sim_schedule_ahead(p, event_note, "x", 0);
}

Test(sim_proc, scheduling_ahead_at_the_engine_clock_exits_1, .exit_code = 1) {
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "p", ahead_at_now, NULL, 0);
    sim_run(eng);
}

static void named(sim_proc *p, void *arg) {
    (void)arg;
    char buf[32];
    snprintf(buf, sizeof buf, "%s@%lld", sim_proc_name(p), (long long)sim_clock(p));
    note(buf);
}

Test(sim_proc, processes_start_at_their_time_in_spawn_order) {
    order[0] = 0;
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "c", named, NULL, 5);
    sim_spawn(eng, "a", named, NULL, 1);
    sim_spawn(eng, "b", named, NULL, 5);
    sim_spawn(eng, "d", named, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_str_eq(order, "d@0 a@1 c@5 b@5 ");
    sim_destroy(eng);
}

static void child_body(sim_proc *p, void *arg) {
    (void)arg;
    note(sim_proc_name(p));
}

static void spawner(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 100);
    sim_sync(p);
    sim_spawn(sim_proc_engine(p), "child", child_body, NULL, 150);
    note("parent");
}

Test(sim_proc, spawn_from_a_process) {
    order[0] = 0;
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "parent", spawner, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_str_eq(order, "parent child ");
    cr_assert_eq(sim_now(eng), 150);
    sim_destroy(eng);
}

static void body_outside(sim_proc *p, void *arg) {
    (void)p;
    (void)arg;
}

Test(sim_proc, proc_call_outside_its_body_exits_1, .exit_code = 1) {
    sim_engine *eng = sim_create(NULL);
    sim_proc *p = sim_spawn(eng, "x", body_outside, NULL, 0);
    sim_sync(p);
}

/* ---- many processes -------------------------------------------------- */

#define MANY  4096
#define STEPS 8
static sim_time last_seen;
static uint64_t steps_done, order_hash;

static void sleeper(sim_proc *p, void *arg) {
    (void)arg;
    int i = sim_proc_index(p);
    sim_time step = (sim_time)(i % 13 + 1) * SIM_NS;
    for (int s = 0; s < STEPS; s++) {
        sim_sleep_until(p, sim_clock(p) + step);
        sim_time now = sim_now(sim_proc_engine(p));
        cr_assert_eq(now, sim_clock(p));
        cr_assert_geq(now, last_seen, "time went backwards");
        last_seen = now;
        steps_done++;
        order_hash = (order_hash ^ (uint64_t)i) * 0x100000001B3ull;
    }
}

static uint64_t run_many(void) {
    last_seen = 0;
    steps_done = 0;
    order_hash = 0xCBF29CE484222325ull;
    sim_config cfg = {.stack_bytes = 64 * 1024};
    sim_engine *eng = sim_create(&cfg);
    char name[32];
    for (int i = 0; i < MANY; i++) {
        snprintf(name, sizeof name, "sleeper %d", i);
        sim_spawn(eng, name, sleeper, NULL, (sim_time)(i % 5));
    }
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_eq(steps_done, (uint64_t)MANY * STEPS);
    for (int i = 0; i < MANY; i++) {
        const sim_proc *p = sim_proc_at(eng, i);
        cr_assert(sim_proc_finished(p));
        cr_assert_eq(sim_clock(p), (sim_time)(i % 5) + STEPS * (sim_time)(i % 13 + 1) * SIM_NS);
    }
    sim_destroy(eng);
    return order_hash;
}

Test(sim_proc, four_thousand_processes_interleave_sleeps) {
    uint64_t h1 = run_many();
    uint64_t h2 = run_many();
    cr_assert_eq(h1, h2, "two runs interleaved differently");
}

/* ---- the stack set -------------------------------------------------- */

/* Whether the byte at p can be read: write(2) from it fails with EFAULT
 * where it cannot, instead of faulting. */
static bool readable(int fd, const void *p) {
    ssize_t w = write(fd, p, 1);
    return w == 1 || errno != EFAULT;
}

Test(sim_proc, stack_set_hands_out_disjoint_guarded_stacks) {
    enum { N = 60 }; /* three chunks: 16 + 32 + 64 slots */
    sim_stack_set set;
    sim_stack st[N];
    sim_stack_set_init(&set, 20000);
    cr_assert_geq(set.usable, 20000);
    cr_assert_eq(set.usable % 4096, 0);
    FILE *sink = tmpfile();
    cr_assert_not_null(sink);
    int fd = fileno(sink);
    for (int i = 0; i < N; i++) {
        cr_assert(sim_stack_take(&set, &st[i]), "stack %d: %s", i, strerror(errno));
        cr_assert_eq(st[i].size, set.usable);
        cr_assert_eq(st[i].asked, 20000);
        cr_assert_eq((char *)st[i].lo - (char *)st[i].map, (ptrdiff_t)set.guard);
        char *lo = st[i].lo;
        lo[0] = 1; /* both ends are writable */
        lo[st[i].size - 1] = 2;
        cr_assert(!readable(fd, lo - 1), "stack %d: the byte below is not guarded", i);
        cr_assert(!readable(fd, st[i].map), "stack %d: its guard's first byte is readable", i);
    }
    cr_assert_eq(set.nchunks, 3);
    for (int i = 0; i < N; i++)
        for (int j = 0; j < i; j++) {
            uintptr_t a = (uintptr_t)st[i].map, b = (uintptr_t)st[j].map;
            cr_assert(a + st[i].map_size <= b || b + st[j].map_size <= a,
                      "stacks %d and %d overlap", i, j);
        }
    sim_stack_set_free(&set);
    cr_assert_eq(set.nchunks, 0);
    cr_assert_null(set.chunks);
    fclose(sink);
}

/* ---- conditions ------------------------------------------------------ */

#define QCAP  4
#define ITEMS 200
typedef struct pc {
    sim_cond not_empty, not_full;
    int buf[QCAP], head, count;
    int consumed[ITEMS], nconsumed;
    sim_time last_time;
} pc;

static void producer(sim_proc *p, void *arg) {
    pc *q = arg;
    sim_engine *eng = sim_proc_engine(p);
    for (int i = 0; i < ITEMS; i++) {
        sim_charge(p, 3 * SIM_NS);
        sim_sync(p);
        while (q->count == QCAP) sim_wait(p, &q->not_full, SIM_NEVER, "buffer space");
        q->buf[(q->head + q->count) % QCAP] = i;
        q->count++;
        sim_signal_one(eng, &q->not_empty);
    }
}

static void consumer(sim_proc *p, void *arg) {
    pc *q = arg;
    sim_engine *eng = sim_proc_engine(p);
    for (int i = 0; i < ITEMS; i++) {
        sim_sync(p);
        while (q->count == 0) sim_wait(p, &q->not_empty, SIM_NEVER, "an item");
        q->consumed[q->nconsumed++] = q->buf[q->head];
        q->head = (q->head + 1) % QCAP;
        q->count--;
        sim_signal_one(eng, &q->not_full);
        sim_charge(p, (i % 3 == 0 ? 10 : 1) * SIM_NS); /* uneven speed */
    }
    q->last_time = sim_clock(p);
}

Test(sim_proc, producer_consumer_with_conditions) {
    static pc q;
    memset(&q, 0, sizeof q);
    sim_cond_init(&q.not_empty);
    sim_cond_init(&q.not_full);
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "consumer", consumer, &q, 0);
    sim_spawn(eng, "producer", producer, &q, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_eq(q.nconsumed, ITEMS);
    for (int i = 0; i < ITEMS; i++) cr_assert_eq(q.consumed[i], i);
    /* The consumer is the bottleneck: 67 slow items at 10 ns, 133 at 1 ns. */
    cr_assert_geq(q.last_time, 67 * 10 * SIM_NS + 133 * SIM_NS);
    cr_assert_eq(sim_now(eng), q.last_time);
    sim_destroy(eng);
}

static sim_cond tcond;
static bool t_result[4];
static sim_time t_clock[4];

static void timed_waiter(sim_proc *p, void *arg) {
    (void)arg;
    /* Nobody signals the first wait: it times out at the deadline. */
    t_result[0] = sim_wait(p, &tcond, 50 * SIM_NS, "first");
    t_clock[0] = sim_clock(p);
    /* The signaller wakes the second one at 80 ns, before 200 ns. */
    t_result[1] = sim_wait(p, &tcond, 200 * SIM_NS, "second");
    t_clock[1] = sim_clock(p);
    /* A deadline already passed returns false at once. */
    t_result[2] = sim_wait(p, &tcond, sim_clock(p), "third");
    t_clock[2] = sim_clock(p);
}

static void signal_at_80(sim_proc *p, void *arg) {
    (void)arg;
    sim_sleep_until(p, 80 * SIM_NS);
    cr_assert(sim_signal_one(sim_proc_engine(p), &tcond));
    cr_assert_not(sim_signal_one(sim_proc_engine(p), &tcond));
}

Test(sim_proc, wait_with_timeout) {
    sim_cond_init(&tcond);
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "waiter", timed_waiter, NULL, 10 * SIM_NS);
    sim_spawn(eng, "signaller", signal_at_80, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_not(t_result[0]);
    cr_assert_eq(t_clock[0], 50 * SIM_NS);
    cr_assert(t_result[1]);
    cr_assert_eq(t_clock[1], 80 * SIM_NS);
    cr_assert_not(t_result[2]);
    cr_assert_eq(t_clock[2], 80 * SIM_NS);
    /* The cancelled 200 ns timeout did not run: the run ends at 80 ns. */
    cr_assert_eq(sim_now(eng), 80 * SIM_NS);
    cr_assert_not(sim_cond_has_waiters(&tcond));
    sim_destroy(eng);
}

static sim_cond all_cond;
static void all_waiter(sim_proc *p, void *arg) {
    (void)arg;
    /* Later spawns start waiting earlier: wake order = waiting order. */
    cr_assert(sim_wait(p, &all_cond, SIM_NEVER, "the broadcast"));
    cr_assert_eq(sim_clock(p), 1000);
    note(sim_proc_name(p));
}

static void broadcaster_cb(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    (void)data;
    sim_signal_all(eng, &all_cond);
}

Test(sim_proc, signal_all_wakes_in_waiting_order) {
    order[0] = 0;
    sim_cond_init(&all_cond);
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "w0", all_waiter, NULL, 30);
    sim_spawn(eng, "w1", all_waiter, NULL, 20);
    sim_spawn(eng, "w2", all_waiter, NULL, 10);
    sim_spawn(eng, "w3", all_waiter, NULL, 20);
    sim_schedule(eng, 1000, broadcaster_cb, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_str_eq(order, "w2 w1 w3 w0 ");
    sim_destroy(eng);
}

/* A predicate checked then waited on at the same instant as a signal that
 * is already scheduled must not lose the wake-up. */
static sim_cond race_cond;
static bool race_flag;
static void set_flag(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    (void)data;
    race_flag = true;
    sim_signal_all(eng, &race_cond);
}

/* Runs at t=100 before the waiter's wake-up (events scheduled earlier come
 * first) and schedules set_flag for that same instant: the tie rule runs
 * it after the waiter's wake-up, between its check and its wait. */
static void schedule_flag(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    (void)data;
    sim_schedule(eng, 100, set_flag, NULL, 0);
}

static void race_waiter(sim_proc *p, void *arg) {
    (void)arg;
    sim_sleep_until(p, 100);
    cr_assert_not(race_flag);
    while (!race_flag) sim_wait(p, &race_cond, SIM_NEVER, "the flag");
    note("woke");
}

Test(sim_proc, check_then_wait_does_not_lose_same_instant_signal) {
    order[0] = 0;
    race_flag = false;
    sim_cond_init(&race_cond);
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "w", race_waiter, NULL, 0);
    sim_schedule(eng, 100, schedule_flag, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_str_eq(order, "woke ");
    sim_destroy(eng);
}

/* ---- the tie rule for processes -------------------------------------- */

/* Sleeps until t=100, after a first sleep whose length depends on its
 * index: so the processes schedule their t=100 wakes in reverse order. */
static void tie_sleeper(sim_proc *p, void *arg) {
    (void)arg;
    sim_sleep_until(p, 10 * (4 - sim_proc_index(p)));
    sim_sleep_until(p, 100);
    char s[8];
    snprintf(s, sizeof s, "p%d", sim_proc_index(p));
    note(s);
}

static void tie_event(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    (void)data;
    note(arg);
}

static void tie_scheduler_now(sim_engine *eng, void *arg, uint64_t data);

/* Scheduled at t=20 for t=100, and at t=100 for t=100. */
static void tie_scheduler(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    (void)data;
    sim_schedule(eng, 100, tie_event, "early", 0);
    sim_schedule(eng, 100, tie_scheduler_now, NULL, 0);
}

static void tie_scheduler_now(sim_engine *eng, void *arg, uint64_t data) {
    (void)arg;
    (void)data;
    sim_schedule(eng, 100, tie_event, "same", 0);
}

/* At one instant: events scheduled before it (in their order), then the
 * processes' wakes scheduled before it in spawn order, whatever order they
 * were scheduled in, then what that instant scheduled. */
Test(sim_proc, equal_times_events_then_processes_by_index_then_same_instant) {
    order[0] = 0;
    sim_engine *eng = sim_create(NULL);
    for (int i = 0; i < 4; i++) sim_spawn(eng, "sleeper", tie_sleeper, NULL, 0);
    sim_schedule(eng, 20, tie_scheduler, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_str_eq(order, "early p0 p1 p2 p3 same ");
    sim_destroy(eng);
}

/* ---- run-ahead -------------------------------------------------------- */

static bool ahead_answers[4];

static void ahead_proc(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 50);
    ahead_answers[0] = sim_run_ahead(p, 100); /* 50 < 100: carries on */
    cr_assert_eq(sim_now(sim_proc_engine(p)), 0);
    sim_charge(p, 50);
    ahead_answers[1] = sim_run_ahead(p, 100); /* 100 is not before 100 */
    sim_sync(p);
    cr_assert_eq(sim_now(sim_proc_engine(p)), 100);
    sim_poll_charge(p, 10, "nothing");
    ahead_answers[2] = sim_run_ahead(p, 1000); /* only a fruitless poll */
    sim_charge(p, 10);
    ahead_answers[3] = sim_run_ahead(p, 1000); /* work since: carries on */
}

/* sim_run_ahead: before safe_until, after work, and without hooks only. */
Test(sim_proc, run_ahead_only_before_the_safe_time_and_after_work) {
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "a", ahead_proc, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert(ahead_answers[0]);
    cr_assert_not(ahead_answers[1]);
    cr_assert_not(ahead_answers[2]);
    cr_assert(ahead_answers[3]);
    cr_assert_eq(sim_now(eng), 120);
    sim_destroy(eng);
}

static void noop_state(void *ud, const sim_proc *p, sim_time t, const char *label) {
    (void)ud, (void)p, (void)t, (void)label;
}

static void hooked_proc(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 50);
    ahead_answers[0] = sim_run_ahead(p, 100);
}

/* With a hook installed every process takes its turns. */
Test(sim_proc, run_ahead_refused_while_hooked) {
    sim_engine *eng = sim_create(NULL);
    sim_hooks h = {.state = noop_state};
    sim_set_hooks(eng, &h);
    sim_spawn(eng, "a", hooked_proc, NULL, 0);
    ahead_answers[0] = true;
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_not(ahead_answers[0]);
    sim_destroy(eng);
}

/* ---- hooks ----------------------------------------------------------- */

typedef struct hooklog {
    char text[1024];
} hooklog;

static void h_state(void *ud, const sim_proc *p, sim_time t, const char *l) {
    char b[128];
    snprintf(b, sizeof b, "S:%s:%lld:%s ", sim_proc_name(p), (long long)t, l);
    strcat(((hooklog *)ud)->text, b);
}
static void h_instant(void *ud, const sim_proc *p, sim_time t, const char *l) {
    char b[128];
    snprintf(b, sizeof b, "I:%s:%lld:%s ", sim_proc_name(p), (long long)t, l);
    strcat(((hooklog *)ud)->text, b);
}
static void h_block(void *ud, const sim_proc *p, sim_time t, const char *why) {
    char b[128];
    snprintf(b, sizeof b, "B:%s:%lld:%s ", sim_proc_name(p), (long long)t, why);
    strcat(((hooklog *)ud)->text, b);
}
static void h_unblock(void *ud, const sim_proc *p, sim_time t, bool sig) {
    char b[128];
    snprintf(b, sizeof b, "U:%s:%lld:%d ", sim_proc_name(p), (long long)t, sig);
    strcat(((hooklog *)ud)->text, b);
}

static sim_cond hook_cond;
static void marker(sim_proc *p, void *arg) {
    (void)arg;
    sim_mark_state(p, "Render");
    sim_charge(p, 7);
    sim_mark_instant(p, "sent");
    sim_mark_state(p, "Idle");
    sim_wait(p, &hook_cond, 20, "nothing");
}

Test(sim_proc, hooks_see_states_instants_and_blocking) {
    static hooklog log;
    log.text[0] = 0;
    sim_cond_init(&hook_cond);
    sim_engine *eng = sim_create(NULL);
    sim_hooks h = {
        .ud = &log, .state = h_state, .instant = h_instant, .block = h_block, .unblock = h_unblock};
    sim_set_hooks(eng, &h);
    sim_spawn(eng, "m", marker, NULL, 3);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_str_eq(log.text, "S:m:3:Render I:m:10:sent S:m:10:Idle "
                               "B:m:10:nothing U:m:20:0 ");
    /* Without hooks, the marks are silent. */
    log.text[0] = 0;
    sim_set_hooks(eng, NULL);
    sim_spawn(eng, "m2", marker, NULL, 30);
    cr_assert_eq(sim_run(eng), SIM_DONE);
    cr_assert_str_eq(log.text, "");
    sim_destroy(eng);
}

/* ---- abort ----------------------------------------------------------- */

static void aborter(sim_proc *p, void *arg) {
    (void)arg;
    sim_charge(p, 5);
    sim_abort(p, "bad message %d", 42);
}

static void bystander(sim_proc *p, void *arg) {
    (void)arg;
    sim_sleep_until(p, 1000);
}

Test(sim_proc, abort_stops_the_run) {
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "bystander", bystander, NULL, 0);
    sim_spawn(eng, "aborter", aborter, NULL, 0);
    cr_assert_eq(sim_run(eng), SIM_ABORTED);
    const char *r = sim_report(eng);
    cr_assert(strstr(r, "process 'aborter' aborted at t=5 ps: bad message 42"), "report: %s", r);
    cr_assert(strstr(r, "'bystander'") != NULL, "report: %s", r);
    cr_assert_lt(sim_now(eng), 1000);
    sim_destroy(eng);
}

/* ---- sim_sync_to: back to where a skipped sync would have been -------- */

static char sync_to_order[64];

static void mark_event(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng, (void)data;
    strcat(sync_to_order, arg);
}

static void sync_to_proc(sim_proc *p, void *arg) {
    (void)arg;
    sim_engine *eng = sim_proc_engine(p);
    sim_charge(p, 100); /* ran on to 100 without a turn (sim_run_ahead) */
    sim_sync_to(p, 40);
    cr_assert_eq(sim_now(eng), 40, "the engine at the skipped sync's time");
    cr_assert_eq(sim_clock(p), 100, "the clock where it was");
    strcat(sync_to_order, "p ");
    sim_sync_to(p, 30); /* already past: no turn */
    cr_assert_eq(sim_now(eng), 40);
    sim_sync(p);
    cr_assert_eq(sim_now(eng), 100);
}

Test(sim_proc, sync_to_resumes_at_the_skipped_time_and_keeps_the_clock) {
    sync_to_order[0] = 0;
    sim_engine *eng = sim_create(NULL);
    sim_spawn(eng, "p", sync_to_proc, NULL, 0);
    sim_schedule(eng, 40, mark_event, "e40 ", 0); /* earlier band: before p at 40 */
    sim_schedule(eng, 60, mark_event, "e60 ", 0);
    cr_assert_eq(sim_run(eng), SIM_DONE, "%s", sim_report(eng));
    cr_assert_str_eq(sync_to_order, "e40 p e60 ");
    cr_assert_eq(sim_events_executed(eng), 5, "start, e40, the turn at 40, e60, the sync at 100");
    sim_destroy(eng);
}
