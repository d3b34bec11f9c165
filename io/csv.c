/* csv.c: CSV fields (csv.h). */
#include "io/csv.h"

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
