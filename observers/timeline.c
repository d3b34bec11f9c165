/* timeline.c: the picture of a traced frame, one row per node, time
 * across (observers.h, obs_timeline_write). */
#include <stdlib.h>

#include "io/gnuplot.h"
#include "observers/trace_int.h"

enum { TL_BINS = 1000, TL_RENDER = 0, TL_COMPOSE, TL_WAIT, TL_IDLE, TL_CLASSES };

/* What the timeline script needs. */
typedef struct timeline_args {
    obs_trace *t;
    const comp_result *res;
    sim_time from, span; /* the time drawn: [from, from + span) */
} timeline_args;

/* Add the overlap of [a, a + d) with the bins of row `node` (covering
 * [from, from + span)) to class k. */
static void spread(sim_time *acc, sim_time from, sim_time span, int node, int k, sim_time a,
                   sim_time d) {
    sim_time b = a + d;
    if (b <= from || a >= from + span) return;
    int first = a <= from ? 0 : (int)((__int128)(a - from) * TL_BINS / span),
        last = (int)((__int128)(b - 1 - from) * TL_BINS / span);
    if (first < 0) first = 0;
    if (last >= TL_BINS) last = TL_BINS - 1;
    for (int i = first; i <= last; i++) {
        sim_time lo = from + (sim_time)((__int128)span * i / TL_BINS);
        sim_time hi = from + (sim_time)((__int128)span * (i + 1) / TL_BINS);
        sim_time x = (a > lo ? a : lo), y = (b < hi ? b : hi);
        if (y > x) acc[((size_t)node * TL_BINS + (size_t)i) * TL_CLASSES + (size_t)k] += y - x;
    }
}

/* The gnuplot script of the timeline: one row of bins per node, each bin
 * coloured by what the node mostly did in it (NX wait when it waited for
 * at least half of the bin). */
static void timeline_script(FILE *f, void *arg) {
    timeline_args *ta = arg;
    obs_trace *t = ta->t;
    sim_time from = ta->from, frame = ta->span;
    int P = t->procs;
    sim_time *acc = calloc((size_t)P * TL_BINS * TL_CLASSES, sizeof *acc);
    if (!acc) return; /* gnuplot then draws nothing and the caller fails */
    uint32_t render = obs_trace_intern(t, "render"), compose = obs_trace_intern(t, "compose");
    for (size_t i = 0; i < t->cat[C_STATE].n; i++) {
        const trec *r = &t->cat[C_STATE].v[i];
        int k = r->str == render ? TL_RENDER : r->str == compose ? TL_COMPOSE : TL_IDLE;
        spread(acc, from, frame, r->node, k, r->t, r->dur);
    }
    for (size_t i = 0; i < t->cat[C_CALL].n; i++) {
        const trec *r = &t->cat[C_CALL].v[i];
        spread(acc, from, frame, r->node, TL_WAIT, r->t, r->dur);
    }
    int h = P <= 64 ? 160 + 10 * P : 160 + 2 * P;
    if (h > 1400) h = 1400;
    double ms = (double)frame * 1e-9, from_ms = (double)from * 1e-9;
    fprintf(f, "set terminal pngcairo size 1200,%d font 'sans,10'\n", h);
    fputs("set output ARG1\nset title ARG2 noenhanced\n", f);
    fputs("unset key\nset xlabel 'simulated time (ms)'\nset ylabel 'node (rank)'\n", f);
    fprintf(f, "set xrange [%.17g:%.17g]\nset yrange [%f:-0.5]\n", from_ms, from_ms + ms, P - 0.5);
    fputs("set palette maxcolors 4\nset palette defined (0 '#1a9850', 1 '#fdae61', "
          "2 '#d73027', 3 '#d9d9d9')\nset cbrange [-0.5:3.5]\n"
          "set cbtics ('render' 0, 'compose' 1, 'NX wait' 2, 'idle' 3)\n",
          f);
    fputs("$m << EOD\n", f);
    for (int n = 0; n < P; n++) {
        for (int i = 0; i < TL_BINS; i++) {
            const sim_time *c = &acc[((size_t)n * TL_BINS + (size_t)i) * TL_CLASSES];
            sim_time span = (sim_time)((__int128)frame * (i + 1) / TL_BINS) -
                            (sim_time)((__int128)frame * i / TL_BINS);
            int k = TL_IDLE; /* also past the frame's end, in a window beyond it */
            if (2 * c[TL_WAIT] >= span && c[TL_WAIT] > 0) k = TL_WAIT;
            else if (c[TL_RENDER] > 0 && c[TL_RENDER] >= c[TL_COMPOSE] &&
                     c[TL_RENDER] >= c[TL_IDLE])
                k = TL_RENDER;
            else if (c[TL_COMPOSE] > 0 && c[TL_COMPOSE] >= c[TL_IDLE]) k = TL_COMPOSE;
            fprintf(f, "%s%d", i ? " " : "", k);
        }
        fputc('\n', f);
    }
    fprintf(f, "EOD\nplot $m matrix using (%.17g + ($1 + 0.5) * %.17g):2:3 with image\n", from_ms,
            ms / TL_BINS);
    free(acc);
}

/* See observers.h. */
int obs_timeline_write(obs_trace *t, const comp_result *res, const char *title,
                       const sim_time window[2], const char *path, char *err, size_t errlen) {
    obs_trace_finish(t, res);
    if (t->oom) {
        snprintf(err, errlen, "%s: out of memory collecting the timeline", path);
        return -1;
    }
    timeline_args ta = {t, res, 0, res->frame_ps > 0 ? res->frame_ps : 1};
    if (window && window[1] > 0) {
        ta.from = window[0];
        ta.span = window[1] - window[0];
    }
    const char *texts[1] = {title};
    return io_gnuplot(timeline_script, &ta, &path, 1, texts, 1, "--timeline", err, errlen);
}
