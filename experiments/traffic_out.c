/* traffic_out.c: what `deltasim net traffic` shows: a table, a CSV row per
 * load (docs/outputs.md) and the latency-load plot (traffic.h).
 */
#include <stdio.h>
#include <string.h>

#include "experiments/traffic.h"
#include "io/csv.h"
#include "io/gnuplot.h"
#include "io/outfile.h"

/* A sentence of what ran, for the table's and the plot's titles. */
static void describe(char *buf, size_t len, const machine_config *mc, const exp_traffic_opts *o) {
    snprintf(buf, len, "%s: %s traffic on %dx%d, %llu-byte packets (%llu flits), %s", mc->name,
             exp_pattern_name(o->pattern), o->rows, o->cols, (unsigned long long)o->bytes,
             (unsigned long long)exp_traffic_packet_flits(mc, o->bytes),
             o->nx ? "through NX" : "at the network interface");
}

/* The table (traffic.h). */
void exp_traffic_print(FILE *f, const machine_config *mc, const exp_traffic_opts *o,
                       const exp_traffic_point *pts, int n) {
    char what[1400];
    describe(what, sizeof what, mc, o);
    sim_time cycle = exp_traffic_cycle_ps(mc);
    fprintf(f, "%s\n", what);
    fprintf(f,
            "cycle %.3f ns (a flit on a channel); channel-load bound %.4f flits/node/cycle; "
            "zero-load latency %.1f cycles at one hop\n",
            (double)cycle / 1e3, exp_traffic_bound(o),
            (double)exp_traffic_zero_load_ps(mc, 1, o->bytes) / (double)cycle);
    fprintf(f, "%8s %9s %9s %10s %9s %9s %7s %9s\n", "load", "offered", "accepted", "mean", "p50",
            "p99", "stable", "events");
    for (int i = 0; i < n; i++)
        fprintf(f, "%8.4f %9.4f %9.4f %10.1f %9.1f %9.1f %7s %9llu\n", pts[i].load, pts[i].offered,
                pts[i].accepted, pts[i].lat_mean, pts[i].lat_p50, pts[i].lat_p99,
                pts[i].stable ? "yes" : "no", (unsigned long long)pts[i].events);
    int k = exp_traffic_knee(pts, n);
    double peak = 0;
    for (int i = 0; i < n; i++)
        if (pts[i].accepted > peak) peak = pts[i].accepted;
    if (k < 0) fprintf(f, "knee: none (the lowest load is not stable)");
    else fprintf(f, "knee: %.4f offered (%.4f accepted)", pts[k].load, pts[k].accepted);
    fprintf(f, "; peak accepted %.4f\n", peak);
}

/* One row per load (traffic.h). */
int exp_traffic_csv(const char *path, const machine_config *mc, const exp_traffic_opts *o,
                    const exp_traffic_point *pts, int n, char *err, size_t errlen) {
    io_out out;
    if (io_out_open(&out, path, err, errlen)) return -1;
    FILE *f = out.f;
    double cycle_s = (double)exp_traffic_cycle_ps(mc) / 1e12;
    fputs("machine,pattern,mesh,bytes,flits,mode,load,offered,accepted,latency_mean,latency_p50,"
          "latency_p99,latency_mean_s,latency_p50_s,latency_p99_s,stable,measured,delivered,"
          "bound,knee,events\n",
          f);
    int k = exp_traffic_knee(pts, n);
    double bound = exp_traffic_bound(o);
    for (int i = 0; i < n; i++) {
        const exp_traffic_point *p = &pts[i];
        io_csv_field(f, mc->name);
        fprintf(f, ",%s,%dx%d,%llu,%llu,%s,", exp_pattern_name(o->pattern), o->rows, o->cols,
                (unsigned long long)o->bytes,
                (unsigned long long)exp_traffic_packet_flits(mc, o->bytes), o->nx ? "nx" : "ni");
        const double v[] = {p->load,
                            p->offered,
                            p->accepted,
                            p->lat_mean,
                            p->lat_p50,
                            p->lat_p99,
                            p->lat_mean * cycle_s,
                            (double)p->p50_ps / 1e12,
                            (double)p->p99_ps / 1e12};
        for (size_t j = 0; j < sizeof v / sizeof *v; j++) {
            if (j) fputc(',', f);
            io_csv_number(f, v[j]);
        }
        fprintf(f, ",%s,%llu,%llu,", p->stable ? "yes" : "no", (unsigned long long)p->measured,
                (unsigned long long)p->delivered);
        io_csv_number(f, bound);
        fprintf(f, ",%s,%llu\n", i == k ? "yes" : "no", (unsigned long long)p->events);
    }
    return io_out_commit(&out, err, errlen);
}

typedef struct plot_args {
    const exp_traffic_point *pts;
    int n;
    double bound;
    bool svg;
} plot_args;

/* The plot's script: mean and p99 latency against offered load, stable
 * points filled, the bound a vertical line. */
static void script(FILE *f, void *arg) {
    const plot_args *a = arg;
    fprintf(f, "set terminal %s size 900,650 font 'sans,11'\n", a->svg ? "svg" : "pngcairo");
    fputs("set output ARG1\nset title ARG2 noenhanced\n", f);
    fputs("set xlabel 'offered load (flits per node per cycle)'\n", f);
    fputs("set ylabel 'latency (cycles)'\nset logscale y\nset grid\nset key top left\n", f);
    double xmax = a->bound;
    for (int i = 0; i < a->n; i++)
        if (a->pts[i].load > xmax) xmax = a->pts[i].load;
    fprintf(f, "set xrange [0:%.17g]\n", xmax * 1.05);
    fputs("$d << EOD\n", f);
    for (int i = 0; i < a->n; i++)
        fprintf(f, "%.17g %.17g %.17g %d\n", a->pts[i].offered,
                a->pts[i].lat_mean > 0 ? a->pts[i].lat_mean : 1,
                a->pts[i].lat_p99 > 0 ? a->pts[i].lat_p99 : 1, a->pts[i].stable ? 7 : 6);
    fputs("EOD\n", f);
    fprintf(f,
            "set arrow from %.17g, graph 0 to %.17g, graph 1 nohead dt 2 lw 2 lc rgb '#D55E00'\n",
            a->bound, a->bound);
    fprintf(f,
            "set label 'channel-load bound %.4f' at %.17g, graph 0.95 right offset -1,0 "
            "tc rgb '#D55E00'\n",
            a->bound, a->bound);
    fputs("plot $d using 1:2:4 with linespoints pt variable lw 2 lc rgb '#0072B2' "
          "title 'mean (filled: stable)', \\\n"
          "     $d using 1:3:4 with linespoints pt variable dt 3 lc rgb '#009E73' "
          "title '99th percentile'\n",
          f);
}

/* The plot (traffic.h). */
int exp_traffic_plot(const char *path, const machine_config *mc, const exp_traffic_opts *o,
                     const exp_traffic_point *pts, int n, char *err, size_t errlen) {
    char what[1400];
    describe(what, sizeof what, mc, o);
    size_t len = strlen(path);
    plot_args a = {pts, n, exp_traffic_bound(o), len >= 4 && !strcmp(path + len - 4, ".svg")};
    const char *texts[1] = {what};
    return io_gnuplot(script, &a, &path, 1, texts, 1, "--png", err, errlen);
}
