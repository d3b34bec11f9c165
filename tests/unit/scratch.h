/* scratch.h: a private directory for each test that writes files, and
 * the small fixtures several test files load. */
#ifndef TESTS_UNIT_SCRATCH_H
#define TESTS_UNIT_SCRATCH_H

#include <stddef.h>

#include "compose/compose.h"
#include "machine/config.h"
#include "scenes/scene.h"

/* The scratch directory of the running test (test_scratch_begin). */
extern char test_scratch[256];

/* Make a fresh directory under $TMPDIR (else /tmp) named after `tag`. */
void test_scratch_begin(const char *tag);
/* Remove it and everything in it. */
void test_scratch_end(void);
/* test_scratch/name into buf; returns buf. */
const char *test_in_scratch(char *buf, size_t len, const char *name);
/* How many entries the directory holds (a temporary left behind shows). */
int test_scratch_entries(void);

/* machine/delta.ini, SPD's teapot at size 3 and tree at size 2: small
 * enough for a frame of every scheme in a fraction of a second. */
void test_load_small(machine_config *mc, scene *teapot, scene *tree);

/* A frame's configuration: scene s on machine mc, `scheme` on rows x
 * cols at width x height, default options, no image, no observer. */
comp_config test_comp_config(const scene *s, const machine_config *mc, const char *scheme, int rows,
                             int cols, int width, int height);

#endif
