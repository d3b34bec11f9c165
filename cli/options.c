/* options.c: the one option parser of every command, and the helpers the
 * commands share after it: the machine file with its --set, the scene,
 * the frame (cli.h). */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "io/csv.h"
#include "io/outfile.h"

/* "deltasim: <message>" and a newline on stderr. */
static void verror(const char *fmt, va_list ap) {
    fputs("deltasim: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

/* See cli.h. */
void cli_error(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    verror(fmt, ap);
    va_end(ap);
}

/* See cli.h. */
int cli_usage_error(const cli_spec *spec, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "deltasim %s: ", spec->command);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n(deltasim help %s lists its options)\n", spec->command);
    va_end(ap);
    return CLI_USAGE;
}

/* See cli.h. */
int cli_whole(const char *text, long lo, long hi, long *out) {
    if (!text || !*text) return -1;
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (errno || *end || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

/* A byte count: digits, then nothing or one of K, M, G, T (powers of
 * 1024), all of it; 0 and -1 (nothing printed). */
static int parse_bytes(const char *text, uint64_t *out) {
    uint64_t v = 0;
    const char *p = text;
    if (!isdigit((unsigned char)*p)) return -1;
    for (; isdigit((unsigned char)*p); p++) {
        if (v > (UINT64_MAX - 9) / 10) return -1;
        v = v * 10 + (uint64_t)(*p - '0');
    }
    static const char units[] = "KMGT";
    const char *u = *p ? strchr(units, *p) : NULL;
    if (*p && (!u || p[1])) return -1;
    for (int shift = u ? 10 * (int)(u - units + 1) : 0; shift > 0; shift -= 10) {
        if (v > UINT64_MAX >> 10) return -1;
        v <<= 10;
    }
    *out = v;
    return 0;
}

/* bytes in the largest binary unit that keeps a whole part (512.0 KiB,
 * 4.0 GiB), into buf. */
static const char *human_bytes(uint64_t bytes, char *buf, size_t len) {
    static const char *const units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    double v = (double)bytes;
    for (; v >= 1024 && u < 6; u++) v /= 1024;
    snprintf(buf, len, u ? "%.1f %s" : "%.0f %s", v, units[u]);
    return buf;
}

/* See cli.h. */
int cli_host_check(const cli_spec *spec, const cli_host_opts *ho, uint64_t need, const char *what) {
    uint64_t limit = ho->max_bytes ? ho->max_bytes : CLI_DEFAULT_HOST_BYTES;
    if (need <= limit) return 0;
    char need_text[32], limit_text[32];
    cli_usage_error(spec,
                    "%s: about %s of host memory needed (an estimate), above the limit "
                    "of %s: raise it with --max-host-memory",
                    what, human_bytes(need, need_text, sizeof need_text),
                    human_bytes(limit, limit_text, sizeof limit_text));
    return -1;
}

/* See cli.h. */
int cli_outputs_distinct(const cli_spec *spec, const char *const *opt, const char *const *path,
                         int n) {
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (path[i] && path[j] && io_out_same(path[i], path[j]))
                return cli_usage_error(spec, "%s '%s' and %s '%s' name the same file", opt[i],
                                       path[i], opt[j], path[j]),
                       -1;
    return 0;
}

/* "--opt V" for the help and the usage line. */
static void opt_form(const cli_opt *o, char *buf, size_t len) {
    snprintf(buf, len, "%s%s%s", o->name, o->value ? " " : "", o->value ? o->value : "");
}

/* See cli.h. */
void cli_help(const cli_spec *spec, FILE *f) {
    fprintf(f, "usage: deltasim %s%s%s [options]\n  %s\n", spec->command,
            spec->word_name ? " " : "", spec->word_name ? spec->word_name : "", spec->summary);
    for (const cli_group *g = spec->groups; g->title; g++) {
        fprintf(f, "\n%s options:\n", g->title);
        for (const cli_opt *o = g->opts; o->name; o++) {
            char form[64];
            opt_form(o, form, sizeof form);
            fprintf(f, "  %-24s %s\n", form, o->help);
        }
    }
    fputs("\nwhat every output and field means: docs/outputs.md\n", f);
}

/* The option named by arg (up to its '='), and the group index, or NULL. */
static const cli_opt *find(const cli_spec *spec, const char *arg, size_t len) {
    for (const cli_group *g = spec->groups; g->title; g++)
        for (const cli_opt *o = g->opts; o->name; o++)
            if (strlen(o->name) == len && !strncmp(o->name, arg, len)) return o;
    return NULL;
}

/* Store value v of option o. 0, or -1 after printing. */
static int store(const cli_spec *spec, const cli_opt *o, const char *v) {
    long x;
    switch (o->kind) {
    case CLI_TEXT: *(const char **)o->dest = v; return 0;
    case CLI_INT:
        if (cli_whole(v, o->lo, o->hi, &x))
            return cli_usage_error(spec, "%s '%s': expected a whole number from %ld to %ld",
                                   o->name, v, o->lo, o->hi),
                   -1;
        *(int *)o->dest = (int)x;
        return 0;
    case CLI_BYTES:
        if (parse_bytes(v, o->dest))
            return cli_usage_error(spec, "%s '%s': expected a number of bytes (e.g. 512M, 8G)",
                                   o->name, v),
                   -1;
        return 0;
    case CLI_SPAN:
        if (sim_time_span_parse(v, o->dest))
            return cli_usage_error(spec,
                                   "%s '%s': expected T0:T1, a start before an end in simulated "
                                   "time (10:20 is ms; units s, ms, us, ns, ps: 1.5ms:2ms)",
                                   o->name, v),
                   -1;
        return 0;
    case CLI_ONOFF:
        if (strcmp(v, "on") && strcmp(v, "off"))
            return cli_usage_error(spec, "%s '%s': expected on or off", o->name, v), -1;
        *(int *)o->dest = !strcmp(v, "on");
        return 0;
    case CLI_LIST: {
        cli_list *l = o->dest;
        if (l->n == CLI_MAX_LIST)
            return cli_usage_error(spec, "%s: given more than %d times", o->name, CLI_MAX_LIST), -1;
        l->item[l->n++] = v;
        return 0;
    }
    default: *(bool *)o->dest = true; return 0;
    }
}

/* Options given so far: a single-valued one may come once. */
#define MAX_SEEN 64

/* See cli.h. */
int cli_parse(const cli_spec *spec, int argc, char **argv) {
    const cli_opt *seen[MAX_SEEN];
    int nseen = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            cli_help(spec, stdout);
            return 1;
        }
        if (!strncmp(a, "--help=", 7)) return cli_usage_error(spec, "--help takes no value"), -1;
        if (a[0] != '-' || !a[1]) { /* a word ("-" alone is a word too) */
            if (!spec->word) return cli_usage_error(spec, "unexpected word '%s'", a), -1;
            if (*spec->word)
                return cli_usage_error(spec, "expected one %s, found '%s' after '%s'",
                                       spec->word_name, a, *spec->word),
                       -1;
            *spec->word = a;
            continue;
        }
        const char *eq = strchr(a, '=');
        size_t len = eq ? (size_t)(eq - a) : strlen(a);
        const cli_opt *o = find(spec, a, len);
        if (!o) return cli_usage_error(spec, "unknown option '%.*s'", (int)len, a), -1;
        if (o->kind != CLI_LIST) {
            for (int k = 0; k < nseen; k++)
                if (seen[k] == o) return cli_usage_error(spec, "%s given twice", o->name), -1;
            if (nseen < MAX_SEEN) seen[nseen++] = o;
        }
        if (o->kind == CLI_FLAG) {
            if (eq) return cli_usage_error(spec, "%s takes no value", o->name), -1;
            *(bool *)o->dest = true;
            continue;
        }
        const char *v = eq ? eq + 1 : i + 1 < argc ? argv[++i] : NULL;
        if (!v) return cli_usage_error(spec, "%s needs a value", o->name), -1;
        if (store(spec, o, v)) return -1;
    }
    return 0;
}

/* See cli.h. */
int cli_machine_load(const cli_machine_opts *mo, machine_config *mc) {
    char err[4096];
    if (machine_config_find(mo->path, mc, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    for (int i = 0; i < mo->set.n; i++)
        if (machine_config_set_kv(mc, mo->set.item[i], "--set", err, sizeof err)) {
            cli_error("%s", err);
            return -1;
        }
    /* the file's [costs] and the settings against what the nodes count */
    if (comp_check_machine(mc, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

/* See cli.h. */
int cli_scene_load(const scene_options *so, scene *s) {
    char err[512];
    if (scene_load(so, s, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

/* See cli.h. */
void cli_frame_size(const cli_frame_opts *fo, const scene *s, int *w, int *h) {
    scene_frame_size(s, fo->width, fo->height, w, h);
}

/* See cli.h. */
int cli_comp_options(const cli_frame_opts *fo, comp_options *o) {
    char err[512];
    *o = fo->opt;
    o->no_run_ahead = fo->no_run_ahead;
    if (fo->k && comp_factors_parse(fo->k, o, err, sizeof err)) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

/* See cli.h. */
int cli_split(const char *cmd, const char *opt, char *text, const char **items, int *n, int max) {
    char whole[256], err[64];
    snprintf(whole, sizeof whole, "%s", text);
    int rc = io_split_list(text, items, n, max, err, sizeof err);
    if (rc) cli_error("%s: %s '%s': %s", cmd, opt, whole, err);
    return rc;
}

/* See cli.h. */
int cli_write(const char *path, void (*print)(FILE *f, void *arg), void *arg) {
    char err[4400];
    int rc = io_out_write(path, print, arg, err, sizeof err);
    if (rc) cli_error("%s", err);
    return rc;
}

/* See cli.h: host benchmarking only, never simulated time. */
double cli_host_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* See cli.h. */
double cli_peak_rss_mb(void) {
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru)) return 0;
    return (double)ru.ru_maxrss / 1024.0;
}
