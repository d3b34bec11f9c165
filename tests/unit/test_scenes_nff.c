/* test_scenes_nff.c: the NFF reader and writer: accepted dialect, round
 * trip, and one malformed file for every class of error it reports. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenes/nff.h"
#include "scenes/scene.h"
#include "scenes/tess.h"

/* A valid view and material: 8 lines, so bodies start on line 9. */
#define HEAD                                                                                       \
    "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 48\n"                    \
    "f 1 0.5 0 0.7 0.3 20 0 1\n"

/* A fresh temporary directory for this test process. */
static const char *tmpdir(void) {
    static char dir[64];
    if (!dir[0]) {
        strcpy(dir, "/tmp/test_scenes_nff.XXXXXX");
        cr_assert_not_null(mkdtemp(dir));
    }
    return dir;
}

/* Write len bytes of text to DIR/name and return the path (static). */
static const char *put(const char *name, const char *text, size_t len) {
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", tmpdir(), name);
    FILE *f = fopen(path, "wb");
    cr_assert_not_null(f);
    cr_assert_eq(fwrite(text, 1, len, f), len);
    fclose(f);
    return path;
}

/* Read text (as a file) that must be accepted. */
static void read_ok(const char *text, bool two_sided, scene *s) {
    const char *path = put("ok.nff", text, strlen(text));
    char err[256] = "";
    cr_assert_eq(scene_nff_read_file(path, two_sided, s, err, sizeof err), 0, "%s", err);
}

Test(nff, polygons_fans_and_normals) {
    scene s;
    read_ok(HEAD "p 5\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n"
                 "pp 4\n0 0 1 0 0 2\n1 0 1 0 0 1\n1 1 1 0 0 1\n0 1 1 0 0 1\n",
            false, &s);
    cr_assert_eq(s.ntris, 3 + 2);
    cr_assert_eq(s.nobject_tris, 5);
    cr_assert_str_eq(s.name, "ok");
    /* Fan (v0, vi, vi+1), flat normal +Z for a counter-clockwise polygon. */
    cr_assert_float_eq(s.tris[1].p[0][0], 0, 0);
    cr_assert_float_eq(s.tris[1].p[1][0], 2, 0);
    cr_assert_float_eq(s.tris[1].p[2][0], 1, 0);
    cr_assert_float_eq(s.tris[1].p[2][1], 2, 0);
    for (int k = 0; k < 3; k++) cr_assert_float_eq(s.tris[0].n[k][2], 1, 1e-6);
    /* pp normals kept per vertex, normalized when they are not unit. */
    cr_assert_float_eq(s.tris[3].n[0][2], 1, 1e-6);
    cr_assert_float_eq(s.tris[4].p[2][1], 1, 0);
    cr_assert_eq(s.view.width, 64);
    cr_assert_eq(s.view.height, 48);
    cr_assert_eq(s.nmats, 1);
    cr_assert_float_eq(s.mats[0].ior, 1, 0);
    cr_assert(!s.mats[0].two_sided);
    scene_free(&s);
}

Test(nff, spheres_and_cones_are_the_generators) {
    scene s;
    read_ok(HEAD "s 1 2 3 0.5\nc\n0 0 0 0.2\n0 0 2 0.1\n", false, &s);
    cr_assert_eq(s.ntris, SCENE_SPHERE_TRIS + SCENE_CONE_TRIS);
    scene_sphere_template t;
    scene_sphere_template_init(&t);
    scene_tri want[SCENE_SPHERE_TRIS + SCENE_CONE_TRIS];
    scene_tess_sphere(&t, (double[3]){1, 2, 3}, 0.5, want);
    cr_assert_eq(scene_tess_cone((double[3]){0, 0, 0}, 0.2, (double[3]){0, 0, 2}, 0.1,
                                 want + SCENE_SPHERE_TRIS),
                 0);
    for (size_t i = 0; i < s.ntris; i++)
        cr_assert(memcmp(s.tris[i].p, want[i].p, sizeof want[i].p) == 0 &&
                      memcmp(s.tris[i].n, want[i].n, sizeof want[i].n) == 0,
                  "triangle %zu", i);
    scene_free(&s);
}

Test(nff, lights_comments_and_sidedness) {
    scene s;
    read_ok("# a comment line\n\nb 0.1 0.2 0.3   # trailing comment\n"
            "l 1 2 3\n" HEAD "l 4 5 6 0.5 0.25 1\n"
            "p 3\n0 0 0\n\n# between vertices\n1 0 0\n0 1 0\n"
            "f 1 1 1 1 0 1 0.5 1.5\np 3\n0 0 0\n1 0 0\n0 1 0\n",
            false, &s);
    cr_assert_eq(s.nlights, 2);
    for (int d = 0; d < 3; d++) cr_assert_float_eq(s.lights[0].color[d], 1, 0);
    cr_assert_float_eq(s.lights[1].color[1], 0.25, 0);
    cr_assert_float_eq(s.background[2], 0.3, 1e-7);
    cr_assert_eq(s.nmats, 2);
    cr_assert(!s.mats[0].two_sided, "T = 0: one-sided");
    cr_assert(s.mats[1].two_sided, "T > 0: two-sided");
    cr_assert_eq(s.tris[0].material, 0);
    cr_assert_eq(s.tris[1].material, 1);
    scene_free(&s);
    read_ok(HEAD "p 3\n0 0 0\n1 0 0\n0 1 0\n", true, &s);
    cr_assert(s.mats[0].two_sided, "--two-sided");
    scene_free(&s);
}

/* Write s, read it back, and require the same floats everywhere. */
static void round_trip(const scene *s) {
    char path[256], err[256] = "";
    snprintf(path, sizeof path, "%s/rt.nff", tmpdir());
    cr_assert_eq(scene_nff_write_file(s, path, err, sizeof err), 0, "%s", err);
    scene r;
    cr_assert_eq(scene_nff_read_file(path, false, &r, err, sizeof err), 0, "%s", err);
    cr_assert_eq(r.ntris, s->ntris);
    for (size_t i = 0; i < s->ntris; i++) {
        cr_assert(memcmp(r.tris[i].p, s->tris[i].p, sizeof r.tris[i].p) == 0, "triangle %zu", i);
        cr_assert(memcmp(r.tris[i].n, s->tris[i].n, sizeof r.tris[i].n) == 0, "normal %zu", i);
        const scene_material *a = &r.mats[r.tris[i].material], *b = &s->mats[s->tris[i].material];
        cr_assert(memcmp(a->color, b->color, sizeof a->color) == 0 && a->kd == b->kd &&
                  a->ks == b->ks && a->shine == b->shine && a->transmittance == b->transmittance);
    }
    cr_assert_eq(r.nlights, s->nlights);
    cr_assert(memcmp(r.lights, s->lights, s->nlights * sizeof *s->lights) == 0);
    cr_assert(memcmp(&r.view, &s->view, sizeof r.view) == 0);
    cr_assert(memcmp(r.background, s->background, sizeof r.background) == 0);
    scene_free(&r);
}

Test(nff, round_trip_generated_scenes) {
    static const scene_options cases[] = {
        {.source = "teapot", .size = 6, .board = true, .ground = -1},
        {.source = "tree", .size = 3, .ground = 1},
        {.source = "tests/fixtures/teapot-s6.nff", .ground = -1},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        scene s;
        char err[256] = "";
        cr_assert_eq(scene_load(&cases[c], &s, err, sizeof err), 0, "%s", err);
        round_trip(&s);
        scene_free(&s);
    }
}

Test(nff, writer_leaves_no_partial_file) {
    scene s;
    char err[256] = "";
    cr_assert_eq(scene_load(&(scene_options){.source = "tree", .size = 1, .ground = -1}, &s, err,
                            sizeof err),
                 0);
    cr_assert_eq(scene_nff_write_file(&s, "/nonexistent-dir/x.nff", err, sizeof err), -1);
    cr_assert(strstr(err, "/nonexistent-dir/x.nff: cannot write: No such file or directory"), "%s",
              err);
    scene_free(&s);
}

/* One malformed input: the text, the line the message must name and a
 * piece of what it must say. */
typedef struct bad_case {
    const char *name;
    const char *text;
    size_t len; /* 0: strlen(text) */
    int line;
    const char *says;
} bad_case;

static const bad_case bad_cases[] = {
    {"unknown directive", HEAD "q 1 2 3\n", 0, 9, "expected a directive"},
    {"unknown directive 2", HEAD "sphere 0 0 0 1\n", 0, 9, "found 'sphere'"},
    {"missing field", HEAD "s 0 0 0\n", 0, 9, "expected 4 numbers"},
    {"extra field", HEAD "s 0 0 0 1 2\n", 0, 9, "found 5"},
    {"non-numeric field", HEAD "s 0 zero 0 1\n", 0, 9, "expected a number, found 'zero'"},
    {"trailing garbage on number", HEAD "s 0 1x 0 1\n", 0, 9, "found '1x'"},
    {"nan", HEAD "s nan 0 0 1\n", 0, 9, "expected a finite number"},
    {"inf", HEAD "s 0 inf 0 1\n", 0, 9, "expected a finite number"},
    {"-infinity", HEAD "p 3\n0 0 0\n1 0 -infinity\n0 1 0\n", 0, 11, "expected a finite number"},
    {"overflow", HEAD "s 1e999 0 0 1\n", 0, 9, "expected a finite number"},
    {"beyond float range", HEAD "s 1e20 0 0 1\n", 0, 9, "magnitude at most"},
    {"missing field in a vertex", HEAD "p 3\n0 0 0\n1 0\n0 1 0\n", 0, 11,
     "expected 3 numbers (x y z), found 2"},
    {"extra field in a pp vertex", HEAD "pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1 7\n0 1 0 0 0 1\n", 0, 11,
     "found 7"},
    {"polygon of 2", HEAD "p 2\n0 0 0\n1 0 0\n", 0, 9, "at least 3"},
    {"polygon of 0", HEAD "pp 0\n", 0, 9, "at least 3"},
    {"negative count", HEAD "p -3\n0 0 0\n1 0 0\n0 1 0\n", 0, 9, "found '-3'"},
    {"non-integer count", HEAD "p 3.5\n0 0 0\n1 0 0\n0 1 0\n", 0, 9, "whole number"},
    {"count without number", HEAD "p\n0 0 0\n", 0, 9, "expected 'p COUNT'"},
    {"count beyond the file", HEAD "p 1000\n0 0 0\n1 0 0\n0 1 0\n", 0, 9, "only 3 lines follow"},
    {"count beyond long", HEAD "p 99999999999999999999999\n0 0 0\n", 0, 9, "vertex count"},
    {"truncated polygon", HEAD "p 3\n0 0 0\n1 0 0\n\n\n# end\n", 0, 9,
     "found 2 before the end of the file"},
    {"truncated mid-line", HEAD "pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0", 0, 12, "found 4"},
    {"truncated view", "v\nfrom 0 0 5\nat 0 0 0\n", 0, 1,
     "expected 'up x y z' in the view, found the end"},
    {"truncated cone", HEAD "c\n0 0 0 1\n", 0, 9, "apex x y z radius, found the end"},
    {"binary NUL", HEAD "p 3\n0 0 0\n1 0\0 0\n0 1 0\n",
     sizeof(HEAD "p 3\n0 0 0\n1 0\0 0\n0 1 0\n") - 1, 11, "expected text, found the byte 0x00"},
    {"binary bytes",
     "\x7f"
     "ELF\x02\x01\x01",
     7, 1, "expected text"},
    {"resolution 0", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 0 64\n", 0,
     7, "resolution of 1..16384"},
    {"resolution too big",
     "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 16385\n", 0, 7,
     "found '16385'"},
    {"resolution fractional",
     "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64.5 64\n", 0, 7,
     "whole number"},
    {"resolution one number",
     "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64\n", 0, 7,
     "expected 2 numbers"},
    {"angle 0", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 0\nhither 1\nresolution 64 64\n", 0, 5,
     "strictly between 0 and 180"},
    {"angle 180", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 180\nhither 1\nresolution 64 64\n", 0,
     5, "strictly between 0 and 180"},
    {"angle negative", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle -10\nhither 1\nresolution 64 64\n",
     0, 5, "found '-10'"},
    {"hither 0", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 64 64\n", 0, 6,
     "positive hither"},
    {"from equals at", "v\nfrom 1 2 3\nat 1 2 3\nup 0 1 0\nangle 45\nhither 1\nresolution 64 64\n",
     0, 3, "'at' to differ from 'from'"},
    {"up parallel", "v\nfrom 0 0 5\nat 0 0 0\nup 0 0 -2\nangle 45\nhither 1\nresolution 64 64\n", 0,
     4, "not parallel"},
    {"up zero", "v\nfrom 0 0 5\nat 0 0 0\nup 0 0 0\nangle 45\nhither 1\nresolution 64 64\n", 0, 4,
     "not parallel"},
    {"view part missing", "v\nfrom 0 0 5\nat 0 0 0\nangle 45\nhither 1\nresolution 64 64\n", 0, 4,
     "expected 'up x y z' in the view, found 'angle'"},
    {"view parts out of order", "v\nat 0 0 0\nfrom 0 0 5\n", 0, 2, "expected 'from x y z'"},
    {"view with fields", "v 1\n", 0, 1, "alone on its line"},
    {"view after objects",
     "f 1 1 1 1 0 1 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n"
     "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 64\n",
     0, 2, "expected the view 'v' before the first object"},
    {"view after view", HEAD "p 3\n0 0 0\n1 0 0\n0 1 0\nv\n", 0, 13, "a second 'v'"},
    {"no view", "f 1 1 1 1 0 1 0 1\ns 0 0 0 1\n", 0, 2,
     "expected the view 'v' before the first object"},
    {"no material",
     "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 64\ns 0 0 0 1\n", 0, 8,
     "material 'f'"},
    {"no objects", HEAD, 0, 8, "at least one object"},
    {"empty file", "", 0, 1, "at least one object"},
    {"sphere radius 0", HEAD "s 0 0 0 0\n", 0, 9, "positive sphere radius"},
    {"sphere reaching beyond the bound", HEAD "s 1e15 0 0 1e15\n", 0, 9,
     "a sphere within 1e+15 of the origin on every axis, found one reaching 2e+15"},
    {"cone reaching beyond the bound", HEAD "c\n0 0 0 1\n0 0 -9e14 2e14\n", 0, 11,
     "a cone within 1e+15"},
    {"cone negative radius", HEAD "c\n0 0 0 -1\n0 0 1 1\n", 0, 10, "non-negative cone radius"},
    {"cone without axis", HEAD "c\n0 0 0 1\n0 0 0 1\n", 0, 11, "apex away from its base"},
    {"cone numbers on its line", HEAD "c 0 0 0 1 0 0 1 1\n", 0, 9, "alone on its line"},
    {"pp zero normal", HEAD "pp 3\n0 0 0 0 0 0\n1 0 0 0 0 1\n0 1 0 0 0 1\n", 0, 10,
     "non-zero vertex normal"},
    {"light with 4 numbers", HEAD "l 1 2 3 4\n", 0, 9, "expected 3 or 6 numbers"},
    {"material with 7 numbers", HEAD "f 1 1 1 1 0 1 0\n", 0, 9, "expected 8 numbers"},
    {"background non-numeric", "b 0 0 blue\n", 0, 1, "found 'blue'"},
};

#define NBAD (sizeof bad_cases / sizeof bad_cases[0])

/* Each bad file: -1, "FILE:LINE: ..." with the right line and words, and
 * the scene left zeroed (nothing allocated). Also through scene_load and
 * from memory. One test for the whole table: a process per case would
 * cost more than the cases. */
Test(nff, malformed) {
    for (size_t which = 0; which < NBAD; which++) {
        const bad_case *c = &bad_cases[which];
        size_t len = c->len ? c->len : strlen(c->text);
        const char *path = put("bad.nff", c->text, len);
        char err[512] = "", want[300];
        scene s;
        memset(&s, 0x5a, sizeof s);
        cr_assert_eq(scene_nff_read_file(path, false, &s, err, sizeof err), -1, "%s: accepted",
                     c->name);
        cr_assert_null(s.tris, "%s", c->name);
        cr_assert_null(s.mats, "%s", c->name);
        cr_assert_null(s.lights, "%s", c->name);
        cr_assert_eq(s.ntris, 0);
        snprintf(want, sizeof want, "%s:%d: ", path, c->line);
        cr_assert(strncmp(err, want, strlen(want)) == 0,
                  "%s: message '%s' does not start with '%s'", c->name, err, want);
        cr_assert(strstr(err, c->says), "%s: message '%s' lacks '%s'", c->name, err, c->says);

        char err2[512] = "";
        scene_options o = {.source = path, .ground = -1};
        cr_assert_eq(scene_load(&o, &s, err2, sizeof err2), -1);
        cr_assert_str_eq(err2, err);
        cr_assert_null(s.tris);

        char err3[512] = "";
        cr_assert_eq(scene_nff_read_mem("mem.nff", c->text, len, false, &s, err3, sizeof err3), -1);
        snprintf(want, sizeof want, "mem.nff:%d: ", c->line);
        cr_assert(strncmp(err3, want, strlen(want)) == 0, "%s: '%s'", c->name, err3);
        cr_assert_null(s.tris);
    }
}

Test(nff, read_mem_needs_no_terminator) {
    static const char text[] = HEAD "p 3\n0 0 0\n1 0 0\n0 1 0";
    char *copy = malloc(sizeof text - 1); /* exactly the bytes, no NUL */
    memcpy(copy, text, sizeof text - 1);
    scene s;
    char err[256] = "";
    cr_assert_eq(scene_nff_read_mem("m.nff", copy, sizeof text - 1, false, &s, err, sizeof err), 0,
                 "%s", err);
    cr_assert_eq(s.ntris, 1);
    cr_assert_float_eq(s.tris[0].p[2][1], 1, 0);
    scene_free(&s);
    free(copy);
}
