/* fuzz_nff.c: libFuzzer target for the NFF reader.
 *
 * Every input must either load (and then free cleanly, with every
 * triangle finite and every material index valid) or fail with a
 * "NAME:LINE: ..." message and leave the scene empty.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "scenes/nff.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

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
    scene_free(&s);
    return 0;
}
