/* The firmware's microsecond clock: TIM2, a 32-bit timer, counting microseconds from its APB1
 * timer clock through the prescaler, so it wraps exactly at 2^32 us like the app's clock. A
 * counter read is the time: no interrupt to miss. (SysTick's interrupts pace the period; in QEMU
 * they come late under load and a clock built on them fell behind real time.) Host-testable. */
#ifndef KS_USCLOCK_H
#define KS_USCLOCK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    volatile uint32_t CR1, CR2, SMCR, DIER, SR, EGR, CCMR1, CCMR2, CCER, CNT, PSC, ARR; /* 0x00..0x2C */
} ks_tim_regs;

/* Starts the count at 1 MHz from timer_hz (a whole number of MHz, up to 65536 MHz): 0, or -1. */
int ks_usclock_start(ks_tim_regs *t, uint32_t timer_hz);

static inline uint32_t ks_usclock_now(const ks_tim_regs *t) { return t->CNT; }

#ifdef __cplusplus
}
#endif

#endif
