/* nx.h: the simulated multicomputer and the NX-style calls its node
 * programs make.
 *
 * A machine is an R x C partition of a machine file's mesh (machine/
 * config.h) on a sim engine: one simulated process per node runs a node
 * program, `void prog(nx_node *me, void *arg)`, which talks to the other
 * nodes only through these calls. Messages cross the wormhole network of
 * machine/net.h; NX software costs (machine file [nx]) are charged to the
 * calling node's CPU, and so is whatever the program declares it computes.
 *
 * Messages. A message has a type (long, >= 0), a host payload (what the
 * receiver gets, any bytes) and a simulated size (what the network and the
 * software costs are timed with). The short calls take one size for both;
 * the ...x calls take both, e.g. a pixel buffer whose host encoding differs
 * from the 12-byte records the Delta would have sent.
 * Payload ownership: NX_COPY (default) copies the caller's buffer at the
 * send, so it may be reused as soon as the call returns in host terms;
 * NX_GIVE hands over a malloc()ed buffer without copying: the library owns
 * it from the send on and passes it to the receiver, who takes it with a
 * ..._take receive (and then free()s it) or gets a copy (the library frees
 * it). Simulated semantics are NX's either way: csend returns when the last
 * byte has left the node, isend's id completes then.
 * Matching: a receive takes the earliest arrived message of its type
 * (NX_ANY for any type); messages between two nodes arrive in the order
 * they were sent. A message that arrives before its receive is posted is
 * buffered by NX and counted in the receiver's memory until received.
 *
 * Time. Send: send_overhead + send_byte * sim_bytes cycles, then the
 * network; receive: recv_overhead + recv_byte * sim_bytes cycles once the
 * message is there (crecv), or when msgwait/msgdone completes an irecv. On
 * an idle network a csend/crecv pair therefore takes
 *   cyc(send) + hops * router_delay + ceil(wire_bytes * 10^12 / bw) + cyc(recv)
 * with wire_bytes = sim_bytes + header_bytes (per worm, see net.h).
 * gsync is a binary tree over the ranks: header-only messages up to node 0
 * and back down, gsync_stage cycles per message sent or received.
 *
 * Memory. Each node starts at reserve_bytes + program_bytes (the kernel
 * and NX, the program's code and fixed arrays); nx_mem_charge/nx_mem_release
 * declare the program's own buffers; unexpected messages add their
 * simulated size while they wait. Going above node_bytes is not an error:
 * it is recorded (peak, what) and the run goes on; machine_fits tells.
 */
#ifndef MACHINE_NX_H
#define MACHINE_NX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "machine/config.h"
#include "machine/mesh.h"
#include "machine/net.h"
#include "sim/sim.h"

typedef struct machine machine;
typedef struct nx_node nx_node;
typedef void (*nx_program)(nx_node *me, void *arg);

#define NX_ANY (-1L)               /* any message type in a receive/probe */
enum { NX_COPY = 0, NX_GIVE = 1 }; /* payload ownership at a send      */

/* ---- the machine ---------------------------------------------------- */

/* An R x C partition of cfg's mesh on eng (cfg is copied). NULL when the
 * shape does not fit the mesh or memory runs out. */
machine *machine_create(sim_engine *eng, const machine_config *cfg, int rows, int cols);
/* Free the machine, its nodes and any message still queued. */
void machine_destroy(machine *m);

/* Start prog(node, arg) on every node at time 0 (one process each). */
void machine_spawn(machine *m, nx_program prog, void *arg);
/* Start prog on one node only (a node without a program does nothing). */
void machine_spawn_node(machine *m, int rank, nx_program prog, void *arg);
/* machine_spawn, then run the engine; returns sim_run's status (the report
 * is sim_report(engine)). */
sim_status machine_run(machine *m, nx_program prog, void *arg);

const machine_config *machine_cfg(const machine *m);
const mesh *machine_mesh(const machine *m);
int machine_nodes(const machine *m);
sim_engine *machine_engine(const machine *m);
const net *machine_net(const machine *m);
nx_node *machine_node(machine *m, int rank);

/* ---- results -------------------------------------------------------- */

/* Per-node time spent blocked inside a call, by call. */
typedef enum nx_call {
    NX_CALL_CSEND,
    NX_CALL_CRECV,
    NX_CALL_MSGWAIT,
    NX_CALL_GSYNC,
    NX_NCALLS
} nx_call;
const char *nx_call_name(nx_call c);

typedef struct nx_stats {
    /* first the counters a polling node updates on every turn */
    uint64_t probes;
    sim_time nx_cpu_ps;  /* NX software charged            */
    sim_time compute_ps; /* charged by the program         */
    uint64_t probes_found, msgdone_polls;
    uint64_t msgs_sent, bytes_sent; /* user messages, simulated bytes */
    uint64_t msgs_recv, bytes_recv;
    uint64_t sys_msgs;              /* gsync's messages, both ways    */
    sim_time blocked_ps[NX_NCALLS]; /* waiting inside each call       */
    sim_time contention_ps;         /* network delay beyond idle, own sends */
    sim_time unlabelled_ps;         /* before the first nx_set_state  */
    sim_time finish;                /* local clock at return          */
    bool finished;
    uint64_t mem_used, mem_peak; /* bytes, reserve included        */
    const char *mem_peak_what;   /* what the peak was reached with */
    uint64_t unexpected_bytes, unexpected_peak;
} nx_stats;

/* A node's counters: as of the engine's place; for the running node
 * itself, as of its own (it may wait for the engine to get there); after
 * machine_run, final. */
const nx_stats *nx_node_stats(nx_node *n);

/* Whether every node stayed within node_bytes. */
bool machine_fits(const machine *m);
/* "does not fit: node N needs X MB (limit L MB, at W)" for the node with
 * the highest peak above the limit, or "" when everything fits. Returns
 * the node or -1. */
int machine_fit_report(const machine *m, char *buf, size_t len);
/* The latest finish time over all nodes (the machine's run time). */
sim_time machine_end_time(const machine *m);

/* State labels seen so far (nx_set_state), in order of first use, and the
 * time a node spent in each (from a mark to the next or to its finish). */
int machine_state_count(const machine *m);
const char *machine_state_label(const machine *m, int i);
sim_time nx_state_ps(const nx_node *n, int i);
/* The same by label; 0 for a label never used. */
sim_time nx_state_ps_by_label(const nx_node *n, const char *label);

/* ---- inside a node program ----------------------------------------- */

int nx_mynode(const nx_node *n);
int nx_numnodes(const nx_node *n);
int nx_myrow(const nx_node *n);
int nx_mycol(const nx_node *n);
int nx_rows(const nx_node *n);
int nx_cols(const nx_node *n);
/* The rank at (row, col) of this partition. */
int nx_node_at(const nx_node *n, int row, int col);
const machine_config *nx_config(const nx_node *n);
sim_proc *nx_proc(nx_node *n);
/* The node's local clock. */
sim_time nx_clock(const nx_node *n);

/* Blocking send: returns when the last byte has left the node. */
void nx_csend(nx_node *n, long type, const void *buf, size_t bytes, int dest);
void nx_csendx(nx_node *n, long type, void *buf, size_t host_bytes, uint64_t sim_bytes, int dest,
               int flags);
/* Asynchronous send: returns an id for nx_msgdone / nx_msgwait. */
long nx_isend(nx_node *n, long type, const void *buf, size_t bytes, int dest);
long nx_isendx(nx_node *n, long type, void *buf, size_t host_bytes, uint64_t sim_bytes, int dest,
               int flags);

/* Blocking receive into buf: returns the payload's host bytes; a payload
 * larger than maxbytes aborts the run (a program error). */
size_t nx_crecv(nx_node *n, long type, void *buf, size_t maxbytes);
/* Blocking receive that hands the payload over: the caller free()s it
 * (NULL for an empty payload). *host_bytes may be NULL. */
void *nx_crecv_take(nx_node *n, long type, size_t *host_bytes);
/* Asynchronous receives: complete with nx_msgwait or nx_msgdone. After
 * the completion of a _take one, nx_take_payload hands the payload over. */
long nx_irecv(nx_node *n, long type, void *buf, size_t maxbytes);
long nx_irecv_take(nx_node *n, long type);
void *nx_take_payload(nx_node *n, size_t *host_bytes);

/* Poll an id: 1 and the id is released when the operation is complete,
 * 0 otherwise (msgdone_cycles each). */
int nx_msgdone(nx_node *n, long id);
/* Wait for an id to complete and release it. */
void nx_msgwait(nx_node *n, long id);
/* Poll for an arrived message of a type (NX_ANY for any): 1 (and the info
 * calls describe it) or 0 (probe_cycles each). */
int nx_iprobe(nx_node *n, long type);

/* Promise that the node starts no send during the next `mcycles`
 * (thousandths of a cycle) of its local clock, unless a message reaches
 * it first: then iprobe can answer from what the machine knows, without a
 * turn of the event loop, while no message exists anywhere (the answer and
 * every simulated time are the same; see docs/machine.md). A send inside
 * the period aborts the run. A promise never shortens an earlier one;
 * without an exact picosecond count per thousandth of a cycle none is
 * kept. */
void nx_quiet_for(nx_node *n, uint64_t mcycles);

/* The last message received (or found by iprobe). */
uint64_t nx_infocount(const nx_node *n);   /* simulated bytes */
size_t nx_infohostbytes(const nx_node *n); /* host payload bytes */
int nx_infonode(const nx_node *n);
long nx_infotype(const nx_node *n);

/* Global barrier over the partition. */
void nx_gsync(nx_node *n);

/* Compute time: whole cycles, thousandths of a cycle, or count x cost. */
void nx_charge_cycles(nx_node *n, uint64_t cycles);
void nx_charge_mcycles(nx_node *n, uint64_t mcycles);
void nx_charge_work(nx_node *n, uint64_t count, machine_mcycles cost);

/* Enter a labelled state ("render", "compose", ...; a static string):
 * forwarded to sim_mark_state and timed per node. */
void nx_set_state(nx_node *n, const char *label);

/* Declare `bytes` of node memory in use for `what` (a static string), or
 * free them. Neither takes a turn. */
void nx_mem_charge(nx_node *n, uint64_t bytes, const char *what);
void nx_mem_release(nx_node *n, uint64_t bytes);
/* Whether the node's memory in use fits node_bytes now (a question about
 * arrivals, so it brings the engine to the node's place first). */
bool nx_mem_fits(nx_node *n);

/* ---- observation (optional) ---------------------------------------- */

/* What an observer is told about a message (a timeline writer plugs in
 * here; the simulation does not change with or without one). */
typedef enum nx_event_kind {
    NX_EV_SEND,   /* offered to the network, at the sender's clock       */
    NX_EV_ARRIVE, /* its tail reached the receiver (the event's time)    */
    NX_EV_RECV,   /* the receiver takes it, at its clock, before the
                     receive software is charged                        */
    NX_EV_PROBE   /* an iprobe found it, at the prober's clock           */
} nx_event_kind;

typedef struct nx_event {
    nx_event_kind kind;
    uint64_t msg; /* 1, 2, ... in order of sending: one message's
                     events share it                                */
    int src, dst;
    long type;
    uint64_t bytes; /* simulated payload bytes                         */
    bool sys;       /* gsync's own (header-only) message               */
    sim_time t;
} nx_event;

typedef void (*nx_observer)(void *ud, const nx_event *ev);

/* Call fn(ud, ev) at every message event from now on (NULL: none). fn
 * must not call into the machine. */
void machine_set_observer(machine *m, nx_observer fn, void *ud);

/* Whether iprobe may answer from the nodes' quiet promises without a turn
 * of the event loop (nx_quiet_for; on by default). Off, every promise is
 * ignored and every poll syncs: slower, with the same simulated results,
 * which is what turning it off checks. */
void machine_set_run_ahead(machine *m, bool on);

#endif
