/* traffic.h: open-loop synthetic traffic on the simulated mesh, as
 * cycle-accurate interconnect simulators drive a router (docs/machine.md,
 * "The network against a cycle-accurate reference").
 *
 * Every node is a source: each channel cycle (the time of one flit on a
 * mesh channel) it creates a packet of `bytes` with probability
 * load / flits_per_packet (Bernoulli), to a destination the pattern picks,
 * and queues it without bound at its network interface (or, with `nx`, a
 * node program csends it through NX's software costs). A run has a
 * warm-up, a measurement window and a drain: packets created in the
 * window are the measured ones; creation goes on through the drain, so
 * they see the same load; the run ends when all of them are delivered, or
 * at the drain's end. Latency is from creation to the tail's delivery (to
 * the end of crecv with `nx`). A load is stable when every measured packet
 * is delivered and their mean latency is under the limit (500 cycles).
 * Everything is a pure function of the machine, the options and the seed.
 */
#ifndef EXPERIMENTS_TRAFFIC_H
#define EXPERIMENTS_TRAFFIC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "machine/config.h"
#include "sim/sim.h"

typedef enum exp_pattern {
    EXP_UNIFORM,   /* any node, the source included                 */
    EXP_TRANSPOSE, /* (r, c) -> (c, r); square meshes               */
    EXP_BITCOMP,   /* the rank's bits complemented; 2^n nodes        */
    EXP_BITREV,    /* the rank's bits reversed; 2^n nodes            */
    EXP_SHUFFLE,   /* the rank's bits rotated left by one; 2^n nodes */
    EXP_NEIGHBOR,  /* (r + 1 mod R, c + 1 mod C)                      */
    EXP_HOTSPOT,   /* one of the hot-spot nodes, each as likely       */
    EXP_NPATTERNS
} exp_pattern;

#define EXP_MAX_HOTSPOTS 64
#define EXP_MAX_LOADS    64

typedef struct exp_traffic_opts {
    exp_pattern pattern;
    int rows, cols;
    uint64_t bytes; /* payload per packet                             */
    uint64_t seed;
    bool nx; /* through NX's software (csend, iprobe, crecv)        */
    int hotspots[EXP_MAX_HOTSPOTS], nhotspots; /* 0: the centre node  */
    /* in channel cycles */
    uint64_t warmup, window, drain;
    double latency_limit; /* cycles; <= 0: 500 (plus NX's idle software with nx) */
} exp_traffic_opts;

/* One offered load's result. Throughputs are flits per node per cycle:
 * fractions of one channel's bandwidth. */
typedef struct exp_traffic_point {
    double load;                       /* asked                                  */
    double offered, accepted;          /* created, delivered in the window       */
    double lat_mean, lat_p50, lat_p99; /* cycles, measured packets       */
    sim_time mean_ps, p50_ps, p99_ps;
    uint64_t measured, delivered; /* measured packets, those delivered  */
    double limit;                 /* the stability limit used, cycles    */
    bool stable;
    uint64_t events;
} exp_traffic_point;

/* The pattern called `name`, or -1. */
int exp_pattern_find(const char *name);
const char *exp_pattern_name(exp_pattern p);
/* Whether the pattern runs on rows x cols; 0, or -1 with a reason. */
int exp_pattern_check(exp_pattern p, int rows, int cols, char *err, size_t errlen);
/* The destination of a packet from src; `r` is a fresh 64-bit random
 * number (used by uniform and hotspot). */
int exp_pattern_dest(const exp_traffic_opts *o, int src, uint64_t r);

/* The channel cycle of mc, in ps (a flit on a mesh channel), and flits
 * on the wire of one packet of `bytes`. */
sim_time exp_traffic_cycle_ps(const machine_config *mc);
uint64_t exp_traffic_packet_flits(const machine_config *mc, uint64_t bytes);
/* The channel-load bound: the highest load (flits per node per cycle) no
 * channel of the route set (injection, mesh, ejection) carries more than
 * one flit a cycle at, under dimension-order routing. */
double exp_traffic_bound(const exp_traffic_opts *o);
/* Zero-load latency of a packet over `hops` mesh hops, in ps (net.h). */
sim_time exp_traffic_zero_load_ps(const machine_config *mc, int hops, uint64_t bytes);

/* Run one load (0 < load <= 1). 0, or -1 with a message. */
int exp_traffic_run(const machine_config *mc, const exp_traffic_opts *o, double load,
                    exp_traffic_point *pt, char *err, size_t errlen);
/* The knee: the index of the highest load below which (in the order
 * given) every load is stable; -1 when the first is not. */
int exp_traffic_knee(const exp_traffic_point *pts, int n);

/* Outputs: a table on f, one CSV row per load, and the latency-load plot
 * with the bound (PNG or SVG by the name's ending). */
void exp_traffic_print(FILE *f, const machine_config *mc, const exp_traffic_opts *o,
                       const exp_traffic_point *pts, int n);
int exp_traffic_csv(const char *path, const machine_config *mc, const exp_traffic_opts *o,
                    const exp_traffic_point *pts, int n, char *err, size_t errlen);
int exp_traffic_plot(const char *path, const machine_config *mc, const exp_traffic_opts *o,
                     const exp_traffic_point *pts, int n, char *err, size_t errlen);

#endif
