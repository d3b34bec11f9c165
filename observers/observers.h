/* observers.h: what watches a simulated frame without changing it, and
 * the files that show it (docs/tutorial.md): a Chrome trace, a timeline
 * picture, the load of every mesh channel (CSV and heat map), and the
 * mosaic of every node's own sub-image (the paper's Figure 6 for any P).
 *
 * The layer above compose/: it attaches to a run through the hooks
 * comp_run offers (comp_observer: the engine's hooks, the machine's message
 * observer, the network at the end) and never changes a simulated number:
 * a run watched gives the same times, counts, messages and image, bit for
 * bit. Only the engine's event count, a host-side number, may grow: while
 * its hooks are installed (a trace or a timeline) the engine sees every
 * process in time order and takes a turn for every poll (sim_run_ahead).
 * Files are output files (io/outfile.h) and pictures are drawn by gnuplot
 * with every name and title passed as data (io/gnuplot.h).
 *
 * Most callers want obs_start / obs_observer / obs_finish: one request,
 * everything it asks for attached and written. The pieces below them are
 * there for other drivers (deltasim figures draws Figure 6 with
 * obs_mosaic_run_write).
 */
#ifndef OBSERVERS_OBSERVERS_H
#define OBSERVERS_OBSERVERS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "compose/compose.h"
#include "machine/net.h"
#include "render/rast.h"
#include "scenes/scene.h"

/* ------------------------------------------------------------ one request */

typedef enum obs_links_metric { OBS_LINKS_BYTES, OBS_LINKS_BUSY } obs_links_metric;

/* What to watch and where to write it; NULL paths: not asked for. */
typedef struct obs_request {
    const char *trace_path;      /* Chrome trace (JSON)                     */
    uint64_t trace_max;          /* event cap; 0: OBS_TRACE_DEFAULT_MAX     */
    sim_time trace_window[2];    /* [from, to) ps of it; to 0: the frame    */
    const char *timeline_path;   /* timeline picture (PNG)                  */
    sim_time timeline_window[2]; /* the same for the timeline             */
    const char *links_png;       /* heat map of the channels (PNG)          */
    const char *links_csv;       /* the channels as a table                 */
    obs_links_metric links_metric;
    const char *mosaic_path; /* every node's sub-image (PNG)            */
    const char *report_path; /* one self-contained HTML page of the run */
    int mosaic_width;        /* 0: OBS_MOSAIC_DEFAULT_WIDTH             */
} obs_request;

typedef struct obs_run obs_run;

/* Prepare what rq asks for a run on rows x cols nodes. Returns the
 * observer set (also when nothing is asked), or NULL out of memory. */
obs_run *obs_start(const obs_request *rq, int rows, int cols);
/* What to put in comp_config.observe: NULL when nothing needs to watch
 * the run as it goes (a mosaic alone is drawn after it). */
const comp_observer *obs_observer(obs_run *o);
/* After the run: write every file asked for. `cfg` is the run's
 * configuration, res its result, img its gathered image (for the
 * mosaic), label names the run in titles ("teapot, dpfsl on 64 nodes
 * (8x8)"). Returns 0, or -1 with the first failure in err. */
int obs_finish(obs_run *o, const comp_config *cfg, const comp_result *res, const rast_frame *img,
               const char *label, char *err, size_t errlen);
void obs_free(obs_run *o);

/* The run's numbers as one JSON object on f: scene, machine, shape and
 * scheme, the frame's times (seconds and picoseconds) and the slowest
 * node's breakdown, the maxima and means, messages, bytes, the summed
 * counts, the memory peak, the image hash, whether it fits; then the host
 * time `wall` and peak memory `rss_mb` (host measurements, never
 * simulated). What `deltasim run --json` prints. */
void obs_result_json(FILE *f, const scene *s, const machine_config *mc, const char *scheme,
                     const comp_result *r, const rast_frame *img, double wall, double rss_mb);
/* What the performance model said of a run whose scheme it chose
 * (--scheme auto): the scheme is the chosen one; the model's frame; the
 * registered schemes it does not know ("" when none). */
typedef struct obs_model_note {
    double model_frame_s;
    const char *unknown;
} obs_model_note;
/* obs_result_json with, when note is not NULL, "auto": true, the model's
 * frame and its relative error against the simulated frame, and the
 * schemes it does not know. */
void obs_result_json_note(FILE *f, const scene *s, const machine_config *mc, const char *scheme,
                          const comp_result *r, const rast_frame *img, double wall, double rss_mb,
                          const obs_model_note *note);

/* ------------------------------------------------------------ trace */

/* The Chrome trace event format (a JSON object with "traceEvents"; opens
 * in Perfetto). One track per node: pid = the node's mesh row ("row r"),
 * tid = its rank ("node N (r,c)"). On it, begin/end slices of the node's
 * states (render, compose, then idle from its finish to the end of the
 * frame), nested in them the NX calls it blocked in (csend, crecv,
 * msgwait, gsync) for as long as it waited, with the reason in args;
 * instants where an iprobe found a message; flow arrows from sender to
 * receiver; on a "network" process a counter of payload bytes in flight.
 * Timestamps are microseconds printed exactly from integer picoseconds.
 *
 * Size cap: at most max_events events are kept, an event being one
 * recorded item (a slice, an instant, a flow, a counter sample; a slice
 * is written as two lines of the file, its begin and end, and the file's
 * "events" metadata counts the lines). Events are kept by
 * category (about 40 bytes each); when they do not all fit, whole
 * categories are left out, in this order: flows, iprobe instants,
 * counters, NX call slices; state slices are kept, and cut at the cap.
 * What was left out is said on stderr. */
#define OBS_TRACE_DEFAULT_MAX 2000000

typedef struct obs_trace obs_trace;

/* A collector for a rows x cols run keeping at most max_events (0: the
 * default). NULL when out of memory. */
obs_trace *obs_trace_new(int rows, int cols, uint64_t max_events);
void obs_trace_free(obs_trace *t);
/* The engine hooks to install for the run (valid while t lives). */
const sim_hooks *obs_trace_hooks(obs_trace *t);
/* The message observer: pass it with ud = t (comp_observer.messages). */
void obs_trace_message(void *t, const nx_event *ev);
/* Write the trace of the finished run res to path (gzip-compressed when
 * it ends in .gz); `label` goes into the metadata ("otherData"). With a
 * window (window[1] > 0), only the slices that overlap [window[0],
 * window[1]) ps, cut to it, and the points and messages inside it.
 * Returns 0, or -1 with a message in err. */
int obs_trace_write(obs_trace *t, const comp_result *res, const char *label,
                    const sim_time window[2], const char *path, char *err, size_t errlen);
/* The timeline picture of the finished run res (PNG): one row per node,
 * time across in 1000 bins, each bin coloured by what the node mostly did
 * (render, compose, idle; NX wait when it waited for at least half the
 * bin), from the state and NX call slices collected (not the ones a cap
 * cut). With a window (window[1] > 0) the bins cover [window[0],
 * window[1]) ps only. 0, or -1 with err. */
int obs_timeline_write(obs_trace *t, const comp_result *res, const char *title,
                       const sim_time window[2], const char *path, char *err, size_t errlen);

/* ------------------------------------------------------------ link loads */

/* The load of every mesh channel after a frame. A channel is one direction
 * of a link between two neighbouring routers (the node ports are left
 * out: a node's injection and ejection channels carry exactly what it
 * sends and receives). Bytes are wire bytes (pixel records plus NX's
 * header per worm); busy is the time a worm held the channel, streaming
 * or blocked.
 *
 * CSV: header `from,to,bytes,busy_s`; from and to are node coordinates
 * "r,c" (quoted); one row per channel of the partition, ordered by the
 * sending node's rank, then east, west, south, north; busy_s exact to the
 * picosecond. Heat map: the R x C nodes as grey squares (row 0 at the
 * top), each channel an arrow beside its link pointing the way the bytes
 * went, coloured by the metric, with a colour scale from the smallest to
 * the largest value. */
typedef struct obs_links {
    int rows, cols;
    net_channel_stats *ch; /* mesh_channels() entries, by channel id */
} obs_links;

/* Copy the channel statistics of network n into l (freed with
 * obs_links_free). Returns 0, or -1 out of memory. */
int obs_links_capture(obs_links *l, const net *n);
void obs_links_free(obs_links *l);
/* "bytes" or "busy" into *m; -1 for anything else. */
int obs_links_metric_parse(const char *s, obs_links_metric *m);
/* Number of channels between neighbours of a rows x cols mesh. */
int obs_links_count(int rows, int cols);
/* The CSV, and the heat map with `title` on top (0, or -1 with err). */
int obs_links_write_csv(const obs_links *l, const char *path, char *err, size_t errlen);
/* The channels as a JSON array of [from, to, wire bytes, busy ps], from
 * and to node ranks, in the CSV's order. */
void obs_links_json(const obs_links *l, FILE *f);
int obs_links_write_png(const obs_links *l, obs_links_metric metric, const char *title,
                        const char *path, char *err, size_t errlen);

/* ------------------------------------------------------------ report */

/* One self-contained HTML page of the finished run (no network needed:
 * inline style and script, the mosaic as a data: URI, a policy that
 * fetches nothing): the run's numbers as `run --json` gives them, every
 * node's breakdown, a zoomable timeline of its states and NX waits, the
 * channels' loads and the mosaic (at most mosaic_width pixels across).
 * t and l are what the run collected. 0, or -1 with err. */
int obs_report_write(obs_trace *t, const obs_links *l, const comp_config *cfg,
                     const comp_result *res, const rast_frame *img, const char *label,
                     int mosaic_width, const char *path, char *err, size_t errlen);

/* ------------------------------------------------------------ mosaic */

/* Every node's own sub-image before composition, tiled as the mesh,
 * beside the composited frame. A node's sub-image is what it rendered
 * from its own triangles, drawn on the host alone into a full frame with
 * the shared rasterizer context: the very frame DPF, DPFL, direct and
 * bswap nodes hold before composing; DPFS-family nodes never hold it
 * whole, but the pixels they produce are these. Layout: a margin, then R
 * rows of C tiles (row 0 on top), then the composited frame as high as
 * the tile grid. Tiles are the frame scaled down (area average) to the
 * largest size at which the picture stays within max_width pixels. */
#define OBS_MOSAIC_DEFAULT_WIDTH 4096

/* The picture's size for a rows x cols mesh of width x height frames
 * within max_width (0: the default): *w, *h and the tile size *tw, *th.
 * Returns 0, or -1 when even 1-pixel tiles do not fit. */
int obs_mosaic_layout(int rows, int cols, int width, int height, int max_width, int *w, int *h,
                      int *tw, int *th);
/* Write the mosaic of scene s (context ctx, at the frame's size) dealt to
 * rows x cols nodes with granularity deal (0: default) beside `final` as
 * an 8-bit PNG. Returns 0, or -1 with err. */
int obs_mosaic_write(const scene *s, const rast_ctx *ctx, int rows, int cols, int deal,
                     const rast_frame *final, int max_width, const char *path, char *err,
                     size_t errlen);
/* Run one frame of s on mc with `scheme` on rows x cols nodes and write
 * its mosaic. 0, or -1 with err. */
int obs_mosaic_run_write(const scene *s, const machine_config *mc, const char *scheme, int rows,
                         int cols, int max_width, const char *path, char *err, size_t errlen);

#endif
