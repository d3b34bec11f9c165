/* pool.h: fixed-size records handed out from blocks and kept on a free
 * list, all released together.
 *
 * The machine makes and drops a message record and a network flow for
 * every message, tens of thousands a frame, holding a fraction at once:
 * a pool hands them out of blocks of many (16, 32, ... up to 256
 * records; one malloc per block), takes
 * them back in O(1), and frees the blocks in one sweep when the machine
 * goes. Records are not zeroed.
 */
#ifndef MACHINE_POOL_H
#define MACHINE_POOL_H

#include <stddef.h>

typedef struct pool_block pool_block;

typedef struct pool {
    size_t size;          /* bytes of a record (a multiple of 16)        */
    void *free;           /* taken back, for reuse                      */
    pool_block *blocks;   /* newest first                               */
    char *next, *end;     /* the newest block's unused records          */
    size_t block_records; /* records in the newest block (0: none yet)  */
} pool;

/* An empty pool of records of `size` bytes (0 < size). */
void pool_init(pool *p, size_t size);

/* A record (uninitialized), or NULL when out of memory. */
void *pool_take(pool *p);

/* Give a record of this pool back. */
void pool_give(pool *p, void *rec);

/* Call visit(rec, ud) for every record ever handed out, taken or given
 * back (the caller marks which are which), in no particular order. */
void pool_each(pool *p, void (*visit)(void *rec, void *ud), void *ud);

/* Free every block; the pool is empty (and usable) afterwards. */
void pool_free(pool *p);

#endif
