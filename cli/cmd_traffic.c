/* cmd_traffic.c: `deltasim net traffic`: synthetic traffic on the mesh,
 * load by load, with its knee (experiments/traffic.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "experiments/traffic.h"

/* The comma list of loads into v[]; 0, or -1 after a message. */
static int parse_loads(const cli_spec *spec, const char *text, double *v, int *n) {
    char buf[2048];
    const char *items[EXP_MAX_LOADS];
    snprintf(buf, sizeof buf, "%s", text);
    if (cli_split("net traffic", "--load", buf, items, n, EXP_MAX_LOADS)) return -1;
    for (int i = 0; i < *n; i++) {
        char *end;
        v[i] = strtod(items[i], &end);
        if (*end || !(v[i] > 0) || v[i] > 1)
            return cli_usage_error(spec, "--load '%s': expected loads above 0 and at most 1",
                                   items[i]),
                   -1;
    }
    return 0;
}

/* The comma list of hot-spot ranks (each below nodes); 0, or -1. */
static int parse_hotspots(const cli_spec *spec, const char *text, int nodes, exp_traffic_opts *o) {
    char buf[2048];
    const char *items[EXP_MAX_HOTSPOTS];
    snprintf(buf, sizeof buf, "%s", text);
    if (cli_split("net traffic", "--hotspot", buf, items, &o->nhotspots, EXP_MAX_HOTSPOTS))
        return -1;
    for (int i = 0; i < o->nhotspots; i++) {
        long r;
        if (cli_whole(items[i], 0, nodes - 1, &r))
            return cli_usage_error(spec, "--hotspot '%s': expected node ranks 0 to %d", items[i],
                                   nodes - 1),
                   -1;
        o->hotspots[i] = (int)r;
    }
    return 0;
}

/* Run `deltasim net traffic` (argv[0] is "traffic"); exit status per cli.h. */
int cli_net_traffic(int argc, char **argv) {
    const char *pattern = "uniform", *loads = NULL, *mesh = NULL, *csv = NULL, *png = NULL;
    const char *hot = NULL;
    cli_machine_opts mo = {0};
    uint64_t bytes = 16;
    int seed = 1, warmup = 3000, window = 10000, drain = 20000, limit = 0;
    bool nx = false;
    const cli_opt own[] = {
        {"--pattern", "P",
         "uniform, transpose, bitcomp, bitrev, shuffle, neighbor or hotspot (uniform)", CLI_TEXT,
         &pattern, 0, 0},
        {"--load", "L1,L2", "offered loads, flits per node per cycle (required)", CLI_TEXT, &loads,
         0, 0},
        {"--bytes", "B", "payload bytes per packet (16)", CLI_BYTES, &bytes, 0, 1L << 30},
        {"--mesh", "RxC", "the partition (the machine file's whole mesh)", CLI_TEXT, &mesh, 0, 0},
        {"--seed", "S", "the random streams' seed (1)", CLI_INT, &seed, 0, 1 << 30},
        {"--nx", NULL, "send through NX's software (csend, iprobe, crecv)", CLI_FLAG, &nx, 0, 0},
        {"--hotspot", "N1,N2", "hotspot: the hot nodes (the centre node)", CLI_TEXT, &hot, 0, 0},
        {"--warmup", "C", "warm-up cycles (3000)", CLI_INT, &warmup, 0, 1 << 30},
        {"--window", "C", "measurement cycles (10000)", CLI_INT, &window, 1, 1 << 30},
        {"--drain", "C", "cycles the measured packets may take after the window (20000)", CLI_INT,
         &drain, 0, 1 << 30},
        {"--latency-limit", "C",
         "stable below this mean latency in cycles (500; with --nx plus "
         "the software of an idle csend and crecv)",
         CLI_INT, &limit, 1, 1 << 30},
        {"--csv", "F", "one row per load", CLI_TEXT, &csv, 0, 0},
        {"--png", "F", "latency against offered load, with the bound (F.svg: SVG)", CLI_TEXT, &png,
         0, 0},
        CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_group groups[] = {{"traffic", own}, {"machine", machine_opts}, {NULL, NULL}};
    const cli_spec spec = {"net traffic", NULL, NULL,
                           "open-loop synthetic traffic: latency and accepted throughput by "
                           "offered load, and the knee",
                           groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    exp_traffic_opts o = {.bytes = bytes, .seed = (uint64_t)seed, .nx = nx};
    o.warmup = (uint64_t)warmup, o.window = (uint64_t)window, o.drain = (uint64_t)drain;
    o.latency_limit = limit;
    int pat = exp_pattern_find(pattern);
    if (pat < 0) return cli_usage_error(&spec, "--pattern '%s': unknown pattern", pattern);
    o.pattern = (exp_pattern)pat;
    if (!loads) return cli_usage_error(&spec, "--load L1,L2,... is required");
    const char *opts[2] = {"--csv", "--png"}, *paths[2] = {csv, png};
    if (cli_outputs_distinct(&spec, opts, paths, 2)) return CLI_USAGE;
    double load[EXP_MAX_LOADS];
    int n = 0;
    if (parse_loads(&spec, loads, load, &n)) return CLI_USAGE;
    machine_config mc;
    char err[4096];
    if (cli_machine_load(&mo, &mc)) return CLI_USAGE;
    o.rows = mc.mesh.rows, o.cols = mc.mesh.cols;
    if (mesh && (machine_parse_shape(mesh, &o.rows, &o.cols) || o.rows > mc.mesh.rows ||
                 o.cols > mc.mesh.cols))
        return cli_usage_error(&spec, "--mesh '%s': expected RxC within the %dx%d mesh", mesh,
                               mc.mesh.rows, mc.mesh.cols);
    if (hot && (o.pattern != EXP_HOTSPOT || parse_hotspots(&spec, hot, o.rows * o.cols, &o)))
        return o.pattern != EXP_HOTSPOT
                   ? cli_usage_error(&spec, "--hotspot goes with --pattern hotspot")
                   : CLI_USAGE;
    if (exp_pattern_check(o.pattern, o.rows, o.cols, err, sizeof err))
        return cli_usage_error(&spec, "--pattern %s: %s", pattern, err);
    exp_traffic_point pts[EXP_MAX_LOADS];
    for (int i = 0; i < n; i++)
        if (exp_traffic_run(&mc, &o, load[i], &pts[i], err, sizeof err))
            return cli_error("%s", err), CLI_INTERNAL;
    exp_traffic_print(stdout, &mc, &o, pts, n);
    if (csv && exp_traffic_csv(csv, &mc, &o, pts, n, err, sizeof err))
        return cli_error("%s", err), CLI_INTERNAL;
    if (png && exp_traffic_plot(png, &mc, &o, pts, n, err, sizeof err))
        return cli_error("%s", err), CLI_INTERNAL;
    return CLI_OK;
}
