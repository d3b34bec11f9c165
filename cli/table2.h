/* table2.h: the paper's Table 2 as an experiment: both scenes, four
 * schemes, 8 to 512 nodes, run with the default options of `deltasim run`.
 * `deltasim table2` prints it; `deltasim figures` plots from it.
 */
#ifndef CLI_TABLE2_H
#define CLI_TABLE2_H

#include <stdio.h>

#include "cli/cells.h"
#include "cli/paper.h"
#include "machine/config.h"
#include "scenes/scene.h"

#define T2_NSCENES 2
#define T2_NSCHEMES 4
#define T2_NCELLS (T2_NSCENES * T2_NSCHEMES * PAPER_NPROCS)

extern const char *const t2_scenes[T2_NSCENES];    /* teapot, tree        */
extern const char *const t2_schemes[T2_NSCHEMES];  /* dpfl, dpfsl, dpf, dpfs */

typedef struct t2_run {
    scene scenes[T2_NSCENES];
    cli_cell cells[T2_NCELLS];
} t2_run;

/* Build both scenes with the default options and run every cell on mc
 * with `jobs` workers (progress on stderr). Returns 0, or -1 with a
 * message in err (a scene that cannot be built, a cell that failed). */
int t2_execute(t2_run *t, const machine_config *mc, int jobs, char *err,
               size_t errlen);
void t2_free(t2_run *t);

/* The cell of scene si, scheme ki, processor count index pi. */
cli_cell *t2_cell(t2_run *t, int si, int ki, int pi);

/* Outputs: the table laid out like the paper's (rates in thousands of
 * triangles per second, the paper's Teapot value and the error under each
 * simulated row, "-" where a configuration does not fit), as plain text or
 * Markdown, and the CSV of every cell. */
void t2_print_text(t2_run *t, FILE *f);
void t2_print_markdown(t2_run *t, FILE *f);
void t2_print_csv(t2_run *t, FILE *f);

/* Write through `print` to path atomically (temporary file, rename).
 * Returns 0, or -1 after printing an error. */
int t2_write_file(t2_run *t, const char *path, void (*print)(t2_run *, FILE *));

#endif
