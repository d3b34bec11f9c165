/* run_common.h: what `deltasim run` and `deltasim sweep` share (and
 * `render` and `scene` the head of the option loop, `render` the image
 * size and host clock): the options of a simulated
 * frame besides the scene's (machine file, image size, scheme parameters),
 * their parsing, and the host measurements. */
#ifndef CLI_RUN_COMMON_H
#define CLI_RUN_COMMON_H

#include <stdbool.h>
#include <stdio.h>

#include "compose/compose.h"
#include "machine/config.h"

typedef struct cli_frame_opts {
    const char *machine;     /* --machine F; NULL: the default file         */
    int width, height;       /* --width W --height H; 0: the view's         */
    comp_options opt;        /* --buffer-pixels N --max-pending N           */
} cli_frame_opts;

extern const char cli_frame_usage[];

/* Recognize one frame option at argv[*i], as cli_scene_option does:
 * 1 (consumed, *i advanced), 0 (not one), -1 (bad value, message printed). */
int cli_frame_option(cli_frame_opts *o, int argc, char **argv, int *i);

/* The head of the option loop of every command that takes a scene: at
 * argv[*i], a scene option, then (fo not NULL) a frame option, then -h /
 * --help (usage printed to stdout). Returns CLI_ARG_TAKEN (go on with the
 * next argument), CLI_ARG_OTHER (the command's own, *i unchanged),
 * CLI_ARG_HELP (exit CLI_OK) or CLI_ARG_BAD (message printed; exit
 * CLI_USAGE). */
enum { CLI_ARG_OTHER = 0, CLI_ARG_TAKEN = 1, CLI_ARG_HELP = 2, CLI_ARG_BAD = -1 };
int cli_scene_command_option(scene_options *so, cli_frame_opts *fo, int argc, char **argv,
                             int *i, void (*usage)(FILE *f));

/* Image size from the options and the scene's view (one side given keeps
 * the aspect ratio). */
void cli_frame_size(const cli_frame_opts *o, const scene *s, int *w, int *h);

/* Fault in, in one call, the next `bytes` of heap a command is about to
 * allocate (host time only; a no-op where unsupported or for less than
 * half a megabyte). What to ask for: the simulation's records for `procs`
 * nodes (none for one), and a frame of s at width x height (0: the
 * view's) with the renderer's context for its triangles (cli/prefault.c). */
void cli_prefault_heap(size_t bytes);
size_t cli_sim_heap_bytes(int procs);
size_t cli_frame_heap_bytes(const scene *s, int width, int height);

/* Host seconds on a monotonic clock and the peak resident set in MB. */
double cli_host_seconds(void);
double cli_peak_rss_mb(void);

#endif
