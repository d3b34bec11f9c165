/* cmd_calibrate.c: `deltasim calibrate`: fit the free node costs to the
 * Teapot rows of the paper's Table 2.
 *
 *   deltasim calibrate [--machine F] [--fit F] [--jobs N] [--max-iter N]
 *                      [--dry-run]
 *
 * The free `_cycles` keys, at most eight, and their bounds are listed in a
 * fit file (machine/calibrate.ini beside the machine file), each with the
 * reason for its bounds. Every other number stays the machine file's. The
 * fit minimizes the sum of squared relative errors of the simulated rates
 * (triangles per second) of the 14 Teapot cells, DPFL and DPFSL at 8 to 512
 * nodes, with GSL's trust-region Levenberg-Marquardt. Bounds are kept by
 * fitting u with cost = lo + (hi - lo) (1 + tanh u) / 2. The Jacobian is a
 * forward difference of whole simulated runs (a step of 0.05 in u), since
 * simulated time is an integer and an infinitesimal step moves nothing.
 * The fitted values (to a thousandth of a cycle, the machine file's
 * resolution) and the residuals go back into the machine file (in place,
 * atomically); the Tree is never run.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <ini.h>

#include "cli/cells.h"
#include "cli/cli.h"
#include "cli/ini_edit.h"
#include "cli/paper.h"
#include "machine/config.h"

#define MAX_FREE 8
#define NCELLS (2 * PAPER_NPROCS)
#define DIFF_STEP 0.05

static const char *const fit_schemes[2] = {"dpfl", "dpfsl"};

typedef struct free_key {
    char key[64];
    double lo, hi, start;
    int line;
    bool has_lo, has_hi;
} free_key;

typedef struct fit {
    machine_config base;
    free_key fk[MAX_FREE];
    int nfree;
    const char *fit_path;
    char err[512];
    scene teapot;
    cli_cell cells[NCELLS];
    int jobs;
    FILE *file;             /* the fit file while inih reads it */
    int line;               /* the line inih is on */
    int evals, runs;
    bool failed;
} fit;

/* Cost of free key j at the unconstrained value u. */
static double to_cost(const free_key *k, double u) {
    return k->lo + (k->hi - k->lo) * 0.5 * (1.0 + tanh(u));
}

/* The u that gives cost x (x clamped strictly inside the bounds). */
static double to_u(const free_key *k, double x) {
    double t = 2.0 * (x - k->lo) / (k->hi - k->lo) - 1.0;
    if (t > 0.999) t = 0.999;
    if (t < -0.999) t = -0.999;
    return atanh(t);
}

/* Thousandths of a cycle nearest to x cycles. */
static machine_mcycles to_mcycles(double x) {
    return (machine_mcycles)llround(x * MACHINE_MCYCLES_PER_CYCLE);
}

/* inih handler for the fit file: one section per free key, with min, max. */
static int fit_handler(void *user, const char *section, const char *key,
                       const char *value) {
    fit *F = user;
    int lineno = F->line;
    if (F->failed) return 0;
    int j;
    for (j = 0; j < F->nfree; j++)
        if (!strcmp(F->fk[j].key, section)) break;
    if (j == F->nfree) {
        machine_mcycles *field = machine_cycles_field(&F->base, section);
        if (!field) {
            snprintf(F->err, sizeof F->err, "%s:%d: [%s]: not a _cycles key of the "
                     "machine file", F->fit_path, lineno, section);
            F->failed = true;
            return 0;
        }
        if (F->nfree == MAX_FREE) {
            snprintf(F->err, sizeof F->err, "%s:%d: [%s]: at most %d free keys",
                     F->fit_path, lineno, section, MAX_FREE);
            F->failed = true;
            return 0;
        }
        free_key *k = &F->fk[F->nfree++];
        memset(k, 0, sizeof *k);
        snprintf(k->key, sizeof k->key, "%s", section);
        k->line = lineno;
        k->start = (double)*field / MACHINE_MCYCLES_PER_CYCLE;
    }
    free_key *k = &F->fk[j];
    if (!strcmp(key, "why")) return 1;
    char *end;
    errno = 0;
    double v = strtod(value, &end);
    if (errno || *end || !isfinite(v) || v <= 0) {
        snprintf(F->err, sizeof F->err, "%s:%d: [%s] %s: '%s' (expected a positive "
                 "number of cycles)", F->fit_path, lineno, section, key, value);
        F->failed = true;
        return 0;
    }
    if (!strcmp(key, "min")) { k->lo = v; k->has_lo = true; }
    else if (!strcmp(key, "max")) { k->hi = v; k->has_hi = true; }
    else {
        snprintf(F->err, sizeof F->err, "%s:%d: [%s] %s: unknown key (expected min, "
                 "max or why)", F->fit_path, lineno, section, key);
        F->failed = true;
        return 0;
    }
    return 1;
}

/* inih's reader for the fit file: fgets that counts lines. */
static char *fit_reader(char *str, int num, void *stream) {
    fit *F = stream;
    char *r = fgets(str, num, F->file);
    if (r) F->line++;
    return r;
}

/* Read the fit file; 0, or -1 with a message in F->err. */
static int read_fit_file(fit *F) {
    FILE *f = fopen(F->fit_path, "r");
    if (!f) {
        snprintf(F->err, sizeof F->err, "%s: cannot open fit file: %s", F->fit_path,
                 strerror(errno));
        return -1;
    }
    F->file = f;
    int rc = ini_parse_stream(fit_reader, F, fit_handler, F);
    fclose(f);
    if (F->failed) return -1;
    if (rc) {
        snprintf(F->err, sizeof F->err, "%s:%d: expected [key], min = N, max = N "
                 "or why = text", F->fit_path, rc);
        return -1;
    }
    if (!F->nfree) {
        snprintf(F->err, sizeof F->err, "%s: no free keys", F->fit_path);
        return -1;
    }
    for (int j = 0; j < F->nfree; j++) {
        free_key *k = &F->fk[j];
        if (!k->has_lo || !k->has_hi || k->lo >= k->hi) {
            snprintf(F->err, sizeof F->err, "%s:%d: [%s]: needs min < max", F->fit_path,
                     k->line, k->key);
            return -1;
        }
        if (k->start <= k->lo || k->start >= k->hi)
            k->start = 0.5 * (k->lo + k->hi);
    }
    return 0;
}

/* Run the Teapot cells with the free costs at u; residuals into r (NULL:
 * keep the cells only). Returns 0, or -1 when a cell failed. */
static int evaluate(fit *F, const double *u, double *r) {
    machine_config mc = F->base;
    for (int j = 0; j < F->nfree; j++)
        *machine_cycles_field(&mc, F->fk[j].key) = to_mcycles(to_cost(&F->fk[j], u[j]));
    F->evals++;
    F->runs += NCELLS;
    if (cli_run_cells(F->cells, NCELLS, &mc, F->jobs, NULL, true)) return -1;
    if (r)
        for (int i = 0; i < NCELLS; i++) {
            const cli_cell *c = &F->cells[i];
            double paper = paper_rate("teapot", c->scheme, c->procs);
            r[i] = c->fits ? cli_cell_rate(c) / paper - 1.0 : 1.0;
        }
    return 0;
}

/* GSL: residual vector at x. */
static int gsl_f(const gsl_vector *x, void *params, gsl_vector *f) {
    fit *F = params;
    double u[MAX_FREE], r[NCELLS];
    for (int j = 0; j < F->nfree; j++) u[j] = gsl_vector_get(x, (size_t)j);
    if (evaluate(F, u, r)) return GSL_EBADFUNC;
    for (int i = 0; i < NCELLS; i++) gsl_vector_set(f, (size_t)i, r[i]);
    return GSL_SUCCESS;
}

/* GSL: forward-difference Jacobian at x (a step of DIFF_STEP in u). */
static int gsl_df(const gsl_vector *x, void *params, gsl_matrix *J) {
    fit *F = params;
    double u[MAX_FREE], r0[NCELLS], r1[NCELLS];
    for (int j = 0; j < F->nfree; j++) u[j] = gsl_vector_get(x, (size_t)j);
    if (evaluate(F, u, r0)) return GSL_EBADFUNC;
    for (int j = 0; j < F->nfree; j++) {
        double keep = u[j];
        u[j] = keep + DIFF_STEP;
        if (evaluate(F, u, r1)) return GSL_EBADFUNC;
        u[j] = keep;
        for (int i = 0; i < NCELLS; i++)
            gsl_matrix_set(J, (size_t)i, (size_t)j, (r1[i] - r0[i]) / DIFF_STEP);
    }
    return GSL_SUCCESS;
}

/* GSL: one line of progress per iteration. */
static void progress(const size_t iter, void *params,
                     const gsl_multifit_nlinear_workspace *w) {
    fit *F = params;
    gsl_vector *f = gsl_multifit_nlinear_residual(w);
    gsl_vector *x = gsl_multifit_nlinear_position(w);
    fprintf(stderr, "calibrate: iteration %zu, rms error %.3f%%, %d runs:", iter,
            100.0 * gsl_blas_dnrm2(f) / sqrt((double)NCELLS), F->runs);
    for (int j = 0; j < F->nfree; j++)
        fprintf(stderr, " %s=%.3f", F->fk[j].key,
                to_cost(&F->fk[j], gsl_vector_get(x, (size_t)j)));
    fputc('\n', stderr);
}

/* Append printf-style text to a growing buffer. */
static void bprintf(char *buf, size_t cap, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void bprintf(char *buf, size_t cap, const char *fmt, ...) {
    size_t n = strlen(buf);
    if (n + 1 >= cap) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + n, cap - n, fmt, ap);
    va_end(ap);
}

/* The residual table of the current cells, for the terminal and the file. */
static void residual_table(const fit *F, char *buf, size_t cap, double *mean_abs,
                           double *max_abs) {
    double sum = 0, mx = 0;
    bprintf(buf, cap, "%-6s %-6s %5s %12s %12s %8s\n", "scene", "scheme", "procs",
            "paper", "simulated", "error");
    for (int i = 0; i < NCELLS; i++) {
        const cli_cell *c = &F->cells[i];
        double paper = paper_rate("teapot", c->scheme, c->procs);
        double sim = cli_cell_rate(c), e = sim / paper - 1.0;
        sum += fabs(e);
        if (fabs(e) > mx) mx = fabs(e);
        bprintf(buf, cap, "%-6s %-6s %5d %12.0f %12.0f %+7.2f%%\n", "teapot", c->scheme,
                c->procs, paper, sim, 100.0 * e);
    }
    *mean_abs = sum / NCELLS;
    *max_abs = mx;
}

/* Print the usage line to f. */
static void usage(FILE *f) {
    fputs("usage: deltasim calibrate [--machine F] [--fit F] [--jobs N] [--max-iter N] "
          "[--dry-run]\n"
          "  fits the free _cycles keys listed in the fit file (default calibrate.ini\n"
          "  beside the machine file) to the Teapot rows of Table 2 and writes them\n"
          "  into the machine file; --dry-run prints the fit without writing\n", f);
}

/* deltasim calibrate (see the top of this file). */
int cmd_calibrate(int argc, char **argv) {
    const char *machine_path = NULL, *fit_path = NULL;
    int jobs = 2, max_iter = 25;
    bool dry = false;
    const cli_opt opts[] = {{"--machine", .text = &machine_path},
                            {"--fit", .text = &fit_path},
                            {"--jobs", .num = &jobs, .lo = 1, .hi = 64},
                            {"--max-iter", .num = &max_iter, .lo = 0, .hi = 1000},
                            {"--dry-run", .flag = &dry},
                            {.name = NULL}};
    int parsed = cli_options("calibrate", argc, argv, opts, usage);
    if (parsed) return parsed > 0 ? CLI_OK : CLI_USAGE;
    static fit F;
    memset(&F, 0, sizeof F);
    F.jobs = jobs;
    if (cli_machine_load(machine_path, &F.base)) return CLI_USAGE;
    char default_fit[sizeof F.base.path + 32];
    if (!fit_path) {
        snprintf(default_fit, sizeof default_fit, "%s", F.base.path);
        char *slash = strrchr(default_fit, '/');
        strcpy(slash ? slash + 1 : default_fit, "calibrate.ini");
        fit_path = default_fit;
    }
    F.fit_path = fit_path;
    if (read_fit_file(&F)) {
        cli_error("%s", F.err);
        return CLI_USAGE;
    }
    scene_options so = {.source = "teapot", .ground = -1};
    if (cli_scene_load(&so, &F.teapot)) return CLI_INTERNAL;
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < PAPER_NPROCS; i++) {
            cli_cell *c = &F.cells[s * PAPER_NPROCS + i];
            c->s = &F.teapot;
            c->scene_name = "teapot";
            c->scheme = fit_schemes[s];
            c->procs = paper_procs[i];
        }

    const size_t p = (size_t)F.nfree;
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    par.trs = gsl_multifit_nlinear_trs_lm;
    gsl_multifit_nlinear_workspace *w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, NCELLS, p);
    gsl_multifit_nlinear_fdf fdf = {.f = gsl_f, .df = gsl_df, .fvv = NULL,
                                    .n = NCELLS, .p = p, .params = &F};
    gsl_vector *x = gsl_vector_alloc(p);
    for (size_t j = 0; j < p; j++)
        gsl_vector_set(x, j, to_u(&F.fk[j], F.fk[j].start));
    gsl_set_error_handler_off();
    fprintf(stderr, "calibrate: %d free keys from %s, %d Teapot cells, %d jobs\n",
            F.nfree, fit_path, NCELLS, jobs);
    int rc = gsl_multifit_nlinear_init(x, &fdf, w), info = 0;
    if (rc == GSL_SUCCESS && max_iter > 0)
        rc = gsl_multifit_nlinear_driver((size_t)max_iter, 1e-4, 1e-8, 1e-8, progress,
                                         &F, &info, w);
    if (rc == GSL_EMAXITER) rc = GSL_SUCCESS;   /* keep the best point so far */
    double u[MAX_FREE], cost[MAX_FREE];
    gsl_vector *xb = gsl_multifit_nlinear_position(w);
    for (size_t j = 0; j < p; j++) {
        u[j] = gsl_vector_get(xb, j);
        cost[j] = (double)to_mcycles(to_cost(&F.fk[j], u[j])) / MACHINE_MCYCLES_PER_CYCLE;
    }
    size_t iters = gsl_multifit_nlinear_niter(w);
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(x);
    if (rc != GSL_SUCCESS || evaluate(&F, u, NULL)) {
        cli_error("calibrate: the fit failed (%s)%s%s", gsl_strerror(rc),
                  F.cells[0].note[0] ? ": " : "", F.cells[0].note);
        scene_free(&F.teapot);
        return CLI_INTERNAL;
    }

    static char block[16384];
    block[0] = '\0';
    double mean_abs, max_abs;
    bprintf(block, sizeof block,
            "Fitted on the Teapot rows of Table 2 (DPFL and DPFSL, 8 to 512 nodes):\n"
            "least squares on the relative error of the rate, %d free keys with the\n"
            "bounds of calibrate.ini, %zu iterations, %d simulated runs.\n", F.nfree,
            iters, F.runs);
    for (int j = 0; j < F.nfree; j++)
        bprintf(block, sizeof block, "  %-24s = %10.3f   (bounds %g .. %g)\n",
                F.fk[j].key, cost[j], F.fk[j].lo, F.fk[j].hi);
    residual_table(&F, block, sizeof block, &mean_abs, &max_abs);
    bprintf(block, sizeof block, "mean |error| %.2f%%, max |error| %.2f%%\n",
            100.0 * mean_abs, 100.0 * max_abs);
    block[strlen(block) - 1] = '\0';
    fputs(block, stdout);
    fputc('\n', stdout);

    if (!dry) {
        const char *keys[MAX_FREE];
        char vals[MAX_FREE][32];
        const char *vp[MAX_FREE];
        for (int j = 0; j < F.nfree; j++) {
            keys[j] = F.fk[j].key;
            snprintf(vals[j], sizeof vals[j], "%.3f", cost[j]);
            vp[j] = vals[j];
        }
        if (ini_edit(F.base.path, keys, vp, F.nfree, block, F.err, sizeof F.err)) {
            cli_error("%s", F.err);
            scene_free(&F.teapot);
            return CLI_INTERNAL;
        }
        fprintf(stderr, "calibrate: wrote %d values into %s\n", F.nfree, F.base.path);
    }
    scene_free(&F.teapot);
    return CLI_OK;
}
