/* csv.c: CSV fields (csv.h). */
#include "io/csv.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* See csv.h. */
void io_csv_field(FILE *f, const char *s) {
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* See csv.h. */
void io_csv_number(FILE *f, double v) {
    char text[40];
    /* the fewest significant digits that read back as v: 1.4903980858749999
     * is written 1.490398085875 */
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(text, sizeof text, "%.*g", digits, v);
        if (strtod(text, NULL) == v) break;
    }
    fputs(text, f);
}

/* See csv.h. */
char *io_csv_next(char **p, int *lines) {
    char *start = *p, *c = start;
    if (!*start) return NULL;
    bool quoted = false;
    *lines = 1;
    for (; *c && (quoted || *c != '\n'); c++) {
        if (*c == '"') quoted = !quoted;
        *lines += *c == '\n';
    }
    *p = *c ? c + 1 : c;
    *c = '\0';
    return start;
}

/* See csv.h. */
int io_csv_split(char *record, char **field, int max) {
    int n = 0;
    for (char *p = record;;) {
        if (n == max) return -1;
        char *out = p;
        field[n++] = out;
        if (*p == '"') {
            for (p++;; p++) {
                if (!*p) return -1;
                if (*p == '"' && p[1] == '"') *out++ = *p++;
                else if (*p == '"') break;
                else *out++ = *p;
            }
            p++;
            if (*p && *p != ',') return -1;
        } else {
            while (*p && *p != ',') *out++ = *p++;
        }
        char next = *p;
        *out = '\0';
        if (!next) return n;
        p++;
    }
}

/* See csv.h. */
int io_csv_read_number(const char *text, double *v) {
    char *end;
    errno = 0;
    *v = strtod(text, &end);
    return !*text || *end || errno || !isfinite(*v) || *v < 0 ? -1 : 0;
}

/* See csv.h. */
int io_split_list(char *text, const char **items, int *n, int max, char *err, size_t errlen) {
    *n = 0;
    for (char *tok = text;;) {
        char *comma = strchr(tok, ',');
        if (comma) *comma = '\0';
        if (!*tok) return snprintf(err, errlen, "an empty item"), -1;
        if (*n == max) return snprintf(err, errlen, "more than %d items", max), -1;
        items[(*n)++] = tok;
        if (!comma) return 0;
        tok = comma + 1;
    }
}
