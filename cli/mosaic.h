/* mosaic.h: every node's own sub-image before composition, tiled as the
 * mesh, beside the composited frame (the paper's Figure 6 for any P;
 * `deltasim run --mosaic F.png`, `deltasim figures`).
 *
 * A node's sub-image is what it rendered from its own triangles: they are
 * drawn on the host, alone, into a full frame with the shared rasterizer
 * context. That is the very frame DPF, DPFL, direct and bswap nodes hold
 * before composing; DPFS-family nodes never hold it whole (they keep only
 * their region and ship the rest while rendering), but the pixels they
 * produce are these (the rasterizer's result does not depend on the
 * target, and every test composites the serial render exactly).
 *
 * Layout: a margin, then R rows of C tiles (row 0 on top, gaps between
 * them), then the composited frame as high as the tile grid (at most its
 * own size). Tiles are the frame scaled down (area average) to the
 * largest size at which the picture stays within max_width pixels; the
 * frame's undrawn pixels show the scene's background, the canvas is grey.
 */
#ifndef CLI_MOSAIC_H
#define CLI_MOSAIC_H

#include <stddef.h>

#include "compose/compose.h"
#include "render/rast.h"
#include "scenes/scene.h"

#define MOSAIC_DEFAULT_WIDTH 4096

/* The picture's size for a rows x cols mesh of width x height frames
 * within max_width (0: the default): *w, *h and the tile size *tw, *th.
 * Returns 0, or -1 when even 1-pixel tiles do not fit. */
int mosaic_layout(int rows, int cols, int width, int height, int max_width,
                  int *w, int *h, int *tw, int *th);

/* Write the mosaic of scene s (context ctx, prepared at the frame's size)
 * dealt to rows x cols nodes with granularity deal (0: default) beside
 * `final` (the composited frame, same size as ctx) as an 8-bit PNG at
 * path (temporary name, then renamed). Returns 0, or -1 with err. */
int mosaic_write(const scene *s, const rast_ctx *ctx, int rows, int cols, int deal,
                 const rast_frame *final, int max_width, const char *path, char *err,
                 size_t errlen);

/* Run one frame of s on mc with `scheme` on rows x cols nodes and write
 * its mosaic (what `deltasim figures` calls for Figure 6). 0, or -1 with
 * err. */
int mosaic_run_write(const scene *s, const machine_config *mc, const char *scheme,
                     int rows, int cols, int max_width, const char *path, char *err,
                     size_t errlen);

#endif
