/* queue.c: a radix heap of (time, rank, slot) keys with a slot table for
 * payloads and lazy cancellation. See queue.h for the order and the
 * complexity.
 *
 * Keys live in 65 buckets by their time's distance from `base`, the time
 * of the last minimum: bucket 0 holds the keys at exactly `base`, kept in
 * rank order; bucket b >= 1 the keys whose time differs from `base` first
 * in bit b - 1 (counting from 0). Since no key is ever pushed below the
 * last minimum's time, a key only moves to lower buckets, at most 64
 * times, and usually once or twice: when bucket 0 runs dry, the lowest
 * non-empty bucket is scanned for its least time, which becomes `base`,
 * and its keys are spread over the buckets below. */
#include "sim/queue.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* realloc; on out of memory, print a message and exit 1. */
static void *xrealloc(void *p, size_t n) {
    void *r = realloc(p, n);
    if (!r) {
        fprintf(stderr, "deltasim: out of memory (event queue, %zu bytes)\n", n);
        exit(1);
    }
    return r;
}

/* The capacity after `cap` for an array that starts at `first` entries
 * and doubles; exits 1 on too many pending events (32-bit indices). */
static uint32_t grown(uint32_t cap, uint32_t first) {
    if (cap >= UINT32_MAX / 2) {
        fprintf(stderr, "deltasim: too many pending events\n");
        exit(1);
    }
    return cap ? cap * 2 : first;
}

/* Initialize an empty queue. */
void sim_queue_init(sim_queue *q) {
    memset(q, 0, sizeof *q);
    q->free_head = UINT32_MAX;
}

/* Free the buckets and the slot table. */
void sim_queue_free(sim_queue *q) {
    for (int b = 0; b < SIM_QUEUE_BUCKETS; b++) free(q->bucket[b].key);
    free(q->slots);
    sim_queue_init(q);
}

/* The bucket of time t relative to base (t >= base). */
static inline int bucket_of(sim_time base, sim_time t) {
    uint64_t x = (uint64_t)t ^ (uint64_t)base;
    return x ? 64 - __builtin_clzll(x) : 0;
}

/* Append key k to bucket b. */
static inline void append(sim_queue *q, int b, sim_qkey k) {
    sim_qbucket *bk = &q->bucket[b];
    if (bk->n == bk->cap) {
        bk->cap = grown(bk->cap, 16);
        bk->key = xrealloc(bk->key, (size_t)bk->cap * sizeof *bk->key);
    }
    if (!bk->n || k.t < bk->least) bk->least = k.t;
    bk->key[bk->n++] = k;
    if (b) q->mask |= 1ull << (b - 1);
}

/* Put key k of time base into bucket 0 at its rank: at the end in the
 * engine's use (a key pushed at the current instant outranks every key
 * already there), else moved down past the greater ranks. */
static void insert_ranked(sim_queue *q, sim_qkey k) {
    append(q, 0, k);
    sim_qbucket *b0 = &q->bucket[0];
    uint32_t i = b0->n - 1;
    while (i > q->head0 && b0->key[i - 1].seq > k.seq) {
        b0->key[i] = b0->key[i - 1];
        i--;
    }
    b0->key[i] = k;
}

/* A free payload slot (reused first, else a new one); exits 1 on too many
 * pending events or out of memory. */
static uint32_t slot_alloc(sim_queue *q) {
    if (q->free_head != UINT32_MAX) {
        uint32_t s = q->free_head;
        q->free_head = q->slots[s].next_free;
        return s;
    }
    if (q->nslots == q->slot_cap) {
        q->slot_cap = grown(q->slot_cap, 256);
        q->slots = xrealloc(q->slots, (size_t)q->slot_cap * sizeof *q->slots);
    }
    q->slots[q->nslots].gen = 0;
    return q->nslots++;
}

/* Free a slot for reuse; the generation bump makes its old ids stale. */
static inline void slot_release(sim_queue *q, uint32_t s) {
    q->slots[s].fn = NULL;
    q->slots[s].gen++;
    q->slots[s].next_free = q->free_head;
    q->free_head = s;
}

/* Rebase every key on a new, lower base time (a key pushed below the last
 * minimum's time, which the engine never does between a pop and the next
 * top): O(n), and the order is unchanged. */
static void rebase(sim_queue *q, sim_time base) {
    sim_qkey *all = NULL;
    uint32_t n = 0, cap = 0;
    for (int b = 0; b < SIM_QUEUE_BUCKETS; b++) {
        sim_qbucket *bk = &q->bucket[b];
        uint32_t from = b ? 0 : q->head0;
        for (uint32_t i = from; i < bk->n; i++) {
            if (n == cap) {
                cap = cap ? cap * 2 : 64;
                all = xrealloc(all, (size_t)cap * sizeof *all);
            }
            all[n++] = bk->key[i];
        }
        bk->n = 0;
    }
    q->head0 = 0;
    q->mask = 0;
    q->base = base;
    for (uint32_t i = 0; i < n; i++) {
        int b = bucket_of(base, all[i].t);
        if (b) append(q, b, all[i]);
        else insert_ranked(q, all[i]);
    }
    free(all);
}

/* Insert an event ranked by insertion sequence (queue.h). */
sim_event_id sim_queue_push(sim_queue *q, sim_time t, sim_event_fn fn, void *arg, uint64_t data) {
    return sim_queue_push_ranked(q, t, q->seq++, fn, arg, data);
}

/* Insert an event and return its id: slot + 1 in the low half, the slot's
 * generation in the high half, so a stale id never matches a reused slot
 * (until the 32-bit generation wraps). */
sim_event_id sim_queue_push_ranked(sim_queue *q, sim_time t, uint64_t rank, sim_event_fn fn,
                                   void *arg, uint64_t data) {
    uint32_t s = slot_alloc(q);
    sim_qslot *sl = &q->slots[s];
    sl->fn = fn;
    if (__builtin_expect(t < q->base, 0)) rebase(q, t);
    sim_qkey k = {.t = t, .seq = rank, .slot = s, .pad_ = 0, .fn = fn, .arg = arg, .data = data};
    int b = bucket_of(q->base, t);
    if (b) append(q, b, k);
    else insert_ranked(q, k);
    q->n++;
    return ((uint64_t)sl->gen << 32) | ((uint64_t)s + 1);
}

/* Drop every dead key: O(n), done only when dead keys outnumber live
 * ones, so amortized O(1) per cancellation. */
static void rebuild(sim_queue *q) {
    for (int b = 0; b < SIM_QUEUE_BUCKETS; b++) {
        sim_qbucket *bk = &q->bucket[b];
        uint32_t from = b ? 0 : q->head0, m = 0;
        for (uint32_t i = from; i < bk->n; i++) {
            uint32_t s = bk->key[i].slot;
            if (q->slots[s].fn) bk->key[m++] = bk->key[i];
            else slot_release(q, s);
        }
        bk->n = m;
        if (b && !m) q->mask &= ~(1ull << (b - 1));
    }
    q->head0 = 0;
    q->n -= q->dead;
    q->dead = 0;
}

/* Mark the event cancelled if it is still pending. */
bool sim_queue_cancel(sim_queue *q, sim_event_id id) {
    uint64_t s1 = id & 0xFFFFFFFFu;
    uint32_t gen = (uint32_t)(id >> 32);
    if (s1 == 0 || s1 > q->nslots) return false;
    sim_qslot *sl = &q->slots[s1 - 1];
    if (sl->gen != gen || sl->fn == NULL) return false;
    sl->fn = NULL;
    q->dead++;
    if (q->dead > 1024 && q->dead > q->n / 2) rebuild(q);
    return true;
}

/* Bucket 0 is empty: make the least time of the lowest non-empty bucket
 * the new base and spread that bucket's keys over the buckets below.
 * Returns false when no key is left. (The least time may be a dead key's:
 * then it is dropped from bucket 0 by the caller, and the base is still
 * no later than any live key.) */
static bool refill(sim_queue *q) {
    q->bucket[0].n = 0;
    q->head0 = 0;
    if (!q->mask) return false;
    int b = __builtin_ctzll(q->mask) + 1;
    sim_qbucket *bk = &q->bucket[b];
    q->mask &= ~(1ull << (b - 1));
    sim_time least = bk->least;
    uint32_t n = bk->n;
    bk->n = 0;
    q->base = least;
    /* every key moves strictly below b, so the appends never touch bk */
    for (uint32_t i = 0; i < n; i++) {
        sim_qkey k = bk->key[i];
        int nb = bucket_of(least, k.t);
        if (nb) append(q, nb, k);
        else insert_ranked(q, k);
    }
    return true;
}

/* The earliest live key, or NULL. */
const sim_qkey *sim_queue_top(sim_queue *q) {
    for (;;) {
        sim_qbucket *b0 = &q->bucket[0];
        if (!q->dead && q->head0 < b0->n) return &b0->key[q->head0]; /* no key is dead */
        while (q->head0 < b0->n) {
            uint32_t s = b0->key[q->head0].slot;
            if (q->slots[s].fn) return &b0->key[q->head0];
            slot_release(q, s);
            q->dead--;
            q->n--;
            q->head0++;
        }
        if (!refill(q)) return NULL;
    }
}

/* See queue.h: at most this many keys of the lowest bucket are looked at. */
#define PEEK_SCAN 8

const sim_qkey *sim_queue_peek(const sim_queue *q) {
    const sim_qbucket *b0 = &q->bucket[0];
    if (q->head0 < b0->n) return &b0->key[q->head0];
    if (!q->mask) return NULL;
    const sim_qbucket *bk = &q->bucket[__builtin_ctzll(q->mask) + 1];
    if (bk->n > PEEK_SCAN) return NULL;
    const sim_qkey *best = NULL;
    for (uint32_t i = 0; i < bk->n; i++) {
        const sim_qkey *k = &bk->key[i];
        if (!best || k->t < best->t || (k->t == best->t && k->seq < best->seq)) best = k;
    }
    return best;
}

/* Remove the top (live) key, returning its payload. */
void sim_queue_pop(sim_queue *q, sim_event_fn *fn, void **arg, uint64_t *data) {
    const sim_qkey *k = &q->bucket[0].key[q->head0];
    *fn = k->fn;
    *arg = k->arg;
    *data = k->data;
    slot_release(q, k->slot);
    q->head0++;
    q->n--;
    /* a long instant (keys pushed at the current time while others are
     * popped) would otherwise only grow bucket 0 */
    sim_qbucket *b0 = &q->bucket[0];
    if (q->head0 > 1024 && q->head0 > b0->n / 2) {
        memmove(b0->key, b0->key + q->head0, (size_t)(b0->n - q->head0) * sizeof *b0->key);
        b0->n -= q->head0;
        q->head0 = 0;
    }
}
