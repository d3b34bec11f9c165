/* config.h: a machine description (delta.ini, paragon.ini, ...) in memory.
 *
 * Every machine number the simulator uses lives in a machine file, never in
 * code: the mesh, the default partition shapes, the network (router delay,
 * channel, injection and ejection bandwidth, packet and header sizes), the
 * NX software overheads, the CPU clock, the node memory, the bytes of a
 * pixel record on the wire and the node compute costs.
 *
 * CPU costs are kept in thousandths of a cycle (machine_mcycles), so that a
 * fitted cost such as 2.5 cycles per pixel is exact and every conversion to
 * simulated time is integer arithmetic (machine_mcycles_to_ps).
 */
#ifndef MACHINE_CONFIG_H
#define MACHINE_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sim/sim.h"

/* A CPU cost in thousandths of a cycle: "2.5" in the file is 2500. */
typedef uint64_t machine_mcycles;
#define MACHINE_MCYCLES_PER_CYCLE 1000u

#define MACHINE_MAX_SHAPES 64 /* [partitions] entries                  */
/* Nodes of a mesh at most: every count of nodes and channels fits an int. */
#define MACHINE_MAX_NODES (1 << 24)
/* Virtual channels per physical channel, at most. */
#define MACHINE_MAX_LANES 64
/* Bytes of a machine file at most: one is a page of text. */
#define MACHINE_FILE_MAX_BYTES (1 << 20)
#define MACHINE_NAME_MAX       96   /* [machine] name, as the file gives it  */
#define MACHINE_LABEL_MAX      1024 /* the name with the settings made since */
#define MACHINE_MAX_COSTS      48   /* [costs] entries                       */
#define MACHINE_COST_KEY_MAX   48   /* a [costs] key, "pixel_merge_cycles"   */
#define MACHINE_ORIGIN_MAX     160  /* where a setting came from, for messages */

/* A partition shape: `rows` rows of `cols` nodes. */
typedef struct machine_shape {
    int procs, rows, cols;
} machine_shape;

/* One [costs] entry: the CPU cost of one operation the node program
 * counts. Which operations there are, and which key prices each, is the
 * program's to say (machine_config_check_costs): the machine file holds
 * the numbers, the layer that counts holds the list. */
typedef struct machine_cost {
    char key[MACHINE_COST_KEY_MAX]; /* "pixel_merge_cycles"           */
    machine_mcycles value;
    int line;                        /* in the file; 0 when set later  */
    char origin[MACHINE_ORIGIN_MAX]; /* "FILE:LINE", or the setting's
                                        source ("--set")               */
} machine_cost;

typedef struct machine_config {
    char name[MACHINE_LABEL_MAX]; /* [machine] name, then every setting
                                     made with machine_config_set:
                                     "Delta [nx.probe_cycles=200]"     */
    char path[512];               /* the file it was read from         */
    int nsets;                    /* settings made since (in the name) */

    struct { /* [mesh]                            */
        int rows, cols;
    } mesh;

    struct { /* [partitions] P = RxC              */
        int count;
        machine_shape shape[MACHINE_MAX_SHAPES];
    } part;

    struct { /* [cpu]                             */
        uint64_t clock_hz;
    } cpu;

    struct { /* [memory]                          */
        uint64_t node_bytes;
        uint64_t reserve_bytes;     /* node kernel and NX's buffers      */
        uint64_t program_bytes;     /* the renderer's code, stacks and
                                       fixed arrays                      */
        uint64_t triangle_bytes;    /* held per triangle dealt to a node */
        uint64_t frame_pixel_bytes; /* per pixel of a frame: colour and
                                       depth                             */
    } mem;

    struct {                          /* [network]                         */
        sim_time router_delay_ps;     /* per hop, paid by the header       */
        uint64_t channel_bandwidth;   /* bytes/s, each direction of a link */
        uint64_t injection_bandwidth; /* bytes/s, node -> router           */
        uint64_t ejection_bandwidth;  /* bytes/s, router -> node           */
        uint64_t packet_bytes;        /* payload per worm; 0 = one worm    */
        uint64_t header_bytes;        /* added to every worm on the wire   */
        uint64_t flit_bytes;          /* the unit of flow control          */
        uint64_t buffer_flits;        /* per channel and virtual channel   */
        int virtual_channels;         /* lanes per physical channel        */
        sim_time interface_delay_ps;  /* at each end: node <-> router      */
        sim_time lane_reuse_ps;       /* a tail's crossing to the next     */
    } net;

    struct {                       /* [simulation]: how, not what        */
        sim_time header_window_ps; /* header steps this far ahead of an
                                      event run inside it (0: none, net.h) */
    } sim;

    struct { /* [nx] software, charged to the CPU */
        machine_mcycles send_overhead, send_byte;
        machine_mcycles recv_overhead, recv_byte;
        machine_mcycles irecv_post, probe, msgdone, msgwait;
        machine_mcycles gsync_stage;
    } nx;

    struct {                            /* [pixels]                          */
        uint64_t record_bytes;          /* simulated bytes per active pixel  */
        uint64_t rle_run_bytes;         /* --rle: bytes per run header     */
        uint64_t rle_pixel_bytes;       /* --rle: bytes per pixel of a run */
        uint64_t screen_triangle_bytes; /* hybrid: a triangle sent   */
    } pix;

    struct { /* [costs] node compute, by key      */
        int count;
        machine_cost at[MACHINE_MAX_COSTS];
        char origin[MACHINE_ORIGIN_MAX]; /* "FILE:LINE" of the section  */
    } costs;
} machine_config;

/* Read a machine file into *cfg. Returns 0, or -1 with "FILE:LINE: [section]
 * key: what was expected" in err (unknown, missing, duplicate or bad keys,
 * partition shapes that do not multiply to P or do not fit the mesh). */
int machine_config_load(const char *path, machine_config *cfg, char *err, size_t errlen);

/* The same, from a string; `name` stands for the file in messages. */
int machine_config_parse(const char *text, const char *name, machine_config *cfg, char *err,
                         size_t errlen);

/* Set the key `name` ("section.key", e.g. "nx.send_overhead_cycles") of a
 * loaded machine to `value`, checked exactly as a line of the file is
 * (the same parsing, limits and relations between keys), for settings
 * that come from elsewhere (a command line, a sweep, a band); messages
 * begin with `source`. The setting is recorded in the machine's name
 * ("Intel Touchstone Delta [nx.probe_cycles=200]"), so that every result
 * says what it ran on. Returns 0, or -1 with the message in err and cfg
 * unchanged. [partitions] entries are not set this way. */
int machine_config_set(machine_config *cfg, const char *name, const char *value, const char *source,
                       char *err, size_t errlen);

/* machine_config_set from "SECTION.KEY=VALUE" (a --set argument):
 * 0, or -1 with the message in err (no '=' or an empty key, and what
 * machine_config_set says). */
int machine_config_set_kv(machine_config *cfg, const char *kv, const char *source, char *err,
                          size_t errlen);

/* Load the machine file a command should use: `path` when given, else
 * $DELTASIM_MACHINE when set, else machine/delta.ini next to the running
 * executable, else ../share/deltasim/machine/delta.ini from it (the
 * installed layout), else machine/delta.ini under the current directory. Returns
 * 0, or -1 with a message in err (FILE:LINE for a bad file). */
int machine_config_find(const char *path, machine_config *cfg, char *err, size_t errlen);

/* The [costs] entry `key`, or NULL. */
const machine_cost *machine_cost_find(const machine_config *cfg, const char *key);

/* A key a node program prices one of its counted operations with. */
typedef struct machine_cost_use {
    const char *key; /* "pixel_merge_cycles"           */
    bool zero_ok;    /* 0 is a meaningful cost         */
} machine_cost_use;

/* Check cfg's [costs] against the n keys a program uses: every one given,
 * no other, none 0 unless zero_ok. 0, or -1 with "ORIGIN: [costs] KEY:
 * unknown key" (or "missing key", "must be positive, got '0'") in err,
 * ORIGIN being the file and line of the entry (of the section for a
 * missing key) or the source of the setting that made it. */
int machine_config_check_costs(const machine_config *cfg, const machine_cost_use *use, size_t n,
                               char *err, size_t errlen);

/* The value a `_cycles` key sets: an [nx] key, or a [costs] entry by its
 * key; NULL for another name. Calibration writes fitted costs here. */
machine_mcycles *machine_cycles_field(machine_config *cfg, const char *key);

/* CPU time of `mc` thousandths of a cycle, in picoseconds, rounded half
 * up: ps = floor((mc * 10^12 + D/2) / D) with D = 1000 * clock_hz, exact
 * integer arithmetic (40 MHz: 25,000 ps a cycle, no rounding ever). */
sim_time machine_mcycles_to_ps(const machine_config *cfg, uint64_t mc);
/* The same for whole cycles. */
sim_time machine_cycles_to_ps(const machine_config *cfg, uint64_t cycles);

/* Time to stream `bytes` at `bandwidth` bytes/s, rounded up to the next
 * picosecond: ceil(bytes * 10^12 / bandwidth). */
sim_time machine_stream_ps(uint64_t bytes, uint64_t bandwidth);

/* The default shape for P processors from [partitions]; false when the file
 * names none. */
bool machine_default_shape(const machine_config *cfg, int procs, int *rows, int *cols);

/* Parse "RxC" (R rows of C nodes). Returns 0, or -1 when it is not two
 * positive integers separated by 'x'. */
int machine_parse_shape(const char *text, int *rows, int *cols);

/* Choose the partition for P processors: the explicit shape `mesh` ("RxC",
 * may be NULL for the default), checked to multiply to P and fit the mesh.
 * Returns 0, or -1 with a message in err, or MACHINE_NO_DEFAULT_SHAPE
 * when mesh is NULL and [partitions] names no shape for P (a caller that
 * takes a shape can say how to give one). */
#define MACHINE_NO_DEFAULT_SHAPE (-2)
int machine_choose_shape(const machine_config *cfg, int procs, const char *mesh, int *rows,
                         int *cols, char *err, size_t errlen);

#endif
