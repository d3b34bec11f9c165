/* nff_read.c: the NFF reader (SPD dialect), strict and line-oriented.
 *
 * The file is read whole, checked for binary bytes, then consumed a line
 * at a time: a directive and its fields on one line, the vertices of a
 * polygon, the two ends of a cone and the six parts of the view on the
 * lines that follow. Blank lines and # comments may appear anywhere.
 * Every problem stops the read with "FILE:LINE: what was expected" and
 * frees what was built.
 */
#include "scenes/nff.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/infile.h"
#include "scenes/scene_build.h"
#include "scenes/tess.h"

#define MAX_TOKENS 16 /* more than any directive takes; extras are counted */

typedef struct reader {
    const char *name; /* file name for messages */
    char *buf;        /* NUL-terminated private copy, cut in place */
    char *next;       /* start of the next unread line */
    char *end;
    size_t line, nlines; /* current line (1-based), lines in the file */
    char *tok[MAX_TOKENS];
    int ntok; /* tokens on the current line (may exceed MAX_TOKENS) */
    scene_builder b;
    bool have_view, have_material;
    size_t first_object_line; /* 0 until an object is read */
    double (*poly)[3];        /* scratch polygon */
    double (*polyn)[3];
    size_t poly_cap;
    scene_sphere_template *sphere; /* made on the first sphere */
    char *err;
    size_t errlen;
} reader;

/* Format "NAME:LINE: message" into the error buffer; returns -1. */
static int fail(reader *r, size_t line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(reader *r, size_t line, const char *fmt, ...) {
    if (!r->err || r->errlen == 0) return -1;
    int n = snprintf(r->err, r->errlen, "%s:%zu: ", r->name, line ? line : 1);
    if (n >= 0 && (size_t)n < r->errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(r->err + n, r->errlen - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* A token shortened for messages (points into a static buffer). */
static const char *shown(const char *tok) {
    static _Thread_local char out[40];
    size_t n = strlen(tok);
    if (n < sizeof out) return tok;
    memcpy(out, tok, sizeof out - 4);
    memcpy(out + sizeof out - 4, "...", 4);
    return out;
}

/* Cut the next line out of the buffer, drop its comment and split it
 * into whitespace-separated tokens. Returns false at the end of file. */
static bool read_line(reader *r) {
    if (r->next >= r->end) return false;
    char *s = r->next, *nl = memchr(s, '\n', (size_t)(r->end - s));
    char *stop = nl ? nl : r->end;
    r->next = nl ? nl + 1 : r->end;
    *stop = '\0';
    r->line++;
    char *hash = strchr(s, '#');
    if (hash) *hash = '\0';
    r->ntok = 0;
    for (char *p = s;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f') p++;
        if (!*p) break;
        if (r->ntok < MAX_TOKENS) r->tok[r->ntok] = p;
        r->ntok++;
        while (*p && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f')) p++;
        if (*p) *p++ = '\0';
    }
    return true;
}

/* Advance to the next line that has tokens; false at the end of file. */
static bool next_significant(reader *r) {
    while (read_line(r))
        if (r->ntok > 0) return true;
    return false;
}

/* Parse token tok as a finite number of magnitude at most
 * SCENE_NFF_MAX_ABS into *out. Returns 0 or -1 with a message. */
static int parse_number(reader *r, const char *tok, double *out) {
    char *endp;
    errno = 0;
    double v = strtod(tok, &endp);
    if (endp == tok || *endp != '\0')
        return fail(r, r->line, "expected a number, found '%s'", shown(tok));
    if (!isfinite(v) || fabs(v) > SCENE_NFF_MAX_ABS)
        return fail(r, r->line, "expected a finite number of magnitude at most %g, found '%s'",
                    SCENE_NFF_MAX_ABS, shown(tok));
    *out = v;
    return 0;
}

/* The current line holds exactly `want` numbers after `skip` leading
 * tokens (want2 > 0 allows a second count). what names the fields for
 * the message. Parses them into v. */
static int numbers(reader *r, int skip, int want, int want2, const char *what, double *v) {
    int got = r->ntok - skip;
    if (got != want && !(want2 > 0 && got == want2)) {
        if (want2 > 0)
            return fail(r, r->line, "expected %d or %d numbers (%s), found %d", want, want2, what,
                        got);
        return fail(r, r->line, "expected %d number%s (%s), found %d", want, want == 1 ? "" : "s",
                    what, got);
    }
    for (int i = 0; i < got; i++)
        if (parse_number(r, r->tok[skip + i], &v[i])) return -1;
    return 0;
}

/* Parse tok as a whole number into *out; -1 with a message naming what. */
static int parse_int(reader *r, const char *tok, const char *what, long *out) {
    char *endp;
    errno = 0;
    long v = strtol(tok, &endp, 10);
    if (endp == tok || *endp != '\0')
        return fail(r, r->line, "expected a whole number for %s, found '%s'", what, shown(tok));
    if (errno == ERANGE)
        return fail(r, r->line, "expected %s of a size the reader takes, found '%s'", what,
                    shown(tok));
    *out = v;
    return 0;
}

/* Store three numbers as a float vector. */
static void to_float3(const double *v, float out[3]) {
    for (int d = 0; d < 3; d++) out[d] = (float)v[d];
}

/* The view block after `v`: the six parts in NFF's order. */
static int read_view(reader *r) {
    size_t vline = r->line;
    if (r->ntok != 1)
        return fail(r, r->line, "expected 'v' alone on its line, found %d more fields",
                    r->ntok - 1);
    if (r->have_view) return fail(r, r->line, "expected a single view, found a second 'v'");
    if (r->first_object_line)
        return fail(r, r->line, "expected the view 'v' before the first object (line %zu)",
                    r->first_object_line);
    static const struct {
        const char *key;
        int n;
        const char *what;
    } parts[6] = {
        {"from", 3, "from x y z"},
        {"at", 3, "at x y z"},
        {"up", 3, "up x y z"},
        {"angle", 1, "angle degrees"},
        {"hither", 1, "hither distance"},
        {"resolution", 2, "resolution width height"},
    };
    scene_view *view = &r->b.s->view;
    size_t at_line = 0, up_line = 0;
    double v[3];
    for (int i = 0; i < 6; i++) {
        if (!next_significant(r))
            return fail(r, vline, "expected '%s' in the view, found the end of the file",
                        parts[i].what);
        if (strcmp(r->tok[0], parts[i].key))
            return fail(r, r->line, "expected '%s' in the view, found '%s'", parts[i].what,
                        shown(r->tok[0]));
        if (i == 5) {
            long wh[2];
            if (r->ntok != 3)
                return fail(r, r->line, "expected 2 numbers (%s), found %d", parts[i].what,
                            r->ntok - 1);
            for (int k = 0; k < 2; k++) {
                if (parse_int(r, r->tok[1 + k], "the resolution", &wh[k])) return -1;
                if (wh[k] < 1 || wh[k] > SCENE_MAX_RESOLUTION)
                    return fail(r, r->line,
                                "expected a resolution of 1..%d pixels a side, found '%s'",
                                SCENE_MAX_RESOLUTION, r->tok[1 + k]);
            }
            view->width = (int)wh[0];
            view->height = (int)wh[1];
            break;
        }
        if (numbers(r, 1, parts[i].n, 0, parts[i].what, v)) return -1;
        switch (i) {
        case 0: to_float3(v, view->from); break;
        case 1:
            to_float3(v, view->at);
            at_line = r->line;
            break;
        case 2:
            to_float3(v, view->up);
            up_line = r->line;
            break;
        case 3:
            if (!(v[0] > 0 && v[0] < 180))
                return fail(r, r->line,
                            "expected an angle strictly between 0 and 180 degrees, found '%s'",
                            r->tok[1]);
            view->angle_deg = (float)v[0];
            break;
        case 4:
            if (!(v[0] > 0))
                return fail(r, r->line, "expected a positive hither distance, found '%s'",
                            r->tok[1]);
            view->hither = (float)v[0];
            break;
        }
    }
    double dir[3], up[3], c[3];
    for (int d = 0; d < 3; d++) {
        dir[d] = (double)view->at[d] - view->from[d];
        up[d] = view->up[d];
    }
    double dl = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (!(dl > 0)) return fail(r, at_line, "expected 'at' to differ from 'from'");
    c[0] = up[1] * dir[2] - up[2] * dir[1];
    c[1] = up[2] * dir[0] - up[0] * dir[2];
    c[2] = up[0] * dir[1] - up[1] * dir[0];
    double ul = sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    double cl = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (!(cl > 1e-6 * ul * dl))
        return fail(r, up_line, "expected 'up' not parallel to the view direction (at - from)");
    r->have_view = true;
    return 0;
}

/* Checks before any object: the view and a material came first, and
 * room for k more triangles stays within the limit. */
static int begin_object(reader *r, size_t k) {
    if (!r->have_view) return fail(r, r->line, "expected the view 'v' before the first object");
    if (!r->have_material)
        return fail(r, r->line, "expected a material 'f' before the first object");
    if (!r->first_object_line) r->first_object_line = r->line;
    scene *s = r->b.s;
    if (k > SCENE_NFF_MAX_TRIANGLES || s->ntris > SCENE_NFF_MAX_TRIANGLES - k)
        return fail(r, r->line, "expected at most %u triangles in all", SCENE_NFF_MAX_TRIANGLES);
    if (scene_build_reserve(&r->b, k)) return fail(r, r->line, "out of memory");
    return 0;
}

/* Stamp the current material on the last k triangles. */
static void set_material(reader *r, size_t k) {
    scene *s = r->b.s;
    for (size_t i = s->ntris - k; i < s->ntris; i++) s->tris[i].material = (uint32_t)(s->nmats - 1);
}

/* `p n` or `pp n` and its n vertex lines. */
static int read_polygon(reader *r, bool normals) {
    const char *key = normals ? "pp" : "p";
    size_t pline = r->line;
    long n;
    if (r->ntok != 2)
        return fail(r, r->line, "expected '%s COUNT', found %d fields after '%s'", key, r->ntok - 1,
                    key);
    if (parse_int(r, r->tok[1], "the vertex count", &n)) return -1;
    if (n < 3)
        return fail(r, r->line, "expected a vertex count of at least 3 after '%s', found '%s'", key,
                    r->tok[1]);
    size_t left = r->nlines - r->line;
    if ((unsigned long)n > left)
        return fail(r, r->line,
                    "expected %ld vertex lines after '%s %ld', but only %zu line%s follow%s", n,
                    key, n, left, left == 1 ? "" : "s", left == 1 ? "s" : "");
    size_t count = (size_t)n;
    if (begin_object(r, count - 2)) return -1;
    if (count > r->poly_cap) {
        double(*p)[3] = realloc(r->poly, count * sizeof *p);
        if (p) r->poly = p;
        double(*q)[3] = p ? realloc(r->polyn, count * sizeof *q) : NULL;
        if (q) r->polyn = q;
        if (!p || !q) return fail(r, r->line, "out of memory");
        r->poly_cap = count;
    }
    for (size_t i = 0; i < count; i++) {
        if (!next_significant(r))
            return fail(
                r, pline,
                "expected %zu vertex lines after '%s %zu', found %zu before the end of the file",
                count, key, count, i);
        double v[6];
        if (numbers(r, 0, normals ? 6 : 3, 0, normals ? "x y z nx ny nz" : "x y z", v)) return -1;
        memcpy(r->poly[i], v, sizeof(double[3]));
        if (normals) {
            double len = sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
            if (!(len > 0)) return fail(r, r->line, "expected a non-zero vertex normal");
            /* Normals already unit to SPD's 6 digits are kept as given, so
             * that a written scene reads back bit for bit. */
            double k = fabs(len - 1.0) > 1e-5 ? 1.0 / len : 1.0;
            for (int d = 0; d < 3; d++) r->polyn[i][d] = v[3 + d] * k;
        }
    }
    /* p and pp alike: ear clipped when concave, each vertex keeping its
     * own normal in pp; a polygon that is not simple stops the read. */
    size_t before = r->b.s->ntris;
    char why[160];
    int rc = scene_build_polygon_normals(&r->b, (const double(*)[3])r->poly,
                                         normals ? (const double(*)[3])r->polyn : NULL, count, why,
                                         sizeof why);
    if (rc == -2)
        return fail(r, pline, "expected a simple polygon with an area after '%s %zu', found %s",
                    key, count, why);
    if (rc) return fail(r, pline, "out of memory");
    set_material(r, r->b.s->ntris - before);
    return 0;
}

/* Whether a round object's vertices (within radius of center c on every
 * axis) stay inside SCENE_NFF_MAX_ABS, as every coordinate read does, so
 * that its triangles written as NFF read back. 0, or -1 with a message. */
static int round_within_bounds(reader *r, const double c[3], double radius, const char *what) {
    for (int d = 0; d < 3; d++)
        if (fabs(c[d]) + radius > SCENE_NFF_MAX_ABS)
            return fail(r, r->line,
                        "expected %s within %g of the origin on every axis, found one reaching "
                        "%g",
                        what, SCENE_NFF_MAX_ABS, fabs(c[d]) + radius);
    return 0;
}

/* `s x y z r`: a tessellated sphere. */
static int read_sphere(reader *r) {
    double v[4];
    if (numbers(r, 1, 4, 0, "s x y z radius", v)) return -1;
    if (!(v[3] > 0))
        return fail(r, r->line, "expected a positive sphere radius, found '%s'", r->tok[4]);
    if (round_within_bounds(r, v, v[3], "a sphere")) return -1;
    if (begin_object(r, SCENE_SPHERE_TRIS)) return -1;
    if (!r->sphere) {
        r->sphere = malloc(sizeof *r->sphere);
        if (!r->sphere) return fail(r, r->line, "out of memory");
        scene_sphere_template_init(r->sphere);
    }
    scene *s = r->b.s;
    scene_tess_sphere(r->sphere, v, v[3], &s->tris[s->ntris]);
    s->ntris += SCENE_SPHERE_TRIS;
    set_material(r, SCENE_SPHERE_TRIS);
    return 0;
}

/* `c` then `base.x base.y base.z radius` and `apex.x apex.y apex.z
 * radius`: a tessellated open cone. */
static int read_cone(reader *r) {
    size_t cline = r->line;
    if (r->ntok != 1)
        return fail(r, r->line,
                    "expected 'c' alone on its line (its ends follow), found %d more fields",
                    r->ntok - 1);
    double e[2][4];
    static const char *what[2] = {"base x y z radius", "apex x y z radius"};
    for (int k = 0; k < 2; k++) {
        if (!next_significant(r))
            return fail(r, cline, "expected the cone's %s, found the end of the file", what[k]);
        if (numbers(r, 0, 4, 0, what[k], e[k])) return -1;
        if (e[k][3] < 0)
            return fail(r, r->line, "expected a non-negative cone radius, found '%s'", r->tok[3]);
        if (round_within_bounds(r, e[k], e[k][3], "a cone")) return -1;
    }
    if (begin_object(r, SCENE_CONE_TRIS)) return -1;
    scene *s = r->b.s;
    if (scene_tess_cone(e[0], e[0][3], e[1], e[1][3], &s->tris[s->ntris]))
        return fail(r, r->line, "expected the cone's apex away from its base");
    s->ntris += SCENE_CONE_TRIS;
    set_material(r, SCENE_CONE_TRIS);
    return 0;
}

/* One directive line (already split). */
static int read_directive(reader *r) {
    const char *d = r->tok[0];
    double v[8];
    if (!strcmp(d, "v")) return read_view(r);
    if (!strcmp(d, "b")) {
        if (numbers(r, 1, 3, 0, "b red green blue", v)) return -1;
        to_float3(v, r->b.s->background);
        return 0;
    }
    if (!strcmp(d, "l")) {
        if (numbers(r, 1, 3, 6, "l x y z [red green blue]", v)) return -1;
        float pos[3], col[3] = {1, 1, 1};
        to_float3(v, pos);
        if (r->ntok == 7) to_float3(v + 3, col);
        if (r->b.s->nlights == SCENE_MAX_LIGHTS)
            return fail(r, r->line, "a light more than the %d a scene holds", SCENE_MAX_LIGHTS);
        return scene_build_light(&r->b, pos, col) ? fail(r, r->line, "out of memory") : 0;
    }
    if (!strcmp(d, "f")) {
        if (numbers(r, 1, 8, 0, "f red green blue Kd Ks shine T ior", v)) return -1;
        scene_material m = {{(float)v[0], (float)v[1], (float)v[2]},
                            (float)v[3],
                            (float)v[4],
                            (float)v[5],
                            (float)v[6],
                            (float)v[7],
                            false};
        if (scene_build_material(&r->b, &m) < 0) return fail(r, r->line, "out of memory");
        r->have_material = true;
        return 0;
    }
    if (!strcmp(d, "s")) return read_sphere(r);
    if (!strcmp(d, "c")) return read_cone(r);
    if (!strcmp(d, "p")) return read_polygon(r, false);
    if (!strcmp(d, "pp")) return read_polygon(r, true);
    return fail(r, r->line, "expected a directive (v b l f c s p pp or #), found '%s'", shown(d));
}

/* Reject control bytes other than white space: a binary file. */
static int check_text(reader *r, const char *buf, size_t len) {
    size_t line = 1;
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)buf[i];
        if (c == '\n') line++;
        else if ((c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f)
            return fail(r, line, "expected text, found the byte 0x%02x", c);
    }
    return 0;
}

/* The scene name: the file's base name without a .nff extension. */
static void name_from_path(scene *s, const char *path) {
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    scene_set_name(s, base);
    size_t n = strlen(s->name);
    if (n > 4 && !strcmp(s->name + n - 4, ".nff")) s->name[n - 4] = '\0';
}

/* Read NFF text from memory (see nff.h). */
int scene_nff_read_mem(const char *name, const char *buf, size_t len, bool two_sided, scene *s,
                       char *err, size_t errlen) {
    reader r = {.name = name, .err = err, .errlen = errlen};
    scene_build_init(&r.b, s, SCENE_NFF_MAX_TRIANGLES);
    if (err && errlen) err[0] = '\0';
    r.buf = malloc(len + 1);
    if (!r.buf) return fail(&r, 1, "out of memory");
    memcpy(r.buf, buf, len);
    r.buf[len] = '\0';
    io_text_lines(r.buf, &len); /* CRLF and CR-only files line by line */
    if (check_text(&r, r.buf, len)) {
        free(r.buf);
        return -1;
    }
    r.next = r.buf;
    r.end = r.buf + len;
    for (size_t i = 0; i < len; i++) r.nlines += r.buf[i] == '\n';
    if (len && r.buf[len - 1] != '\n') r.nlines++;

    int rc = 0;
    while (rc == 0 && next_significant(&r)) rc = read_directive(&r);
    if (rc == 0 && !r.first_object_line)
        rc = fail(&r, r.nlines,
                  "expected at least one object (p, pp, s or c), found the end of the file");
    free(r.buf);
    free(r.poly);
    free(r.polyn);
    free(r.sphere);
    if (rc) {
        scene_build_abort(&r.b);
        return -1;
    }
    name_from_path(s, name);
    s->nobject_tris = s->ntris;
    for (size_t i = 0; i < s->nmats; i++)
        s->mats[i].two_sided = two_sided || s->mats[i].transmittance > 0;
    return 0;
}

/* Read an NFF file (see nff.h). */
int scene_nff_read_file(const char *path, bool two_sided, scene *s, char *err, size_t errlen) {
    memset(s, 0, sizeof *s);
    char *buf;
    size_t len;
    if (io_read_file(path, "an NFF file", SCENE_NFF_MAX_BYTES, false, &buf, &len, err, errlen))
        return -1;
    int rc = scene_nff_read_mem(path, buf, len, two_sided, s, err, errlen);
    free(buf);
    return rc;
}
