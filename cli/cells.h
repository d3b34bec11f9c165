/* cells.h: run many independent simulated frames ("cells" of a sweep, of
 * Table 2, of a calibration step) in parallel worker processes.
 *
 * Every cell is a pure function of its inputs, so the order in which
 * workers finish changes nothing: results land in the cell's own slot.
 * Workers are fork()ed children that share the already built scenes and
 * machine file with the parent and send back a fixed-size summary.
 */
#ifndef CLI_CELLS_H
#define CLI_CELLS_H

#include <stdbool.h>
#include <stdint.h>

#include "compose/compose.h"
#include "machine/config.h"
#include "scenes/scene.h"
#include "sim/sim.h"

typedef struct cli_cell {
    /* inputs */
    const scene *s;
    const char *scene_name;     /* as the command line spells it          */
    const char *scheme;
    int procs, rows, cols;      /* rows/cols 0: the machine's default      */
    int deal;
    int width, height;          /* image size; 0, 0: the scene's view      */
    comp_options opt;           /* scheme parameters; zero: defaults       */
    /* outputs */
    int status;                 /* 0 ok, else a COMP_* failure             */
    bool fits;
    size_t ntris;
    sim_time frame_ps, render_ps, compose_ps, idle_ps;
    sim_time render_max_ps, compose_max_ps;
    uint64_t messages, bytes, events;
    char note[256];             /* does-not-fit sentence or error          */
} cli_cell;

/* Run every cell on machine mc with up to `jobs` worker processes (1: in
 * this process). `label` (may be NULL) names the run in progress lines on
 * stderr; quiet suppresses them. Returns 0 when every cell ran (a cell
 * that does not fit has run), -1 when any failed (its note says why). */
int cli_run_cells(cli_cell *cells, int n, const machine_config *mc, int jobs,
                  const char *label, bool quiet);

/* Triangles per second of a cell that ran and fits (0 otherwise). */
double cli_cell_rate(const cli_cell *c);

#endif
