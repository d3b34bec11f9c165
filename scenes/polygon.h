/* polygon.h: cutting one planar polygon, given in 3-D, into triangles.
 *
 * NFF's `p` and `pp` records are planar polygons of any vertex count,
 * convex or not (SPD's gears writes each gear face as one concave
 * 144-gon). The polygon is projected onto the coordinate plane its Newell
 * normal is most nearly perpendicular to, then:
 * - a convex polygon (every turn the same way or straight on, within a
 *   sine of 1e-12, and one revolution) becomes the fan (0, i, i+1) over
 *   all its vertices, collinear and repeated ones included: what every
 *   polygon was cut into before concave ones were handled, so no convex
 *   polygon of any scene changes;
 * - any other simple polygon is cut by ear clipping into m - 2 triangles,
 *   m being its vertex count once repeated consecutive vertices are
 *   dropped (the first of each run is kept; trailing ones equal to the
 *   first vertex go). Collinear vertices are kept and used, never cut off
 *   as a sliver, so that no T-junction appears where a neighbouring
 *   polygon shares them.
 * Every triangle is wound as the polygon is. A polygon is refused when two
 * of its edges that are not neighbours cross or touch, when it goes
 * straight back along itself, or when it has no area (its Newell normal
 * below 1e-12 of its extent squared: all its vertices on a line). The
 * work is O(n) for a convex polygon and O(n^2) at worst otherwise (edges
 * swept by x for the crossing check; ear tests only against the vertices
 * that are not convex).
 */
#ifndef SCENE_POLYGON_H
#define SCENE_POLYGON_H

#include <stddef.h>

/* Most vertices of a polygon that is not convex. Ear clipping and the
 * crossing-edge check are O(n^2); an NFF file could otherwise ask for
 * one polygon of millions of vertices (the reader's only bound is
 * SCENE_NFF_MAX_TRIANGLES). At this bound a comb takes about 15 ms;
 * SPD's largest are the gears' 144-gons (about 60 us each). */
#define SCENE_POLYGON_MAX_CONCAVE 4096

/* Polygons up to this many vertices are triangulated in a stack buffer,
 * without scratch from the caller. */
#define SCENE_POLYGON_STACK_VERTICES 256

/* Bytes of scratch scene_polygon_triangulate needs for n vertices. */
size_t scene_polygon_scratch_bytes(size_t n);

/* Newell's normal of the polygon (not normalized: its length is twice
 * the polygon's area when the polygon is planar). */
void scene_polygon_newell(const double (*v)[3], size_t n, double out[3]);

/* Triangulate the n vertices v (n >= 3) into tri, which holds n - 2
 * index triples, and store the count in *ntri: n - 2 for a convex polygon
 * (the fan), m - 2 otherwise (see above). A triangle (n = 3) is returned
 * as it is, even with no area, as every scene has always had it. scratch
 * holds scene_polygon_scratch_bytes(n) bytes aligned for doubles; it may
 * be NULL up to SCENE_POLYGON_STACK_VERTICES vertices (a stack buffer is
 * used). Nothing is allocated. Returns 0, or -1 with why (a phrase such
 * as "edges 1-2 and 3-4 crossing", vertices numbered from 1 as in the
 * file) when the polygon is not simple, has no area, is not convex and has
 * more than SCENE_POLYGON_MAX_CONCAVE vertices, or needs scratch it was
 * not given. why may be NULL. */
int scene_polygon_triangulate(const double (*v)[3], size_t n, size_t (*tri)[3], size_t *ntri,
                              void *scratch, char *why, size_t whylen);

#endif
