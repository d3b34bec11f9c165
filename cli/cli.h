/* cli.h: the deltasim program's subcommands and the helpers they share.
 *
 * Each subcommand lives in its own cmd_NAME.c and is registered once in the
 * table in main.c. Exit status, everywhere: 0 success (also a run that does
 * not fit in memory: that is a result), 1 internal failure, 2 bad input or
 * arguments. Errors go to stderr, results to stdout.
 */
#ifndef CLI_H
#define CLI_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "machine/config.h"
#include "scenes/scene.h"

enum { CLI_OK = 0, CLI_INTERNAL = 1, CLI_USAGE = 2 };

typedef struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);   /* argv[0] is the command name */
    const char *synopsis;
} cli_command;

/* Simulated picoseconds as seconds, the one conversion every output uses
 * (so that `run --json`, `sweep` and `table2` print the same bits). */
static inline double cli_seconds(int64_t ps) { return (double)ps / 1e12; }

/* Print "deltasim: <message>" to stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* cli_error, then the command's usage on stderr; returns CLI_USAGE. */
int cli_usage_error(void (*usage)(FILE *f), const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* A whole decimal number in [lo, hi] from text (all of it) into *out;
 * 0, or -1 (nothing printed) when it is not one. */
int cli_whole(const char *text, long lo, long hi, long *out);
/* The same for option `opt`, into an int: -1 after printing "OPT 'TEXT':
 * expected a whole number from LO to HI". */
int cli_parse_int(const char *opt, const char *text, int lo, int hi, int *out);

/* One option of a command that takes named options only: a flag (sets
 * *flag), a text (*text = the next word) or a whole number from lo to hi
 * (*num). A table of them ends with a NULL name. */
typedef struct cli_opt {
    const char *name;
    bool *flag;
    const char **text;
    int *num;
    int lo, hi;
} cli_opt;
/* Parse argv[1..] against opts for command `cmd`: 0 when all were
 * options, 1 after printing the usage to stdout for -h/--help, -1 after
 * printing what is wrong (an unknown option, a missing or bad value) and
 * the usage to stderr. */
int cli_options(const char *cmd, int argc, char **argv, const cli_opt *opts,
                void (*usage)(FILE *f));

/* Load the machine file a command should use (machine_config_find's
 * search); on failure print its message (file, line and value) and return
 * -1. */
int cli_machine_load(const char *path, machine_config *mc);

/* Scene options (--size, --board, --ground, --two-sided, --deal), the same
 * on every command that takes a scene. Looks at argv[*i]: returns 1 and
 * advances *i past the option and its value when it is one, 0 when it is
 * not a scene option, -1 after printing an error for a bad value. */
int cli_scene_option(scene_options *o, int argc, char **argv, int *i);
extern const char cli_scene_usage[];
/* A word of `cmd`'s command line that is none of its options: the SCENE
 * (stored in o->source), or an error printed for an unknown option or a
 * second scene. Returns 0, or -1 after the message. */
int cli_scene_word(scene_options *o, const char *cmd, const char *word);
/* Load the scene the options name into s; on failure print the loader's
 * message (file, line and value) and return -1. */
int cli_scene_load(const scene_options *o, scene *s);
/* For a command whose only word is the SCENE: an error and the usage when
 * there is none, else cli_scene_load. Returns CLI_OK or CLI_USAGE. */
int cli_scene_required(const scene_options *o, const char *cmd, void (*usage)(FILE *f),
                       scene *s);

/* The subcommands. */
int cmd_scene(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_net(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_table2(int argc, char **argv);
int cmd_figures(int argc, char **argv);

#endif
