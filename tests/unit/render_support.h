/* render_support.h: set-up the renderer's unit tests share. */
#ifndef TESTS_UNIT_RENDER_SUPPORT_H
#define TESTS_UNIT_RENDER_SUPPORT_H

#include <stddef.h>
#include <stdint.h>

#include "render/rast.h"
#include "scenes/scene.h"

/* rast_prepare(s, w, h), the test failing with the reason when it refuses. */
rast_ctx *test_prepare(const scene *s, int w, int h);

/* How many of the n triangles listed (NULL: 0 .. n-1) are not degenerate
 * in world space (the same float test as rast_prepare's). */
uint64_t test_nondegenerate(const scene *s, const uint32_t *idx, size_t n);

#endif
