/* trace.c: the Chrome trace event writer of `deltasim run --trace`
 * (observers.h). Collects records from the engine's hooks and the machine's
 * message observer while the frame runs, then sorts each track by time
 * and writes the JSON once the frame is over.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/gzip.h"
#include "io/json.h"
#include "io/outfile.h"
#include "observers/trace_int.h"

/* The categories' names, for the note of what a cap left out. */
static const char *const cat_names[NCAT] = {"state slices", "NX call slices", "counters",
                                            "iprobe instants", "message flows"};

/* FNV-1a of a string. */
static uint64_t str_hash(const char *s) {
    uint64_t h = 1469598103934665603ULL;
    for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ULL;
    return h;
}

/* Double the string hash table; -1 out of memory. */
static int table_grow(obs_trace *t) {
    size_t cap = t->table_cap ? t->table_cap * 2 : 256;
    uint32_t *tab = calloc(cap, sizeof *tab);
    if (!tab) return -1;
    for (size_t i = 0; i < t->nstr; i++) {
        size_t h = str_hash(t->arena + t->offs[i]) & (cap - 1);
        while (tab[h]) h = (h + 1) & (cap - 1);
        tab[h] = (uint32_t)i + 1;
    }
    free(t->table);
    t->table = tab;
    t->table_cap = cap;
    return 0;
}

/* The index of string s (copied on first sight); 0 ("?") out of memory. */
uint32_t obs_trace_intern(obs_trace *t, const char *s) {
    if (t->nstr * 2 >= t->table_cap && table_grow(t)) goto oom;
    size_t h = str_hash(s) & (t->table_cap - 1);
    for (; t->table[h]; h = (h + 1) & (t->table_cap - 1))
        if (!strcmp(t->arena + t->offs[t->table[h] - 1], s)) return t->table[h] - 1;
    size_t len = strlen(s) + 1;
    if (t->alen + len > t->acap) {
        size_t cap = t->acap ? t->acap * 2 : 4096;
        while (cap < t->alen + len) cap *= 2;
        char *a = realloc(t->arena, cap);
        if (!a) goto oom;
        t->arena = a;
        t->acap = cap;
    }
    if (t->nstr == t->offs_cap) {
        size_t cap = t->offs_cap ? t->offs_cap * 2 : 64;
        uint32_t *o = realloc(t->offs, cap * sizeof *o);
        if (!o) goto oom;
        t->offs = o;
        t->offs_cap = cap;
    }
    memcpy(t->arena + t->alen, s, len);
    t->offs[t->nstr] = (uint32_t)t->alen;
    t->alen += len;
    t->table[h] = (uint32_t)++t->nstr;
    return (uint32_t)t->nstr - 1;
oom:
    t->oom = true;
    return 0;
}

/* The index of a static state label, through a small pointer cache. */
static uint32_t label_index(obs_trace *t, const char *label) {
    for (int i = 0; i < t->nlabels; i++)
        if (t->label_ptr[i] == label) return t->label_idx[i];
    uint32_t k = obs_trace_intern(t, label);
    if (t->nlabels < LABEL_CACHE) {
        t->label_ptr[t->nlabels] = label;
        t->label_idx[t->nlabels++] = k;
    }
    return k;
}

/* Append a record to its category (counted as dropped beyond the cap). */
static void push(obs_trace *t, int cat, trec r) {
    trec_list *l = &t->cat[cat];
    if (l->n >= t->max) {
        l->dropped++;
        return;
    }
    if (l->n == l->cap) {
        size_t cap = l->cap ? l->cap * 2 : 1024;
        if (cap > t->max) cap = (size_t)t->max;
        trec *v = realloc(l->v, cap * sizeof *v);
        if (!v) {
            t->oom = true;
            l->dropped++;
            return;
        }
        l->v = v;
        l->cap = cap;
    }
    r.cat = (uint8_t)cat;
    r.seq = (uint32_t)l->n;
    l->v[l->n++] = r;
}

/* Record a node's last NX wait, if it is over and took time. */
static void flush_call(obs_trace *t, int rank) {
    obs_trace_node *ns = &t->nodes[rank];
    if (ns->call == CALL_DONE && ns->call_t1 > ns->call_t0)
        push(t, C_CALL,
             (trec){.t = ns->call_t0,
                    .dur = ns->call_t1 - ns->call_t0,
                    .node = rank,
                    .str = ns->why,
                    .kind = K_CALL});
    ns->call = CALL_NONE;
}

/* Close a node's state slice at time `at`. */
static void close_state(obs_trace *t, int rank, sim_time at) {
    obs_trace_node *ns = &t->nodes[rank];
    if (ns->in_state && at > ns->since)
        push(t, C_STATE,
             (trec){.t = ns->since,
                    .dur = at - ns->since,
                    .node = rank,
                    .str = ns->label,
                    .kind = K_STATE});
    ns->in_state = false;
}

/* The rank of a process (spawned in rank order), or -1. */
static int rank_of(const obs_trace *t, const sim_proc *p) {
    int r = sim_proc_index(p);
    return r >= 0 && r < t->procs ? r : -1;
}

/* Hook: a node enters a state. */
static void on_state(void *ud, const sim_proc *p, sim_time at, const char *label) {
    obs_trace *t = ud;
    int r = rank_of(t, p);
    if (r < 0) return;
    obs_trace_node *ns = &t->nodes[r];
    uint32_t k = label_index(t, label);
    if (ns->in_state && ns->label == k) return;
    flush_call(t, r);
    close_state(t, r, at);
    ns->in_state = true;
    ns->label = k;
    ns->since = at;
}

/* Hook: a node starts waiting; a wait that resumes the one just ended
 * (the same reason, no time between) extends it. */
static void on_block(void *ud, const sim_proc *p, sim_time at, const char *why) {
    obs_trace *t = ud;
    int r = rank_of(t, p);
    if (r < 0) return;
    obs_trace_node *ns = &t->nodes[r];
    uint32_t k = obs_trace_intern(t, why ? why : "wait");
    if (ns->call == CALL_DONE && ns->why == k && ns->call_t1 == at) {
        ns->call = CALL_BLOCKED;
        return;
    }
    flush_call(t, r);
    ns->call = CALL_BLOCKED;
    ns->why = k;
    ns->call_t0 = ns->call_t1 = at;
}

/* Hook: a node resumes. */
static void on_unblock(void *ud, const sim_proc *p, sim_time at, bool signalled) {
    obs_trace *t = ud;
    (void)signalled;
    int r = rank_of(t, p);
    if (r < 0 || t->nodes[r].call != CALL_BLOCKED) return;
    t->nodes[r].call = CALL_DONE;
    t->nodes[r].call_t1 = at;
}

/* Record the bytes-in-flight counter at time `at` (one sample per time). */
static void counter(obs_trace *t, sim_time at) {
    trec_list *l = &t->cat[C_COUNTER];
    if (l->n && l->v[l->n - 1].t == at) {
        l->v[l->n - 1].dur = (sim_time)t->in_flight;
        return;
    }
    push(t, C_COUNTER,
         (trec){.t = at, .dur = (sim_time)t->in_flight, .node = -1, .kind = K_COUNTER});
}

/* See observers.h. gsync's header-only messages are left out. */
void obs_trace_message(void *ud, const nx_event *ev) {
    obs_trace *t = ud;
    if (ev->sys || ev->src < 0 || ev->src >= t->procs || ev->dst < 0 || ev->dst >= t->procs) return;
    switch (ev->kind) {
    case NX_EV_SEND:
        push(t, C_FLOW,
             (trec){.t = ev->t,
                    .dur = (sim_time)ev->bytes,
                    .id = ev->msg,
                    .node = ev->src,
                    .peer = ev->dst,
                    .kind = K_FLOW_S});
        t->in_flight += ev->bytes;
        counter(t, ev->t);
        break;
    case NX_EV_ARRIVE:
        t->in_flight -= ev->bytes;
        counter(t, ev->t);
        break;
    case NX_EV_RECV:
        push(t, C_FLOW,
             (trec){.t = ev->t,
                    .dur = (sim_time)ev->bytes,
                    .id = ev->msg,
                    .node = ev->dst,
                    .peer = ev->src,
                    .kind = K_FLOW_F});
        break;
    case NX_EV_PROBE:
        push(t, C_INSTANT,
             (trec){.t = ev->t,
                    .dur = (sim_time)ev->bytes,
                    .node = ev->dst,
                    .peer = ev->src,
                    .kind = K_INSTANT});
        break;
    }
}

/* See observers.h. */
obs_trace *obs_trace_new(int rows, int cols, uint64_t max_events) {
    obs_trace *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    t->rows = rows;
    t->cols = cols;
    t->procs = rows * cols;
    t->max = max_events ? max_events : OBS_TRACE_DEFAULT_MAX;
    if (t->max > UINT32_MAX) t->max = UINT32_MAX;
    t->nodes = calloc((size_t)t->procs, sizeof *t->nodes);
    if (!t->nodes) {
        free(t);
        return NULL;
    }
    t->hooks = (sim_hooks){.ud = t, .state = on_state, .block = on_block, .unblock = on_unblock};
    return t;
}

/* Free everything the collector holds. */
void obs_trace_free(obs_trace *t) {
    if (!t) return;
    for (int c = 0; c < NCAT; c++) free(t->cat[c].v);
    free(t->nodes);
    free(t->arena);
    free(t->offs);
    free(t->table);
    free(t);
}

const sim_hooks *obs_trace_hooks(obs_trace *t) { return &t->hooks; }

/* One line of the written trace: a slice's begin or end, or a point
 * event. Slices are written as "B"/"E" pairs, not "X" events with a
 * duration: a viewer adds ts + dur in floating point, which can land a
 * hair after the next slice's start and nest it inside; a pair repeats
 * the exact same timestamp text, so slices nest or touch exactly. */
typedef struct emit {
    const trec *r;
    sim_time t;
    uint8_t phase; /* EM_END, EM_BEGIN, EM_POINT: order at one time */
} emit;
enum { EM_END = 0, EM_BEGIN = 1, EM_POINT = 2 };

/* Order of a track's lines: by time; at one time the ends first (the
 * innermost, i.e. latest begun, first), then the begins (the outermost,
 * i.e. longest, first), then points; then by category and recording
 * order. The network track goes last. */
static int emit_cmp(const void *pa, const void *pb) {
    const emit *x = pa, *y = pb;
    const trec *a = x->r, *b = y->r;
    long na = a->node < 0 ? INT32_MAX : a->node, nb = b->node < 0 ? INT32_MAX : b->node;
    if (na != nb) return na < nb ? -1 : 1;
    if (x->t != y->t) return x->t < y->t ? -1 : 1;
    if (x->phase != y->phase) return x->phase < y->phase ? -1 : 1;
    if (x->phase == EM_END && a->t != b->t) return a->t > b->t ? -1 : 1;
    if (x->phase == EM_BEGIN && a->dur != b->dur) return a->dur > b->dur ? -1 : 1;
    if (a->cat != b->cat) return a->cat < b->cat ? -1 : 1;
    return a->seq < b->seq ? -1 : a->seq > b->seq;
}

/* Microseconds of a picosecond count, exactly ("12.345678"). */
static void put_us(FILE *f, sim_time ps) {
    fprintf(f, "%" PRId64 ".%06" PRId64, ps / 1000000, ps % 1000000);
}

/* Colour names of Chrome's viewer for the state slices. */
static const char *state_cname(const char *label) {
    if (!strcmp(label, "render")) return "thread_state_running";
    if (!strcmp(label, "compose")) return "thread_state_iowait";
    return "thread_state_sleeping";
}

/* The NX call a wait reason names: its leading word ("crecv(...)"). */
static void call_name(const char *why, char *buf, size_t len) {
    size_t n = strcspn(why, "( ");
    if (n >= len) n = len - 1;
    memcpy(buf, why, n);
    buf[n] = '\0';
}

/* Write one line of the trace. */
static void put_event(FILE *f, const obs_trace *t, const emit *e) {
    const trec *r = e->r;
    const char *s = t->arena ? t->arena + t->offs[r->str] : "?";
    int pid = r->node < 0 ? t->rows : r->node / t->cols;
    int tid = r->node < 0 ? 0 : r->node;
    fprintf(f, "{\"pid\":%d,\"tid\":%d,\"ts\":", pid, tid);
    put_us(f, e->t);
    char name[32];
    if (r->kind == K_CALL) call_name(s, name, sizeof name);
    const char *sname = r->kind == K_CALL ? name : s;
    if (e->phase == EM_END) {
        /* name and category again: some viewers pair E with B by them */
        fprintf(f, ",\"ph\":\"E\",\"cat\":\"%s\",\"name\":", r->kind == K_CALL ? "nx" : "state");
        io_json_string(f, sname);
        fputc('}', f);
        return;
    }
    switch (r->kind) {
    case K_STATE:
        fputs(",\"ph\":\"B\",\"cat\":\"state\",\"name\":", f);
        io_json_string(f, s);
        fprintf(f, ",\"cname\":\"%s\"}", state_cname(s));
        break;
    case K_CALL: {
        fputs(",\"ph\":\"B\",\"cat\":\"nx\",\"name\":", f);
        io_json_string(f, name);
        fputs(",\"args\":{\"wait\":", f);
        io_json_string(f, s);
        fputs("}}", f);
        break;
    }
    case K_COUNTER:
        fprintf(f, ",\"ph\":\"C\",\"name\":\"bytes in flight\",\"args\":{\"bytes\":%" PRId64 "}}",
                r->dur);
        break;
    case K_INSTANT:
        fprintf(f,
                ",\"ph\":\"i\",\"s\":\"t\",\"cat\":\"nx\",\"name\":\"iprobe found\","
                "\"args\":{\"from\":%d,\"bytes\":%" PRId64 "}}",
                r->peer, r->dur);
        break;
    case K_FLOW_S:
        fprintf(f,
                ",\"ph\":\"s\",\"id\":%" PRIu64 ",\"cat\":\"msg\",\"name\":\"message\","
                "\"args\":{\"to\":%d,\"bytes\":%" PRId64 "}}",
                r->id, r->peer, r->dur);
        break;
    case K_FLOW_F:
        fprintf(f,
                ",\"ph\":\"f\",\"bp\":\"e\",\"id\":%" PRIu64 ",\"cat\":\"msg\","
                "\"name\":\"message\"}",
                r->id);
        break;
    }
}

/* Close every node's slices at its finish and add its idle slice to the
 * end of the frame. */
void obs_trace_finish(obs_trace *t, const comp_result *res) {
    if (t->finished) return;
    t->finished = true;
    uint32_t idle = obs_trace_intern(t, "idle");
    for (int i = 0; i < t->procs && i < res->procs; i++) {
        sim_time end = res->nodes[i].finish_ps;
        if (t->nodes[i].call == CALL_BLOCKED) { /* cannot happen in a finished run */
            t->nodes[i].call = CALL_DONE;
            t->nodes[i].call_t1 = end;
        }
        flush_call(t, i);
        close_state(t, i, end);
        if (res->frame_ps > end)
            push(
                t, C_STATE,
                (trec){
                    .t = end, .dur = res->frame_ps - end, .node = i, .str = idle, .kind = K_STATE});
    }
}

/* A window of the trace: [from, to) ps, and the message numbers whose
 * send and arrival both fall in it (a flow is kept whole or not at all). */
typedef struct trace_window {
    sim_time from, to;
    uint64_t *whole; /* sorted */
    size_t nwhole;
} trace_window;

/* Compare two message numbers (qsort, bsearch). */
static int id_cmp(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Whether r shows in w: a slice that overlaps it, a point inside it, a
 * flow end whose message is whole in it. */
static bool shows(const trace_window *w, const trec *r) {
    if (r->kind == K_STATE || r->kind == K_CALL) return r->t < w->to && r->t + r->dur > w->from;
    if (r->t < w->from || r->t >= w->to) return false;
    if (r->kind != K_FLOW_S && r->kind != K_FLOW_F) return true;
    return bsearch(&r->id, w->whole, w->nwhole, sizeof *w->whole, id_cmp) != NULL;
}

/* Set up w for [from, to) (to 0: to the end of time) over t's flows: the
 * messages both of whose ends are inside. 0, or -1 out of memory. */
static int window_init(trace_window *w, const obs_trace *t, const sim_time span[2]) {
    *w = (trace_window){.from = span ? span[0] : 0, .to = span && span[1] ? span[1] : INT64_MAX};
    const trec_list *fl = &t->cat[C_FLOW];
    uint64_t *sent = malloc((fl->n + 1) * sizeof *sent);
    w->whole = malloc((fl->n + 1) * sizeof *w->whole);
    if (!sent || !w->whole) {
        free(sent);
        free(w->whole);
        return -1;
    }
    size_t ns = 0;
    for (size_t i = 0; i < fl->n; i++)
        if (fl->v[i].kind == K_FLOW_S && fl->v[i].t >= w->from && fl->v[i].t < w->to)
            sent[ns++] = fl->v[i].id;
    qsort(sent, ns, sizeof *sent, id_cmp);
    for (size_t i = 0; i < fl->n; i++)
        if (fl->v[i].kind == K_FLOW_F && fl->v[i].t >= w->from && fl->v[i].t < w->to &&
            bsearch(&fl->v[i].id, sent, ns, sizeof *sent, id_cmp))
            w->whole[w->nwhole++] = fl->v[i].id;
    qsort(w->whole, w->nwhole, sizeof *w->whole, id_cmp);
    free(sent);
    return 0;
}

static int write_trace(obs_trace *t, const comp_result *res, const char *label,
                       const trace_window *w, const char *path, char *err, size_t errlen);

/* See observers.h. */
int obs_trace_write(obs_trace *t, const comp_result *res, const char *label,
                    const sim_time window[2], const char *path, char *err, size_t errlen) {
    obs_trace_finish(t, res);
    trace_window w;
    if (t->oom || window_init(&w, t, window)) {
        snprintf(err, errlen, "%s: out of memory collecting the trace", path);
        return -1;
    }
    int rc = write_trace(t, res, label, &w, path, err, errlen);
    free(w.whole);
    return rc;
}

/* Write the events of t that show in w to path. 0 or -1. */
static int write_trace(obs_trace *t, const comp_result *res, const char *label,
                       const trace_window *w, const char *path, char *err, size_t errlen) {
    uint64_t shown[NCAT] = {0}; /* per category, the events the window keeps */
    for (int c = 0; c < NCAT; c++)
        for (size_t i = 0; i < t->cat[c].n; i++) shown[c] += shows(w, &t->cat[c].v[i]);
    uint64_t meta = 2 * (uint64_t)t->rows + 2 * (uint64_t)t->procs + 2;
    uint64_t total = meta + shown[C_STATE];
    bool keep[NCAT] = {true};
    char left[256] = "";
    uint64_t left_n = 0;
    uint64_t all_n = meta;
    for (int c = 0; c < NCAT; c++) all_n += shown[c] + t->cat[c].dropped;
    /* keep order: NX calls, counters, instants, flows (flows go first) */
    for (int c = C_CALL; c < NCAT; c++) {
        uint64_t n = shown[c] + t->cat[c].dropped;
        keep[c] = !t->cat[c].dropped && total + n <= t->max;
        if (keep[c]) total += n;
    }
    for (int c = NCAT - 1; c > C_STATE; c--)
        if (!keep[c] && shown[c] + t->cat[c].dropped) {
            size_t l = strlen(left);
            snprintf(left + l, sizeof left - l, "%s%s", l ? ", " : "", cat_names[c]);
            left_n += shown[c] + t->cat[c].dropped;
        }
    if (left_n)
        fprintf(stderr,
                "deltasim: trace: %" PRIu64 " events would exceed the cap of %" PRIu64
                " (--trace-max): left out %s (%" PRIu64 " events)\n",
                all_n, t->max, left, left_n);
    if (t->cat[C_STATE].dropped)
        fprintf(stderr,
                "deltasim: trace: the cap of %" PRIu64 " also cut %" PRIu64
                " state slices: the timeline is incomplete\n",
                t->max, t->cat[C_STATE].dropped);

    size_t n = 0;
    for (int c = 0; c < NCAT; c++)
        if (keep[c]) n += shown[c];
    trec *all = malloc((n ? n : 1) * sizeof *all);
    if (!all) {
        snprintf(err, errlen, "%s: out of memory for %zu trace events", path, n);
        return -1;
    }
    size_t k = 0; /* the events shown, slices cut to the window */
    for (int c = 0; c < NCAT; c++)
        for (size_t i = 0; keep[c] && i < t->cat[c].n; i++) {
            const trec *r = &t->cat[c].v[i];
            if (!shows(w, r)) continue;
            all[k] = *r;
            if (r->kind == K_STATE || r->kind == K_CALL) {
                sim_time a = r->t > w->from ? r->t : w->from;
                sim_time b = r->t + r->dur < w->to ? r->t + r->dur : w->to;
                all[k].t = a;
                all[k].dur = b - a;
            }
            k++;
        }
    size_t ne = 0;
    emit *em = malloc((2 * n + 1) * sizeof *em);
    if (!em) {
        free(all);
        snprintf(err, errlen, "%s: out of memory for %zu trace events", path, n);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        bool slice = all[i].kind == K_STATE || all[i].kind == K_CALL;
        if (slice && all[i].dur == 0)
            continue; /* nothing to draw; an E
                          would sort before its B */
        em[ne++] = (emit){&all[i], all[i].t, slice ? EM_BEGIN : EM_POINT};
        if (slice) em[ne++] = (emit){&all[i], all[i].t + all[i].dur, EM_END};
    }
    qsort(em, ne, sizeof *em, emit_cmp);

    io_out out;
    if (io_out_open(&out, path, err, errlen)) {
        free(em);
        free(all);
        return -1;
    }
    /* F.json.gz: the same JSON, gzip-compressed on its way to the file */
    FILE *f = io_gzip_wanted(path) ? io_gzip_open(out.f) : out.f;
    if (!f) {
        io_out_abort(&out);
        free(em);
        free(all);
        snprintf(err, errlen, "%s: out of memory for the compressor", path);
        return -1;
    }
    fputs("{\"displayTimeUnit\":\"ns\",\"otherData\":{\"source\":\"deltasim run\",\"run\":", f);
    io_json_string(f, label ? label : "");
    fprintf(f, ",\"procs\":%d,\"mesh\":\"%dx%d\",\"frame_us\":\"", t->procs, t->rows, t->cols);
    put_us(f, res->frame_ps);
    if (w->to != INT64_MAX) { /* --trace-window: what the trace covers */
        fputs("\",\"window_us\":\"", f);
        put_us(f, w->from);
        fputc(':', f);
        put_us(f, w->to);
    }
    fprintf(f,
            "\",\"events\":%zu,\"left_out\":%" PRIu64 ",\"state_slices_cut\":%" PRIu64 "},\n"
            "\"traceEvents\":[\n",
            ne + (size_t)meta, left_n, t->cat[C_STATE].dropped);
    for (int r = 0; r < t->rows; r++)
        fprintf(f,
                "{\"ph\":\"M\",\"pid\":%d,\"name\":\"process_name\",\"args\":{\"name\":"
                "\"row %d\"}},\n{\"ph\":\"M\",\"pid\":%d,\"name\":\"process_sort_index\","
                "\"args\":{\"sort_index\":%d}},\n",
                r, r, r, r);
    fprintf(f,
            "{\"ph\":\"M\",\"pid\":%d,\"name\":\"process_name\",\"args\":{\"name\":"
            "\"network\"}},\n{\"ph\":\"M\",\"pid\":%d,\"name\":\"process_sort_index\","
            "\"args\":{\"sort_index\":%d}}",
            t->rows, t->rows, t->rows);
    for (int i = 0; i < t->procs; i++)
        fprintf(f,
                ",\n{\"ph\":\"M\",\"pid\":%d,\"tid\":%d,\"name\":\"thread_name\",\"args\":"
                "{\"name\":\"node %d (%d,%d)\"}},\n{\"ph\":\"M\",\"pid\":%d,\"tid\":%d,"
                "\"name\":\"thread_sort_index\",\"args\":{\"sort_index\":%d}}",
                i / t->cols, i, i, i / t->cols, i % t->cols, i / t->cols, i, i);
    for (size_t i = 0; i < ne; i++) {
        fputs(",\n", f);
        put_event(f, t, &em[i]);
    }
    fputs("\n]}\n", f);
    free(em);
    free(all);
    if (f != out.f && fclose(f)) { /* the gzip member's end, and any write error */
        io_out_abort(&out);
        snprintf(err, errlen, "%s: cannot write the compressed trace", path);
        return -1;
    }
    return io_out_commit(&out, err, errlen);
}
