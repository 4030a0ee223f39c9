/* The bench image's brackets (target/bench_main.c, target/bench_parts.c): each opens with the
 * trace's marker ks_bench_begin and closes with ks_bench_end, tools/bench/image_bench.py counting
 * the instructions QEMU executes between them, and reads SysTick just inside them, the image's own
 * count of the same code. */
#ifndef KS_BENCH_H
#define KS_BENCH_H

#include <stdint.h>

#include "ks_planner.h"
#include "ks_systick.h"

#define BENCH_SYSTICK ((ks_systick_regs *)0xE000E010u)
#define BENCH_COUNTER_MASK 0xFFFFFFu

/* markers for the trace: nothing but their addresses matters */
void ks_bench_begin(void);
void ks_bench_end(void);

static inline uint32_t bench_start(void)
{
    ks_bench_begin();
    return BENCH_SYSTICK->CVR;
}

/* SysTick counts since bench_start returned c0 (it counts down) */
static inline int32_t bench_stop(uint32_t c0)
{
    uint32_t c1 = BENCH_SYSTICK->CVR;
    ks_bench_end();
    return (int32_t)((c0 - c1) & BENCH_COUNTER_MASK);
}

/* the parts of a period, each timed in its own bracket, in this order */
enum { BENCH_FK, BENCH_JACOBIANS, BENCH_DLS, BENCH_LIMITS, BENCH_PARTS };

/* Times each part of the period that took the planner from before to after (ks_planner_step(after,
 * theta, tg) gave cmd) on its own, on the inputs that period saw; SysTick counts into counts.
 * Returns 0, or -1 when a part's output differs from the planner's, bit for bit: its inputs were
 * not the planner's. */
int bench_parts(const ks_planner *before, const ks_planner *after, const float *theta, const ks_target *tg,
                const float *cmd, int32_t counts[BENCH_PARTS]);

#endif
