/* cmd_net.c: `deltasim net pingpong|exchange`: the network and NX figures
 * of a machine file (experiments.h, exp_pingpong and exp_exchange_run). */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "experiments/experiments.h"
#include "io/json.h"

static const uint64_t default_sizes[] = {0, 64, 1024, 16384, 131072, 1048576};

/* The one-way times, as JSON or a table. */
static void print_pingpong(const machine_config *mc, int hops, const uint64_t *sizes, int n,
                           const sim_time *t, bool json) {
    if (json) {
        printf("{\"machine\": ");
        io_json_string(stdout, mc->name);
        printf(", \"hops\": %d, \"points\": [", hops);
        for (int s = 0; s < n; s++)
            printf("%s{\"bytes\": %" PRIu64
                   ", \"hops\": %d, \"time_s\": %.17g, \"time_ps\": %" PRId64
                   ", \"bandwidth_Bps\": %.17g}",
                   s ? ", " : "", sizes[s], hops, exp_seconds(t[s]), t[s],
                   t[s] ? (double)sizes[s] / exp_seconds(t[s]) : 0.0);
        printf("]}\n");
        return;
    }
    printf("%s: one-way csend/crecv time over %d hop%s (half a round trip)\n", mc->name, hops,
           hops == 1 ? "" : "s");
    printf("%12s %14s %10s\n", "bytes", "time (us)", "MB/s");
    for (int s = 0; s < n; s++)
        printf("%12" PRIu64 " %14.3f %10.3f\n", sizes[s], (double)t[s] / 1e6,
               t[s] ? (double)sizes[s] / exp_seconds(t[s]) / 1e6 : 0.0);
}

/* The exchange's phases, as JSON or a table. */
static void print_exchange(const machine_config *mc, int rows, int cols, uint64_t bytes,
                           const exp_exchange *x, bool json) {
    static const char *const names[2] = {"rows", "columns"};
    int procs = rows * cols;
    if (json) {
        printf("{\"machine\": ");
        io_json_string(stdout, mc->name);
        printf(", \"procs\": %d, \"rows\": %d, \"cols\": %d, \"bytes\": %" PRIu64 ", \"phases\": [",
               procs, rows, cols, bytes);
    } else {
        printf("%s: %d nodes as %dx%d, %" PRIu64 " bytes to every other node of the row, then "
               "of the column\n%-8s %9s %14s %16s %16s\n",
               mc->name, procs, rows, cols, bytes, "phase", "partners", "time (us)",
               "MB/s per node", "MB/s aggregate");
    }
    for (int p = 0; p < 2; p++) {
        double bw = x->span[p] ? x->partners[p] * (double)bytes / exp_seconds(x->span[p]) : 0;
        if (json)
            printf(
                "%s{\"phase\": \"%s\", \"partners\": %d, \"time_s\": %.17g, \"time_ps\": %" PRId64
                ", \"node_bandwidth_Bps\": %.17g, \"aggregate_bandwidth_Bps\": %.17g}",
                p ? ", " : "", names[p], x->partners[p], exp_seconds(x->span[p]), x->span[p], bw,
                bw * procs);
        else
            printf("%-8s %9d %14.3f %16.3f %16.3f\n", names[p], x->partners[p],
                   (double)x->span[p] / 1e6, bw / 1e6, bw * procs / 1e6);
    }
    if (json)
        printf("], \"busiest_channel\": \"%s\", \"busiest_busy_ps\": %" PRId64
               ", \"contention_ps\": %" PRId64 ", \"end_ps\": %" PRId64 ", \"events\": %" PRIu64
               "}\n",
               x->busiest, x->busiest_ps, x->contention_ps, x->end_ps, x->events);
    else
        printf("busiest mesh channel %s, busy %.3f us; network contention %.3f us in all; %" PRIu64
               " events\n",
               x->busiest, (double)x->busiest_ps / 1e6, (double)x->contention_ps / 1e6, x->events);
}

/* Run `deltasim net`; exit status per cli.h. */
int cmd_net(int argc, char **argv) {
    if (argc > 1 && !strcmp(argv[1], "traffic")) return cli_net_traffic(argc - 1, argv + 1);
    const char *test = NULL, *sizes_text = NULL, *mesh = NULL;
    cli_machine_opts mo = {0};
    int hops = 1, procs = 0, bytes = 32768;
    bool json = false;
    const cli_opt own[] = {
        {"--hops", "H", "pingpong: the two nodes' distance in a row (1)", CLI_INT, &hops, 1,
         1 << 20},
        {"--sizes", "S1,S2", "pingpong: message sizes in bytes (0,64,...,1048576)", CLI_TEXT,
         &sizes_text, 0, 0},
        {"--procs", "P", "exchange: processors", CLI_INT, &procs, 1, 1 << 24},
        {"--mesh", "RxC", "exchange: the partition", CLI_TEXT, &mesh, 0, 0},
        {"--bytes", "N", "exchange: bytes to each partner (32768)", CLI_INT, &bytes, 0, 1 << 30},
        {"--json", NULL, "one JSON object instead of text", CLI_FLAG, &json, 0, 0},
        CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_group groups[] = {{"net", own}, {"machine", machine_opts}, {NULL, NULL}};
    const cli_spec spec = {"net", "pingpong|exchange|traffic", &test,
                           "pingpong: one-way NX time by size; exchange: row then column "
                           "all-to-all",
                           groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    bool ping = test && !strcmp(test, "pingpong"), exch = test && !strcmp(test, "exchange");
    if (!ping && !exch) return cli_usage_error(&spec, "expected pingpong or exchange");
    if (exch && !procs) return cli_usage_error(&spec, "exchange: --procs P is required");
    machine_config mc;
    char err[4096], buf[1024];
    if (cli_machine_load(&mo, &mc)) return CLI_USAGE;
    if (ping) {
        uint64_t sizes[EXP_NET_MAX_SIZES];
        const char *items[EXP_NET_MAX_SIZES];
        int n = (int)(sizeof default_sizes / sizeof *default_sizes);
        memcpy(sizes, default_sizes, sizeof default_sizes);
        if (sizes_text) {
            snprintf(buf, sizeof buf, "%s", sizes_text);
            if (cli_split("net", "--sizes", buf, items, &n, EXP_NET_MAX_SIZES)) return CLI_USAGE;
            for (int i = 0; i < n; i++) {
                long v;
                if (cli_whole(items[i], 0, 1L << 30, &v))
                    return cli_usage_error(&spec,
                                           "--sizes '%s': expected sizes from 0 to %ld "
                                           "bytes",
                                           sizes_text, 1L << 30);
                sizes[i] = (uint64_t)v;
            }
        }
        if (hops > mc.mesh.cols - 1)
            return cli_usage_error(&spec,
                                   "--hops '%d': expected 1 to %d (the mesh has %d "
                                   "columns)",
                                   hops, mc.mesh.cols - 1, mc.mesh.cols);
        sim_time t[EXP_NET_MAX_SIZES];
        if (exp_pingpong(&mc, hops, sizes, n, t, err, sizeof err))
            return cli_error("%s", err), CLI_INTERNAL;
        print_pingpong(&mc, hops, sizes, n, t, json);
        return CLI_OK;
    }
    int rows, cols;
    int shaped = machine_choose_shape(&mc, procs, mesh, &rows, &cols, err, sizeof err);
    if (shaped == MACHINE_NO_DEFAULT_SHAPE)
        return cli_usage_error(&spec, "%s (give --mesh RxC)", err);
    if (shaped) return cli_usage_error(&spec, "%s", err);
    exp_exchange x;
    if (exp_exchange_run(&mc, rows, cols, (uint64_t)bytes, &x, err, sizeof err))
        return cli_error("%s", err), CLI_INTERNAL;
    print_exchange(&mc, rows, cols, (uint64_t)bytes, &x, json);
    return CLI_OK;
}
