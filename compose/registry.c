/* registry.c: the table of composition schemes, by name.
 *
 * To add a scheme: write compose/NAME.c defining `const comp_scheme
 * comp_scheme_NAME`, declare it below and add its row (docs/compose.md).
 */
#include <stdio.h>
#include <string.h>

#include "compose/scheme.h"

extern const comp_scheme comp_scheme_dpf, comp_scheme_dpfl, comp_scheme_dpfs, comp_scheme_dpfsl,
    comp_scheme_direct, comp_scheme_bswap, comp_scheme_radixk, comp_scheme_swap23,
    comp_scheme_hybrid;

static const comp_scheme *const table[] = {
    &comp_scheme_dpf,    &comp_scheme_dpfl,   &comp_scheme_dpfs,
    &comp_scheme_dpfsl,  &comp_scheme_direct, &comp_scheme_bswap,
    &comp_scheme_radixk, &comp_scheme_swap23, &comp_scheme_hybrid,
};
static const int ntable = (int)(sizeof table / sizeof table[0]);

/* The scheme called `name`, or NULL. */
const comp_scheme *comp_scheme_find(const char *name) {
    if (!name) return NULL;
    for (int i = 0; i < ntable; i++)
        if (!strcmp(table[i]->name, name)) return table[i];
    return NULL;
}

int comp_scheme_count(void) { return ntable; }
const char *comp_scheme_name(int i) { return table[i]->name; }
const char *comp_scheme_summary(int i) { return table[i]->summary; }

/* The names, comma separated, into buf (truncated to fit). */
void comp_scheme_list(char *buf, size_t len) {
    size_t used = 0;
    if (len) buf[0] = '\0';
    for (int i = 0; i < ntable && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "", table[i]->name);
}

/* Whether scheme `name` accepts rows x cols (see compose.h). */
bool comp_scheme_accepts(const char *name, int rows, int cols, char *err, size_t errlen) {
    const comp_scheme *s = comp_scheme_find(name);
    if (!s) {
        char list[256];
        comp_scheme_list(list, sizeof list);
        snprintf(err, errlen, "unknown scheme '%s' (known: %s)", name ? name : "(none)", list);
        return false;
    }
    return !s->check || s->check(rows, cols, err, errlen) == 0;
}

/* See compose.h. The scheme's own map function, given the few fields of
 * the shared state it reads (shape and image size). */
int comp_scheme_final_map(const char *name, int rows, int cols, int width, int height,
                          rast_regions *out, char *err, size_t errlen) {
    const comp_scheme *s = comp_scheme_find(name);
    if (!s) {
        snprintf(err, errlen, "unknown scheme '%s'", name ? name : "(none)");
        return -1;
    }
    comp_shared sh;
    memset(&sh, 0, sizeof sh);
    sh.rows = rows;
    sh.cols = cols;
    sh.procs = rows * cols;
    sh.width = width;
    sh.height = height;
    sh.scheme = s;
    return s->regions(&sh, out, err, errlen);
}
