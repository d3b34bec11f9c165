/* sim.h: a deterministic discrete-event engine with simulated processes.
 *
 * Time is an int64 count of picoseconds. Events run in time order; at
 * equal times, events scheduled earlier first (in scheduling order), then
 * process wakes scheduled earlier (in spawn order; a process's events
 * scheduled ahead right before its wake), then what was scheduled at that
 * very time (in scheduling order). A run is a pure function of what was
 * scheduled.
 * Simulated processes are coroutines: a process charges compute time to its
 * own clock without yielding (sim_charge) and yields only to interact
 * (sim_sync, sim_sleep_until, sim_wait). The engine knows nothing of meshes,
 * messages or pixels.
 *
 * Contract for the layers above (the implementation may add, not change):
 * functions marked [proc] may only be called from inside a process body;
 * the others from anywhere (event callbacks, setup code, process bodies).
 */
#ifndef SIM_H
#define SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef int64_t sim_time; /* picoseconds */
#define SIM_PS    ((sim_time)1)
#define SIM_NS    ((sim_time)1000)
#define SIM_US    ((sim_time)1000000)
#define SIM_MS    ((sim_time)1000000000)
#define SIM_SEC   ((sim_time)1000000000000)
#define SIM_NEVER INT64_MAX

typedef struct sim_engine sim_engine;
typedef struct sim_proc sim_proc;

/* "T0:T1", two simulated times, the first before the second, into
 * span[0..1] in exact picoseconds: each digits with an optional fraction
 * and a unit (s, ms, us, ns, ps; none: ms), up to about 100 days. 0, or
 * -1 when the text is not such a span. */
int sim_time_span_parse(const char *text, sim_time span[2]);

/* A handle to a scheduled event, for sim_cancel. 0 is never a valid id. */
typedef uint64_t sim_event_id;

typedef void (*sim_event_fn)(sim_engine *eng, void *arg, uint64_t data);
typedef void (*sim_proc_fn)(sim_proc *p, void *arg);

/* Why sim_run stopped. */
typedef enum sim_status {
    SIM_DONE = 0,   /* every process returned, queue drained          */
    SIM_DEADLOCK,   /* queue empty, processes still blocked            */
    SIM_LIVELOCK,   /* only polling for longer than the window         */
    SIM_TIME_LIMIT, /* simulated time passed the limit                 */
    SIM_ABORTED     /* a process called sim_abort                      */
} sim_status;

typedef struct sim_config {
    size_t stack_bytes;       /* per process; 0 = default (256 KiB)          */
    sim_time time_limit;      /* 0 = default (1 hour simulated)              */
    sim_time livelock_window; /* only-polling span that counts as livelock;
                                 0 = default (10 s simulated)               */
} sim_config;

/* Observation hooks (all optional): a timeline writer plugs in here
 * without the engine knowing about it. `state` labels are static strings. */
typedef struct sim_hooks {
    void *ud;
    /* a process enters a labelled state at time t (its local clock) */
    void (*state)(void *ud, const sim_proc *p, sim_time t, const char *label);
    /* an instant event at time t */
    void (*instant)(void *ud, const sim_proc *p, sim_time t, const char *label);
    /* a process starts waiting in sim_wait at time t, for `why` */
    void (*block)(void *ud, const sim_proc *p, sim_time t, const char *why);
    /* a process resumes from sim_wait at time t */
    void (*unblock)(void *ud, const sim_proc *p, sim_time t, bool signalled);
} sim_hooks;

/* ---- engine --------------------------------------------------------- */
sim_engine *sim_create(const sim_config *cfg); /* NULL cfg = defaults */
void sim_destroy(sim_engine *eng);
void sim_set_hooks(sim_engine *eng, const sim_hooks *hooks);

sim_time sim_now(const sim_engine *eng); /* the engine's clock */
uint64_t sim_events_executed(const sim_engine *eng);

/* A place in a run's order: events and turns run in (t, rank) order (the
 * tie rule, docs/engine.md), so two places compare as pairs. */
typedef struct sim_place {
    sim_time t;
    uint64_t rank;
} sim_place;
/* The place of the event running now (a process's turn included). */
sim_place sim_place_now(const sim_engine *eng);
/* [proc] The place a sync of p at t > now would resume it at: what a
 * layer that lets p run on ahead without the turn keeps as the place of
 * what p then does (sim_run_ahead, sim_sync_to). */
sim_place sim_place_sync(const sim_proc *p, sim_time t);
/* Whether place a comes before place b. */
static inline bool sim_place_before(sim_place a, sim_place b) {
    return a.t < b.t || (a.t == b.t && a.rank < b.rank);
}

/* Schedule fn(eng, arg, data) at absolute time `at` (>= sim_now). */
sim_event_id sim_schedule(sim_engine *eng, sim_time at, sim_event_fn fn, void *arg, uint64_t data);
/* Cancel a pending event; false when it already ran or was cancelled. */
bool sim_cancel(sim_engine *eng, sim_event_id id);

/* Create a process that starts at time `start`. The name is copied and is
 * what every report calls it. */
sim_proc *sim_spawn(sim_engine *eng, const char *name, sim_proc_fn body, void *arg, sim_time start);

/* Run until done or stuck. On anything but SIM_DONE, a report naming each
 * unfinished process and what it waits for is available from sim_report. */
sim_status sim_run(sim_engine *eng);
const char *sim_report(const sim_engine *eng);
const char *sim_status_name(sim_status s);

/* ---- processes ------------------------------------------------------ */
const char *sim_proc_name(const sim_proc *p);
int sim_proc_index(const sim_proc *p); /* order of spawning, 0.. */
void *sim_proc_arg(const sim_proc *p);
sim_engine *sim_proc_engine(const sim_proc *p);

/* [proc] The process's local clock: >= sim_now, ahead by charged time. */
sim_time sim_clock(const sim_proc *p);
/* [proc] Advance the local clock by dt >= 0 without yielding. */
void sim_charge(sim_proc *p, sim_time dt);
/* [proc] Yield until the engine reaches the local clock, so that what the
 * process does next happens at that simulated time. */
void sim_sync(sim_proc *p);
/* [proc] Instead of sim_sync, when the caller knows that nothing before
 * `safe_until` can change what the process sees or does (a promise kept
 * by the layer above: no message can reach it before then): if the local
 * clock is before safe_until, the process carries on without a turn and
 * true is returned; otherwise false, and the caller syncs. The answer is
 * also false after nothing but fruitless polls since the last turn (a
 * polling loop still yields, so livelock is caught as without it) and
 * while hooks are installed (they see every process in time order). What
 * the process does next is then done ahead of the engine's clock, at the
 * same simulated times: it must not schedule events or touch other
 * processes before its next sync. */
bool sim_run_ahead(sim_proc *p, sim_time safe_until);
/* [proc] Yield until the engine reaches t (no-op when t <= now; t must
 * not be after the local clock), ranked as the sync at t that the process
 * skipped under sim_run_ahead: what it does next happens at simulated time
 * t, as it would have there, and its clock stays where it was. */
void sim_sync_to(sim_proc *p, sim_time t);
/* [proc] Instead of a sync at the local clock (after now) whose turn
 * would begin with work that is not the process's own (a message handed
 * to the network): fn(eng, arg, data) runs at the place that sync would
 * resume p (sim_place_sync), and p carries on ahead, as under
 * sim_run_ahead, which must have allowed it. Several calls at one clock
 * run in the order made, and p's own sync or wake at that time comes
 * after them; a sync of p right after the last one, at the same clock,
 * runs it at the start of its turn (one event, the same order). fn may
 * touch only what p's turn would have. */
void sim_schedule_ahead(sim_proc *p, sim_event_fn fn, void *arg, uint64_t data);
/* [proc] Sleep until absolute time t (no-op if t <= local clock). */
void sim_sleep_until(sim_proc *p, sim_time t);
/* [proc] A sync after a poll that found nothing: no progress was made.
 * A run in which only such polls happen for livelock_window is stopped. */
void sim_poll_yield(sim_proc *p, sim_time dt, const char *why);
/* [proc] The same without yielding: charge dt (> 0) for a poll that found
 * nothing; the process's next sync is then counted as a fruitless poll's
 * wake, unless it charges other work (sim_charge with dt > 0) before. A
 * program that polls between units of work costs one yield per unit. Unlike
 * the other calls, it keeps `why` by reference (it runs once per unit of
 * work): the text must stay valid and unchanged until the process's next
 * [proc] call, or to the end of the run if it polls last. */
void sim_poll_charge(sim_proc *p, sim_time dt, const char *why);

/* [proc] Mark a state change for the hooks (Render, Compose, ...). */
void sim_mark_state(sim_proc *p, const char *label);
void sim_mark_instant(sim_proc *p, const char *label);

/* A condition a process can block on: signalled by another process or by
 * an event callback. Waiters wake in the order they started waiting. */
typedef struct sim_cond {
    sim_proc *head, *tail;
} sim_cond;

void sim_cond_init(sim_cond *c);
/* [proc] Sync, then block until signalled or until absolute time
 * `deadline` (SIM_NEVER for none). `why` (copied) is what the deadlock
 * report says the process waits for. Returns true if signalled, false on
 * timeout. On wake the local clock is the time of the wake. */
bool sim_wait(sim_proc *p, sim_cond *c, sim_time deadline, const char *why);
/* Wake every waiter of c at the engine's current time. */
void sim_signal_all(sim_engine *eng, sim_cond *c);
/* Wake the first waiter of c, if any; returns whether one was woken. */
bool sim_signal_one(sim_engine *eng, sim_cond *c);

/* [proc] Stop the whole run with SIM_ABORTED and a message in the report. */
void sim_abort(sim_proc *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Exit 1 with "deltasim: out of host memory: ..." (what ran short): the
 * host, not the program simulated, has failed, and no run can go on. */
_Noreturn void sim_no_memory(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* ---- stopping, introspection, limits ------------------------------- */
/* Stop the run with SIM_ABORTED from anywhere (an event callback, setup
 * code): sim_run returns once the current event or process step is over. */
void sim_stop(sim_engine *eng, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The process running now, or NULL in event callbacks and setup code. */
sim_proc *sim_current(const sim_engine *eng);
/* Number of processes spawned so far, and the one with a given index. */
int sim_proc_count(const sim_engine *eng);
sim_proc *sim_proc_at(const sim_engine *eng, int index);
/* Whether the process's body has returned. */
bool sim_proc_finished(const sim_proc *p);
/* Whether anyone waits on c. */
bool sim_cond_has_waiters(const sim_cond *c);
/* Events in a row at one instant after which a run counts as a zero-time
 * livelock (SIM_LIVELOCK); default 50 million. 0 restores the default. */
void sim_set_instant_event_limit(sim_engine *eng, uint64_t n);
/* The context-switch back end: "x86_64", "aarch64" or "ucontext". */
const char *sim_backend_name(void);

#endif
