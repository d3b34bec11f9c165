/* tree.h: SPD's tree, Aono and Kunii's botanical tree. */
#ifndef SCENE_TREE_H
#define SCENE_TREE_H

#include <stdbool.h>

#include "scenes/scene_build.h"

/* Fill the builder's scene with SPD's tessellated tree at size s (0 ..
 * SCENE_TREE_MAX_SIZE, checked by the caller): view, 7 lights, background,
 * the optional ground square first (as SPD writes it), then 2^(s+1) - 1
 * branches of a cone and a sphere each, 208 triangles a branch. Returns 0,
 * or -1 when memory runs out. */
int scene_tree_build(scene_builder *b, int size, bool ground);

#endif
