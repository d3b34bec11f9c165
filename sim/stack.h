/* stack.h: process stacks with a guard region, and the overflow reporter.
 *
 * Each stack is its own mmap with an inaccessible guard region just below
 * the usable part, so that running off the end faults at once instead of
 * corrupting a neighbour. A SIGSEGV handler running on an alternate signal
 * stack recognizes a fault inside the running stack's guard and names the
 * simulated process before exiting with status 1.
 */
#ifndef SIM_STACK_H
#define SIM_STACK_H

#include <stdbool.h>
#include <stddef.h>

typedef struct sim_stack {
    void *map;           /* the whole mapping, guard included; NULL = none */
    size_t map_size;
    void *lo;            /* lowest usable byte (just above the guard) */
    size_t size;         /* usable bytes */
    const char *owner;   /* name printed on overflow (not owned) */
    size_t asked;        /* the size the configuration asked for */
} sim_stack;

/* Map a stack of at least `size` usable bytes (rounded up to pages) with
 * its guard below. Returns false (errno set) when the mapping fails. */
bool sim_stack_alloc(sim_stack *s, size_t size);

/* Prepare a used stack for reuse by a new coroutine. Cannot fail. */
void sim_stack_reset(sim_stack *s);

/* Unmap the stack; a zeroed stack is ignored. */
void sim_stack_free(sim_stack *s);

/* Install, once per thread, the alternate signal stack and (once per
 * process) the SIGSEGV handler. Not done under AddressSanitizer, which
 * reports overflows itself. Cannot fail in a way that matters: without the
 * handler an overflow is still a plain segmentation fault. */
void sim_stack_install_handler(void);

/* The stack that is running now (NULL: the thread's own), read by the
 * handler to recognize an overflow. Set by the engine at each switch. */
extern _Thread_local const sim_stack *sim_stack_running;

#endif
