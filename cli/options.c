/* options.c: the option loop of the commands that take named options only
 * (calibrate, table2, figures), from a table (cli.h). */
#include <string.h>

#include "cli/cli.h"

/* The entry of opts named `name`, or NULL. */
static const cli_opt *find(const cli_opt *opts, const char *name) {
    for (; opts->name; opts++)
        if (!strcmp(opts->name, name)) return opts;
    return NULL;
}

/* See cli.h. */
int cli_options(const char *cmd, int argc, char **argv, const cli_opt *opts,
                void (*usage)(FILE *f)) {
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 1;
        }
        const cli_opt *o = find(opts, a);
        if (!o) {
            cli_usage_error(usage, "%s: unknown option '%s'", cmd, a);
            return -1;
        }
        if (o->flag) {
            *o->flag = true;
            continue;
        }
        if (i + 1 >= argc) {
            cli_usage_error(usage, "%s: %s needs a value", cmd, a);
            return -1;
        }
        const char *v = argv[++i];
        if (o->text) *o->text = v;
        else if (cli_parse_int(a, v, o->lo, o->hi, o->num)) return -1;
    }
    return 0;
}
