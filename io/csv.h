/* csv.h: one field of a CSV row, quoted as RFC 4180 says when it must be
 * (a comma, a double quote or a line break in it). Knows nothing of the
 * project. */
#ifndef IO_CSV_H
#define IO_CSV_H

#include <stdio.h>

void io_csv_field(FILE *f, const char *s);

/* A number in the shortest form that reads back as the same double
 * (strtod), at most 17 significant digits: 0.25, 1.490398085875, 1e-07.
 * For a NaN or an infinity, what printf writes. */
void io_csv_number(FILE *f, double v);

#endif
