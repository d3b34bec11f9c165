/* imghash.c: a hash of an EXR image's decoded pixels, for the golden tests.
 *
 *   imghash FILE.exr    prints WxH:HASH (FNV-1a 64, hexadecimal)
 *
 * The hash covers the width, the height and, pixel by pixel in row order,
 * the bits of R, G, B, A, Z (32-bit floats) and ZI (the exact depth), as
 * render/image_io.c reads them back. It never sees the compressed bytes:
 * those depend on the zlib version and level, the pixels do not. Exit 0,
 * or 2 with a message when the file cannot be read.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "render/image_io.h"

/* Fold the 4 bytes of w into the FNV-1a 64 hash h, low byte first. */
static uint64_t fnv_word(uint64_t h, uint32_t w) {
    for (int b = 0; b < 4; b++) {
        h ^= (w >> (8 * b)) & 0xff;
        h *= 1099511628211ull;
    }
    return h;
}

/* The bits of a float, as the file stored them. */
static uint32_t bits(float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: imghash FILE.exr\n");
        return 2;
    }
    img_exr im;
    char err[512];
    if (img_read_exr(argv[1], &im, err, sizeof err)) {
        fprintf(stderr, "imghash: %s\n", err);
        return 2;
    }
    uint64_t h = 1469598103934665603ull;
    h = fnv_word(h, (uint32_t)im.width);
    h = fnv_word(h, (uint32_t)im.height);
    size_t n = (size_t)im.width * (size_t)im.height;
    for (size_t i = 0; i < n; i++) {
        h = fnv_word(h, bits(im.r[i]));
        h = fnv_word(h, bits(im.g[i]));
        h = fnv_word(h, bits(im.b[i]));
        h = fnv_word(h, bits(im.a[i]));
        h = fnv_word(h, bits(im.z[i]));
        h = fnv_word(h, im.zi[i]);
    }
    printf("%dx%d:%016llx\n", im.width, im.height, (unsigned long long)h);
    img_exr_free(&im);
    return 0;
}
