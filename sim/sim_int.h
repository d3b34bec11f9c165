/* sim_int.h: the engine's internal state, shared by engine.c (the event
 * loop, scheduling, reports) and proc.c (processes and conditions). Not for
 * the layers above: they see only sim.h. */
#ifndef SIM_INT_H
#define SIM_INT_H

#include "sim/ctx.h"
#include "sim/queue.h"
#include "sim/sim.h"
#include "sim/stack.h"

#define SIM_WHY_BYTES 96

/* Where a process is; the report describes each state. */
typedef enum sim_pstate {
    SIM_P_NEW,      /* spawned, its start event pending */
    SIM_P_RUNNING,  /* on the CPU (at most one) */
    SIM_P_SLEEPING, /* sync / sleep: a wake event is pending */
    SIM_P_POLLING,  /* sim_poll_yield: a poll wake event is pending */
    SIM_P_WAITING,  /* in sim_wait, linked into a condition */
    SIM_P_WAKING,   /* signalled, its wake event pending */
    SIM_P_ABORTED,  /* called sim_abort; never resumes */
    SIM_P_DONE      /* body returned */
} sim_pstate;

/* The fields every turn of a process touches come first, in one cache
 * line (the struct is allocated line-aligned): with hundreds of processes
 * taking turns, a descriptor is cold each time its process resumes. */
struct sim_proc {
    sim_engine *eng;
    sim_time clock; /* local clock, >= eng->now while running */
    sim_pstate state;
    bool signalled;      /* how the last sim_wait ended */
    bool poll_pending;   /* sim_poll_charge since the last real work:
                            the next sync is a fruitless poll's wake */
    bool holding;        /* an event scheduled ahead is held (held_fn) */
    bool carried;        /* the next wake runs the held event first   */
    const char *why_ref; /* sim_poll_charge's text, kept by reference
                            (copying it would touch two more lines per
                            poll); NULL: why[] holds the text */
    sim_ctx ctx;
    char *name;
    int index;
    sim_proc_fn body;
    void *arg;
    sim_cond *cond; /* the condition waited on (SIM_P_WAITING) */
    sim_proc *wprev, *wnext;
    sim_event_id timeout; /* pending timeout of the current wait, or 0 */
    sim_time ahead_t;     /* the time of its latest sim_schedule_ahead */
    uint32_t ahead_sub;   /* its events scheduled ahead at ahead_t      */
    /* the latest of them, held until p yields (sim_schedule_ahead) */
    sim_event_fn held_fn;
    void *held_arg;
    uint64_t held_data;
    sim_stack stack;
    char why[SIM_WHY_BYTES];
};

struct sim_engine {
    sim_time now;
    uint64_t now_rank; /* the running event's rank (sim_place_now) */
    sim_queue q;
    uint64_t executed;
    sim_config cfg;
    sim_hooks hooks;
    bool hooked; /* any hook installed: no run-ahead */
    sim_proc **procs;
    int nprocs, procs_cap;
    int finished;
    sim_proc *current;
    sim_ctx main_ctx;
    bool stopping; /* sim_abort / sim_stop was called */
    bool in_run;
    char *stop_msg;
    char *report;
    sim_time last_progress; /* time of the last event that was not a poll */
    sim_time same_time_at;  /* for the zero-time loop rule */
    uint64_t same_time_events;
    uint64_t instant_limit;
    sim_stack_set stacks; /* every process's stack (sized on first use) */
    sim_stack *pool;      /* stacks of finished processes, for reuse */
    int npool, pool_cap;
};

/* The tie rule: at equal times, first the events scheduled at an earlier
 * time, in the order scheduled; then the process resumptions scheduled at
 * an earlier time, in spawn order; then what was scheduled at that very
 * time, in the order scheduled. Resumptions are ranked by process, not by
 * when they were scheduled, so that a process that carries on ahead of
 * the clock (sim_run_ahead) and schedules its next wake earlier than it
 * would have changes nothing in the order. Ranks: the band in the top two
 * bits, then a sequence number, or the process index and, below it, how
 * many of the process's own events (sim_schedule_ahead) come before at
 * that time. */
#define SIM_RANK_EARLIER  0ull
#define SIM_RANK_RESUME   (1ull << 62)
#define SIM_RANK_SAME     (2ull << 62)
#define SIM_RANK_SUB_BITS 32
/* Processes a run may spawn: their index fits above the sub-rank. */
#define SIM_MAX_PROCS (1 << (62 - SIM_RANK_SUB_BITS - 1))

/* Rank of an event at time t scheduled with sim_schedule now. */
static inline uint64_t sim_rank_event(sim_engine *eng, sim_time t) {
    uint64_t seq = sim_queue_next_seq(&eng->q);
    return t > eng->now ? SIM_RANK_EARLIER | seq : SIM_RANK_SAME | seq;
}

/* p's rank in the resumption band at time t: its index, then the events
 * it has scheduled ahead at t (sim_schedule_ahead), which come first. */
static inline uint64_t sim_rank_own(const sim_proc *p, sim_time t) {
    uint64_t sub = t == p->ahead_t ? p->ahead_sub : 0;
    return SIM_RANK_RESUME | (uint64_t)p->index << SIM_RANK_SUB_BITS | sub;
}

/* Rank of process p's resumption at time t, scheduled now. */
static inline uint64_t sim_rank_resume(sim_engine *eng, const sim_proc *p, sim_time t) {
    return t > eng->now ? sim_rank_own(p, t) : SIM_RANK_SAME | sim_queue_next_seq(&eng->q);
}

/* Schedule process p's resumption fn at t. `stack` is where p's saved
 * registers will be found (an address near its stack pointer; 0: not
 * known): the loop fetches it into the cache one event ahead (a hint
 * only: resumption events read nothing else of their data). */
static inline sim_event_id sim_push_resume(sim_engine *eng, sim_proc *p, sim_time t,
                                           sim_event_fn fn, const void *stack) {
    return sim_queue_push_ranked(&eng->q, t, sim_rank_resume(eng, p, t), fn, p,
                                 (uint64_t)(uintptr_t)stack);
}

/* What a process waits or polls for, for reports. */
static inline const char *sim_proc_why(const sim_proc *p) {
    return p->why_ref ? p->why_ref : p->why;
}

/* Event callbacks that resume processes (proc.c); the loop recognizes
 * sim_ev_poll to detect livelock. */
void sim_ev_start(sim_engine *eng, void *arg, uint64_t data);
void sim_ev_wake(sim_engine *eng, void *arg, uint64_t data);
void sim_ev_poll(sim_engine *eng, void *arg, uint64_t data);

/* Print "deltasim: internal error: ..." and exit 1: a caller broke the
 * contract (time going backwards, a [proc] call outside its process). */
_Noreturn void sim_fatal(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Format into a fresh heap string (exits on out of memory). */
char *sim_strdup_printf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
