/* json.h: the little JSON printing the commands share (strings with their
 * escapes, exact doubles). */
#ifndef CLI_JSON_H
#define CLI_JSON_H

#include <stdio.h>

/* Write s as a JSON string, escaping quotes, backslashes and controls. */
void cli_json_string(FILE *f, const char *s);
/* Write "name": value members; `first` omits the leading comma. */
void cli_json_str(FILE *f, const char *name, const char *v, int first);
void cli_json_u64(FILE *f, const char *name, unsigned long long v);
void cli_json_i64(FILE *f, const char *name, long long v);
/* A double at %.17g (round-trips exactly); non-finite values as null. */
void cli_json_num(FILE *f, const char *name, double v);
void cli_json_bool(FILE *f, const char *name, int v);

#endif
