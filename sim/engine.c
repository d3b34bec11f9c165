/* engine.c: the event loop, scheduling, stop rules (deadlock, livelock,
 * time limit, abort) and the report. Processes and conditions: proc.c. */
#include "sim/sim_int.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_STACK  ((size_t)256 * 1024)
#define DEFAULT_LIMIT  (3600 * SIM_SEC)
#define DEFAULT_WINDOW (10 * SIM_SEC)
/* A run that executes this many events in a row without the clock moving
 * is a zero-time loop (e.g. polling with dt = 0): reported as livelock, so
 * that it cannot hang. Far above anything a real model does at one
 * instant. */
#define ZERO_TIME_EVENTS ((uint64_t)50 * 1000 * 1000)

/* Exit 1 with a message: the caller broke the engine's contract. */
_Noreturn void sim_fatal(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fputs("deltasim: internal error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    exit(1);
}

/* See sim_int.h. */
_Noreturn void sim_no_memory(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fputs("deltasim: out of host memory: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputs(" (a smaller run, or a host with more memory)\n", stderr);
    va_end(ap);
    exit(1);
}

/* vprintf into a fresh heap string; exits 1 on out of memory. */
static char *vstrdup_printf(const char *fmt, va_list ap) {
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    if (n < 0) n = 0;
    char *s = malloc((size_t)n + 1);
    if (!s) sim_no_memory("a formatted text");
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    return s;
}

/* Format into a fresh heap string; exits 1 on out of memory. */
char *sim_strdup_printf(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    char *s = vstrdup_printf(fmt, ap);
    va_end(ap);
    return s;
}

/* Create an engine with cfg (NULL or zero fields: defaults). Returns NULL
 * only when memory runs out. */
sim_engine *sim_create(const sim_config *cfg) {
    sim_engine *eng = calloc(1, sizeof *eng);
    if (!eng) return NULL;
    if (cfg) eng->cfg = *cfg;
    if (eng->cfg.stack_bytes == 0) eng->cfg.stack_bytes = DEFAULT_STACK;
    if (eng->cfg.stack_bytes < 16 * 1024) eng->cfg.stack_bytes = 16 * 1024;
    if (eng->cfg.time_limit <= 0) eng->cfg.time_limit = DEFAULT_LIMIT;
    if (eng->cfg.livelock_window <= 0) eng->cfg.livelock_window = DEFAULT_WINDOW;
    eng->instant_limit = ZERO_TIME_EVENTS;
    sim_queue_init(&eng->q);
    eng->report = sim_strdup_printf("%s", "");
    sim_stack_install_handler();
    return eng;
}

/* Free the engine, its processes (finished or not) and their stacks. */
void sim_destroy(sim_engine *eng) {
    if (!eng) return;
    for (int i = 0; i < eng->nprocs; i++) {
        free(eng->procs[i]->name);
        free(eng->procs[i]);
    }
    sim_stack_set_free(&eng->stacks);
    free(eng->pool);
    free(eng->procs);
    sim_queue_free(&eng->q);
    free(eng->stop_msg);
    free(eng->report);
    free(eng);
}

/* Install observation hooks (copied); NULL removes them all. */
void sim_set_hooks(sim_engine *eng, const sim_hooks *hooks) {
    if (hooks) eng->hooks = *hooks;
    else memset(&eng->hooks, 0, sizeof eng->hooks);
    const sim_hooks *h = &eng->hooks;
    eng->hooked = h->state || h->instant || h->block || h->unblock;
}

/* The engine's clock: the time of the event being executed. */
sim_time sim_now(const sim_engine *eng) { return eng->now; }

/* The running event's place: its time and rank (sim.h). */
sim_place sim_place_now(const sim_engine *eng) { return (sim_place){eng->now, eng->now_rank}; }

/* Where a sync of p at t would resume it, ranked as sim_push_resume ranks
 * it (without taking a sequence number). */
sim_place sim_place_sync(const sim_proc *p, sim_time t) {
    const sim_engine *eng = p->eng;
    return (sim_place){t, t > eng->now ? sim_rank_own(p, t) : SIM_RANK_SAME | eng->q.seq};
}

/* Number of events executed so far (cancelled ones do not count). */
uint64_t sim_events_executed(const sim_engine *eng) { return eng->executed; }

/* Schedule fn(eng, arg, data) at `at`; exits 1 if `at` is in the past or
 * fn is NULL. */
sim_event_id sim_schedule(sim_engine *eng, sim_time at, sim_event_fn fn, void *arg, uint64_t data) {
    if (at < eng->now)
        sim_fatal("event scheduled at t=%lld ps, before now (t=%lld ps)", (long long)at,
                  (long long)eng->now);
    if (!fn) sim_fatal("event scheduled with no function");
    return sim_queue_push_ranked(&eng->q, at, sim_rank_event(eng, at), fn, arg, data);
}

/* Cancel a pending event; false if it already ran or was cancelled. */
bool sim_cancel(sim_engine *eng, sim_event_id id) { return sim_queue_cancel(&eng->q, id); }

/* Set the zero-time loop bound (0 = default). */
void sim_set_instant_event_limit(sim_engine *eng, uint64_t n) {
    eng->instant_limit = n ? n : ZERO_TIME_EVENTS;
}

/* Stop the run with SIM_ABORTED; the first message is kept. */
void sim_stop(sim_engine *eng, const char *fmt, ...) {
    if (!eng->stopping) {
        va_list ap;
        va_start(ap, fmt);
        eng->stop_msg = vstrdup_printf(fmt, ap);
        va_end(ap);
        eng->stopping = true;
    }
}

/* ---- the report ----------------------------------------------------- */

typedef struct strbuf {
    char *s;
    size_t n, cap;
} strbuf;

/* Append printf-style text to the growing buffer; exits 1 on out of memory. */
static void sb_printf(strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void sb_printf(strbuf *b, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    char *t = vstrdup_printf(fmt, ap);
    va_end(ap);
    size_t k = strlen(t);
    if (b->n + k + 1 > b->cap) {
        b->cap = (b->n + k + 1) * 2;
        b->s = realloc(b->s, b->cap);
        if (!b->s) sim_no_memory("the report");
    }
    memcpy(b->s + b->n, t, k + 1);
    b->n += k;
    free(t);
}

/* One line per unfinished process, in index order. */
static void report_procs(const sim_engine *eng, strbuf *b) {
    for (int i = 0; i < eng->nprocs; i++) {
        const sim_proc *p = eng->procs[i];
        if (p->state == SIM_P_DONE) continue;
        sb_printf(b, "  #%d '%s' clock %lld ps: ", p->index, p->name, (long long)p->clock);
        switch (p->state) {
        case SIM_P_NEW:
            sb_printf(b, "not started (starts at %lld ps)\n", (long long)p->clock);
            break;
        case SIM_P_RUNNING: sb_printf(b, "running\n"); break;
        case SIM_P_SLEEPING: sb_printf(b, "sleeping until %lld ps\n", (long long)p->clock); break;
        case SIM_P_POLLING:
            sb_printf(b, "polling: %.*s\n", SIM_WHY_BYTES - 1, sim_proc_why(p));
            break;
        case SIM_P_WAITING: sb_printf(b, "%s\n", sim_proc_why(p)); break;
        case SIM_P_WAKING: sb_printf(b, "woken, about to run (was: %s)\n", sim_proc_why(p)); break;
        case SIM_P_ABORTED: sb_printf(b, "aborted the run\n"); break;
        case SIM_P_DONE: break;
        }
    }
}

/* Build eng->report for the status the run stopped with. */
static void build_report(sim_engine *eng, sim_status st, sim_time next_t) {
    strbuf b = {0};
    int open = eng->nprocs - eng->finished;
    /* the engine's own clock says little when the processes' clocks ran
     * ahead of it (a time limit is met by a process charging past it) */
    if (st != SIM_TIME_LIMIT)
        sb_printf(&b, "%s at t=%lld ps: ", sim_status_name(st), (long long)eng->now);
    switch (st) {
    case SIM_DONE:
        sb_printf(&b, "all %d processes finished, %llu events\n", eng->nprocs,
                  (unsigned long long)eng->executed);
        break;
    case SIM_DEADLOCK:
        sb_printf(&b, "no event pending, %d of %d processes blocked\n", open, eng->nprocs);
        break;
    case SIM_LIVELOCK:
        if (next_t == eng->now)
            sb_printf(&b,
                      "%llu events in a row without time passing, "
                      "%d of %d processes unfinished\n",
                      (unsigned long long)eng->same_time_events, open, eng->nprocs);
        else
            sb_printf(&b,
                      "only polling since t=%lld ps (window %lld ps), "
                      "%d of %d processes unfinished\n",
                      (long long)eng->last_progress, (long long)eng->cfg.livelock_window, open,
                      eng->nprocs);
        break;
    case SIM_TIME_LIMIT:
        sb_printf(&b,
                  "time limit: the run would go past %.6g s of simulated time (its next event "
                  "is at t=%lld ps, the limit %lld ps), %d of %d processes unfinished\n",
                  (double)eng->cfg.time_limit / 1e12, (long long)next_t,
                  (long long)eng->cfg.time_limit, open, eng->nprocs);
        break;
    case SIM_ABORTED: sb_printf(&b, "%s\n", eng->stop_msg ? eng->stop_msg : "stopped"); break;
    }
    report_procs(eng, &b);
    free(eng->report);
    eng->report = b.s;
}

/* The report of the last run ("" before any run). */
const char *sim_report(const sim_engine *eng) { return eng->report; }

/* A status's name, as the report spells it. */
const char *sim_status_name(sim_status s) {
    switch (s) {
    case SIM_DONE: return "done";
    case SIM_DEADLOCK: return "deadlock";
    case SIM_LIVELOCK: return "livelock";
    case SIM_TIME_LIMIT: return "time limit";
    case SIM_ABORTED: return "aborted";
    }
    return "unknown";
}

/* ---- the loop ------------------------------------------------------- */

/* Run events in (time, rank) order (the tie rule, docs/engine.md) until
 * nothing is left or a stop rule fires. Stops before executing the event
 * that would break a rule, so the queue still holds it. Exits 1 if called
 * from inside a process. */
sim_status sim_run(sim_engine *eng) {
    if (eng->in_run) sim_fatal("sim_run called while the engine is running");
    eng->in_run = true;
    sim_queue *q = &eng->q;
    const sim_time limit = eng->cfg.time_limit;
    const sim_time window = eng->cfg.livelock_window;
    sim_status st;
    sim_time next_t = eng->now;
    eng->last_progress = eng->now;
    for (;;) {
        if (__builtin_expect(eng->stopping, 0)) {
            st = SIM_ABORTED;
            break;
        }
        const sim_qkey *k = sim_queue_top(q);
        if (!k) {
            st = eng->finished == eng->nprocs ? SIM_DONE : SIM_DEADLOCK;
            break;
        }
        sim_time t = k->t;
        uint64_t rank = k->seq;
        next_t = t;
        if (__builtin_expect(t > limit, 0)) {
            st = SIM_TIME_LIMIT;
            break;
        }
        sim_event_fn fn = k->fn;
        if (fn == sim_ev_poll) {
            if (t - eng->last_progress > window) {
                st = SIM_LIVELOCK;
                break;
            }
        } else {
            eng->last_progress = t;
        }
        if (t != eng->same_time_at) {
            eng->same_time_at = t;
            eng->same_time_events = 0;
        } else if (__builtin_expect(++eng->same_time_events > eng->instant_limit, 0)) {
            st = SIM_LIVELOCK;
            break;
        }
        void *arg;
        uint64_t data;
        sim_queue_pop(q, &fn, &arg, &data);
        /* the next event, when it resumes a process: its saved registers
         * and the frames above them are far from the cache (hundreds of
         * stacks take turns); fetched while this event runs. A guess that
         * moves nothing (sim_queue_peek): a refill here would put what
         * this event schedules below the queue's base */
        const sim_qkey *next = sim_queue_peek(q);
        if (next && (next->fn == sim_ev_wake || next->fn == sim_ev_poll)) {
            const char *sp = (const char *)(uintptr_t)next->data;
            if (sp) {
                __builtin_prefetch(sp - 64);
                __builtin_prefetch(sp);
                __builtin_prefetch(sp + 64);
                __builtin_prefetch(sp + 128);
            }
            __builtin_prefetch(next->arg);
        }
        eng->now = t;
        eng->now_rank = rank;
        eng->executed++;
        fn(eng, arg, data);
    }
    build_report(eng, st, next_t);
    eng->in_run = false;
    return st;
}
