/* nff.h: reading and writing Eric Haines's Neutral File Format.
 *
 * The reader accepts the SPD dialect (docs/scenes.md): v (from, at, up,
 * angle, hither, resolution, in that order, before any object), b, l, f,
 * c, s, p, pp and # comments, one directive a line. Spheres and cones are
 * tessellated as the tree generator does; polygons are cut into triangles
 * (scenes/polygon.h: the fan when convex, ear clipping otherwise) and a
 * polygon that is not simple is an error. Errors read "FILE:LINE: what
 * was expected".
 */
#ifndef SCENE_NFF_H
#define SCENE_NFF_H

#include <stdio.h>

#include "scenes/scene.h"

/* Largest NFF file read, and the largest magnitude of any number in it
 * (so that products of coordinates stay finite in single precision). */
#define SCENE_NFF_MAX_BYTES ((size_t)1 << 31)
#define SCENE_NFF_MAX_ABS   1e15

/* Read the NFF file at path into s. A material is two-sided when its
 * T > 0 or when two_sided is set. Returns 0, or -1 with the message in
 * err and nothing allocated. */
int scene_nff_read_file(const char *path, bool two_sided, scene *s, char *err, size_t errlen);

/* The same from len bytes at buf (need not be NUL-terminated); name is
 * the file name used in messages and, without its directories, as the
 * scene's name. */
int scene_nff_read_mem(const char *name, const char *buf, size_t len, bool two_sided, scene *s,
                       char *err, size_t errlen);

/* Write s to f as NFF: b, v, l, then an f line at each change of
 * material and a `pp 3` record a triangle, numbers as %.9g so that
 * reading it back gives the same floats. Returns 0, or -1 on a write
 * error. Two-sidedness survives only as the material's T. */
int scene_nff_write(const scene *s, FILE *f);

/* Write s to path as an output file (io/outfile.h: never half-written,
 * never replacing a device or FIFO). Returns 0, or -1 with a message in
 * err. */
int scene_nff_write_file(const scene *s, const char *path, char *err, size_t errlen);

#endif
