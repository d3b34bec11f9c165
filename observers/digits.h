/* digits.h: whole numbers painted into an RGBA8 frame with a 3 x 5 pixel
 * font, for labels on pictures written without a plotting program (the
 * mosaic's node numbers). */
#ifndef OBS_DIGITS_H
#define OBS_DIGITS_H

#include <stdint.h>

#include "render/rast.h"

/* The width and height in canvas pixels of `value` painted at `scale`
 * canvas pixels a font pixel, its box of one font pixel around it
 * included. */
void obs_digits_size(long value, int scale, int *w, int *h);

/* Paint `value` (0 or more) at (x, y), its top-left, on a box of `box`
 * colour in `ink` colour (RGBA8 as rast_frame holds them), clipped to
 * the canvas. */
void obs_digits_paint(rast_frame *canvas, int x, int y, long value, int scale, uint32_t ink,
                      uint32_t box);

#endif
