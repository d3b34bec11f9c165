/* fuzz_machine.c: libFuzzer target for the machine file reader
 * (machine_config_parse) and for settings over a parsed machine
 * (machine_config_set), with the checks of the [costs] against the
 * composition's list (comp_check_machine, machine_config_check_costs).
 *
 * The input is a machine file, then optionally a NUL byte and settings,
 * one "SECTION.KEY=VALUE" a line, each applied in turn with
 * machine_config_set to the parsed machine (as --set does).
 *
 * Promises checked:
 *  - a file either parses, and then describes a whole, consistent machine
 *    (every relation config.c checks holds; the helpers that read it do
 *    not fail), or fails with "fuzz.ini:..." in err;
 *  - a setting either succeeds (and the machine is still consistent, and
 *    its name records one more setting) or fails with "fuzz-set: ..." and
 *    leaves the machine exactly as it was;
 *  - machine_config_check_costs accepts the machine's own cost keys, and
 *    refuses a zero cost exactly when zero is not allowed.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "compose/compose.h"
#include "machine/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define NAME     "fuzz.ini"
#define SOURCE   "fuzz-set"
#define MAX_SETS 16

/* Every meaningful field of two machines equal (struct padding aside). */
static bool same_machine(const machine_config *a, const machine_config *b) {
    if (strcmp(a->name, b->name) || strcmp(a->path, b->path) || a->nsets != b->nsets) return false;
    if (a->mesh.rows != b->mesh.rows || a->mesh.cols != b->mesh.cols) return false;
    if (a->part.count != b->part.count) return false;
    for (int i = 0; i < a->part.count; i++)
        if (a->part.shape[i].procs != b->part.shape[i].procs ||
            a->part.shape[i].rows != b->part.shape[i].rows ||
            a->part.shape[i].cols != b->part.shape[i].cols)
            return false;
    if (a->cpu.clock_hz != b->cpu.clock_hz) return false;
    if (memcmp(&a->mem, &b->mem, sizeof a->mem) || memcmp(&a->net, &b->net, sizeof a->net) ||
        memcmp(&a->nx, &b->nx, sizeof a->nx) || memcmp(&a->pix, &b->pix, sizeof a->pix))
        return false;
    if (a->costs.count != b->costs.count || strcmp(a->costs.origin, b->costs.origin)) return false;
    for (int i = 0; i < a->costs.count; i++) {
        const machine_cost *x = &a->costs.at[i], *y = &b->costs.at[i];
        if (strcmp(x->key, y->key) || x->value != y->value || x->line != y->line ||
            strcmp(x->origin, y->origin))
            return false;
    }
    return true;
}

/* A NUL within n bytes of s. */
static bool terminated(const char *s, size_t n) { return memchr(s, '\0', n) != NULL; }

/* The relations a parsed (or set) machine keeps; abort when one fails. */
static void check_machine(machine_config *cfg) {
    if (!terminated(cfg->name, sizeof cfg->name) || !cfg->name[0]) abort();
    if (!terminated(cfg->path, sizeof cfg->path)) abort();
    if (cfg->mesh.rows < 1 || cfg->mesh.rows > 1000000) abort();
    if (cfg->mesh.cols < 1 || cfg->mesh.cols > 1000000) abort();
    if (cfg->cpu.clock_hz == 0) abort();
    if (cfg->mem.node_bytes == 0 || cfg->mem.triangle_bytes == 0 || cfg->mem.frame_pixel_bytes == 0)
        abort();
    if (cfg->mem.reserve_bytes + cfg->mem.program_bytes >= cfg->mem.node_bytes) abort();
    if (cfg->net.router_delay_ps <= 0 || cfg->net.channel_bandwidth == 0 ||
        cfg->net.injection_bandwidth == 0 || cfg->net.ejection_bandwidth == 0)
        abort();
    if (cfg->pix.record_bytes == 0) abort();
    if (cfg->part.count < 0 || cfg->part.count > MACHINE_MAX_SHAPES) abort();
    for (int i = 0; i < cfg->part.count; i++) {
        const machine_shape *s = &cfg->part.shape[i];
        if (s->rows < 1 || s->cols < 1 || (int64_t)s->rows * s->cols != s->procs) abort();
        if (s->rows > cfg->mesh.rows || s->cols > cfg->mesh.cols) abort();
        int r, c;
        if (!machine_default_shape(cfg, s->procs, &r, &c) || r != s->rows || c != s->cols) abort();
        char err[512];
        if (machine_choose_shape(cfg, s->procs, NULL, &r, &c, err, sizeof err)) abort();
    }
    if (cfg->costs.count < 0 || cfg->costs.count > MACHINE_MAX_COSTS) abort();
    for (int i = 0; i < cfg->costs.count; i++) {
        machine_cost *c = &cfg->costs.at[i];
        size_t n = strnlen(c->key, sizeof c->key);
        if (n == sizeof c->key || n <= 7 || strcmp(c->key + n - 7, "_cycles")) abort();
        if (!terminated(c->origin, sizeof c->origin)) abort();
        /* (machine_cycles_field gives an [nx] key first, so a [costs] entry
         * named like one is not its answer) */
        if (machine_cost_find(cfg, c->key) != c || !machine_cycles_field(cfg, c->key)) abort();
        if (c->value > 1000000000000ull + 999) abort();
        (void)machine_mcycles_to_ps(cfg, c->value);
    }
    /* the time arithmetic over the parsed numbers */
    (void)machine_cycles_to_ps(cfg, cfg->nx.send_overhead / MACHINE_MCYCLES_PER_CYCLE);
    (void)machine_mcycles_to_ps(cfg, cfg->nx.send_byte * 65536);
    (void)machine_stream_ps(65536 + cfg->net.header_bytes, cfg->net.channel_bandwidth);
    (void)machine_stream_ps(cfg->net.packet_bytes, cfg->net.injection_bandwidth);
    (void)machine_stream_ps(cfg->pix.record_bytes * 512, cfg->net.ejection_bandwidth);
}

/* The [costs] checks: the machine's own keys are accepted, a zero refused
 * exactly when zero is not allowed; then the composition's own list. */
static void check_costs(const machine_config *cfg) {
    machine_cost_use use[MACHINE_MAX_COSTS];
    size_t n = (size_t)cfg->costs.count;
    bool any_zero = false;
    for (size_t i = 0; i < n; i++) {
        use[i] = (machine_cost_use){cfg->costs.at[i].key, true};
        any_zero |= cfg->costs.at[i].value == 0;
    }
    char err[1024];
    if (machine_config_check_costs(cfg, use, n, err, sizeof err)) abort();
    for (size_t i = 0; i < n; i++) use[i].zero_ok = false;
    err[0] = '\0';
    int rc = machine_config_check_costs(cfg, use, n, err, sizeof err);
    if ((rc != 0) != any_zero || (rc && !err[0])) abort();
    if (n > 0) { /* one key fewer: that entry is now unknown */
        rc = machine_config_check_costs(cfg, use + 1, n - 1, err, sizeof err);
        if (rc != -1) abort();
    }
    err[0] = '\0';
    rc = comp_check_machine(cfg, err, sizeof err);
    if (rc != 0 && (rc != -1 || !err[0])) abort();
}

/* Apply one "SECTION.KEY=VALUE" line to cfg and check the promises. */
static void check_setting(machine_config *cfg, char *line) {
    char *eq = strchr(line, '=');
    const char *key = line, *value = "";
    if (eq) {
        *eq = '\0';
        value = eq + 1;
    }
    static machine_config before;
    before = *cfg;
    char err[2048];
    err[0] = '\0';
    if (machine_config_set(cfg, key, value, SOURCE, err, sizeof err)) {
        if (strncmp(err, SOURCE ": ", sizeof SOURCE + 1) || !same_machine(cfg, &before)) abort();
        return;
    }
    if (cfg->nsets != before.nsets + 1) abort();
    check_machine(cfg);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    /* the file up to the first NUL, the settings after it */
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    size_t flen = strlen(text);

    static machine_config cfg;
    char err[2048];
    err[0] = '\0';
    if (machine_config_parse(text, NAME, &cfg, err, sizeof err)) {
        if (strncmp(err, NAME ":", sizeof NAME)) abort();
        free(text);
        return 0;
    }
    if (strcmp(cfg.path, NAME) || cfg.nsets != 0) abort();
    check_machine(&cfg);
    check_costs(&cfg);

    if (flen < size) {
        char *p = text + flen + 1, *end = text + size;
        for (int k = 0; k < MAX_SETS && p < end; k++) {
            char *nl = memchr(p, '\n', (size_t)(end - p));
            if (nl) *nl = '\0';
            check_setting(&cfg, p); /* stops at a NUL inside the line */
            p = nl ? nl + 1 : end;
        }
        check_costs(&cfg);
    }
    free(text);
    return 0;
}
