/* sweep_plan.c: the command line that runs one cell of a sweep alone,
 * and the two files made of them: a plan (one shell line per cell, for
 * GNU parallel) and a Slurm job-array script (experiments.h,
 * exp_sweep_write_plans; docs/sweeps.md).
 *
 * The line is rebuilt from what the sweep parsed, not copied from the
 * command line it was given, so that every way of spelling the same sweep
 * gives the same line and the same fingerprint, and every input is named
 * by an absolute path that any host sharing the file system can follow.
 */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "experiments/exp_int.h"
#include "io/infile.h"
#include "io/outfile.h"

/* Whether word w needs no quotes in a POSIX shell. */
static bool plain_word(const char *w) {
    if (!*w) return false;
    for (const char *p = w; *p; p++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./,=:+-@%", *p))
            return false;
    return true;
}

/* " WORD" onto f (without the space for the first word of a line: not
 * space), in single quotes when the shell needs them (a quote
 * inside becomes '\''). Shell lines are one a cell, so a newline cannot
 * be in one: 0, or -1 with the word named in err. */
static int put_word(FILE *f, const char *w, bool shell, bool space, char *err, size_t errlen) {
    if (shell && strchr(w, '\n')) {
        snprintf(err, errlen, "'%.200s' has a newline, which no line of a plan can hold", w);
        return -1;
    }
    if (space) fputc(' ', f);
    if (!shell || plain_word(w)) {
        fputs(w, f);
        return 0;
    }
    fputc('\'', f);
    for (const char *p = w; *p; p++)
        if (*p == '\'') fputs("'\\''", f);
        else fputc(*p, f);
    fputc('\'', f);
    return 0;
}

/* Whether the scene's source is one of the generators' names. */
static bool is_generator(const char *source) {
    const char *names = scene_generator_names();
    size_t n = strlen(source);
    for (const char *p = names; n && (p = strstr(p, source)); p += n)
        if ((p == names || p[-1] == ' ') && (p[n] == ',' || !p[n])) return true;
    return false;
}

/* The absolute path of an existing file into buf; 0, or -1 with the
 * reason in err. */
static int absolute(const char *path, const char *what, char *buf, char *err, size_t errlen) {
    if (realpath(path, buf)) return 0;
    snprintf(err, errlen, "%s '%.300s': %s", what, path, strerror(errno));
    return -1;
}

/* FNV-1a, 64 bits, of n bytes, going on from h. */
static uint64_t fnv(uint64_t h, const void *p, size_t n) {
    for (const unsigned char *b = p; n--; b++) h = (h ^ *b) * 1099511628211ull;
    return h;
}

/* h going on over the bytes of file path; 0, or -1 with the reason. */
static int fnv_file(uint64_t *h, const char *path, char *err, size_t errlen) {
    char *text;
    size_t len;
    if (io_read_file(path, "input", (size_t)1 << 31, false, &text, &len, err, errlen)) return -1;
    *h = fnv(*h, text, len);
    free(text);
    return 0;
}

/* The words that change cell results, after the program's path, onto f:
 * the scene and its options, the lists, the frame, the machine and its
 * settings, the host limit. The scene and machine paths into scene_path
 * and machine_path (scene_path "" for a generator). 0, or -1. */
static int put_args(FILE *f, const exp_sweep *sw, const exp_sweep_dist *d, bool shell,
                    char *scene_path, char *machine_path, char *err, size_t errlen) {
    const exp_sweep_spec *sp = &sw->spec;
    const scene_options *so = d->so;
    char num[64], list[4096];
    int bad = 0;
    scene_path[0] = '\0';
    if (!is_generator(so->source) && absolute(so->source, "scene", scene_path, err, errlen))
        return -1;
    if (absolute(sw->mcs[0].path, "machine file", machine_path, err, errlen)) return -1;
#define WORD(w)             (bad = bad || put_word(f, (w), shell, true, err, errlen))
#define NUMBER(opt, fmt, v) (snprintf(num, sizeof num, fmt, v), WORD(opt), WORD(num))
    WORD("sweep");
    WORD(scene_path[0] ? scene_path : so->source);
    if (so->size) NUMBER("--size", "%d", so->size);
    if (so->board) WORD("--board");
    if (so->ground >= 0) WORD("--ground"), WORD(so->ground ? "on" : "off");
    if (so->two_sided) WORD("--two-sided");
    if (so->deal) NUMBER("--deal", "%d", so->deal);
    size_t at = 0;
    for (int i = 0; i < sp->nschemes && at < sizeof list; i++)
        at += (size_t)snprintf(list + at, sizeof list - at, "%s%s", i ? "," : "", sp->schemes[i]);
    WORD("--schemes"), WORD(list);
    at = 0;
    for (int i = 0; i < sp->nprocs && at < sizeof list; i++)
        at += (size_t)snprintf(list + at, sizeof list - at, "%s%d", i ? "," : "", sp->procs[i]);
    WORD("--procs"), WORD(list);
    if (sp->set_key) {
        at = (size_t)snprintf(list, sizeof list, "%s=", sp->set_key);
        for (int i = 0; i < sp->nvalues && at < sizeof list; i++)
            at += (size_t)snprintf(list + at, sizeof list - at, "%s%s", i ? "," : "",
                                   sp->set_values[i]);
        WORD("--set-sweep"), WORD(list);
    }
    if (sp->width) NUMBER("--width", "%d", sp->width), NUMBER("--height", "%d", sp->height);
    if (sp->opt.buffer_pixels) NUMBER("--buffer-pixels", "%d", sp->opt.buffer_pixels);
    if (sp->opt.max_pending) NUMBER("--max-pending", "%d", sp->opt.max_pending);
    if (sp->opt.no_run_ahead) WORD("--no-run-ahead");
    WORD("--machine"), WORD(machine_path);
    for (int i = 0; i < d->nsets; i++) WORD("--set"), WORD(d->sets[i]);
    if (shell && d->max_host_bytes) /* a limit of this host, not of the results */
        NUMBER("--max-host-memory", "%llu", (unsigned long long)d->max_host_bytes);
#undef NUMBER
#undef WORD
    return bad ? -1 : 0;
}

/* See exp_int.h. */
int exp_sweep_fingerprint(const exp_sweep *sw, const exp_sweep_dist *d, uint64_t *fp, char *err,
                          size_t errlen) {
    char *text = NULL, scene_path[PATH_MAX], machine_path[PATH_MAX];
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = put_args(f, sw, d, false, scene_path, machine_path, err, errlen);
    fclose(f);
    uint64_t h = fnv(14695981039346656037ull, text, len);
    free(text);
    if (!rc) rc = fnv_file(&h, machine_path, err, errlen);
    if (!rc && scene_path[0]) rc = fnv_file(&h, scene_path, err, errlen);
    *fp = h;
    return rc;
}

/* See exp_int.h. */
int exp_make_dir(const char *dir, char *err, size_t errlen) {
    char path[PATH_MAX];
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path) {
        snprintf(err, errlen, "--outdir '%.300s': a name too long", dir);
        return -1;
    }
    /* each parent first, as mkdir -p does: "a/b/c" makes a, a/b, a/b/c */
    for (char *p = path + 1;; p++) {
        if (*p && *p != '/') continue;
        char c = *p;
        *p = '\0';
        if (mkdir(path, 0777) && errno != EEXIST) {
            snprintf(err, errlen, "--outdir '%.300s': %s: %s", dir, path, strerror(errno));
            return -1;
        }
        if (!c) return 0;
        *p = c;
    }
}

/* Cell n's whole shell command (program, arguments, --outdir, --cell N)
 * onto f, then `end`. 0, or -1. */
static int put_line(FILE *f, const exp_sweep *sw, const exp_sweep_dist *d, const char *exe,
                    const char *outdir, int n, const char *end, char *err, size_t errlen) {
    char scene_path[PATH_MAX], machine_path[PATH_MAX], num[16];
    if (put_word(f, exe, true, false, err, errlen) ||
        put_args(f, sw, d, true, scene_path, machine_path, err, errlen))
        return -1;
    if (outdir && (put_word(f, "--outdir", true, true, err, errlen) ||
                   put_word(f, outdir, true, true, err, errlen)))
        return -1;
    snprintf(num, sizeof num, "%d", n);
    put_word(f, "--cell", true, true, err, errlen);
    put_word(f, num, true, true, err, errlen);
    fputs(end, f);
    return 0;
}

/* The Slurm script: one array task per cell, each running its plan line
 * (task N, cell N) and nothing else, with the largest cell's host memory
 * estimate as the task's memory request. */
static int put_slurm(FILE *f, const exp_sweep *sw, const exp_sweep_dist *d, const char *exe,
                     const char *outdir, char *err, size_t errlen) {
    uint64_t mib = (exp_sweep_host_bytes(sw, 1) * 6 / 5 + (1 << 20) - 1) >> 20;
    fprintf(f,
            "#!/bin/bash\n"
            "# deltasim sweep as a Slurm job array: task N runs cell N of %d alone and\n"
            "# writes its result file %s; resubmitting skips the cells\n"
            "# done already. Then: deltasim merge DIR --csv F (docs/sweeps.md).\n"
            "#SBATCH --job-name=deltasim-sweep\n"
            "#SBATCH --array=1-%d\n"
            "#SBATCH --ntasks=1\n"
            "#SBATCH --cpus-per-task=1\n"
            "# the largest cell's host memory estimate and a fifth more\n"
            "#SBATCH --mem=%lluM\n"
            "case \"${SLURM_ARRAY_TASK_ID:-}\" in\n",
            sw->ncells, outdir ? "under --outdir" : "in the directory sbatch ran in", sw->ncells,
            (unsigned long long)(mib ? mib : 1));
    for (int n = 1; n <= sw->ncells; n++) {
        fprintf(f, "%d) exec ", n);
        if (put_line(f, sw, d, exe, outdir, n, " ;;\n", err, errlen)) return -1;
    }
    fprintf(f,
            "*) echo \"deltasim sweep: SLURM_ARRAY_TASK_ID '${SLURM_ARRAY_TASK_ID:-}' is not a "
            "cell from 1 to %d\" >&2; exit 2 ;;\n"
            "esac\n",
            sw->ncells);
    return 0;
}

/* Write one of the files: the plan, or the Slurm script (slurm). 0, -1
 * for a word no line can hold, -2 when the file cannot be written. */
static int write_file(const char *path, bool slurm, const exp_sweep *sw, const exp_sweep_dist *d,
                      const char *exe, const char *outdir, char *err, size_t errlen) {
    io_out o;
    if (io_out_open(&o, path, err, errlen)) return -2;
    int rc = 0;
    if (slurm) rc = put_slurm(o.f, sw, d, exe, outdir, err, errlen);
    else
        for (int n = 1; n <= sw->ncells && !rc; n++)
            rc = put_line(o.f, sw, d, exe, outdir, n, "\n", err, errlen);
    if (rc) {
        io_out_abort(&o);
        return -1;
    }
    return io_out_commit(&o, err, errlen) ? -2 : 0;
}

/* See experiments.h. */
int exp_sweep_write_plans(const exp_sweep *sw, const exp_sweep_dist *d, char *err, size_t errlen) {
    char exe[PATH_MAX], outdir[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) {
        snprintf(err, errlen, "the program's own path (/proc/self/exe): %s", strerror(errno));
        return -1;
    }
    exe[n] = '\0';
    if (d->outdir && strchr(d->outdir, '\n')) /* refused before it is made */
        return put_word(stdout, d->outdir, true, false, err, errlen);
    if (d->outdir && (exp_make_dir(d->outdir, err, errlen) ||
                      absolute(d->outdir, "--outdir", outdir, err, errlen)))
        return -1;
    const char *od = d->outdir ? outdir : NULL;
    int rc = d->plan ? write_file(d->plan, false, sw, d, exe, od, err, errlen) : 0;
    return rc || !d->slurm ? rc : write_file(d->slurm, true, sw, d, exe, od, err, errlen);
}
