/*
 * startup.c - Cortex-M3/M4 startup for the MPS2 boards, in C: the vector
 * table, Reset_Handler (FPU enable when the FPU exists, .data copy, .bss
 * clear, main) and the default handlers (every unexpected exception is a
 * fault: fault.c reports it through semihosting and exits non-zero).
 * Symbols _sidata/_sdata/_edata/_sbss/_ebss/_estack come from mps2.ld.
 */
#include <stdint.h>

#include "mps2.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[];
extern uint32_t _estack[];

int main(void);
void Reset_Handler(void);
void Fault_Handler(void);   /* fault.c */
void SysTick_Handler(void); /* systick.c */

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define CPACR_CP10_CP11_FULL (0xFu << 20)

/* A vector: the initial stack pointer or a handler (no cast between
 * object and function pointers). */
typedef union mps2_vector {
    void (*handler)(void);
    uint32_t *stack_top;
} mps2_vector;

#define MPS2_N_IRQ 32 /* CMSDK peripherals of AN385/AN386 */

/* One vector per line, as in the Armv7-M reference manual. */
/* clang-format off */
#define MPS2_IRQ {.handler = Fault_Handler} /* unexpected interrupt */
#define MPS2_IRQ8 MPS2_IRQ, MPS2_IRQ, MPS2_IRQ, MPS2_IRQ, \
                  MPS2_IRQ, MPS2_IRQ, MPS2_IRQ, MPS2_IRQ

__attribute__((section(".isr_vector"), used))
const mps2_vector mps2_vectors[16 + MPS2_N_IRQ] = {
    {.stack_top = _estack},
    {.handler = Reset_Handler},
    {.handler = Fault_Handler}, /* NMI */
    {.handler = Fault_Handler}, /* HardFault */
    {.handler = Fault_Handler}, /* MemManage */
    {.handler = Fault_Handler}, /* BusFault */
    {.handler = Fault_Handler}, /* UsageFault */
    {0}, {0}, {0}, {0},         /* reserved */
    {.handler = Fault_Handler}, /* SVCall */
    {.handler = Fault_Handler}, /* DebugMonitor */
    {0},                        /* reserved */
    {.handler = Fault_Handler}, /* PendSV */
    {.handler = SysTick_Handler},
    MPS2_IRQ8, MPS2_IRQ8, MPS2_IRQ8, MPS2_IRQ8, /* IRQ 0..31 */
};
/* clang-format on */

/* The FPU must be on before the first FP instruction: nothing here (or in
 * the copy loops) uses one, and main is called only afterwards. */
static void mps2_fpu_enable(void)
{
#if defined(__ARM_FP)
    SCB_CPACR |= CPACR_CP10_CP11_FULL;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
}

/* Words between two linker symbols (as addresses: they are not one C
 * object, so no pointer comparison between them). */
static uintptr_t mps2_words(const uint32_t *begin, const uint32_t *end)
{
    return ((uintptr_t)end - (uintptr_t)begin) / sizeof(uint32_t);
}

void Reset_Handler(void)
{
    uintptr_t i, n;
    mps2_fpu_enable();
    n = mps2_words(_sdata, _edata);
    for (i = 0u; i < n; ++i) {
        _sdata[i] = _sidata[i];
    }
    n = mps2_words(_sbss, _ebss);
    for (i = 0u; i < n; ++i) {
        _sbss[i] = 0u;
    }
    mps2_sh_exit(main());
}
