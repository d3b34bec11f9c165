/* proc.c: simulated processes (coroutines with local clocks) and the
 * conditions they wait on.
 *
 * Every resumption of a process is an event: its start, the wake-up of a
 * sync or sleep, a poll's wake-up, a signal's wake-up, a wait's timeout. So
 * the order in which processes run is the queue's (time, rank) order (the
 * tie rule, docs/engine.md) and nothing else.
 */
#include "sim/sim_int.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Exit 1 unless p is the process running now ([proc] functions). */
static inline void must_be_current(const sim_proc *p, const char *fn) {
    if (__builtin_expect(p->eng->current != p, 0))
        sim_fatal("%s called for process '%s' outside its body", fn, p->name);
}

/* Keep a copy of `why` (NULL: empty), cut to SIM_WHY_BYTES - 1 characters. */
static void copy_why(sim_proc *p, const char *why) {
    size_t i = 0;
    if (why)
        for (; why[i] && i + 1 < SIM_WHY_BYTES; i++) p->why[i] = why[i];
    p->why[i] = 0;
    p->why_ref = NULL;
}

/* Every stack is mapped this much larger than asked, and a process starts
 * its frames up to this far below the top (its "colour", by index), so
 * that the hot tops of hundreds of stacks, which all sit at the same
 * offset in their pages, do not all fall into the same few cache sets
 * (the set is chosen by the address bits inside a page). Less than a page,
 * so that a stack touches at most one page more. */
#define STACK_COLOUR_SPAN ((size_t)4096)
#define STACK_COLOUR_STEP ((size_t)17 * 64) /* 17 is odd: all 64 lines */

/* Take a stack for a starting process: a finished process's if one is
 * free, a fresh one from the engine's set otherwise. Exits 1 when the
 * mapping fails. */
static void take_stack(sim_engine *eng, sim_proc *p) {
    if (!eng->stacks.usable)
        sim_stack_set_init(&eng->stacks, eng->cfg.stack_bytes + STACK_COLOUR_SPAN);
    if (eng->npool > 0) {
        p->stack = eng->pool[--eng->npool];
        sim_stack_reset(&p->stack);
    } else if (!sim_stack_take(&eng->stacks, &p->stack)) {
        sim_no_memory("cannot map a %zu-byte stack for process '%s'", eng->cfg.stack_bytes,
                      p->name);
    }
    p->stack.asked = eng->cfg.stack_bytes;
    p->stack.owner = p->name;
}

/* Usable bytes of p's stack below its colour offset: at least the size
 * the configuration asked for. */
static size_t coloured_size(const sim_proc *p) {
    size_t colour = (size_t)p->index * STACK_COLOUR_STEP % STACK_COLOUR_SPAN;
    return p->stack.size - colour;
}

/* Return a finished process's stack to the pool. */
static void give_back_stack(sim_engine *eng, sim_proc *p) {
    if (eng->npool == eng->pool_cap) {
        eng->pool_cap = eng->pool_cap ? eng->pool_cap * 2 : 16;
        eng->pool = realloc(eng->pool, (size_t)eng->pool_cap * sizeof *eng->pool);
        if (!eng->pool) sim_no_memory("the stacks' pool");
    }
    eng->pool[eng->npool++] = p->stack;
    memset(&p->stack, 0, sizeof p->stack);
}

/* Run p until it yields back. Called from event callbacks only, i.e. on
 * the engine's own stack. */
static inline void resume(sim_engine *eng, sim_proc *p) {
    p->state = SIM_P_RUNNING;
    p->clock = eng->now;
    eng->current = p;
    sim_stack_running = &p->stack;
    sim_ctx_switch(&eng->main_ctx, &p->ctx);
    sim_stack_running = NULL;
    eng->current = NULL;
    if (p->state == SIM_P_DONE) give_back_stack(eng, p);
}

/* Hand the CPU back to the engine; returns when an event resumes p. */
static inline void yield(sim_proc *p) { sim_ctx_switch(&p->ctx, &p->eng->main_ctx); }

/* Push p's held event (sim_schedule_ahead) into the queue at its place:
 * the last of p's events at ahead_t, one below the rank p's own
 * resumption there would now take. */
static void release_held(sim_proc *p) {
    sim_queue_push_ranked(&p->eng->q, p->ahead_t, sim_rank_own(p, p->ahead_t) - 1, p->held_fn,
                          p->held_arg, p->held_data);
    p->holding = false;
}

/* Take a turn: p in `state`, resumed by fn at t; the resumption carries
 * where p's saved registers will be (near this frame) as the loop's
 * prefetch hint. */
static inline void turn(sim_proc *p, sim_time t, sim_pstate state, sim_event_fn fn) {
    p->state = state;
    if (__builtin_expect(p->holding, 0)) {
        /* the held event is the turn's own when it comes right before
         * it: at the same time, and a wake (progress) like it */
        if (t == p->ahead_t && fn == sim_ev_wake) {
            p->carried = true;
            p->holding = false;
            p->ahead_sub--; /* the turn takes the held event's rank */
        } else {
            release_held(p);
        }
    }
    sim_push_resume(p->eng, p, t, fn, __builtin_frame_address(0));
    yield(p);
}

/* The body's frame: run it, then finish at the local clock. */
static void proc_main(void *arg) {
    sim_proc *p = arg;
    sim_engine *eng = p->eng;
    p->body(p, p->arg);
    if (p->clock > eng->now) sim_sync(p);
    p->state = SIM_P_DONE;
    eng->finished++;
    eng->last_progress = eng->now;
    sim_ctx_exit(&p->ctx, &eng->main_ctx);
}

/* Event: a process's start time has come. */
void sim_ev_start(sim_engine *eng, void *arg, uint64_t data) {
    (void)data;
    sim_proc *p = arg;
    take_stack(eng, p);
    sim_ctx_make(&p->ctx, p->stack.lo, coloured_size(p), proc_main, p);
    resume(eng, p);
}

/* Event: wake a process (sync, sleep, signal). */
void sim_ev_wake(sim_engine *eng, void *arg, uint64_t data) {
    (void)data;
    sim_proc *p = arg;
    if (__builtin_expect(p->carried, 0)) { /* the held event it carries, first */
        p->carried = false;
        p->held_fn(eng, p->held_arg, p->held_data);
    }
    resume(eng, p);
}

/* Event: wake a process after a poll that found nothing. A separate
 * function only so that the loop can tell polls from progress. */
void sim_ev_poll(sim_engine *eng, void *arg, uint64_t data) {
    (void)data;
    resume(eng, arg);
}

/* Create a process starting at `start`; exits 1 if start is in the past
 * or memory runs out. */
sim_proc *sim_spawn(sim_engine *eng, const char *name, sim_proc_fn body, void *arg,
                    sim_time start) {
    if (start < eng->now)
        sim_fatal("process '%s' spawned to start at t=%lld ps, before now "
                  "(t=%lld ps)",
                  name, (long long)start, (long long)eng->now);
    size_t bytes = (sizeof(sim_proc) + 63) / 64 * 64; /* aligned_alloc's rule */
    sim_proc *p = aligned_alloc(64, bytes);
    if (!p) sim_no_memory("a process");
    memset(p, 0, sizeof *p);
    p->eng = eng;
    p->name = sim_strdup_printf("%s", name ? name : "?");
    p->body = body;
    p->arg = arg;
    p->clock = start;
    p->state = SIM_P_NEW;
    if (eng->nprocs == eng->procs_cap) {
        eng->procs_cap = eng->procs_cap ? eng->procs_cap * 2 : 64;
        eng->procs = realloc(eng->procs, (size_t)eng->procs_cap * sizeof *eng->procs);
        if (!eng->procs) sim_no_memory("the process table");
    }
    if (eng->nprocs >= SIM_MAX_PROCS) sim_fatal("more than %d processes", SIM_MAX_PROCS);
    p->index = eng->nprocs;
    eng->procs[eng->nprocs++] = p;
    sim_push_resume(eng, p, start, sim_ev_start, NULL);
    return p;
}

const char *sim_proc_name(const sim_proc *p) { return p->name; }
int sim_proc_index(const sim_proc *p) { return p->index; }
void *sim_proc_arg(const sim_proc *p) { return p->arg; }
sim_engine *sim_proc_engine(const sim_proc *p) { return p->eng; }
bool sim_proc_finished(const sim_proc *p) { return p->state == SIM_P_DONE; }
sim_proc *sim_current(const sim_engine *eng) { return eng->current; }
int sim_proc_count(const sim_engine *eng) { return eng->nprocs; }
const char *sim_backend_name(void) { return sim_ctx_backend(); }

/* The process with this spawn index, or NULL when out of range. */
sim_proc *sim_proc_at(const sim_engine *eng, int index) {
    return index >= 0 && index < eng->nprocs ? eng->procs[index] : NULL;
}

/* The local clock. */
sim_time sim_clock(const sim_proc *p) { return p->clock; }

/* Advance the local clock; exits 1 on a negative dt. */
void sim_charge(sim_proc *p, sim_time dt) {
    if (__builtin_expect(dt < 0, 0))
        sim_fatal("process '%s' charged negative time %lld ps", p->name, (long long)dt);
    p->clock += dt;
    if (dt > 0) p->poll_pending = false;
}

/* Yield until the engine reaches the local clock. Always through the
 * queue, even when the clock equals now: what the process does next comes
 * after every event already scheduled for that instant. */
void sim_sync(sim_proc *p) {
    must_be_current(p, "sim_sync");
    if (p->poll_pending) {
        /* nothing but fruitless polls since the last one: still polling */
        p->poll_pending = false;
        turn(p, p->clock, SIM_P_POLLING, sim_ev_poll);
    } else {
        turn(p, p->clock, SIM_P_SLEEPING, sim_ev_wake);
    }
}

/* Carry on without a turn when nothing before safe_until can reach the
 * process (sim.h). */
bool sim_run_ahead(sim_proc *p, sim_time safe_until) {
    must_be_current(p, "sim_run_ahead");
    return p->clock < safe_until && !p->poll_pending && !p->eng->hooked;
}

/* Run fn at the place a sync at the local clock would resume p. The
 * event is held in p until p yields or schedules ahead again: a sync at
 * that same place then carries it (turn), one event instead of two. */
void sim_schedule_ahead(sim_proc *p, sim_event_fn fn, void *arg, uint64_t data) {
    must_be_current(p, "sim_schedule_ahead");
    sim_engine *eng = p->eng;
    if (p->clock <= eng->now)
        sim_fatal("process '%s' scheduled ahead at its clock %lld ps, not after now (%lld ps)",
                  p->name, (long long)p->clock, (long long)eng->now);
    if (!fn) sim_fatal("event scheduled with no function");
    if (p->holding) release_held(p);
    if (p->ahead_t != p->clock) {
        p->ahead_t = p->clock;
        p->ahead_sub = 0;
    }
    if (p->ahead_sub == UINT32_MAX)
        sim_fatal("process '%s' scheduled over 2^32 events ahead at %lld ps", p->name,
                  (long long)p->clock);
    p->held_fn = fn;
    p->held_arg = arg;
    p->held_data = data;
    p->holding = true;
    p->ahead_sub++;
}

/* Yield until the engine reaches t <= the local clock, keeping the clock
 * (a resumption sets it to the engine's). The rank is sim_sync's at t:
 * the resumption band and the process's index, since t is after now. */
void sim_sync_to(sim_proc *p, sim_time t) {
    must_be_current(p, "sim_sync_to");
    if (t <= p->eng->now) return;
    if (t > p->clock)
        sim_fatal("process '%s' synced to %lld ps, after its clock %lld ps", p->name, (long long)t,
                  (long long)p->clock);
    sim_time clock = p->clock;
    turn(p, t, SIM_P_SLEEPING, sim_ev_wake);
    p->clock = clock;
}

/* Sleep until t (no-op if t <= local clock). */
void sim_sleep_until(sim_proc *p, sim_time t) {
    must_be_current(p, "sim_sleep_until");
    if (t <= p->clock) return;
    p->clock = t;
    sim_sync(p);
}

/* Charge dt, then sync with the wake-up marked as a fruitless poll. */
void sim_poll_yield(sim_proc *p, sim_time dt, const char *why) {
    must_be_current(p, "sim_poll_yield");
    sim_charge(p, dt);
    copy_why(p, why);
    turn(p, p->clock, SIM_P_POLLING, sim_ev_poll);
}

/* Charge dt for a poll that found nothing, without yielding; the next
 * sync counts as a poll's wake unless other work is charged first. A
 * zero dt yields at once, as sim_poll_yield, so a loop of free polls
 * cannot spin without the engine seeing it. */
void sim_poll_charge(sim_proc *p, sim_time dt, const char *why) {
    must_be_current(p, "sim_poll_charge");
    if (dt <= 0) {
        sim_poll_yield(p, dt, why);
        return;
    }
    p->clock += dt;
    p->why_ref = why ? why : "";
    p->poll_pending = true;
}

/* Fire the state hook if there is one (one predictable branch if not). */
void sim_mark_state(sim_proc *p, const char *label) {
    sim_engine *eng = p->eng;
    if (__builtin_expect(eng->hooks.state != NULL, 0))
        eng->hooks.state(eng->hooks.ud, p, p->clock, label);
}

/* Fire the instant hook if there is one. */
void sim_mark_instant(sim_proc *p, const char *label) {
    sim_engine *eng = p->eng;
    if (__builtin_expect(eng->hooks.instant != NULL, 0))
        eng->hooks.instant(eng->hooks.ud, p, p->clock, label);
}

/* Stop the run from inside a process; the process never resumes. */
void sim_abort(sim_proc *p, const char *fmt, ...) {
    must_be_current(p, "sim_abort");
    sim_engine *eng = p->eng;
    if (!eng->stopping) {
        va_list ap;
        va_start(ap, fmt);
        char buf[512];
        vsnprintf(buf, sizeof buf, fmt, ap);
        va_end(ap);
        eng->stop_msg = sim_strdup_printf("process '%s' aborted at t=%lld "
                                          "ps: %s",
                                          p->name, (long long)p->clock, buf);
        eng->stopping = true;
    }
    p->state = SIM_P_ABORTED;
    for (;;) yield(p); /* nobody schedules it again; the loop stops */
}

/* ---- conditions ----------------------------------------------------- */

void sim_cond_init(sim_cond *c) { c->head = c->tail = NULL; }

/* Whether any process waits on c. */
bool sim_cond_has_waiters(const sim_cond *c) { return c->head != NULL; }

/* Add p at the tail of c's waiters (signals wake them in order). */
static void cond_append(sim_cond *c, sim_proc *p) {
    p->wnext = NULL;
    p->wprev = c->tail;
    if (c->tail) c->tail->wnext = p;
    else c->head = p;
    c->tail = p;
}

/* Remove p, which must be waiting on c, from c's waiters. */
static void cond_unlink(sim_cond *c, sim_proc *p) {
    if (p->wprev) p->wprev->wnext = p->wnext;
    else c->head = p->wnext;
    if (p->wnext) p->wnext->wprev = p->wprev;
    else c->tail = p->wprev;
    p->wprev = p->wnext = NULL;
}

/* Event: a wait's deadline has come before any signal. */
static void ev_timeout(sim_engine *eng, void *arg, uint64_t data) {
    (void)data;
    sim_proc *p = arg;
    if (p->state != SIM_P_WAITING) return; /* cannot happen: a signal cancels the timeout */
    cond_unlink(p->cond, p);
    p->cond = NULL;
    p->timeout = 0;
    p->signalled = false;
    resume(eng, p);
}

/* Sync if ahead, then wait for a signal or the deadline. When the local
 * clock already equals now there is no yield before the process is in the
 * waiter list, so "check a predicate, then wait" cannot lose a wake-up
 * that happens at the same instant. */
bool sim_wait(sim_proc *p, sim_cond *c, sim_time deadline, const char *why) {
    must_be_current(p, "sim_wait");
    sim_engine *eng = p->eng;
    if (p->clock > eng->now) sim_sync(p);
    if (deadline <= p->clock) return false;
    p->poll_pending = false;
    copy_why(p, why);
    p->state = SIM_P_WAITING;
    p->cond = c;
    p->signalled = false;
    cond_append(c, p);
    p->timeout = deadline == SIM_NEVER
                     ? 0
                     : sim_push_resume(eng, p, deadline, ev_timeout, __builtin_frame_address(0));
    if (__builtin_expect(eng->hooks.block != NULL, 0))
        eng->hooks.block(eng->hooks.ud, p, p->clock, p->why);
    yield(p);
    if (__builtin_expect(eng->hooks.unblock != NULL, 0))
        eng->hooks.unblock(eng->hooks.ud, p, p->clock, p->signalled);
    return p->signalled;
}

/* Take p off c and schedule its wake-up now. */
static void wake_waiter(sim_engine *eng, sim_cond *c, sim_proc *p) {
    cond_unlink(c, p);
    p->cond = NULL;
    p->signalled = true;
    if (p->timeout) {
        sim_queue_cancel(&eng->q, p->timeout);
        p->timeout = 0;
    }
    p->state = SIM_P_WAKING;
    sim_push_resume(eng, p, eng->now, sim_ev_wake, sim_ctx_saved_sp(&p->ctx));
}

/* Wake every waiter, first come first woken. */
void sim_signal_all(sim_engine *eng, sim_cond *c) {
    while (c->head) wake_waiter(eng, c, c->head);
}

/* Wake the first waiter, if any. */
bool sim_signal_one(sim_engine *eng, sim_cond *c) {
    if (!c->head) return false;
    wake_waiter(eng, c, c->head);
    return true;
}
