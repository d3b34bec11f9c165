/* experiments.h: what deltasim runs on its simulated machine, beyond one
 * frame (docs/reproduction.md, docs/design.md).
 *
 * Independent frames ("cells") run by a pool of worker processes; sweeps
 * over schemes, processor counts and one machine number; the paper's
 * Table 2 beside its rates and memory limits; the fit of the free node
 * costs to it, and the leave-one-scene-out check; the bands the machine
 * file's unknowns give each cell; the paper's figures; the network's own
 * figures (ping-pong, exchange); and the preparation of a run's host
 * memory. The layer above compose/ and observers/; the program (cli/)
 * parses arguments, calls one of these and prints.
 *
 * Every cell is a pure function of its inputs, so results land in the
 * cell's own slot whatever order the workers finish in. Output files are
 * written as io/outfile.h says.
 */
#ifndef EXPERIMENTS_EXPERIMENTS_H
#define EXPERIMENTS_EXPERIMENTS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "compose/compose.h"
#include "machine/config.h"
#include "scenes/scene.h"
#include "sim/sim.h"

/* ============================================================ cells */

/* What one cell gives back: its result, as a worker sends it. */
typedef struct exp_result {
    int status;     /* 0 ok, else a COMP_* failure             */
    int rows, cols; /* the partition it ran on                 */
    bool fits;
    size_t ntris;
    sim_time frame_ps, render_ps, compose_ps, idle_ps;
    sim_time render_max_ps, compose_max_ps;
    uint64_t messages, bytes, events;
    char note[256]; /* does-not-fit sentence or error          */
} exp_result;

typedef struct exp_cell {
    /* inputs */
    const scene *s;
    const char *scene_name; /* as the command line spells it          */
    const char *scheme;
    const char *label;     /* as printed ("bswap+rle"); NULL: scheme  */
    int procs, rows, cols; /* rows/cols 0: the machine's default      */
    int deal;
    int width, height;        /* image size; 0, 0: the scene's view      */
    comp_options opt;         /* scheme parameters; zero: defaults       */
    const machine_config *mc; /* NULL: the machine the run is given      */
    bool auto_pick;           /* scheme chosen by the model (auto)       */
    double model_frame_s;     /* then: the model's frame                 */
    /* output */
    exp_result r;
} exp_cell;

/* Run every cell on machine mc (or the cell's own) with up to `jobs`
 * worker processes (1: in this process). `label` (may be NULL) names the
 * run in progress lines on stderr; quiet suppresses them. Returns 0 when
 * every cell ran (a cell that does not fit has run), -1 when any failed
 * (its note says why) or the pool could not start (every worker started
 * is waited for, every pipe closed). */
int exp_run_cells(exp_cell *cells, int n, const machine_config *mc, int jobs, const char *label,
                  bool quiet);
/* A cell's name in outputs: its label, else its scheme. */
static inline const char *exp_cell_name(const exp_cell *c) {
    return c->label ? c->label : c->scheme;
}
/* A sweep's scheme item: NAME, or NAME+rle for NAME with --rle (set in
 * *opt). Returns the registered name (NULL: none), so that one sweep
 * holds a scheme with and without compressed pixels. */
const char *exp_scheme_variant(const char *item, comp_options *opt);
/* Triangles per second of a cell that ran and fits (0 otherwise). */
double exp_cell_rate(const exp_cell *c);
/* Simulated picoseconds as seconds, the one conversion every output uses. */
static inline double exp_seconds(int64_t ps) { return (double)ps / 1e12; }

/* ============================================================ scenes */

/* A scene's statistics (triangles, bytes, bounds, lights, materials,
 * two-sided triangles, view, dealing) as one JSON object or a few lines
 * of text. */
void exp_scene_print_json(FILE *f, const scene *s, int deal);
void exp_scene_print_text(FILE *f, const scene *s, int deal);

/* ============================================================ sweeps */

#define EXP_SWEEP_MAX_LIST 64

/* A grid: schemes x processor counts x values of one machine key (none:
 * the machine as given). */
typedef struct exp_sweep_spec {
    const scene *s;
    int deal, width, height;
    comp_options opt;
    const char *schemes[EXP_SWEEP_MAX_LIST];
    int nschemes;
    int procs[EXP_SWEEP_MAX_LIST];
    int nprocs;
    const char *set_key; /* SECTION.KEY swept, or NULL              */
    const char *set_values[EXP_SWEEP_MAX_LIST];
    int nvalues;
    char text[3][4096]; /* the lists' text the items point into    */
} exp_sweep_spec;

typedef struct exp_sweep {
    exp_sweep_spec spec;
    bool has_auto;       /* a scheme "auto": the model's choice per cell */
    char unknown[256];   /* then: registered schemes the model does not know */
    machine_config *mcs; /* one per value (or one)                  */
    exp_cell *cells;     /* value, then scheme, then procs          */
    int ncells;
} exp_sweep;

/* The lists of the command line into spec: --schemes a,b and --procs
 * P1,P2 (whole numbers from 1 to MACHINE_MAX_NODES), and --set-sweep
 * KEY=V1,V2 (NULL: none), copied into the spec's own text. Returns 0, or
 * -1 with "sweep: OPTION 'TEXT': why" in err. */
int exp_sweep_lists(exp_sweep_spec *spec, const char *schemes, const char *procs,
                    const char *set_sweep, char *err, size_t errlen);
/* Check every cell of the grid against machine mc (shapes, schemes, each
 * value as `--set-sweep` would set it) before anything runs. The scheme
 * "auto" stands for the scheme the performance model predicts fastest for
 * each processor count and value (experiments/model.h): the cell runs
 * that scheme and keeps the model's frame; the outputs name it "auto"
 * with two more columns, chosen and model_frame_s. Returns 0,
 * or -1 with a message in err (nothing kept). */
int exp_sweep_build(exp_sweep *sw, const exp_sweep_spec *spec, const machine_config *mc, char *err,
                    size_t errlen);
/* Run the grid; 0, or -1 with every failed cell named in err (the
 * others have their results all the same). */
int exp_sweep_run(exp_sweep *sw, int jobs, char *err, size_t errlen);
/* A table for the terminal, or the CSV: Table 2's columns as `table2
 * --csv` writes them (scene, scheme, procs, tri_per_s, frame_s, render_s,
 * compose_s, fits as yes/no, or "failed" for a cell that failed; no rate
 * or times where it does not fit), then the machine with its overrides,
 * the swept key's value when there is one, mesh, idle_s, messages,
 * bytes; numbers in the shortest form that reads back exactly. */
void exp_sweep_print_text(const exp_sweep *sw, FILE *f);
void exp_sweep_print_csv(const exp_sweep *sw, FILE *f);
/* The CSV's header line, and the line of cell i (from 0): the CSV is the
 * header and every cell's line in order. */
void exp_sweep_print_csv_header(const exp_sweep *sw, FILE *f);
void exp_sweep_print_csv_row(const exp_sweep *sw, int i, FILE *f);
/* The host memory `jobs` workers need at once: as many of the largest
 * frames as there are workers (exp_run_host_bytes). */
uint64_t exp_sweep_host_bytes(const exp_sweep *sw, int jobs);
void exp_sweep_free(exp_sweep *sw);

/* ================================================ sweeps spread out */

/* A sweep run a cell at a time by other processes, on this host or many
 * (docs/sweeps.md): a plan of one shell command per cell for GNU
 * parallel, a Slurm job-array script, the run of one cell into its own
 * result file, and the merge of those files into the sweep's CSV.
 *
 * A cell's command repeats the sweep's command line in one canonical
 * form: the program, the scene and the machine file by absolute path,
 * every option that changes a result, then --outdir and --cell N. Cells
 * are numbered from 1 in the sweep's order; cell N writes
 * DIR/cell-NNNNNN.csv (docs/outputs.md): a first line naming the cell,
 * the sweep's fingerprint (FNV-1a of the canonical command line and of
 * the machine and scene files' bytes) and its state, then the CSV header
 * and the cell's line of `sweep --csv`. */
typedef struct exp_sweep_dist {
    const scene_options *so; /* the scene as given, and its options   */
    const char *const *sets; /* --set KEY=VALUE, in order             */
    int nsets;
    uint64_t max_host_bytes;  /* --max-host-memory; 0: not given       */
    const char *outdir;       /* --outdir; NULL: the current directory */
    const char *plan, *slurm; /* files to write, or NULL               */
    int cell;                 /* --cell N (from 1); 0: none            */
    const char *csv;          /* --csv F of a sweep run here, or NULL  */
} exp_sweep_dist;

/* The file name of cell n's result, "cell-NNNNNN.csv". */
#define EXP_CELL_FILE_FORMAT "cell-%06d.csv"

/* What d asks of the sweep: write the plan and/or the Slurm script, or
 * run one cell (exp_sweep_write_plans, exp_sweep_cell). Returns 1 when it
 * asks for none of them (the sweep runs here), else as those do, with -1
 * also for options that do not go together (--outdir alone; --csv, or
 * --cell with --plan or --slurm). */
int exp_sweep_spread(exp_sweep *sw, const exp_sweep_dist *d, char *err, size_t errlen);
/* Write d->plan (one command per cell, line N for cell N) and/or
 * d->slurm (a job-array script, task N running cell N), creating
 * d->outdir when it is missing. Returns 0, -1 with the reason in err for
 * bad input (an outdir that cannot be made, a word that no shell line can
 * hold), or -2 with it when a file cannot be written. */
int exp_sweep_write_plans(const exp_sweep *sw, const exp_sweep_dist *d, char *err, size_t errlen);
/* Run cell d->cell alone into its result file under d->outdir, unless
 * that file holds it done already (then said on stderr, and skipped).
 * Returns 0 (done, or done already), -1 with the reason in err for bad
 * input (no such cell; the file holds another sweep's), or -2 with the
 * reason in err when the cell failed (its file says so) or could not be
 * written. */
int exp_sweep_cell(exp_sweep *sw, const exp_sweep_dist *d, char *err, size_t errlen);

/* The result files of one sweep, read back. */
typedef struct exp_merge {
    int ncells;
    char *header; /* the CSV header line, with its newline    */
    char **row;   /* cell n's line at row[n - 1], or NULL     */
    bool *failed; /* the cell ran and failed                  */
    int missing, nfailed;
} exp_merge;

/* Read every cell-NNNNNN.csv of dir (other names are left alone). Returns
 * 0 when every cell of the sweep is there and done; -1 with the reason in
 * err when dir cannot be read, holds no cell, a file is not a cell's or
 * two are of different sweeps; -2 with every missing and failed cell
 * named in err (the merge still holds what was found). */
int exp_merge_read(exp_merge *m, const char *dir, char *err, size_t errlen);
/* The CSV `sweep --csv` writes: the header, then every cell's line in
 * order (all must be there: m->missing == 0). */
void exp_merge_print(FILE *f, void *m);
void exp_merge_free(exp_merge *m);

/* ============================================================ the paper */

/* Lee (1995), Table 2: rendering rates (triangles per second) on the
 * Intel Touchstone Delta for DPFL and DPFSL at 8 to 512 nodes, for the
 * Teapot and the Tree; two Tree cells read "-----": the scene does not
 * fit DPFL at 8 and 16 nodes. The text adds one memory limit: "it needs 8
 * processors to hold both scenes in DPFSL", so the Tree does not fit
 * DPFSL at 4 nodes. The Teapot DPFL cell at 32 nodes reads "4156K": a
 * misprint for 415.6K. */
#define EXP_PAPER_NPROCS 7
extern const int exp_paper_procs[EXP_PAPER_NPROCS]; /* 8, 16, ..., 512 */

typedef enum exp_paper_kind {
    EXP_PAPER_NONE = 0, /* nothing (DPF, DPFS, other scenes, other P)  */
    EXP_PAPER_RATE,     /* a rate                                       */
    EXP_PAPER_NO_FIT    /* the scene does not fit the nodes' memory     */
} exp_paper_kind;

/* What the paper says of scene/scheme at procs nodes; for a rate, the
 * rate goes to *rate (may be NULL). */
exp_paper_kind exp_paper_cell(const char *scene, const char *scheme, int procs, double *rate);
/* The paper's rate, or 0 when it gives none. */
double exp_paper_rate(const char *scene, const char *scheme, int procs);

/* The memory limits the paper states, as (scene, scheme, procs). */
typedef struct exp_paper_limit {
    const char *scene, *scheme;
    int procs;
    const char *source;
} exp_paper_limit;
#define EXP_PAPER_NLIMITS 3
extern const exp_paper_limit exp_paper_limits[EXP_PAPER_NLIMITS];

/* ============================================================ Table 2 */

/* Both scenes, four schemes, 8 to 512 nodes, with the default options of
 * `deltasim run`, and the paper's memory limits run as cells. */
#define EXP_T2_NSCENES  2
#define EXP_T2_NSCHEMES 4
#define EXP_T2_NCELLS   (EXP_T2_NSCENES * EXP_T2_NSCHEMES * EXP_PAPER_NPROCS)

extern const char *const exp_t2_scenes[EXP_T2_NSCENES];   /* teapot, tree */
extern const char *const exp_t2_schemes[EXP_T2_NSCHEMES]; /* dpfl, dpfsl, dpf, dpfs */

/* ---- the bands (one key at a time) */

/* A bands file (machine/bands.ini beside the machine file) gives, for
 * every machine number whose source is unverified or our choice (marked U
 * or C in the machine file), the range it could take: one section per
 * key, named SECTION.KEY, with min and max written as the machine file
 * writes the key. A band run sets each key in turn to each end of its
 * range, every other number as the machine file has it, and reruns the
 * cells: a cell's band is the lowest and highest rate it took (its
 * nominal rate included), its widest key the one whose two ends moved it
 * most; a cell that does not fit has no band, and every cell names the
 * first key whose range flips whether it fits. One key at a time: the
 * band says which unknown matters where, not what all could do at once. */
#define EXP_BANDS_MAX_KEYS 32

typedef struct exp_band_key {
    char name[80];       /* SECTION.KEY */
    char lo[40], hi[40]; /* as the machine file writes the key */
    int line;
} exp_band_key;

typedef struct exp_bands {
    char path[512];
    exp_band_key keys[EXP_BANDS_MAX_KEYS];
    int nkeys;
} exp_bands;

typedef struct exp_cell_band {
    double lo, hi; /* triangles/s; 0, 0: no band                 */
    int widest;    /* index into the keys, -1: nothing moved     */
    int fit_flip;  /* first key that flips the fit, -1: none     */
} exp_cell_band;

/* Read a bands file; each end must be a value the key accepts on mc.
 * Returns 0, or -1 with "FILE:LINE: ..." in err. */
int exp_bands_read(const char *path, const machine_config *mc, exp_bands *b, char *err,
                   size_t errlen);
/* The bands of cells (which have run on mc: their nominal results), with
 * `jobs` workers; progress on stderr unless quiet. 0, or -1 with err. */
int exp_bands_run(const exp_bands *b, const machine_config *mc, const exp_cell *cells, int n,
                  int jobs, bool quiet, exp_cell_band *out, char *err, size_t errlen);

typedef struct exp_t2 {
    scene scenes[EXP_T2_NSCENES];
    bool with_auto; /* exp_t2_add_auto ran: the autos hold results */
    exp_cell autos[EXP_T2_NSCENES * EXP_PAPER_NPROCS];
    char unknown[256];
    exp_cell cells[EXP_T2_NCELLS];
    exp_cell limits[EXP_PAPER_NLIMITS];
    bool banded;
    exp_bands bands;
    exp_cell_band band[EXP_T2_NCELLS];
    const char *machine; /* the machine's name, for the outputs     */
} exp_t2;

/* Build both scenes and run every cell and limit on mc with `jobs`
 * workers (progress on stderr). 0, or -1 with a message in err. */
int exp_t2_run(exp_t2 *t, const machine_config *mc, int jobs, char *err, size_t errlen);
/* After exp_t2_run: the band of every cell of the paper's schemes (DPFL,
 * DPFSL) for the keys of b. 0, or -1 with err. */
int exp_t2_bands(exp_t2 *t, const machine_config *mc, const exp_bands *b, int jobs, char *err,
                 size_t errlen);
void exp_t2_free(exp_t2 *t);
/* After exp_t2_run: per scene and processor count, the scheme the
 * performance model predicts fastest among every registered scheme
 * (experiments/model.h), run; the outputs add an "auto" row (text: the
 * rates, the chosen schemes and the model's rates; CSV: rows of scheme
 * "auto" with the columns chosen and model_frame_s). 0, or -1 with err. */
int exp_t2_add_auto(exp_t2 *t, const machine_config *mc, int jobs, char *err, size_t errlen);
/* The cell of scene si, scheme ki, processor count index pi. */
exp_cell *exp_t2_cell(exp_t2 *t, int si, int ki, int pi);

/* How the run compares with the paper. */
typedef struct exp_t2_summary {
    int n, n_scene[EXP_T2_NSCENES];
    double mean_abs, max_abs;
    double mean_scene[EXP_T2_NSCENES], max_scene[EXP_T2_NSCENES];
    int limits_held;       /* of EXP_PAPER_NLIMITS */
    int rates_not_fitting; /* cells with a paper rate that do not fit */
} exp_t2_summary;
void exp_t2_summarize(exp_t2 *t, exp_t2_summary *s);

/* The table laid out like the paper's (rates in thousands of triangles per
 * second, the paper's value and the error under each row the paper gives,
 * "-" where a configuration does not fit) with the summary, as text or
 * Markdown (with bands, the bands follow); and the CSV of every cell
 * (with bands: tri_per_s_lo, tri_per_s_hi, widest_key, fit_flip_key). */
void exp_t2_print_text(exp_t2 *t, FILE *f);
void exp_t2_print_markdown(exp_t2 *t, FILE *f);
void exp_t2_print_csv(exp_t2 *t, FILE *f);

/* ============================================================ calibration */

/* A fit file (machine/calibrate.ini) names at most EXP_FIT_MAX_KEYS
 * `_cycles` keys of the machine file, each with the bounds an i860 can
 * reach (min, max) and the operation count's estimate (count), and, in
 * [fit], the relative error a rate of Table 2 is taken to have. The fit
 * minimizes, with GSL's trust-region Levenberg-Marquardt,
 *
 *   sum over the rates   (simulated / paper - 1)^2
 *   + sum over the keys  (rate_error * ln(cost / count) / sigma)^2,
 *   sigma = ln(max / min) / 4,
 *
 * a least-squares fit of the rates in which a key the rates cannot pin
 * stays at its count (the bounds are two sigmas either side of a count at
 * their geometric middle). Bounds are kept by fitting u with cost = min +
 * (max - min) (1 + tanh u) / 2; the Jacobian is a forward difference of
 * whole simulated runs. Every fit starts from the counts. */
#define EXP_FIT_MAX_KEYS  8
#define EXP_FIT_MAX_CELLS 32

typedef struct exp_fit_key {
    char key[64];
    double lo, hi, count; /* cycles */
    int line;             /* of its section in the fit file */
} exp_fit_key;

typedef struct exp_fit_spec {
    char path[512];
    exp_fit_key keys[EXP_FIT_MAX_KEYS];
    int nkeys;
    double rate_error; /* [fit] rate_error */
} exp_fit_spec;

/* Read a fit file whose sections name `_cycles` keys of mc. 0, or -1 with
 * "FILE:LINE: ..." in err. */
int exp_fit_read(const char *path, const machine_config *mc, exp_fit_spec *spec, char *err,
                 size_t errlen);

/* The cells of Table 2 the paper gives a rate for, of the scenes added. */
typedef struct exp_fit_cells {
    exp_cell cell[EXP_FIT_MAX_CELLS];
    double paper[EXP_FIT_MAX_CELLS];
    int n;
} exp_fit_cells;
void exp_fit_cells_add(exp_fit_cells *fc, const scene *s, const char *name);
int exp_fit_cells_run(exp_fit_cells *fc, const machine_config *mc, int jobs);
void exp_fit_cells_errors(const exp_fit_cells *fc, double *mean_abs, double *max_abs);
/* "scene scheme procs paper simulated error" rows and the mean and max. */
void exp_fit_cells_print(const exp_fit_cells *fc, FILE *f, const char *indent);

typedef struct exp_fit_outcome {
    double cost[EXP_FIT_MAX_KEYS];   /* to a thousandth of a cycle */
    bool at_bound[EXP_FIT_MAX_KEYS]; /* within 0.5% of min or max   */
    int iterations, runs;
    double objective; /* squared residuals: rates and priors  */
} exp_fit_outcome;

/* Fit the keys of spec to the cells, every other number as in base;
 * progress on stderr with `label`. The cells then hold the fitted run.
 * 0, or -1 with err. */
int exp_fit(const exp_fit_spec *spec, const machine_config *base, exp_fit_cells *fc, int jobs,
            int max_iter, const char *label, exp_fit_outcome *out, char *err, size_t errlen);
/* The fit's objective at the keys as mc holds them, on fc's cells (which
 * then hold mc's runs): what a fit must not exceed to replace them. 0, or
 * -1 when a cell failed or a key is 0. */
int exp_fit_objective(const exp_fit_spec *spec, const machine_config *mc, exp_fit_cells *fc,
                      int jobs, double *objective);
/* base with the fitted costs in place. */
void exp_fit_apply(const exp_fit_spec *spec, const exp_fit_outcome *o, const machine_config *base,
                   machine_config *mc);

/* The calibration: fit on the scenes in use (teapot, tree), print the
 * record (what the fit found, key by key, and every rate) to f, and
 * unless dry, write the values and the record into mc's file (and the
 * values alone into `also`, when not NULL), but only when the fit is at
 * least as good as what the file holds (its objective no higher):
 * otherwise both files are left as they were and stderr says so. 0, or
 * -1 with err. */
int exp_calibrate(const exp_fit_spec *spec, const machine_config *mc, const bool use[2], int jobs,
                  int max_iter, bool dry, const char *also, FILE *f, char *err, size_t errlen);
/* Leave one scene out: fit on each scene alone, print the fit and the
 * error on the other scene to f; writes nothing. 0, or -1 with err. */
int exp_holdout(const exp_fit_spec *spec, const machine_config *mc, int jobs, int max_iter, FILE *f,
                char *err, size_t errlen);

/* ============================================================ figures */

/* The paper's Figures 6 and 8-12 into outdir: Figure 10 (relative speedup
 * S(P) = Pmin T(Pmin) / T(P), Pmin the smallest configuration the scene
 * fits), Figures 11 and 12 (DPFSL's Render and Compose of the slowest
 * node against P) as PNG and SVG with their data (.dat) and gnuplot
 * scripts (.gp), Figures 8/9 (the scenes rendered) and Figure 6 (four
 * nodes' sub-images, observers.h). The numbers come from `table` (a
 * Table 2 CSV) or, when NULL, from a Table 2 run on mc. 0, or -1 with
 * err; -2 when `table` cannot be read or is not Table 2's (err names its
 * file, line and value). */
int exp_figures(const char *outdir, const char *table, const machine_config *mc, int jobs,
                char *err, size_t errlen);

/* ================================================================= plot */

/* What `deltasim plot` draws against the processor count. */
typedef enum exp_plot_y {
    EXP_PLOT_RATE,    /* triangles per second                         */
    EXP_PLOT_SPEEDUP, /* Pmin T(Pmin) / T(P), per series               */
    EXP_PLOT_FRAME,   /* the frame, ms                                 */
    EXP_PLOT_COMPOSE  /* the slowest node's composition, ms            */
} exp_plot_y;

/* "rate", "speedup", "frame" or "compose" into *y; 0, or -1. */
int exp_plot_y_parse(const char *name, exp_plot_y *y);

/* Draw the CSV at csv (`sweep --csv` or `table2 --csv`: one line per
 * scene, scheme and machine with its overrides; cells that do not fit or
 * failed are gaps) as y against P into out (PNG, or SVG when it ends in
 * .svg), its data beside it as F.dat. 0; -2 with err naming the file,
 * line and value when the CSV is not such a file; -1 when gnuplot or a
 * write fails. */
int exp_plot(const char *csv, exp_plot_y y, const char *out, char *err, size_t errlen);

/* ============================================================ the network */

#define EXP_NET_MAX_SIZES 64

/* One-way csend/crecv times (half a round trip) between two nodes `hops`
 * apart in a row, for each message size. 0, or -1 with err. */
int exp_pingpong(const machine_config *mc, int hops, const uint64_t *sizes, int n,
                 sim_time *one_way, char *err, size_t errlen);

/* Every node of each row sends `bytes` to every other node of its row at
 * once (receives posted first, isend, msgdone then msgwait), then the same
 * along the columns. */
typedef struct exp_exchange {
    sim_time span[2]; /* rows, then columns: first start to last end */
    int partners[2];
    char busiest[64]; /* the busiest mesh channel, or "none"     */
    sim_time busiest_ps, contention_ps, end_ps;
    uint64_t events;
} exp_exchange;
int exp_exchange_run(const machine_config *mc, int rows, int cols, uint64_t bytes, exp_exchange *x,
                     char *err, size_t errlen);

/* ============================================================ serial frame */

/* One serial frame of every triangle of s, as `deltasim render` draws it:
 * the frame (free with rast_frame_free), the renderer's counts, the far
 * plane it chose, its active pixels and hash, and the host seconds its
 * clear and draw took. */
typedef struct exp_serial {
    rast_frame frame;
    rast_counts counts;
    double far, host_seconds;
    size_t active;
    uint64_t hash;
} exp_serial;

/* Render s at width x height (0: the view's; one side keeps the aspect
 * ratio). 0; -2 with err for a size or view the renderer refuses; -1 with
 * err out of memory. */
int exp_render(const scene *s, int width, int height, exp_serial *out, char *err, size_t errlen);

/* ============================================================ host memory */

/* Fault in, in one call, the next `bytes` of heap a run is about to
 * allocate (host time only; nothing simulated depends on it; a no-op
 * where unsupported or for less than half a megabyte), and what to ask
 * for: the simulation's records for `procs` nodes, a frame of s at width
 * x height (0: the view's) with the renderer's context. */
void exp_prepare_heap(size_t bytes);
size_t exp_run_heap_bytes(int procs, const scene *s, int width, int height);

/* The host memory a simulated frame of s on `procs` nodes at width x
 * height (0: the view's) needs at the most, its image written out
 * included, and a serial frame (exp_render): an estimate to refuse a
 * frame the host cannot hold before it starts, from the frame's bytes a
 * pixel, the scene's a triangle, the simulation's a node and a message a
 * node may hold at once with `scheme` on rows x cols (0 x 0: the default
 * shape, not chosen yet), with the factors measured in
 * docs/performance.md ("Host memory"). */
uint64_t exp_run_host_bytes(int procs, int rows, int cols, const char *scheme,
                            const comp_options *opt, const scene *s, int width, int height);
uint64_t exp_render_host_bytes(const scene *s, int width, int height);

#endif
