/* ctx_x86_64.S: the context switch for x86-64 (System V ABI).
 *
 * void sim_ctx_swap(void **save, void *new_sp)
 *   Pushes the callee-saved registers (rbp rbx r12-r15) and the floating
 *   point control state (MXCSR, x87 control word), stores rsp in *save,
 *   loads new_sp and pops the same frame from it (the control state is
 *   loaded only where it differs from the current one). Caller-saved registers
 *   need no saving: the switch is an ordinary call for the compiler.
 *
 * sim_ctx_trampoline: where a fresh context "returns" to on its first
 * resumption (ctx_asm.c builds the frame): calls r12(r13), i.e.
 * sim_ctx_boot(ctx), which never returns.
 */
#include "sim/ctx_select.h"

#if SIM_CTX_ASM && defined(__x86_64__)
        .text
        .globl  sim_ctx_swap
        .type   sim_ctx_swap, @function
        .p2align 4
sim_ctx_swap:
        .cfi_startproc
        pushq   %rbp
        pushq   %rbx
        pushq   %r12
        pushq   %r13
        pushq   %r14
        pushq   %r15
        subq    $8, %rsp
        stmxcsr (%rsp)
        fnstcw  4(%rsp)
        movq    %rsp, %rax
        movq    %rsp, (%rdi)
        movq    %rsi, %rsp
        /* Load the control state only when it differs from the state
         * left behind (it hardly ever does): fldcw and ldmxcsr are slow,
         * a compare of what both frames hold gives the same state. */
        movl    (%rsp), %ecx
        cmpl    (%rax), %ecx
        je      1f
        ldmxcsr (%rsp)
1:      movzwl  4(%rsp), %ecx
        cmpw    4(%rax), %cx
        je      2f
        fldcw   4(%rsp)
2:      addq    $8, %rsp
        popq    %r15
        popq    %r14
        popq    %r13
        popq    %r12
        popq    %rbx
        popq    %rbp
        ret
        .cfi_endproc
        .size   sim_ctx_swap, .-sim_ctx_swap

        .globl  sim_ctx_trampoline
        .type   sim_ctx_trampoline, @function
        .p2align 4
sim_ctx_trampoline:
        .cfi_startproc
        .cfi_undefined rip
        movq    %r13, %rdi
        callq   *%r12
        ud2
        .cfi_endproc
        .size   sim_ctx_trampoline, .-sim_ctx_trampoline
#endif

#if defined(__ELF__)
        .section .note.GNU-stack,"",%progbits
#endif
