#include "watchdog.h"

#include <stdatomic.h>

#include "fault.h"

#define IWDG_KR (*(volatile uint32_t *)0x40003000u)
#define IWDG_PR (*(volatile uint32_t *)0x40003004u)
#define IWDG_RLR (*(volatile uint32_t *)0x40003008u)
#define KR_UNLOCK 0x5555u
#define KR_KICK 0xAAAAu
#define KR_START 0xCCCCu
#define IWDG_PR_DIV32 3u   /* 32 kHz LSI / 32: 1 ms a count */
#define IWDG_RELOAD 249u   /* 250 ms */

static uint32_t subtick_us;
/* the SysTick interrupt adds, the loop clears: relaxed, as no data rides on it; the interrupt's
 * read-add-store cannot be split by the loop, which it preempts */
static _Atomic uint32_t since_kick_us;

void ks_watchdog_start(uint32_t us)
{
    subtick_us = us;
    IWDG_KR = KR_UNLOCK;
    IWDG_PR = IWDG_PR_DIV32;
    IWDG_RLR = IWDG_RELOAD;
    IWDG_KR = KR_KICK;
    IWDG_KR = KR_START;
}

void ks_watchdog_kick(void)
{
    atomic_store_explicit(&since_kick_us, 0u, memory_order_relaxed);
    IWDG_KR = KR_KICK;
}

void ks_watchdog_tick(const uint32_t *frame)
{
    if (subtick_us == 0) return; /* not started */
    uint32_t t = atomic_load_explicit(&since_kick_us, memory_order_relaxed) + subtick_us;
    atomic_store_explicit(&since_kick_us, t, memory_order_relaxed);
    if (t >= KS_LOOP_WATCHDOG_MS * 1000u) ks_fault_reset(KS_FAULT_LOOP_STALL, frame, 15u, t / 1000u);
}
