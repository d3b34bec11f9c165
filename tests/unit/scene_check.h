/* scene_check.h: the checks the scene tests share: a fixture read with
 * the NFF reader, and a generated scene against SPD's output triangle
 * for triangle and setting for setting. */
#ifndef TESTS_UNIT_SCENE_CHECK_H
#define TESTS_UNIT_SCENE_CHECK_H

#include <stdbool.h>
#include <stddef.h>

#include "scenes/scene.h"
#include "scenes/scene_build.h"

/* Positions and normals agree within this (SPD prints six digits). */
#define TEST_SCENE_TOL 1e-4

/* Read tests/fixtures/NAME with the NFF reader or fail the test. */
void test_load_fixture(scene *s, const char *name);

/* Build a generator (build(b, size)) into s, unbounded, or fail the test
 * naming `what`. */
void test_build(scene *s, int (*build)(scene_builder *b, int size), int size, const char *what);

/* Triangles a[0..n) and b[0..n) agree within TEST_SCENE_TOL, or the test
 * fails naming `what` and the first that does not. */
void test_same_tris(const scene_tri *a, const scene_tri *b, size_t n, const char *what);

/* Materials, each triangle's material, lights, background and view agree;
 * with `sides`, also each material's ior and sidedness (a generator whose
 * materials the reader would store the same way). */
void test_same_setting(const scene *a, const scene *b, bool sides);

#endif
