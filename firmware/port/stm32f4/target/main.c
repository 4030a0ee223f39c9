/* kinsync-stm32f405: the firmware/app control loop on the MCU. Clock tree, console banner (reset
 * cause, clock, bus, robot, rate), the period from SysTick (1 ms sub-ticks wake the loop for its
 * deadlines), the microsecond clock from TIM2, the bus from board.h, then the same calls as the
 * posix port: frames to ks_app_on_frame, ks_app_period at each period start (the past periods'
 * SYNC and RPDOs dropped from the bus's queue first), ks_app_poll; a status line each second; the
 * watchdogs kicked every pass. */
#include <stdio.h>

#include "board.h"
#include "ks_app.h"
#include "ks_robots.h"
#include "ks_shared_count.h"
#include "ks_systick.h"
#include "ks_time.h"
#include "ks_usclock.h"
#include "fault.h"
#include "stack.h"
#include "watchdog.h"

#ifndef KS_HSE_HZ
#define KS_HSE_HZ 8000000u /* the board's crystal; make firmware HSE_HZ=... for another */
#endif
#ifndef KS_RATE_HZ
#define KS_RATE_HZ 100u
#endif
#ifndef KS_ROBOT
#define KS_ROBOT "dual_arm_13"
#endif
#ifndef KS_SILENT_PERIODS
#define KS_SILENT_PERIODS 0u /* HOLD when a drive's feedback is missing this many periods; 0: the app's default */
#endif
#ifndef KS_POSE_TIMEOUT_MS
#define KS_POSE_TIMEOUT_MS 0u /* an object pose older than this at a SYNC is stale; 0: the app's default */
#endif
#ifndef KS_DEADLINE_PERCENT
#define KS_DEADLINE_PERCENT 0u /* of the period: plan with the feedback in by then; 0: the app's default */
#endif

#define FLASH_ACR ((volatile uint32_t *)0x40023C00u)
#define SYSTICK ((ks_systick_regs *)0xE000E010u)
#define TIM2 ((ks_tim_regs *)0x40000000u)
#define PERIOD_US (1000000u / KS_RATE_HZ)
#define SUBTICK_US 1000u
#define STATUS_EVERY_US 1000000u

static ks_systick tick;
static ks_shared_count periods; /* counted by the SysTick interrupt */
static ks_app app;

/* SysTick: the stacked frame goes along, for the loop watchdog's record of where the loop was */
void ks_systick_handler(void);
void ks_systick_tick(const uint32_t *frame);
__attribute__((naked)) void ks_systick_handler(void) { __asm volatile("mrs r0, msp\n\tb ks_systick_tick"); }
void ks_systick_tick(const uint32_t *frame)
{
    ks_watchdog_tick(frame);
    if (ks_systick_isr(&tick)) ks_shared_count_add(&periods, 1u);
}

static volatile int stall_requested; /* KS_LINK_CMD_WATCHDOG_TEST */
static void watchdog_test(void) { stall_requested = 1; }

static uint32_t now_us(void) { return ks_usclock_now(TIM2); }

static uint32_t app_clock(void *ctx)
{
    (void)ctx;
    return now_us();
}

static void say(const char *text)
{
    char line[360];
    int n = snprintf(line, sizeof line, "kinsync-stm32f405: %s", text);
    ks_board_console(line, n < (int)sizeof line ? (unsigned)n : sizeof line - 1u);
}

/* Stops here, telling why each second: nothing can run without a period or a bus. */
static void halt(const char *why)
{
    for (uint32_t told = ks_shared_count_get(&periods) - 1000u;;) {
        ks_watchdog_kick(); /* stopped on purpose: no reset loop */
        uint32_t p = ks_shared_count_get(&periods);
        if (p - told >= KS_RATE_HZ) {
            told = p;
            say(why);
        }
        __asm volatile("wfi");
    }
}

static void sleep_until_interrupt_if_idle(uint32_t seen)
{
    __asm volatile("cpsid i" ::: "memory");
    if (ks_shared_count_get(&periods) == seen && ks_board_bus_idle())
        __asm volatile("wfi"); /* a pending interrupt still wakes it */
    __asm volatile("cpsie i" ::: "memory");
}

int main(void)
{
    static char fault[160];
    const char *reset = ks_rcc_reset_cause(KS_RCC); /* read, and cleared, in any case */
    if (ks_fault_take(fault, sizeof fault)) reset = fault;
    ks_clocks clk = ks_rcc_clock_init(KS_RCC, FLASH_ACR, KS_HSE_HZ, 0);
    ks_board_console_start(&clk);
    char text[320];
    snprintf(text, sizeof text, "boot (reset: %s; clock: %s, %lu MHz)", reset, ks_clock_source_name(clk.source),
             (unsigned long)(clk.sysclk_hz / 1000000u));
    say(text);
    const ks_model *model = ks_robot_find(KS_ROBOT);
    if (!model) halt("no robot " KS_ROBOT " built in");
    if (ks_systick_plan(&tick, clk.sysclk_hz, PERIOD_US, SUBTICK_US) != 0) halt("no SysTick period for this clock");
    KS_RCC->APB1ENR |= 1u << 0; /* TIM2 */
    if (ks_usclock_start(TIM2, clk.apb1_timer_hz) != 0) halt("no microsecond clock from this timer clock");
    ks_systick_start(SYSTICK, &tick);
    ks_watchdog_start(PERIOD_US / tick.subticks);
    const char *why = "";
    if (ks_board_bus_start(&clk, &why) != 0) halt(why);
    snprintf(text, sizeof text, "%s on %s at %u Hz", model->name, ks_board_bus_name, KS_RATE_HZ);
    say(text);
    if (!ks_board_bus_open()) say("waiting for the host to open the channel");
    while (!ks_board_bus_open()) {
        ks_watchdog_kick();
        sleep_until_interrupt_if_idle(ks_shared_count_get(&periods));
    }

    ks_app_config cfg;
    ks_app_config_default(&cfg, model, PERIOD_US);
    if (KS_SILENT_PERIODS) cfg.silent_periods = (uint8_t)KS_SILENT_PERIODS;
    if (KS_DEADLINE_PERCENT) cfg.tpdo_deadline_us = PERIOD_US / 100u * KS_DEADLINE_PERCENT;
    if (KS_POSE_TIMEOUT_MS) cfg.targets.timeout_us = KS_POSE_TIMEOUT_MS * 1000u;
    cfg.clock = app_clock;
    cfg.watchdog_test = watchdog_test;
    const ks_can_tx tx = {ks_board_bus_send, 0};
    ks_app_init(&app, &cfg, &tx, now_us());
    say("bus open: configuring the drives");
    uint32_t seen = ks_shared_count_get(&periods);
    ks_age since_status; /* a status line each second */
    ks_age_restart(&since_status, now_us(), 0);
    for (;;) {
        ks_can_frame f;
        while (ks_board_bus_recv(&f)) ks_app_on_frame(&app, &f, now_us());
        uint32_t p = ks_shared_count_get(&periods);
        if (p != seen) {
            ks_board_bus_new_period(); /* first: the app's frames from here on are the new period's */
            ks_app_period(&app, now_us(), p - seen - 1u); /* more than one: the loop slept through some */
            seen = p;
        }
        uint32_t now = now_us();
        ks_app_poll(&app, now);
        ks_board_bus_poll(now);
        if (ks_age_reached(&since_status, now, STATUS_EVERY_US)) {
            ks_age_restart(&since_status, now, 0);
            ks_app_status_line(&app, text, sizeof text);
            say(text);
            ks_board_bus_status(text, sizeof text);
            say(text);
            snprintf(text, sizeof text, "stack %lu of %lu bytes used", (unsigned long)ks_stack_used(),
                     (unsigned long)ks_stack_size());
            say(text);
        }
        if (stall_requested) {
            say("watchdog test: the loop stops here");
            for (;;) {
            }
        }
        ks_watchdog_kick();
        sleep_until_interrupt_if_idle(seen);
    }
}
