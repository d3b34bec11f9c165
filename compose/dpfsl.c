/* dpfsl.c: DPFSL, DPFS with the first phase's scanlines interleaved:
 * scanline y belongs to column y mod C; within column c its rows
 * c, c + C, ... are cut into R contiguous near-equal bands in y order, one
 * per row of the column (regions.c, comp_map_column_bands). The node
 * program is DPFS's (dpfs.c).
 */
#include "compose/scheme.h"

const comp_scheme comp_scheme_dpfsl = {
    .name = "dpfsl",
    .summary = "DPFS with interleaved scanlines in the first phase, bands in the second",
    .check = NULL,
    .regions = comp_map_column_bands,
    .node = comp_dpfs_node,
    .pixel_bounds = true,
};
