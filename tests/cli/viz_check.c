/* viz_check.c: checks the outputs of `deltasim run --trace/--mosaic` for
 * tests/cli/test_viz.sh (no other tool needed than a C compiler).
 *
 *   viz_check trace F.json P [NODE]
 *       F parses as JSON (the whole grammar); it is an object with a
 *       "traceEvents" array; every node 0..P-1 has a thread_name
 *       "node N (r,c)" and a track; on every track timestamps never go
 *       backwards in file order and complete slices nest or are disjoint;
 *       each node's state slices tile [0, frame] with no gap; every flow
 *       end has its start, not later. Prints counts per kind, and with
 *       NODE that node's render, compose and idle picoseconds.
 *   viz_check png F.png                 prints "W H" from the header
 *   viz_check sub BIG.png X Y SMALL.png SMALL appears in BIG at (X, Y)
 *   viz_check ink F.png X Y W H         prints how many pixels of the
 *                                       rectangle are not white
 * Exit 0 when everything holds, 1 with a message otherwise.
 */
#include <ctype.h>
#include <inttypes.h>
#include <png.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *src, *pos;

/* Stop with a message and the byte offset. */
static void die(const char *what) {
    fprintf(stderr, "viz_check: %s at byte %ld\n", what, pos ? (long)(pos - src) : -1L);
    exit(1);
}

static void ws(void) {
    while (*pos == ' ' || *pos == '\n' || *pos == '\t' || *pos == '\r') pos++;
}

/* A JSON string into buf (escapes checked, kept raw). */
static void str(char *buf, size_t len) {
    if (*pos != '"') die("expected a string");
    pos++;
    size_t n = 0;
    while (*pos != '"') {
        if (!*pos || (unsigned char)*pos < 0x20) die("bad character in a string");
        if (*pos == '\\') {
            pos++;
            if (*pos == 'u') {
                for (int i = 1; i <= 4; i++)
                    if (!isxdigit((unsigned char)pos[i])) die("bad \\u escape");
                pos += 4;
            } else if (!strchr("\"\\/bfnrt", *pos)) {
                die("bad escape");
            }
        }
        if (n + 1 < len) buf[n++] = *pos;
        pos++;
    }
    pos++;
    buf[n] = '\0';
}

/* A JSON number; its text into buf. */
static void num(char *buf, size_t len) {
    const char *a = pos;
    if (*pos == '-') pos++;
    if (!isdigit((unsigned char)*pos)) die("bad number");
    if (*pos == '0') pos++;
    else
        while (isdigit((unsigned char)*pos)) pos++;
    if (*pos == '.') {
        pos++;
        if (!isdigit((unsigned char)*pos)) die("bad fraction");
        while (isdigit((unsigned char)*pos)) pos++;
    }
    if (*pos == 'e' || *pos == 'E') {
        pos++;
        if (*pos == '+' || *pos == '-') pos++;
        if (!isdigit((unsigned char)*pos)) die("bad exponent");
        while (isdigit((unsigned char)*pos)) pos++;
    }
    size_t n = (size_t)(pos - a) < len - 1 ? (size_t)(pos - a) : len - 1;
    memcpy(buf, a, n);
    buf[n] = '\0';
}

/* Copy s into d of n bytes, cut to fit. */
static void put(char *d, size_t n, const char *s) {
    size_t k = strlen(s);
    if (k >= n) k = n - 1;
    memcpy(d, s, k);
    d[k] = '\0';
}

/* One event's members of interest. */
typedef struct ev {
    char ph[8], name[64], cat[16], argname[64];
    char ts[40], dur[40], id[40];
    long pid, tid;
    bool has_tid;
} ev;

static void value(ev *e, const char *key, int depth);

/* A member's key and its ':', and the blanks around them. */
static void member_key(char *key, size_t n) {
    ws();
    str(key, n);
    ws();
    if (*pos != ':') die("expected ':'");
    pos++;
    ws();
}

/* An object; members of an event go into e when e is set. */
static void object(ev *e, int depth) {
    pos++;
    ws();
    if (*pos == '}') {
        pos++;
        return;
    }
    for (;;) {
        char key[64];
        member_key(key, sizeof key);
        value(e, key, depth + 1);
        ws();
        if (*pos == ',') {
            pos++;
            continue;
        }
        if (*pos == '}') {
            pos++;
            return;
        }
        die("expected ',' or '}'");
    }
}

static void array(int depth) {
    pos++;
    ws();
    if (*pos == ']') {
        pos++;
        return;
    }
    for (;;) {
        ws();
        value(NULL, NULL, depth + 1);
        ws();
        if (*pos == ',') {
            pos++;
            continue;
        }
        if (*pos == ']') {
            pos++;
            return;
        }
        die("expected ',' or ']'");
    }
}

/* A value; with e and key, scalars of an event are kept (depth 1 members,
 * and args.name of metadata at depth 2). */
static void value(ev *e, const char *key, int depth) {
    char buf[256];
    if (*pos == '{') {
        object(e && key && !strcmp(key, "args") ? e : NULL, depth);
    } else if (*pos == '[') {
        array(depth);
    } else if (*pos == '"') {
        str(buf, sizeof buf);
        if (e && key && depth == 1) {
            if (!strcmp(key, "ph")) put(e->ph, sizeof e->ph, buf);
            else if (!strcmp(key, "name")) put(e->name, sizeof e->name, buf);
            else if (!strcmp(key, "cat")) put(e->cat, sizeof e->cat, buf);
        } else if (e && key && depth == 2 && !strcmp(key, "name")) {
            put(e->argname, sizeof e->argname, buf);
        }
    } else if (*pos == '-' || isdigit((unsigned char)*pos)) {
        num(buf, sizeof buf);
        if (e && key && depth == 1) {
            if (!strcmp(key, "ts")) put(e->ts, sizeof e->ts, buf);
            else if (!strcmp(key, "dur")) put(e->dur, sizeof e->dur, buf);
            else if (!strcmp(key, "id")) put(e->id, sizeof e->id, buf);
            else if (!strcmp(key, "pid")) e->pid = atol(buf);
            else if (!strcmp(key, "tid")) {
                e->tid = atol(buf);
                e->has_tid = true;
            }
        }
    } else if (!strncmp(pos, "true", 4)) pos += 4;
    else if (!strncmp(pos, "false", 5)) pos += 5;
    else if (!strncmp(pos, "null", 4)) pos += 4;
    else die("expected a value");
}

/* Picoseconds of a microsecond number with at most 6 decimals, exactly. */
static int64_t ps_of(const char *s) {
    if (!*s) die("missing timestamp");
    const char *dot = strchr(s, '.');
    int64_t whole = strtoll(s, NULL, 10), frac = 0;
    int digits = 0;
    if (dot)
        for (const char *p = dot + 1; *p; p++, digits++) {
            if (!isdigit((unsigned char)*p) || digits == 6) die("timestamp not exact in ps");
            frac = frac * 10 + (*p - '0');
        }
    for (; digits < 6; digits++) frac *= 10;
    return whole * 1000000 + frac;
}

typedef struct track {
    int64_t last_ts;
    int64_t stack[64]; /* X: the ends of the open slices           */
    int depth;
    int64_t bstart[64]; /* B/E: the starts of the open slices       */
    bool bstate[64];    /* ... whether each is a state slice        */
    char bname[64][16]; /* ... its name (state slices)              */
    int bdepth;
    int64_t state_end; /* where the next state slice must start */
    int64_t render, compose, idle;
    long slices;
    bool named;
} track;

/* Read a whole file. */
static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(1);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (!b || fread(b, 1, (size_t)n, f) != (size_t)n) die("cannot read the file");
    b[n] = '\0';
    fclose(f);
    return b;
}

/* The trace check (see the top). */
static int check_trace(const char *path, int P, int node) {
    src = pos = slurp(path);
    track *tr = calloc((size_t)P + 1, sizeof *tr);
    size_t nid = 0, cap = 1 << 16;
    int64_t *sent = malloc(cap * sizeof *sent); /* flow id -> start ts + 1 */
    memset(sent, 0, cap * sizeof *sent);
    long nx = 0, ni = 0, ns = 0, nf = 0, nc = 0, nm = 0, nstate = 0;
    int64_t frame = -1, win_from = 0, win_to = -1;
    ws();
    if (*pos != '{') die("expected an object");
    pos++;
    bool found = false;
    /* the top object: members parsed generically, traceEvents by hand */
    for (;;) {
        char key[64];
        member_key(key, sizeof key);
        if (!strcmp(key, "otherData")) {
            const char *a = pos;
            value(NULL, NULL, 1);
            const char *f = strstr(a, "\"frame_us\":\"");
            if (f && f < pos) {
                char b[40];
                sscanf(f + 12, "%39[0-9.]", b);
                frame = ps_of(b);
            }
            /* a windowed trace: the states tile [from, to) cut to the frame */
            const char *w = strstr(a, "\"window_us\":\"");
            if (w && w < pos) {
                char b0[40], b1[40];
                if (sscanf(w + 13, "%39[0-9.]:%39[0-9.]", b0, b1) != 2) die("a bad window_us");
                win_from = ps_of(b0);
                win_to = ps_of(b1);
                for (int i = 0; i <= P; i++) tr[i].state_end = win_from;
            }
        } else if (!strcmp(key, "traceEvents")) {
            found = true;
            if (*pos != '[') die("traceEvents is not an array");
            pos++;
            ws();
            while (*pos != ']') {
                ev e;
                memset(&e, 0, sizeof e);
                ws();
                if (*pos != '{') die("an event is not an object");
                object(&e, 0);
                if (!e.ph[0]) die("an event without ph");
                long t = e.has_tid ? e.tid : -1;
                if (!strcmp(e.ph, "M")) {
                    nm++;
                    if (!strcmp(e.name, "thread_name") && t >= 0 && t < P) {
                        char want[64];
                        (void)want;
                        int n2, r, c;
                        if (sscanf(e.argname, "node %d (%d,%d)", &n2, &r, &c) != 3 || n2 != t)
                            die("a thread_name that is not \"node N (r,c)\"");
                        tr[t].named = true;
                    }
                } else {
                    int64_t ts = ps_of(e.ts);
                    track *k = !strcmp(e.ph, "C") ? &tr[P] : (t >= 0 && t < P ? &tr[t] : NULL);
                    if (!k) die("an event on no node's track");
                    if (ts < k->last_ts) die("a timestamp goes backwards on a track");
                    k->last_ts = ts;
                    if (!strcmp(e.ph, "X")) {
                        int64_t d = ps_of(e.dur), end = ts + d;
                        while (k->depth && k->stack[k->depth - 1] <= ts) k->depth--;
                        if (k->depth && end > k->stack[k->depth - 1])
                            die("a slice overlaps its parent's end");
                        if (k->depth == 64) die("slices nested too deep");
                        k->stack[k->depth++] = end;
                        k->slices++;
                        if (!strcmp(e.cat, "state")) {
                            nstate++;
                            if (ts != k->state_end) die("a gap or overlap between state slices");
                            k->state_end = end;
                            if (!strcmp(e.name, "render")) k->render += d;
                            else if (!strcmp(e.name, "compose")) k->compose += d;
                            else if (!strcmp(e.name, "idle")) k->idle += d;
                            else die("a state that is not render, compose or idle");
                        } else {
                            nx++;
                            if (k->depth < 2) die("an NX call slice outside a state slice");
                        }
                    } else if (!strcmp(e.ph, "B")) {
                        if (k->depth) die("a B slice inside an X slice");
                        if (k->bdepth == 64) die("slices nested too deep");
                        bool st = !strcmp(e.cat, "state");
                        if (st && k->bdepth) die("a state slice inside another slice");
                        if (!st && !k->bdepth) die("an NX call slice outside a state slice");
                        if (st && ts != k->state_end) die("a gap or overlap between state slices");
                        k->bstart[k->bdepth] = ts;
                        k->bstate[k->bdepth] = st;
                        put(k->bname[k->bdepth], sizeof k->bname[0], e.name);
                        k->bdepth++;
                    } else if (!strcmp(e.ph, "E")) {
                        if (!k->bdepth) die("an E without its B");
                        k->bdepth--;
                        int64_t d = ts - k->bstart[k->bdepth];
                        if (d <= 0) die("an empty or backwards B/E slice");
                        k->slices++;
                        if (k->bstate[k->bdepth]) {
                            nstate++;
                            k->state_end = ts;
                            const char *nm2 = k->bname[k->bdepth];
                            if (!strcmp(nm2, "render")) k->render += d;
                            else if (!strcmp(nm2, "compose")) k->compose += d;
                            else if (!strcmp(nm2, "idle")) k->idle += d;
                            else die("a state that is not render, compose or idle");
                        } else {
                            nx++;
                        }
                    } else if (!strcmp(e.ph, "i")) {
                        ni++;
                    } else if (!strcmp(e.ph, "s") || !strcmp(e.ph, "f")) {
                        size_t id = (size_t)strtoull(e.id, NULL, 10);
                        if (!id) die("a flow without id");
                        while (id >= cap) {
                            sent = realloc(sent, 2 * cap * sizeof *sent);
                            memset(sent + cap, 0, cap * sizeof *sent);
                            cap *= 2;
                        }
                        if (e.ph[0] == 's') {
                            ns++;
                            sent[id] = ts + 1;
                            if (id > nid) nid = id;
                        }
                    } else if (!strcmp(e.ph, "C")) {
                        nc++;
                    } else {
                        die("an unexpected ph");
                    }
                    if (e.ph[0] == 'f') nf++;
                }
                ws();
                if (*pos == ',') {
                    pos++;
                    ws();
                    continue;
                }
                if (*pos != ']') die("expected ',' or ']' between events");
            }
            pos++;
        } else {
            value(NULL, NULL, 1);
        }
        ws();
        if (*pos == ',') {
            pos++;
            continue;
        }
        if (*pos == '}') {
            pos++;
            break;
        }
        die("expected ',' or '}'");
    }
    ws();
    if (*pos) die("text after the top object");
    if (!found) die("no traceEvents");
    /* flow ends: a second pass over "f" events is not needed if ids are
     * checked as they come; the starts are all known now */
    pos = src;
    for (const char *p = strstr(src, "\"ph\":\"f\""); p; p = strstr(p + 1, "\"ph\":\"f\"")) {
        const char *line = p;
        while (line > src && *line != '\n') line--;
        const char *ids = strstr(line, "\"id\":"), *tss = strstr(line, "\"ts\":");
        if (!ids || !tss) die("a flow end without id or ts");
        size_t id = (size_t)strtoull(ids + 5, NULL, 10);
        char b[40];
        sscanf(tss + 5, "%39[0-9.]", b);
        if (id >= cap || !sent[id]) die("a flow end without its start");
        if (ps_of(b) + 1 < sent[id]) die("a flow ends before it starts");
    }
    for (int i = 0; i < P; i++) {
        if (!tr[i].named) {
            fprintf(stderr, "viz_check: node %d has no thread_name\n", i);
            return 1;
        }
        if (!tr[i].slices) {
            fprintf(stderr, "viz_check: node %d has no slice\n", i);
            return 1;
        }
        if (tr[i].bdepth) {
            fprintf(stderr, "viz_check: node %d has an unclosed slice\n", i);
            return 1;
        }
        int64_t last = win_to >= 0 && win_to < frame ? win_to : frame;
        if (frame >= 0 && tr[i].state_end != last) {
            fprintf(stderr,
                    "viz_check: node %d's states end at %" PRId64 " ps, the frame (or window) at "
                    "%" PRId64 "\n",
                    i, tr[i].state_end, last);
            return 1;
        }
    }
    if (frame < 0) die("no otherData.frame_us");
    printf("tracks %d states %ld calls %ld instants %ld flows %ld/%ld counters %ld meta %ld\n", P,
           nstate, nx, ni, ns, nf, nc, nm);
    if (node >= 0 && node < P)
        printf("node %d render %" PRId64 " compose %" PRId64 " idle %" PRId64 "\n", node,
               tr[node].render, tr[node].compose, tr[node].idle);
    return 0;
}

/* Decode a PNG to RGB (3 bytes a pixel). */
static uint8_t *read_png(const char *path, int *w, int *h) {
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path)) {
        fprintf(stderr, "%s: %s\n", path, im.message);
        exit(1);
    }
    im.format = PNG_FORMAT_RGB;
    uint8_t *b = malloc(PNG_IMAGE_SIZE(im));
    if (!b || !png_image_finish_read(&im, NULL, b, 0, NULL)) {
        fprintf(stderr, "%s: decode\n", path);
        exit(1);
    }
    *w = (int)im.width;
    *h = (int)im.height;
    return b;
}

int main(int argc, char **argv) {
    if (argc >= 4 && !strcmp(argv[1], "trace"))
        return check_trace(argv[2], atoi(argv[3]), argc > 4 ? atoi(argv[4]) : -1);
    if (argc == 3 && !strcmp(argv[1], "png")) {
        int w, h;
        free(read_png(argv[2], &w, &h));
        printf("%d %d\n", w, h);
        return 0;
    }
    if (argc == 6 && !strcmp(argv[1], "sub")) {
        int W, H, w, h, X = atoi(argv[3]), Y = atoi(argv[4]);
        uint8_t *big = read_png(argv[2], &W, &H), *sm = read_png(argv[5], &w, &h);
        if (X < 0 || Y < 0 || X + w > W || Y + h > H) {
            fprintf(stderr, "viz_check: outside\n");
            return 1;
        }
        for (int y = 0; y < h; y++)
            if (memcmp(big + ((size_t)(Y + y) * W + X) * 3, sm + (size_t)y * w * 3,
                       (size_t)w * 3)) {
                fprintf(stderr, "viz_check: row %d differs\n", y);
                return 1;
            }
        return 0;
    }
    if (argc == 7 && !strcmp(argv[1], "ink")) {
        int W, H, X = atoi(argv[3]), Y = atoi(argv[4]), w = atoi(argv[5]), h = atoi(argv[6]);
        uint8_t *b = read_png(argv[2], &W, &H);
        long inked = 0;
        for (int y = Y < 0 ? 0 : Y; y < Y + h && y < H; y++)
            for (int x = X < 0 ? 0 : X; x < X + w && x < W; x++) {
                const uint8_t *p = b + ((size_t)y * W + x) * 3;
                inked += p[0] != 255 || p[1] != 255 || p[2] != 255;
            }
        free(b);
        printf("%ld\n", inked);
        return 0;
    }
    fprintf(stderr, "usage: viz_check trace F.json P [NODE] | png F.png | sub BIG X Y SMALL | "
                    "ink F.png X Y W H\n");
    return 1;
}
