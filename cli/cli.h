/* cli.h: the deltasim program: one table of subcommands (main.c), one
 * table-driven option parser (options.c), and one thin file per command
 * that parses its options, calls one function of the layers below and
 * prints what it returns.
 *
 * Exit status, everywhere: 0 success (also a run that does not fit in
 * memory: that is a result), 1 internal failure, 2 bad input or
 * arguments. Errors go to stderr, results to stdout.
 */
#ifndef CLI_H
#define CLI_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "compose/compose.h"
#include "machine/config.h"
#include "scenes/scene.h"

enum { CLI_OK = 0, CLI_INTERNAL = 1, CLI_USAGE = 2 };

/* ------------------------------------------------------------ options */

typedef enum cli_kind {
    CLI_FLAG,  /* bool *: present or not                              */
    CLI_TEXT,  /* const char **: the value as given                   */
    CLI_INT,   /* int *: a whole number in [lo, hi]                   */
    CLI_ONOFF, /* int *: "on" 1, "off" 0                              */
    CLI_LIST,  /* cli_list *: repeatable, each value appended         */
    CLI_BYTES, /* uint64_t *: bytes, N or N with K, M, G or T (x 1024) */
    CLI_SPAN   /* sim_time[2]: T0:T1 of simulated time, T0 < T1       */
} cli_kind;

#define CLI_MAX_LIST 64
typedef struct cli_list {
    const char *item[CLI_MAX_LIST];
    int n;
} cli_list;

/* One option: its name ("--procs", "-o"), the value's placeholder for
 * the help ("P"; NULL for a flag), a one-line description, its kind and
 * where it goes. A table of them ends with an entry whose name is NULL. */
typedef struct cli_opt {
    const char *name;
    const char *value;
    const char *help;
    cli_kind kind;
    void *dest;
    long lo, hi;
} cli_opt;
/* clang-format off */
#define CLI_END {.name = NULL}
/* clang-format on */

/* Options under a heading in the help; the command's own first. */
typedef struct cli_group {
    const char *title;
    const cli_opt *opts;
} cli_group;

/* A command's whole command line: its name, the positional word it takes
 * ("SCENE", or NULL for none) and where it goes, a one-line summary, and
 * its option groups (a NULL title ends them). */
typedef struct cli_spec {
    const char *command;
    const char *word_name;
    const char **word;
    const char *summary;
    const cli_group *groups;
} cli_spec;

/* Parse argv[1..] against spec: "--opt value" and "--opt=value"; a flag
 * takes no value; a single-valued option given twice, an unknown option, a
 * missing or bad value, a second positional word are errors, printed once
 * with one wording ("deltasim COMMAND: ..."). -h and --help print the help
 * to stdout. Returns 0 (go on), 1 (help printed: exit 0) or -1 (error
 * printed: exit 2). */
int cli_parse(const cli_spec *spec, int argc, char **argv);
/* The help of a command: usage, summary, then each option with its
 * description, by group. */
void cli_help(const cli_spec *spec, FILE *f);
/* "deltasim COMMAND: message" on stderr and the pointer to the help;
 * returns CLI_USAGE. */
int cli_usage_error(const cli_spec *spec, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* "deltasim: message" on stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* ---- the option groups commands share */

/* The scene options (--size, --board, --ground, --two-sided, --deal). */
/* clang-format off */
#define CLI_SCENE_OPTS(so)                                                                     \
    {"--size", "N", "SPD's size factor (its -s N); defaults: teapot 50, tree 10 (the paper's), " \
     "tetra 9, mount 8, balls 3, gears 8", CLI_INT, &(so)->size, 1, 1000000},                   \
    {"--board", NULL, "add the teapot's checkerboard (not in the paper's 160K triangles)",      \
     CLI_FLAG, &(so)->board, 0, 0},                                                            \
    {"--ground", "on|off", "the tree's ground square (default off: the paper's 426K)",         \
     CLI_ONOFF, &(so)->ground, 0, 0},                                                          \
    {"--two-sided", NULL, "draw and light every material from both sides", CLI_FLAG,           \
     &(so)->two_sided, 0, 0},                                                                  \
    {"--deal", "G", "deal the triangles to the nodes in runs of G (default 1: one by one)",    \
     CLI_INT, &(so)->deal, 1, 1000000000}

/* The machine file and settings over it. */
typedef struct cli_machine_opts {
    const char *path;        /* --machine F; NULL: machine_config_find's      */
    cli_list set;            /* --set KEY=VALUE, in order                     */
} cli_machine_opts;

#define CLI_MACHINE_OPTS(mo)                                                                   \
    {"--machine", "F", "the machine file (default machine/delta.ini beside the program; "      \
     "$DELTASIM_MACHINE)", CLI_TEXT, &(mo)->path, 0, 0},                                       \
    {"--set", "KEY=VALUE", "set SECTION.KEY of the machine file, checked as its line would "   \
     "be (repeatable)", CLI_LIST, &(mo)->set, 0, 0}

/* The frame's image size and the scheme parameters. */
typedef struct cli_frame_opts {
    int width, height;       /* 0: the view's                                 */
    comp_options opt;
    bool no_run_ahead;       /* --no-run-ahead                                */
    const char *k;           /* --k K,K,...: radixk's factors                 */
} cli_frame_opts;

#define CLI_FRAME_OPTS(fo)                                                                     \
    {"--width", "W", "image width (default the view's; one side keeps the aspect)", CLI_INT,   \
     &(fo)->width, 1, RAST_MAX_SIDE},                                                          \
    {"--height", "H", "image height", CLI_INT, &(fo)->height, 1, RAST_MAX_SIDE},              \
    {"--buffer-pixels", "N", "DPFS: pixel records a buffer holds before it is sent (512)",     \
     CLI_INT, &(fo)->opt.buffer_pixels, 1, 1 << 24},                                           \
    {"--max-pending", "N", "DPFS: sends in flight before the oldest is waited for (8)",        \
     CLI_INT, &(fo)->opt.max_pending, 1, 1 << 20},                                             \
    {"--no-run-ahead", NULL, "a check: run without the host-speed machinery (same results, "   \
     "slower)", CLI_FLAG, &(fo)->no_run_ahead, 0, 0},                                          \
    {"--k", "K,K,...", "radixk: each round's group size, their product P (default from the "  \
     "mesh shape)", CLI_TEXT, &(fo)->k, 0, 0},                                                 \
    {"--rle", NULL, "pixel messages run-length encoded along scanlines (every scheme)",       \
     CLI_FLAG, &(fo)->opt.rle, 0, 0},                                                          \
    {"--hybrid-box", "N", "hybrid: triangles whose screen box holds N pixels or more go "     \
     "sort-middle (16)", CLI_INT, &(fo)->opt.hybrid_box, 1, 1 << 30}

/* The observers of a frame (observers.h) into rq, with the trace's cap
 * and the heat map's metric as given (checked after parsing). */
#define CLI_OBSERVER_OPTS(rq, trace_max, metric)                                              \
    {"--trace", "F.json", "a Chrome/Perfetto trace of every node", CLI_TEXT,                 \
     &(rq)->trace_path, 0, 0},                                                                 \
    {"--trace-max", "N", "at most N trace events (2,000,000)", CLI_INT, trace_max, 1, 1 << 30}, \
    {"--trace-window", "T0:T1", "only what overlaps T0..T1 of simulated time (ms, or s/us/ns/ps)", \
     CLI_SPAN, (rq)->trace_window, 0, 0},                                                      \
    {"--timeline", "F.png", "a row per node, time across", CLI_TEXT, &(rq)->timeline_path, 0, \
     0},                                                                                       \
    {"--timeline-window", "T0:T1", "the timeline of T0..T1 only (ms, or s/us/ns/ps)", CLI_SPAN, \
     (rq)->timeline_window, 0, 0},                                                             \
    {"--links", "F.png", "a heat map of the mesh's channels", CLI_TEXT, &(rq)->links_png, 0,  \
     0},                                                                                       \
    {"--links-csv", "F.csv", "the channels' loads as a table", CLI_TEXT, &(rq)->links_csv, 0, \
     0},                                                                                       \
    {"--links-metric", "bytes|busy", "what the heat map colours by (bytes)", CLI_TEXT, metric,  \
     0, 0},                                                                                    \
    {"--mosaic", "F.png", "every node's sub-image beside the frame", CLI_TEXT,                \
     &(rq)->mosaic_path, 0, 0},                                                                \
    {"--mosaic-width", "N", "the mosaic's width at most (4096)", CLI_INT, &(rq)->mosaic_width, \
     64, RAST_MAX_SIDE},                                                                       \
    {"--report", "F.html", "one page of the run for any browser, offline: numbers, every node, " \
     "a zoomable timeline, link loads, mosaic", CLI_TEXT, &(rq)->report_path, 0, 0}

/* The host's memory a command may plan to use. */
typedef struct cli_host_opts {
    uint64_t max_bytes;      /* --max-host-memory; 0: CLI_DEFAULT_HOST_BYTES  */
} cli_host_opts;
#define CLI_DEFAULT_HOST_BYTES ((uint64_t)4 << 30)

#define CLI_HOST_OPTS(ho)                                                                      \
    {"--max-host-memory", "BYTES", "refuse a frame estimated to need more host memory "       \
     "(4G; K, M, G, T suffixes)", CLI_BYTES, &(ho)->max_bytes, 0, 0}
/* clang-format on */

/* Whether `need` bytes of host memory (an estimate for `what`) is within
 * the limit; else prints the estimate and how to raise the limit and
 * returns -1. */
int cli_host_check(const cli_spec *spec, const cli_host_opts *ho, uint64_t need, const char *what);

/* Load the machine file, then apply each --set (messages name the file
 * and line, or --set and the value). 0, or -1 after printing. */
int cli_machine_load(const cli_machine_opts *mo, machine_config *mc);
/* Load the scene the options name (source = the positional word). 0, or
 * -1 after printing the loader's message. */
int cli_scene_load(const scene_options *so, scene *s);
/* The image size from the options and the scene's view. */
void cli_frame_size(const cli_frame_opts *fo, const scene *s, int *w, int *h);
/* The scheme options of a frame, --no-run-ahead and --k included, into
 * *o. 0, or -1 after printing (a bad --k). */
int cli_comp_options(const cli_frame_opts *fo, comp_options *o);

/* A comma list of option opt ("8,16,32") split in place into items; 0, or
 * -1 after printing (an empty item, too many). */
int cli_split(const char *cmd, const char *opt, char *text, const char **items, int *n, int max);
/* A whole number in [lo, hi] from text (all of it) into *out; 0 or -1
 * (nothing printed). */
int cli_whole(const char *text, long lo, long hi, long *out);

/* Whether the n outputs a command was given (option names and paths; a
 * NULL path: not given) name n different files: the same name twice, two
 * names of one existing file, or standard output twice ("-",
 * /dev/stdout) is refused (a device such as /dev/null may take any
 * number). 0, or -1 after printing. */
int cli_outputs_distinct(const cli_spec *spec, const char *const *opt, const char *const *path,
                         int n);

/* Write through print(f, arg) into path as an output file; 0, or -1 after
 * printing. */
int cli_write(const char *path, void (*print)(FILE *f, void *arg), void *arg);

/* --scheme auto: the scheme the performance model predicts fastest for
 * cc's scene, size, shape and machine (experiments/model.h) into *scheme
 * and cc->scheme, what the model said into *note (its `unknown` text is
 * static). 0, or -1 after printing. */
struct obs_model_note;
int cli_auto_scheme(comp_config *cc, const char **scheme, struct obs_model_note *note);

/* Host monotonic seconds and peak resident set (host measurements only). */
double cli_host_seconds(void);
double cli_peak_rss_mb(void);

/* ------------------------------------------------------------ commands */

int cmd_scene(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_net(int argc, char **argv);
/* `net traffic`, which cmd_net hands its arguments on to. */
int cli_net_traffic(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_table2(int argc, char **argv);
int cmd_figures(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_model(int argc, char **argv);

#endif
