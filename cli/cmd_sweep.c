/* cmd_sweep.c: `deltasim sweep SCENE`: a grid of simulated frames,
 * schemes x processor counts (x the values of one machine key), run by a
 * few worker processes (experiments.h, exp_sweep_build). */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "experiments/experiments.h"
#include "machine/config.h"

/* The CSV, for cli_write. */
static void csv(FILE *f, void *sw) { exp_sweep_print_csv(sw, f); }

/* Run `deltasim sweep`; exit status per cli.h. */
int cmd_sweep(int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    cli_machine_opts mo = {0};
    cli_host_opts ho = {0};
    const char *schemes = NULL, *procs = NULL, *set_sweep = NULL;
    int jobs = 2;
    exp_sweep_dist d = {.so = &so};
    const cli_opt own[] = {
        {"--schemes", "a,b", "the schemes in order (auto: the model's choice; NAME+rle: with --rle)",
         CLI_TEXT, &schemes, 0, 0},
        {"--procs", "P1,P2", "the processor counts", CLI_TEXT, &procs, 0, 0},
        {"--set-sweep", "KEY=V1,V2", "one machine key over values, each set as --set does",
         CLI_TEXT, &set_sweep, 0, 0},
        {"--csv", "F", "the results as CSV (else a table on stdout)", CLI_TEXT, &d.csv, 0, 0},
        {"--jobs", "N", "worker processes (2)", CLI_INT, &jobs, 1, 256},
        {"--plan", "F", "write one shell command per cell to F, for GNU parallel (docs/sweeps.md)",
         CLI_TEXT, &d.plan, 0, 0},
        {"--slurm", "F", "write a Slurm job-array script to F, one task per cell", CLI_TEXT,
         &d.slurm, 0, 0},
        {"--outdir", "D", "where the cells' result files go (the current directory)", CLI_TEXT,
         &d.outdir, 0, 0},
        {"--cell", "N", "run cell N alone into its result file, unless done (a plan line)", CLI_INT,
         &d.cell, 1, 1 << 20},
        CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_opt frame_opts[] = {CLI_FRAME_OPTS(&fo), CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_opt host_opts[] = {CLI_HOST_OPTS(&ho), CLI_END};
    const cli_group groups[] = {{"sweep", own},        {"scene", scene_opts},
                                {"frame", frame_opts}, {"machine", machine_opts},
                                {"host", host_opts},   {NULL, NULL}};
    const cli_spec spec = {"sweep", "SCENE", &so.source,
                           "a grid of frames of SCENE: schemes x processor counts", groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!so.source || !schemes || !procs)
        return cli_usage_error(&spec, "expected a SCENE, --schemes a,b and --procs P1,P2,...");
    static exp_sweep_spec sp;
    static machine_config mc;
    char err[8192];
    if (exp_sweep_lists(&sp, schemes, procs, set_sweep, err, sizeof err))
        return cli_error("%s", err), CLI_USAGE;
    if (cli_comp_options(&fo, &sp.opt) || cli_machine_load(&mo, &mc)) return CLI_USAGE;
    scene s;
    if (cli_scene_load(&so, &s)) return CLI_USAGE;
    sp.s = &s;
    sp.deal = scene_deal_granularity(&so);
    cli_frame_size(&fo, &s, &sp.width, &sp.height);
    d.sets = mo.set.item, d.nsets = mo.set.n, d.max_host_bytes = ho.max_bytes;
    static exp_sweep sw;
    int rc = CLI_OK;
    if (exp_sweep_build(&sw, &sp, &mc, err, sizeof err)) {
        cli_error("sweep: %s", err);
        rc = CLI_USAGE;
    } else if (cli_host_check(&spec, &ho,
                              exp_sweep_host_bytes(&sw, d.cell || d.plan || d.slurm ? 1 : jobs),
                              "the sweep's workers")) {
        rc = CLI_USAGE;
    } else if ((rc = exp_sweep_spread(&sw, &d, err, sizeof err)) != 1) {
        if (rc) cli_error("sweep: %s", err);
        rc = rc == 0 ? CLI_OK : rc == -1 ? CLI_USAGE : CLI_INTERNAL;
    } else {
        rc = CLI_OK;
        /* the finished cells are written whatever became of the others */
        if (exp_sweep_run(&sw, jobs, err, sizeof err)) {
            cli_error("sweep: %s; the others are written, these marked failed", err);
            rc = CLI_INTERNAL;
        }
        if (d.csv) {
            if (cli_write(d.csv, csv, &sw)) rc = CLI_INTERNAL;
        } else {
            exp_sweep_print_text(&sw, stdout);
        }
    }
    exp_sweep_free(&sw);
    scene_free(&s);
    return rc;
}
