/* Clock tree and reset cause of the STM32F405 (RM0090 chapters 6-7): SYSCLK 168 MHz from the PLL fed
 * by the crystal (HSE), else by the internal 16 MHz oscillator (HSI), else HSI alone. An RCC that
 * reads all zero (HSI neither on nor ready, impossible on a running chip) is QEMU, which models no RCC
 * but runs its CPU and SysTick as at 168 MHz: the result says so. Register blocks by pointer:
 * host-testable. */
#ifndef KS_RCC_H
#define KS_RCC_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    volatile uint32_t CR, PLLCFGR, CFGR, CIR;              /* 0x00 */
    volatile uint32_t AHB1RSTR, AHB2RSTR, AHB3RSTR, res0;  /* 0x10 */
    volatile uint32_t APB1RSTR, APB2RSTR, res1[2];         /* 0x20 */
    volatile uint32_t AHB1ENR, AHB2ENR, AHB3ENR, res2;     /* 0x30 */
    volatile uint32_t APB1ENR, APB2ENR, res3[2];           /* 0x40 */
    volatile uint32_t AHB1LPENR, AHB2LPENR, AHB3LPENR, res4; /* 0x50 */
    volatile uint32_t APB1LPENR, APB2LPENR, res5[2];       /* 0x60 */
    volatile uint32_t BDCR, CSR;                           /* 0x70 */
} ks_rcc_regs;

typedef enum { KS_CLOCK_PLL_HSE, KS_CLOCK_PLL_HSI, KS_CLOCK_HSI, KS_CLOCK_NO_RCC } ks_clock_source;

typedef struct {
    ks_clock_source source;
    uint32_t sysclk_hz, apb1_hz, apb2_hz; /* AHB runs at SYSCLK */
    uint32_t apb1_timer_hz;               /* TIM2..7, 12..14: APB1, twice that when APB1 is divided */
} ks_clocks;

/* What the controller waits on, for a register model's step (NULL on hardware). */
typedef struct {
    void (*settle)(void *ctx);
    void *ctx;
} ks_rcc_wait;

/* Sets the flash wait states and the clock tree: PLL to 168 MHz (VCO input 1 MHz, x336, /2; 48 MHz
 * for USB with /7), APB1 /4 = 42 MHz, APB2 /2 = 84 MHz. hse_hz is the crystal (a whole number of MHz,
 * 4..26), 0 for none. Each oscillator gets a bounded wait; what does not start is switched off and
 * the next choice taken. Returns the clocks reached. An RCC that reads all zero (QEMU 7.2 models
 * none) is reported as KS_CLOCK_NO_RCC at the PLL's values, with the timers at QEMU's 1 GHz. */
ks_clocks ks_rcc_clock_init(ks_rcc_regs *rcc, volatile uint32_t *flash_acr, uint32_t hse_hz, const ks_rcc_wait *w);

const char *ks_clock_source_name(ks_clock_source s);

/* The cause of the last reset from RCC_CSR ("watchdog", "software", "brown-out", "pin", "power-on",
 * "window watchdog", "low-power", or "none recorded"), and clears the flags for the next one. */
const char *ks_rcc_reset_cause(ks_rcc_regs *rcc);

#ifdef __cplusplus
}
#endif

#endif
