/* net.h: wormhole flow control on an R x C mesh, as discrete events per
 * hop (docs/machine.md, "The network").
 *
 * A message (a transfer) travels as one worm, or as a train of worms of at
 * most packet_bytes payload each, every worm carrying header_bytes more:
 * P = ceil(wire_bytes / flit_bytes) flits. A worm's header walks the XY
 * route: the node's injection channel, each mesh channel, the
 * destination's ejection channel. Every channel has virtual_channels
 * lanes, each with a buffer of buffer_flits flits at its far end. The
 * header takes a lane of a channel (the free one that frees first; when
 * none is free it waits in the channel's FIFO, in the order headers
 * asked), at time G_k for route index k, then pays interface_delay_ps
 * (after the injection channel) or router_delay_ps (after a mesh channel)
 * before it asks for the next one. The body streams behind it at the
 * bottleneck bandwidth bw (the slowest of the channels, lowered to
 * buffer / router delay when a buffer does not cover a hop: a flit enters
 * a buffer only once the flit a buffer ahead has left it); f is a flit's
 * time at bw, b a buffer's, S the worm's. The tail leaves channel j's
 * buffer (j = -1: has all entered the injection channel) at
 *     T_j = max( max over m = j+1 .. j+1+W of G_m + S - f - (m-j-1) b,
 *                T_(j-1) + the delay after channel j,
 *                the previous tail through channel j+1's link + S - f )
 * with W = floor((P - 1) / buffer_flits): the flits behind a waiting
 * header fill the buffers ahead of the tail, so a short worm stuck at
 * channel m holds only the W channels before it and frees the rest; a
 * worm longer than its path's buffers holds every channel until its
 * header reaches the ejection channel. The node takes the worm at
 * T_(L-1) = max(G_(L-1) + S, T_(L-2) + f, the previous delivery there + S)
 * and it is delivered interface_delay_ps later. T_j is known as soon as
 * the header holds channel j+1+W (or the ejection channel), so the model
 * needs no event per flit.
 * A lane passes on when the tail has crossed its link, R_j = T_(j-1) + f
 * + lane_reuse_ps (and not before the previous tail has left its buffer):
 * the next header enters the buffer behind the old tail and leaves it a
 * flit after it, no sooner than its own router delay. Worms on several
 * lanes of one channel cross its link one after the other (the third term
 * of T_j), so lanes let worms pass a blocked one without adding bandwidth.
 * The transfer is injected when the last tail has crossed the injection
 * channel (R_0) and delivered when the last worm is. On an idle network a
 * single worm takes
 *     delivered - start = 2 * interface_delay + hops * router_delay + S
 * and its tail leaves the source at S (when the buffers cover the hops);
 * net_idle_time gives the exact figure for trains.
 * Events: one per header step across a channel plus two per transfer,
 * and then a header asks for each channel at its own time, so a channel's
 * FIFO serves headers in the order they reach it. header_window_ps > 0
 * (a setting of the simulation, not of the machine) trades some of that
 * order for host time: a step that falls within the window after the
 * current event's time runs inside that event, so a header crosses up to
 * window / router_delay channels per event, and a header that reaches a
 * channel at time q may be served before one whose event, run later,
 * asks for it at a time before q. Every such run is still a pure function
 * of its inputs; only the ties and overtakings inside a window differ
 * from the stepwise order (docs/machine.md, "Large meshes").
 *
 * XY routing makes every worm take its channels in an order (all X
 * channels, then all Y channels, then the ejection channel) that admits no
 * cycle of waiting worms, on any number of lanes, so the network itself
 * never deadlocks.
 */
#ifndef MACHINE_NET_H
#define MACHINE_NET_H

#include <stdbool.h>
#include <stdint.h>

#include "machine/config.h"
#include "machine/mesh.h"
#include "sim/sim.h"

typedef struct net net;
typedef struct net_transfer net_transfer;

/* Called from an event at the time it happened, with the owner given to
 * net_set_callbacks. */
typedef void (*net_done_fn)(net_transfer *t, sim_time at, void *owner);

/* (No callbacks and no user pointer per transfer: the network has one
 * pair for all, and a caller embeds the transfer in its own record, a
 * million of which a large mesh holds at once.) */
struct net_transfer {
    /* set by the caller before net_send */
    int src, dst;
    uint64_t bytes; /* simulated payload bytes                  */
    /* set by the network */
    sim_time start; /* when it was offered                      */
    sim_time injected_at, delivered_at;
    sim_time ideal_ps;   /* delivered - start on an idle network     */
    uint64_t wire_bytes; /* payload plus headers                     */
    int hops, packets;
};

typedef struct net_channel_stats {
    uint64_t bytes; /* wire bytes that crossed it               */
    uint64_t worms;
    sim_time busy_ps; /* held by a worm (streaming or blocked)    */
    sim_time wait_ps; /* headers spent waiting for it             */
} net_channel_stats;

typedef struct net_totals {
    uint64_t transfers, worms, wire_bytes;
    sim_time contention_ps; /* sum over transfers of delivered - start - ideal */
} net_totals;

/* A network for an R x C partition of cfg's mesh on engine eng. NULL when
 * out of memory or the shape does not fit the mesh. The config is copied. */
net *net_create(sim_engine *eng, const machine_config *cfg, int rows, int cols);
/* Free the network; transfers still in flight are dropped. */
void net_destroy(net *n);
/* What the network calls for every transfer: `injected` when the tail of
 * its last worm has left the source, `delivered` when it has reached the
 * destination (either may be NULL: nothing called). */
void net_set_callbacks(net *n, net_done_fn injected, net_done_fn delivered, void *owner);

/* Offer a transfer at the engine's current time (a process must have
 * synced first). t must stay valid until its delivered callback. */
void net_send(net *n, net_transfer *t);

/* Idle-network times of a transfer of `bytes` over `hops` mesh hops:
 * returns delivered - start; *injected (may be NULL) gets injected - start. */
sim_time net_idle_time(const net *n, int hops, uint64_t bytes, sim_time *injected);

const mesh *net_mesh(const net *n);
const net_channel_stats *net_channel(const net *n, int id);
const net_totals *net_stats(const net *n);
/* Transfers offered and not yet delivered. */
uint64_t net_in_flight(const net *n);

#endif
