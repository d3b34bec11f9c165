/* sweep_cell.c: one cell of a spread-out sweep run alone into its own
 * result file, and the merge of those files back into the sweep's CSV
 * (experiments.h, exp_sweep_cell and exp_merge_read; the file's format is
 * in docs/outputs.md).
 *
 * A result file is written whole or not at all (io/outfile.h), so a cell
 * killed half-way leaves no file: it is missing, and the next run of the
 * plan runs it again. A file that says the cell is done, for the same
 * fingerprint, is what makes a rerun skip it.
 */
#include <dirent.h>
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "experiments/exp_int.h"
#include "io/infile.h"
#include "io/outfile.h"

/* A result file read back: its first line's figures and its two CSV
 * lines. */
typedef struct cell_file {
    int n, m;
    uint64_t fp;
    bool ok;
    char *why;          /* why the cell failed; "" when ok           */
    char *header, *row; /* the CSV header line (without its newline),
                           the cell's line (with it)                 */
    char *text;         /* the file, cut into the parts above        */
} cell_file;

/* Most cells a sweep can have: values x schemes x processor counts. */
#define MAX_CELLS (EXP_SWEEP_MAX_LIST * EXP_SWEEP_MAX_LIST * EXP_SWEEP_MAX_LIST)

/* The line at *p, up to and with its newline; *p moves past it. NULL
 * when there is no whole line. */
static char *next_line(char **p) {
    char *nl = strchr(*p, '\n'), *line = *p;
    if (!nl) return NULL;
    *p = nl + 1;
    return line;
}

/* Read result file path into *c (free c->text after); 0, or -1 with
 * "PATH: why" in err. */
static int read_cell(const char *path, cell_file *c, char *err, size_t errlen) {
    size_t len;
    memset(c, 0, sizeof *c);
    if (io_read_file(path, "cell result", 1 << 20, true, &c->text, &len, err, errlen)) return -1;
    char *p = c->text, *first = next_line(&p), *hdr = next_line(&p), *row = next_line(&p);
    int at = 0;
    if (first && hdr && row && !*p) {
        hdr[-1] = row[-1] = '\0'; /* the row keeps its newline, the end of the file */
        sscanf(first, "# deltasim sweep cell %d of %d, sweep %16" SCNx64 ": %n", &c->n, &c->m,
               &c->fp, &at);
        c->header = hdr;
        c->row = row;
        c->why = first + at;
        c->ok = at && !strcmp(c->why, "ok");
    }
    if (!at || c->n < 1 || c->n > c->m || c->m > MAX_CELLS ||
        (!c->ok && strncmp(c->why, "failed: ", 8))) {
        snprintf(err, errlen, "%.300s: not a result file of a deltasim sweep cell", path);
        free(c->text);
        c->text = NULL;
        return -1;
    }
    if (!c->ok) c->why += 8;
    return 0;
}

/* Write cell i's result file at path: the first line, the CSV header and
 * the cell's line. 0, or -1 with the reason in err. */
static int write_cell(const exp_sweep *sw, int i, uint64_t fp, const char *path, char *err,
                      size_t errlen) {
    const exp_cell *c = &sw->cells[i];
    io_out o;
    if (io_out_open(&o, path, err, errlen)) return -1;
    fprintf(o.f, "# deltasim sweep cell %d of %d, sweep %016" PRIx64 ": ", i + 1, sw->ncells, fp);
    if (!c->r.status) {
        fputs("ok\n", o.f);
    } else {
        fprintf(o.f, "failed: %s P=%d: ", c->scheme, c->procs);
        for (const char *p = c->r.note; *p; p++) fputc(*p == '\n' ? ' ' : *p, o.f);
        fputc('\n', o.f);
    }
    exp_sweep_print_csv_header(sw, o.f);
    exp_sweep_print_csv_row(sw, i, o.f);
    return io_out_commit(&o, err, errlen);
}

/* See experiments.h. */
int exp_sweep_cell(exp_sweep *sw, const exp_sweep_dist *d, char *err, size_t errlen) {
    int n = d->cell;
    uint64_t fp;
    char path[PATH_MAX + 32];
    if (n < 1 || n > sw->ncells) {
        snprintf(err, errlen, "--cell %d: the sweep has %d cells (1 to %d)", n, sw->ncells,
                 sw->ncells);
        return -1;
    }
    if (exp_sweep_fingerprint(sw, d, &fp, err, errlen) ||
        (d->outdir && exp_make_dir(d->outdir, err, errlen)))
        return -1;
    snprintf(path, sizeof path, "%s/" EXP_CELL_FILE_FORMAT, d->outdir ? d->outdir : ".", n);
    if (!access(path, F_OK)) {
        cell_file c;
        if (read_cell(path, &c, err, errlen)) return -1;
        bool same = c.n == n && c.m == sw->ncells && c.fp == fp, ok = c.ok;
        free(c.text);
        if (!same) {
            snprintf(err, errlen,
                     "%.300s holds a cell of another sweep (fingerprint %016" PRIx64
                     ", this one's %016" PRIx64 "): use another --outdir, or remove it",
                     path, c.fp, fp);
            return -1;
        }
        if (ok) {
            fprintf(stderr, "sweep: cell %d of %d: done already (%s), skipped\n", n, sw->ncells,
                    path);
            return 0;
        }
    }
    char label[64];
    snprintf(label, sizeof label, "sweep: cell %d of %d: ", n, sw->ncells);
    exp_run_cells(&sw->cells[n - 1], 1, &sw->mcs[0], 1, label, false);
    if (write_cell(sw, n - 1, fp, path, err, errlen)) return -2;
    const exp_cell *c = &sw->cells[n - 1];
    if (!c->r.status) return 0;
    snprintf(err, errlen, "cell %d of %d (%s P=%d) failed: %s; %s says so", n, sw->ncells,
             c->scheme, c->procs, c->r.note, path);
    return -2;
}

/* See experiments.h. */
int exp_sweep_spread(exp_sweep *sw, const exp_sweep_dist *d, char *err, size_t errlen) {
    const char *bad = NULL;
    if (!d->plan && !d->slurm && !d->cell)
        bad = d->outdir ? "--outdir goes with --plan, --slurm or --cell" : NULL;
    else if (d->csv)
        bad = "--csv is for a sweep run here (deltasim merge writes a spread-out one's CSV)";
    else if (d->cell && (d->plan || d->slurm))
        bad = "--cell runs one cell: no --plan or --slurm with it";
    else
        return d->cell ? exp_sweep_cell(sw, d, err, errlen)
                       : exp_sweep_write_plans(sw, d, err, errlen);
    if (bad) snprintf(err, errlen, "%s", bad);
    return bad ? -1 : 1;
}

/* Whether a file name is a cell's result ("cell-NNNNNN.csv"); its number
 * into *n. */
static bool cell_name(const char *name, int *n) {
    if (strlen(name) != 15 || strncmp(name, "cell-", 5) || strcmp(name + 11, ".csv")) return false;
    *n = 0;
    for (int i = 5; i < 11; i++) {
        if (name[i] < '0' || name[i] > '9') return false;
        *n = *n * 10 + (name[i] - '0');
    }
    return true;
}

/* Take result file `name` (cell n) of dir into m, the first one setting
 * the sweep (*fp and m's arrays); a failed cell's reason into why[n - 1].
 * 0, or -1 with the reason in err. */
static int take(exp_merge *m, char ***why, const char *dir, const char *name, int n, uint64_t *fp,
                char *err, size_t errlen) {
    char path[PATH_MAX + 32];
    cell_file c;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (read_cell(path, &c, err, errlen)) return -1;
    int rc = -1;
    if (c.n != n) {
        snprintf(err, errlen, "%.300s: holds cell %d, not %d", path, c.n, n);
    } else if (m->ncells && (c.m != m->ncells || c.fp != *fp || strcmp(c.header, m->header))) {
        snprintf(err, errlen,
                 "%.300s: a cell of another sweep (%d cells, fingerprint %016" PRIx64
                 ") than the others (%d cells, %016" PRIx64 ")",
                 path, c.m, c.fp, m->ncells, *fp);
    } else if (!m->ncells &&
               (!(m->row = calloc((size_t)c.m, sizeof *m->row)) ||
                !(m->failed = calloc((size_t)c.m, sizeof *m->failed)) ||
                !(*why = calloc((size_t)c.m, sizeof **why)) || !(m->header = strdup(c.header)))) {
        snprintf(err, errlen, "out of memory for %d cells", c.m);
    } else {
        m->ncells = c.m; /* n <= c.m: read_cell checks it */
        *fp = c.fp;
        m->failed[n - 1] = !c.ok;
        m->row[n - 1] = strdup(c.row);
        if (!c.ok) (*why)[n - 1] = strdup(c.why);
        rc = m->row[n - 1] ? 0 : -1;
        if (rc) snprintf(err, errlen, "out of memory");
    }
    free(c.text);
    return rc;
}

/* The missing and failed cells of m named in err (as many as fit), with
 * their count; why[i] is the reason cell i + 1 failed. */
static void name_gaps(exp_merge *m, const char *dir, char **why, char *err, size_t errlen) {
    size_t at = 0;
    err[0] = '\0';
    for (int i = 0; i < m->ncells; i++) {
        if (m->row[i] && !m->failed[i]) continue;
        if (!m->row[i]) m->missing++;
        if (m->failed[i]) m->nfailed++;
        if (at + 300 >= errlen) continue; /* keep room for the count */
        if (!m->row[i])
            at += (size_t)snprintf(err + at, errlen - at,
                                   "cell %d missing (no %.100s/" EXP_CELL_FILE_FORMAT "); ", i + 1,
                                   dir, i + 1);
        else
            at += (size_t)snprintf(err + at, errlen - at, "cell %d failed: %.150s; ", i + 1,
                                   why[i] ? why[i] : "");
    }
    snprintf(err + at, errlen - at, "of %d cells, %d missing and %d failed", m->ncells, m->missing,
             m->nfailed);
}

/* See experiments.h. */
int exp_merge_read(exp_merge *m, const char *dir, char *err, size_t errlen) {
    memset(m, 0, sizeof *m);
    DIR *dp = opendir(dir);
    if (!dp) {
        snprintf(err, errlen, "%.300s: %s", dir, strerror(errno));
        return -1;
    }
    uint64_t fp = 0;
    char **why = NULL;
    int rc = 0, n;
    for (struct dirent *e; !rc && (e = readdir(dp));)
        if (cell_name(e->d_name, &n)) rc = take(m, &why, dir, e->d_name, n, &fp, err, errlen);
    closedir(dp);
    if (!rc && !m->ncells) {
        snprintf(err, errlen, "%.300s: no cell result files (cell-NNNNNN.csv) in it", dir);
        rc = -1;
    }
    if (!rc) {
        name_gaps(m, dir, why, err, errlen);
        rc = m->missing || m->nfailed ? -2 : 0;
    }
    for (int i = 0; why && i < m->ncells; i++) free(why[i]);
    free(why);
    return rc;
}

/* See experiments.h. */
void exp_merge_print(FILE *f, void *arg) {
    const exp_merge *m = arg;
    fputs(m->header, f);
    fputc('\n', f);
    for (int i = 0; i < m->ncells; i++)
        if (m->row[i]) fputs(m->row[i], f);
}

/* See experiments.h. */
void exp_merge_free(exp_merge *m) {
    for (int i = 0; m->row && i < m->ncells; i++) free(m->row[i]);
    free(m->row);
    free(m->failed);
    free(m->header);
    memset(m, 0, sizeof *m);
}
