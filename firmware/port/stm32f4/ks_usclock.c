#include "ks_usclock.h"

#define CR1_CEN (1u << 0)
#define EGR_UG (1u << 0)

int ks_usclock_start(ks_tim_regs *t, uint32_t timer_hz)
{
    uint32_t div = timer_hz / 1000000u;
    if (div == 0 || div > 65536u || timer_hz % 1000000u != 0) return -1;
    t->CR1 = 0;
    t->PSC = div - 1u;
    t->ARR = 0xFFFFFFFFu;
    t->CNT = 0;
    t->EGR = EGR_UG; /* the prescaler takes effect at an update event */
    t->CR1 = CR1_CEN;
    return 0;
}
