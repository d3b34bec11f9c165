/* model_out.c: the model's choice among the registered schemes and its
 * outputs (model.h). */
#include <stdio.h>
#include <string.h>

#include "experiments/experiments.h"
#include "experiments/model.h"
#include "io/json.h"

/* See model.h. Every registered scheme is tried: the registry is the list,
 * so a scheme added later is either modelled or named in `unknown`. */
int exp_model_auto(const exp_mstats *st, const machine_config *mc, int rows, int cols, int deal,
                   const comp_options *opt, exp_model *best, char *unknown, size_t unknown_len,
                   char *err, size_t errlen) {
    bool have = false, have_fit = false;
    size_t used = 0;
    if (unknown_len) unknown[0] = '\0';
    for (int i = 0; i < comp_scheme_count(); i++) {
        const char *name = comp_scheme_name(i);
        char why[512];
        if (!comp_scheme_accepts(name, rows, cols, why, sizeof why)) continue;
        exp_model m;
        int rc = exp_model_eval(st, mc, name, rows, cols, deal, opt, &m, why, sizeof why);
        if (rc == EXP_MODEL_UNKNOWN) {
            if (used < unknown_len)
                used += (size_t)snprintf(unknown + used, unknown_len - used, "%s%s",
                                         used ? "," : "", name);
            continue;
        }
        if (rc) continue; /* e.g. an image too small for this scheme's map */
        /* a scheme that fits beats one that does not; then the faster */
        bool better =
            !have || (m.fits && !have_fit) || (m.fits == have_fit && m.frame_s < best->frame_s);
        if (better) {
            *best = m;
            have = true;
            have_fit = m.fits;
        }
    }
    if (!have) {
        snprintf(err, errlen, "no registered scheme the model knows accepts a %dx%d mesh", rows,
                 cols);
        return -1;
    }
    return 0;
}

/* See model.h. */
void exp_model_print_text(const exp_model *m, const char *scene_name, const machine_config *mc,
                          FILE *f) {
    fprintf(f, "model %s: %s on %d nodes (%dx%d) of %s\n", scene_name, m->scheme, m->procs, m->rows,
            m->cols, mc->name);
    fprintf(f, "  frame %.6f s = render %.6f s + compose %.6f s\n", m->frame_s, m->render_s,
            m->compose_s);
    for (int i = 0; i < m->nterms; i++)
        fprintf(f, "  %-8s %.6f s  %s\n", m->term[i].state, m->term[i].seconds, m->term[i].name);
    fprintf(f, "  %.0f messages, %.0f bytes; node memory %.0f bytes (%s)\n", m->messages, m->bytes,
            m->mem_bytes, m->fits ? "fits" : "does not fit");
}

/* See model.h. */
void exp_model_print_json(const exp_model *m, const char *scene_name, const machine_config *mc,
                          FILE *f) {
    char mesh[32];
    snprintf(mesh, sizeof mesh, "%dx%d", m->rows, m->cols);
    fputc('{', f);
    io_json_str(f, "scene", scene_name, 1);
    io_json_str(f, "machine", mc->name, 0);
    io_json_str(f, "scheme", m->scheme, 0);
    io_json_i64(f, "procs", m->procs);
    io_json_str(f, "mesh", mesh, 0);
    io_json_num(f, "frame_s", m->frame_s);
    io_json_num(f, "render_s", m->render_s);
    io_json_num(f, "compose_s", m->compose_s);
    io_json_num(f, "messages", m->messages);
    io_json_num(f, "bytes", m->bytes);
    io_json_num(f, "mem_bytes", m->mem_bytes);
    io_json_bool(f, "fits", m->fits);
    fputs(",\"terms\":[", f);
    for (int i = 0; i < m->nterms; i++) {
        fputs(i ? ",{" : "{", f);
        io_json_str(f, "name", m->term[i].name, 1);
        io_json_str(f, "state", m->term[i].state, 0);
        io_json_num(f, "seconds", m->term[i].seconds);
        fputc('}', f);
    }
    fputs("]}\n", f);
}

/* See model.h. */
int exp_model_choose(const scene *s, int width, int height, const machine_config *mc, int rows,
                     int cols, int deal, const comp_options *opt, exp_model *best,
                     const char **name, char *unknown, size_t unknown_len, char *err,
                     size_t errlen) {
    exp_mstats st;
    if (exp_mstats_measure(s, width, height, &st, err, errlen)) return -1;
    int rc =
        exp_model_auto(&st, mc, rows, cols, deal, opt, best, unknown, unknown_len, err, errlen);
    exp_mstats_free(&st);
    *name = NULL;
    for (int i = 0; !rc && i < comp_scheme_count(); i++)
        if (!strcmp(comp_scheme_name(i), best->scheme)) *name = comp_scheme_name(i);
    return rc;
}

/* The single model of exp_model_command, on scene s. */
static int model_one(const exp_model_request *rq, const machine_config *mc, const scene *s,
                     int rows, int cols, FILE *out, char *err, size_t errlen) {
    int w, h;
    scene_frame_size(s, rq->width, rq->height, &w, &h);
    exp_mstats st;
    if (exp_mstats_measure(s, w, h, &st, err, errlen)) return -2;
    exp_model m;
    char unknown[256] = "";
    int deal = scene_deal_granularity(rq->so);
    int rc = strcmp(rq->scheme, "auto")
                 ? exp_model_eval(&st, mc, rq->scheme, rows, cols, deal, &rq->opt, &m, err, errlen)
                 : exp_model_auto(&st, mc, rows, cols, deal, &rq->opt, &m, unknown, sizeof unknown,
                                  err, errlen);
    exp_mstats_free(&st);
    if (rc) return -2;
    if (rq->json) exp_model_print_json(&m, s->name, mc, out);
    else exp_model_print_text(&m, s->name, mc, out);
    if (unknown[0])
        fprintf(out, "%sschemes the model does not know: %s\n", rq->json ? "# " : "", unknown);
    return 0;
}

/* See model.h. */
int exp_model_command(const exp_model_request *rq, const machine_config *mc, FILE *out, char *err,
                      size_t errlen) {
    if (rq->validate)
        return exp_model_validate(rq->machine_path, rq->quick, rq->jobs, rq->csv, rq->outdir, out,
                                  err, errlen);
    int rows, cols;
    int shaped = machine_choose_shape(mc, rq->procs, rq->mesh, &rows, &cols, err, errlen);
    if (shaped == MACHINE_NO_DEFAULT_SHAPE) {
        size_t n = strlen(err);
        snprintf(err + n, errlen - n, " (give --mesh RxC)");
    }
    if (shaped) return -2;
    if (strcmp(rq->scheme, "auto") && !comp_scheme_accepts(rq->scheme, rows, cols, err, errlen))
        return -2;
    scene s;
    if (scene_load(rq->so, &s, err, errlen)) return -2;
    int rc = model_one(rq, mc, &s, rows, cols, out, err, errlen);
    scene_free(&s);
    return rc;
}

/* See model.h. */
void exp_model_print_auto(FILE *f, const char *scheme, const obs_model_note *note, double frame_s) {
    double m = note->model_frame_s;
    fprintf(f, "  auto: the model chose %s, its frame %.6f s (%+.1f%% of the simulated)\n", scheme,
            m, frame_s > 0 ? 100 * (m / frame_s - 1) : 0);
    if (note->unknown && note->unknown[0])
        fprintf(f, "  auto: schemes the model does not know: %s\n", note->unknown);
}
