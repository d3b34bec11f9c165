/* main.c: deltasim's entry point, a table of subcommands and a dispatch. */
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

static const cli_command commands[] = {
    {"scene",  cmd_scene,  "SCENE [scene options] [--json] [--nff-out F]"},
    {"render", cmd_render, "SCENE [scene options] [--width W --height H] [-o F.exr] [--png F.png] [--json]"},
    {"run",    cmd_run,    "SCENE [scene options] --procs P [--mesh RxC] --scheme NAME [--machine F] [-o F.exr] [--png F.png] [--json]"},
    {"sweep",  cmd_sweep,  "SCENE [scene options] --schemes a,b --procs 8,16,... [--machine F] [--csv F] [--jobs N]"},
    {"calibrate", cmd_calibrate, "[--machine F] [--fit F] [--jobs N] [--max-iter N] [--dry-run]"},
    {"table2", cmd_table2, "[--machine F] [--jobs N] [--csv F] [--md F]"},
    {"figures", cmd_figures, "[--outdir D] [--table F.csv] [--machine F] [--jobs N]"},
    {"net",    cmd_net,    "pingpong [--hops H] [--sizes ...] | exchange --procs P [--mesh RxC]  [--machine F] [--json]"},

};
static const size_t ncommands = sizeof commands / sizeof commands[0];

/* "deltasim: <message>" and a newline on stderr. */
static void verror(const char *fmt, va_list ap) {
    fputs("deltasim: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

/* Print "deltasim: <message>" and a newline to stderr. */
void cli_error(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    verror(fmt, ap);
    va_end(ap);
}

/* An error, then the usage; see cli.h. */
int cli_usage_error(void (*usage)(FILE *f), const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    verror(fmt, ap);
    va_end(ap);
    usage(stderr);
    return CLI_USAGE;
}

/* The machine file, or its error printed; see cli.h. */
int cli_machine_load(const char *path, machine_config *mc) {
    char err[4096];
    if (machine_config_find(path, mc, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

/* Parse a whole number (cli.h). */
int cli_whole(const char *text, long lo, long hi, long *out) {
    if (!text || !*text) return -1;
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (errno || *end || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

/* Parse a whole number of an option (cli.h). */
int cli_parse_int(const char *opt, const char *text, int lo, int hi, int *out) {
    long v;
    if (cli_whole(text, lo, hi, &v)) {
        cli_error("%s '%s': expected a whole number from %d to %d", opt, text, lo, hi);
        return -1;
    }
    *out = (int)v;
    return 0;
}

/* Print the list of subcommands to f. */
static void usage(FILE *f) {
    fputs("usage: deltasim COMMAND [options]\n\ncommands:\n", f);
    for (size_t i = 0; i < ncommands; i++)
        fprintf(f, "  %-9s %s\n", commands[i].name, commands[i].synopsis);
    fprintf(f, "\nscene options: %s\n", cli_scene_usage);
}

/* Find the subcommand named by argv[1] and run it with the rest. */
int main(int argc, char **argv) {
    if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_USAGE : CLI_OK;
    }
    for (size_t i = 0; i < ncommands; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    cli_error("unknown command '%s' (try 'deltasim --help')", argv[1]);
    return CLI_USAGE;
}
