/* cmd_scene.c: `deltasim scene SCENE`: a scene's statistics, and its NFF. */
#include <stdio.h>

#include "cli/cli.h"
#include "io/json.h"
#include "scenes/nff.h"

/* Print a float triple as a JSON array. */
static void json_vec(const char *name, const float v[3]) {
    printf(", \"%s\": [%.9g, %.9g, %.9g]", name, v[0], v[1], v[2]);
}

/* Triangles whose material is two-sided. */
static size_t two_sided_triangles(const scene *s) {
    size_t n = 0;
    for (size_t i = 0; i < s->ntris; i++)
        n += s->tris[i].material < s->nmats && s->mats[s->tris[i].material].two_sided;
    return n;
}

/* The statistics as one JSON object. */
static void print_json(const scene *s, int deal) {
    float lo[3], hi[3];
    scene_bounds(s, lo, hi);
    const scene_view *v = &s->view;
    printf("{\"scene\": ");
    io_json_string(stdout, s->name);
    printf(", \"triangles\": %zu, \"object_triangles\": %zu, \"extra_triangles\": %zu", s->ntris,
           s->nobject_tris, s->ntris - s->nobject_tris);
    printf(", \"bytes\": %zu, \"triangle_bytes\": %d", s->ntris * SCENE_TRIANGLE_BYTES,
           SCENE_TRIANGLE_BYTES);
    printf(", \"bbox\": {\"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]}", lo[0], lo[1],
           lo[2], hi[0], hi[1], hi[2]);
    printf(", \"lights\": %zu, \"materials\": %zu, \"two_sided_triangles\": %zu", s->nlights,
           s->nmats, two_sided_triangles(s));
    printf(", \"width\": %d, \"height\": %d", v->width, v->height);
    json_vec("background", s->background);
    printf(", \"view\": {\"from\": [%.9g, %.9g, %.9g]", v->from[0], v->from[1], v->from[2]);
    json_vec("at", v->at);
    json_vec("up", v->up);
    printf(", \"angle\": %.9g, \"hither\": %.9g}, \"deal\": %d}\n", v->angle_deg, v->hither, deal);
}

/* The statistics as a few lines of text. */
static void print_text(const scene *s, int deal) {
    float lo[3], hi[3];
    scene_bounds(s, lo, hi);
    size_t bytes = s->ntris * SCENE_TRIANGLE_BYTES;
    printf("scene %s: %zu triangles (%zu of the object, %zu extra), %zu bytes = %.2f MiB\n",
           s->name, s->ntris, s->nobject_tris, s->ntris - s->nobject_tris, bytes,
           bytes / 1048576.0);
    printf("  two-sided triangles %zu, materials %zu, lights %zu\n", two_sided_triangles(s),
           s->nmats, s->nlights);
    printf("  bounds (%g, %g, %g) .. (%g, %g, %g)\n", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    printf("  view from (%g, %g, %g) at (%g, %g, %g), angle %g, %d x %d pixels\n", s->view.from[0],
           s->view.from[1], s->view.from[2], s->view.at[0], s->view.at[1], s->view.at[2],
           s->view.angle_deg, s->view.width, s->view.height);
    printf("  dealt in runs of %d triangle%s\n", deal, deal == 1 ? "" : "s");
}

/* Run `deltasim scene`; exit status per cli.h. */
int cmd_scene(int argc, char **argv) {
    scene_options so = {.ground = -1};
    bool json = false;
    const char *nff_out = NULL;
    const cli_opt own[] = {
        {"--json", NULL, "one JSON object instead of text", CLI_FLAG, &json, 0, 0},
        {"--nff-out", "F", "write the scene as NFF (every triangle a pp 3 record)", CLI_TEXT,
         &nff_out, 0, 0},
        CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_group groups[] = {{"scene", own}, {"scene shape", scene_opts}, {NULL, NULL}};
    const cli_spec spec = {
        "scene", "SCENE", &so.source,
        "a scene's statistics (SCENE: teapot, tree, tetra, mount, balls, gears or an .nff file)",
        groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!so.source) return cli_usage_error(&spec, "expected a SCENE");
    scene s;
    if (cli_scene_load(&so, &s)) return CLI_USAGE;
    char err[4400];
    int rc = CLI_OK;
    if (nff_out && scene_nff_write_file(&s, nff_out, err, sizeof err)) {
        cli_error("%s", err);
        rc = CLI_INTERNAL;
    } else if (json) {
        print_json(&s, scene_deal_granularity(&so));
    } else {
        print_text(&s, scene_deal_granularity(&so));
    }
    scene_free(&s);
    return rc;
}
