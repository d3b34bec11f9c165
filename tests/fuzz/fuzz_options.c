/* fuzz_options.c: libFuzzer target for the command-line parser
 * (cli_parse, cli/options.c) and the value helpers the commands apply to
 * what it accepted.
 *
 * The input is an argument list: words separated by NUL or newline bytes
 * (an empty word stays an empty argument), at most MAX_WORDS of them
 * after argv[0]. It is parsed twice: against a spec of the shared option
 * groups (scene, frame, machine, observers) plus options of each kind of
 * its own, once taking a positional SCENE word and once taking none.
 * After a successful parse the values go where the commands send them:
 * scene_deal_granularity, cli_frame_size and cli_comp_options, the
 * machine's --set through cli_machine_load (when no --machine names a
 * file: the harness never opens a path from its input) and again on a
 * copy of machine/delta.ini, --mesh through machine_parse_shape and
 * machine_choose_shape, the scheme through comp_scheme_accepts, comma
 * lists through cli_split and cli_whole (as sweep does), --set-sweep's
 * values through machine_config_set, --links-metric through
 * obs_links_metric_parse; the host-memory group (CLI_HOST_OPTS), a byte
 * option of its own (CLI_BYTES) and cli_host_check.
 *
 * Messages go to stderr and the help to stdout (run with
 * -close_fd_mask=3 to silence them). Nothing may exit or abort: libFuzzer
 * reports a call of exit() as a crash.
 *
 * machine/delta.ini is read once at start from $DELTASIM_MACHINE, else
 * machine/delta.ini under the current directory, else beside the
 * repository's build/fuzz/; DELTASIM_MACHINE is then set to it for
 * cli_machine_load.
 */
#include <limits.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "experiments/experiments.h"
#include "observers/observers.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_WORDS 160 /* enough to give a list option more than CLI_MAX_LIST times */

static machine_config delta;        /* machine/delta.ini, loaded once       */
static const char *buf_lo, *buf_hi; /* the current input's words     */

/* Find and load machine/delta.ini; abort (at start, not on an input)
 * when there is none. */
int LLVMFuzzerInitialize(int *argc, char ***argv) {
    static char path[PATH_MAX];
    const char *env = getenv("DELTASIM_MACHINE");
    if (env && *env) snprintf(path, sizeof path, "%s", env);
    else if (access("machine/delta.ini", R_OK) == 0) {
        if (!realpath("machine/delta.ini", path)) snprintf(path, sizeof path, "machine/delta.ini");
    } else {
        /* beside build/fuzz/fuzz_options: ../../machine/delta.ini */
        char exe[PATH_MAX];
        ssize_t n = argc && *argc > 0 ? readlink("/proc/self/exe", exe, sizeof exe - 32) : -1;
        if (n > 0) {
            exe[n] = '\0';
            char *slash = strrchr(exe, '/');
            if (slash) strcpy(slash + 1, "../../machine/delta.ini");
            if (!realpath(exe, path)) path[0] = '\0';
        }
    }
    (void)argv;
    char err[4096];
    if (!path[0] || machine_config_load(path, &delta, err, sizeof err)) {
        fprintf(stderr,
                "fuzz_options: cannot load machine/delta.ini (%s); run from the "
                "repository or set DELTASIM_MACHINE\n",
                path[0] ? err : "not found");
        abort();
    }
    setenv("DELTASIM_MACHINE", path, 1);
    return 0;
}

/* A text value: NULL or one of the input's words (or within one). */
static void check_text(const char *v) {
    if (v && (v < buf_lo || v >= buf_hi)) abort();
}

/* An int value: untouched (init) or within [lo, hi]. */
static void check_int(int v, int init, long lo, long hi) {
    if (v != init && (v < lo || v > hi)) abort();
}

/* A list: at most CLI_MAX_LIST items, each a word of the input. */
static void check_list(const cli_list *l) {
    if (l->n < 0 || l->n > CLI_MAX_LIST) abort();
    for (int i = 0; i < l->n; i++) {
        if (!l->item[i]) abort();
        check_text(l->item[i]);
    }
}

/* A comma list as sweep splits it: copied (cut to 1023 bytes), split,
 * each item checked by `item` when given. */
static void split_list(const char *opt, const char *text, void (*item)(const char *)) {
    if (!text) return;
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", text);
    const char *items[EXP_SWEEP_MAX_LIST];
    int n = -1;
    if (cli_split("fuzz", opt, copy, items, &n, EXP_SWEEP_MAX_LIST)) return;
    if (n < 1 || n > EXP_SWEEP_MAX_LIST) abort();
    for (int i = 0; i < n; i++) {
        if (!items[i] || !items[i][0] || strchr(items[i], ',')) abort();
        if (items[i] < copy || items[i] >= copy + sizeof copy) abort();
        if (item) item(items[i]);
    }
}

/* A --procs item of sweep: a whole number from 1 to the node cap. */
static void procs_item(const char *t) {
    long v = -1;
    if (cli_whole(t, 1, MACHINE_MAX_NODES, &v) == 0 && (v < 1 || v > MACHINE_MAX_NODES)) abort();
}

/* A --schemes item: a registered scheme or not. */
static void scheme_item(const char *t) { (void)comp_scheme_find(t); }

/* sweep's --set-sweep KEY=V1,V2: every value set on a fresh copy of the
 * machine; a failure leaves the copy as it was. */
static void set_sweep(const char *text) {
    if (!text) return;
    char copy[4096];
    snprintf(copy, sizeof copy, "%s", text);
    char *eq = strchr(copy, '=');
    if (!eq || eq == copy) return;
    *eq = '\0';
    const char *values[EXP_SWEEP_MAX_LIST];
    int n;
    if (cli_split("fuzz", "--set-sweep", eq + 1, values, &n, EXP_SWEEP_MAX_LIST)) return;
    static machine_config mc;
    char err[4096];
    for (int i = 0; i < n; i++) {
        mc = delta;
        if (machine_config_set(&mc, copy, values[i], "--set-sweep", err, sizeof err)) {
            if (strncmp(err, "--set-sweep: ", 13) || mc.nsets != 0 || strcmp(mc.name, delta.name))
                abort();
            continue;
        }
        if (mc.nsets != 1) abort();
        (void)comp_check_machine(&mc, err, sizeof err);
    }
}

/* The --set list on a copy of delta, as cli_machine_load applies it;
 * then cli_machine_load itself when the machine file is the default
 * one. Returns the machine the run would use (delta's copy). */
static const machine_config *apply_sets(const cli_machine_opts *mo) {
    static machine_config mc;
    mc = delta;
    char err[4096];
    for (int i = 0; i < mo->set.n; i++) {
        const char *kv = mo->set.item[i], *eq = strchr(kv, '=');
        char key[128];
        if (!eq || eq == kv || (size_t)(eq - kv) >= sizeof key) break;
        memcpy(key, kv, (size_t)(eq - kv));
        key[eq - kv] = '\0';
        int before = mc.nsets;
        if (machine_config_set(&mc, key, eq + 1, "--set", err, sizeof err)) {
            if (strncmp(err, "--set: ", 7) || mc.nsets != before) abort();
            break;
        }
        if (mc.nsets != before + 1) abort();
    }
    (void)comp_check_machine(&mc, err, sizeof err);
    if (!mo->path && mo->set.n > 0) {
        static machine_config loaded;
        (void)cli_machine_load(mo, &loaded);
    }
    return &mc;
}

/* One parse of argv against the spec (with or without a SCENE word),
 * then the values through the helpers. */
static void parse(bool with_word, int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    cli_machine_opts mo = {0};
    obs_request rq = {0};
    int trace_max = 0;
    const char *metric = "bytes";
    /* own options, one or more of each kind */
    bool json = false, quiet = false;
    const char *mesh = NULL, *scheme = NULL, *exr = NULL, *schemes = NULL, *counts = NULL,
               *sweep = NULL;
    int procs = 0, jobs = 0, offset = INT_MIN, colour = -1;
    cli_list tags = {0};
    cli_host_opts ho = {0};
    uint64_t bytes = UINT64_MAX;
    const cli_opt own[] = {
        {"--procs", "P", "processors", CLI_INT, &procs, 1, 1 << 24},
        {"--mesh", "RxC", "the partition", CLI_TEXT, &mesh, 0, 0},
        {"--scheme", "NAME", "a scheme", CLI_TEXT, &scheme, 0, 0},
        {"-o", "F.exr", "an output file", CLI_TEXT, &exr, 0, 0},
        {"--json", NULL, "a flag", CLI_FLAG, &json, 0, 0},
        {"-q", NULL, "a short flag", CLI_FLAG, &quiet, 0, 0},
        {"--jobs", "N", "a small range", CLI_INT, &jobs, 1, 256},
        {"--offset", "N", "a range through zero", CLI_INT, &offset, -1000, 1000},
        {"--colour", "on|off", "on or off", CLI_ONOFF, &colour, 0, 0},
        {"--tag", "T", "a list (repeatable)", CLI_LIST, &tags, 0, 0},
        {"--schemes", "a,b", "a comma list of schemes", CLI_TEXT, &schemes, 0, 0},
        {"--counts", "P1,P2", "a comma list of processor counts", CLI_TEXT, &counts, 0, 0},
        {"--set-sweep", "KEY=V1,V2", "one machine key over values", CLI_TEXT, &sweep, 0, 0},
        {"--bytes", "BYTES", "a byte count", CLI_BYTES, &bytes, 0, 0},
        CLI_END};
    const cli_opt watch[] = {CLI_OBSERVER_OPTS(&rq, &trace_max, &metric), CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_opt frame_opts[] = {CLI_FRAME_OPTS(&fo), CLI_END};
    const cli_opt machine_opts[] = {CLI_MACHINE_OPTS(&mo), CLI_END};
    const cli_opt host_opts[] = {CLI_HOST_OPTS(&ho), CLI_END};
    const cli_group groups[] = {
        {"fuzz", own},         {"observer", watch},       {"scene", scene_opts},
        {"frame", frame_opts}, {"machine", machine_opts}, {"host", host_opts},
        {NULL, NULL}};
    const cli_spec spec = {"fuzz", with_word ? "SCENE" : NULL, with_word ? &so.source : NULL,
                           "the fuzz target's command", groups};

    int rc = cli_parse(&spec, argc, argv);
    if (rc != 0 && rc != 1 && rc != -1) abort();
    if (rc) return;

    /* what was stored is what was allowed */
    if (!with_word && so.source) abort();
    check_text(so.source);
    check_int(so.size, 0, 1, 1000000);
    check_int(so.ground, -1, 0, 1);
    check_int(so.deal, 0, 1, 1000000000);
    check_int(fo.width, 0, 1, RAST_MAX_SIDE);
    check_int(fo.height, 0, 1, RAST_MAX_SIDE);
    check_int(fo.opt.buffer_pixels, 0, 1, 1 << 24);
    check_int(fo.opt.max_pending, 0, 1, 1 << 20);
    check_int(trace_max, 0, 1, 1 << 30);
    check_int(rq.mosaic_width, 0, 64, RAST_MAX_SIDE);
    check_int(procs, 0, 1, 1 << 24);
    check_int(jobs, 0, 1, 256);
    check_int(offset, INT_MIN, -1000, 1000);
    check_int(colour, -1, 0, 1);
    check_text(mo.path);
    check_list(&mo.set);
    check_list(&tags);
    check_text(rq.trace_path);
    for (int k = 0; k < 2; k++) { /* a window taken is a start before an end */
        const sim_time *w = k ? rq.timeline_window : rq.trace_window;
        if ((w[0] || w[1]) && !(w[0] >= 0 && w[0] < w[1])) abort();
    }
    check_text(rq.timeline_path);
    check_text(rq.links_png);
    check_text(rq.links_csv);
    check_text(rq.mosaic_path);
    check_text(mesh);
    check_text(scheme);
    check_text(exr);
    check_text(schemes);
    check_text(counts);
    check_text(sweep);
    if (strcmp(metric, "bytes")) check_text(metric);

    /* the scene and the frame */
    int g = scene_deal_granularity(&so);
    if (g < 1 || (so.deal > 0 && g != so.deal)) abort();
    scene fake = {.view = {.width = 640, .height = 480}};
    int w, h;
    cli_frame_size(&fo, &fake, &w, &h);
    if (w < 0 || h < 0 || (fo.width && w != fo.width) || (fo.height && h != fo.height)) abort();
    comp_options co;
    int okk = cli_comp_options(&fo, &co);
    if (okk == 0 && co.no_run_ahead != fo.no_run_ahead) abort();
    if (okk == 0 && fo.k && (co.nk < 1 || co.nk > COMP_MAX_FACTORS)) abort();
    for (int i = 0; okk == 0 && i < co.nk; i++)
        if (co.k[i] < 2) abort();

    /* the host's memory limit against a few needs */
    static const uint64_t needs[] = {
        0, 1, (uint64_t)1 << 30, CLI_DEFAULT_HOST_BYTES, CLI_DEFAULT_HOST_BYTES + 1, UINT64_MAX};
    for (size_t i = 0; i < sizeof needs / sizeof needs[0]; i++) {
        int hc = cli_host_check(&spec, &ho, needs[i], "the frame");
        uint64_t limit = ho.max_bytes ? ho.max_bytes : CLI_DEFAULT_HOST_BYTES;
        if (hc != (needs[i] <= limit ? 0 : -1)) abort();
    }
    (void)bytes; /* any value cli_bytes accepts; parsing it is what is fuzzed */

    /* the observers */
    obs_links_metric m;
    if (obs_links_metric_parse(metric, &m) == 0 && m != OBS_LINKS_BYTES && m != OBS_LINKS_BUSY)
        abort();

    /* the machine, the partition, the scheme */
    const machine_config *mc = apply_sets(&mo);
    int r = 0, c = 0;
    if (mesh && machine_parse_shape(mesh, &r, &c) == 0 && (r < 1 || c < 1)) abort();
    if (procs) {
        char err[1024];
        if (machine_choose_shape(mc, procs, mesh, &r, &c, err, sizeof err) == 0) {
            if ((int64_t)r * c != procs || r > mc->mesh.rows || c > mc->mesh.cols) abort();
            if (scheme) (void)comp_scheme_accepts(scheme, r, c, err, sizeof err);
        }
    }

    /* sweep's lists */
    split_list("--schemes", schemes, scheme_item);
    split_list("--counts", counts, procs_item);
    set_sweep(sweep);
    for (int i = 0; i < tags.n; i++) split_list("--tag", tags.item[i], NULL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char *buf = malloc(size + 1);
    if (!buf) return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    char *argv[MAX_WORDS + 2];
    int argc = 0;
    argv[argc++] = "deltasim-fuzz";
    /* words separated by NUL or newline; a trailing separator ends the
     * last word rather than starting an empty one */
    for (size_t i = 0; i < size && argc <= MAX_WORDS;) {
        argv[argc++] = buf + i;
        while (i < size && buf[i] && buf[i] != '\n') i++;
        buf[i++] = '\0';
    }
    argv[argc] = NULL;
    buf_lo = buf;
    buf_hi = buf + size + 1;
    parse(true, argc, argv);
    parse(false, argc, argv);
    free(buf);
    return 0;
}
