/* paper.c: Table 2 of Lee (1995), the Teapot rows (paper.h). */
#include <string.h>

#include "cli/paper.h"

const int paper_procs[PAPER_NPROCS] = {8, 16, 32, 64, 128, 256, 512};

/* Triangles per second. The DPFL cell at 32 nodes reads "4156K" in the
 * original: a misprint for 415.6K (it lies between 223K and 756K). */
static const double teapot_dpfl[PAPER_NPROCS] = {
    115e3, 223e3, 415.6e3, 756e3, 1287e3, 1970e3, 2705e3};
static const double teapot_dpfsl[PAPER_NPROCS] = {
    109e3, 213e3, 404e3, 771e3, 1438e3, 2574e3, 3893e3};

/* The paper's rate, or 0 where it has none (see paper.h). */
double paper_rate(const char *scene, const char *scheme, int procs) {
    if (strcmp(scene, "teapot")) return 0.0;
    const double *row = !strcmp(scheme, "dpfl")    ? teapot_dpfl
                        : !strcmp(scheme, "dpfsl") ? teapot_dpfsl
                                                   : NULL;
    if (!row) return 0.0;
    for (int i = 0; i < PAPER_NPROCS; i++)
        if (paper_procs[i] == procs) return row[i];
    return 0.0;
}
