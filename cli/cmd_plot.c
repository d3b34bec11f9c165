/* cmd_plot.c: `deltasim plot F.csv`: a sweep or Table 2 drawn (experiments.h,
 * exp_plot). */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "experiments/experiments.h"

/* Run `deltasim plot`; exit status per cli.h. */
int cmd_plot(int argc, char **argv) {
    const char *csv = NULL, *y_name = "rate", *out = NULL;
    const cli_opt own[] = {
        {"--y", "Y",
         "rate (triangles/s, the default), speedup (Pmin T(Pmin) / T(P)), frame or compose (ms)",
         CLI_TEXT, &y_name, 0, 0},
        {"-o", "F.png",
         "the picture, PNG or .svg (default: the CSV's name with .png); its data as F.dat",
         CLI_TEXT, &out, 0, 0},
        CLI_END};
    const cli_group groups[] = {{"plot", own}, {NULL, NULL}};
    const cli_spec spec = {"plot", "CSV", &csv,
                           "a sweep or table2 CSV drawn: one line per scene, scheme and machine "
                           "(docs/outputs.md)",
                           groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!csv) return cli_usage_error(&spec, "expected a CSV of `deltasim sweep --csv` or `table2`");
    exp_plot_y y;
    if (exp_plot_y_parse(y_name, &y))
        return cli_usage_error(&spec, "--y '%s': expected rate, speedup, frame or compose", y_name);
    char name[4200];
    if (!out) {
        size_t n = strlen(csv), stem = n >= 4 && !strcmp(csv + n - 4, ".csv") ? n - 4 : n;
        if (stem + 5 > sizeof name) return cli_usage_error(&spec, "a CSV name too long");
        snprintf(name, sizeof name, "%.*s.png", (int)stem, csv);
        out = name;
    }
    const char *const opts[2] = {"CSV", "-o"}, *const paths[2] = {csv, out};
    if (cli_outputs_distinct(&spec, opts, paths, 2)) return CLI_USAGE;
    char err[4400];
    int rc = exp_plot(csv, y, out, err, sizeof err);
    if (rc) {
        cli_error("plot: %s", err);
        return rc == -2 ? CLI_USAGE : CLI_INTERNAL;
    }
    fprintf(stderr, "plot: wrote %s\n", out);
    return CLI_OK;
}
