/* dpfl.c: DPFL, DPF with interleaved scanlines in both phases: scanline y
 * goes first to column y mod C of the sender's row, then to row
 * (y div C) mod R of that column. The node program is DPF's (dpf.c).
 */
#include "compose/scheme.h"

const comp_scheme comp_scheme_dpfl = {
    .name = "dpfl",
    .summary = "DPF with interleaved scanlines in both phases",
    .check = NULL,
    .regions = comp_map_lines,
    .node = comp_dpf_node,
};
