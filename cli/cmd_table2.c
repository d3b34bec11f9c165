/* cmd_table2.c: `deltasim table2`: the paper's Table 2 from simulated
 * runs, beside the paper's rates and memory limits, and with --bands the
 * range the machine file's unknowns give each cell (experiments.h,
 * exp_t2_run; docs/reproduction.md). */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "experiments/experiments.h"

/* The outputs, for cli_write. */
static void csv(FILE *f, void *t) { exp_t2_print_csv(t, f); }
static void md(FILE *f, void *t) { exp_t2_print_markdown(t, f); }

/* Run `deltasim table2`; exit status per cli.h. */
int cmd_table2(int argc, char **argv) {
    const char *csv_out = NULL, *md_out = NULL, *bands_file = NULL, *scheme = NULL;
    cli_machine_opts mo = {0};
    int jobs = 2;
    bool bands = false;
    const cli_opt own[] = {
        {"--csv", "F", "every cell as CSV", CLI_TEXT, &csv_out, 0, 0},
        {"--md", "F", "the table as Markdown", CLI_TEXT, &md_out, 0, 0},
        {"--bands", NULL,
         "each cell's range when every U or C number of the machine file "
         "moves across its range",
         CLI_FLAG, &bands, 0, 0},
        {"--bands-file", "F", "the ranges (bands.ini beside the machine file)", CLI_TEXT,
         &bands_file, 0, 0},
        {"--jobs", "N", "worker processes (2)", CLI_INT, &jobs, 1, 64},
        {"--scheme", "auto", "add the model's choice of scheme, run", CLI_TEXT, &scheme, 0, 0},
        CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_group groups[] = {{"table2", own}, {"machine", machine_opts}, {NULL, NULL}};
    const cli_spec spec = {"table2", NULL, NULL,
                           "the paper's Table 2, simulated, beside the paper's", groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (scheme && strcmp(scheme, "auto"))
        return cli_usage_error(&spec, "--scheme '%s': only auto (the table's own are fixed)",
                               scheme);
    const char *const out_opt[] = {"--csv", "--md"}, *const out_path[] = {csv_out, md_out};
    if (cli_outputs_distinct(&spec, out_opt, out_path, 2)) return CLI_USAGE;
    static machine_config mc;
    static exp_bands b;
    static exp_t2 t;
    char err[4096], path[sizeof mc.path + 16];
    if (cli_machine_load(&mo, &mc)) return CLI_USAGE;
    if (bands_file || bands) {
        if (!bands_file) {
            snprintf(path, sizeof path, "%s", mc.path);
            char *slash = strrchr(path, '/');
            size_t at = slash ? (size_t)(slash + 1 - path) : 0;
            snprintf(path + at, sizeof path - at, "bands.ini");
        }
        if (exp_bands_read(bands_file ? bands_file : path, &mc, &b, err, sizeof err))
            return cli_error("%s", err), CLI_USAGE;
    }
    int rc = CLI_OK;
    if (exp_t2_run(&t, &mc, jobs, err, sizeof err) ||
        ((bands || bands_file) && exp_t2_bands(&t, &mc, &b, jobs, err, sizeof err)) ||
        (scheme && exp_t2_add_auto(&t, &mc, jobs, err, sizeof err))) {
        cli_error("table2: %s", err);
        rc = CLI_INTERNAL;
    } else {
        exp_t2_print_text(&t, stdout);
        if ((csv_out && cli_write(csv_out, csv, &t)) || (md_out && cli_write(md_out, md, &t)))
            rc = CLI_INTERNAL;
    }
    exp_t2_free(&t);
    return rc;
}
