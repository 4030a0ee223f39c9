/* What made the MCU reset itself, kept across the reset: a fault handler's record (HardFault,
 * MemManage, BusFault, UsageFault, NMI, an interrupt nobody handles) or the loop watchdog's (the
 * main loop stopped being kicked). The record lives in .noinit, which no reset clears; the next
 * boot reports and clears it. */
#ifndef KS_FAULT_H
#define KS_FAULT_H

#include <stdint.h>

typedef enum {
    KS_FAULT_NONE = 0,
    KS_FAULT_EXCEPTION,   /* a fault or an unhandled interrupt: exception number in `exception` */
    KS_FAULT_LOOP_STALL,  /* the loop watchdog: the main loop stopped for `stall_ms` */
} ks_fault_cause;

/* From an exception handler: records the cause and the stacked frame (r0-r3, r12, lr, pc, xpsr)
 * with the fault status registers, then resets the MCU (SCB AIRCR SYSRESETREQ). */
__attribute__((noreturn)) void ks_fault_reset(ks_fault_cause cause, const uint32_t *frame, uint32_t exception,
                                              uint32_t stall_ms);

/* At boot: when a record from before the reset is there, describes it into buf ("HardFault at pc
 * 0x... (CFSR ...)", "loop watchdog: the loop stopped 200 ms at pc 0x...") and clears it: 1;
 * else 0. */
int ks_fault_take(char *buf, unsigned n);

#endif
