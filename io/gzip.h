/* gzip.h: a stdio stream that writes gzip (RFC 1952) into another.
 *
 * For outputs a user may ask compressed by name (`--trace F.json.gz`): the
 * writer keeps printing to a FILE *, and the bytes reach the underlying
 * stream deflated. The header carries no time and no name, so the same
 * content gives the same bytes. Knows nothing of the project.
 */
#ifndef IO_GZIP_H
#define IO_GZIP_H

#include <stdbool.h>
#include <stdio.h>

/* Whether path names a gzip file (ends in ".gz"). */
bool io_gzip_wanted(const char *path);

/* A stream whose writes go deflated to out (which stays open and the
 * caller's), or NULL out of memory. Closing it (fclose) ends the gzip
 * member and returns EOF when deflating or writing to out failed. */
FILE *io_gzip_open(FILE *out);

#endif
