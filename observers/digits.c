/* digits.c: a 3 x 5 pixel font for the digits (digits.h). */
#include "observers/digits.h"

#include <stdio.h>

/* Each digit's five rows, three bits a row, the leftmost pixel the
 * highest bit. */
static const unsigned char font[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

/* The decimal digits of value into text; how many. */
static int digits_of(long value, char text[24]) {
    if (value < 0) value = 0;
    return snprintf(text, 24, "%ld", value);
}

/* See digits.h. */
void obs_digits_size(long value, int scale, int *w, int *h) {
    char text[24];
    int n = digits_of(value, text);
    *w = (4 * n + 1) * scale; /* 3 pixels and a gap a digit, a pixel either side */
    *h = 7 * scale;
}

/* Set canvas pixel (x, y) to c when it is on the canvas. */
static void put(rast_frame *canvas, int x, int y, uint32_t c) {
    if (x < 0 || y < 0 || x >= canvas->width || y >= canvas->height) return;
    canvas->color[(size_t)y * (size_t)canvas->stride + (size_t)x] = c;
}

/* See digits.h. */
void obs_digits_paint(rast_frame *canvas, int x, int y, long value, int scale, uint32_t ink,
                      uint32_t box) {
    char text[24];
    int n = digits_of(value, text), w, h;
    obs_digits_size(value, scale, &w, &h);
    for (int py = 0; py < h; py++)
        for (int px = 0; px < w; px++) put(canvas, x + px, y + py, box);
    for (int i = 0; i < n; i++)
        for (int row = 0; row < 5; row++)
            for (int col = 0; col < 3; col++) {
                if (!(font[text[i] - '0'][row] & (4 >> col))) continue;
                int ox = x + (1 + 4 * i + col) * scale, oy = y + (1 + row) * scale;
                for (int sy = 0; sy < scale; sy++)
                    for (int sx = 0; sx < scale; sx++) put(canvas, ox + sx, oy + sy, ink);
            }
}
