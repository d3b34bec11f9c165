/* cmd_model.c: `deltasim model`: the performance model of one frame
 * (docs/model.md), or its validation against the simulator (--validate). */
#include "cli/cli.h"
#include "experiments/model.h"

/* Run `deltasim model`; exit status per cli.h. */
int cmd_model(int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    cli_machine_opts mo = {0};
    exp_model_request rq = {.jobs = 1};
    const cli_opt own[] = {
        {"--procs", "P", "processors (the machine file's shape for P, or --mesh)", CLI_INT,
         &rq.procs, 1, 1024},
        {"--mesh", "RxC", "the partition: R rows of C nodes", CLI_TEXT, &rq.mesh, 0, 0},
        {"--scheme", "NAME", "a registered scheme, or auto: the one the model predicts fastest",
         CLI_TEXT, &rq.scheme, 0, 0},
        {"--json", NULL, "one JSON object instead of text", CLI_FLAG, &rq.json, 0, 0},
        {"--validate", NULL, "the model against the simulator over its grid", CLI_FLAG,
         &rq.validate, 0, 0},
        {"--quick", NULL, "--validate on a tiny grid", CLI_FLAG, &rq.quick, 0, 0},
        {"--jobs", "N", "--validate: worker processes", CLI_INT, &rq.jobs, 1, 64},
        {"--csv", "F", "--validate: every cell and scheme as CSV", CLI_TEXT, &rq.csv, 0, 0},
        {"--outdir", "D", "--validate: the winners' figure (gnuplot) into D", CLI_TEXT, &rq.outdir,
         0, 0},
        CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_opt frame_opts[] = {CLI_FRAME_OPTS(&fo), CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_group groups[] = {{"model", own},
                                {"scene", scene_opts},
                                {"frame", frame_opts},
                                {"machine", machine_opts},
                                {NULL, NULL}};
    const cli_spec spec = {"model", "SCENE", &so.source,
                           "the performance model of one frame, or its validation", groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (rq.validate ? so.source || rq.procs || rq.scheme : !so.source || !rq.procs || !rq.scheme)
        return cli_usage_error(&spec, "expected a SCENE, --procs P and --scheme NAME|auto, or "
                                      "--validate alone");
    static machine_config mc;
    if (cli_comp_options(&fo, &rq.opt) || (!rq.validate && cli_machine_load(&mo, &mc)))
        return CLI_USAGE;
    rq.so = &so;
    rq.machine_path = mo.path;
    rq.width = fo.width, rq.height = fo.height;
    char err[4096];
    int rc = exp_model_command(&rq, &mc, stdout, err, sizeof err);
    if (rc) cli_error("model: %s", err);
    return rc == 0 ? CLI_OK : rc == -2 ? CLI_USAGE : CLI_INTERNAL;
}
