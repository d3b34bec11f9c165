/* cmd_run.c: `deltasim run SCENE`: one simulated frame on P nodes with a
 * composition scheme (docs/compose.md), watched on request by the
 * observers (observers.h, docs/tutorial.md) without changing it. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "experiments/experiments.h"
#include "experiments/model.h"
#include "observers/observers.h"
#include "render/image_io.h"

/* The short human summary. */
static void print_text(const scene *s, const machine_config *mc, const char *scheme,
                       const comp_result *r, double wall, const obs_model_note *note) {
    printf("run %s: %zu triangles, %s on %d nodes (%dx%d) of %s\n", s->name, r->ntris, scheme,
           r->procs, r->rows, r->cols, mc->name);
    printf("  frame %.6f s simulated = %.0f triangles/s\n", exp_seconds(r->frame_ps),
           r->frame_ps ? (double)r->ntris / exp_seconds(r->frame_ps) : 0.0);
    printf("  slowest node %d: render %.6f s, compose %.6f s, idle %.6f s\n", r->slowest,
           exp_seconds(r->render_ps), exp_seconds(r->compose_ps), exp_seconds(r->idle_ps));
    printf("  max render %.6f s, max compose %.6f s\n", exp_seconds(r->render_max_ps),
           exp_seconds(r->compose_max_ps));
    printf("  %llu messages, %llu bytes, %llu events; host %.3f s, %.0f MB\n",
           (unsigned long long)r->messages, (unsigned long long)r->bytes,
           (unsigned long long)r->events, wall, cli_peak_rss_mb());
    if (!r->fits) printf("  %s\n", r->does_not_fit);
    if (note) exp_model_print_auto(stdout, scheme, note, exp_seconds(r->frame_ps));
}

/* What one run takes besides its scene and machine. */
typedef struct run_args {
    int procs;
    const char *mesh, *scheme, *exr, *png, *links_metric;
    bool json;
    obs_request rq;
    int trace_max;
    const obs_model_note *note; /* --scheme auto: what the model said */
} run_args;

/* The frame cc, its observers and its outputs; exit status per cli.h. */
static int run(const scene *s, const machine_config *mc, const run_args *a, comp_config cc) {
    obs_run *watch = obs_start(&a->rq, cc.rows, cc.cols);
    if (!watch) return cli_error("run: out of memory for the observers"), CLI_INTERNAL;
    cc.observe = obs_observer(watch);
    comp_result res;
    rast_frame img;
    char err[4400];
    double t0 = cli_host_seconds();
    exp_prepare_heap(exp_run_heap_bytes(cc.rows * cc.cols, s, cc.width, cc.height));
    int rc = comp_run(&cc, &res, &img, err, sizeof err);
    double wall = cli_host_seconds() - t0;
    if (rc != COMP_OK) {
        cli_error("run: %s", err);
        obs_free(watch);
        return rc == COMP_BAD_INPUT ? CLI_USAGE : CLI_INTERNAL;
    }
    char label[256];
    snprintf(label, sizeof label, "%s, %s on %d nodes (%dx%d)", s->name, a->scheme, res.procs,
             res.rows, res.cols);
    int status = CLI_OK;
    if (obs_finish(watch, &cc, &res, &img, label, err, sizeof err) ||
        (a->exr && img_write_exr(a->exr, &img, s->background, err, sizeof err)) ||
        (a->png && img_write_png(a->png, &img, s->background, err, sizeof err))) {
        cli_error("%s", err);
        status = CLI_INTERNAL;
    } else if (a->json) {
        obs_result_json_note(stdout, s, mc, a->scheme, &res, &img, wall, cli_peak_rss_mb(),
                             a->note);
    } else {
        print_text(s, mc, a->scheme, &res, wall, a->note);
    }
    obs_free(watch);
    comp_result_free(&res);
    rast_frame_free(&img);
    return status;
}

/* Run `deltasim run`; exit status per cli.h. */
int cmd_run(int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    cli_machine_opts mo = {0};
    cli_host_opts ho = {0};
    run_args a = {.links_metric = "bytes"};
    char schemes[256], scheme_help[320];
    comp_scheme_list(schemes, sizeof schemes);
    snprintf(scheme_help, sizeof scheme_help, "%s (docs/compose.md)", schemes);
    const cli_opt own[] = {
        {"--procs", "P", "processors (the machine file's shape for P, or --mesh)", CLI_INT,
         &a.procs, 1, 1 << 24},
        {"--mesh", "RxC", "the partition: R rows of C nodes", CLI_TEXT, &a.mesh, 0, 0},
        {"--scheme", "NAME", scheme_help, CLI_TEXT, &a.scheme, 0, 0},
        {"-o", "F.exr", "the composited frame as OpenEXR", CLI_TEXT, &a.exr, 0, 0},
        {"--png", "F.png", "the composited frame as PNG", CLI_TEXT, &a.png, 0, 0},
        {"--json", NULL, "one JSON object instead of text", CLI_FLAG, &a.json, 0, 0},
        CLI_END};
    const cli_opt watch[] = {CLI_OBSERVER_OPTS(&a.rq, &a.trace_max, &a.links_metric), CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_opt frame_opts[] = {CLI_FRAME_OPTS(&fo), CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_opt host_opts[] = {CLI_HOST_OPTS(&ho), CLI_END};
    const cli_group groups[] = {
        {"run", own},          {"observer", watch},       {"scene", scene_opts},
        {"frame", frame_opts}, {"machine", machine_opts}, {"host", host_opts},
        {NULL, NULL}};
    const cli_spec spec = {"run", "SCENE", &so.source,
                           "one frame of SCENE on the simulated machine with a scheme", groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!so.source || !a.procs || !a.scheme)
        return cli_usage_error(&spec, "expected a SCENE, --procs P and --scheme NAME");
    if (obs_links_metric_parse(a.links_metric, &a.rq.links_metric))
        return cli_usage_error(&spec, "--links-metric '%s': expected bytes or busy",
                               a.links_metric);
    a.rq.trace_max = (uint64_t)a.trace_max;
    const char *const out_opt[] = {"-o",      "--png",       "--trace",  "--timeline",
                                   "--links", "--links-csv", "--mosaic", "--report"};
    const char *const out_path[] = {
        a.exr,          a.png,          a.rq.trace_path,  a.rq.timeline_path,
        a.rq.links_png, a.rq.links_csv, a.rq.mosaic_path, a.rq.report_path};
    if (cli_outputs_distinct(&spec, out_opt, out_path, 8)) return CLI_USAGE;
    static machine_config mc;
    char err[4096];
    comp_config cc = {
        .mc = &mc, .scheme = a.scheme, .deal = scene_deal_granularity(&so), .want_image = true};
    if (cli_comp_options(&fo, &cc.opt) || cli_machine_load(&mo, &mc)) return CLI_USAGE;
    int shaped = machine_choose_shape(&mc, a.procs, a.mesh, &cc.rows, &cc.cols, err, sizeof err);
    if (shaped == MACHINE_NO_DEFAULT_SHAPE)
        return cli_usage_error(&spec, "%s (give --mesh RxC)", err);
    bool is_auto = !strcmp(a.scheme, "auto");
    if (shaped || (!is_auto && !comp_scheme_accepts(a.scheme, cc.rows, cc.cols, err, sizeof err)))
        return cli_usage_error(&spec, "%s", err);
    scene s;
    if (cli_scene_load(&so, &s)) return CLI_USAGE;
    cc.s = &s;
    cli_frame_size(&fo, &s, &cc.width, &cc.height);
    obs_model_note note;
    if (is_auto && cli_auto_scheme(&cc, &a.scheme, &note)) return scene_free(&s), CLI_USAGE;
    a.note = is_auto ? &note : NULL;
    uint64_t need =
        exp_run_host_bytes(a.procs, cc.rows, cc.cols, a.scheme, &cc.opt, &s, cc.width, cc.height);
    int rc = cli_host_check(&spec, &ho, need, "the frame") ? CLI_USAGE : run(&s, &mc, &a, cc);
    scene_free(&s);
    return rc;
}
