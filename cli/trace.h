/* trace.h: a simulated frame's timeline in the Chrome trace event format
 * (a JSON object with "traceEvents"; opens in Perfetto and
 * chrome://tracing). docs/tutorial.md shows how to read one.
 *
 * One track per node: pid = the node's mesh row ("row r"), tid = its rank
 * ("node N (r,c)"). On it, complete ("X") slices: the node's states
 * (render, compose, then idle from its finish to the end of the frame),
 * and nested in them the NX calls it blocked in (csend, crecv, msgwait,
 * gsync) for as long as it waited, with the reason in args; instant
 * events where an iprobe found a message; flow arrows ("s" at the send,
 * "f" at the receive) from sender to receiver; on a "network" process a
 * counter ("C") of payload bytes in flight (sent, not yet arrived).
 * Timestamps are microseconds printed exactly from integer picoseconds.
 *
 * Size cap: at most max_events events are written. Events are kept in
 * memory by category (about 40 bytes each, each category up to the cap);
 * when they do not all fit, whole categories are left out, in this
 * order: flows, iprobe instants, counters, NX call slices; state slices
 * are kept, and cut at the cap (the timeline then stops early). What was
 * left out is said on stderr.
 */
#ifndef CLI_TRACE_H
#define CLI_TRACE_H

#include <stddef.h>
#include <stdint.h>

#include "compose/compose.h"

#define TRACE_DEFAULT_MAX 2000000

typedef struct trace trace;

/* A collector for a rows x cols run writing at most max_events (0: the
 * default). NULL when out of memory. */
trace *trace_new(int rows, int cols, uint64_t max_events);
void trace_free(trace *t);

/* The engine hooks to install for the run (valid while t lives). */
const sim_hooks *trace_hooks(trace *t);
/* The message observer: pass it with ud = t (comp_observer.messages). */
void trace_message(void *t, const nx_event *ev);

/* Write the trace of the finished run res to path (a temporary name, then
 * renamed: nothing is left on failure). `label` goes into the metadata
 * ("otherData"). Returns 0, or -1 with a message in err. */
int trace_write(trace *t, const comp_result *res, const char *label,
                const char *path, char *err, size_t errlen);

/* Draw the timeline picture of the finished run res (gnuplot, PNG): one
 * row per node, time across in 1000 bins, each bin coloured by what the
 * node mostly did (render, compose, idle; NX wait when it waited for at
 * least half the bin). Uses the state and NX call slices collected (not
 * the ones a cap cut). 0, or -1 with err. */
int trace_write_timeline(trace *t, const comp_result *res, const char *title,
                         const char *path, char *err, size_t errlen);

#endif
