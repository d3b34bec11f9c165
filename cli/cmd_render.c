/* cmd_render.c: `deltasim render SCENE`: one serial frame, with the
 * renderer's counts and the host time it took. */
#include <stdio.h>

#include "cli/cli.h"
#include "experiments/experiments.h"
#include "io/json.h"
#include "render/image_io.h"

/* The counts as the JSON member "counts". */
static void json_counts(const rast_counts *c) {
    static const struct {
        const char *name;
        size_t off;
    } f[] = {
#define F(x) {#x, offsetof(rast_counts, x)}
        F(verts_transformed), F(verts_lit),    F(light_apps),    F(tris_in),
        F(tris_culled),       F(tris_clipped), F(tris_rejected), F(tris_setup),
        F(tris_rasterized),   F(spans),        F(pix_tested),    F(pix_written),
        F(pix_appended),      F(pix_cleared),  F(pix_scanned),   F(pix_merged),
#undef F
    };
    printf("\"counts\": {");
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        printf("%s\"%s\": %llu", i ? ", " : "", f[i].name,
               (unsigned long long)*(const uint64_t *)((const char *)c + f[i].off));
    putchar('}');
}

/* The result, as JSON or as text. */
static void print(const scene *s, const exp_serial *r, bool json) {
    const rast_counts *c = &r->counts;
    int w = r->frame.width, h = r->frame.height;
    if (json) {
        printf("{\"scene\": ");
        io_json_string(stdout, s->name);
        printf(", \"width\": %d, \"height\": %d, \"triangles\": %zu, \"active_pixels\": %zu, "
               "\"far\": %.9g, \"frame_hash\": \"%016llx\", ",
               w, h, s->ntris, r->active, r->far, (unsigned long long)r->hash);
        json_counts(c);
        printf(", \"seconds\": %.6f}\n", r->host_seconds);
        return;
    }
    printf("render %s: %zu triangles at %d x %d in %.3f ms (host)\n", s->name, s->ntris, w, h,
           r->host_seconds * 1e3);
    printf("  culled %llu, rejected %llu, clipped %llu, set up %llu, rasterized %llu\n",
           (unsigned long long)c->tris_culled, (unsigned long long)c->tris_rejected,
           (unsigned long long)c->tris_clipped, (unsigned long long)c->tris_setup,
           (unsigned long long)c->tris_rasterized);
    printf("  spans %llu, pixels tested %llu, written %llu, active %zu\n",
           (unsigned long long)c->spans, (unsigned long long)c->pix_tested,
           (unsigned long long)c->pix_written, r->active);
}

/* Run `deltasim render`; exit status per cli.h. */
int cmd_render(int argc, char **argv) {
    scene_options so = {.ground = -1};
    cli_frame_opts fo = {0};
    cli_host_opts ho = {0};
    bool json = false;
    const char *exr = NULL, *png = NULL;
    const cli_opt own[] = {
        {"--width", "W", "image width (default the view's; one side keeps the aspect)", CLI_INT,
         &fo.width, 1, RAST_MAX_SIDE},
        {"--height", "H", "image height", CLI_INT, &fo.height, 1, RAST_MAX_SIDE},
        {"-o", "F.exr", "the frame as OpenEXR: R, G, B, A, Z and the exact depth ZI", CLI_TEXT,
         &exr, 0, 0},
        {"--png", "F.png", "the frame as an 8-bit PNG", CLI_TEXT, &png, 0, 0},
        {"--json", NULL, "one JSON object: counts, hash, host time", CLI_FLAG, &json, 0, 0},
        CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_opt host_opts[] = {CLI_HOST_OPTS(&ho), CLI_END};
    const cli_group groups[] = {
        {"render", own}, {"scene", scene_opts}, {"host", host_opts}, {NULL, NULL}};
    const cli_spec spec = {
        "render", "SCENE", &so.source,
        "one serial frame of SCENE (teapot, tree, tetra, mount, balls, gears or an .nff file)",
        groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!so.source) return cli_usage_error(&spec, "expected a SCENE");
    const char *const out_opt[] = {"-o", "--png"}, *const out_path[] = {exr, png};
    if (cli_outputs_distinct(&spec, out_opt, out_path, 2)) return CLI_USAGE;
    scene s;
    if (cli_scene_load(&so, &s)) return CLI_USAGE;
    int w, h;
    cli_frame_size(&fo, &s, &w, &h);
    if (cli_host_check(&spec, &ho, exp_render_host_bytes(&s, w, h), "the frame")) {
        scene_free(&s);
        return CLI_USAGE;
    }
    exp_serial r;
    char err[4400];
    int rc = exp_render(&s, fo.width, fo.height, &r, err, sizeof err);
    if (rc) {
        cli_error("render: %s: %s", so.source, err);
        scene_free(&s);
        return rc == -2 ? CLI_USAGE : CLI_INTERNAL;
    }
    if ((exr && img_write_exr(exr, &r.frame, s.background, err, sizeof err)) ||
        (png && img_write_png(png, &r.frame, s.background, err, sizeof err))) {
        cli_error("%s", err);
        rc = CLI_INTERNAL;
    } else {
        print(&s, &r, json);
    }
    rast_frame_free(&r.frame);
    scene_free(&s);
    return rc;
}
