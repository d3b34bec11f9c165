/* main.c: deltasim's entry point, the table of subcommands and `help`. */
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv); /* argv[0] is the command's name */
    const char *summary;
} command;

static const command commands[] = {
    {"scene", cmd_scene, "a scene's statistics, and its NFF"},
    {"render", cmd_render, "one serial frame of a scene to OpenEXR and PNG"},
    {"run", cmd_run, "one frame on the simulated Delta with a composition scheme"},
    {"model", cmd_model, "the performance model of one frame; --validate checks it"},
    {"sweep", cmd_sweep, "a grid of frames: schemes x processor counts x a machine key"},
    {"merge", cmd_merge, "a spread-out sweep's cell files as the sweep's CSV"},
    {"net", cmd_net, "the machine's network and NX figures (pingpong, exchange, traffic)"},
    {"calibrate", cmd_calibrate, "fit the free node costs to Table 2; --holdout checks it"},
    {"table2", cmd_table2, "the paper's Table 2, simulated, beside the paper's"},
    {"figures", cmd_figures, "the paper's Figures 6 and 8-12"},
    {"plot", cmd_plot, "a sweep's or table2's CSV drawn against the processor count"},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

/* The list of commands. */
static void usage(FILE *f) {
    fputs("usage: deltasim COMMAND [options]   (deltasim help COMMAND: its options)\n\n"
          "commands:\n",
          f);
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
}

/* The command named `name`, or NULL. */
static const command *find(const char *name) {
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (!strcmp(name, commands[i].name)) return &commands[i];
    return NULL;
}

/* `deltasim help [COMMAND]`. */
static int help(int argc, char **argv) {
    if (argc < 2) {
        usage(stdout);
        return CLI_OK;
    }
    const command *c = find(argv[1]);
    if (!c) {
        cli_error("help: unknown command '%s' (deltasim help lists them)", argv[1]);
        return CLI_USAGE;
    }
    char *args[3] = {argv[1], "--help", NULL};
    return c->run(2, args);
}

/* Find the subcommand named by argv[1] and run it with the rest. */
static int dispatch(int argc, char **argv) {
    if (argc < 2) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(stdout);
        return CLI_OK;
    }
    if (!strcmp(argv[1], "help")) return help(argc - 1, argv + 1);
    const command *c = find(argv[1]);
    if (c) return c->run(argc - 1, argv + 1);
    cli_error("unknown command '%s' (deltasim help lists them)", argv[1]);
    return CLI_USAGE;
}

/* Run the command, then make sure what it printed reached standard
 * output: a full disk or a closed pipe there is a failure, not a success
 * with the results gone. */
int main(int argc, char **argv) {
    int rc = dispatch(argc, argv);
    errno = 0;
    bool bad = fflush(stdout) != 0 || ferror(stdout);
    int why = errno;
    if (fclose(stdout) != 0 && !bad) {
        bad = true;
        why = errno;
    }
    if (bad) {
        cli_error("standard output: %s", why ? strerror(why) : "write error");
        return rc ? rc : CLI_INTERNAL;
    }
    return rc;
}
