/* kinsync-stm32f405-bench: one planner period of dual_arm_13 (FK, Jacobians, network, DLS step,
 * limits) for each of the paper's methods and network settings, timed on the image itself, then each
 * of its parts on its own (target/bench_parts.c); and the sync method's period. Run in QEMU with -icount shift=0 (one instruction = 1 ns of
 * virtual time, SysTick at 168 MHz of it) by tools/bench/image_bench.py, which reads the lines below
 * and the instruction trace between ks_bench_begin and ks_bench_end (bench.h). */
#include <stdio.h>

#include "bench.h"
#include "board.h"
#include "ks_kin.h"
#include "ks_math.h"
#include "ks_planner.h"
#include "ks_robots.h"
#include "stack.h"

#define FLASH_ACR ((volatile uint32_t *)0x40023C00u)
#define STEPS 10
#define WARMUP 3

__attribute__((noinline)) void ks_bench_begin(void) { __asm volatile("" ::: "memory"); }
__attribute__((noinline)) void ks_bench_end(void) { __asm volatile("" ::: "memory"); }

/* bench.h's parts, then the rest of the period: its count less theirs, period by period */
static const char *const PART[BENCH_PARTS + 1] = {"fk", "jacobians", "dls", "limits", "rest"};

static ks_planner pl, before;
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

static int32_t median(int32_t *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
            int32_t t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return v[n / 2];
}

/* one line: what, then min, median and max of its SysTick counts over the STEPS periods */
static void report(const char *what, int32_t *v)
{
    int32_t lo = v[0], hi = v[0];
    for (int i = 1; i < STEPS; i++) {
        if (v[i] < lo) lo = v[i];
        if (v[i] > hi) hi = v[i];
    }
    char line[160];
    snprintf(line, sizeof line, "bench %s steps %d systick min %ld median %ld max %ld", what, STEPS, (long)lo,
             (long)median(v, STEPS), (long)hi);
    say(line);
}

static const char *method_name(ks_method method)
{
    return method == KS_METHOD_SYNC ? "sync" : method == KS_METHOD_SUBBASE ? "subbase" : "traditional";
}

/* STEPS periods of one method; with parts, each part of each period timed again on its own (bench_parts
 * replays the paper's methods only: the sync method reports its period alone) */
static void run(const ks_model *m, ks_method method, bool network)
{
    const bool with_parts = method != KS_METHOD_SYNC;
    float theta[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
    for (int j = 0; j < m->n_joints; j++) theta[j] = 0.5f * (m->joints[j].lower + m->joints[j].upper);
    ks_fk(m, theta, &kin);
    ks_params p;
    ks_params_default(&p);
    p.method = method;
    p.network = network;
    p.sync.group[0] = p.sync.group[1] = 1; /* the sync method: the two EEs hold one object, as in the carry */
    p.mu = 0.02f;
    p.lambda = 1e-4f;
    p.dt = 0.01f;
    ks_status st = ks_planner_init(&pl, m, &p, theta);
    int32_t period[STEPS], parts[BENCH_PARTS + 1][STEPS], part[BENCH_PARTS] = {0};
    int exact = 1;
    ks_target tg[KS_MAX_EES];
    for (int k = 0; k < WARMUP + STEPS && st == KS_OK; k++) {
        targets_at(m, k, p.dt, tg);
        if (k < WARMUP) {
            st = ks_planner_step(&pl, theta, tg, cmd);
        } else {
            int i = k - WARMUP;
            before = pl;
            uint32_t t = bench_start();
            st = ks_planner_step(&pl, theta, tg, cmd);
            period[i] = bench_stop(t);
            if (st == KS_OK && with_parts && bench_parts(&before, &pl, theta, tg, cmd, part) != 0) exact = 0;
            parts[BENCH_PARTS][i] = period[i]; /* the rest: the period less its parts */
            for (int q = 0; q < BENCH_PARTS; q++) {
                parts[q][i] = part[q];
                parts[BENCH_PARTS][i] -= part[q];
            }
        }
        for (int j = 0; j < m->n_joints; j++) theta[j] = cmd[j]; /* ideal joints */
    }
    char what[80];
    int n = snprintf(what, sizeof what, "%s network %s", method_name(method), network ? "on" : "off");
    if (st != KS_OK || !exact) {
        char line[160];
        snprintf(line, sizeof line, "bench %s stopped (%s)", what,
                 st != KS_OK ? ks_status_str(st) : "a part's output differs from the planner's");
        say(line);
        return;
    }
    report(what, period);
    for (int q = 0; q <= BENCH_PARTS && with_parts; q++) {
        snprintf(what + n, sizeof what - (size_t)n, " part %s", PART[q]);
        report(what, parts[q]);
    }
}

int main(void)
{
    ks_clocks clk = ks_rcc_clock_init(KS_RCC, FLASH_ACR, 8000000u, 0);
    ks_board_console_start(&clk);
    const ks_model *m = ks_robot_find("dual_arm_13");
    BENCH_SYSTICK->CSR = 0;
    BENCH_SYSTICK->RVR = BENCH_COUNTER_MASK; /* free-running, no interrupt: only read */
    BENCH_SYSTICK->CVR = 0;
    BENCH_SYSTICK->CSR = 5u;                 /* processor clock, enabled */
    say("bench dual_arm_13 one planner period, SysTick counts at the CPU clock");
    run(m, KS_METHOD_TRADITIONAL, false);
    run(m, KS_METHOD_TRADITIONAL, true);
    run(m, KS_METHOD_SUBBASE, false);
    run(m, KS_METHOD_SUBBASE, true);
    run(m, KS_METHOD_SYNC, false);
    char line[80];
    snprintf(line, sizeof line, "bench stack %lu of %lu bytes", (unsigned long)ks_stack_used(), (unsigned long)ks_stack_size());
    say(line);
    say("bench done");
    for (;;) __asm volatile("wfi");
}
