#include "ks_systick.h"

#define CSR_ENABLE (1u << 0)
#define CSR_TICKINT (1u << 1)
#define CSR_CLKSOURCE_CPU (1u << 2)
#define COUNTER_SPAN (1u << 24)

int ks_systick_plan(ks_systick *t, uint32_t cpu_hz, uint32_t period_us, uint32_t max_subtick_us)
{
    uint64_t cycles = (uint64_t)cpu_hz * period_us;
    uint64_t longest = (uint64_t)(cpu_hz / 1000000u) * max_subtick_us;
    if (period_us == 0 || cpu_hz % 1000000u != 0 || cycles % 1000000u != 0) return -1;
    if (longest > COUNTER_SPAN) longest = COUNTER_SPAN;
    if (longest < 2u) return -1; /* a reload of 0 never interrupts */
    cycles /= 1000000u;
    for (uint64_t k = (cycles + longest - 1u) / longest; k <= KS_SYSTICK_MAX_SUBTICKS; k++) {
        if (cycles % k != 0) continue;
        *t = (ks_systick){.reload = (uint32_t)(cycles / k - 1u), .subticks = (uint32_t)k};
        return 0;
    }
    return -1;
}

void ks_systick_start(ks_systick_regs *s, const ks_systick *t)
{
    s->CSR = 0;
    s->RVR = t->reload;
    s->CVR = 0; /* any write clears it: the first interrupt comes a full sub-tick later */
    s->CSR = CSR_CLKSOURCE_CPU | CSR_TICKINT | CSR_ENABLE;
}

int ks_systick_isr(ks_systick *t)
{
    if (++t->count < t->subticks) return 0;
    t->count = 0;
    return 1;
}

