/* kinsync-stm32f405-bench: one planner period of dual_arm_13 (FK, Jacobians, network, DLS step,
 * limits) for each method and network setting, timed on the image itself. Run in QEMU with
 * -icount shift=0 (one instruction = 1 ns of virtual time, SysTick at 168 MHz of it) by
 * tools/bench/image_bench.py, which reads the lines below and the instruction trace between
 * ks_bench_begin and ks_bench_end. */
#include <stdio.h>

#include "board.h"
#include "ks_kin.h"
#include "ks_math.h"
#include "ks_planner.h"
#include "ks_robots.h"
#include "ks_systick.h"
#include "stack.h"

#define SYSTICK ((ks_systick_regs *)0xE000E010u)
#define FLASH_ACR ((volatile uint32_t *)0x40023C00u)
#define STEPS 10
#define WARMUP 3
#define COUNTER_MASK 0xFFFFFFu

/* markers for the trace: nothing but their addresses matters */
void ks_bench_begin(void);
void ks_bench_end(void);
__attribute__((noinline)) void ks_bench_begin(void) { __asm volatile("" ::: "memory"); }
__attribute__((noinline)) void ks_bench_end(void) { __asm volatile("" ::: "memory"); }

static ks_planner pl;
static ks_kin kin;

static void say(const char *text) { ks_board_console(text, (unsigned)__builtin_strlen(text)); }

/* targets a few cm and a few degrees from where the EEs start, moving at 5 cm/s along x */
static void targets_at(const ks_model *m, int k, float dt, ks_target *tg)
{
    for (int i = 0; i < m->n_ees; i++) {
        float rv[3];
        ks_rot_log(kin.ee[i].r, rv);
        for (int s = 0; s < 2; s++) {
            ks_pose *p = s ? &tg[i].next : &tg[i].now;
            float x = 0.05f * dt * (float)(k + s);
            p->p[0] = kin.ee[i].p[0] + 0.03f + x;
            p->p[1] = kin.ee[i].p[1] - 0.02f;
            p->p[2] = kin.ee[i].p[2] + 0.02f;
            p->rv[0] = rv[0] + 0.05f;
            p->rv[1] = rv[1];
            p->rv[2] = rv[2] - 0.05f;
        }
    }
}

static uint32_t median(uint32_t *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
            uint32_t t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return v[n / 2];
}

static void run(const ks_model *m, ks_method method, bool network)
{
    float theta[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
    for (int j = 0; j < m->n_joints; j++) theta[j] = 0.5f * (m->joints[j].lower + m->joints[j].upper);
    ks_fk(m, theta, &kin);
    ks_params p;
    ks_params_default(&p);
    p.method = method;
    p.network = network;
    p.mu = 0.02f;
    p.lambda = 1e-4f;
    p.dt = 0.01f;
    ks_status st = ks_planner_init(&pl, m, &p, theta);
    uint32_t counts[STEPS];
    ks_target tg[KS_MAX_EES];
    for (int k = 0; k < WARMUP + STEPS && st == KS_OK; k++) {
        targets_at(m, k, p.dt, tg);
        if (k >= WARMUP) ks_bench_begin();
        uint32_t c0 = SYSTICK->CVR;
        st = ks_planner_step(&pl, theta, tg, cmd);
        uint32_t c1 = SYSTICK->CVR;
        if (k >= WARMUP) {
            ks_bench_end();
            counts[k - WARMUP] = (c0 - c1) & COUNTER_MASK; /* it counts down */
        }
        for (int j = 0; j < m->n_joints; j++) theta[j] = cmd[j]; /* ideal joints */
    }
    char line[160];
    if (st != KS_OK) {
        snprintf(line, sizeof line, "bench %s network %s: planner %s", method ? "subbase" : "traditional",
                 network ? "on" : "off", ks_status_str(st));
    } else {
        uint32_t lo = counts[0], hi = counts[0];
        for (int i = 1; i < STEPS; i++) {
            if (counts[i] < lo) lo = counts[i];
            if (counts[i] > hi) hi = counts[i];
        }
        snprintf(line, sizeof line, "bench %s network %s steps %d systick min %lu median %lu max %lu",
                 method ? "subbase" : "traditional", network ? "on" : "off", STEPS, (unsigned long)lo,
                 (unsigned long)median(counts, STEPS), (unsigned long)hi);
    }
    say(line);
}

int main(void)
{
    ks_clocks clk = ks_rcc_clock_init(KS_RCC, FLASH_ACR, 8000000u, 0);
    ks_board_console_start(&clk);
    const ks_model *m = ks_robot_find("dual_arm_13");
    SYSTICK->CSR = 0;
    SYSTICK->RVR = COUNTER_MASK; /* free-running, no interrupt: only read */
    SYSTICK->CVR = 0;
    SYSTICK->CSR = 5u;           /* processor clock, enabled */
    say("bench dual_arm_13 one planner period, SysTick counts at the CPU clock");
    run(m, KS_METHOD_TRADITIONAL, false);
    run(m, KS_METHOD_TRADITIONAL, true);
    run(m, KS_METHOD_SUBBASE, false);
    run(m, KS_METHOD_SUBBASE, true);
    char line[80];
    snprintf(line, sizeof line, "bench stack %lu of %lu bytes", (unsigned long)ks_stack_used(), (unsigned long)ks_stack_size());
    say(line);
    say("bench done");
    for (;;) __asm volatile("wfi");
}
