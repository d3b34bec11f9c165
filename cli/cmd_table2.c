/* cmd_table2.c: `deltasim table2`: the paper's Table 2 from simulated runs.
 *
 *   deltasim table2 [--machine F] [--jobs N] [--csv F] [--md F]
 *
 * Runs both scenes (the paper's sizes, the reproduction's default options)
 * with DPFL and DPFSL, and DPF and DPFS as extra rows, at 8 to 512 nodes,
 * exactly as `deltasim run` with default options would, and prints the
 * table with the paper's Teapot values and the error beside each cell.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/table2.h"

/* Print the usage line to f. */
static void usage(FILE *f) {
    fputs("usage: deltasim table2 [--machine F] [--jobs N] [--csv F] [--md F]\n", f);
}

/* deltasim table2 (see the top of this file). */
int cmd_table2(int argc, char **argv) {
    const char *machine_path = NULL, *csv = NULL, *md = NULL;
    int jobs = 2;
    const cli_opt opts[] = {{"--machine", .text = &machine_path},
                            {"--csv", .text = &csv},
                            {"--md", .text = &md},
                            {"--jobs", .num = &jobs, .lo = 1, .hi = 64},
                            {.name = NULL}};
    int parsed = cli_options("table2", argc, argv, opts, usage);
    if (parsed) return parsed > 0 ? CLI_OK : CLI_USAGE;
    machine_config mc;
    char err[1024];
    if (cli_machine_load(machine_path, &mc)) return CLI_USAGE;
    static t2_run t;
    if (t2_execute(&t, &mc, jobs, err, sizeof err)) {
        cli_error("table2: %s", err);
        return CLI_INTERNAL;
    }
    int rc = CLI_OK;
    t2_print_text(&t, stdout);
    if (csv && t2_write_file(&t, csv, t2_print_csv)) rc = CLI_INTERNAL;
    if (md && t2_write_file(&t, md, t2_print_markdown)) rc = CLI_INTERNAL;
    t2_free(&t);
    return rc;
}
