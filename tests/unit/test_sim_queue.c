/* test_sim_queue.c: the pending-event set against a plain reference: keys
 * come out in (time, rank) order whatever the push pattern (the engine's
 * monotone one, ties pushed in any rank order, pushes below the last
 * minimum, long instants), and cancelled ones never come out. */
#include <criterion/criterion.h>

#include <stdint.h>
#include <stdlib.h>

#include "sim/queue.h"

typedef struct ref_key {
    sim_time t;
    uint64_t rank;
    uint64_t data;
    sim_event_id id;
    bool cancelled, popped;
} ref_key;

static void marker(sim_engine *eng, void *arg, uint64_t data) {
    (void)eng;
    (void)arg;
    (void)data;
}

static uint64_t rng_next(uint64_t *s) {
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* The live reference key that must come out next, or -1. */
static int ref_min(const ref_key *r, int n) {
    int best = -1;
    for (int i = 0; i < n; i++) {
        if (r[i].cancelled || r[i].popped) continue;
        if (best < 0 || r[i].t < r[best].t || (r[i].t == r[best].t && r[i].rank < r[best].rank))
            best = i;
    }
    return best;
}

/* Pop one key and check it against the reference; returns its time. */
static sim_time pop_check(sim_queue *q, ref_key *r, int n) {
    int want = ref_min(r, n);
    const sim_qkey *k = sim_queue_top(q);
    if (want < 0) {
        cr_assert_null(k, "a key came out of an empty queue");
        return -1;
    }
    cr_assert_not_null(k, "the queue ran dry before key %d", want);
    cr_assert_eq(k->t, r[want].t);
    cr_assert_eq(k->seq, r[want].rank);
    sim_event_fn fn;
    void *arg;
    uint64_t data;
    sim_queue_pop(q, &fn, &arg, &data);
    cr_assert_eq(fn, marker);
    cr_assert_eq(data, r[want].data, "popped %llu, expected %llu", (unsigned long long)data,
                 (unsigned long long)r[want].data);
    r[want].popped = true;
    return r[want].t;
}

/* A random mix of pushes (times at or after the last pop, many ties with
 * random ranks, now and then one below it), cancellations and pops. */
static void mixed_run(uint64_t seed, int nkeys, int spread) {
    ref_key *r = calloc((size_t)nkeys, sizeof *r);
    cr_assert_not_null(r);
    sim_queue q;
    sim_queue_init(&q);
    uint64_t s = seed;
    sim_time now = 0;
    /* unique ranks: rising ones from 2^41 up, and now and then one below
     * every rank given so far, from 2^41 down */
    uint64_t next_rank = 1ull << 41, low_rank = 1ull << 41;
    int n = 0;
    while (n < nkeys || ref_min(r, n) >= 0) {
        uint64_t c = rng_next(&s) % 16;
        if (n < nkeys && c < 9) {
            sim_time t = now + (sim_time)(rng_next(&s) % (uint64_t)spread);
            if (c == 0) t = now; /* this instant */
            if (c == 1 && now > 0)
                t = now - 1 - (sim_time)(rng_next(&s) % (uint64_t)(now < 50 ? now : 50));
            uint64_t rank = c == 2 ? --low_rank : next_rank++;
            r[n] = (ref_key){.t = t, .rank = rank, .data = (uint64_t)n};
            r[n].id = sim_queue_push_ranked(&q, t, rank, marker, NULL, (uint64_t)n);
            cr_assert_neq(r[n].id, 0);
            n++;
        } else if (c < 11 && n > 0) {
            int i = (int)(rng_next(&s) % (uint64_t)n);
            bool pending = !r[i].cancelled && !r[i].popped;
            cr_assert_eq(sim_queue_cancel(&q, r[i].id), pending, "cancel of key %d", i);
            r[i].cancelled = true;
        } else {
            sim_time t = pop_check(&q, r, n);
            if (t > now) now = t;
        }
        uint32_t live = 0;
        for (int i = 0; i < n; i++) live += !r[i].cancelled && !r[i].popped;
        cr_assert_eq(sim_queue_live(&q), live);
    }
    cr_assert_null(sim_queue_top(&q));
    sim_queue_free(&q);
    free(r);
}

Test(sim_queue, random_mix_keeps_time_rank_order) {
    mixed_run(1, 3000, 1000);    /* dense: many equal times */
    mixed_run(2, 3000, 1 << 30); /* sparse: keys far apart */
    mixed_run(3, 3000, 7);       /* nearly every key a tie */
}

Test(sim_queue, many_cancellations_sweep_the_dead) {
    /* more than 1024 dead keys outnumbering the live ones: swept, and
     * the live ones still come out in order */
    enum { N = 5000 };
    ref_key *r = calloc(N, sizeof *r);
    cr_assert_not_null(r);
    sim_queue q;
    sim_queue_init(&q);
    for (int i = 0; i < N; i++) {
        sim_time t = (sim_time)((i * 7919) % 4001);
        r[i] = (ref_key){.t = t, .rank = (uint64_t)i, .data = (uint64_t)i};
        r[i].id = sim_queue_push_ranked(&q, t, (uint64_t)i, marker, NULL, (uint64_t)i);
    }
    for (int i = 0; i < N; i++)
        if (i % 5) {
            cr_assert(sim_queue_cancel(&q, r[i].id));
            r[i].cancelled = true;
        }
    cr_assert_eq(sim_queue_live(&q), N / 5);
    cr_assert_leq(q.n, 2 * (N / 5) + 1024 + 1, "the dead were not swept");
    while (ref_min(r, N) >= 0) pop_check(&q, r, N);
    cr_assert_null(sim_queue_top(&q));
    cr_assert(!sim_queue_cancel(&q, r[1].id), "a stale id cancelled something");
    sim_queue_free(&q);
    free(r);
}

Test(sim_queue, a_long_instant_pops_in_rank_order) {
    /* keys pushed at the current time while others are popped: the
     * engine's zero-time chains */
    enum { N = 20000 };
    sim_queue q;
    sim_queue_init(&q);
    sim_queue_push_ranked(&q, 10, 0, marker, NULL, 0);
    sim_queue_push_ranked(&q, 11, 0, marker, NULL, 999999);
    uint64_t expect = 0;
    for (int i = 1; i <= N; i++) {
        const sim_qkey *k = sim_queue_top(&q);
        cr_assert_eq(k->t, 10);
        sim_event_fn fn;
        void *arg;
        uint64_t data;
        sim_queue_pop(&q, &fn, &arg, &data);
        cr_assert_eq(data, expect);
        expect = (uint64_t)i;
        sim_queue_push_ranked(&q, 10, (uint64_t)i, marker, NULL, (uint64_t)i);
    }
    const sim_qkey *k = sim_queue_top(&q);
    cr_assert_eq(k->t, 10);
    cr_assert_eq(k->seq, N);
    sim_event_fn fn;
    void *arg;
    uint64_t data;
    sim_queue_pop(&q, &fn, &arg, &data);
    k = sim_queue_top(&q);
    cr_assert_eq(k->t, 11);
    sim_queue_free(&q);
}

/* sim_queue_peek, the loop's guess at the next event for the cache: the
 * next key at the current instant, else the earliest of a small lowest
 * bucket, and never a refill (the running event may still push keys
 * between the popped time and the peeked one, which a raised base would
 * make a rebase of every key). */
Test(sim_queue, peek_guesses_the_next_key_and_moves_nothing) {
    sim_queue q;
    sim_queue_init(&q);
    sim_event_fn fn;
    void *arg;
    uint64_t data;
    sim_queue_push_ranked(&q, 10, 1, marker, NULL, 1);
    sim_queue_push_ranked(&q, 10, 2, marker, NULL, 2);
    sim_queue_push_ranked(&q, 5000, 0, marker, NULL, 3);
    sim_queue_push_ranked(&q, 900, 0, marker, NULL, 4);
    cr_assert_eq(sim_queue_top(&q)->data, 1);
    sim_queue_pop(&q, &fn, &arg, &data);
    cr_assert_eq(sim_queue_peek(&q)->data, 2, "the next key of the instant");
    cr_assert_eq(sim_queue_top(&q)->data, 2);
    sim_queue_pop(&q, &fn, &arg, &data);
    const sim_qkey *guess = sim_queue_peek(&q);
    cr_assert_not_null(guess);
    cr_assert_eq(guess->data, 4, "the earliest of the lowest bucket");
    cr_assert_eq(q.base, 10, "no refill: the base is the popped time");
    /* what the running event then pushes still comes out first */
    sim_queue_push_ranked(&q, 20, 0, marker, NULL, 5);
    cr_assert_eq(q.base, 10);
    cr_assert_eq(sim_queue_top(&q)->data, 5);
    sim_queue_free(&q);
}
