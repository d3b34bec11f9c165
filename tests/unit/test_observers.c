/* test_observers.c: the observers layer (observers/observers.h).
 *
 * What the observers write agrees with the run they watched: the trace's
 * per-node state slices add up to comp_result's render, compose and idle
 * times, its message flows to the result's messages and bytes; a capped
 * trace leaves out whole categories; the link loads add up to the wire
 * bytes of every message times its hops; the mosaic's tiles are the
 * nodes' sub-images beside the frame; the result JSON holds the run's
 * numbers. Watching a run changes nothing in it, and a file that cannot
 * be written fails with a message and leaves nothing behind.
 *
 * Small scenes, images and meshes (teapot size 3, tree size 2, 64 x 64,
 * up to 8 nodes) so that the file runs in a few seconds.
 */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io/json.h"
#include "observers/digits.h"
#include "observers/observers.h"
#include "observers/progress.h"
#include "render/image_io.h"
#include "tests/unit/scratch.h"

#define W    64
#define H    64
#define MAXN 16

static machine_config mc;
static scene teapot, tree;

/* The machine file, two small scenes and a scratch directory per test. */
static void setup(void) {
    test_load_small(&mc, &teapot, &tree);
    test_scratch_begin("obs");
}

static void teardown(void) {
    scene_free(&teapot);
    scene_free(&tree);
    test_scratch_end();
}

/* The whole content of a file, malloc'd. */
static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    cr_assert_not_null(f, "%s", path);
    cr_assert_eq(fseek(f, 0, SEEK_END), 0);
    long n = ftell(f);
    rewind(f);
    char *buf = malloc((size_t)n + 1);
    cr_assert_not_null(buf);
    cr_assert_eq(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

/* ---- a minimal JSON checker (RFC 8259 syntax, no semantics) */

static const char *j_value(const char *p, int depth);

static const char *j_ws(const char *p) {
    while (p && (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r')) p++;
    return p;
}

static const char *j_string(const char *p) {
    if (*p++ != '"') return NULL;
    for (; *p != '"'; p++) {
        if (!*p || (unsigned char)*p < 0x20) return NULL;
        if (*p == '\\') {
            p++;
            if (*p == 'u') {
                for (int i = 1; i <= 4; i++)
                    if (!strchr("0123456789abcdefABCDEF", p[i]) || !p[i]) return NULL;
                p += 4;
            } else if (!*p || !strchr("\"\\/bfnrt", *p)) {
                return NULL;
            }
        }
    }
    return p + 1;
}

static const char *j_digits(const char *p) {
    if (*p < '0' || *p > '9') return NULL;
    while (*p >= '0' && *p <= '9') p++;
    return p;
}

static const char *j_number(const char *p) {
    if (*p == '-') p++;
    if (*p == '0') p++;
    else if (!(p = j_digits(p))) return NULL;
    if (*p == '.' && !(p = j_digits(p + 1))) return NULL;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!(p = j_digits(p))) return NULL;
    }
    return p;
}

static const char *j_members(const char *p, int depth, char close, bool object) {
    p = j_ws(p + 1);
    if (*p == close) return p + 1;
    for (;;) {
        if (object) {
            if (!(p = j_string(p))) return NULL;
            p = j_ws(p);
            if (*p++ != ':') return NULL;
        }
        if (!(p = j_ws(j_value(j_ws(p), depth + 1)))) return NULL;
        if (*p == close) return p + 1;
        if (*p++ != ',') return NULL;
        p = j_ws(p);
    }
}

static const char *j_value(const char *p, int depth) {
    if (!p || depth > 64) return NULL;
    switch (*p) {
    case '{': return j_members(p, depth, '}', true);
    case '[': return j_members(p, depth, ']', false);
    case '"': return j_string(p);
    case 't': return strncmp(p, "true", 4) ? NULL : p + 4;
    case 'f': return strncmp(p, "false", 5) ? NULL : p + 5;
    case 'n': return strncmp(p, "null", 4) ? NULL : p + 4;
    default: return j_number(p);
    }
}

/* Whether text is one JSON value and nothing else. */
static bool json_valid(const char *text) {
    const char *p = j_ws(j_value(j_ws(text), 0));
    return p && *p == '\0';
}

/* ---- runs */

/* Run one frame of s with `scheme` on rows x cols at W x H, watched by
 * rq when not NULL (its files written after the run); the image into
 * img when not NULL. */
static void run(const scene *s, const char *scheme, int rows, int cols, const obs_request *rq,
                comp_result *res, rast_frame *img) {
    char err[4096];
    obs_run *o = rq ? obs_start(rq, rows, cols) : NULL;
    if (rq) cr_assert_not_null(o);
    rast_frame local;
    rast_frame *image = img ? img : &local;
    comp_config cfg = test_comp_config(s, &mc, scheme, rows, cols, W, H);
    cfg.want_image = true;
    cfg.observe = o ? obs_observer(o) : NULL;
    cr_assert_eq(comp_run(&cfg, res, image, err, sizeof err), COMP_OK, "%s %dx%d: %s", scheme, rows,
                 cols, err);
    if (o) {
        cr_assert_eq(obs_finish(o, &cfg, res, image, "a test run", err, sizeof err), 0, "%s", err);
        obs_free(o);
    }
    if (!img) rast_frame_free(&local);
}

/* ---- the trace, read back */

typedef struct trace_read {
    int lines; /* event lines, metadata included          */
    int meta;  /* "M" lines                               */
    int state_b, call_b, counters, instants, flow_s, flow_f;
    int unmatched;    /* E lines without a B of the same name    */
    int out_of_order; /* a track's time going backwards          */
    uint64_t flow_bytes;
    sim_time render[MAXN], compose[MAXN], idle[MAXN]; /* sum E - sum B   */
    int sent[MAXN], recvd[MAXN];
    char other[512]; /* the otherData object                    */
} trace_read;

/* Picoseconds of the "ts" of an event line ("12.345678" microseconds). */
static sim_time ts_of(const char *line) {
    const char *p = strstr(line, "\"ts\":");
    cr_assert_not_null(p, "%s", line);
    long long us = 0, frac = 0;
    char dot = 0;
    cr_assert_eq(sscanf(p + 5, "%lld%c%6lld", &us, &dot, &frac), 3, "%s", line);
    cr_assert_eq(dot, '.');
    return (sim_time)us * 1000000 + frac;
}

/* The value of "key":N in a line. */
static long long int_of(const char *line, const char *key) {
    char k[64];
    snprintf(k, sizeof k, "\"%s\":", key);
    const char *p = strstr(line, k);
    cr_assert_not_null(p, "%s in %s", key, line);
    return strtoll(p + strlen(k), NULL, 10);
}

/* Read the trace at path (a rows x cols run) into *t. */
static void read_trace(const char *path, int rows, trace_read *t) {
    memset(t, 0, sizeof *t);
    char *text = slurp(path);
    cr_assert(json_valid(text), "%s is not JSON", path);
    const char *od = strstr(text, "\"otherData\":{");
    cr_assert_not_null(od);
    const char *end = strchr(od, '}');
    snprintf(t->other, sizeof t->other, "%.*s", (int)(end - od + 1), od);
    sim_time last[MAXN + 1] = {0};
    int open_state[MAXN] = {0};
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        if (strncmp(line, "{\"p", 3)) continue;
        t->lines++;
        const char *ph = strstr(line, "\"ph\":\"");
        cr_assert_not_null(ph, "%s", line);
        char kind = ph[6];
        if (kind == 'M') {
            t->meta++;
            continue;
        }
        int pid = (int)int_of(line, "pid"), tid = (int)int_of(line, "tid");
        int track = pid == rows ? MAXN : tid;
        cr_assert_lt(tid, MAXN);
        sim_time ts = ts_of(line);
        if (ts < last[track]) t->out_of_order++;
        last[track] = ts;
        bool state = strstr(line, "\"cat\":\"state\"") != NULL;
        const char *name = strstr(line, "\"name\":\"");
        if (kind == 'B' || kind == 'E') {
            cr_assert_not_null(name, "%s", line);
            name += 8;
            sim_time sign = kind == 'B' ? -1 : 1;
            if (state) {
                if (kind == 'B') t->state_b++, open_state[tid]++;
                else if (open_state[tid]-- <= 0) t->unmatched++;
                if (!strncmp(name, "render\"", 7)) t->render[tid] += sign * ts;
                else if (!strncmp(name, "compose\"", 8)) t->compose[tid] += sign * ts;
                else if (!strncmp(name, "idle\"", 5)) t->idle[tid] += sign * ts;
                else cr_assert_fail("an unknown state: %s", line);
            } else if (kind == 'B') {
                t->call_b++;
            }
        } else if (kind == 'C') {
            t->counters++;
        } else if (kind == 'i') {
            t->instants++;
        } else if (kind == 's') {
            t->flow_s++;
            t->flow_bytes += (uint64_t)int_of(line, "bytes");
            t->sent[tid]++;
        } else if (kind == 'f') {
            t->flow_f++;
            t->recvd[tid]++;
        } else {
            cr_assert_fail("an unknown phase: %s", line);
        }
    }
    free(text);
}

/* Microseconds as the trace prints them. */
static void us_text(char *buf, size_t len, sim_time ps) {
    snprintf(buf, len, "%lld.%06lld", (long long)(ps / 1000000), (long long)(ps % 1000000));
}

/* The trace of a run agrees with its result: every node's render,
 * compose and idle slices add up to its render_ps, compose_ps and the
 * time from its finish to the frame's end, together the whole frame;
 * one flow start a message sent and one finish a message received, their
 * bytes the result's bytes; the metadata names the run. */
Test(observers, the_trace_adds_up_to_the_result, .init = setup, .fini = teardown) {
    static const struct {
        const scene *s;
        const char *scheme;
        int rows, cols;
    } runs[] = {{&teapot, "dpfsl", 2, 2},
                {&tree, "dpfl", 2, 4},
                {&teapot, "bswap", 2, 2},
                {&tree, "dpfs", 1, 3},
                {&teapot, "direct", 3, 3}};
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        char path[300];
        test_in_scratch(path, sizeof path, "trace.json");
        obs_request rq = {.trace_path = path};
        comp_result res;
        run(runs[k].s, runs[k].scheme, runs[k].rows, runs[k].cols, &rq, &res, NULL);
        trace_read t;
        read_trace(path, runs[k].rows, &t);
        const char *sc = runs[k].scheme;
        int P = res.procs;
        cr_expect_eq(t.meta, 2 * runs[k].rows + 2 * P + 2, "%s", sc);
        cr_expect_eq(t.unmatched, 0, "%s", sc);
        cr_expect_eq(t.out_of_order, 0, "%s: every track in time order", sc);
        for (int i = 0; i < P; i++) {
            const comp_node_result *n = &res.nodes[i];
            cr_expect_eq(t.render[i], n->render_ps, "%s node %d: render %lld vs %lld", sc, i,
                         (long long)t.render[i], (long long)n->render_ps);
            cr_expect_eq(t.compose[i], n->compose_ps, "%s node %d: compose %lld vs %lld", sc, i,
                         (long long)t.compose[i], (long long)n->compose_ps);
            cr_expect_eq(t.idle[i], res.frame_ps - n->finish_ps, "%s node %d: idle", sc, i);
            cr_expect_eq(t.render[i] + t.compose[i] + t.idle[i], res.frame_ps,
                         "%s node %d: the slices cover the frame", sc, i);
            cr_expect_eq((uint64_t)t.sent[i], n->msgs_sent, "%s node %d: sent", sc, i);
            cr_expect_eq((uint64_t)t.recvd[i], n->msgs_recv, "%s node %d: received", sc, i);
        }
        cr_expect_gt(res.messages, 0, "%s", sc);
        cr_expect_gt(res.render_max_ps, 0, "%s", sc);
        cr_expect_gt(res.compose_max_ps, 0, "%s", sc);
        cr_expect_gt(t.state_b, P, "%s: more than one state a node", sc);
        cr_expect_eq((uint64_t)t.flow_s, res.messages, "%s: flows", sc);
        cr_expect_eq((uint64_t)t.flow_f, res.messages, "%s: flow ends", sc);
        cr_expect_eq(t.flow_bytes, res.bytes, "%s: bytes", sc);
        cr_expect_gt(t.counters, 0, "%s: bytes in flight", sc);
        char want[128], us[40];
        snprintf(want, sizeof want, "\"procs\":%d,\"mesh\":\"%dx%d\"", P, runs[k].rows,
                 runs[k].cols);
        cr_expect(strstr(t.other, want), "%s: %s", want, t.other);
        us_text(us, sizeof us, res.frame_ps);
        snprintf(want, sizeof want, "\"frame_us\":\"%s\"", us);
        cr_expect(strstr(t.other, want), "%s: %s", want, t.other);
        snprintf(want, sizeof want, "\"events\":%d,\"left_out\":0,\"state_slices_cut\":0", t.lines);
        cr_expect(strstr(t.other, want), "%s: %s", want, t.other);
        cr_expect(strstr(t.other, "\"run\":\"a test run\""), "%s", t.other);
        comp_result_free(&res);
    }
}

/* A cap on the trace's events keeps the state slices and leaves out
 * whole categories: with room for the states and NX calls only, the
 * counters, instants and flows all go (and are counted as left out);
 * below the states, they are cut and nothing else is kept. */
Test(observers, a_capped_trace_leaves_out_whole_categories, .init = setup, .fini = teardown) {
    char path[300];
    test_in_scratch(path, sizeof path, "trace.json");
    obs_request rq = {.trace_path = path};
    comp_result res;
    run(&teapot, "dpfsl", 2, 2, &rq, &res, NULL);
    trace_read full;
    read_trace(path, 2, &full);
    comp_result_free(&res);
    cr_assert_gt(full.state_b, 8);
    cr_assert_gt(full.call_b, 0);
    cr_assert_gt(full.flow_s, 0);
    int meta = full.meta;
    int rest = full.counters + full.instants + full.flow_s + full.flow_f;

    rq.trace_max = (uint64_t)(meta + full.state_b + full.call_b);
    run(&teapot, "dpfsl", 2, 2, &rq, &res, NULL);
    trace_read t;
    read_trace(path, 2, &t);
    cr_expect_eq(t.state_b, full.state_b);
    cr_expect_eq(t.call_b, full.call_b);
    cr_expect_eq(t.counters + t.instants + t.flow_s + t.flow_f, 0);
    for (int i = 0; i < 4; i++) {
        cr_expect_eq(t.render[i], res.nodes[i].render_ps, "node %d", i);
        cr_expect_eq(t.compose[i], res.nodes[i].compose_ps, "node %d", i);
    }
    char want[128];
    snprintf(want, sizeof want, "\"left_out\":%d,\"state_slices_cut\":0", rest);
    cr_expect(strstr(t.other, want), "%s: %s", want, t.other);
    comp_result_free(&res);

    rq.trace_max = (uint64_t)(full.state_b - 3);
    run(&teapot, "dpfsl", 2, 2, &rq, &res, NULL);
    read_trace(path, 2, &t);
    cr_expect_eq(t.state_b, full.state_b - 3);
    cr_expect_eq(t.unmatched, 0);
    cr_expect_eq(t.call_b + t.counters + t.instants + t.flow_s + t.flow_f, 0);
    snprintf(want, sizeof want, "\"left_out\":%d,\"state_slices_cut\":3", rest + full.call_b);
    cr_expect(strstr(t.other, want), "%s: %s", want, t.other);
    comp_result_free(&res);
}

/* Whether two results hold the same simulated numbers, node by node. */
static void expect_same(const comp_result *a, const comp_result *b, const char *what) {
    cr_expect_eq(a->frame_ps, b->frame_ps, "%s: frame_ps", what);
    cr_expect_eq(a->messages, b->messages, "%s: messages", what);
    cr_expect_eq(a->bytes, b->bytes, "%s: bytes", what);
    cr_expect_eq(a->slowest, b->slowest, "%s: slowest", what);
    cr_expect_eq(a->fits, b->fits, "%s: fits", what);
    cr_expect_eq(memcmp(&a->total, &b->total, sizeof a->total), 0, "%s: counts", what);
    for (int i = 0; i < a->procs && i < b->procs; i++) {
        const comp_node_result *x = &a->nodes[i], *y = &b->nodes[i];
        cr_expect(x->render_ps == y->render_ps && x->compose_ps == y->compose_ps &&
                      x->idle_ps == y->idle_ps && x->finish_ps == y->finish_ps &&
                      x->msgs_sent == y->msgs_sent && x->bytes_sent == y->bytes_sent &&
                      x->msgs_recv == y->msgs_recv && x->bytes_recv == y->bytes_recv &&
                      x->mem_peak == y->mem_peak && x->ntris == y->ntris,
                  "%s: node %d differs", what, i);
    }
}

/* Width and height of a PNG file (read back whole). */
static void png_size(const char *path, int *w, int *h) {
    char err[512];
    uint8_t *rgb = NULL;
    cr_assert_eq(img_read_png(path, w, h, &rgb, err, sizeof err), 0, "%s", err);
    free(rgb);
}

/* Everything watching a run (trace, timeline, link loads, mosaic) leaves
 * its times, counts, messages, memory and image as they are without, and
 * writes every file asked for. (The engine's event count is the next
 * test's.) */
Test(observers, watching_changes_nothing, .init = setup, .fini = teardown, .timeout = 60) {
    static const char *const schemes[] = {"dpfsl", "dpfl", "bswap"};
    for (size_t k = 0; k < sizeof schemes / sizeof schemes[0]; k++) {
        char trace[300], timeline[300], png[300], csv[300], mosaic[300];
        obs_request rq = {.trace_path = test_in_scratch(trace, sizeof trace, "t.json"),
                          .timeline_path =
                              test_in_scratch(timeline, sizeof timeline, "timeline.png"),
                          .links_png = test_in_scratch(png, sizeof png, "links.png"),
                          .links_csv = test_in_scratch(csv, sizeof csv, "links.csv"),
                          .links_metric = k == 1 ? OBS_LINKS_BUSY : OBS_LINKS_BYTES,
                          .mosaic_path = test_in_scratch(mosaic, sizeof mosaic, "mosaic.png"),
                          .mosaic_width = 400};
        comp_result plain, watched;
        rast_frame a, b;
        run(&tree, schemes[k], 2, 4, NULL, &plain, &a);
        run(&tree, schemes[k], 2, 4, &rq, &watched, &b);
        expect_same(&plain, &watched, schemes[k]);
        cr_expect_eq(rast_frame_hash(&a), rast_frame_hash(&b), "%s: image", schemes[k]);
        /* the files */
        char *text = slurp(trace);
        cr_expect(json_valid(text), "%s: the trace", schemes[k]);
        free(text);
        int w, h, lw, lh, tw, th;
        png_size(timeline, &w, &h);
        cr_expect_gt(w, 0);
        png_size(png, &w, &h);
        cr_expect_gt(w, 0);
        png_size(mosaic, &w, &h);
        cr_assert_eq(obs_mosaic_layout(2, 4, W, H, 400, &lw, &lh, &tw, &th), 0);
        cr_expect_eq(w, lw, "%s: mosaic width", schemes[k]);
        cr_expect_eq(h, lh, "%s: mosaic height", schemes[k]);
        text = slurp(csv);
        cr_expect(!strncmp(text, "from,to,bytes,busy_s\n", 21), "%s", text);
        free(text);
        cr_expect_eq(test_scratch_entries(), 5, "%s: five files, no temporaries", schemes[k]);
        rast_frame_free(&a);
        rast_frame_free(&b);
        comp_result_free(&plain);
        comp_result_free(&watched);
    }
}

/* The engine's events, a host-side count, as observers.h says: the same
 * with the link loads alone (no engine hooks); with a trace (engine hooks)
 * never fewer, since the engine refuses run-ahead while hooked
 * (docs/engine.md, sim_run_ahead) and a DPFS-family run then takes a turn
 * for every poll. */
Test(observers, watching_adds_engine_turns_only_through_hooks, .init = setup, .fini = teardown) {
    static const char *const schemes[] = {"dpfl", "bswap", "dpfsl", "dpfs"};
    for (size_t k = 0; k < sizeof schemes / sizeof schemes[0]; k++) {
        char csv[300], trace[300];
        obs_request links = {.links_csv = test_in_scratch(csv, sizeof csv, "links.csv")};
        obs_request traced = {.trace_path = test_in_scratch(trace, sizeof trace, "t.json")};
        comp_result plain, a, b;
        run(&tree, schemes[k], 2, 4, NULL, &plain, NULL);
        run(&tree, schemes[k], 2, 4, &links, &a, NULL);
        run(&tree, schemes[k], 2, 4, &traced, &b, NULL);
        cr_expect_eq(a.events, plain.events, "%s with link loads: %llu events, %llu without",
                     schemes[k], (unsigned long long)a.events, (unsigned long long)plain.events);
        cr_expect_geq(b.events, plain.events, "%s with a trace: %llu events, %llu without",
                      schemes[k], (unsigned long long)b.events, (unsigned long long)plain.events);
        if (!strncmp(schemes[k], "dpfs", 4))
            cr_expect_gt(b.events, plain.events, "%s: every poll a turn while hooked", schemes[k]);
        comp_result_free(&plain);
        comp_result_free(&a);
        comp_result_free(&b);
    }
}

/* What obs_observer hands the run: nothing when nothing needs to watch
 * it (no request, or a mosaic alone), the engine hooks and the message
 * observer for a trace or a timeline, the network alone for link loads. */
Test(observers, the_observer_each_request_needs) {
    obs_request none = {0};
    obs_run *o = obs_start(&none, 2, 2);
    cr_assert_not_null(o);
    cr_expect_null(obs_observer(o));
    char err[256] = "";
    cr_expect_eq(obs_finish(o, NULL, NULL, NULL, "nothing", err, sizeof err), 0, "%s", err);
    obs_free(o);

    obs_request mosaic = {.mosaic_path = "/nonexistent/m.png"};
    o = obs_start(&mosaic, 2, 2);
    cr_expect_null(obs_observer(o), "a mosaic is drawn after the run");
    obs_free(o);

    obs_request trace = {.trace_path = "t.json"}, timeline = {.timeline_path = "t.png"};
    const obs_request *watch[2] = {&trace, &timeline};
    for (int k = 0; k < 2; k++) {
        o = obs_start(watch[k], 2, 2);
        const comp_observer *ob = obs_observer(o);
        cr_assert_not_null(ob, "request %d", k);
        cr_expect_not_null(ob->hooks, "request %d", k);
        cr_expect_not_null(ob->messages, "request %d", k);
        obs_free(o);
    }

    obs_request csv = {.links_csv = "l.csv"}, png = {.links_png = "l.png"};
    const obs_request *links[2] = {&csv, &png};
    for (int k = 0; k < 2; k++) {
        o = obs_start(links[k], 2, 2);
        const comp_observer *ob = obs_observer(o);
        cr_assert_not_null(ob, "request %d", k);
        cr_expect_null(ob->hooks, "request %d", k);
        cr_expect_null(ob->messages, "request %d", k);
        cr_expect_not_null(ob->network, "request %d", k);
        obs_free(o);
    }
    obs_free(NULL);

    obs_links_metric m = OBS_LINKS_BUSY;
    cr_expect_eq(obs_links_metric_parse("bytes", &m), 0);
    cr_expect_eq(m, OBS_LINKS_BYTES);
    cr_expect_eq(obs_links_metric_parse("busy", &m), 0);
    cr_expect_eq(m, OBS_LINKS_BUSY);
    cr_expect_eq(obs_links_metric_parse("Bytes", &m), -1);
    cr_expect_eq(obs_links_metric_parse("", &m), -1);
    cr_expect_eq(obs_links_metric_parse("busy ", &m), -1);
    cr_expect_eq(m, OBS_LINKS_BUSY, "left alone on a bad name");
}

/* One CSV row of the link loads: from, to, bytes, busy picoseconds. */
typedef struct link_row {
    int fr, fc, tr, tc;
    unsigned long long bytes;
    sim_time busy_ps;
} link_row;

/* Read a link loads CSV into rows (at most max); how many. */
static int read_links(const char *path, link_row *rows, int max) {
    char *text = slurp(path);
    cr_assert(!strncmp(text, "from,to,bytes,busy_s\n", 21), "%s", text);
    int n = 0;
    for (char *line = strtok(text + 21, "\n"); line; line = strtok(NULL, "\n")) {
        cr_assert_lt(n, max);
        link_row *r = &rows[n++];
        long long s = 0, frac = 0;
        int used = 0;
        cr_assert_eq(sscanf(line, "\"%d,%d\",\"%d,%d\",%llu,%lld.%12lld%n", &r->fr, &r->fc, &r->tr,
                            &r->tc, &r->bytes, &s, &frac, &used),
                     7, "%s", line);
        cr_assert_eq(line[used], '\0', "%s", line);
        cr_assert_eq(strlen(strrchr(line, '.') + 1), 12, "%s: exact to the picosecond", line);
        r->busy_ps = (sim_time)s * SIM_SEC + frac;
    }
    free(text);
    return n;
}

/* A row of two nodes: two channels, east and west; each carries what its
 * sender sent plus a header a message (one worm each in delta.ini), and
 * is busy at least as long as those bytes take at the channel's rate. */
Test(observers, link_loads_of_two_nodes, .init = setup, .fini = teardown) {
    cr_assert_eq(mc.net.packet_bytes, 0, "one worm a message");
    static const char *const schemes[] = {"dpfl", "dpf", "direct"};
    for (size_t k = 0; k < sizeof schemes / sizeof schemes[0]; k++) {
        char csv[300];
        obs_request rq = {.links_csv = test_in_scratch(csv, sizeof csv, "links.csv")};
        comp_result res;
        run(&teapot, schemes[k], 1, 2, &rq, &res, NULL);
        link_row r[4];
        cr_assert_eq(read_links(csv, r, 4), 2, "%s", schemes[k]);
        cr_expect(r[0].fr == 0 && r[0].fc == 0 && r[0].tr == 0 && r[0].tc == 1, "east first");
        cr_expect(r[1].fr == 0 && r[1].fc == 1 && r[1].tr == 0 && r[1].tc == 0, "then west");
        for (int i = 0; i < 2; i++) {
            const comp_node_result *n = &res.nodes[i];
            unsigned long long wire = n->bytes_sent + mc.net.header_bytes * n->msgs_sent;
            cr_expect_gt(n->msgs_sent, 0, "%s node %d", schemes[k], i);
            cr_expect_eq(r[i].bytes, wire, "%s node %d: %llu vs %llu", schemes[k], i, r[i].bytes,
                         wire);
            cr_expect_geq(r[i].busy_ps, machine_stream_ps(wire, mc.net.channel_bandwidth),
                          "%s node %d: busy", schemes[k], i);
            cr_expect_leq(r[i].busy_ps, res.frame_ps, "%s node %d: busy", schemes[k], i);
        }
        comp_result_free(&res);
    }
}

/* A message observer between the run and the observers' own: counts what
 * every message puts on the wire times its hops, then passes everything
 * on; captures the channels itself too. */
typedef struct tap {
    const comp_observer *inner;
    comp_observer ob;
    int cols;
    uint64_t wire_hops, header;
    obs_links links;
    bool captured;
} tap;

static void tap_message(void *ud, const nx_event *ev) {
    tap *t = ud;
    if (ev->kind == NX_EV_SEND) {
        int dr = abs(ev->src / t->cols - ev->dst / t->cols);
        int dc = abs(ev->src % t->cols - ev->dst % t->cols);
        t->wire_hops += (ev->bytes + t->header) * (uint64_t)(dr + dc);
    }
    if (t->inner->messages) t->inner->messages(t->inner->ud, ev);
}

static void tap_network(void *ud, const net *n) {
    tap *t = ud;
    t->captured = obs_links_capture(&t->links, n) == 0;
    if (t->inner->network) t->inner->network(t->inner->ud, n);
}

/* Channel counts by hand; on bigger meshes, one CSV row a channel, and
 * the channels' bytes add up to every message's wire bytes (gsync's
 * header-only ones too) times its hops, as the run's own copy of the
 * channels says. */
Test(observers, link_loads_add_up_to_the_messages_hops, .init = setup, .fini = teardown) {
    cr_expect_eq(obs_links_count(1, 1), 0);
    cr_expect_eq(obs_links_count(1, 2), 2);
    cr_expect_eq(obs_links_count(2, 2), 8);
    cr_expect_eq(obs_links_count(2, 4), 20);
    cr_expect_eq(obs_links_count(16, 32), 1952);
    static const struct {
        const scene *s;
        const char *scheme;
        int rows, cols;
    } runs[] = {{&teapot, "dpfsl", 2, 4},
                {&tree, "dpfl", 4, 4},
                {&tree, "direct", 3, 3},
                {&teapot, "dpfs", 4, 2}};
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        char csv[300], trace[300], err[2048];
        obs_request rq = {.links_csv = test_in_scratch(csv, sizeof csv, "links.csv"),
                          .trace_path =
                              k % 2 ? test_in_scratch(trace, sizeof trace, "t.json") : NULL};
        int rows = runs[k].rows, cols = runs[k].cols;
        obs_run *o = obs_start(&rq, rows, cols);
        tap t = {.inner = obs_observer(o), .cols = cols, .header = mc.net.header_bytes};
        cr_assert_not_null(t.inner);
        t.ob = (comp_observer){
            .hooks = t.inner->hooks, .messages = tap_message, .network = tap_network, .ud = &t};
        comp_config cfg = {.s = runs[k].s,
                           .mc = &mc,
                           .rows = rows,
                           .cols = cols,
                           .scheme = runs[k].scheme,
                           .width = W,
                           .height = H,
                           .observe = &t.ob};
        comp_result res;
        cr_assert_eq(comp_run(&cfg, &res, NULL, err, sizeof err), COMP_OK, "%s", err);
        cr_assert(t.captured);
        cr_assert_eq(obs_finish(o, &cfg, &res, NULL, "tapped", err, sizeof err), 0, "%s", err);
        link_row r[64];
        int n = read_links(csv, r, 64);
        cr_expect_eq(n, obs_links_count(rows, cols), "%s", runs[k].scheme);
        unsigned long long sum = 0;
        for (int i = 0; i < n; i++) {
            sum += r[i].bytes;
            cr_expect_eq(abs(r[i].fr - r[i].tr) + abs(r[i].fc - r[i].tc), 1, "neighbours");
            int from = r[i].fr * cols + r[i].fc;
            mesh_port port = r[i].tc > r[i].fc   ? MESH_EAST
                             : r[i].tc < r[i].fc ? MESH_WEST
                             : r[i].tr > r[i].fr ? MESH_SOUTH
                                                 : MESH_NORTH;
            const net_channel_stats *c = &t.links.ch[mesh_channel(from, port)];
            cr_expect_eq(r[i].bytes, c->bytes, "%s row %d", runs[k].scheme, i);
            cr_expect_eq(r[i].busy_ps, c->busy_ps, "%s row %d", runs[k].scheme, i);
        }
        cr_expect_gt(sum, 0);
        cr_expect_eq(sum, t.wire_hops, "%s: %llu vs %llu", runs[k].scheme, sum,
                     (unsigned long long)t.wire_hops);
        obs_links_free(&t.links);
        obs_links_free(&t.links); /* safe to free again */
        comp_result_free(&res);
        obs_free(o);
    }
}

/* obs_mosaic_layout by hand: full-size tiles when they fit; the largest
 * tiles within a narrow width; -1 when nothing fits or the mesh or frame
 * is empty. */
Test(observers, mosaic_layout_by_hand) {
    int w, h, tw, th;
    /* 8 margin, 2 tiles of 96 and a 4 gap, 24 separation, a 96 frame */
    cr_assert_eq(obs_mosaic_layout(2, 2, 96, 96, 0, &w, &h, &tw, &th), 0);
    cr_expect(w == 332 && h == 212 && tw == 96 && th == 96, "%d %d %d %d", w, h, tw, th);
    /* within 200: 16 + 2 x 38 + 4 + 24 + 80 = 200 */
    cr_assert_eq(obs_mosaic_layout(2, 2, 96, 96, 200, &w, &h, &tw, &th), 0);
    cr_expect(w == 200 && h == 96 && tw == 38 && th == 38, "%d %d %d %d", w, h, tw, th);
    /* one node, a 2:1 frame: 16 + 64 + 24 + 64 = 168 by 16 + 32 */
    cr_assert_eq(obs_mosaic_layout(1, 1, 64, 32, 1000, &w, &h, &tw, &th), 0);
    cr_expect(w == 168 && h == 48 && tw == 64 && th == 32, "%d %d %d %d", w, h, tw, th);
    cr_expect_eq(obs_mosaic_layout(2, 2, 96, 96, 40, &w, &h, &tw, &th), -1);
    cr_expect_eq(obs_mosaic_layout(16, 32, 512, 512, 100, &w, &h, &tw, &th), -1);
    cr_expect_eq(obs_mosaic_layout(0, 2, 96, 96, 0, &w, &h, &tw, &th), -1);
    cr_expect_eq(obs_mosaic_layout(2, 2, 0, 96, 0, &w, &h, &tw, &th), -1);
    /* the default width holds the paper's 512 nodes */
    cr_assert_eq(obs_mosaic_layout(16, 32, 512, 512, 0, &w, &h, &tw, &th), 0);
    cr_expect_leq(w, OBS_MOSAIC_DEFAULT_WIDTH);
    cr_expect_gt(tw, 0);
}

/* 0..255 of a background component, as the picture writers round it. */
static uint8_t byte_of(float v) {
    if (!(v > 0)) return 0;
    if (v >= 1) return 255;
    return (uint8_t)(v * 255.0f + 0.5f);
}

/* The RGB of pixel (x, y) of frame f, background where nobody drew. */
static void frame_rgb(const rast_frame *f, const scene *s, int x, int y, uint8_t out[3]) {
    size_t i = (size_t)y * (size_t)f->stride + (size_t)x;
    if (f->key[i] == RAST_KEY_EMPTY) {
        for (int k = 0; k < 3; k++) out[k] = byte_of(s->background[k]);
        return;
    }
    for (int k = 0; k < 3; k++) out[k] = (uint8_t)(f->color[i] >> (8 * k));
}

/* The mosaic at full tile size: one node's tile is the frame itself, and
 * so is the frame beside it; with four nodes every drawn pixel of the
 * frame is that pixel of some node's tile, and where the frame is empty
 * every tile is background. obs_mosaic_run_write draws the same picture;
 * a frame that is not a full one is refused. */
Test(observers, the_mosaic_shows_the_nodes_and_the_frame, .init = setup, .fini = teardown) {
    char path[300], err[512];
    test_in_scratch(path, sizeof path, "mosaic.png");
    for (int mesh = 1; mesh <= 2; mesh++) {
        comp_result res;
        rast_frame img;
        run(&teapot, "dpfl", mesh, mesh, NULL, &res, &img);
        comp_result_free(&res);
        rast_ctx *ctx = rast_prepare(&teapot, W, H, err, sizeof err);
        cr_assert_not_null(ctx, "%s", err);
        cr_assert_eq(
            obs_mosaic_write(&teapot, ctx, mesh, mesh, 0, &img, 1000, path, err, sizeof err), 0,
            "%s", err);
        int w, h, lw, lh, tw, th;
        cr_assert_eq(obs_mosaic_layout(mesh, mesh, W, H, 1000, &lw, &lh, &tw, &th), 0);
        cr_assert_eq(tw, W, "full-size tiles");
        uint8_t *rgb = NULL;
        cr_assert_eq(img_read_png(path, &w, &h, &rgb, err, sizeof err), 0, "%s", err);
        cr_assert(w == lw && h == lh, "%dx%d vs %dx%d", w, h, lw, lh);
        cr_expect(rgb[0] == 0x60 && rgb[1] == 0x60 && rgb[2] == 0x60, "the grey canvas");
        int gw = mesh * W + (mesh - 1) * 4, fx = 8 + gw + 24;
        int gh = mesh * H + (mesh - 1) * 4, fy = 8 + (gh - H) / 2;
        int bad_final = 0, bad_tiles = 0, drawn = 0, bad_labels = 0;
        /* each tile's corner holds its node's number, on a dark box */
        int scale = H / 42 < 1 ? 1 : H / 42 > 4 ? 4 : H / 42, label_w[4], label_h[4];
        for (int r = 0; r < mesh * mesh; r++) {
            obs_digits_size(r, scale, &label_w[r], &label_h[r]);
            int ox = 8 + (r % mesh) * (W + 4), oy = 8 + (r / mesh) * (H + 4);
            const uint8_t *corner = rgb + ((size_t)oy * w + (size_t)ox) * 3;
            bad_labels += corner[0] != 0x20 || corner[1] != 0x20 || corner[2] != 0x20;
        }
        cr_expect_eq(bad_labels, 0, "%dx%d: every tile labelled", mesh, mesh);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                uint8_t want[3];
                frame_rgb(&img, &teapot, x, y, want);
                const uint8_t *fin = rgb + ((size_t)(fy + y) * w + (size_t)(fx + x)) * 3;
                bad_final += memcmp(fin, want, 3) != 0;
                bool empty = img.key[(size_t)y * img.stride + x] == RAST_KEY_EMPTY;
                drawn += !empty;
                int found = 0, background = 0;
                uint8_t bg[3];
                for (int k = 0; k < 3; k++) bg[k] = byte_of(teapot.background[k]);
                int shown = 0; /* tiles whose label does not cover (x, y) */
                for (int r = 0; r < mesh * mesh; r++) {
                    if (x < label_w[r] && y < label_h[r]) continue;
                    int ox = 8 + (r % mesh) * (W + 4), oy = 8 + (r / mesh) * (H + 4);
                    const uint8_t *t = rgb + ((size_t)(oy + y) * w + (size_t)(ox + x)) * 3;
                    found += !memcmp(t, want, 3);
                    background += !memcmp(t, bg, 3);
                    shown++;
                }
                if (shown && (empty ? background != shown : !found)) bad_tiles++;
            }
        cr_expect(drawn > 0 && drawn < W * H, "%d pixels drawn", drawn);
        cr_expect_eq(bad_final, 0, "%dx%d: the frame beside the tiles", mesh, mesh);
        cr_expect_eq(bad_tiles, 0, "%dx%d: the tiles", mesh, mesh);
        free(rgb);

        /* the same picture from obs_mosaic_run_write, the scene's view at W x H */
        scene small = teapot;
        small.view.width = W;
        small.view.height = H;
        char again[300];
        test_in_scratch(again, sizeof again, "again.png");
        cr_assert_eq(
            obs_mosaic_run_write(&small, &mc, "dpfl", mesh, mesh, 1000, again, err, sizeof err), 0,
            "%s", err);
        char *a = slurp(path), *b = slurp(again);
        struct stat sa, sb;
        cr_assert_eq(stat(path, &sa), 0);
        cr_assert_eq(stat(again, &sb), 0);
        cr_expect(sa.st_size == sb.st_size && !memcmp(a, b, (size_t)sa.st_size),
                  "%dx%d: the same PNG", mesh, mesh);
        free(a);
        free(b);

        /* a frame of another size is no full frame of this context */
        rast_frame other;
        cr_assert_eq(rast_frame_init(&other, W / 2, H), 0);
        err[0] = '\0';
        cr_expect_eq(
            obs_mosaic_write(&teapot, ctx, mesh, mesh, 0, &other, 1000, path, err, sizeof err), -1);
        cr_expect(strstr(err, "not a full"), "%s", err);
        rast_frame_free(&other);
        rast_ctx_free(ctx);
        rast_frame_free(&img);
    }
}

/* The text of "name": value in a JSON object, up to the next comma or
 * brace (static buffer); NULL when the key is missing. */
static const char *json_field(const char *text, const char *name) {
    static char buf[512];
    char key[64];
    snprintf(key, sizeof key, "\"%s\": ", name);
    const char *p = strstr(text, key);
    if (!p) return NULL;
    p += strlen(key);
    size_t n = *p == '"' ? strcspn(p + 1, "\"") + 2 : strcspn(p, ",}");
    snprintf(buf, sizeof buf, "%.*s", (int)n, p);
    return buf;
}

/* obs_result_json: one valid JSON object with the run's numbers; a run
 * that does not fit says so and why. */
Test(observers, the_result_json_holds_the_runs_numbers, .init = setup, .fini = teardown) {
    for (int fit = 1; fit >= 0; fit--) {
        machine_config m = mc;
        char err[512], v[64];
        if (!fit) {
            snprintf(v, sizeof v, "%llu",
                     (unsigned long long)(mc.mem.node_bytes - mc.mem.reserve_bytes - 1000));
            cr_assert_eq(machine_config_set(&m, "memory.program_bytes", v, "test", err, sizeof err),
                         0, "%s", err);
        }
        comp_config cfg = {.s = &teapot,
                           .mc = &m,
                           .rows = 2,
                           .cols = 2,
                           .scheme = "dpfsl",
                           .width = W,
                           .height = H,
                           .want_image = true};
        comp_result r;
        rast_frame img;
        cr_assert_eq(comp_run(&cfg, &r, &img, err, sizeof err), COMP_OK, "%s", err);
        cr_assert_eq(r.fits, (bool)fit);
        char *text = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&text, &len);
        obs_result_json(f, &teapot, &m, "dpfsl", &r, &img, 1.5, 12.25);
        fclose(f);
        cr_expect(json_valid(text), "%s", text);
        cr_expect_eq(text[len - 1], '\n');
        uint64_t peak = 0;
        for (int i = 0; i < r.procs; i++)
            if (r.nodes[i].mem_peak > peak) peak = r.nodes[i].mem_peak;
        char hash[40], machine[1200];
        snprintf(hash, sizeof hash, "\"%016llx\"", (unsigned long long)rast_frame_hash(&img));
        char *mq = NULL;
        size_t mlen = 0;
        FILE *mf = open_memstream(&mq, &mlen);
        io_json_string(mf, m.name);
        fclose(mf);
        snprintf(machine, sizeof machine, "%s", mq);
        free(mq);
        const struct {
            const char *key;
            long long want;
        } ints[] = {{"triangles", (long long)r.ntris},
                    {"procs", 4},
                    {"width", W},
                    {"height", H},
                    {"frame_ps", r.frame_ps},
                    {"render_ps", r.render_ps},
                    {"compose_ps", r.compose_ps},
                    {"idle_ps", r.idle_ps},
                    {"slowest_node", r.slowest},
                    {"messages", (long long)r.messages},
                    {"bytes", (long long)r.bytes},
                    {"events", (long long)r.events},
                    {"pix_merged", (long long)r.total.r.pix_merged},
                    {"polls", (long long)r.total.polls},
                    {"node_mem_peak", (long long)peak}};
        for (size_t k = 0; k < sizeof ints / sizeof ints[0]; k++) {
            const char *got = json_field(text, ints[k].key);
            cr_expect_not_null(got, "%s missing", ints[k].key);
            if (got) cr_expect_eq(strtoll(got, NULL, 10), ints[k].want, "%s: %s", ints[k].key, got);
        }
        const struct {
            const char *key;
            double want;
        } nums[] = {{"frame_s", (double)r.frame_ps / 1e12},
                    {"compose_max_s", (double)r.compose_max_ps / 1e12},
                    {"tri_per_s", (double)r.ntris / ((double)r.frame_ps / 1e12)},
                    {"wall_s", 1.5},
                    {"host_peak_rss_mb", 12.25}};
        for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++) {
            const char *got = json_field(text, nums[k].key);
            cr_expect_not_null(got, "%s missing", nums[k].key);
            if (got) cr_expect_eq(strtod(got, NULL), nums[k].want, "%s: %s", nums[k].key, got);
        }
        const struct {
            const char *key, *want;
        } strs[] = {{"scene", "\"teapot\""}, {"mesh", "\"2x2\""},
                    {"scheme", "\"dpfsl\""}, {"frame_hash", hash},
                    {"machine", machine},    {"fits", fit ? "true" : "false"}};
        for (size_t k = 0; k < sizeof strs / sizeof strs[0]; k++) {
            const char *got = json_field(text, strs[k].key);
            cr_expect_not_null(got, "%s missing", strs[k].key);
            if (got) cr_expect_str_eq(got, strs[k].want, "%s", strs[k].key);
        }
        cr_expect(!strncmp(text, "{\"scene\": ", 10), "%s", text);
        const char *why = json_field(text, "does_not_fit");
        if (fit) {
            cr_expect_null(why, "%s", text);
        } else {
            cr_expect_not_null(why, "%s", text);
            if (why) {
                char want[400];
                snprintf(want, sizeof want, "\"%s\"", r.does_not_fit);
                cr_expect_str_eq(why, want);
                cr_expect_gt(strlen(why), 2);
            }
        }
        free(text);
        rast_frame_free(&img);
        comp_result_free(&r);
    }
}

/* A failure's message: the path first, then why. */
static void expect_no_dir(const char *err, const char *path, const char *what) {
    cr_expect(!strncmp(err, path, strlen(path)) && strstr(err, "No such file or directory"),
              "%s: %s", what, err);
}

/* A file in a directory that does not exist: every writer fails with a
 * message naming it, and nothing is left behind (not even the
 * directory). */
Test(observers, a_file_in_a_missing_directory_fails_cleanly, .init = setup, .fini = teardown,
     .timeout = 30) {
    char path[320], missing[300], err[2048];
    test_in_scratch(missing, sizeof missing, "missing");
    snprintf(path, sizeof path, "%s/out", missing);
    comp_result res;
    rast_frame img;
    /* run watched by a trace and the links, written nowhere yet */
    obs_trace *t = obs_trace_new(2, 2, 0);
    cr_assert_not_null(t);
    obs_links l = {0};
    obs_request rq = {.links_csv = "unused"};
    obs_run *o = obs_start(&rq, 2, 2);
    tap tp = {.inner = obs_observer(o), .cols = 2};
    tp.ob = (comp_observer){
        .hooks = obs_trace_hooks(t), .messages = tap_message, .network = tap_network, .ud = &tp};
    comp_config cfg = {.s = &teapot,
                       .mc = &mc,
                       .rows = 2,
                       .cols = 2,
                       .scheme = "dpfsl",
                       .width = W,
                       .height = H,
                       .want_image = true,
                       .observe = &tp.ob};
    cr_assert_eq(comp_run(&cfg, &res, &img, err, sizeof err), COMP_OK, "%s", err);
    cr_assert(tp.captured);
    l = tp.links;
    rast_ctx *ctx = rast_prepare(&teapot, W, H, err, sizeof err);
    cr_assert_not_null(ctx);

    err[0] = '\0';
    cr_expect_eq(obs_trace_write(t, &res, "x", NULL, path, err, sizeof err), -1);
    expect_no_dir(err, path, "trace");
    err[0] = '\0';
    cr_expect_eq(obs_timeline_write(t, &res, "x", NULL, path, err, sizeof err), -1);
    expect_no_dir(err, path, "timeline");
    err[0] = '\0';
    cr_expect_eq(obs_links_write_csv(&l, path, err, sizeof err), -1);
    expect_no_dir(err, path, "links csv");
    err[0] = '\0';
    cr_expect_eq(obs_links_write_png(&l, OBS_LINKS_BYTES, "x", path, err, sizeof err), -1);
    expect_no_dir(err, path, "links png");
    err[0] = '\0';
    cr_expect_eq(obs_mosaic_write(&teapot, ctx, 2, 2, 0, &img, 0, path, err, sizeof err), -1);
    expect_no_dir(err, path, "mosaic");
    err[0] = '\0';
    cr_expect_eq(obs_mosaic_run_write(&teapot, &mc, "dpfl", 2, 2, 0, path, err, sizeof err), -1);
    expect_no_dir(err, path, "mosaic run");
    /* through obs_finish: its first failure */
    obs_request all = {.trace_path = path, .links_csv = path};
    obs_run *o2 = obs_start(&all, 2, 2);
    comp_config cfg2 = cfg;
    cfg2.observe = obs_observer(o2);
    cfg2.want_image = false;
    comp_result res2;
    cr_assert_eq(comp_run(&cfg2, &res2, NULL, err, sizeof err), COMP_OK, "%s", err);
    err[0] = '\0';
    cr_expect_eq(obs_finish(o2, &cfg2, &res2, &img, "x", err, sizeof err), -1);
    expect_no_dir(err, path, "finish");
    obs_free(o2);
    comp_result_free(&res2);

    struct stat st;
    cr_expect_neq(stat(missing, &st), 0, "no directory made");
    cr_expect_eq(test_scratch_entries(), 0, "nothing left behind");

    /* and the same writers into the directory once it exists */
    cr_assert_eq(mkdir(missing, 0777), 0);
    cr_expect_eq(obs_trace_write(t, &res, "x", NULL, path, err, sizeof err), 0, "%s", err);
    cr_expect_eq(obs_links_write_csv(&l, path, err, sizeof err), 0, "%s", err);
    rast_ctx_free(ctx);
    obs_links_free(&l);
    obs_free(o);
    obs_trace_free(t);
    rast_frame_free(&img);
    comp_result_free(&res);
}

/* What obs_progress printed on stderr while `seconds` passed, or "". */
static const char *progress_after(double seconds) {
    static char text[1024];
    int fds[2];
    cr_assert_eq(pipe(fds), 0);
    fflush(stderr);
    int saved = dup(STDERR_FILENO);
    dup2(fds[1], STDERR_FILENO);
    obs_progress p;
    obs_progress_begin(&p, "--timeline", "F.png");
    struct timespec left = {(time_t)seconds, (long)((seconds - (time_t)seconds) * 1e9)};
    while (nanosleep(&left, &left) != 0) {} /* the timer's signal cuts a sleep short */
    obs_progress_end(&p);
    fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
    close(fds[1]);
    ssize_t n = read(fds[0], text, sizeof text - 1);
    close(fds[0]);
    text[n > 0 ? n : 0] = '\0';
    return text;
}

Test(observers, a_step_over_a_second_says_so) {
    const char *quiet = progress_after(0.05);
    cr_expect_str_eq(quiet, "", "a short step prints nothing");
    const char *said = progress_after(1.3);
    cr_expect(strstr(said, "deltasim: --timeline F.png: writing...\n"), "%s", said);
    cr_expect(strstr(said, "deltasim: --timeline F.png: done in 1."), "%s", said);
}
