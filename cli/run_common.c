/* run_common.c: options and helpers shared by `run`, `sweep` and `render`. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "cli/cli.h"
#include "cli/run_common.h"
#include "render/rast.h"

const char cli_frame_usage[] =
    "--machine F  --width W  --height H  --buffer-pixels N  --max-pending N";

/* See run_common.h. */
int cli_frame_option(cli_frame_opts *o, int argc, char **argv, int *i) {
    static const struct { const char *name; long lo, hi; } opts[] = {
        {"--machine", 0, 0},
        {"--width", 1, RAST_MAX_SIDE},
        {"--height", 1, RAST_MAX_SIDE},
        {"--buffer-pixels", 1, 1 << 24},
        {"--max-pending", 1, 1 << 20},
    };
    const char *a = argv[*i];
    for (size_t k = 0; k < sizeof opts / sizeof opts[0]; k++) {
        size_t n = strlen(opts[k].name);
        if (strncmp(a, opts[k].name, n) || (a[n] != '\0' && a[n] != '=')) continue;
        const char *v = a[n] == '=' ? a + n + 1 : (*i + 1 < argc ? argv[*i + 1] : NULL);
        int used = a[n] == '=' ? 1 : 2;
        if (!v) {
            cli_error("%s: expected a value", opts[k].name);
            return -1;
        }
        if (k == 0) {
            o->machine = v;
        } else {
            long x;
            if (cli_whole(v, opts[k].lo, opts[k].hi, &x)) {
                cli_error("%s: expected a whole number %ld..%ld, found '%s'", opts[k].name,
                          opts[k].lo, opts[k].hi, v);
                return -1;
            }
            if (k == 1) o->width = (int)x;
            else if (k == 2) o->height = (int)x;
            else if (k == 3) o->opt.buffer_pixels = (int)x;
            else o->opt.max_pending = (int)x;
        }
        *i += used;
        return 1;
    }
    return 0;
}

/* See run_common.h. */
void cli_frame_size(const cli_frame_opts *o, const scene *s, int *w, int *h) {
    int width = o->width, height = o->height;
    if (width && !height)
        height = (int)(((long long)width * s->view.height + s->view.width / 2) / s->view.width);
    if (height && !width)
        width = (int)(((long long)height * s->view.width + s->view.height / 2) / s->view.height);
    *w = width;
    *h = height;
}

/* Host monotonic seconds (host benchmarking only, never simulated time). */
double cli_host_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Peak resident set of this process, MB. */
double cli_peak_rss_mb(void) {
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru)) return 0;
    return (double)ru.ru_maxrss / 1024.0;
}

/* See run_common.h. */
int cli_scene_command_option(scene_options *so, cli_frame_opts *fo, int argc, char **argv,
                             int *i, void (*usage)(FILE *f)) {
    int r = cli_scene_option(so, argc, argv, i);
    if (r == 0 && fo) r = cli_frame_option(fo, argc, argv, i);
    if (r < 0) return CLI_ARG_BAD;
    if (r > 0) return CLI_ARG_TAKEN;
    const char *a = argv[*i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
        usage(stdout);
        return CLI_ARG_HELP;
    }
    return CLI_ARG_OTHER;
}
