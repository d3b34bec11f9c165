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

/* The lists of the command line into the spec; 0 or -1 after printing. */
static int lists(exp_sweep_spec *sp, char *schemes, char *procs, char *set_sweep) {
    const char *p[EXP_SWEEP_MAX_LIST];
    int np;
    if (cli_split("sweep", "--schemes", schemes, sp->schemes, &sp->nschemes, EXP_SWEEP_MAX_LIST) ||
        cli_split("sweep", "--procs", procs, p, &np, EXP_SWEEP_MAX_LIST))
        return -1;
    for (int i = 0; i < np; i++) {
        long v;
        if (cli_whole(p[i], 1, MACHINE_MAX_NODES, &v)) {
            cli_error("sweep: --procs item '%s': expected a whole number from 1 to %d", p[i],
                      MACHINE_MAX_NODES);
            return -1;
        }
        sp->procs[i] = (int)v;
    }
    sp->nprocs = np;
    if (!set_sweep) return 0;
    char *eq = strchr(set_sweep, '=');
    if (!eq || eq == set_sweep) {
        cli_error("sweep: --set-sweep '%s': expected SECTION.KEY=V1,V2,...", set_sweep);
        return -1;
    }
    *eq = '\0';
    sp->set_key = set_sweep;
    return cli_split("sweep", "--set-sweep", eq + 1, sp->set_values, &sp->nvalues,
                     EXP_SWEEP_MAX_LIST);
}

/* The host memory the workers need at once: as many of the largest
 * frames as there are workers. */
static uint64_t host_bytes(const exp_sweep *sw, int jobs) {
    uint64_t most = 0;
    for (int i = 0; i < sw->ncells; i++) {
        const exp_cell *c = &sw->cells[i];
        uint64_t b = exp_run_host_bytes(c->procs, c->s, c->width, c->height);
        if (b > most) most = b;
    }
    return most * (uint64_t)(jobs < sw->ncells ? jobs : sw->ncells);
}

/* Run `deltasim sweep`; exit status per cli.h. */
int cmd_sweep(int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    cli_machine_opts mo = {0};
    cli_host_opts ho = {0};
    const char *schemes = NULL, *procs = NULL, *set_sweep = NULL, *csv_out = NULL;
    int jobs = 2;
    const cli_opt own[] = {
        {"--schemes", "a,b", "the schemes (auto: the model's choice), in order", CLI_TEXT, &schemes,
         0, 0},
        {"--procs", "P1,P2", "the processor counts", CLI_TEXT, &procs, 0, 0},
        {"--set-sweep", "KEY=V1,V2", "one machine key over values, each set as --set does",
         CLI_TEXT, &set_sweep, 0, 0},
        {"--csv", "F", "the results as CSV (else a table on stdout)", CLI_TEXT, &csv_out, 0, 0},
        {"--jobs", "N", "worker processes (2)", CLI_INT, &jobs, 1, 256},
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
    char sbuf[1024], pbuf[1024], vbuf[4096];
    snprintf(sbuf, sizeof sbuf, "%s", schemes);
    snprintf(pbuf, sizeof pbuf, "%s", procs);
    if (set_sweep) snprintf(vbuf, sizeof vbuf, "%s", set_sweep);
    static exp_sweep_spec sp;
    static machine_config mc;
    if (lists(&sp, sbuf, pbuf, set_sweep ? vbuf : NULL) || cli_machine_load(&mo, &mc))
        return CLI_USAGE;
    scene s;
    if (cli_scene_load(&so, &s)) return CLI_USAGE;
    sp.s = &s;
    sp.deal = scene_deal_granularity(&so);
    sp.opt = cli_comp_options(&fo);
    cli_frame_size(&fo, &s, &sp.width, &sp.height);
    static exp_sweep sw;
    char err[8192];
    int rc = CLI_OK;
    if (exp_sweep_build(&sw, &sp, &mc, err, sizeof err)) {
        cli_error("sweep: %s", err);
        rc = CLI_USAGE;
    } else if (cli_host_check(&spec, &ho, host_bytes(&sw, jobs), "the sweep's workers")) {
        rc = CLI_USAGE;
    } else {
        /* the finished cells are written whatever became of the others */
        if (exp_sweep_run(&sw, jobs, err, sizeof err)) {
            cli_error("sweep: %s; the others are written, these marked failed", err);
            rc = CLI_INTERNAL;
        }
        if (csv_out) {
            if (cli_write(csv_out, csv, &sw)) rc = CLI_INTERNAL;
        } else {
            exp_sweep_print_text(&sw, stdout);
        }
    }
    exp_sweep_free(&sw);
    scene_free(&s);
    return rc;
}
