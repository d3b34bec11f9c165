/* compose_check.h: what the composition tests share: two small scenes and
 * their serial images, which every scheme's frame must equal pixel for
 * pixel, and that comparison. */
#ifndef TESTS_UNIT_COMPOSE_CHECK_H
#define TESTS_UNIT_COMPOSE_CHECK_H

#include <stdbool.h>

#include "compose/compose.h"
#include "machine/config.h"
#include "render/rast.h"
#include "scenes/scene.h"

/* The serial render of s at w x h into f (asserts it ran). */
void cc_serial(const scene *s, int w, int h, rast_frame *f);

/* machine/delta.ini, SPD's teapot and tree at the sizes given (0, 0:
 * test_load_small's) and their serial images at w x h. */
void cc_load(machine_config *mc, scene *teapot, scene *tree, rast_frame *ref_teapot,
             rast_frame *ref_tree, int teapot_size, int tree_size, int w, int h);
/* Free what cc_load made. */
void cc_free(scene *teapot, scene *tree, rast_frame *ref_teapot, rast_frame *ref_tree);

/* One frame of `scheme` on rows x cols at w x h on machine mc with options
 * o (the image gathered into img when it is not NULL); asserts it ran. */
void cc_run(const scene *s, const machine_config *mc, const char *scheme, int rows, int cols, int w,
            int h, comp_options o, comp_result *r, rast_frame *img);

/* Whether two frames hold the same colours and keys. */
bool cc_same(const rast_frame *a, const rast_frame *b);

#endif
