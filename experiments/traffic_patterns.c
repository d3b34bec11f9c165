/* traffic_patterns.c: the synthetic traffic patterns, their destinations
 * and their channel-load bounds (traffic.h).
 *
 * Ranks are row * cols + col, so on a 2^a x 2^a mesh the bit patterns act
 * on the rank's bits as the usual definitions do (the low bits the column,
 * the high bits the row): transpose swaps them, i.e. (r, c) -> (c, r).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/traffic.h"
#include "machine/mesh.h"
#include "machine/net.h"

static const char *const names[EXP_NPATTERNS] = {
    "uniform", "transpose", "bitcomp", "bitrev", "shuffle", "neighbor", "hotspot",
};

/* The pattern called `name`, or -1. */
int exp_pattern_find(const char *name) {
    for (int i = 0; i < EXP_NPATTERNS; i++)
        if (name && !strcmp(name, names[i])) return i;
    return -1;
}

const char *exp_pattern_name(exp_pattern p) { return names[p]; }

/* log2 of n when n is a power of two, else -1. */
static int log2_exact(int n) {
    if (n <= 0 || (n & (n - 1))) return -1;
    int b = 0;
    while ((1 << b) < n) b++;
    return b;
}

/* Whether the pattern runs on rows x cols (traffic.h). */
int exp_pattern_check(exp_pattern p, int rows, int cols, char *err, size_t errlen) {
    int n = rows * cols;
    if (p == EXP_TRANSPOSE && rows != cols) {
        snprintf(err, errlen, "transpose needs a square mesh, not %dx%d", rows, cols);
        return -1;
    }
    if ((p == EXP_BITCOMP || p == EXP_BITREV || p == EXP_SHUFFLE) && log2_exact(n) < 0) {
        snprintf(err, errlen, "%s needs a power of two of nodes, not %d (%dx%d)", names[p], n, rows,
                 cols);
        return -1;
    }
    return 0;
}

/* The destination of a packet from src (traffic.h). */
int exp_pattern_dest(const exp_traffic_opts *o, int src, uint64_t r) {
    int rows = o->rows, cols = o->cols, n = rows * cols;
    int bits = log2_exact(n);
    switch (o->pattern) {
    case EXP_UNIFORM: return (int)(((unsigned __int128)r * (uint64_t)n) >> 64);
    case EXP_TRANSPOSE: return (src % cols) * cols + src / cols;
    case EXP_BITCOMP: return ~src & (n - 1);
    case EXP_BITREV: {
        int d = 0;
        for (int b = 0; b < bits; b++) d |= ((src >> b) & 1) << (bits - 1 - b);
        return d;
    }
    case EXP_SHUFFLE: return bits ? ((src << 1) & (n - 1)) | (src >> (bits - 1) & 1) : src;
    case EXP_NEIGHBOR: return ((src / cols + 1) % rows) * cols + (src % cols + 1) % cols;
    case EXP_HOTSPOT: {
        if (!o->nhotspots) return (rows / 2) * cols + cols / 2;
        int i = (int)(((unsigned __int128)r * (uint64_t)o->nhotspots) >> 64);
        return o->hotspots[i];
    }
    case EXP_NPATTERNS: break;
    }
    return src;
}

/* The channel cycle: one flit on a mesh channel. */
sim_time exp_traffic_cycle_ps(const machine_config *mc) {
    return machine_stream_ps(mc->net.flit_bytes, mc->net.channel_bandwidth);
}

/* Flits on the wire of one packet of `bytes` (its worms' headers too). */
uint64_t exp_traffic_packet_flits(const machine_config *mc, uint64_t bytes) {
    uint64_t pb = mc->net.packet_bytes;
    uint64_t worms = !pb || bytes <= pb ? 1 : (bytes + pb - 1) / pb;
    uint64_t wire = bytes + worms * mc->net.header_bytes;
    uint64_t f = (wire + mc->net.flit_bytes - 1) / mc->net.flit_bytes;
    return f ? f : 1;
}

/* Add `w` of a source's traffic along the route src -> dst. */
static void add_route(const mesh *m, double *load, int *route, int src, int dst, double w) {
    int len = mesh_route(m, src, dst, route, mesh_hops(m, src, dst) + 2);
    for (int k = 0; k < len; k++) load[route[k]] += w;
}

/* The channel-load bound (traffic.h): 1 over the largest load a channel
 * carries per flit per cycle each node injects. Uniform in closed form
 * (X then Y: the east channel after column c carries the sources of its
 * row at or left of c to every column right of it, (c+1)(C-1-c)/C; the
 * south channel below row r, (r+1)(R-1-r)/R), the others along their
 * routes. */
double exp_traffic_bound(const exp_traffic_opts *o) {
    int rows = o->rows, cols = o->cols, n = rows * cols;
    double worst = 1.0; /* injection: every node's own */
    if (o->pattern == EXP_UNIFORM) {
        for (int c = 0; c + 1 < cols; c++) {
            double x = (double)(c + 1) * (double)(cols - 1 - c) / cols;
            if (x > worst) worst = x;
        }
        for (int r = 0; r + 1 < rows; r++) {
            double y = (double)(r + 1) * (double)(rows - 1 - r) / rows;
            if (y > worst) worst = y;
        }
        return 1.0 / worst;
    }
    mesh m = {rows, cols};
    double *load = calloc((size_t)mesh_channels(&m), sizeof *load);
    int *route = malloc((size_t)(rows + cols + 2) * sizeof *route);
    if (!load || !route) {
        free(load);
        free(route);
        return 0;
    }
    for (int s = 0; s < n; s++) {
        if (o->pattern == EXP_HOTSPOT && o->nhotspots) {
            for (int i = 0; i < o->nhotspots; i++)
                add_route(&m, load, route, s, o->hotspots[i], 1.0 / o->nhotspots);
        } else {
            add_route(&m, load, route, s, exp_pattern_dest(o, s, 0), 1.0);
        }
    }
    for (int c = 0; c < mesh_channels(&m); c++)
        if (load[c] > worst) worst = load[c];
    free(load);
    free(route);
    return 1.0 / worst;
}

/* Zero-load latency over `hops` mesh hops (net_idle_time of a bare
 * network). */
sim_time exp_traffic_zero_load_ps(const machine_config *mc, int hops, uint64_t bytes) {
    sim_engine *eng = sim_create(NULL);
    net *n = eng ? net_create(eng, mc, 1, mc->mesh.cols) : NULL;
    sim_time t = n ? net_idle_time(n, hops, bytes, NULL) : 0;
    net_destroy(n);
    sim_destroy(eng);
    return t;
}
