/* Two watchdogs. The independent watchdog (IWDG, its own 32 kHz oscillator) resets the MCU 250 ms
 * after the last kick whatever else is stuck, and leaves only RCC_CSR's IWDGRSTF behind (QEMU 7.2
 * models no IWDG). The loop watchdog, checked in the SysTick interrupt, fires first, at 200 ms:
 * it records where the main loop was (the interrupted pc) and resets, so the next boot says why. */
#ifndef KS_WATCHDOG_H
#define KS_WATCHDOG_H

#include <stdint.h>

#define KS_LOOP_WATCHDOG_MS 200u

/* Starts both; subtick_us is SysTick's interrupt period. */
void ks_watchdog_start(uint32_t subtick_us);

/* The main loop, every pass: both watchdogs see it alive. */
void ks_watchdog_kick(void);

/* The SysTick interrupt, with its stacked frame: resets when the loop was not kicked for
 * KS_LOOP_WATCHDOG_MS. */
void ks_watchdog_tick(const uint32_t *frame);

#endif
