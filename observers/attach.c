/* attach.c: one request's observers attached to a run and their files
 * written after it (observers.h, obs_start). */
#include <stdio.h>
#include <stdlib.h>

#include "observers/observers.h"
#include "observers/progress.h"

struct obs_run {
    obs_request rq;
    obs_trace *trace; /* for the trace and the timeline */
    obs_links links;
    bool want_links, links_ok;
    comp_observer ob;
};

/* The message observer: to the trace. */
static void on_message(void *ud, const nx_event *ev) {
    obs_trace_message(((obs_run *)ud)->trace, ev);
}

/* At the end of the run: the channels' statistics, copied. */
static void on_network(void *ud, const net *n) {
    obs_run *o = ud;
    if (o->want_links) o->links_ok = obs_links_capture(&o->links, n) == 0;
}

/* See observers.h. */
obs_run *obs_start(const obs_request *rq, int rows, int cols) {
    obs_run *o = calloc(1, sizeof *o);
    if (!o) return NULL;
    o->rq = *rq;
    o->want_links = rq->links_png || rq->links_csv || rq->report_path;
    o->ob = (comp_observer){.network = on_network, .ud = o};
    if (rq->trace_path || rq->timeline_path || rq->report_path) {
        o->trace = obs_trace_new(rows, cols, rq->trace_max);
        if (!o->trace) {
            free(o);
            return NULL;
        }
        o->ob.hooks = obs_trace_hooks(o->trace);
        o->ob.messages = on_message;
    }
    return o;
}

/* See observers.h. */
const comp_observer *obs_observer(obs_run *o) { return o->trace || o->want_links ? &o->ob : NULL; }

/* "WHAT: LABEL" into buf. */
static const char *titled(char *buf, size_t len, const char *what, const char *label) {
    snprintf(buf, len, "%s: %s", what, label);
    return buf;
}

/* See observers.h. */
int obs_finish(obs_run *o, const comp_config *cfg, const comp_result *res, const rast_frame *img,
               const char *label, char *err, size_t errlen) {
    const obs_request *rq = &o->rq;
    char title[600];
    if (o->want_links && !o->links_ok) {
        snprintf(err, errlen, "out of memory for the link statistics");
        return -1;
    }
    obs_progress p; /* each step says so on stderr when it takes over a second */
    int rc = 0;
    if (rq->trace_path) {
        obs_progress_begin(&p, "--trace", rq->trace_path);
        rc = obs_trace_write(o->trace, res, label, rq->trace_window, rq->trace_path, err, errlen);
        obs_progress_end(&p);
    }
    if (!rc && rq->timeline_path) {
        obs_progress_begin(&p, "--timeline", rq->timeline_path);
        rc = obs_timeline_write(o->trace, res, titled(title, sizeof title, "timeline", label),
                                rq->timeline_window, rq->timeline_path, err, errlen);
        obs_progress_end(&p);
    }
    if (!rc && rq->links_csv) rc = obs_links_write_csv(&o->links, rq->links_csv, err, errlen);
    if (!rc && rq->links_png) {
        obs_progress_begin(&p, "--links", rq->links_png);
        rc = obs_links_write_png(&o->links, rq->links_metric,
                                 titled(title, sizeof title, "link loads", label), rq->links_png,
                                 err, errlen);
        obs_progress_end(&p);
    }
    if (!rc && rq->mosaic_path) {
        obs_progress_begin(&p, "--mosaic", rq->mosaic_path);
        rast_ctx *ctx = rast_prepare(cfg->s, img->width, img->height, err, errlen);
        rc = !ctx || obs_mosaic_write(cfg->s, ctx, cfg->rows, cfg->cols, cfg->deal, img,
                                      rq->mosaic_width, rq->mosaic_path, err, errlen);
        rast_ctx_free(ctx);
        obs_progress_end(&p);
    }
    if (!rc && rq->report_path) {
        obs_progress_begin(&p, "--report", rq->report_path);
        /* the page's mosaic at most 1600 pixels across unless asked */
        rc = obs_report_write(o->trace, &o->links, cfg, res, img, label,
                              rq->mosaic_width ? rq->mosaic_width : 1600, rq->report_path, err,
                              errlen);
        obs_progress_end(&p);
    }
    return rc ? -1 : 0;
}

/* See observers.h. */
void obs_free(obs_run *o) {
    if (!o) return;
    obs_trace_free(o->trace);
    if (o->links_ok) obs_links_free(&o->links);
    free(o);
}
