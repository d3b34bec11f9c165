/* deal.c: the paper's even static distribution of triangles to nodes. */
#include "scenes/scene.h"

/* Triangle t goes to node (t / g) mod procs: runs of g consecutive
 * triangles dealt round-robin. Writes node's indices in increasing order
 * to out (unless NULL) and returns their count; 0 for a bad procs, g or
 * node. */
size_t scene_deal(size_t ntris, int procs, int g, int node, uint32_t *out) {
    if (procs <= 0 || g <= 0 || node < 0 || node >= procs) return 0;
    size_t run = (size_t)g, stride = run * (size_t)procs, count = 0;
    if (g == 1) {   /* the reproduction's deal, one triangle at a time */
        for (size_t t = (size_t)node; t < ntris; t += stride) {
            if (out) out[count] = (uint32_t)t;
            count++;
        }
        return count;
    }
    for (size_t start = run * (size_t)node; start < ntris; start += stride) {
        size_t end = ntris - start < run ? ntris : start + run;
        if (out)
            for (size_t t = start; t < end; t++) out[count + (t - start)] = (uint32_t)t;
        count += end - start;
        if (ntris - start <= stride) break;   /* the next run would pass the end */
    }
    return count;
}

/* The granularity --deal asked for, or the reproduction's default. */
int scene_deal_granularity(const scene_options *o) {
    return o && o->deal > 0 ? o->deal : SCENE_DEAL_DEFAULT;
}
