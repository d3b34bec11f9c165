/* summary.c: a run's numbers as one JSON object, the one `deltasim run
 * --json` prints (observers.h, obs_result_json). */
#include <stdio.h>

#include "io/json.h"
#include "observers/observers.h"

/* Simulated picoseconds as seconds. */
static double secs(sim_time ps) { return (double)ps / 1e12; }

/* See observers.h. */
void obs_result_json_note(FILE *f, const scene *s, const machine_config *mc, const char *scheme,
                          const comp_result *r, const rast_frame *img, double wall, double rss_mb,
                          const obs_model_note *note) {
    char mesh[32], hash[32];
    snprintf(mesh, sizeof mesh, "%dx%d", r->rows, r->cols);
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)rast_frame_hash(img));
    const comp_counts *c = &r->total;
    uint64_t peak = 0;
    for (int i = 0; i < r->procs; i++)
        if (r->nodes[i].mem_peak > peak) peak = r->nodes[i].mem_peak;
    const struct {
        const char *name;
        sim_time ps;
    } times[] = {{"frame", r->frame_ps},
                 {"render", r->render_ps},
                 {"compose", r->compose_ps},
                 {"idle", r->idle_ps}};
    const struct {
        const char *name;
        uint64_t v;
    } counts[] = {{"messages", r->messages},
                  {"bytes", r->bytes},
                  {"events", r->events},
                  {"pix_appended", c->r.pix_appended},
                  {"pix_packed", c->pix_packed},
                  {"pix_merged", c->r.pix_merged},
                  {"pix_cleared", c->r.pix_cleared},
                  {"pix_scanned", c->r.pix_scanned},
                  {"msgs_handled", c->msgs_handled},
                  {"polls", c->polls},
                  {"node_mem_peak", peak}};
    fputc('{', f);
    io_json_str(f, "scene", s->name, 1);
    io_json_str(f, "machine", mc->name, 0);
    io_json_u64(f, "triangles", r->ntris);
    io_json_i64(f, "procs", r->procs);
    io_json_str(f, "mesh", mesh, 0);
    io_json_str(f, "scheme", scheme, 0);
    io_json_i64(f, "width", img->width);
    io_json_i64(f, "height", img->height);
    io_json_num(f, "frame_s", secs(r->frame_ps));
    io_json_num(f, "tri_per_s", r->frame_ps ? (double)r->ntris / secs(r->frame_ps) : 0);
    char key[32];
    for (int k = 1; k < 4; k++) {
        snprintf(key, sizeof key, "%s_s", times[k].name);
        io_json_num(f, key, secs(times[k].ps));
    }
    for (int k = 0; k < 4; k++) {
        snprintf(key, sizeof key, "%s_ps", times[k].name);
        io_json_i64(f, key, times[k].ps);
    }
    io_json_i64(f, "slowest_node", r->slowest);
    io_json_num(f, "render_max_s", secs(r->render_max_ps));
    io_json_num(f, "compose_max_s", secs(r->compose_max_ps));
    io_json_num(f, "render_mean_s", r->render_mean_ps / 1e12);
    io_json_num(f, "compose_mean_s", r->compose_mean_ps / 1e12);
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++)
        io_json_u64(f, counts[k].name, counts[k].v);
    io_json_str(f, "frame_hash", hash, 0);
    io_json_num(f, "wall_s", wall);
    io_json_num(f, "host_peak_rss_mb", rss_mb);
    io_json_bool(f, "fits", r->fits);
    if (!r->fits) io_json_str(f, "does_not_fit", r->does_not_fit, 0);
    if (note) {
        io_json_bool(f, "auto", 1);
        io_json_num(f, "model_frame_s", note->model_frame_s);
        io_json_num(f, "model_error",
                    r->frame_ps ? note->model_frame_s / secs(r->frame_ps) - 1 : 0);
        io_json_str(f, "model_unknown", note->unknown, 0);
    }
    fputs("}\n", f);
}

/* See observers.h. */
void obs_result_json(FILE *f, const scene *s, const machine_config *mc, const char *scheme,
                     const comp_result *r, const rast_frame *img, double wall, double rss_mb) {
    obs_result_json_note(f, s, mc, scheme, r, img, wall, rss_mb, NULL);
}
