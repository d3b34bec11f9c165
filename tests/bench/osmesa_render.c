/* osmesa_render.c: the rasterizer against Mesa's llvmpipe, side by side.
 *
 * For the teapot (size 50, two-sided) and the tree (size 10) at 512 x 512,
 * the same triangles, loaded through the project's scene library, are
 * drawn by render/ and by OpenGL 1.x fixed-function through OSMesa
 * (llvmpipe, one rasterizer thread: LP_NUM_THREADS=1), with the same
 * camera, the same lights (positional, colour / sqrt(number of lights), no
 * attenuation, no ambient), the same materials (Kd x colour diffuse; a
 * Ks white highlight with the NFF exponent where Ks > 0, none elsewhere),
 * Gouraud shading, a Z-buffer, back faces culled for one-sided materials
 * and both sides lit for two-sided ones. Frames alternate between the two
 * renderers; each time is the best wall time of FRAMES frames of clear +
 * draw (+ glFinish), printed with the best CPU time of the process over
 * the same frames (steadier on a busy machine). One line per scene
 * ending in "ratio R", R = Mesa's wall time over render/'s.
 *
 * Differences that cannot be removed, all in Mesa's favour or neutral:
 * OpenGL's highlight is Blinn's (half vector), not Phong's reflected
 * vector; Mesa lights every vertex before culling; the triangles sit in a
 * vertex buffer object uploaded before timing.
 * Usage: osmesa_render [FRAMES [SCENE]] (default 15, both scenes).
 */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <cglm/cglm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "render/rast.h"
#include "scenes/scene.h"
#include "tests/bench/render_args.h"

#define SIDE 512

/* Host time in seconds on clock id: the wall clock, or the CPU time of
 * the whole process (llvmpipe rasterizes in a thread of its own, so the
 * calling thread's CPU time would leave that out). */
static double now(clockid_t id) {
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* One run of triangles of one material in the vertex buffer. */
typedef struct group {
    uint32_t mat;
    GLint first;
    GLsizei count;
} group;

/* Whether the winding of t runs against its vertex normals (render/'s
 * facing rule), so that OpenGL sees it with vertices 1 and 2 swapped. */
static bool flipped(const scene_tri *t) {
    float e1[3], e2[3], ns[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = t->p[1][k] - t->p[0][k];
        e2[k] = t->p[2][k] - t->p[0][k];
        ns[k] = t->n[0][k] + t->n[1][k] + t->n[2][k];
    }
    float g[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                  e1[0] * e2[1] - e1[1] * e2[0]};
    return g[0] * ns[0] + g[1] * ns[1] + g[2] * ns[2] < 0.0f;
}

/* The scene's triangles as interleaved normal + position (GL_N3F_V3F),
 * counter-clockwise seen from the front, grouped by material; returns the
 * number of groups (at most nmats) or -1 out of memory. */
static int build_vertices(const scene *s, float **out, group *g) {
    float *v = malloc(s->ntris * 18 * sizeof *v);
    if (!v) return -1;
    int ng = 0;
    GLint at = 0;
    for (uint32_t m = 0; m < s->nmats; m++) {
        GLint first = at;
        for (size_t i = 0; i < s->ntris; i++) {
            const scene_tri *t = &s->tris[i];
            if (t->material != m) continue;
            static const int fwd[3] = {0, 1, 2}, rev[3] = {0, 2, 1};
            const int *ord = flipped(t) ? rev : fwd;
            for (int k = 0; k < 3; k++, at++) {
                memcpy(v + 6 * (size_t)at, t->n[ord[k]], 3 * sizeof *v);
                memcpy(v + 6 * (size_t)at + 3, t->p[ord[k]], 3 * sizeof *v);
            }
        }
        if (at > first) g[ng++] = (group){m, first, at - first};
    }
    *out = v;
    return ng;
}

/* Camera and lights as render/ has them (gluLookAt / gluPerspective
 * through cglm, far from rast_ctx_far), lights set in world space. */
static void set_view(const scene *s, double far) {
    const scene_view *w = &s->view;
    mat4 view, proj;
    vec3 eye = {w->from[0], w->from[1], w->from[2]}, at = {w->at[0], w->at[1], w->at[2]};
    vec3 up = {w->up[0], w->up[1], w->up[2]};
    glm_lookat(eye, at, up, view);
    glm_perspective(glm_rad(w->angle_deg), 1.0f, w->hither, (float)far, proj);
    glViewport(0, 0, SIDE, SIDE);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf((const GLfloat *)proj);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf((const GLfloat *)view);
    const GLfloat zero[4] = {0, 0, 0, 1};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE); /* V from the eye */
    float li = s->nlights ? 1.0f / sqrtf((float)s->nlights) : 0.0f;
    for (size_t l = 0; l < s->nlights; l++) {
        const scene_light *L = &s->lights[l];
        GLfloat pos[4] = {L->pos[0], L->pos[1], L->pos[2], 1.0f};
        GLfloat col[4] = {L->color[0] * li, L->color[1] * li, L->color[2] * li, 1.0f};
        GLenum id = GL_LIGHT0 + (GLenum)l;
        glLightfv(id, GL_POSITION, pos); /* through the view matrix */
        glLightfv(id, GL_AMBIENT, zero);
        glLightfv(id, GL_DIFFUSE, col);
        glLightfv(id, GL_SPECULAR, col);
        glEnable(id);
    }
    glEnable(GL_LIGHTING);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glShadeModel(GL_SMOOTH);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
    glClearColor(s->background[0], s->background[1], s->background[2], 1.0f);
}

/* One OpenGL frame: clear, every group with its material, finish. */
static void gl_frame(const scene *s, const group *g, int ng) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (int i = 0; i < ng; i++) {
        const scene_material *m = &s->mats[g[i].mat];
        bool spec = m->ks > 0.0f;
        GLfloat dif[4] = {m->kd * m->color[0], m->kd * m->color[1], m->kd * m->color[2], 1.0f};
        GLfloat sp[4] = {spec ? m->ks : 0.0f, spec ? m->ks : 0.0f, spec ? m->ks : 0.0f, 1.0f};
        const GLfloat zero[4] = {0, 0, 0, 1};
        glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, zero);
        glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, dif);
        glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, sp);
        glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS,
                    spec ? (m->shine < 128.0f ? m->shine : 128.0f) : 0.0f);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, m->two_sided ? GL_TRUE : GL_FALSE);
        if (m->two_sided) glDisable(GL_CULL_FACE);
        else glEnable(GL_CULL_FACE);
        glDrawArrays(GL_TRIANGLES, g[i].first, g[i].count);
    }
    glFinish();
}

/* Pixels whose depth OpenGL wrote (less than the cleared maximum). */
static long gl_drawn_pixels(OSMesaContext ctx) {
    GLint w, h, bpv;
    void *buf;
    if (!OSMesaGetDepthBuffer(ctx, &w, &h, &bpv, &buf)) return -1;
    long n = 0;
    for (long i = 0; i < (long)w * h; i++) {
        uint32_t z = bpv == 2 ? ((uint16_t *)buf)[i] : ((uint32_t *)buf)[i];
        uint32_t zmax = bpv == 2 ? 0xffffu : 0xffffffu; /* 24-bit Z in 32 */
        n += (z & zmax) < zmax;
    }
    return n;
}

/* Pixels render/ drew. */
static long rast_drawn_pixels(const rast_frame *f) {
    long n = 0;
    for (int y = 0; y < SIDE; y++)
        for (int x = 0; x < SIDE; x++) n += f->key[(size_t)y * f->stride + x] != RAST_KEY_EMPTY;
    return n;
}

/* Both renderers on one scene, frames alternating; 0, or 1 on failure. */
static int compare(const char *name, int size, bool two_sided, int frames, OSMesaContext gl) {
    scene_options o = {.source = name, .size = size, .ground = -1, .two_sided = two_sided};
    scene s;
    char err[256];
    if (scene_load(&o, &s, err, sizeof err)) {
        fprintf(stderr, "osmesa_render: %s\n", err);
        return 1;
    }
    rast_ctx *ctx = rast_prepare(&s, SIDE, SIDE, err, sizeof err);
    rast_frame f;
    float *vtx = NULL;
    group g[64];
    int ng = ctx && s.nmats <= 64 ? build_vertices(&s, &vtx, g) : -1;
    if (!ctx || ng < 0 || rast_frame_init(&f, SIDE, SIDE)) {
        fprintf(stderr, "osmesa_render: %s: %s\n", name, ctx ? "out of memory" : err);
        return 1;
    }
    GLuint vbo;
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(s.ntris * 18 * sizeof *vtx), vtx, GL_STATIC_DRAW);
    glInterleavedArrays(GL_N3F_V3F, 0, NULL);
    set_view(&s, rast_ctx_far(ctx));
    rast_target t = {.frame = &f};
    gl_frame(&s, g, ng); /* compiles llvmpipe's shaders: not timed */
    double best_r = 1e30, best_m = 1e30, cpu_r = 1e30, cpu_m = 1e30;
    const clockid_t wall = CLOCK_MONOTONIC, cpu = CLOCK_PROCESS_CPUTIME_ID;
    for (int i = 0; i < frames; i++) {
        rast_counts c = {0};
        double t0 = now(wall), u0 = now(cpu);
        rast_frame_clear(&f, &c);
        if (rast_draw(ctx, NULL, s.ntris, &t, &c)) {
            fprintf(stderr, "osmesa_render: draw failed\n");
            return 1;
        }
        double t1 = now(wall), u1 = now(cpu);
        gl_frame(&s, g, ng);
        double t2 = now(wall), u2 = now(cpu);
        if (t1 - t0 < best_r) best_r = t1 - t0;
        if (t2 - t1 < best_m) best_m = t2 - t1;
        if (u1 - u0 < cpu_r) cpu_r = u1 - u0;
        if (u2 - u1 < cpu_m) cpu_m = u2 - u1;
    }
    printf("%-6s %7zu triangles %d lights%s: pixels drawn deltasim %ld, Mesa %ld; "
           "CPU deltasim %.2f ms, Mesa %.2f ms (ratio %.2f); "
           "wall deltasim %.2f ms, Mesa llvmpipe %.2f ms (best of %d), ratio %.2f\n",
           name, s.ntris, (int)s.nlights, two_sided ? " two-sided" : "", rast_drawn_pixels(&f),
           gl_drawn_pixels(gl), cpu_r * 1e3, cpu_m * 1e3, cpu_m / cpu_r, best_r * 1e3, best_m * 1e3,
           frames, best_m / best_r);
    for (size_t l = 0; l < s.nlights; l++) glDisable(GL_LIGHT0 + (GLenum)l);
    glDeleteBuffers(1, &vbo);
    free(vtx);
    rast_frame_free(&f);
    rast_ctx_free(ctx);
    scene_free(&s);
    return 0;
}

/* Set up llvmpipe with one thread, then compare on both scenes. */
int main(int argc, char **argv) {
    int frames;
    const char *only;
    if (render_args(argc, argv, "osmesa_render", &frames, &only)) return 2;
    setenv("LP_NUM_THREADS", "1", 1);
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    OSMesaContext gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    static unsigned char buf[SIDE * SIDE * 4];
    if (!gl || !OSMesaMakeCurrent(gl, buf, GL_UNSIGNED_BYTE, SIDE, SIDE)) {
        fprintf(stderr, "osmesa_render: cannot create an OSMesa context\n");
        return 1;
    }
    const char *r = (const char *)glGetString(GL_RENDERER);
    printf("Mesa renderer: %s, LP_NUM_THREADS=1, %d x %d\n", r ? r : "?", SIDE, SIDE);
    int rc = 0;
    if (!only || !strcmp(only, "teapot")) rc |= compare("teapot", 50, true, frames, gl);
    if (!only || !strcmp(only, "tree")) rc |= compare("tree", 10, false, frames, gl);
    OSMesaDestroyContext(gl);
    return rc;
}
