/* fuzz_nff.c: libFuzzer target for the NFF reader and writer.
 *
 * Every input must either load (and then free cleanly, with every
 * triangle finite and every material index valid) or fail with a
 * "NAME:LINE: ..." message and leave the scene empty. A scene that loads
 * is written back as NFF (scene_nff_write, to memory) and must read back
 * as the same scene, bit for bit (nff.h: "numbers as %.9g so that reading
 * it back gives the same floats"): the same view, background, lights,
 * triangles and, triangle by triangle, the same material.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE /* open_memstream */
#endif
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes/nff.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Two materials equal in every field (padding aside). */
static bool same_material(const scene_material *a, const scene_material *b) {
    return !memcmp(a->color, b->color, sizeof a->color) && a->kd == b->kd && a->ks == b->ks &&
           a->shine == b->shine && a->transmittance == b->transmittance && a->ior == b->ior &&
           a->two_sided == b->two_sided;
}

/* Write s as NFF and read it back: the same scene, or abort. */
static void check_round_trip(const scene *s) {
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return;
    if (scene_nff_write(s, f)) abort();
    if (fclose(f)) abort();
    scene t;
    char err[512];
    if (scene_nff_read_mem("again.nff", text, len, false, &t, err, sizeof err)) {
        fprintf(stderr, "fuzz_nff: the written scene does not read back: %s\n", err);
        abort();
    }
    if (t.ntris != s->ntris || t.nlights != s->nlights) abort();
    if (memcmp(&t.view, &s->view, sizeof t.view) ||
        memcmp(t.background, s->background, sizeof t.background))
        abort();
    for (size_t i = 0; i < s->nlights; i++)
        if (memcmp(&t.lights[i], &s->lights[i], sizeof t.lights[i])) abort();
    for (size_t i = 0; i < s->ntris; i++) {
        const scene_tri *a = &s->tris[i], *b = &t.tris[i];
        if (memcmp(a->p, b->p, sizeof a->p) || memcmp(a->n, b->n, sizeof a->n)) {
            fprintf(stderr, "fuzz_nff: triangle %zu differs after writing and reading\n", i);
            abort();
        }
        if (!same_material(&s->mats[a->material], &t.mats[b->material])) {
            fprintf(stderr, "fuzz_nff: the material of triangle %zu differs\n", i);
            abort();
        }
    }
    scene_free(&t);
    free(text);
}

/* Read one input from memory and check the reader's promises. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    scene s;
    char err[512];
    err[0] = '\0';
    if (scene_nff_read_mem("fuzz.nff", (const char *)data, size, false, &s, err, sizeof err)) {
        if (s.tris || s.mats || s.lights || s.ntris || strncmp(err, "fuzz.nff:", 9)) abort();
        return 0;
    }
    if (s.ntris == 0 || s.nmats == 0) abort();
    for (size_t i = 0; i < s.ntris; i++) {
        if (s.tris[i].material >= s.nmats) abort();
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
                if (!isfinite(s.tris[i].p[k][d]) || !isfinite(s.tris[i].n[k][d])) abort();
    }
    if (s.view.width < 1 || s.view.width > SCENE_MAX_RESOLUTION) abort();
    check_round_trip(&s);
    scene_free(&s);
    return 0;
}
