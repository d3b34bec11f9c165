/* scratch.c: scratch directories and small fixtures (scratch.h). */
#include "tests/unit/scratch.h"

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>

char test_scratch[256];

/* See scratch.h. */
void test_scratch_begin(const char *tag) {
    const char *tmp = getenv("TMPDIR");
    snprintf(test_scratch, sizeof test_scratch, "%s/deltasim-%s-XXXXXX", tmp && *tmp ? tmp : "/tmp",
             tag);
    cr_assert_not_null(mkdtemp(test_scratch), "%s", test_scratch);
}

/* See scratch.h. */
void test_scratch_end(void) {
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", test_scratch);
    cr_assert_eq(system(cmd), 0);
}

/* See scratch.h. */
const char *test_in_scratch(char *buf, size_t len, const char *name) {
    snprintf(buf, len, "%s/%s", test_scratch, name);
    return buf;
}

/* See scratch.h. */
int test_scratch_entries(void) {
    char cmd[300];
    snprintf(cmd, sizeof cmd, "ls -A '%s' | wc -l", test_scratch);
    FILE *p = popen(cmd, "r");
    cr_assert_not_null(p);
    int n = -1;
    cr_assert_eq(fscanf(p, "%d", &n), 1);
    pclose(p);
    return n;
}

/* See scratch.h. */
void test_load_small(machine_config *mc, scene *teapot, scene *tree) {
    char err[512];
    cr_assert_eq(machine_config_load("machine/delta.ini", mc, err, sizeof err), 0, "%s", err);
    scene_options o = {.source = "teapot", .size = 3, .ground = -1};
    cr_assert_eq(scene_load(&o, teapot, err, sizeof err), 0, "%s", err);
    scene_options t = {.source = "tree", .size = 2, .ground = -1};
    cr_assert_eq(scene_load(&t, tree, err, sizeof err), 0, "%s", err);
}

/* See scratch.h. */
comp_config test_comp_config(const scene *s, const machine_config *mc, const char *scheme, int rows,
                             int cols, int width, int height) {
    return (comp_config){.s = s,
                         .mc = mc,
                         .rows = rows,
                         .cols = cols,
                         .scheme = scheme,
                         .width = width,
                         .height = height};
}
