/* plot.c: a sweep's or Table 2's CSV drawn as lines against the processor
 * count (experiments.h, exp_plot).
 *
 * The CSV is the format `sweep --csv` and `table2 --csv` share: the
 * columns are found by their names, so any file of that format (and
 * columns added after them) reads. A series is one (scene, scheme,
 * machine) triple, the machine's name carrying its --set overrides, so a
 * --set-sweep or two machine files give one line each (the CSVs of two
 * sweeps concatenated, each with its header, are one file). Cells that do not
 * fit or failed leave a gap. The data goes to gnuplot as a data file, one
 * block per series whose first line is its title (read by `columnheader`),
 * so no name reaches gnuplot's parser.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "experiments/exp_int.h"
#include "io/csv.h"
#include "io/gnuplot.h"
#include "io/infile.h"
#include "io/outfile.h"

#define PLOT_MAX_SERIES 64
#define PLOT_MAX_POINTS 64
#define PLOT_MAX_FIELDS 32

/* One line of the plot: its title and its points, in the file's order. */
typedef struct plot_series {
    char title[300];
    int n;
    int procs[PLOT_MAX_POINTS];
    double frame_s[PLOT_MAX_POINTS], compose_s[PLOT_MAX_POINTS], rate[PLOT_MAX_POINTS];
} plot_series;

typedef struct plot_data {
    plot_series s[PLOT_MAX_SERIES];
    int n;
    exp_plot_y y;
} plot_data;

/* What each --y draws: its name, axis label and title words. */
static const struct {
    const char *name, *label, *title;
} y_kinds[] = {
    [EXP_PLOT_RATE] = {"rate", "triangles per second", "Rendering rate"},
    [EXP_PLOT_SPEEDUP] = {"speedup", "relative speedup Pmin T(Pmin) / T(P)", "Relative speedup"},
    [EXP_PLOT_FRAME] = {"frame", "frame, milliseconds", "Frame time"},
    [EXP_PLOT_COMPOSE] = {"compose", "compose of the slowest node, milliseconds",
                          "Composition time"},
};

/* See experiments.h. */
int exp_plot_y_parse(const char *name, exp_plot_y *y) {
    for (int k = 0; k < (int)(sizeof y_kinds / sizeof y_kinds[0]); k++)
        if (!strcmp(name, y_kinds[k].name)) {
            *y = (exp_plot_y)k;
            return 0;
        }
    return -1;
}

/* The index of column `name` in the header, or -1. */
static int column(char **head, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (!strcmp(head[i], name)) return i;
    return -1;
}

/* The series of (scene, scheme, machine), made when new; NULL when full. */
static plot_series *series_of(plot_data *d, const char *scene, const char *scheme,
                              const char *machine) {
    char title[300];
    snprintf(title, sizeof title, "%.60s %.20s%s%.200s", scene, scheme, *machine ? ", " : "",
             machine);
    /* the title is data to gnuplot, inside its double quotes: none of its
     * own, no line breaks */
    for (char *c = title; *c; c++)
        if (*c == '"') *c = '\'';
        else if (*c == '\n' || *c == '\r' || *c == '\t') *c = ' ';
    for (int i = 0; i < d->n; i++)
        if (!strcmp(d->s[i].title, title)) return &d->s[i];
    if (d->n == PLOT_MAX_SERIES) return NULL;
    plot_series *s = &d->s[d->n++];
    memset(s, 0, sizeof *s);
    snprintf(s->title, sizeof s->title, "%s", title);
    return s;
}

/* One data row into d: a point of its series (frame 0 when it does not
 * fit or failed). 0, or -1 with why. */
static int row(plot_data *d, char **f, int nf, const int *col, char *why, size_t whylen) {
    for (int k = 0; k < 8; k++)
        if (col[k] >= nf) return snprintf(why, whylen, "%d fields, fewer than the header", nf), -1;
    const char *machine = col[8] >= 0 && col[8] < nf ? f[col[8]] : "";
    plot_series *s = series_of(d, f[col[0]], f[col[1]], machine);
    if (!s) return snprintf(why, whylen, "more than %d series", PLOT_MAX_SERIES), -1;
    if (s->n == PLOT_MAX_POINTS)
        return snprintf(why, whylen, "more than %d points in one series", PLOT_MAX_POINTS), -1;
    char *end;
    long procs = strtol(f[col[2]], &end, 10);
    if (*end || procs < 1 || procs > (1L << 24))
        return snprintf(why, whylen, "procs '%.40s': expected a processor count", f[col[2]]), -1;
    const char *fits = f[col[7]];
    bool drawn = !strcmp(fits, "yes");
    if (!drawn && strcmp(fits, "no") && strcmp(fits, "failed"))
        return snprintf(why, whylen, "fits '%.40s': expected yes, no or failed", fits), -1;
    int i = s->n++;
    s->procs[i] = (int)procs;
    s->rate[i] = s->frame_s[i] = s->compose_s[i] = 0;
    if (!drawn) return 0;
    static const char *const names[3] = {"tri_per_s", "frame_s", "compose_s"};
    double *dest[3] = {&s->rate[i], &s->frame_s[i], &s->compose_s[i]};
    int which[3] = {col[3], col[4], col[6]};
    for (int k = 0; k < 3; k++)
        if (io_csv_read_number(f[which[k]], dest[k]) || (k < 2 && *dest[k] <= 0))
            return snprintf(why, whylen, "%s '%.40s': expected a number above 0", names[k],
                            f[which[k]]),
                   -1;
    return 0;
}

/* Read the CSV at path into d. 0, or -1 with "PATH:LINE: why" in err. */
static int read_csv(const char *path, plot_data *d, char *err, size_t errlen) {
    char *text;
    size_t len;
    if (io_read_file(path, "a sweep or table2 CSV", EXP_INI_MAX_BYTES, true, &text, &len, err,
                     errlen))
        return -1;
    static const char *const need[9] = {"scene",    "scheme",    "procs", "tri_per_s", "frame_s",
                                        "render_s", "compose_s", "fits",  "machine"};
    int col[9], lineno = 0, rc = 0;
    char *head[PLOT_MAX_FIELDS], *f[PLOT_MAX_FIELDS], why[256];
    char *cursor = text, *line;
    int lines;
    while (!rc && (line = io_csv_next(&cursor, &lines))) {
        int at = lineno + 1; /* the record's first line, for messages */
        lineno += lines;
        /* a header starts the file, and may start it again: the CSVs of
         * several sweeps concatenated draw as one plot */
        if (at == 1 || !strncmp(line, "scene,scheme,procs,", 19)) {
            int nh = io_csv_split(line, head, PLOT_MAX_FIELDS);
            for (int k = 0; k < 9 && nh > 0; k++)
                if ((col[k] = column(head, nh, need[k])) < 0 && k < 8) nh = -1;
            if (nh < 0) {
                snprintf(err, errlen,
                         "%s:%d: expected the header of `deltasim sweep --csv` or "
                         "`deltasim table2 --csv`",
                         path, at);
                rc = -1;
            }
        } else if (*line) {
            int nf = io_csv_split(line, f, PLOT_MAX_FIELDS);
            if (nf < 0)
                snprintf(why, sizeof why, "a quote left open, or more than %d fields",
                         PLOT_MAX_FIELDS);
            if (nf < 0 || row(d, f, nf, col, why, sizeof why)) {
                snprintf(err, errlen, "%s:%d: %s", path, at, why);
                rc = -1;
            }
        }
    }
    free(text);
    if (!rc && d->n == 0) {
        snprintf(err, errlen, "%s: no cells to draw", path);
        rc = -1;
    }
    return rc;
}

/* The point of s with the smallest P that fits: Pmin of its speedups;
 * -1 when none fits. */
static int speedup_base(const plot_series *s) {
    int base = -1;
    for (int i = 0; i < s->n; i++)
        if (s->frame_s[i] > 0 && (base < 0 || s->procs[i] < s->procs[base])) base = i;
    return base;
}

/* The value series s draws at point i, or NAN for a gap. */
static double value(const plot_data *d, const plot_series *s, int i) {
    if (s->frame_s[i] <= 0) return NAN;
    switch (d->y) {
    case EXP_PLOT_RATE: return s->rate[i];
    case EXP_PLOT_FRAME: return 1e3 * s->frame_s[i];
    case EXP_PLOT_COMPOSE: return 1e3 * s->compose_s[i];
    default: {
        int b = speedup_base(s); /* not -1: point i fits */
        return s->procs[b] * s->frame_s[b] / s->frame_s[i];
    }
    }
}

/* The data file: a block per series, its title first, points by P. */
static void data(FILE *f, void *arg) {
    const plot_data *d = arg;
    fputs("# deltasim plot: one block per series, its title on its first line\n", f);
    for (int k = 0; k < d->n; k++) {
        const plot_series *s = &d->s[k];
        fprintf(f, "%s\"%s\" \"y\"\n", k ? "\n\n" : "", s->title);
        int order[PLOT_MAX_POINTS];
        for (int i = 0; i < s->n; i++) order[i] = i;
        for (int i = 1; i < s->n; i++) /* insertion sort by P: few points */
            for (int j = i; j > 0 && s->procs[order[j]] < s->procs[order[j - 1]]; j--) {
                int t = order[j];
                order[j] = order[j - 1];
                order[j - 1] = t;
            }
        for (int i = 0; i < s->n; i++) {
            double v = value(d, s, order[i]);
            if (isnan(v)) fprintf(f, "%d ?\n", s->procs[order[i]]);
            else fprintf(f, "%d %.9g\n", s->procs[order[i]], v);
        }
    }
}

/* The script: the picture to ARG1, the data in ARG2, the CSV's name as
 * the title's second line in ARG3. */
typedef struct plot_script {
    const plot_data *d;
    bool svg;
} plot_script;

static void script(FILE *f, void *arg) {
    const plot_script *p = arg;
    fprintf(f, "set terminal %s size 900,700 font 'sans,11'\n", p->svg ? "svg" : "pngcairo");
    fputs("set output ARG1\nset datafile missing '?'\n", f);
    fprintf(f, "set title '%s against processors' . \"\\n\" . ARG3 noenhanced\n",
            y_kinds[p->d->y].title);
    fprintf(f, "set xlabel 'processors'\nset ylabel '%s'\n", y_kinds[p->d->y].label);
    fputs("set logscale x 2\nset logscale y\nset format y '%g'\nset grid\n"
          "set key below left Left reverse noenhanced\n",
          f);
    /* the Okabe-Ito colours, then gnuplot's own beyond eight series */
    fputs("set linetype 1 lc rgb '#0072B2'\nset linetype 2 lc rgb '#D55E00'\n"
          "set linetype 3 lc rgb '#009E73'\nset linetype 4 lc rgb '#CC79A7'\n"
          "set linetype 5 lc rgb '#E69F00'\nset linetype 6 lc rgb '#56B4E9'\n"
          "set linetype 7 lc rgb '#000000'\nset linetype 8 lc rgb '#F0E442'\n",
          f);
    fprintf(f,
            "plot for [i=0:%d] ARG2 index i using 1:2 with linespoints lw 2 lt (i %% 8 + 1) "
            "pt (i %% 13 + 1) title columnheader(1)%s\n",
            p->d->n - 1,
            p->d->y == EXP_PLOT_SPEEDUP ? ", x title 'ideal' with lines dt 2 lc rgb 'gray40'" : "");
}

/* See experiments.h. */
int exp_plot(const char *csv, exp_plot_y y, const char *out, char *err, size_t errlen) {
    static plot_data d;
    memset(&d, 0, sizeof d);
    d.y = y;
    if (read_csv(csv, &d, err, errlen)) return -2;
    /* the data is an output of its own, F.dat beside F.png or F.svg,
     * written first and handed to gnuplot by name; beside a device, a
     * FIFO or standard output it is only a temporary */
    io_out dat;
    char datname[4200];
    size_t n = strlen(out), stem = n;
    struct stat st;
    bool beside = strcmp(out, "-") && !(stat(out, &st) == 0 && !S_ISREG(st.st_mode));
    if (n >= 4 && (!strcmp(out + n - 4, ".png") || !strcmp(out + n - 4, ".svg"))) stem = n - 4;
    if (stem + 5 > sizeof datname) {
        snprintf(err, errlen, "%.64s...: a name too long", out);
        return -2;
    }
    const char *tmpdir = getenv("TMPDIR");
    if (beside) snprintf(datname, sizeof datname, "%.*s.dat", (int)stem, out);
    else snprintf(datname, sizeof datname, "%s/deltasim-plot.dat", tmpdir ? tmpdir : "/tmp");
    if (io_out_open(&dat, datname, err, errlen)) return -1;
    data(dat.f, &d);
    /* beside: the file committed; else gnuplot reads the temporary, then
     * it goes */
    if (beside && io_out_commit(&dat, err, errlen)) return -1;
    const char *outs[1] = {out}, *texts[2] = {beside ? datname : io_out_name(&dat), csv};
    plot_script p = {&d, n >= 4 && !strcmp(out + n - 4, ".svg")};
    int rc = io_gnuplot(script, &p, outs, 1, texts, 2, "plot", err, errlen);
    if (!beside) io_out_abort(&dat);
    return rc;
}
