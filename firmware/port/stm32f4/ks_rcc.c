#include "ks_rcc.h"

#include "ks_wait.h"

#define CR_HSION (1u << 0)
#define CR_HSIRDY (1u << 1)
#define CR_HSEON (1u << 16)
#define CR_HSERDY (1u << 17)
#define CR_PLLON (1u << 24)
#define CR_PLLRDY (1u << 25)
#define PLLCFGR_SRC_HSE (1u << 22)
#define CFGR_SW_PLL 2u
#define CFGR_SWS_MASK (3u << 2)
#define CFGR_SWS_PLL (2u << 2)
#define CFGR_PPRE1_DIV4 (5u << 10)
#define CFGR_PPRE2_DIV2 (4u << 13)
#define ACR_5WS_CACHES (5u | 1u << 8 | 1u << 9 | 1u << 10) /* 5 wait states (168 MHz at 2.7-3.6 V), prefetch, I and D cache */
#define CSR_RMVF (1u << 24)
#define WAIT_LOOPS 100000u /* HSE start-up is at most a few ms; PLL lock about 100 us */
#define HSI_HZ 16000000u

static int wait_for(volatile uint32_t *reg, uint32_t mask, uint32_t want, const ks_rcc_wait *w)
{
    return ks_wait_bits(reg, mask, want, WAIT_LOOPS, w ? w->settle : 0, w ? w->ctx : 0);
}

/* QEMU 7.2's STM32 timers count at their fixed "clock-frequency", 1 GHz, whatever the RCC says */
#define QEMU_TIMER_HZ 1000000000u

ks_clocks ks_rcc_clock_init(ks_rcc_regs *rcc, volatile uint32_t *flash_acr, uint32_t hse_hz, const ks_rcc_wait *w)
{
    ks_clocks hsi = {KS_CLOCK_HSI, HSI_HZ, HSI_HZ, HSI_HZ, HSI_HZ},
              pll = {KS_CLOCK_PLL_HSI, 168000000u, 42000000u, 84000000u, 84000000u};
    if ((rcc->CR & (CR_HSION | CR_HSIRDY)) == 0) { /* the chip runs on HSI after reset: no RCC here */
        pll.source = KS_CLOCK_NO_RCC;
        pll.apb1_timer_hz = QEMU_TIMER_HZ;
        return pll;
    }
    uint32_t pllm = HSI_HZ / 1000000u, src = 0;

    if (hse_hz >= 4000000u && hse_hz <= 26000000u && hse_hz % 1000000u == 0) {
        rcc->CR |= CR_HSEON;
        if (wait_for(&rcc->CR, CR_HSERDY, CR_HSERDY, w) == 0) {
            pllm = hse_hz / 1000000u;
            src = PLLCFGR_SRC_HSE;
            pll.source = KS_CLOCK_PLL_HSE;
        } else {
            rcc->CR &= ~CR_HSEON;
        }
    }
    rcc->PLLCFGR = pllm | 336u << 6 | 0u << 16 /* P = 2 */ | src | 7u << 24;
    rcc->CR |= CR_PLLON;
    if (wait_for(&rcc->CR, CR_PLLRDY, CR_PLLRDY, w) != 0) {
        rcc->CR &= ~(CR_PLLON | CR_HSEON);
        return hsi;
    }
    *flash_acr = ACR_5WS_CACHES; /* before the clock rises */
    rcc->CFGR = CFGR_PPRE1_DIV4 | CFGR_PPRE2_DIV2 | CFGR_SW_PLL;
    if (wait_for(&rcc->CFGR, CFGR_SWS_MASK, CFGR_SWS_PLL, w) != 0) {
        rcc->CFGR = 0; /* back to HSI, no prescalers */
        rcc->CR &= ~(CR_PLLON | CR_HSEON);
        return hsi;
    }
    return pll;
}

const char *ks_clock_source_name(ks_clock_source s)
{
    switch (s) {
    case KS_CLOCK_PLL_HSE: return "PLL from HSE";
    case KS_CLOCK_PLL_HSI: return "PLL from HSI (no crystal)";
    case KS_CLOCK_HSI: return "HSI alone (no PLL)";
    case KS_CLOCK_NO_RCC: return "no RCC (an emulator)";
    }
    return "?";
}

const char *ks_rcc_reset_cause(ks_rcc_regs *rcc)
{
    static const char *const names[] = {"brown-out", "pin", "power-on", "software", "watchdog", "window watchdog",
                                        "low-power"}; /* CSR bits 25..31 */
    uint32_t csr = rcc->CSR;
    rcc->CSR |= CSR_RMVF;
    /* a power-on or brown-out reset also sets PINRSTF: the most specific cause is the highest set bit,
     * except that power-on and brown-out win over pin */
    for (int b = 31; b >= 28; b--)
        if (csr & (1u << b)) return names[b - 25];
    if (csr & (1u << 27)) return names[2];
    if (csr & (1u << 25)) return names[0];
    if (csr & (1u << 26)) return names[1];
    return "none recorded";
}
