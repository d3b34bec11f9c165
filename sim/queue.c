/* queue.c: d-ary min-heap of (time, seq, slot) keys with a slot table for
 * payloads and lazy cancellation. See queue.h for the complexity. */
#include "sim/queue.h"

#include <stdio.h>
#include <stdlib.h>

#define D SIM_QUEUE_ARITY

/* (time, rank) order. */
static inline bool key_less(const sim_qkey *a, const sim_qkey *b)
{
    /* Short-circuit form: measured faster than a branch-free one
     * (docs/engine.md), since ties are rare and the time test decides. */
    return a->t < b->t || (a->t == b->t && a->seq < b->seq);
}

/* The same order as one 128-bit number: time (never negative: events are
 * scheduled at or after now, which starts at 0) above seq. */
static inline unsigned __int128 wide_key(const sim_qkey *k)
{
    return (unsigned __int128)(uint64_t)k->t << 64 | k->seq;
}

/* realloc; on out of memory, print a message and exit 1. */
static void *xrealloc(void *p, size_t n)
{
    void *r = realloc(p, n);
    if (!r) {
        fprintf(stderr, "deltasim: out of memory (event queue, %zu bytes)\n", n);
        exit(1);
    }
    return r;
}

/* Initialize an empty queue. */
void sim_queue_init(sim_queue *q)
{
    q->heap = NULL;
    q->n = q->cap = q->dead = 0;
    q->slots = NULL;
    q->nslots = q->slot_cap = 0;
    q->free_head = UINT32_MAX;
    q->seq = 0;
}

/* Free the heap and the slot table. */
void sim_queue_free(sim_queue *q)
{
    free(q->heap);
    free(q->slots);
    sim_queue_init(q);
}

/* Move the key at hole i up to its place. */
static inline void sift_up(sim_qkey *h, uint32_t i, sim_qkey k)
{
    while (i > 0) {
        uint32_t parent = (i - 1) / D;
        if (!key_less(&k, &h[parent]))
            break;
        h[i] = h[parent];
        i = parent;
    }
    h[i] = k;
}

/* Move key k down from hole i in a heap of n entries. */
static inline void sift_down(sim_qkey *h, uint32_t n, uint32_t i, sim_qkey k)
{
    for (;;) {
        uint32_t c = D * i + 1;
        if (c >= n)
            break;
        uint32_t best = c;
        uint32_t end = c + D < n ? c + D : n;
        for (uint32_t j = c + 1; j < end; j++)
            if (key_less(&h[j], &h[best]))
                best = j;
        if (!key_less(&h[best], &k))
            break;
        h[i] = h[best];
        i = best;
    }
    h[i] = k;
}

/* A free payload slot (reused first, else a new one); exits 1 on too many
 * pending events or out of memory. */
static uint32_t slot_alloc(sim_queue *q)
{
    if (q->free_head != UINT32_MAX) {
        uint32_t s = q->free_head;
        q->free_head = q->slots[s].next_free;
        return s;
    }
    if (q->nslots == q->slot_cap) {
        if (q->slot_cap >= UINT32_MAX / 2) {
            fprintf(stderr, "deltasim: too many pending events\n");
            exit(1);
        }
        q->slot_cap = q->slot_cap ? q->slot_cap * 2 : 256;
        q->slots = xrealloc(q->slots, (size_t)q->slot_cap * sizeof *q->slots);
    }
    q->slots[q->nslots].gen = 0;
    return q->nslots++;
}

/* Free a slot for reuse; the generation bump makes its old ids stale. */
static inline void slot_release(sim_queue *q, uint32_t s)
{
    q->slots[s].fn = NULL;
    q->slots[s].gen++;
    q->slots[s].next_free = q->free_head;
    q->free_head = s;
}

/* Insert an event ranked by insertion sequence (queue.h). */
sim_event_id sim_queue_push(sim_queue *q, sim_time t, sim_event_fn fn,
                            void *arg, uint64_t data)
{
    return sim_queue_push_ranked(q, t, q->seq++, fn, arg, data);
}

/* Insert an event and return its id: slot + 1 in the low half, the slot's
 * generation in the high half, so a stale id never matches a reused slot
 * (until the 32-bit generation wraps). */
sim_event_id sim_queue_push_ranked(sim_queue *q, sim_time t, uint64_t rank,
                                   sim_event_fn fn, void *arg, uint64_t data)
{
    uint32_t s = slot_alloc(q);
    sim_qslot *sl = &q->slots[s];
    sl->fn = fn;
    sl->arg = arg;
    sl->data = data;
    if (q->n == q->cap) {
        if (q->cap >= UINT32_MAX / 2) {
            fprintf(stderr, "deltasim: too many pending events\n");
            exit(1);
        }
        q->cap = q->cap ? q->cap * 2 : 256;
        q->heap = xrealloc(q->heap, (size_t)q->cap * sizeof *q->heap);
    }
    sim_qkey k = { .t = t, .seq = rank, .slot = s, .pad_ = 0 };
    sift_up(q->heap, q->n++, k);
    return ((uint64_t)sl->gen << 32) | ((uint64_t)s + 1);
}

/* Drop every dead entry and re-heapify: O(n), done only when dead entries
 * outnumber live ones, so amortized O(1) per cancellation. */
static void rebuild(sim_queue *q)
{
    uint32_t m = 0;
    for (uint32_t i = 0; i < q->n; i++) {
        uint32_t s = q->heap[i].slot;
        if (q->slots[s].fn)
            q->heap[m++] = q->heap[i];
        else
            slot_release(q, s);
    }
    q->n = m;
    q->dead = 0;
    if (m > 1)
        for (uint32_t i = (m - 2) / D + 1; i-- > 0;)
            sift_down(q->heap, m, i, q->heap[i]);
}

/* Mark the event cancelled if it is still pending. */
bool sim_queue_cancel(sim_queue *q, sim_event_id id)
{
    uint64_t s1 = id & 0xFFFFFFFFu;
    uint32_t gen = (uint32_t)(id >> 32);
    if (s1 == 0 || s1 > q->nslots)
        return false;
    sim_qslot *sl = &q->slots[s1 - 1];
    if (sl->gen != gen || sl->fn == NULL)
        return false;
    sl->fn = NULL;
    q->dead++;
    if (q->dead > 1024 && q->dead > q->n / 2)
        rebuild(q);
    return true;
}

/* Remove the root, refilling the hole with the last entry. The hole
 * first walks down to a leaf along the smaller children, then the last
 * entry (usually among the latest, so it belongs near the bottom) moves up
 * from there: fewer comparisons than sifting it down from the root, and
 * the same heap order (the result is a valid heap of the same keys; which
 * key is on top never depends on the layout, since keys are unique). */
static inline void remove_root(sim_queue *q)
{
    uint32_t n = --q->n;
    if (n == 0)
        return;
    sim_qkey *h = q->heap;
    sim_qkey last = h[n];
    uint32_t i = 0;
    for (;;) {
        uint32_t c = D * i + 1;
        if (c >= n)
            break;
        uint32_t best = c;
        if (c + D <= n) {
            /* a full family: pick the smallest child without branches
             * (which child wins is random, so branches mispredict) */
            unsigned __int128 bk = wide_key(&h[c]);
            for (uint32_t j = c + 1; j < c + D; j++) {
                unsigned __int128 k = wide_key(&h[j]);
                bool lt = k < bk;
                best = lt ? j : best;
                bk = lt ? k : bk;
            }
        } else {
            for (uint32_t j = c + 1; j < n; j++)
                if (key_less(&h[j], &h[best]))
                    best = j;
        }
        h[i] = h[best];
        i = best;
    }
    sift_up(h, i, last);
}

/* The earliest live key, or NULL. */
const sim_qkey *sim_queue_top(sim_queue *q)
{
    while (q->n > 0) {
        uint32_t s = q->heap[0].slot;
        if (q->slots[s].fn)
            return &q->heap[0];
        slot_release(q, s);
        q->dead--;
        remove_root(q);
    }
    return NULL;
}

/* Remove the top (live) entry, returning its payload. */
void sim_queue_pop(sim_queue *q, sim_event_fn *fn, void **arg, uint64_t *data)
{
    uint32_t s = q->heap[0].slot;
    sim_qslot *sl = &q->slots[s];
    *fn = sl->fn;
    *arg = sl->arg;
    *data = sl->data;
    slot_release(q, s);
    remove_root(q);
}
