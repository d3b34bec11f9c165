/* cmd_merge.c: `deltasim merge DIR`: the result files of a spread-out
 * sweep's cells assembled into the CSV `sweep --csv` writes
 * (experiments.h, exp_merge_read; docs/sweeps.md). */
#include "cli/cli.h"
#include "experiments/experiments.h"

/* Run `deltasim merge`; exit status per cli.h, and 1 when a cell is
 * missing (nothing written) or failed (written, as sweep writes it). */
int cmd_merge(int argc, char **argv) {
    const char *dir = NULL, *csv = "-";
    const cli_opt own[] = {
        {"--csv", "F", "write the CSV to F (else to stdout)", CLI_TEXT, &csv, 0, 0}, CLI_END};
    const cli_group groups[] = {{"merge", own}, {NULL, NULL}};
    const cli_spec spec = {
        "merge", "DIR", &dir,
        "the cell files in DIR as the CSV sweep --csv writes, or the cells missing", groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!dir) return cli_usage_error(&spec, "expected a DIR of cell-NNNNNN.csv files");
    exp_merge m;
    char err[8192];
    int rc = exp_merge_read(&m, dir, err, sizeof err);
    if (rc) cli_error("merge: %s", err);
    if ((rc == 0 || (rc == -2 && !m.missing)) && cli_write(csv, exp_merge_print, &m)) rc = -2;
    exp_merge_free(&m);
    return rc == 0 ? CLI_OK : rc == -1 ? CLI_USAGE : CLI_INTERNAL;
}
