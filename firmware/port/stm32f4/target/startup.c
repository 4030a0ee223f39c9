/* Vector table and reset for the STM32F405 (RM0090 table 61: 16 core exceptions, 82 interrupts):
 * the reset handler copies .data, clears .bss, enables the FPU and calls main. */
#include <stdint.h>

extern uint32_t _stack_top, _data_load, _data_start, _data_end, _bss_start, _bss_end;
int main(void);
void ks_reset_handler(void);
void ks_default_handler(void);
void ks_systick_handler(void) __attribute__((weak, alias("ks_default_handler"))); /* main.c's, if any */

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define KS_VECTORS (16 + 82)

void ks_reset_handler(void)
{
    const uint32_t *src = &_data_load;
    for (uint32_t *dst = &_data_start; dst < &_data_end;) *dst++ = *src++;
    for (uint32_t *dst = &_bss_start; dst < &_bss_end;) *dst++ = 0;
    SCB_CPACR |= 0xFu << 20; /* CP10 and CP11 full access: the FPU, before any float instruction */
    __asm volatile("dsb\n\tisb");
    main();
    for (;;) {
    }
}

/* An exception or interrupt nobody handles: stop here (the fault record and the watchdog come later). */
void ks_default_handler(void)
{
    for (;;) {
    }
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[KS_VECTORS])(void) = {
    [0] = (void (*)(void))&_stack_top,
    [1] = ks_reset_handler,
    [2 ... 14] = ks_default_handler,
    [15] = ks_systick_handler,
    [16 ... KS_VECTORS - 1] = ks_default_handler,
};
