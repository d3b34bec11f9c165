/* test_scenes_polygon.c: triangulating planar polygons (scenes/polygon.h)
 * and the NFF reader's `p` and `pp` records that use it.
 *
 * Each polygon is drawn in 2-D and placed in 3-D by a frame: two exact
 * frames (dyadic coefficients, so that collinear vertices stay exactly
 * collinear in the projection the triangulation works in; one projects on
 * the XY plane, one on YZ) and a generic one (irrational, skewed). None
 * of the planes is parallel to a coordinate plane. A triangulation is checked for its
 * count, its indices, its winding, its total area (the shoelace area of
 * the 2-D drawing times the frame's scale, to 1e-9 relative), each
 * triangle's centroid inside the polygon and no two triangles overlapping.
 * The SPD gears fixture (gears -s 2) is then read by the NFF reader and
 * every polygon of it checked against its own area.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes/nff.h"
#include "scenes/polygon.h"
#include "scenes/scene.h"

#define MAXV 512 /* vertices of the largest polygon drawn here */

typedef struct frame {
    double o[3], u[3], w[3]; /* p = o + x u + y w */
    const char *name;
} frame;

/* The three frames every polygon is placed in. */
static const frame frames[3] = {
    {{0.5, -0.25, 2}, {1, 0, 0.5}, {0, 1, 0.25}, "exact, projected on XY"},
    {{1, 2, -3}, {0.25, 1, 0}, {0.125, 0, 1}, "exact, projected on YZ"},
    {{0.3, -1.7, 2.2},
     {0.8571428571428571, 0.2857142857142857, -0.4285714285714286},
     {-0.1212678125181665, 0.8896040727637358, 0.4401618496291068},
     "generic"},
};

/* A 2-D drawing placed in 3-D. */
typedef struct poly {
    size_t n;
    double xy[MAXV][2];
    double v[MAXV][3];
} poly;

/* Place the drawing xy (n vertices, reversed when reverse) in frame f. */
static void place(poly *p, const double (*xy)[2], size_t n, const frame *f, bool reverse) {
    cr_assert(n <= MAXV);
    p->n = n;
    for (size_t i = 0; i < n; i++) {
        const double *q = xy[reverse ? n - 1 - i : i];
        p->xy[i][0] = q[0];
        p->xy[i][1] = q[1];
        for (int d = 0; d < 3; d++) p->v[i][d] = f->o[d] + q[0] * f->u[d] + q[1] * f->w[d];
    }
}

/* Twice the signed shoelace area of the 2-D drawing. */
static double shoelace2(const poly *p) {
    double a = 0;
    for (size_t i = 0; i < p->n; i++) {
        const double *s = p->xy[i], *t = p->xy[(i + 1) % p->n];
        a += s[0] * t[1] - t[0] * s[1];
    }
    return a;
}

/* Length of the cross product of a and b. */
static double cross_len(const double a[3], const double b[3]) {
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
}

/* Twice the signed area of 2-D triangle a b c. */
static double orient2(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Whether 2-D point q is inside the drawing (crossing number). */
static bool inside(const poly *p, const double q[2]) {
    bool in = false;
    for (size_t i = 0, j = p->n - 1; i < p->n; j = i++) {
        const double *a = p->xy[i], *b = p->xy[j];
        if ((a[1] > q[1]) != (b[1] > q[1]) &&
            q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])
            in = !in;
    }
    return in;
}

/* Whether the interiors of 2-D triangles s and t overlap by more than
 * eps (separating axes: the six edge normals). */
static bool overlap(const double *s[3], const double *t[3], double eps) {
    const double **tri[2] = {s, t};
    for (int w = 0; w < 2; w++)
        for (int e = 0; e < 3; e++) {
            const double *a = tri[w][e], *b = tri[w][(e + 1) % 3];
            double nx = a[1] - b[1], ny = b[0] - a[0];
            double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
            for (int k = 0; k < 2; k++)
                for (int m = 0; m < 3; m++) {
                    double d = nx * tri[k][m][0] + ny * tri[k][m][1];
                    lo[k] = fmin(lo[k], d);
                    hi[k] = fmax(hi[k], d);
                }
            double len = sqrt(nx * nx + ny * ny);
            if (len == 0) continue;
            if (hi[0] <= lo[1] + eps * len || hi[1] <= lo[0] + eps * len) return false;
        }
    return true;
}

/* Triangulate p, which must succeed with want triangles, and check that
 * they cover it exactly (see the file comment). */
static void check_cover(const poly *p, const frame *f, size_t want, const char *what) {
    size_t tri[MAXV][3], nt = 0;
    char why[128] = "";
    static unsigned char scratch[MAXV * 64];
    cr_assert(scene_polygon_scratch_bytes(p->n) <= sizeof scratch);
    int rc = scene_polygon_triangulate((const double(*)[3])p->v, p->n, tri, &nt,
                                       p->n > SCENE_POLYGON_STACK_VERTICES ? scratch : NULL, why,
                                       sizeof why);
    cr_assert_eq(rc, 0, "%s (%s): refused: %s", what, f->name, why);
    cr_assert_eq(nt, want, "%s (%s): %zu triangles, expected %zu", what, f->name, nt, want);
    double a2 = shoelace2(p), sign = a2 > 0 ? 1 : -1;
    double want_area = fabs(a2) / 2 * cross_len(f->u, f->w), sum = 0;
    for (size_t t = 0; t < nt; t++) {
        for (int k = 0; k < 3; k++)
            cr_assert(tri[t][k] < p->n, "%s (%s): triangle %zu uses vertex %zu of %zu", what,
                      f->name, t, tri[t][k], p->n);
        const double *a = p->xy[tri[t][0]], *b = p->xy[tri[t][1]], *c = p->xy[tri[t][2]];
        double o = orient2(a, b, c);
        cr_assert(o * sign > 0, "%s (%s): triangle %zu (%zu %zu %zu) not wound as the polygon",
                  what, f->name, t, tri[t][0], tri[t][1], tri[t][2]);
        double e1[3], e2[3];
        for (int d = 0; d < 3; d++) {
            e1[d] = p->v[tri[t][1]][d] - p->v[tri[t][0]][d];
            e2[d] = p->v[tri[t][2]][d] - p->v[tri[t][0]][d];
        }
        sum += cross_len(e1, e2) / 2;
        if (fabs(o) < 1e-9 * fabs(a2)) continue; /* a sliver's centroid is on the edge */
        double g[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
        cr_assert(inside(p, g), "%s (%s): triangle %zu's centroid (%g, %g) is outside", what,
                  f->name, t, g[0], g[1]);
    }
    cr_assert(fabs(sum - want_area) <= 1e-9 * want_area,
              "%s (%s): triangles cover %.12g, not %.12g", what, f->name, sum, want_area);
    double scale = sqrt(fabs(a2));
    for (size_t s = 0; s < nt; s++)
        for (size_t t = s + 1; t < nt; t++) {
            const double *ts[3] = {p->xy[tri[s][0]], p->xy[tri[s][1]], p->xy[tri[s][2]]};
            const double *tt[3] = {p->xy[tri[t][0]], p->xy[tri[t][1]], p->xy[tri[t][2]]};
            cr_assert(!overlap(ts, tt, 1e-12 * scale), "%s (%s): triangles %zu and %zu overlap",
                      what, f->name, s, t);
        }
}

/* Check the drawing in every frame and both windings. */
static void check_all(const double (*xy)[2], size_t n, size_t want, const char *what) {
    poly p;
    for (int f = 0; f < 3; f++)
        for (int r = 0; r < 2; r++) {
            place(&p, xy, n, &frames[f], r);
            check_cover(&p, &frames[f], want, what);
        }
}

/* Triangulate p expecting exactly the fan (0, i, i+1). */
static void check_fan(const poly *p, const char *what) {
    size_t tri[MAXV][3], nt = 0;
    char why[128] = "";
    cr_assert_eq(
        scene_polygon_triangulate((const double(*)[3])p->v, p->n, tri, &nt, NULL, why, sizeof why),
        0, "%s: %s", what, why);
    cr_assert_eq(nt, p->n - 2, "%s", what);
    for (size_t t = 0; t < nt; t++)
        cr_assert(tri[t][0] == 0 && tri[t][1] == t + 1 && tri[t][2] == t + 2,
                  "%s: triangle %zu is (%zu %zu %zu), not the fan's", what, t, tri[t][0], tri[t][1],
                  tri[t][2]);
}

/* Triangulate p expecting a refusal whose reason contains `reason`. */
static void check_refused(const poly *p, const char *reason, const char *what) {
    size_t tri[MAXV][3], nt = 99;
    char why[128] = "";
    cr_assert_eq(
        scene_polygon_triangulate((const double(*)[3])p->v, p->n, tri, &nt, NULL, why, sizeof why),
        -1, "%s: accepted", what);
    cr_assert_eq(nt, 0, "%s", what);
    cr_assert(strstr(why, reason), "%s: reason '%s' lacks '%s'", what, why, reason);
}

Test(polygon, convex_polygons_give_the_fan) {
    static const double square[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    static const double collinear[6][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 3}, {0, 2}};
    static const double repeated[6][2] = {{0, 0}, {0, 0}, {2, 0}, {2, 2}, {2, 2}, {0, 2}};
    static const double closed[5][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}};
    static const double first_on_edge[5][2] = {{1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}};
    double hexagon[6][2], circle[300][2];
    for (int i = 0; i < 6; i++) {
        hexagon[i][0] = cos(i * M_PI / 3);
        hexagon[i][1] = sin(i * M_PI / 3);
    }
    for (int i = 0; i < 300; i++) { /* past the stack buffer: still the fan, no scratch */
        circle[i][0] = 3 * cos(i * 2 * M_PI / 300);
        circle[i][1] = 3 * sin(i * 2 * M_PI / 300);
    }
    struct {
        const double (*xy)[2];
        size_t n;
        const char *what;
    } cases[] = {
        {square, 4, "square"},
        {hexagon, 6, "hexagon"},
        {collinear, 6, "with collinear vertices"},
        {repeated, 6, "with repeated vertices"},
        {closed, 5, "closed (last = first)"},
        {first_on_edge, 5, "first vertex on an edge"},
        {circle, 300, "300-gon"},
    };
    poly p;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int f = 0; f < 3; f++)
            for (int r = 0; r < 2; r++) {
                place(&p, cases[c].xy, cases[c].n, &frames[f], r);
                check_fan(&p, cases[c].what);
            }
    /* A triangle is itself, even with no area (as scenes have had it). */
    static const double flat[3][2] = {{0, 0}, {1, 0}, {2, 0}};
    place(&p, flat, 3, &frames[2], false);
    check_fan(&p, "a degenerate triangle");
}

Test(polygon, an_l_shape) {
    static const double l[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    check_all(l, 6, 4, "L");
    /* The reflex vertex first, as a fan from it would still cover; and
     * from the vertex after it, where a fan spills outside. */
    static const double l3[6][2] = {{1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}, {2, 1}};
    check_all(l3, 6, 4, "L from its reflex corner");
    static const double l4[6][2] = {{1, 2}, {0, 2}, {0, 0}, {2, 0}, {2, 1}, {1, 1}};
    check_all(l4, 6, 4, "L after its reflex corner");
}

Test(polygon, a_comb) {
    double xy[MAXV][2];
    for (int teeth = 1; teeth <= 40; teeth += 13) {
        size_t n = 0;
        xy[n][0] = 0, xy[n++][1] = 0;
        xy[n][0] = 2 * teeth - 1, xy[n++][1] = 0;
        for (int t = teeth - 1; t >= 0; t--) {
            xy[n][0] = 2 * t + 1, xy[n++][1] = 3;
            xy[n][0] = 2 * t, xy[n++][1] = 3;
            if (t > 0) {
                xy[n][0] = 2 * t, xy[n++][1] = 1;
                xy[n][0] = 2 * t - 1, xy[n++][1] = 1;
            }
        }
        check_all((const double(*)[2])xy, n, n - 2, "comb");
    }
}

Test(polygon, a_star) {
    double xy[MAXV][2];
    for (int points = 3; points <= 200; points = points * 3 + 1) {
        size_t n = 2 * (size_t)points;
        for (size_t i = 0; i < n; i++) {
            double r = i % 2 ? 0.4 : 1, a = M_PI * (double)i / (double)points;
            xy[i][0] = r * cos(a);
            xy[i][1] = r * sin(a);
        }
        check_all((const double(*)[2])xy, n, n - 2, "star");
    }
}

/* A band 0.15 wide wound 1.5 times (3 pi, 0.3 per radian between turns),
 * k points on each side, into xy; its vertex count. */
static size_t spiral(double (*xy)[2], size_t k) {
    size_t n = 0;
    for (size_t i = 0; i < k; i++) {
        double a = 3 * M_PI * (double)i / (double)(k - 1), r = 1 + 0.3 * a;
        xy[n][0] = r * cos(a), xy[n++][1] = r * sin(a);
    }
    for (size_t i = k; i-- > 0;) {
        double a = 3 * M_PI * (double)i / (double)(k - 1), r = 0.85 + 0.3 * a;
        xy[n][0] = r * cos(a), xy[n++][1] = r * sin(a);
    }
    return n;
}

Test(polygon, a_spiral) {
    double xy[MAXV][2];
    size_t n = spiral(xy, 120); /* 240 vertices */
    check_all((const double(*)[2])xy, n, n - 2, "spiral");
    n = spiral(xy, 200); /* 400: past the stack buffer, scratch given */
    check_all((const double(*)[2])xy, n, n - 2, "spiral of 400");
}

Test(polygon, collinear_and_repeated_vertices) {
    /* An L with a vertex in the middle of every edge. */
    static const double mid[12][2] = {{0, 0}, {1, 0},   {2, 0}, {2, 0.5}, {2, 1}, {1.5, 1},
                                      {1, 1}, {1, 1.5}, {1, 2}, {0.5, 2}, {0, 2}, {0, 1}};
    check_all(mid, 12, 10, "L with collinear vertices");
    /* A U whose inner floor is a run of collinear vertices. */
    static const double u[12][2] = {{0, 0}, {1, 0},   {2, 0},    {3, 0}, {3, 3}, {2, 3},
                                    {2, 1}, {1.5, 1}, {1.25, 1}, {1, 1}, {1, 3}, {0, 3}};
    check_all(u, 12, 10, "U with a collinear floor");
    /* Repeated consecutive vertices, one repeating the first at the end:
     * dropped, so 9 - 3 vertices give 4 triangles. */
    static const double rep[9][2] = {{0, 0}, {2, 0}, {2, 0}, {2, 1}, {1, 1},
                                     {1, 1}, {1, 2}, {0, 2}, {0, 0}};
    check_all(rep, 9, 4, "L with repeated vertices");
    /* Both at once: collinear runs with repeats in them, a repeat of the
     * reflex corner. */
    static const double both[11][2] = {{0, 0}, {1, 0}, {1, 0},   {2, 0}, {2, 1}, {1, 1},
                                       {1, 1}, {1, 1}, {1, 1.5}, {1, 2}, {0, 2}};
    check_all(both, 11, 6, "L with collinear and repeated vertices");
}

Test(polygon, self_intersecting_polygons_are_refused) {
    static const double bowtie[4][2] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
    double pentagram[5][2];
    for (int i = 0; i < 5; i++) {
        double a = M_PI / 2 + 4 * M_PI * i / 5;
        pentagram[i][0] = cos(a);
        pentagram[i][1] = sin(a);
    }
    /* A vertex on a non-adjacent edge (touching is not simple either). */
    static const double touch[5][2] = {{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}};
    /* Two edges going back along each other (which also puts the end of
     * one on a third: either is named, whichever is met first). */
    static const double fold[5][2] = {{0, 0}, {2, 0}, {2, 2}, {2, 1}, {0, 2}};
    static const double line[4][2] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
    static const double dot[4][2] = {{1, 1}, {1, 1}, {1, 1}, {1, 1}};
    poly p;
    for (int f = 0; f < 3; f++)
        for (int r = 0; r < 2; r++) {
            place(&p, bowtie, 4, &frames[f], r);
            check_refused(&p, "crossing", "bow tie");
            place(&p, pentagram, 5, &frames[f], r);
            check_refused(&p, "crossing", "pentagram");
            place(&p, line, 4, &frames[f], r);
            check_refused(&p, "no area", "all on a line");
            place(&p, dot, 4, &frames[f], r);
            check_refused(&p, "no area", "all one point");
        }
    /* Touching and folding are exact-arithmetic notions: in the rotated
     * frame rounding moves the touching vertex off the edge or bends the
     * fold, so they are checked in the exact frames only. */
    for (int f = 0; f < 2; f++)
        for (int r = 0; r < 2; r++) {
            place(&p, touch, 5, &frames[f], r);
            check_refused(&p, "crossing", "touching itself");
            place(&p, fold, 5, &frames[f], r);
            check_refused(&p, "edges", "folded edges"); /* folding, or touching */
        }
    /* The bow tie's reason names its crossing edges, numbered from 1. */
    size_t tri[4][3], nt;
    char why[128];
    place(&p, bowtie, 4, &frames[0], false);
    scene_polygon_triangulate((const double(*)[3])p.v, 4, tri, &nt, NULL, why, sizeof why);
    cr_assert_str_eq(why, "edges 1-2 and 3-4 crossing");
}

Test(polygon, large_concave_polygons_need_scratch_and_a_bound) {
    double xy[MAXV][2];
    size_t n = 2 * 200;
    for (size_t i = 0; i < n; i++) {
        double r = i % 2 ? 0.4 : 1, a = M_PI * (double)i / 200.0;
        xy[i][0] = r * cos(a);
        xy[i][1] = r * sin(a);
    }
    poly p;
    place(&p, (const double(*)[2])xy, n, &frames[0], false);
    check_refused(&p, "no scratch", "400-vertex star without scratch");
    /* Past SCENE_POLYGON_MAX_CONCAVE a concave polygon is refused before
     * any quadratic work; a convex one is still the fan. */
    size_t big = SCENE_POLYGON_MAX_CONCAVE + 2;
    double(*v)[3] = malloc(big * sizeof *v);
    size_t(*tri)[3] = malloc(big * sizeof *tri);
    cr_assert(v && tri);
    for (size_t i = 0; i < big; i++) {
        double r = i == 5 ? 0.5 : 1, a = 2 * M_PI * (double)i / (double)big;
        v[i][0] = r * cos(a), v[i][1] = r * sin(a), v[i][2] = 0.25 * v[i][0];
    }
    size_t nt;
    char why[128] = "";
    cr_assert_eq(
        scene_polygon_triangulate((const double(*)[3])v, big, tri, &nt, NULL, why, sizeof why), -1);
    cr_assert(strstr(why, "not convex"), "%s", why);
    v[5][0] = cos(2 * M_PI * 5 / (double)big), v[5][1] = sin(2 * M_PI * 5 / (double)big);
    v[5][2] = 0.25 * v[5][0];
    cr_assert_eq(
        scene_polygon_triangulate((const double(*)[3])v, big, tri, &nt, NULL, why, sizeof why), 0,
        "%s", why);
    cr_assert_eq(nt, big - 2);
    free(v);
    free(tri);
}

/* A polygon of the gears fixture, as the file gives it. */
typedef struct file_poly {
    size_t n, line;
    double (*v)[3];
} file_poly;

/* Parse every `p` record of the NFF file at path (the test's own parser,
 * independent of the reader), vertices rounded to float as the reader
 * stores them. Returns the count; *out is malloc'ed. */
static size_t parse_polygons(const char *path, file_poly **out) {
    FILE *f = fopen(path, "r");
    cr_assert_not_null(f, "%s", path);
    size_t cap = 64, np = 0, line = 0;
    file_poly *ps = malloc(cap * sizeof *ps);
    char buf[512];
    while (fgets(buf, sizeof buf, f)) {
        line++;
        size_t n;
        if (sscanf(buf, "p %zu", &n) != 1 || buf[0] != 'p' || buf[1] != ' ') continue;
        if (np == cap) ps = realloc(ps, (cap *= 2) * sizeof *ps);
        ps[np].n = n;
        ps[np].line = line;
        ps[np].v = malloc(n * sizeof *ps[np].v);
        for (size_t i = 0; i < n; i++) {
            cr_assert_not_null(fgets(buf, sizeof buf, f));
            line++;
            double x[3];
            cr_assert_eq(sscanf(buf, "%lf %lf %lf", &x[0], &x[1], &x[2]), 3);
            /* The reader keeps positions as floats: the polygon's own area
             * is that of its vertices rounded so (a thin side quad's
             * differs by 1e-6 from the file's). Through a volatile: GCC
             * 12.2's -O2 SLP vectorizer drops the (double)(float) round
             * trip on two of the three lanes otherwise. */
            volatile float rounded[3];
            for (int d = 0; d < 3; d++) rounded[d] = (float)x[d];
            for (int d = 0; d < 3; d++) ps[np].v[i][d] = rounded[d];
        }
        np++;
    }
    fclose(f);
    *out = ps;
    return np;
}

Test(polygon, gears_fixture_is_covered_exactly) {
    const char *path = "tests/fixtures/gears-s2.nff";
    file_poly *ps;
    size_t np = parse_polygons(path, &ps);
    cr_assert_eq(np, 1169);
    scene s;
    char err[256] = "";
    cr_assert_eq(scene_nff_read_file(path, false, &s, err, sizeof err), 0, "%s", err);
    size_t t = 0, concave = 0;
    double fan_area = 0, face_area = 0;
    for (size_t k = 0; k < np; k++) {
        const file_poly *p = &ps[k];
        double nrm[3];
        scene_polygon_newell((const double(*)[3])p->v, p->n, nrm);
        double nl = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]), area = nl / 2;
        /* SPD writes no repeated vertex here, so each gives n - 2. */
        for (size_t i = 0; i < p->n; i++)
            cr_assert(memcmp(p->v[i], p->v[(i + 1) % p->n], sizeof p->v[i]),
                      "line %zu: a repeated vertex", p->line);
        cr_assert_leq(t + p->n - 2, s.ntris);
        int ax = fabs(nrm[0]) > fabs(nrm[1]) ? (fabs(nrm[0]) > fabs(nrm[2]) ? 0 : 2)
                                             : (fabs(nrm[1]) > fabs(nrm[2]) ? 1 : 2);
        int i0 = (ax + 1) % 3, j0 = (ax + 2) % 3;
        double sum = 0;
        for (size_t m = 0; m < p->n - 2; m++, t++) {
            const scene_tri *tr = &s.tris[t];
            double e1[3], e2[3], c[3];
            for (int d = 0; d < 3; d++) {
                e1[d] = (double)tr->p[1][d] - tr->p[0][d];
                e2[d] = (double)tr->p[2][d] - tr->p[0][d];
            }
            c[0] = e1[1] * e2[2] - e1[2] * e2[1];
            c[1] = e1[2] * e2[0] - e1[0] * e2[2];
            c[2] = e1[0] * e2[1] - e1[1] * e2[0];
            cr_assert(c[0] * nrm[0] + c[1] * nrm[1] + c[2] * nrm[2] > 0,
                      "line %zu: triangle %zu not wound as the polygon", p->line, m);
            sum += sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / 2;
            /* Its corners are the polygon's own vertices. */
            for (int q = 0; q < 3; q++) {
                bool found = false;
                for (size_t i = 0; i < p->n && !found; i++)
                    found = tr->p[q][0] == (float)p->v[i][0] && tr->p[q][1] == (float)p->v[i][1] &&
                            tr->p[q][2] == (float)p->v[i][2];
                cr_assert(found, "line %zu: triangle %zu corner %d is not a vertex", p->line, m, q);
            }
            /* Its centroid is inside the polygon (crossing number in the
             * projection the normal picks). */
            double g[2] = {0, 0};
            for (int q = 0; q < 3; q++) {
                g[0] += tr->p[q][i0] / 3.0;
                g[1] += tr->p[q][j0] / 3.0;
            }
            bool in = false;
            for (size_t i = 0, j = p->n - 1; i < p->n; j = i++) {
                double ax0 = p->v[i][i0], ay0 = p->v[i][j0], bx = p->v[j][i0], by = p->v[j][j0];
                if ((ay0 > g[1]) != (by > g[1]) &&
                    g[0] < (bx - ax0) * (g[1] - ay0) / (by - ay0) + ax0)
                    in = !in;
            }
            cr_assert(in, "line %zu: triangle %zu's centroid is outside", p->line, m);
        }
        cr_assert(fabs(sum - area) <= 1e-6 * area,
                  "line %zu (p %zu): triangles cover %.9g, the polygon %.9g", p->line, p->n, sum,
                  area);
        if (p->n == 144) {
            concave++;
            face_area += area;
            for (size_t i = 1; i + 1 < p->n; i++) {
                double e1[3], e2[3];
                for (int d = 0; d < 3; d++) {
                    e1[d] = p->v[i][d] - p->v[0][d];
                    e2[d] = p->v[i + 1][d] - p->v[0][d];
                }
                fan_area += cross_len(e1, e2) / 2;
            }
        }
    }
    cr_assert_eq(t, s.ntris, "%zu triangles read, the polygons make %zu", s.ntris, t);
    cr_assert_eq(s.ntris, 16 * 142 + 1153 * 2);
    /* What the fan from the first vertex used to give: 1.17 for 0.74. */
    cr_assert_eq(concave, 16);
    cr_assert(fan_area / face_area > 1.5, "fan %g, faces %g", fan_area, face_area);
    scene_free(&s);
    for (size_t k = 0; k < np; k++) free(ps[k].v);
    free(ps);
}

/* A valid view and material: 8 lines, so bodies start on line 9. */
#define HEAD                                                                                       \
    "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 48\n"                    \
    "f 1 0.5 0 0.7 0.3 20 0 1\n"

/* Read NFF text from memory, returning the reader's result. */
static int read_text(const char *text, scene *s, char *err, size_t errlen) {
    return scene_nff_read_mem("poly.nff", text, strlen(text), false, s, err, errlen);
}

Test(polygon, reader_refuses_a_bow_tie_at_its_line) {
    scene s;
    char err[256] = "";
    cr_assert_eq(read_text(HEAD "p 3\n0 0 0\n1 0 0\n0 1 0\n\n# a bow tie\n"
                                "p 4\n0 0 0\n1 1 0\n1 0 0\n0 1 0\n",
                           &s, err, sizeof err),
                 -1);
    cr_assert_str_eq(err, "poly.nff:15: expected a simple polygon with an area after 'p 4', found "
                          "edges 1-2 and 3-4 crossing");
    cr_assert_eq(s.ntris, 0);
    cr_assert_null(s.tris);
    cr_assert_eq(read_text(HEAD "pp 4\n0 0 0 0 0 1\n1 1 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n", &s,
                           err, sizeof err),
                 -1);
    cr_assert(!strncmp(err, "poly.nff:9: expected a simple polygon", 37), "%s", err);
    cr_assert_eq(read_text(HEAD "p 4\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n", &s, err, sizeof err), -1);
    cr_assert(strstr(err, "poly.nff:9: ") == err && strstr(err, "no area"), "%s", err);
}

Test(polygon, reader_cuts_concave_p_and_pp) {
    /* An L as p (flat normal) and as pp (each vertex its own normal),
     * then a triangle: 4 + 4 + 1 triangles, materials stamped. */
    scene s;
    char err[256] = "";
    cr_assert_eq(read_text(HEAD "p 6\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n"
                                "f 0 1 0 1 0 1 0 1\n"
                                "pp 6\n0 0 1 1 0 0\n2 0 1 0 1 0\n2 1 1 0 0 1\n"
                                "1 1 1 -1 0 0\n1 2 1 0 -1 0\n0 2 1 0 0 -1\n"
                                "p 3\n0 0 2\n1 0 2\n0 1 2\n",
                           &s, err, sizeof err),
                 0, "%s", err);
    cr_assert_eq(s.ntris, 9);
    cr_assert_eq(s.nobject_tris, 9);
    static const float pos[6][3] = {{0, 0, 1}, {2, 0, 1}, {2, 1, 1},
                                    {1, 1, 1}, {1, 2, 1}, {0, 2, 1}};
    static const float nrm[6][3] = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1},
                                    {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    double area[2] = {0, 0};
    for (size_t t = 0; t < 8; t++) {
        const scene_tri *tr = &s.tris[t];
        cr_assert_eq(tr->material, t < 4 ? 0 : 1);
        double o = ((double)tr->p[1][0] - tr->p[0][0]) * ((double)tr->p[2][1] - tr->p[0][1]) -
                   ((double)tr->p[1][1] - tr->p[0][1]) * ((double)tr->p[2][0] - tr->p[0][0]);
        cr_assert(o > 0, "triangle %zu not counter-clockwise", t);
        area[t / 4] += o / 2;
        for (int k = 0; k < 3; k++) {
            if (t < 4) {
                cr_assert_float_eq(tr->n[k][2], 1, 0);
                continue;
            }
            size_t i = 0;
            while (i < 6 && memcmp(tr->p[k], pos[i], sizeof pos[i])) i++;
            cr_assert(i < 6, "triangle %zu corner %d is not a vertex", t, k);
            cr_assert(!memcmp(tr->n[k], nrm[i], sizeof nrm[i]),
                      "triangle %zu corner %d: not vertex %zu's normal", t, k, i);
        }
    }
    cr_assert_float_eq(area[0], 3, 1e-12);
    cr_assert_float_eq(area[1], 3, 1e-12);
    cr_assert_eq(s.tris[8].material, 1);
    scene_free(&s);
}

/* NFF text of HEAD and one `p n` star (alternate radii 1 and inner) or
 * circle (inner = 1) of n vertices; malloc'ed. */
static char *star_text(size_t n, double inner) {
    size_t cap = 256 + n * 64, len;
    char *t = malloc(cap);
    cr_assert_not_null(t);
    len = (size_t)snprintf(t, cap, HEAD "p %zu\n", n);
    for (size_t i = 0; i < n; i++) {
        double r = i % 2 ? inner : 1, a = 2 * M_PI * (double)i / (double)n;
        len += (size_t)snprintf(t + len, cap - len, "%.17g %.17g %.17g\n", r * cos(a), r * sin(a),
                                0.5 * r * cos(a));
    }
    return t;
}

Test(polygon, reader_takes_large_polygons_within_the_bound) {
    scene s;
    char err[256] = "";
    /* 300 vertices, concave: past the builder's stack buffer. */
    char *t = star_text(300, 0.6);
    cr_assert_eq(read_text(t, &s, err, sizeof err), 0, "%s", err);
    cr_assert_eq(s.ntris, 298);
    double area = 0;
    for (size_t i = 0; i < s.ntris; i++) {
        const scene_tri *tr = &s.tris[i];
        double o = ((double)tr->p[1][0] - tr->p[0][0]) * ((double)tr->p[2][1] - tr->p[0][1]) -
                   ((double)tr->p[1][1] - tr->p[0][1]) * ((double)tr->p[2][0] - tr->p[0][0]);
        cr_assert(o > 0, "triangle %zu", i);
        area += o / 2;
    }
    /* Its area seen along Z: 300 triangles from the centre, sides 1 and
     * 0.6 at 2 pi / 300. */
    double want = 300 * 0.5 * 0.6 * sin(2 * M_PI / 300);
    cr_assert(fabs(area - want) < 1e-5 * want, "%.9g vs %.9g", area, want);
    scene_free(&s);
    free(t);
    /* Past SCENE_POLYGON_MAX_CONCAVE: a concave one is refused at its
     * line, a convex one is still its fan. */
    t = star_text(SCENE_POLYGON_MAX_CONCAVE + 2, 0.6);
    cr_assert_eq(read_text(t, &s, err, sizeof err), -1);
    cr_assert(strstr(err, "poly.nff:9: expected a simple polygon") == err &&
                  strstr(err, "not convex"),
              "%s", err);
    free(t);
    t = star_text(SCENE_POLYGON_MAX_CONCAVE + 2, 1);
    cr_assert_eq(read_text(t, &s, err, sizeof err), 0, "%s", err);
    cr_assert_eq(s.ntris, SCENE_POLYGON_MAX_CONCAVE);
    for (size_t i = 0; i < s.ntris; i++)
        cr_assert(!memcmp(s.tris[i].p[0], s.tris[0].p[0], sizeof s.tris[0].p[0]), "fan");
    scene_free(&s);
    free(t);
}
