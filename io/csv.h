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

/* Reading, in place, a CSV text whose lines end in "\n" (io_read_file's
 * text mode). The record starting at *p, NUL-terminated where its line
 * break was (a quoted field may hold line breaks, RFC 4180), *p moved past
 * it and *lines the lines it spanned; NULL at the end of the text. */
char *io_csv_next(char **p, int *lines);

/* Split a record in place into at most max fields, quotes taken off and
 * "" inside them made one quote. How many, or -1 when a quote is left
 * open, text follows a closing quote, or there are more than max. */
int io_csv_split(char *record, char **field, int max);

/* A number field: all of the text, finite and in range (strtod), 0 or
 * more, into *v. 0, or -1. */
int io_csv_read_number(const char *text, double *v);

/* Split a comma list in place into items (at most max of them, *n of
 * them): 0, or -1 with "an empty item" or "more than MAX items" in err. */
int io_split_list(char *text, const char **items, int *n, int max, char *err, size_t errlen);

#endif
