/* pool.c: fixed-size record pools (pool.h). */
#include "machine/pool.h"

#include <stdint.h>
#include <stdlib.h>

/* Records in a pool's first block, doubling with each block up to the
 * most: a pool used for a handful of records stays small, one used for
 * thousands takes few blocks. */
#define FIRST_BLOCK_RECORDS 16
#define MAX_BLOCK_RECORDS   256

struct pool_block {
    pool_block *next;
    size_t records; /* records it holds */
    /* the records follow, 16-byte aligned */
};

#define HEADER ((sizeof(pool_block) + 15) / 16 * 16)

/* See pool.h. */
void pool_init(pool *p, size_t size) {
    p->size = (size + 15) / 16 * 16;
    if (p->size < sizeof(void *)) p->size = sizeof(void *);
    p->free = NULL;
    p->blocks = NULL;
    p->next = p->end = NULL;
    p->block_records = 0;
}

/* See pool.h. */
void *pool_take(pool *p) {
    if (p->free) {
        void *rec = p->free;
        p->free = *(void **)rec;
        return rec;
    }
    if (p->next == p->end) {
        size_t n = p->block_records ? 2 * p->block_records : FIRST_BLOCK_RECORDS;
        if (n > MAX_BLOCK_RECORDS) n = MAX_BLOCK_RECORDS;
        pool_block *b = malloc(HEADER + n * p->size);
        if (!b) return NULL;
        p->block_records = n;
        b->records = n;
        b->next = p->blocks;
        p->blocks = b;
        p->next = (char *)b + HEADER;
        p->end = p->next + n * p->size;
    }
    void *rec = p->next;
    p->next += p->size;
    return rec;
}

/* See pool.h. */
void pool_give(pool *p, void *rec) {
    *(void **)rec = p->free;
    p->free = rec;
}

/* See pool.h: the newest block up to its first unused record, the older
 * ones whole (a block is used up before the next is taken). */
void pool_each(pool *p, void (*visit)(void *rec, void *ud), void *ud) {
    for (pool_block *b = p->blocks; b; b = b->next) {
        char *rec = (char *)b + HEADER;
        char *end = b == p->blocks ? p->next : rec + b->records * p->size;
        for (; rec < end; rec += p->size) visit(rec, ud);
    }
}

/* See pool.h. */
void pool_free(pool *p) {
    while (p->blocks) {
        pool_block *next = p->blocks->next;
        free(p->blocks);
        p->blocks = next;
    }
    pool_init(p, p->size);
}
