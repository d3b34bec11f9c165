/* exp_int.h: what the experiments layer's files share inside it; nothing
 * outside experiments/ includes it. */
#ifndef EXPERIMENTS_EXP_INT_H
#define EXPERIMENTS_EXP_INT_H

#include <stddef.h>

#include "experiments/experiments.h"

/* One key of a sectioned INI file (fit and bands files): its section, key
 * and value, the line it is on and the line of its section. Return 1 to go
 * on, 0 to stop (the message is then in the reader's err). */
typedef int (*exp_ini_handler)(void *ud, const char *section, const char *key, const char *value,
                               int line, int section_line);

/* Read path with inih, calling h for every key. `what` names the kind of
 * file in messages ("fit file"), `expected` what a line should be. The
 * file is read whole and refused above EXP_INI_MAX_BYTES. 0, or -1 with
 * "FILE: cannot open a WHAT: why", "FILE:LINE: expected ...", a line too
 * long, or the handler's message in err. */
#define EXP_INI_MAX_BYTES (1 << 20)
int exp_ini_read(const char *path, const char *what, const char *expected, exp_ini_handler h,
                 void *ud, char *err, size_t errlen);

/* The fingerprint of a spread-out sweep (experiments.h, "sweeps spread
 * out"): FNV-1a of its canonical command line, then of the machine file's
 * and the scene file's bytes. 0, or -1 with the reason in err. */
int exp_sweep_fingerprint(const exp_sweep *sw, const exp_sweep_dist *d, uint64_t *fp, char *err,
                          size_t errlen);
/* Make directory dir and its parents where they are missing (mkdir -p);
 * 0, or -1 with "--outdir 'DIR': PART: why" in err. */
int exp_make_dir(const char *dir, char *err, size_t errlen);

#endif
