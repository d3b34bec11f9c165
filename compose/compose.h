/* compose.h: one simulated frame of sort-last rendering with a named
 * composition scheme (docs/compose.md).
 *
 * comp_run() deals the scene's triangles to the P = rows x cols nodes of a
 * simulated machine, runs the scheme's node program on every node (each
 * node really renders its triangles with render/ and really forwards and
 * Z-merges pixels through machine/'s NX calls), and returns the per-node
 * time breakdown, the message totals and, on request, the composited
 * image gathered from the nodes' regions after the timed frame (on the
 * host, at no simulated cost).
 *
 * Everything a node computes is counted (comp_counts) and charged to its
 * clock from the machine file's [costs] (compose/costs.h).
 */
#ifndef COMPOSE_H
#define COMPOSE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "machine/config.h"
#include "machine/nx.h"
#include "render/rast.h"
#include "scenes/scene.h"
#include "sim/sim.h"

/* The composition's own counts, one row each: the field, the [costs] key
 * that prices one (compose/costs.c), whether that cost may be 0, and what
 * is counted. Adding a counted operation of the composition is one row
 * here and one key in the machine files; one the rasterizer counts is a
 * field of rast_counts and one row of costs.c's table. */
#define COMP_OWN_COUNTS(X)                                                                         \
    X(pix_packed, "pixel_pack_cycles", false,                                                      \
      "records put into a message buffer outside rasterization (frame scans, "                     \
      "re-packing)")                                                                               \
    X(msgs_handled, "message_handle_cycles", false, "messages a composition loop sent or took")    \
    X(polls, "poll_cycles", false, "between-triangle message checks (DPFS)")                       \
    X(tris_walked, "triangle_walk_cycles", true,                                                   \
      "scene triangles the node's triangle loop stepped through, its own and "                     \
      "the others': the whole scene once a frame")                                                 \
    X(rle_runs_encoded, "rle_encode_run_cycles", false, "--rle: runs encoded into messages sent")  \
    X(rle_pix_encoded, "rle_encode_pixel_cycles", false, "--rle: pixels encoded into runs")        \
    X(rle_runs_decoded, "rle_decode_run_cycles", false, "--rle: runs decoded from messages taken") \
    X(rle_pix_decoded, "rle_decode_pixel_cycles", false, "--rle: pixels decoded from runs")        \
    X(tris_sent, "triangle_pack_cycles", false,                                                    \
      "hybrid: screen-space triangles packed into messages")

/* What a node did: the rasterizer's counts plus the composition's own. */
typedef struct comp_counts {
    rast_counts r;
#define COMP_COUNT_FIELD(field, key, zero_ok, what) uint64_t field;
    COMP_OWN_COUNTS(COMP_COUNT_FIELD)
#undef COMP_COUNT_FIELD
} comp_counts;

/* Most rounds a factor vector can have (2^24 nodes at most). */
#define COMP_MAX_FACTORS 24

/* Scheme parameters; 0 means the documented default. */
typedef struct comp_options {
    int buffer_pixels; /* DPFS family: records per A/B buffer (512)     */
    int max_pending;   /* DPFS family: sends in flight before waiting
                          for the oldest (8)                            */
    bool no_run_ahead; /* a check: run without the host-speed machinery
                          (quiet promises, pixel bounds, prefetch); the
                          simulated results are the same                */
    /* radixk: the factor vector, one group size a round (nk of them, their
     * product P); nk = 0: chosen from the mesh shape (comp_factors_default) */
    int k[COMP_MAX_FACTORS];
    int nk;
    bool rle;       /* pixel messages run-length encoded (pixmsg.c)     */
    int hybrid_box; /* hybrid: a triangle whose screen box holds at least
                       this many pixels goes sort-middle (16)        */
} comp_options;

#define COMP_DEFAULT_BUFFER_PIXELS 512
#define COMP_DEFAULT_MAX_PENDING   8
#define COMP_DEFAULT_HYBRID_BOX    16

/* Optional observers of a run (each may be NULL). They see the simulation
 * and never change it: a run with them gives the same simulated results
 * (the engine's event count, a host-side number, may grow: hooks turn the
 * run-ahead off). */
typedef struct comp_observer {
    const sim_hooks *hooks; /* installed on the engine (own ud)        */
    nx_observer messages;   /* machine_set_observer(machine, it, ud)   */
    /* after a frame that ran to completion, before the machine is freed:
     * the network, for its per-channel statistics (net_channel)          */
    void (*network)(void *ud, const net *n);
    void *ud;
} comp_observer;

/* What to run. */
typedef struct comp_config {
    const scene *s;
    const machine_config *mc;
    int rows, cols;     /* the partition (machine_choose_shape)       */
    const char *scheme; /* a registered name (comp_scheme_find)       */
    int deal;           /* dealing granularity g; 0 = default         */
    int width, height;  /* image size; 0, 0 = the scene's view        */
    comp_options opt;
    bool want_image;              /* gather the final image into comp_run's image */
    const comp_observer *observe; /* NULL: none                          */
} comp_config;

/* One node's share of the frame. */
typedef struct comp_node_result {
    sim_time render_ps, compose_ps, idle_ps, finish_ps;
    uint64_t msgs_sent, bytes_sent, msgs_recv, bytes_recv;
    uint64_t mem_peak;
    size_t ntris;
    comp_counts counts;
} comp_node_result;

typedef struct comp_result {
    int procs, rows, cols;
    size_t ntris;
    sim_time frame_ps;                       /* the slowest node's finish time          */
    int slowest;                             /* that node (lowest rank on a tie)        */
    sim_time render_ps, compose_ps, idle_ps; /* the slowest node's      */
    sim_time render_max_ps, compose_max_ps;
    double render_mean_ps, compose_mean_ps;
    uint64_t messages, bytes; /* user messages and simulated bytes sent  */
    uint64_t events;          /* engine events executed                  */
    comp_counts total;        /* summed over the nodes                   */
    bool fits;
    char does_not_fit[256];  /* machine_fit_report's sentence, or ""    */
    comp_node_result *nodes; /* procs entries                           */
} comp_result;

/* Status of comp_run. */
enum { COMP_OK = 0, COMP_BAD_INPUT = -1, COMP_FAILED = -2 };

/* Run one frame. Returns COMP_OK (also when the run does not fit in
 * memory: res->fits tells), COMP_BAD_INPUT with a message in err (unknown
 * scheme, a shape the scheme cannot use, an image too small for the mesh,
 * a bad view), or COMP_FAILED with the engine's report in err (deadlock,
 * abort, out of host memory). With cfg->want_image, *image receives the
 * composited full frame (free it with rast_frame_free). res is filled on
 * COMP_OK only; free it with comp_result_free. */
int comp_run(const comp_config *cfg, comp_result *res, rast_frame *image, char *err, size_t errlen);
void comp_result_free(comp_result *res);

/* Simulated compute of counts c in thousandths of a cycle (costs.c), a
 * cost the machine does not give counting 0. */
uint64_t comp_cost_mcycles(const machine_config *mc, const comp_counts *c);
/* Whether mc prices every counted operation and nothing else (the keys of
 * costs.c's table, machine_config_check_costs): 0, or -1 with a message
 * naming the file and line, or the setting. comp_run checks it too; a
 * command calls it once its machine is loaded and set. */
int comp_check_machine(const machine_config *mc, char *err, size_t errlen);
/* a += b, every count. */
void comp_counts_add(comp_counts *a, const comp_counts *b);

/* Parse a factor vector "4,4,2" (each factor 2 .. 65536, at most
 * COMP_MAX_FACTORS of them) into o->k, o->nk (factors.c). 0, or -1 with a
 * message naming the value. */
int comp_factors_parse(const char *text, comp_options *o, char *err, size_t errlen);
/* The default factors of an R x C mesh (factors.c, docs/compose.md): C's
 * then R's, each split into its prime factors, smallest first, multiplied
 * together while the product stays at most 4. Returns their count. */
int comp_factors_default(int rows, int cols, int *k);

/* The registered schemes (registry.c). */
typedef struct comp_scheme comp_scheme;
const comp_scheme *comp_scheme_find(const char *name);
int comp_scheme_count(void);
const char *comp_scheme_name(int i);
const char *comp_scheme_summary(int i);
/* "dpf, dpfl, ..." into buf. */
void comp_scheme_list(char *buf, size_t len);
/* Whether scheme `name` accepts a rows x cols partition; a reason in err
 * when it does not (or when the name is unknown). */
bool comp_scheme_accepts(const char *name, int rows, int cols, char *err, size_t errlen);
/* The final owner map scheme `name` gives a rows x cols partition of a
 * width x height image, into *out (free with rast_regions_free): for a
 * model of the scheme that needs to know where pixels go. 0, or -1 with a
 * reason (unknown name, an image too small for the mesh, no memory). */
int comp_scheme_final_map(const char *name, int rows, int cols, int width, int height,
                          rast_regions *out, char *err, size_t errlen);

#endif
