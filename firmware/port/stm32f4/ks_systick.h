/* The control period from the core's SysTick (ARMv7-M B3.3): one timer that exists on every
 * Cortex-M4 and that QEMU runs as at 168 MHz (QEMU's TIM2 counts at 1 GHz whatever the RCC says).
 * A period longer than the 24-bit counter allows is split into equal sub-ticks. Host-testable. */
#ifndef KS_SYSTICK_H
#define KS_SYSTICK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    volatile uint32_t CSR, RVR, CVR, CALIB; /* 0xE000E010 */
} ks_systick_regs;

typedef struct {
    uint32_t reload;   /* RVR: an interrupt every reload + 1 CPU cycles, reload + 1 <= 2^24 */
    uint32_t subticks; /* interrupts per period */
    uint32_t count;    /* interrupts so far in this period (the interrupt's own) */
} ks_systick;

/* The fewest equal sub-ticks (at most 256) that make period_us at cpu_hz exactly (cycles = cpu_hz x
 * period_us / 10^6, a whole number): 0, or -1 when there is no exact split. */
int ks_systick_plan(ks_systick *t, uint32_t cpu_hz, uint32_t period_us);

/* Starts the counter from the processor clock with its interrupt. */
void ks_systick_start(ks_systick_regs *s, const ks_systick *t);

/* The SysTick interrupt: 1 when this interrupt ends a period, else 0. */
int ks_systick_isr(ks_systick *t);

#ifdef __cplusplus
}
#endif

#endif
