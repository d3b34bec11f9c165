/* render_args.h: the render benchmarks' command line, `PROGRAM [FRAMES
 * [teapot|tree]]`: frames to time each scene (default 15, at least 1) and
 * the one scene to run (NULL: both). */
#ifndef TESTS_BENCH_RENDER_ARGS_H
#define TESTS_BENCH_RENDER_ARGS_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parse argv into *frames and *only; 0, or 2 (the exit status) after a
 * message naming `program` for an unknown scene. */
static inline int render_args(int argc, char **argv, const char *program, int *frames,
                              const char **only) {
    *frames = argc > 1 ? atoi(argv[1]) : 15;
    if (*frames < 1) *frames = 1;
    *only = argc > 2 ? argv[2] : NULL;
    if (*only && strcmp(*only, "teapot") && strcmp(*only, "tree")) {
        fprintf(stderr, "%s: scene '%s': expected teapot or tree\n", program, *only);
        return 2;
    }
    return 0;
}

#endif
