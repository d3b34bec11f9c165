/* polygon.c: triangulating a planar polygon (polygon.h).
 *
 * Everything happens in the projection onto the coordinate plane the
 * Newell normal is most nearly perpendicular to, mirrored when needed so
 * that the polygon runs counter-clockwise there: a positive orientation
 * then means "turning the polygon's way". Dropping a coordinate and
 * negating one are exact, so vertices collinear (or equal) in 3-D on
 * exactly representable coordinates stay so in the projection.
 */
#include "scenes/polygon.h"

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

/* Turns by less than this (radians, as a sine) count as going straight
 * on: rounding makes the side of a vertex collinear with its neighbours
 * (exactly, before the polygon was placed in 3-D) a coin toss, and a
 * straight vertex must neither make a convex polygon lose its fan nor be
 * cut off as a sliver ear. */
#define STRAIGHT 1e-12

/* A polygon whose area is below this times the square of its extent has
 * none (its Newell normal is rounding). */
#define FLAT 1e-12

/* One vertex of the polygon being clipped (indexed as the caller's). */
typedef struct node {
    double x, y;         /* projected, counter-clockwise            */
    uint32_t prev, next; /* neighbours still in the polygon         */
    bool gone;           /* dropped (repeated) or clipped           */
    bool convex;         /* turns strictly the polygon's way        */
    bool ear;            /* convex and no other vertex in its ear   */
    bool listed;         /* in the list of vertices that may block  */
} node;

/* Scratch: n nodes, then n entries of the blocker list. */
size_t scene_polygon_scratch_bytes(size_t n) { return n * (sizeof(node) + sizeof(uint32_t)); }

/* Write a reason into why (when given); returns -1. */
static int say(char *why, size_t whylen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int say(char *why, size_t whylen, const char *fmt, ...) {
    if (why && whylen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(why, whylen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* Newell's normal: twice the area of the polygon's projection on each
 * coordinate plane. */
void scene_polygon_newell(const double (*v)[3], size_t n, double out[3]) {
    out[0] = out[1] = out[2] = 0;
    for (size_t i = 0; i < n; i++) {
        const double *a = v[i], *c = v[(i + 1) % n];
        out[0] += (a[1] - c[1]) * (a[2] + c[2]);
        out[1] += (a[2] - c[2]) * (a[0] + c[0]);
        out[2] += (a[0] - c[0]) * (a[1] + c[1]);
    }
}

/* Twice the signed area of (a, b, c): positive when counter-clockwise. */
static double orient(double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* Orientation of three nodes. */
static double orient_n(const node *d, uint32_t a, uint32_t b, uint32_t c) {
    return orient(d[a].x, d[a].y, d[b].x, d[b].y, d[c].x, d[c].y);
}

/* Whether node c, already known collinear with a and b, lies on the
 * segment a-b (ends included). */
static bool on_segment(const node *d, uint32_t a, uint32_t b, uint32_t c) {
    return fmin(d[a].x, d[b].x) <= d[c].x && d[c].x <= fmax(d[a].x, d[b].x) &&
           fmin(d[a].y, d[b].y) <= d[c].y && d[c].y <= fmax(d[a].y, d[b].y);
}

/* Whether the closed segments a-b and c-e share a point. */
static bool segments_meet(const node *d, uint32_t a, uint32_t b, uint32_t c, uint32_t e) {
    double o1 = orient_n(d, c, e, a), o2 = orient_n(d, c, e, b);
    double o3 = orient_n(d, a, b, c), o4 = orient_n(d, a, b, e);
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
        return true;
    return (o1 == 0 && on_segment(d, c, e, a)) || (o2 == 0 && on_segment(d, c, e, b)) ||
           (o3 == 0 && on_segment(d, a, b, c)) || (o4 == 0 && on_segment(d, a, b, e));
}

/* Projected position of vertex t (axes i, j; flip = +1 or -1). */
static void project(const double (*v)[3], size_t t, int i, int j, double flip, double *x,
                    double *y) {
    *x = v[t][i];
    *y = flip * v[t][j];
}

/* Whether the projected polygon is convex: the edges that have a length
 * all turn counter-clockwise or go straight on (never back; within
 * STRAIGHT), at least one turns, and their direction goes round once (its
 * x component changes sign exactly twice; a pentagram's, turning twice,
 * four times). */
static bool is_convex(const double (*v)[3], size_t n, int i, int j, double flip) {
    double fx = 0, fy = 0, px = 0, py = 0;
    bool have = false, turned = false;
    int first_sx = 0, last_sx = 0, changes = 0;
    for (size_t t = 0; t <= n; t++) {
        double ex, ey;
        if (t < n) {
            double ax, ay, bx, by;
            project(v, t, i, j, flip, &ax, &ay);
            project(v, (t + 1) % n, i, j, flip, &bx, &by);
            ex = bx - ax;
            ey = by - ay;
            if (ex == 0 && ey == 0) continue; /* a repeated vertex */
        } else {
            if (!have) return false;
            ex = fx; /* the turn from the last edge back to the first */
            ey = fy;
        }
        double ee = ex * ex + ey * ey;
        if (have) {
            double c = px * ey - py * ex, lim = STRAIGHT * sqrt((px * px + py * py) * ee);
            if (c < -lim || (c <= lim && px * ex + py * ey < 0)) return false;
            turned |= c > lim;
        } else {
            fx = ex;
            fy = ey;
            have = true;
        }
        if (t < n && ex * ex > STRAIGHT * STRAIGHT * ee) { /* not (nearly) vertical */
            int sx = ex > 0 ? 1 : -1;
            if (last_sx && sx != last_sx) changes++;
            if (!first_sx) first_sx = sx;
            last_sx = sx;
        }
        px = ex;
        py = ey;
    }
    if (first_sx && last_sx && first_sx != last_sx) changes++;
    return turned && changes == 2;
}

/* Whether node c turns the polygon's way by more than STRAIGHT. */
static bool turns(const node *d, uint32_t p, uint32_t c, uint32_t q) {
    double o = orient_n(d, p, c, q);
    if (!(o > 0)) return false;
    double ax = d[c].x - d[p].x, ay = d[c].y - d[p].y, bx = d[q].x - d[c].x, by = d[q].y - d[c].y;
    return o * o > STRAIGHT * STRAIGHT * (ax * ax + ay * ay) * (bx * bx + by * by);
}

/* Whether node r lies in the counter-clockwise triangle a b c, or within
 * rounding of it (tol, in units of twice an area): a vertex on the
 * diagonal, nudged off it by rounding, must still block the ear. */
static bool in_triangle(const node *d, uint32_t a, uint32_t b, uint32_t c, uint32_t r, double tol) {
    return orient_n(d, a, b, r) >= -tol && orient_n(d, b, c, r) >= -tol &&
           orient_n(d, c, a, r) >= -tol;
}

/* Squared distance between nodes a and b. */
static double dist2(const node *d, uint32_t a, uint32_t b) {
    double dx = d[a].x - d[b].x, dy = d[a].y - d[b].y;
    return dx * dx + dy * dy;
}

/* Whether convex node c is an ear: no vertex that could block it (one
 * not turning by more than STRAIGHT) lies in the closed triangle of c and
 * its neighbours. Only such vertices need testing: were any vertex
 * inside, the one farthest from the diagonal would be reflex. */
static bool is_ear(const node *d, const uint32_t *list, size_t nlist, uint32_t c) {
    if (!d[c].convex) return false;
    uint32_t p = d[c].prev, q = d[c].next;
    double lx = fmin(d[p].x, fmin(d[c].x, d[q].x)), hx = fmax(d[p].x, fmax(d[c].x, d[q].x));
    double ly = fmin(d[p].y, fmin(d[c].y, d[q].y)), hy = fmax(d[p].y, fmax(d[c].y, d[q].y));
    double tol = STRAIGHT * fmax(dist2(d, p, c), fmax(dist2(d, c, q), dist2(d, q, p)));
    double pad = sqrt(tol);
    for (size_t k = 0; k < nlist; k++) {
        uint32_t r = list[k];
        if (d[r].gone || d[r].convex || r == p || r == q) continue;
        if (d[r].x < lx - pad || d[r].x > hx + pad || d[r].y < ly - pad || d[r].y > hy + pad)
            continue;
        if (in_triangle(d, p, c, q, r, tol)) return false;
    }
    return true;
}

/* Recompute node c's convexity (adding it to the blockers when it is no
 * longer strictly convex) and its ear flag. */
static void update(node *d, uint32_t *list, size_t *nlist, uint32_t c) {
    d[c].convex = turns(d, d[c].prev, c, d[c].next);
    if (!d[c].convex && !d[c].listed) {
        d[c].listed = true;
        list[(*nlist)++] = c;
    }
    d[c].ear = is_ear(d, list, *nlist, c);
}

/* Link the projected vertices into a ring, dropping each vertex equal to
 * the one kept before it (and trailing ones equal to the first). Returns
 * the ring's size. */
static size_t make_ring(const double (*v)[3], size_t n, int i, int j, double flip, node *d) {
    uint32_t last = 0;
    size_t m = 1;
    for (size_t t = 0; t < n; t++) {
        project(v, t, i, j, flip, &d[t].x, &d[t].y);
        d[t].gone = d[t].convex = d[t].ear = d[t].listed = false;
        if (t > 0 && d[t].x == d[last].x && d[t].y == d[last].y) {
            d[t].gone = true;
            continue;
        }
        if (t > 0) {
            d[last].next = (uint32_t)t;
            d[t].prev = last;
            last = (uint32_t)t;
            m++;
        }
    }
    while (m > 1 && d[last].x == d[0].x && d[last].y == d[0].y) {
        d[last].gone = true;
        last = d[last].prev;
        m--;
    }
    d[last].next = 0;
    d[0].prev = last;
    return m;
}

/* Smallest x of the edge from node a to the next. */
static double edge_lo(const node *d, uint32_t a) { return fmin(d[a].x, d[d[a].next].x); }

/* Restore the max-heap (by edge_lo) below root in e[0..m). */
static void sift(const node *d, uint32_t *e, size_t root, size_t m) {
    for (;;) {
        size_t c = 2 * root + 1;
        if (c >= m) return;
        if (c + 1 < m && edge_lo(d, e[c + 1]) > edge_lo(d, e[c])) c++;
        if (edge_lo(d, e[root]) >= edge_lo(d, e[c])) return;
        uint32_t t = e[root];
        e[root] = e[c];
        e[c] = t;
        root = c;
    }
}

/* Sort the edges e[0..m) (named by their first node) by smallest x:
 * heapsort, in place, O(m log m). */
static void sort_edges(const node *d, uint32_t *e, size_t m) {
    for (size_t r = m / 2; r-- > 0;) sift(d, e, r, m);
    for (size_t end = m; end-- > 1;) {
        uint32_t t = e[0];
        e[0] = e[end];
        e[end] = t;
        sift(d, e, 0, end);
    }
}

/* Check that the ring (of m vertices from node 0) is simple: no vertex
 * where the polygon goes straight back along itself, and no two edges
 * that are not neighbours meeting, found by sweeping the edges in order
 * of smallest x (e, of m entries, is scratch). O(m log m) plus the pairs
 * whose x ranges overlap, O(m^2) at worst. */
static int check_simple(const node *d, size_t m, uint32_t *e, char *why, size_t whylen) {
    uint32_t s = 0;
    for (size_t k = 0; k < m; k++, s = d[s].next) {
        uint32_t p = d[s].prev, q = d[s].next;
        if (orient_n(d, p, s, q) == 0 &&
            (d[s].x - d[p].x) * (d[q].x - d[s].x) + (d[s].y - d[p].y) * (d[q].y - d[s].y) < 0)
            return say(why, whylen, "edges %zu-%zu and %zu-%zu folding back on each other",
                       (size_t)p + 1, (size_t)s + 1, (size_t)s + 1, (size_t)q + 1);
        e[k] = s;
    }
    sort_edges(d, e, m);
    for (size_t i = 0; i < m; i++) {
        uint32_t a = e[i], a2 = d[a].next;
        double hx = fmax(d[a].x, d[a2].x);
        double ly = fmin(d[a].y, d[a2].y), hy = fmax(d[a].y, d[a2].y);
        for (size_t j = i + 1; j < m && edge_lo(d, e[j]) <= hx; j++) {
            uint32_t b = e[j], b2 = d[b].next;
            if (b == a2 || b2 == a) continue; /* neighbours meet at their vertex */
            if (fmax(d[b].y, d[b2].y) < ly || fmin(d[b].y, d[b2].y) > hy) continue;
            if (segments_meet(d, a, a2, b, b2)) {
                if (b < a) { /* name the edges in the polygon's order */
                    uint32_t t = a;
                    a = b, b = t;
                    a2 = d[a].next, b2 = d[b].next;
                }
                return say(why, whylen, "edges %zu-%zu and %zu-%zu crossing", (size_t)a + 1,
                           (size_t)a2 + 1, (size_t)b + 1, (size_t)b2 + 1);
            }
        }
    }
    return 0;
}

/* Ear clipping of the ring of m >= 3 vertices starting at node 0 into
 * tri; stores the count (m - 2). */
static int clip(node *d, uint32_t *list, size_t m, size_t (*tri)[3], size_t *ntri, char *why,
                size_t whylen) {
    size_t nlist = 0, out = 0;
    uint32_t c = 0;
    for (size_t k = 0; k < m; k++, c = d[c].next) {
        d[c].convex = turns(d, d[c].prev, c, d[c].next);
        if (!d[c].convex) {
            d[c].listed = true;
            list[nlist++] = c;
        }
    }
    for (size_t k = 0; k < m; k++, c = d[c].next) d[c].ear = is_ear(d, list, nlist, c);
    for (size_t left = m; left > 3; left--) {
        for (size_t steps = 0; !d[c].ear && steps < left; steps++) c = d[c].next;
        if (!d[c].ear) {
            /* Only rounding in nearly degenerate corners gets here (a
             * simple polygon always has an ear): clip the most convex
             * vertex, which still covers the polygon's area exactly. */
            double best = 0;
            uint32_t e = c, pick = UINT32_MAX;
            for (size_t k = 0; k < left; k++, e = d[e].next) {
                double o = orient_n(d, d[e].prev, e, d[e].next);
                if (o > best) {
                    best = o;
                    pick = e;
                }
            }
            if (pick == UINT32_MAX)
                return say(why, whylen, "no corner to cut (a nearly degenerate polygon)");
            c = pick;
        }
        uint32_t p = d[c].prev, q = d[c].next;
        tri[out][0] = p;
        tri[out][1] = c;
        tri[out][2] = q;
        out++;
        d[p].next = q;
        d[q].prev = p;
        d[c].gone = true;
        update(d, list, &nlist, p);
        update(d, list, &nlist, q);
        c = q;
        if (out % 16 == 0) { /* drop blockers clipped or turned convex */
            size_t keep = 0;
            for (size_t k = 0; k < nlist; k++)
                if (!d[list[k]].gone && !d[list[k]].convex) list[keep++] = list[k];
                else d[list[k]].listed = false;
            nlist = keep;
        }
    }
    tri[out][0] = d[c].prev;
    tri[out][1] = c;
    tri[out][2] = d[c].next;
    *ntri = out + 1;
    return 0;
}

/* The normal of the plane through the vertices when Newell's cancels:
 * that of the widest triangle of v[0], the vertex farthest from it and
 * the vertex farthest from the line through both. False when even that
 * is within min of nothing (all on a line). */
static bool plane_of(const double (*v)[3], size_t n, double min, double out[3]) {
    size_t far = 0;
    double best = 0;
    for (size_t t = 1; t < n; t++) {
        double e = 0;
        for (int d = 0; d < 3; d++) e += (v[t][d] - v[0][d]) * (v[t][d] - v[0][d]);
        if (e > best) best = e, far = t;
    }
    double a[3] = {v[far][0] - v[0][0], v[far][1] - v[0][1], v[far][2] - v[0][2]};
    best = 0;
    for (size_t t = 1; t < n; t++) {
        double b[3] = {v[t][0] - v[0][0], v[t][1] - v[0][1], v[t][2] - v[0][2]};
        double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
        double l = fmax(fabs(c[0]), fmax(fabs(c[1]), fabs(c[2])));
        if (l > best) {
            best = l;
            for (int d = 0; d < 3; d++) out[d] = c[d];
        }
    }
    return best > min;
}

/* Triangulate a polygon (see polygon.h). */
int scene_polygon_triangulate(const double (*v)[3], size_t n, size_t (*tri)[3], size_t *ntri,
                              void *scratch, char *why, size_t whylen) {
    *ntri = 0;
    if (why && whylen) why[0] = '\0';
    if (n < 3) return say(why, whylen, "%zu vertices (at least 3 make a polygon)", n);
    if (n == 3) {
        tri[0][0] = 0;
        tri[0][1] = 1;
        tri[0][2] = 2;
        *ntri = 1;
        return 0;
    }
    double nrm[3];
    scene_polygon_newell(v, n, nrm);
    double lo[3], hi[3], extent = 0;
    for (int d = 0; d < 3; d++) lo[d] = hi[d] = v[0][d];
    for (size_t t = 1; t < n; t++)
        for (int d = 0; d < 3; d++) {
            lo[d] = fmin(lo[d], v[t][d]);
            hi[d] = fmax(hi[d], v[t][d]);
        }
    for (int d = 0; d < 3; d++) extent += (hi[d] - lo[d]) * (hi[d] - lo[d]);
    if (!isfinite(extent)) return say(why, whylen, "a polygon too large to cut");
    /* No area: on a line, or crossing itself so that its lobes cancel (a
     * bow tie), which the crossing check below then names. */
    bool flat = !(fmax(fabs(nrm[0]), fmax(fabs(nrm[1]), fabs(nrm[2]))) > FLAT * extent);
    if (flat && !plane_of(v, n, FLAT * extent, nrm))
        return say(why, whylen, "a polygon with no area (all its vertices on one line)");
    int k = 0;
    for (int d = 1; d < 3; d++)
        if (fabs(nrm[d]) > fabs(nrm[k])) k = d;
    int i = (k + 1) % 3, j = (k + 2) % 3; /* (i, j, k) right-handed: area sign = nrm[k]'s */
    double flip = nrm[k] > 0 ? 1 : -1;
    if (!flat && is_convex(v, n, i, j, flip)) {
        for (size_t t = 1; t + 1 < n; t++) {
            tri[t - 1][0] = 0;
            tri[t - 1][1] = t;
            tri[t - 1][2] = t + 1;
        }
        *ntri = n - 2;
        return 0;
    }
    if (n > SCENE_POLYGON_MAX_CONCAVE) {
        if (flat) return say(why, whylen, "a polygon with no area");
        return say(why, whylen, "a polygon of %zu vertices that is not convex (at most %d are cut)",
                   n, SCENE_POLYGON_MAX_CONCAVE);
    }
    node stack_nodes[SCENE_POLYGON_STACK_VERTICES];
    uint32_t stack_list[SCENE_POLYGON_STACK_VERTICES];
    node *d = stack_nodes;
    uint32_t *list = stack_list;
    if (scratch) {
        d = scratch;
        list = (uint32_t *)(d + n);
    } else if (n > SCENE_POLYGON_STACK_VERTICES) {
        return say(why, whylen, "no scratch for a polygon of %zu vertices", n);
    }
    size_t m = make_ring(v, n, i, j, flip, d);
    if (m < 3) return say(why, whylen, "a polygon with no area (fewer than 3 distinct vertices)");
    if (check_simple(d, m, list, why, whylen)) return -1;
    if (flat) return say(why, whylen, "a polygon with no area");
    return clip(d, list, m, tri, ntri, why, whylen);
}
