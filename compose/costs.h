/* costs.h: the table that turns a node's counts into simulated compute
 * (docs/compose.md, "Cost model"). Exposed for tests and documentation
 * tools; schemes use comp_charge (scheme.h).
 */
#ifndef COMPOSE_COSTS_H
#define COMPOSE_COSTS_H

#include <stddef.h>

#include "compose/compose.h"

/* One count: where it sits in comp_counts, where its cost sits in
 * machine_config ((size_t)-1: no cost of its own), and the cost key or the
 * reason it is free. */
typedef struct comp_cost_row {
    const char *count;
    size_t count_off;
    size_t cost_off;
    const char *key;
} comp_cost_row;

extern const comp_cost_row comp_cost_table[];
extern const size_t comp_cost_rows;

#endif
