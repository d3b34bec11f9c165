/* config.c: the machine file loader (libinih) and the unit conversions.
 *
 * The file is read whole, then handed to inih line by line through a reader
 * that counts lines, so that every message can say FILE:LINE. A table lists
 * every key with its section, kind and where it goes in machine_config; a
 * key not in the table, a key given twice and a key never given are all
 * errors, so a machine file always describes the whole machine.
 */
#include "machine/config.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ini.h>

#include "io/infile.h"

/* Values above this are refused: it keeps every product in the time
 * arithmetic far from overflow and no machine number comes near it. */
#define LIMIT_U64     1000000000000000ull /* 10^15 */
#define LIMIT_MCYCLES 1000000000000ull    /* 10^9 cycles */

typedef enum key_kind {
    K_NAME,  /* free text                                  */
    K_INT,   /* int, e.g. mesh rows                        */
    K_U64,   /* unsigned count or rate                     */
    K_PS,    /* picoseconds (sim_time)                     */
    K_CYCLES /* CPU cycles, decimals allowed, -> mcycles   */
} key_kind;

typedef struct key_def {
    const char *section, *key;
    key_kind kind;
    size_t offset;
    bool zero_ok; /* 0 is a meaningful value                 */
} key_def;

#define OFF(f) offsetof(machine_config, f)
static const key_def keys[] = {
    {"machine", "name", K_NAME, OFF(name), false},
    {"mesh", "rows", K_INT, OFF(mesh.rows), false},
    {"mesh", "cols", K_INT, OFF(mesh.cols), false},
    {"cpu", "clock_hz", K_U64, OFF(cpu.clock_hz), false},
    {"memory", "node_bytes", K_U64, OFF(mem.node_bytes), false},
    {"memory", "reserve_bytes", K_U64, OFF(mem.reserve_bytes), true},
    {"memory", "program_bytes", K_U64, OFF(mem.program_bytes), true},
    {"memory", "triangle_bytes", K_U64, OFF(mem.triangle_bytes), false},
    {"memory", "frame_pixel_bytes", K_U64, OFF(mem.frame_pixel_bytes), false},
    {"simulation", "header_window_ps", K_PS, OFF(sim.header_window_ps), true},
    {"network", "router_delay_ps", K_PS, OFF(net.router_delay_ps), false},
    {"network", "channel_bandwidth", K_U64, OFF(net.channel_bandwidth), false},
    {"network", "injection_bandwidth", K_U64, OFF(net.injection_bandwidth), false},
    {"network", "ejection_bandwidth", K_U64, OFF(net.ejection_bandwidth), false},
    {"network", "packet_bytes", K_U64, OFF(net.packet_bytes), true},
    {"network", "header_bytes", K_U64, OFF(net.header_bytes), true},
    {"network", "flit_bytes", K_U64, OFF(net.flit_bytes), false},
    {"network", "buffer_flits", K_U64, OFF(net.buffer_flits), false},
    {"network", "virtual_channels", K_INT, OFF(net.virtual_channels), false},
    {"network", "interface_delay_ps", K_PS, OFF(net.interface_delay_ps), true},
    {"network", "lane_reuse_ps", K_PS, OFF(net.lane_reuse_ps), true},
    {"nx", "send_overhead_cycles", K_CYCLES, OFF(nx.send_overhead), false},
    {"nx", "send_byte_cycles", K_CYCLES, OFF(nx.send_byte), true},
    {"nx", "recv_overhead_cycles", K_CYCLES, OFF(nx.recv_overhead), false},
    {"nx", "recv_byte_cycles", K_CYCLES, OFF(nx.recv_byte), true},
    {"nx", "irecv_post_cycles", K_CYCLES, OFF(nx.irecv_post), false},
    {"nx", "probe_cycles", K_CYCLES, OFF(nx.probe), false},
    {"nx", "msgdone_cycles", K_CYCLES, OFF(nx.msgdone), false},
    {"nx", "msgwait_cycles", K_CYCLES, OFF(nx.msgwait), false},
    {"nx", "gsync_stage_cycles", K_CYCLES, OFF(nx.gsync_stage), false},
    {"pixels", "record_bytes", K_U64, OFF(pix.record_bytes), false},
    {"pixels", "rle_run_bytes", K_U64, OFF(pix.rle_run_bytes), false},
    {"pixels", "rle_pixel_bytes", K_U64, OFF(pix.rle_pixel_bytes), false},
    {"pixels", "screen_triangle_bytes", K_U64, OFF(pix.screen_triangle_bytes), false},
};
#undef OFF
#define NKEYS (sizeof keys / sizeof keys[0])

static const char *const sections[] = {
    "machine", "mesh",    "partitions", "simulation", "cpu",
    "memory",  "network", "nx",         "pixels",     "costs",
};
#define NSECTIONS (sizeof sections / sizeof sections[0])

/* The parser's state: where inih is in the text, and the first error. */
typedef struct parse_state {
    const char *name; /* file name for messages */
    const char *text, *pos;
    int line; /* line last handed to inih */
    int section_line[NSECTIONS];
    int key_line[NKEYS];
    int shape_line[MACHINE_MAX_SHAPES];
    machine_config *cfg;
    char *err;
    size_t errlen;
    bool failed;
    bool setting; /* machine_config_set, not a file's line */
} parse_state;

/* Record the first error as "NAME:LINE: message" ("NAME: message" for a
 * line below 1: a setting that comes from no file line); later ones are
 * dropped. */
static void fail_at(parse_state *st, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void fail_at(parse_state *st, int line, const char *fmt, ...) {
    if (st->failed) return;
    st->failed = true;
    if (!st->err || !st->errlen) return;
    int n = line > 0 ? snprintf(st->err, st->errlen, "%s:%d: ", st->name, line)
                     : snprintf(st->err, st->errlen, "%s: ", st->name);
    if (n < 0 || (size_t)n >= st->errlen) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->err + n, st->errlen - (size_t)n, fmt, ap);
    va_end(ap);
}

/* The index of a known section name, or -1. */
static int section_index(const char *s) {
    for (size_t i = 0; i < NSECTIONS; i++)
        if (!strcmp(sections[i], s)) return (int)i;
    return -1;
}

/* inih's reader: hand out the next line of the text and count it. Lines
 * longer than inih's buffer and unknown or unclosed section headers are
 * reported here, where the line number is known. */
static char *reader(char *str, int num, void *stream) {
    parse_state *st = stream;
    if (!*st->pos) return NULL;
    const char *end = strchr(st->pos, '\n');
    size_t len = end ? (size_t)(end - st->pos) + 1 : strlen(st->pos);
    st->line++;
    if (len + 1 > (size_t)num) fail_at(st, st->line, "line longer than %d characters", num - 2);
    size_t keep = len < (size_t)num - 1 ? len : (size_t)num - 1;
    memcpy(str, st->pos, keep);
    str[keep] = '\0';
    st->pos += len;

    const char *p = str;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '[') {
        const char *close = strchr(p, ']');
        if (close) {
            char sec[64];
            size_t n = (size_t)(close - p - 1);
            if (n >= sizeof sec) n = sizeof sec - 1;
            memcpy(sec, p + 1, n);
            sec[n] = '\0';
            int si = section_index(sec);
            if (si < 0) fail_at(st, st->line, "unknown section [%s]", sec);
            else if (st->section_line[si])
                fail_at(st, st->line, "section [%s] given twice (first at line %d)", sec,
                        st->section_line[si]);
            else st->section_line[si] = st->line;
            if (si >= 0 && !strcmp(sec, "costs"))
                snprintf(st->cfg->costs.origin, sizeof st->cfg->costs.origin, "%s:%d", st->name,
                         st->line);
        } else {
            /* inih would note this line and go on under the previous
             * section, so that its keys were blamed instead */
            size_t n = strcspn(p, "\r\n");
            fail_at(st, st->line, "section header '%.*s' lacks its ']'", (int)(n < 40 ? n : 40), p);
        }
    }
    return str;
}

/* Parse a decimal integer of digits only into *v. Returns 0, -1 when it is
 * not a number, -2 when negative, -3 when above LIMIT_U64. */
static int parse_u64(const char *s, uint64_t *v) {
    if (*s == '-') return -2;
    if (*s == '+') s++;
    if (!isdigit((unsigned char)*s)) return -1;
    uint64_t x = 0;
    for (; *s; s++) {
        if (!isdigit((unsigned char)*s)) return -1;
        x = x * 10 + (uint64_t)(*s - '0');
        if (x > LIMIT_U64) return -3;
    }
    *v = x;
    return 0;
}

/* Parse a decimal number of cycles ("1600", "2.5", "0.125") into
 * thousandths of a cycle, rounding further decimals half up. Same returns
 * as parse_u64. */
static int parse_mcycles(const char *s, uint64_t *v) {
    if (*s == '-') return -2;
    if (*s == '+') s++;
    if (!isdigit((unsigned char)*s) && !(*s == '.' && isdigit((unsigned char)s[1]))) return -1;
    uint64_t whole = 0, frac = 0;
    int digits = 0;
    bool round_up = false;
    for (; isdigit((unsigned char)*s); s++) {
        whole = whole * 10 + (uint64_t)(*s - '0');
        if (whole > LIMIT_MCYCLES / MACHINE_MCYCLES_PER_CYCLE) return -3;
    }
    if (*s == '.') {
        s++;
        if (!isdigit((unsigned char)*s)) return -1;
        for (; isdigit((unsigned char)*s); s++, digits++) {
            if (digits < 3) frac = frac * 10 + (uint64_t)(*s - '0');
            else if (digits == 3) round_up = *s >= '5';
        }
    }
    if (*s) return -1;
    for (; digits < 3; digits++) frac *= 10;
    *v = whole * MACHINE_MCYCLES_PER_CYCLE + frac + (round_up ? 1 : 0);
    return 0;
}

/* Report a parse_* failure for `key` with the value as given. */
static void bad_value(parse_state *st, const char *section, const char *key, const char *value,
                      int why, const char *expect) {
    const char *what = why == -2   ? "must not be negative"
                       : why == -3 ? "is too large"
                                   : "is not a number";
    fail_at(st, st->line, "[%s] %s: '%s' %s (expected %s)", section, key, value, what, expect);
}

/* One [partitions] entry: "P = RxC". */
static int handle_partition(parse_state *st, const char *key, const char *value) {
    machine_config *cfg = st->cfg;
    uint64_t p;
    int rows, cols;
    if (parse_u64(key, &p) || p == 0 || p > 1000000) {
        fail_at(st, st->line,
                "[partitions] %s: unknown key (expected a processor "
                "count such as 8 = 2x4)",
                key);
        return 0;
    }
    if (machine_parse_shape(value, &rows, &cols)) {
        fail_at(st, st->line,
                "[partitions] %s: '%s' is not a shape (expected RxC, "
                "R rows of C nodes)",
                key, value);
        return 0;
    }
    for (int i = 0; i < cfg->part.count; i++)
        if (cfg->part.shape[i].procs == (int)p) {
            fail_at(st, st->line, "[partitions] %s: given twice (first at line %d)", key,
                    st->shape_line[i]);
            return 0;
        }
    if (cfg->part.count == MACHINE_MAX_SHAPES) {
        fail_at(st, st->line, "[partitions] %s: more than %d shapes", key, MACHINE_MAX_SHAPES);
        return 0;
    }
    if ((uint64_t)rows * (uint64_t)cols != p) {
        fail_at(st, st->line, "[partitions] %s: %dx%d makes %" PRIu64 " nodes, not %s", key, rows,
                cols, (uint64_t)rows * (uint64_t)cols, key);
        return 0;
    }
    st->shape_line[cfg->part.count] = st->line;
    cfg->part.shape[cfg->part.count++] = (machine_shape){(int)p, rows, cols};
    return 1;
}

/* The [costs] entry `key` of cfg, or NULL. */
static machine_cost *cost_entry(machine_config *cfg, const char *key) {
    for (int i = 0; i < cfg->costs.count; i++)
        if (!strcmp(cfg->costs.at[i].key, key)) return &cfg->costs.at[i];
    return NULL;
}

/* One [costs] entry: "OPERATION_cycles = CYCLES". Any such key is taken
 * (0 included); the program that prices its counts with them checks the
 * list (machine_config_check_costs). A setting replaces the entry. */
static int handle_cost(parse_state *st, const char *key, const char *value) {
    machine_config *cfg = st->cfg;
    size_t len = strlen(key);
    static const char suffix[] = "_cycles";
    if (len <= sizeof suffix - 1 || len >= MACHINE_COST_KEY_MAX ||
        strcmp(key + len - (sizeof suffix - 1), suffix)) {
        fail_at(st, st->line,
                "[costs] %s: unknown key (a cost is OPERATION_cycles, "
                "at most %d characters)",
                key, MACHINE_COST_KEY_MAX - 1);
        return 0;
    }
    uint64_t v;
    int rc = parse_mcycles(value, &v);
    if (rc) {
        bad_value(st, "costs", key, value, rc, "a number of CPU cycles");
        return 0;
    }
    machine_cost *c = cost_entry(cfg, key);
    if (c && !st->setting) {
        fail_at(st, st->line, "[costs] %s: given twice (first at line %d)", key, c->line);
        return 0;
    }
    if (!c) {
        if (cfg->costs.count == MACHINE_MAX_COSTS) {
            fail_at(st, st->line, "[costs] %s: more than %d costs", key, MACHINE_MAX_COSTS);
            return 0;
        }
        c = &cfg->costs.at[cfg->costs.count++];
        snprintf(c->key, sizeof c->key, "%s", key);
    }
    c->value = v;
    c->line = st->setting ? 0 : st->line;
    if (st->setting) snprintf(c->origin, sizeof c->origin, "%s", st->name);
    else snprintf(c->origin, sizeof c->origin, "%s:%d", st->name, st->line);
    return 1;
}

/* inih's handler: check and store one key. */
static int handler(void *user, const char *section, const char *key, const char *value) {
    parse_state *st = user;
    if (!strcmp(section, "partitions")) return handle_partition(st, key, value);
    if (!strcmp(section, "costs")) return handle_cost(st, key, value);
    size_t k;
    for (k = 0; k < NKEYS; k++)
        if (!strcmp(keys[k].section, section) && !strcmp(keys[k].key, key)) break;
    if (k == NKEYS) {
        if (!*section) fail_at(st, st->line, "%s: key outside any section", key);
        else fail_at(st, st->line, "[%s] %s: unknown key", section, key);
        return 0;
    }
    const key_def *d = &keys[k];
    if (st->key_line[k]) {
        fail_at(st, st->line, "[%s] %s: given twice (first at line %d)", section, key,
                st->key_line[k]);
        return 0;
    }
    st->key_line[k] = st->line;
    char *dst = (char *)st->cfg + d->offset;
    uint64_t v = 0;
    int rc;
    switch (d->kind) {
    case K_NAME:
        if (!*value || strlen(value) >= MACHINE_NAME_MAX) {
            fail_at(st, st->line, "[%s] %s: expected a name of 1 to %d characters", section, key,
                    MACHINE_NAME_MAX - 1);
            return 0;
        }
        strcpy(dst, value);
        return 1;
    case K_CYCLES:
        rc = parse_mcycles(value, &v);
        if (rc) {
            bad_value(st, section, key, value, rc, "a number of CPU cycles");
            return 0;
        }
        break;
    default:
        rc = parse_u64(value, &v);
        if (rc) {
            bad_value(st, section, key, value, rc, "a whole number");
            return 0;
        }
        break;
    }
    if (v == 0 && !d->zero_ok) {
        fail_at(st, st->line, "[%s] %s: must be positive, got '%s'", section, key, value);
        return 0;
    }
    switch (d->kind) {
    case K_INT:
        if (v > 1000000) {
            fail_at(st, st->line, "[%s] %s: '%s' is too large", section, key, value);
            return 0;
        }
        *(int *)dst = (int)v;
        break;
    case K_PS: *(sim_time *)dst = (sim_time)v; break;
    default: *(uint64_t *)dst = v; break;
    }
    return 1;
}

/* The line key `key` was given on (keys are unique across sections). */
static int key_line_of(const parse_state *st, const char *key) {
    size_t k;
    for (k = 0; strcmp(keys[k].key, key); k++) {}
    return st->key_line[k];
}

/* Checks that need several keys or a bound of their own: shapes against
 * the mesh, lanes, buffers, the reserve and the program against the node
 * memory. */
static void check_relations(parse_state *st) {
    machine_config *cfg = st->cfg;
    uint64_t nodes = (uint64_t)cfg->mesh.rows * (uint64_t)cfg->mesh.cols;
    if (nodes > MACHINE_MAX_NODES) {
        size_t k;
        for (k = 0; strcmp(keys[k].key, "cols"); k++) {}
        fail_at(st, st->key_line[k], "[mesh] cols: %d x %d makes %" PRIu64 " nodes, more than %d",
                cfg->mesh.rows, cfg->mesh.cols, nodes, MACHINE_MAX_NODES);
        return;
    }
    for (int i = 0; i < cfg->part.count; i++) {
        const machine_shape *s = &cfg->part.shape[i];
        if (s->rows > cfg->mesh.rows || s->cols > cfg->mesh.cols) {
            fail_at(st, st->shape_line[i],
                    "[partitions] %d: %dx%d does not fit the "
                    "%dx%d mesh",
                    s->procs, s->rows, s->cols, cfg->mesh.rows, cfg->mesh.cols);
            return;
        }
    }
    if (cfg->net.virtual_channels > MACHINE_MAX_LANES) {
        fail_at(st, key_line_of(st, "virtual_channels"),
                "[network] virtual_channels: %d, more than %d", cfg->net.virtual_channels,
                MACHINE_MAX_LANES);
        return;
    }
    /* both are below 10^15: the product is checked before any use */
    if ((unsigned __int128)cfg->net.flit_bytes * cfg->net.buffer_flits > LIMIT_U64) {
        fail_at(st, key_line_of(st, "buffer_flits"),
                "[network] buffer_flits: %" PRIu64 " flits of %" PRIu64
                " bytes is more than %llu bytes",
                cfg->net.buffer_flits, cfg->net.flit_bytes, LIMIT_U64);
        return;
    }
    /* both are below 10^15, so the sum cannot wrap */
    if (cfg->mem.reserve_bytes + cfg->mem.program_bytes >= cfg->mem.node_bytes) {
        size_t k;
        for (k = 0; strcmp(keys[k].key, "program_bytes"); k++) {}
        fail_at(st, st->key_line[k],
                "[memory] program_bytes: %" PRIu64 " with reserve_bytes %" PRIu64
                " leaves nothing of node_bytes %" PRIu64,
                cfg->mem.program_bytes, cfg->mem.reserve_bytes, cfg->mem.node_bytes);
    }
}

/* Every key given, then check_relations. */
static void check_whole(parse_state *st) {
    for (size_t k = 0; k < NKEYS && !st->failed; k++) {
        if (st->key_line[k]) continue;
        int si = section_index(keys[k].section);
        int line = st->section_line[si] ? st->section_line[si] : st->line;
        fail_at(st, line, "[%s] %s: missing key", keys[k].section, keys[k].key);
    }
    if (!st->failed && !st->section_line[section_index("costs")])
        fail_at(st, st->line, "[costs]: missing section (the node's compute costs)");
    if (!st->failed) check_relations(st);
}

/* Set one key from text; see config.h. */
int machine_config_set(machine_config *cfg, const char *name, const char *value, const char *source,
                       char *err, size_t errlen) {
    parse_state st = {0};
    st.name = source;
    st.setting = true;
    st.cfg = cfg;
    st.err = err;
    st.errlen = errlen;
    const char *dot = strchr(name, '.');
    char section[64];
    if (!dot || dot == name || !dot[1] || (size_t)(dot - name) >= sizeof section) {
        fail_at(&st, 0, "'%s': expected SECTION.KEY, e.g. nx.send_overhead_cycles", name);
        return -1;
    }
    memcpy(section, name, (size_t)(dot - name));
    section[dot - name] = '\0';
    if (!strcmp(section, "partitions")) {
        fail_at(&st, 0, "[partitions] %s: shapes are chosen with --mesh RxC", dot + 1);
        return -1;
    }
    if (section_index(section) < 0) {
        fail_at(&st, 0, "unknown section [%s]", section);
        return -1;
    }
    /* the blanks around a value, which the file's reader strips too */
    char text[256];
    while (*value == ' ' || *value == '\t') value++;
    size_t vn = strlen(value);
    while (vn && (value[vn - 1] == ' ' || value[vn - 1] == '\t')) vn--;
    if (vn >= sizeof text) {
        fail_at(&st, 0, "[%s] %s: a value of %zu characters", section, dot + 1, vn);
        return -1;
    }
    memcpy(text, value, vn);
    text[vn] = '\0';
    machine_config saved = *cfg;
    handler(&st, section, dot + 1, text);
    if (!st.failed) check_relations(&st);
    if (st.failed) {
        *cfg = saved;
        return -1;
    }
    /* the name keeps the file's name and every setting made since */
    size_t n = strlen(cfg->name);
    bool first = cfg->nsets++ == 0;
    if (!first && n) n--; /* the closing bracket */
    snprintf(cfg->name + n, sizeof cfg->name - n, "%s%s=%s]", first ? " [" : ", ", name, text);
    return 0;
}

/* Parse the text of a machine file; see machine_config_parse in config.h. */
int machine_config_parse(const char *text, const char *name, machine_config *cfg, char *err,
                         size_t errlen) {
    parse_state st = {0};
    st.name = name;
    st.text = st.pos = text;
    st.cfg = cfg;
    st.err = err;
    st.errlen = errlen;
    memset(cfg, 0, sizeof *cfg);
    snprintf(cfg->path, sizeof cfg->path, "%s", name);
    if (!text[strspn(text, " \t\r\n")]) {
        fail_at(&st, 0, "an empty file: not a machine file");
        return -1;
    }
    int rc = ini_parse_stream(reader, &st, handler, &st);
    if (rc > 0 && !st.failed) fail_at(&st, rc, "expected 'key = value', a [section] or a comment");
    else if (rc < 0 && !st.failed) fail_at(&st, 0, "could not parse (inih error %d)", rc);
    if (!st.failed) check_whole(&st);
    return st.failed ? -1 : 0;
}

/* Read the file whole, then parse it; see config.h. */
int machine_config_load(const char *path, machine_config *cfg, char *err, size_t errlen) {
    char *buf;
    size_t len;
    if (io_read_file(path, "a machine file", MACHINE_FILE_MAX_BYTES, true, &buf, &len, err, errlen))
        return -1;
    int rc = machine_config_parse(buf, path, cfg, err, errlen);
    free(buf);
    return rc;
}

/* Pick the machine file by the rule in config.h, then load it. */
int machine_config_find(const char *path, machine_config *cfg, char *err, size_t errlen) {
    if (path) return machine_config_load(path, cfg, err, errlen);
    const char *env = getenv("DELTASIM_MACHINE");
    if (env && *env) return machine_config_load(env, cfg, err, errlen);
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 64);
    if (n > 0) {
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        /* beside the program (a checkout), then as `make install` lays it
         * out: PREFIX/bin/deltasim and PREFIX/share/deltasim/machine/ */
        static const char *const beside[2] = {"machine/delta.ini",
                                              "../share/deltasim/machine/delta.ini"};
        for (int i = 0; slash && i < 2; i++) {
            strcpy(slash + 1, beside[i]);
            if (access(exe, R_OK) == 0) return machine_config_load(exe, cfg, err, errlen);
        }
    }
    if (access("machine/delta.ini", R_OK) == 0)
        return machine_config_load("machine/delta.ini", cfg, err, errlen);
    snprintf(err, errlen,
             "no machine file: machine/delta.ini is neither next to the "
             "executable, nor in its ../share/deltasim/, nor under the current directory "
             "(give --machine F or set DELTASIM_MACHINE)");
    return -1;
}

/* See config.h. */
const machine_cost *machine_cost_find(const machine_config *cfg, const char *key) {
    return cost_entry((machine_config *)cfg, key);
}

/* See config.h. The messages read as the parser's, with the entry's own
 * origin in place of the line being read. */
int machine_config_check_costs(const machine_config *cfg, const machine_cost_use *use, size_t n,
                               char *err, size_t errlen) {
    for (int i = 0; i < cfg->costs.count; i++) {
        const machine_cost *c = &cfg->costs.at[i];
        size_t u = 0;
        while (u < n && strcmp(use[u].key, c->key)) u++;
        if (u == n) {
            snprintf(err, errlen,
                     "%s: [costs] %s: unknown key (no counted operation "
                     "is priced by it)",
                     c->origin, c->key);
            return -1;
        }
        if (c->value == 0 && !use[u].zero_ok) {
            snprintf(err, errlen, "%s: [costs] %s: must be positive, got '0'", c->origin, c->key);
            return -1;
        }
    }
    for (size_t u = 0; u < n; u++)
        if (!machine_cost_find(cfg, use[u].key)) {
            snprintf(err, errlen, "%s: [costs] %s: missing key",
                     *cfg->costs.origin ? cfg->costs.origin : cfg->path, use[u].key);
            return -1;
        }
    return 0;
}

/* See config.h. */
machine_mcycles *machine_cycles_field(machine_config *cfg, const char *key) {
    for (size_t k = 0; k < NKEYS; k++)
        if (keys[k].kind == K_CYCLES && !strcmp(keys[k].key, key))
            return (machine_mcycles *)((char *)cfg + keys[k].offset);
    machine_cost *c = cost_entry(cfg, key);
    return c ? &c->value : NULL;
}

/* Thousandths of a cycle to picoseconds, rounded half up (config.h). */
sim_time machine_mcycles_to_ps(const machine_config *cfg, uint64_t mc) {
    unsigned __int128 d = (unsigned __int128)cfg->cpu.clock_hz * MACHINE_MCYCLES_PER_CYCLE;
    unsigned __int128 ps = ((unsigned __int128)mc * 1000000000000ull + d / 2) / d;
    return ps > (unsigned __int128)INT64_MAX ? SIM_NEVER : (sim_time)ps;
}

/* Whole cycles to picoseconds (config.h). */
sim_time machine_cycles_to_ps(const machine_config *cfg, uint64_t cycles) {
    unsigned __int128 d = cfg->cpu.clock_hz;
    unsigned __int128 ps = ((unsigned __int128)cycles * 1000000000000ull + d / 2) / d;
    return ps > (unsigned __int128)INT64_MAX ? SIM_NEVER : (sim_time)ps;
}

/* ceil(bytes * 10^12 / bandwidth) picoseconds (config.h). */
sim_time machine_stream_ps(uint64_t bytes, uint64_t bandwidth) {
    unsigned __int128 num = (unsigned __int128)bytes * 1000000000000ull;
    unsigned __int128 ps = (num + bandwidth - 1) / bandwidth;
    return ps > (unsigned __int128)INT64_MAX ? SIM_NEVER : (sim_time)ps;
}

/* Look P up in [partitions] (config.h). */
bool machine_default_shape(const machine_config *cfg, int procs, int *rows, int *cols) {
    for (int i = 0; i < cfg->part.count; i++)
        if (cfg->part.shape[i].procs == procs) {
            *rows = cfg->part.shape[i].rows;
            *cols = cfg->part.shape[i].cols;
            return true;
        }
    return false;
}

/* "RxC" -> rows, cols (config.h). */
int machine_parse_shape(const char *text, int *rows, int *cols) {
    uint64_t v[2];
    const char *p = text;
    for (int i = 0; i < 2; i++) {
        if (!isdigit((unsigned char)*p)) return -1;
        uint64_t x = 0;
        while (isdigit((unsigned char)*p)) {
            x = x * 10 + (uint64_t)(*p++ - '0');
            if (x > 100000) return -1;
        }
        if (x == 0) return -1;
        v[i] = x;
        if (i == 0) {
            if (*p != 'x' && *p != 'X') return -1;
            p++;
        }
    }
    if (*p) return -1;
    *rows = (int)v[0];
    *cols = (int)v[1];
    return 0;
}

/* Pick and check the partition shape for P processors (config.h). */
int machine_choose_shape(const machine_config *cfg, int procs, const char *mesh, int *rows,
                         int *cols, char *err, size_t errlen) {
    int r, c;
    if (procs <= 0) {
        snprintf(err, errlen, "--procs must be positive, got %d", procs);
        return -1;
    }
    uint64_t nodes = (uint64_t)cfg->mesh.rows * (uint64_t)cfg->mesh.cols;
    if ((uint64_t)procs > nodes) {
        snprintf(err, errlen, "--procs %d: the %dx%d mesh of %s has %" PRIu64 " nodes", procs,
                 cfg->mesh.rows, cfg->mesh.cols, cfg->path, nodes);
        return -1;
    }
    if (mesh) {
        if (machine_parse_shape(mesh, &r, &c)) {
            snprintf(err, errlen, "--mesh '%s': expected RxC (R rows of C nodes)", mesh);
            return -1;
        }
        uint64_t made = (uint64_t)r * (uint64_t)c;
        if (made != (uint64_t)procs) {
            snprintf(err, errlen, "--mesh %s makes %" PRIu64 " nodes, not --procs %d", mesh, made,
                     procs);
            return -1;
        }
    } else if (!machine_default_shape(cfg, procs, &r, &c)) {
        snprintf(err, errlen, "--procs %d: %s names no shape for it in [partitions]", procs,
                 cfg->path);
        return MACHINE_NO_DEFAULT_SHAPE;
    }
    if (r > cfg->mesh.rows || c > cfg->mesh.cols) {
        snprintf(err, errlen, "partition %dx%d does not fit the %dx%d mesh of %s", r, c,
                 cfg->mesh.rows, cfg->mesh.cols, cfg->path);
        return -1;
    }
    *rows = r;
    *cols = c;
    return 0;
}

/* See config.h. */
int machine_config_set_kv(machine_config *cfg, const char *kv, const char *source, char *err,
                          size_t errlen) {
    const char *eq = strchr(kv, '=');
    char key[128];
    if (!eq || eq == kv || (size_t)(eq - kv) >= sizeof key) {
        snprintf(err, errlen,
                 "%s '%s': expected SECTION.KEY=VALUE, e.g. "
                 "nx.send_overhead_cycles=3200",
                 source, kv);
        return -1;
    }
    memcpy(key, kv, (size_t)(eq - kv));
    key[eq - kv] = '\0';
    return machine_config_set(cfg, key, eq + 1, source, err, errlen);
}
