/* quiet.c: the tournament tree of the nodes' quiet promises (quiet.h). */
#include "machine/quiet.h"

#include <stdlib.h>

/* See quiet.h. */
int quiet_init(quiet_tree *q, int nodes) {
    int leaves = 1;
    while (leaves < nodes) leaves *= 2;
    q->leaves = leaves;
    q->v = malloc(2 * (size_t)leaves * sizeof *q->v);
    if (!q->v) return -1;
    for (int i = 0; i < leaves; i++) q->v[leaves + i] = i < nodes ? 0 : SIM_NEVER;
    for (int i = leaves - 1; i >= 1; i--)
        q->v[i] = q->v[2 * i] < q->v[2 * i + 1] ? q->v[2 * i] : q->v[2 * i + 1];
    return 0;
}

/* See quiet.h. */
void quiet_free(quiet_tree *q) {
    free(q->v);
    q->v = NULL;
    q->leaves = 0;
}

/* See quiet.h. Walks to the root, and stops early once a parent's minimum
 * no longer changes (most updates of a node that is not the earliest). */
void quiet_set(quiet_tree *q, int i, sim_time t) {
    sim_time *v = q->v;
    int k = q->leaves + i;
    v[k] = t;
    for (k /= 2; k >= 1; k /= 2) {
        sim_time a = v[2 * k], b = v[2 * k + 1];
        sim_time m = a < b ? a : b;
        if (v[k] == m) break;
        v[k] = m;
    }
}
