/* paper.h: the measured figures of Lee (1995) that deltasim reproduces.
 *
 * Table 2 of the paper gives rendering rates (triangles per second) on the
 * Intel Touchstone Delta for DPFL and DPFSL at 8 to 512 nodes. Only the
 * Teapot rows are known here: the Tree rows are what the model predicts.
 */
#ifndef CLI_PAPER_H
#define CLI_PAPER_H

#define PAPER_NPROCS 7
extern const int paper_procs[PAPER_NPROCS];   /* 8, 16, ..., 512 */

/* The paper's rate for scene/scheme at procs nodes, in triangles per
 * second, or 0 when the paper gives none (the Tree, DPF, DPFS, other P). */
double paper_rate(const char *scene, const char *scheme, int procs);

#endif
