/* table2_auto.c: Table 2's "auto" row, the scheme the performance model
 * predicts fastest for each scene and processor count, run (experiments.h,
 * exp_t2_add_auto; experiments/model.h). */
#include <stdio.h>
#include <string.h>

#include "experiments/experiments.h"
#include "experiments/model.h"

/* See experiments.h. */
int exp_t2_add_auto(exp_t2 *t, const machine_config *mc, int jobs, char *err, size_t errlen) {
    for (int si = 0; si < EXP_T2_NSCENES; si++) {
        exp_mstats st;
        if (exp_mstats_measure(&t->scenes[si], 0, 0, &st, err, errlen)) return -1;
        for (int pi = 0; pi < EXP_PAPER_NPROCS; pi++) {
            exp_cell *c = &t->autos[si * EXP_PAPER_NPROCS + pi];
            *c = (exp_cell){.s = &t->scenes[si],
                            .scene_name = exp_t2_scenes[si],
                            .procs = exp_paper_procs[pi],
                            .auto_pick = true};
            exp_model m;
            if (machine_choose_shape(mc, c->procs, NULL, &c->rows, &c->cols, err, errlen) ||
                exp_model_auto(&st, mc, c->rows, c->cols, 0, NULL, &m, t->unknown,
                               sizeof t->unknown, err, errlen)) {
                exp_mstats_free(&st);
                return -1;
            }
            for (int i = 0; i < comp_scheme_count(); i++)
                if (!strcmp(comp_scheme_name(i), m.scheme)) c->scheme = comp_scheme_name(i);
            c->model_frame_s = m.frame_s;
        }
        exp_mstats_free(&st);
    }
    int n = EXP_T2_NSCENES * EXP_PAPER_NPROCS;
    if (exp_run_cells(t->autos, n, mc, jobs, "table2 (auto) ", false)) {
        snprintf(err, errlen, "an auto cell failed: %s", t->autos[0].r.note);
        for (int i = 0; i < n; i++)
            if (t->autos[i].r.status) snprintf(err, errlen, "auto: %s", t->autos[i].r.note);
        return -1;
    }
    t->with_auto = true;
    return 0;
}
