/* auto.c: --scheme auto for the commands that run frames: the scheme the
 * performance model predicts fastest (experiments/model.h). */
#include <stdio.h>

#include "cli/cli.h"
#include "experiments/model.h"
#include "observers/observers.h"

/* See cli.h. */
int cli_auto_scheme(comp_config *cc, const char **scheme, struct obs_model_note *note) {
    static char unknown[256];
    char err[1024];
    exp_model m;
    if (exp_model_choose(cc->s, cc->width, cc->height, cc->mc, cc->rows, cc->cols, cc->deal,
                         &cc->opt, &m, scheme, unknown, sizeof unknown, err, sizeof err)) {
        cli_error("--scheme auto: %s", err);
        return -1;
    }
    cc->scheme = *scheme;
    note->model_frame_s = m.frame_s;
    note->unknown = unknown;
    return 0;
}
