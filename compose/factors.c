/* factors.c: radix-k's factor vectors, as given (--k 4,4,2) or chosen from
 * the mesh shape (docs/compose.md, "radixk").
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compose/compose.h"

/* See compose.h. */
int comp_factors_parse(const char *text, comp_options *o, char *err, size_t errlen) {
    o->nk = 0;
    const char *p = text;
    for (;;) {
        char *end;
        long v = strtol(p, &end, 10);
        if (end == p || (*end && *end != ',') || v < 2 || v > 65536 || *p == '+' || *p == '-') {
            snprintf(err, errlen,
                     "--k '%s': expected factors of 2 .. 65536 separated by commas (e.g. 4,4,2)",
                     text);
            return -1;
        }
        if (o->nk == COMP_MAX_FACTORS) {
            snprintf(err, errlen, "--k '%s': more than %d factors", text, COMP_MAX_FACTORS);
            return -1;
        }
        o->k[o->nk++] = (int)v;
        if (!*end) return 0;
        p = end + 1;
    }
}

/* Append n's factors to k (see comp_factors_default); returns the new
 * count. */
static int split_dimension(int n, int *k, int nk) {
    int cur = 1;
    for (int p = 2; n > 1;) {
        if (n % p) {
            p++;
            continue;
        }
        n /= p;
        /* a prime joins the factor being built while that stays <= 4 */
        if (cur > 1 && cur * p > 4) {
            k[nk++] = cur;
            cur = 1;
        }
        cur *= p;
    }
    if (cur > 1) k[nk++] = cur;
    return nk;
}

/* See compose.h. */
int comp_factors_default(int rows, int cols, int *k) {
    int nk = split_dimension(cols, k, 0);
    return split_dimension(rows, k, nk);
}
