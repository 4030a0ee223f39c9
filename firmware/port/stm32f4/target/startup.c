/* Vector table and reset for the STM32F405 (RM0090 table 61: 16 core exceptions, 82 interrupts):
 * the reset handler copies .data, clears .bss, enables the FPU and the separate fault exceptions,
 * paints the free stack (stack.c) and calls main. Every fault and every interrupt without a handler
 * goes to ks_fault_handler: the cause is recorded and the MCU resets (fault.c). */
#include <stdint.h>

#include "fault.h"
#include "stack.h"

extern uint32_t _stack_top, _data_load, _data_start, _data_end, _bss_start, _bss_end;
int main(void);
void ks_reset_handler(void);
void ks_fault_handler(void);
void ks_fault_entry(const uint32_t *frame, uint32_t ipsr);
/* the handlers an image defines (main.c, bus_*.c); the others stay at the default */
#define KS_HANDLER(name) void name(void) __attribute__((weak, alias("ks_fault_handler")))
KS_HANDLER(ks_systick_handler);
KS_HANDLER(ks_can1_tx_handler);
KS_HANDLER(ks_can1_rx0_handler);
KS_HANDLER(ks_usart1_handler);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_SHCSR (*(volatile uint32_t *)0xE000ED24u)
#define SCB_CCR (*(volatile uint32_t *)0xE000ED14u)
#define SHCSR_FAULTS_ENABLED (1u << 16 | 1u << 17 | 1u << 18) /* MemManage, BusFault, UsageFault */
#define CCR_DIV_0_TRP (1u << 4)
#define KS_VECTORS (16 + 82)

void ks_reset_handler(void)
{
    const uint32_t *src = &_data_load;
    for (uint32_t *dst = &_data_start; dst < &_data_end;) *dst++ = *src++;
    for (uint32_t *dst = &_bss_start; dst < &_bss_end;) *dst++ = 0;
    SCB_CPACR |= 0xFu << 20; /* CP10 and CP11 full access: the FPU, before any float instruction */
    __asm volatile("dsb\n\tisb");
    SCB_SHCSR |= SHCSR_FAULTS_ENABLED; /* each fault its own exception, not all escalated to HardFault */
    SCB_CCR |= CCR_DIV_0_TRP;          /* an integer division by zero is a fault, not a silent 0 */
    ks_stack_paint();
    main();
    for (;;) {
    }
}

/* A fault, or an exception or interrupt nobody handles: the stacked frame (main stack or process
 * stack, by EXC_RETURN bit 2) and the exception number go to ks_fault_entry. */
__attribute__((naked)) void ks_fault_handler(void)
{
    __asm volatile("tst lr, #4\n\t"
                   "ite eq\n\t"
                   "mrseq r0, msp\n\t"
                   "mrsne r0, psp\n\t"
                   "mrs r1, ipsr\n\t"
                   "b ks_fault_entry");
}

void ks_fault_entry(const uint32_t *frame, uint32_t ipsr) { ks_fault_reset(KS_FAULT_EXCEPTION, frame, ipsr & 0x1FFu, 0); }

__attribute__((section(".isr_vector"), used)) static void (*const vectors[KS_VECTORS])(void) = {
    [0] = (void (*)(void))&_stack_top,
    [1] = ks_reset_handler,
    [2 ... 14] = ks_fault_handler,
    [15] = ks_systick_handler,
    [16 ... 16 + 18] = ks_fault_handler,
    [16 + 19] = ks_can1_tx_handler, /* interrupt numbers: RM0090 table 61 */
    [16 + 20] = ks_can1_rx0_handler,
    [16 + 21 ... 16 + 36] = ks_fault_handler,
    [16 + 37] = ks_usart1_handler,
    [16 + 38 ... KS_VECTORS - 1] = ks_fault_handler,
};
