/* scene_info.c: a scene's statistics as text or JSON (`deltasim scene`;
 * experiments.h). */
#include <stdio.h>

#include "experiments/experiments.h"
#include "io/json.h"

/* Print a float triple as a JSON array. */
static void json_vec(FILE *f, const char *name, const float v[3]) {
    fprintf(f, ", \"%s\": [%.9g, %.9g, %.9g]", name, v[0], v[1], v[2]);
}

/* Triangles whose material is two-sided. */
static size_t two_sided_triangles(const scene *s) {
    size_t n = 0;
    for (size_t i = 0; i < s->ntris; i++)
        n += s->tris[i].material < s->nmats && s->mats[s->tris[i].material].two_sided;
    return n;
}

/* See experiments.h. */
void exp_scene_print_json(FILE *f, const scene *s, int deal) {
    float lo[3], hi[3];
    scene_bounds(s, lo, hi);
    const scene_view *v = &s->view;
    fprintf(f, "{\"scene\": ");
    io_json_string(f, s->name);
    fprintf(f, ", \"triangles\": %zu, \"object_triangles\": %zu, \"extra_triangles\": %zu",
            s->ntris, s->nobject_tris, s->ntris - s->nobject_tris);
    fprintf(f, ", \"bytes\": %zu, \"triangle_bytes\": %d", s->ntris * SCENE_TRIANGLE_BYTES,
            SCENE_TRIANGLE_BYTES);
    fprintf(f, ", \"bbox\": {\"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]}", lo[0],
            lo[1], lo[2], hi[0], hi[1], hi[2]);
    fprintf(f, ", \"lights\": %zu, \"materials\": %zu, \"two_sided_triangles\": %zu", s->nlights,
            s->nmats, two_sided_triangles(s));
    fprintf(f, ", \"width\": %d, \"height\": %d", v->width, v->height);
    json_vec(f, "background", s->background);
    fprintf(f, ", \"view\": {\"from\": [%.9g, %.9g, %.9g]", v->from[0], v->from[1], v->from[2]);
    json_vec(f, "at", v->at);
    json_vec(f, "up", v->up);
    fprintf(f, ", \"angle\": %.9g, \"hither\": %.9g}, \"deal\": %d}\n", v->angle_deg, v->hither,
            deal);
}

/* See experiments.h. */
void exp_scene_print_text(FILE *f, const scene *s, int deal) {
    float lo[3], hi[3];
    scene_bounds(s, lo, hi);
    size_t bytes = s->ntris * SCENE_TRIANGLE_BYTES;
    fprintf(f, "scene %s: %zu triangles (%zu of the object, %zu extra), %zu bytes = %.2f MiB\n",
            s->name, s->ntris, s->nobject_tris, s->ntris - s->nobject_tris, bytes,
            bytes / 1048576.0);
    fprintf(f, "  two-sided triangles %zu, materials %zu, lights %zu\n", two_sided_triangles(s),
            s->nmats, s->nlights);
    fprintf(f, "  bounds (%g, %g, %g) .. (%g, %g, %g)\n", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    fprintf(f, "  view from (%g, %g, %g) at (%g, %g, %g), angle %g, %d x %d pixels\n",
            s->view.from[0], s->view.from[1], s->view.from[2], s->view.at[0], s->view.at[1],
            s->view.at[2], s->view.angle_deg, s->view.width, s->view.height);
    fprintf(f, "  dealt in runs of %d triangle%s\n", deal, deal == 1 ? "" : "s");
}
