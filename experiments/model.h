/* model.h: a closed-form performance model of one frame (docs/model.md).
 *
 * One serial pass over the scene (exp_mstats_measure) records what the
 * rasterizer counts for every triangle drawn alone (vertices, lights,
 * clips, set-ups, spans, fragments) and, for every pixel, how many
 * fragments land on it (its depth complexity). From these and the machine
 * file alone, exp_model_eval gives each scheme's frame as a sum of named
 * terms (render, each composition phase, messages, bytes, node memory)
 * without simulating: the per-node sums of the dealt triangles' counts,
 * the expected active pixels of a group of nodes in any region of the
 * scheme's final map (1 - (1 - g/P)^d summed over its pixels), and the
 * NX and network costs of the messages the scheme's definition sends.
 *
 * The schemes the model knows are one table (model.c, one function per
 * scheme family); exp_model_known says whether a registered scheme is in
 * it, and exp_model_auto picks the fastest of those that accept a shape.
 */
#ifndef EXPERIMENTS_MODEL_H
#define EXPERIMENTS_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "compose/compose.h"
#include "machine/config.h"
#include "observers/observers.h"
#include "scenes/scene.h"

/* What the rasterizer counts for one triangle drawn alone (routed: every
 * fragment appended, none Z-tested). */
typedef struct exp_mtri {
    uint32_t verts, lights, specs, clips, setups, spans, frags;
    uint16_t box;       /* its screen box's pixels (rast_pixel_bounds) */
    uint16_t x0, x1, y; /* its fragments' x range (x1 exclusive), a row */
} exp_mtri;

/* The serial pass's statistics of a scene at one image size. */
typedef struct exp_mstats {
    size_t ntris;
    int width, height;
    exp_mtri *tri;   /* ntris entries                             */
    uint32_t *depth; /* width * height: fragments on each pixel   */
    /* width * height: 1 + the index of a big triangle (one that covers at
     * least EXP_MODEL_BIG_SHARE of the image) with a fragment on the
     * pixel, 0 for none: its node holds the pixel for sure, which the
     * expectation of a random deal does not see */
    uint32_t *big;
    /* width * height: fragments on the pixel whose left neighbour holds a
     * fragment of the same triangle (what --rle's runs follow) */
    uint32_t *adj;
    /* width * height: fragments of the triangles whose screen box holds at
     * least hybrid_box pixels (those the hybrid sends, sort-middle) */
    uint32_t *smid;
    int hybrid_box;
    uint64_t fragments;     /* sum of depth                              */
    uint64_t active;        /* pixels with at least one fragment         */
    uint32_t max_depth;     /* the deepest pixel                         */
    int bx0, by0, bx1, by1; /* bounding box of the active pixels (x1, y1 exclusive) */
} exp_mstats;

/* Measure s at width x height (0, 0: the view's). 0, or -1 with a
 * message in err (bad view, out of memory). */
int exp_mstats_measure(const scene *s, int width, int height, exp_mstats *st, char *err,
                       size_t errlen);
void exp_mstats_free(exp_mstats *st);

#define EXP_MODEL_BIG_SHARE 0.01 /* of the image's pixels (docs/model.md) */

#define EXP_MODEL_MAX_TERMS 24

/* One term of the frame: its name, the state it is booked in (render or
 * compose, as the simulator books it) and its seconds on the critical
 * node. */
typedef struct exp_model_term {
    const char *name;
    const char *state;
    double seconds;
} exp_model_term;

/* The model's frame. */
typedef struct exp_model {
    char scheme[32];
    int procs, rows, cols;
    double frame_s, render_s, compose_s; /* compose_s = frame - render  */
    double messages, bytes;              /* over all nodes              */
    double mem_bytes;                    /* the fullest node's peak     */
    bool fits;
    exp_model_term term[EXP_MODEL_MAX_TERMS];
    int nterms;
} exp_model;

/* exp_model_eval's status besides 0. */
enum { EXP_MODEL_ERROR = -1, EXP_MODEL_UNKNOWN = -2 };

/* Whether the model has terms for scheme `name`. */
bool exp_model_known(const char *name);

/* The model of scheme on a rows x cols partition of machine mc, the
 * triangles dealt in runs of `deal` (0: the default), scheme options opt
 * (0 fields: defaults). 0; EXP_MODEL_UNKNOWN when the model does not
 * know the scheme; EXP_MODEL_ERROR with a message (unknown scheme, a shape
 * it refuses, an image too small). */
int exp_model_eval(const exp_mstats *st, const machine_config *mc, const char *scheme, int rows,
                   int cols, int deal, const comp_options *opt, exp_model *out, char *err,
                   size_t errlen);

/* The registered scheme the model predicts fastest (among those that
 * accept rows x cols and fit in memory; all of them when none fits) into
 * *best. Registered schemes the model does not know are named, comma
 * separated, in `unknown` (empty when none). 0, or -1 with a message
 * when no scheme could be modelled. */
int exp_model_auto(const exp_mstats *st, const machine_config *mc, int rows, int cols, int deal,
                   const comp_options *opt, exp_model *best, char *unknown, size_t unknown_len,
                   char *err, size_t errlen);

/* exp_model_auto after a serial pass of s at width x height: the chosen
 * model into *best and the registry's own spelling of its name (a string
 * that lives as long as the program) into *name. 0, or -1 with err. */
int exp_model_choose(const scene *s, int width, int height, const machine_config *mc, int rows,
                     int cols, int deal, const comp_options *opt, exp_model *best,
                     const char **name, char *unknown, size_t unknown_len, char *err,
                     size_t errlen);

/* The lines of a run whose scheme the model chose: the scheme, the
 * model's frame against the simulated one, the schemes it does not know. */
void exp_model_print_auto(FILE *f, const char *scheme, const obs_model_note *note, double frame_s);

/* Print a model as text (each term) or one JSON object. */
void exp_model_print_text(const exp_model *m, const char *scene_name, const machine_config *mc,
                          FILE *f);
void exp_model_print_json(const exp_model *m, const char *scene_name, const machine_config *mc,
                          FILE *f);

/* The model against the simulator (docs/model.md, "Validation"): the
 * grid's scenes x processor counts 8..512 x the Delta, the Paragon file
 * and a Delta with links 4x slower (the files beside machine_path, or the
 * default's), every registered scheme; quick: a small grid. A line per
 * cell and the summary to out; every cell and scheme as CSV into csv, the
 * figure of the winners into outdir (each may be NULL). 0; -2 bad input
 * (a machine file, a scene); -1 a failure; err says why. */
int exp_model_validate(const char *machine_path, bool quick, int jobs, const char *csv,
                       const char *outdir, FILE *out, char *err, size_t errlen);

/* What `deltasim model` asks for. */
typedef struct exp_model_request {
    const scene_options *so;  /* the scene (the single model)          */
    const char *machine_path; /* --validate: the machines beside it    */
    const char *mesh, *scheme, *csv, *outdir;
    int procs, jobs, width, height;
    bool json, validate, quick;
    comp_options opt;
} exp_model_request;

/* The model of one frame of rq's scene on machine mc, as text or JSON
 * (scheme "auto": the model's choice), or with rq->validate the
 * validation (exp_model_validate). 0; -2 bad input, -1 a failure, with
 * err. */
int exp_model_command(const exp_model_request *rq, const machine_config *mc, FILE *out, char *err,
                      size_t errlen);

#endif
