/* The control period from the core's SysTick (ARMv7-M B3.3), which runs at the CPU clock on the
 * board and in QEMU alike. The period is split into equal sub-ticks, each within the 24-bit
 * counter and at most a given length, so the loop also wakes often enough for its deadlines.
 * (The microsecond clock is TIM2's, ks_usclock.h.) Host-testable. */
#ifndef KS_SYSTICK_H
#define KS_SYSTICK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    volatile uint32_t CSR, RVR, CVR, CALIB; /* 0xE000E010 */
} ks_systick_regs;

#define KS_SYSTICK_MAX_SUBTICKS 4096u

typedef struct {
    uint32_t reload;   /* RVR: an interrupt every reload + 1 CPU cycles, reload + 1 <= 2^24 */
    uint32_t subticks; /* interrupts per period */
    uint32_t count;    /* interrupts so far in this period (the interrupt's own) */
} ks_systick;

/* The fewest equal sub-ticks (at most KS_SYSTICK_MAX_SUBTICKS), each at most max_subtick_us, that
 * make period_us at cpu_hz exactly (cycles = cpu_hz x period_us / 10^6, a whole number): 0, or -1
 * when there is no exact split or cpu_hz is not a whole number of MHz. */
int ks_systick_plan(ks_systick *t, uint32_t cpu_hz, uint32_t period_us, uint32_t max_subtick_us);

/* Starts the counter from the processor clock with its interrupt. */
void ks_systick_start(ks_systick_regs *s, const ks_systick *t);

/* The SysTick interrupt: 1 when this interrupt ends a period, else 0. */
int ks_systick_isr(ks_systick *t);

#ifdef __cplusplus
}
#endif

#endif
