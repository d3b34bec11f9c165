/* links.c: per-channel link loads as CSV and as a gnuplot heat map
 * (observers.h). */
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/gnuplot.h"
#include "io/outfile.h"
#include "observers/observers.h"

/* See observers.h. */
int obs_links_capture(obs_links *l, const net *n) {
    const mesh *m = net_mesh(n);
    int nch = mesh_channels(m);
    l->rows = m->rows;
    l->cols = m->cols;
    l->ch = calloc((size_t)nch, sizeof *l->ch);
    if (!l->ch) return -1;
    for (int id = 0; id < nch; id++)
        if (mesh_channel_exists(m, id)) l->ch[id] = *net_channel(n, id);
    return 0;
}

/* Free the statistics of obs_links_capture (l stays safe to free again). */
void obs_links_free(obs_links *l) {
    free(l->ch);
    l->ch = NULL;
}

/* "bytes" or "busy" into *m; -1 for anything else (see observers.h). */
int obs_links_metric_parse(const char *s, obs_links_metric *m) {
    if (!strcmp(s, "bytes")) *m = OBS_LINKS_BYTES;
    else if (!strcmp(s, "busy")) *m = OBS_LINKS_BUSY;
    else return -1;
    return 0;
}

/* Number of channels between neighbours of a rows x cols mesh. */
int obs_links_count(int rows, int cols) { return 2 * rows * (cols - 1) + 2 * cols * (rows - 1); }

/* The mesh ports in the order of the CSV rows. */
static const mesh_port link_ports[4] = {MESH_EAST, MESH_WEST, MESH_SOUTH, MESH_NORTH};

/* Picoseconds as exact seconds ("0.000012345678"). */
static void put_secs(FILE *f, sim_time ps) {
    fprintf(f, "%" PRId64 ".%012" PRId64, ps / SIM_SEC, ps % SIM_SEC);
}

/* See observers.h. */
int obs_links_write_csv(const obs_links *l, const char *path, char *err, size_t errlen) {
    io_out out;
    if (io_out_open(&out, path, err, errlen)) return -1;
    FILE *f = out.f;
    mesh m = {l->rows, l->cols};
    fputs("from,to,bytes,busy_s\n", f);
    for (int r = 0; r < mesh_nodes(&m); r++)
        for (int k = 0; k < 4; k++) {
            int to = mesh_neighbor(&m, r, link_ports[k]);
            if (to < 0) continue;
            const net_channel_stats *c = &l->ch[mesh_channel(r, link_ports[k])];
            fprintf(f, "\"%d,%d\",\"%d,%d\",%" PRIu64 ",", mesh_row(&m, r), mesh_col(&m, r),
                    mesh_row(&m, to), mesh_col(&m, to), c->bytes);
            put_secs(f, c->busy_ps);
            fputc('\n', f);
        }
    return io_out_commit(&out, err, errlen);
}

/* The metric of a channel. */
static double metric_of(const net_channel_stats *c, obs_links_metric metric) {
    return metric == OBS_LINKS_BYTES ? (double)c->bytes : (double)c->busy_ps * 1e-12;
}

/* What the heat map script needs. */
typedef struct heat_args {
    const obs_links *l;
    obs_links_metric metric;
} heat_args;

/* The lowest and highest metric over the channels (0, 0 for none). */
static void metric_range(const obs_links *l, obs_links_metric metric, double *lo, double *hi) {
    mesh m = {l->rows, l->cols};
    bool any = false;
    *lo = *hi = 0;
    for (int r = 0; r < mesh_nodes(&m); r++)
        for (int k = 0; k < 4; k++) {
            if (mesh_neighbor(&m, r, link_ports[k]) < 0) continue;
            double v = metric_of(&l->ch[mesh_channel(r, link_ports[k])], metric);
            if (!any || v < *lo) *lo = v;
            if (!any || v > *hi) *hi = v;
            any = true;
        }
}

/* Write the gnuplot script of the heat map to f: the picture goes to
 * ARG1, the title is ARG2 (gnuplot.h). */
static void script(FILE *f, void *arg) {
    const heat_args *ha = arg;
    const obs_links *l = ha->l;
    obs_links_metric metric = ha->metric;
    mesh m = {l->rows, l->cols};
    double lo, hi;
    metric_range(l, metric, &lo, &hi);
    if (hi <= lo) hi = lo + 1; /* one colour: a scale of width 1 */
    /* pixels per node: big meshes get smaller squares, within 4000 px */
    int cell = 2400 / (m.cols > m.rows ? m.cols : m.rows);
    if (cell > 140) cell = 140;
    if (cell < 48) cell = 48;
    /* the margins, and on the right the colour bar with its labels */
    int w = cell * m.cols + 380, h = cell * m.rows + 140;
    if (w < 760) w = 760;
    if (h < 420) h = 420;
    fprintf(f, "set terminal pngcairo size %d,%d font 'sans,10'\n", w, h);
    fputs("set output ARG1\nset title ARG2 noenhanced\n", f);
    fputs("unset key\nunset border\nunset xtics\nunset ytics\n", f);
    fprintf(f, "set xrange [-0.6:%f]\nset yrange [%f:-0.6]\n", m.cols - 0.4, m.rows - 0.4);
    fputs("set size ratio -1\n", f);
    fputs("set palette defined (0 '#313695', 1 '#4575b4', 2 '#74add1', 3 '#fdae61', "
          "4 '#f46d43', 5 '#a50026')\n",
          f);
    double unit = metric == OBS_LINKS_BYTES ? 1 : 1e3; /* busy time drawn in ms */
    fprintf(f, "set cbrange [%.17g:%.17g]\n", lo * unit, hi * unit);
    /* the bar in the unit the title uses: bytes with SI prefixes, or ms */
    if (metric == OBS_LINKS_BYTES) fputs("set format cb '%.0s %cB'\nset cblabel 'wire bytes'\n", f);
    else fputs("set format cb '%g'\nset cblabel 'busy milliseconds'\n", f);
    fprintf(f, "set rmargin at screen %f\n", 1.0 - 200.0 / w);
    fputs("set colorbox vertical user origin graph 1.03, graph 0 size character 2, graph 1\n", f);
    fputs("$ch << EOD\n", f);
    for (int r = 0; r < mesh_nodes(&m); r++)
        for (int k = 0; k < 4; k++) {
            int to = mesh_neighbor(&m, r, link_ports[k]);
            if (to < 0) continue;
            double dx = mesh_col(&m, to) - mesh_col(&m, r);
            double dy = mesh_row(&m, to) - mesh_row(&m, r);
            /* the two directions of a link on either side of it */
            double ox = 0.12 * dy, oy = -0.12 * dx;
            double x0 = mesh_col(&m, r) + 0.24 * dx + ox, y0 = mesh_row(&m, r) + 0.24 * dy + oy;
            fprintf(f, "%f %f %f %f %.17g\n", x0, y0, 0.52 * dx, 0.52 * dy,
                    unit * metric_of(&l->ch[mesh_channel(r, link_ports[k])], metric));
        }
    fputs("EOD\n$nodes << EOD\n", f);
    for (int r = 0; r < mesh_nodes(&m); r++)
        fprintf(f, "%d %d %d\n", mesh_col(&m, r), mesh_row(&m, r), r);
    fputs("EOD\n", f);
    double lw = cell >= 100 ? 4 : cell >= 70 ? 3 : 2;
    /* each node's number in the free corner above and left of its square */
    int label_pt = cell / 9 < 6 ? 6 : cell / 9 > 11 ? 11 : cell / 9;
    fprintf(f,
            "plot $nodes using 1:2 with points pt 5 ps %f lc rgb '#808080', \\\n"
            "     $ch using 1:2:3:4:5 with vectors filled head size screen 0.006,25 "
            "lw %f lc palette, \\\n"
            "     $nodes using ($1 - 0.3):($2 - 0.3):3 with labels font ',%d' tc rgb '#404040'\n",
            cell / 40.0, lw, label_pt);
}

/* See observers.h. */
int obs_links_write_png(const obs_links *l, obs_links_metric metric, const char *title,
                        const char *path, char *err, size_t errlen) {
    double lo, hi;
    metric_range(l, metric, &lo, &hi);
    char full[1200];
    if (metric == OBS_LINKS_BYTES)
        snprintf(full, sizeof full,
                 "%s\nwire bytes per channel: min %.0f, max %.0f; nodes numbered row by row", title,
                 lo, hi);
    else
        snprintf(full, sizeof full,
                 "%s\nbusy time per channel: min %.3g ms, max %.3g ms; nodes numbered row by row",
                 title, lo * 1e3, hi * 1e3);
    heat_args ha = {l, metric};
    const char *texts[1] = {full};
    return io_gnuplot(script, &ha, &path, 1, texts, 1, "--links", err, errlen);
}

/* See observers.h. */
void obs_links_json(const obs_links *l, FILE *f) {
    mesh m = {l->rows, l->cols};
    fputc('[', f);
    bool first = true;
    for (int r = 0; r < mesh_nodes(&m); r++)
        for (int k = 0; k < 4; k++) {
            int to = mesh_neighbor(&m, r, link_ports[k]);
            if (to < 0) continue;
            const net_channel_stats *c = &l->ch[mesh_channel(r, link_ports[k])];
            fprintf(f, "%s[%d,%d,%" PRIu64 ",%" PRId64 "]", first ? "" : ",", r, to, c->bytes,
                    c->busy_ps);
            first = false;
        }
    fputc(']', f);
}
