/* ctx_aarch64.S: the context switch for aarch64 (AAPCS64).
 *
 * void sim_ctx_swap(void **save, void *new_sp)
 *   Stores the callee-saved registers x19-x30 (x29 = frame pointer,
 *   x30 = return address) and d8-d15 in a 176-byte frame on the current
 *   stack, stores sp in *save, loads new_sp, reloads the same frame from it
 *   and returns through the reloaded x30.
 *
 * sim_ctx_trampoline: where a fresh context first "returns" to (ctx_asm.c
 * builds the frame): calls x19(x20), i.e. sim_ctx_boot(ctx), which never
 * returns.
 */
#include "sim/ctx_select.h"

#if SIM_CTX_ASM && defined(__aarch64__)
        .text
        .globl  sim_ctx_swap
        .type   sim_ctx_swap, %function
        .p2align 4
sim_ctx_swap:
        sub     sp, sp, #176
        stp     x19, x20, [sp, #0]
        stp     x21, x22, [sp, #16]
        stp     x23, x24, [sp, #32]
        stp     x25, x26, [sp, #48]
        stp     x27, x28, [sp, #64]
        stp     x29, x30, [sp, #80]
        stp     d8,  d9,  [sp, #96]
        stp     d10, d11, [sp, #112]
        stp     d12, d13, [sp, #128]
        stp     d14, d15, [sp, #144]
        mov     x9, sp
        str     x9, [x0]
        mov     sp, x1
        ldp     x19, x20, [sp, #0]
        ldp     x21, x22, [sp, #16]
        ldp     x23, x24, [sp, #32]
        ldp     x25, x26, [sp, #48]
        ldp     x27, x28, [sp, #64]
        ldp     x29, x30, [sp, #80]
        ldp     d8,  d9,  [sp, #96]
        ldp     d10, d11, [sp, #112]
        ldp     d12, d13, [sp, #128]
        ldp     d14, d15, [sp, #144]
        add     sp, sp, #176
        ret
        .size   sim_ctx_swap, .-sim_ctx_swap

        .globl  sim_ctx_trampoline
        .type   sim_ctx_trampoline, %function
        .p2align 4
sim_ctx_trampoline:
        mov     x0, x20
        blr     x19
        brk     #0
        .size   sim_ctx_trampoline, .-sim_ctx_trampoline
#endif

#if defined(__ELF__)
        .section .note.GNU-stack,"",%progbits
#endif
