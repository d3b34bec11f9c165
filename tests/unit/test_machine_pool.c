/* test_machine_pool.c: fixed-size record pools. */
#include <criterion/criterion.h>

#include <stdint.h>
#include <string.h>

#include "machine/pool.h"

Test(pool, records_are_distinct_aligned_and_reused) {
    enum { N = 1000 }; /* several blocks */
    pool p;
    pool_init(&p, 40);
    cr_assert_eq(p.size, 48, "rounded up to 16 bytes");
    char *rec[N];
    for (int i = 0; i < N; i++) {
        rec[i] = pool_take(&p);
        cr_assert_not_null(rec[i]);
        cr_assert_eq((uintptr_t)rec[i] % 16, 0);
        memset(rec[i], i & 0xff, 40); /* all 40 bytes are usable */
    }
    for (int i = 0; i < N; i++) {
        for (int k = 0; k < 40; k++)
            cr_assert_eq((unsigned char)rec[i][k], i & 0xff, "record %d overlaps another", i);
    }
    /* given back, the same records come out again, newest first */
    pool_give(&p, rec[7]);
    pool_give(&p, rec[500]);
    cr_assert_eq(pool_take(&p), rec[500]);
    cr_assert_eq(pool_take(&p), rec[7]);
    pool_free(&p);
    cr_assert_null(p.blocks);
    cr_assert_eq(p.size, 48, "a freed pool keeps its record size");
    cr_assert_not_null(pool_take(&p), "and hands out records again");
    pool_free(&p);
}

/* pool_each's visit: count a record and check it is one of the taken. */
typedef struct seen {
    char **rec;
    int n, visits, marked;
} seen;

static void count_visit(void *rec, void *ud) {
    seen *s = ud;
    bool known = false;
    for (int i = 0; i < s->n && !known; i++) known = s->rec[i] == rec;
    cr_assert(known, "a record never handed out was visited");
    s->visits++;
    s->marked += ((char *)rec)[20] == 'L';
}

Test(pool, each_visits_every_record_handed_out_once) {
    enum { N = 600 }; /* a full block and a part of the next */
    pool p;
    pool_init(&p, 40);
    char *rec[N];
    for (int i = 0; i < N; i++) {
        rec[i] = pool_take(&p);
        rec[i][20] = i % 3 ? 'L' : 'F'; /* past the free-list link */
    }
    for (int i = 0; i < N; i += 3) pool_give(&p, rec[i]);
    seen s = {.rec = rec, .n = N};
    pool_each(&p, count_visit, &s);
    cr_assert_eq(s.visits, N, "each record once, given back or not");
    cr_assert_eq(s.marked, N - (N + 2) / 3);
    pool_free(&p);
    s.visits = 0;
    pool_each(&p, count_visit, &s);
    cr_assert_eq(s.visits, 0, "an empty pool has nothing to visit");
}
