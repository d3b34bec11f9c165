/* ctx.h: coroutine contexts, the engine's only machine-dependent part.
 *
 * A context is a stack plus the callee-saved machine state needed to resume
 * it. sim_ctx_switch saves the running state into `from` and resumes `to`;
 * it returns when some other context switches back to `from`. The back end
 * (hand-written assembly or ucontext) is chosen in ctx_select.h.
 */
#ifndef SIM_CTX_H
#define SIM_CTX_H

#include <stddef.h>

#include "sim/ctx_select.h"

#if !SIM_CTX_ASM
#include <ucontext.h>
#endif
#if SIM_CTX_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

typedef void (*sim_ctx_entry)(void *arg);

typedef struct sim_ctx {
#if SIM_CTX_ASM
    void *sp; /* saved stack pointer while suspended */
#else
    ucontext_t uc;
#endif
    void *stack_lo; /* lowest usable address; NULL = thread stack */
    size_t stack_size;
    sim_ctx_entry entry; /* what a fresh context runs first */
    void *arg;
} sim_ctx;

/* Prepare `c` to run entry(arg) on [stack_lo, stack_lo + size) at its first
 * resumption. entry must never return (end with sim_ctx_exit). The stack
 * must be 16-byte aligned and at least a few KiB. Cannot fail. */
void sim_ctx_make(sim_ctx *c, void *stack_lo, size_t size, sim_ctx_entry entry, void *arg);

/* Switch to `to` for good: `from` is finished and its stack may be reused
 * by the time anyone looks at it again. Never returns. */
_Noreturn void sim_ctx_exit(sim_ctx *from, sim_ctx *to);

/* Where a suspended context's saved registers are (a cache hint; NULL
 * when the back end does not say). */
static inline const void *sim_ctx_saved_sp(const sim_ctx *c) {
#if SIM_CTX_ASM
    return c->sp;
#else
    (void)c;
    return NULL;
#endif
}

/* The back end's name: "x86_64", "aarch64" or "ucontext". */
const char *sim_ctx_backend(void);

#if SIM_CTX_ASM
/* Assembly: push callee-saved state, store sp in *save, load new_sp, pop. */
void sim_ctx_swap(void **save, void *new_sp);
#define SIM_CTX_RAW_SWITCH(from, to) sim_ctx_swap(&(from)->sp, (to)->sp)
#else
#define SIM_CTX_RAW_SWITCH(from, to) swapcontext(&(from)->uc, &(to)->uc)
#endif

#if SIM_CTX_ASAN
/* The context that last switched away (ASan needs to learn its stack). */
extern _Thread_local sim_ctx *sim_ctx_asan_from;
#endif

/* Save the running state into `from` and resume `to`. Returns when another
 * context switches back to `from`. Cannot fail. */
static inline void sim_ctx_switch(sim_ctx *from, sim_ctx *to) {
#if SIM_CTX_ASAN
    void *fake = NULL;
    sim_ctx_asan_from = from;
    __sanitizer_start_switch_fiber(&fake, to->stack_lo, to->stack_size);
#endif
    SIM_CTX_RAW_SWITCH(from, to);
#if SIM_CTX_ASAN
    /* Whoever switched to us left itself in sim_ctx_asan_from; this is how
     * the thread's own stack gets known before anyone switches back to it. */
    __sanitizer_finish_switch_fiber(fake, (const void **)&sim_ctx_asan_from->stack_lo,
                                    &sim_ctx_asan_from->stack_size);
#endif
}

#endif
