/* bench_render.c: host speed of the rasterizer on the paper's scenes.
 *
 * For the teapot (size 50, two-sided) and the tree (size 10) at 512 x 512:
 * the minimum over several frames of the time to clear a frame and draw
 * every triangle into it, in ms, and triangles per second at that time;
 * also the minimum thread CPU time, steadier on a shared machine.
 * Usage: bench_render [FRAMES [SCENE]] (default 15 frames, both scenes;
 * SCENE teapot or tree runs only that one).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "render/rast.h"
#include "scenes/scene.h"
#include "tests/bench/render_args.h"

/* Host time in seconds on clock id (monotonic wall clock, or this
 * thread's CPU time, which a busy machine disturbs less). */
static double now(clockid_t id) {
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Benchmark one scene; returns 0 or 1 on failure. */
static int bench(const char *name, int size, bool two_sided, int frames) {
    scene_options o = {.source = name, .size = size, .ground = -1, .two_sided = two_sided};
    scene s;
    char err[256];
    if (scene_load(&o, &s, err, sizeof err)) {
        fprintf(stderr, "bench_render: %s\n", err);
        return 1;
    }
    rast_ctx *ctx = rast_prepare(&s, 512, 512, err, sizeof err);
    rast_frame f;
    if (!ctx || rast_frame_init(&f, 512, 512)) {
        fprintf(stderr, "bench_render: %s\n", ctx ? "out of memory" : err);
        scene_free(&s);
        return 1;
    }
    rast_target t = {.frame = &f};
    double best = 1e30, best_cpu = 1e30;
    rast_counts c;
    for (int i = 0; i < frames; i++) {
        memset(&c, 0, sizeof c);
        double t0 = now(CLOCK_MONOTONIC), u0 = now(CLOCK_THREAD_CPUTIME_ID);
        rast_frame_clear(&f, &c);
        if (rast_draw(ctx, NULL, s.ntris, &t, &c)) {
            fprintf(stderr, "bench_render: draw failed\n");
            return 1;
        }
        double dt = now(CLOCK_MONOTONIC) - t0, du = now(CLOCK_THREAD_CPUTIME_ID) - u0;
        if (dt < best) best = dt;
        if (du < best_cpu) best_cpu = du;
    }
    printf("%-6s size %2d%s: %7zu triangles, %7.2f ms/frame, %6.2f M triangles/s "
           "(min of %d; thread CPU %.2f ms; light applications %llu, specular %llu, "
           "set up %llu, pixels written %llu, frame %016llx)\n",
           name, size, two_sided ? " two-sided" : "", s.ntris, best * 1e3,
           (double)s.ntris / best * 1e-6, frames, best_cpu * 1e3, (unsigned long long)c.light_apps,
           (unsigned long long)c.light_spec_apps, (unsigned long long)c.tris_setup,
           (unsigned long long)c.pix_written, (unsigned long long)rast_frame_hash(&f));
    rast_frame_free(&f);
    rast_ctx_free(ctx);
    scene_free(&s);
    return 0;
}

/* Run both scenes. */
int main(int argc, char **argv) {
    int frames;
    const char *only;
    if (render_args(argc, argv, "bench_render", &frames, &only)) return 2;
    int rc = 0;
    if (!only || !strcmp(only, "teapot")) rc |= bench("teapot", 50, true, frames);
    if (!only || !strcmp(only, "tree")) rc |= bench("tree", 10, false, frames);
    return rc;
}
