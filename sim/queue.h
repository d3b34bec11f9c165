/* queue.h: the pending-event set, a radix heap with lazy cancellation.
 *
 * Order: (time, rank). The rank is the caller's tie word (the engine's
 * tie rule, sim_int.h); sim_queue_push ranks by insertion sequence, so
 * events at equal times run in the order they were scheduled. Keys
 * (time, rank, slot, and the payload fn, arg, data) sit in buckets by
 * how far their time is from the last minimum's (queue.c); a slot table
 * marks which are live, which is what cancellation clears: a cancelled
 * event stays in its bucket until it is met (or until dead entries
 * outnumber live ones, when every bucket is swept), so cancel is O(1).
 *
 * A radix heap wants keys pushed no earlier than the last minimum's time,
 * which the engine guarantees between a pop and the next top (nothing is
 * scheduled in the past); a push below it is still correct, at O(n).
 * Complexity with n entries: push O(1); pop O(1) amortized plus at most
 * 64 moves of each key over its life (usually one or two); cancel O(1);
 * top O(1) amortized. Chosen by measurement over the 4-ary heap it
 * replaced (docs/engine.md).
 */
#ifndef SIM_QUEUE_H
#define SIM_QUEUE_H

#include <stdbool.h>
#include <stdint.h>

#include "sim/sim.h"

#define SIM_QUEUE_BUCKETS 65 /* bucket 0: the last minimum's time */

/* A key carries its event's payload: the loop reads the next event from
 * the bucket it sits in, in order, and only looks at the slot table (a
 * line out of the cache for every event) while cancelled events are
 * pending. */
typedef struct sim_qkey {
    sim_time t;
    uint64_t seq; /* the rank: tie order at equal times */
    uint32_t slot;
    uint32_t pad_;
    sim_event_fn fn;
    void *arg;
    uint64_t data;
} sim_qkey;

typedef struct sim_qslot {
    sim_event_fn fn; /* NULL: cancelled (or free) */
    uint32_t gen;    /* bumped whenever the slot is freed */
    uint32_t next_free;
} sim_qslot;

typedef struct sim_qbucket {
    sim_qkey *key;
    uint32_t n, cap;
    sim_time least; /* no key here is earlier (dead ones included) */
} sim_qbucket;

typedef struct sim_queue {
    sim_qbucket bucket[SIM_QUEUE_BUCKETS];
    uint32_t head0; /* bucket 0's keys before this are popped */
    uint64_t mask;  /* bit b - 1 set: bucket b (1..64) holds keys */
    sim_time base;  /* the time of bucket 0's keys: the last minimum */
    uint32_t n;     /* entries in the buckets, live or dead */
    uint32_t dead;  /* cancelled entries still in the buckets */
    sim_qslot *slots;
    uint32_t nslots, slot_cap, free_head;
    uint64_t seq; /* next insertion sequence number */
} sim_queue;

/* Initialize an empty queue. Cannot fail (allocates lazily). */
void sim_queue_init(sim_queue *q);
/* Free everything; the queue is empty and reusable afterwards. */
void sim_queue_free(sim_queue *q);

/* Insert an event; returns its id (never 0). Exits with a message when
 * memory runs out. */
sim_event_id sim_queue_push(sim_queue *q, sim_time t, sim_event_fn fn, void *arg, uint64_t data);

/* Insert an event with an explicit rank (lower runs first at equal
 * times); as sim_queue_push otherwise. */
sim_event_id sim_queue_push_ranked(sim_queue *q, sim_time t, uint64_t rank, sim_event_fn fn,
                                   void *arg, uint64_t data);

/* The next insertion sequence number, consumed (for ranks built on it). */
static inline uint64_t sim_queue_next_seq(sim_queue *q) { return q->seq++; }

/* Cancel a pending event: false if it already ran, was cancelled, or the
 * id is not one of this queue's. */
bool sim_queue_cancel(sim_queue *q, sim_event_id id);

/* The earliest live event's key, or NULL when none is pending. Drops dead
 * entries from the top as a side effect. */
const sim_qkey *sim_queue_top(sim_queue *q);

/* A guess at the next event after a pop, for the cache only: the next key
 * at the current instant, else the earliest of a few keys in the lowest
 * other bucket; NULL when neither is cheap. Moves nothing (a refill here
 * would raise the base above what the running event may still push). May
 * name a cancelled event. */
const sim_qkey *sim_queue_peek(const sim_queue *q);

/* Remove the earliest live event (sim_queue_top must have returned it)
 * and hand out its payload. */
void sim_queue_pop(sim_queue *q, sim_event_fn *fn, void **arg, uint64_t *data);

/* Number of live (not cancelled) pending events. */
static inline uint32_t sim_queue_live(const sim_queue *q) { return q->n - q->dead; }

#endif
