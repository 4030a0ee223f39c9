#include "fault.h"

#include <stdio.h>

#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)
#define SCB_MMFAR (*(volatile uint32_t *)0xE000ED34u)
#define SCB_BFAR (*(volatile uint32_t *)0xE000ED38u)
#define SCB_AIRCR (*(volatile uint32_t *)0xE000ED0Cu)
#define AIRCR_SYSRESETREQ (0x05FAu << 16 | 1u << 2)
#define MAGIC 0x6B734654u /* "ksFT" */

typedef struct {
    uint32_t magic;
    uint32_t cause, exception, stall_ms;
    uint32_t pc, lr, xpsr;
    uint32_t cfsr, hfsr, mmfar, bfar;
    uint32_t check; /* the words above summed with MAGIC: a record that is not garbage */
} fault_record;

__attribute__((section(".noinit"))) static fault_record rec;

static uint32_t checksum(const fault_record *r)
{
    const uint32_t *w = (const uint32_t *)r;
    uint32_t s = MAGIC;
    for (unsigned i = 0; i < sizeof *r / 4u - 1u; i++) s = s * 31u + w[i];
    return s;
}

void ks_fault_reset(ks_fault_cause cause, const uint32_t *frame, uint32_t exception, uint32_t stall_ms)
{
    rec = (fault_record){.magic = MAGIC, .cause = cause, .exception = exception, .stall_ms = stall_ms,
                         .pc = frame[6], .lr = frame[5], .xpsr = frame[7], .cfsr = SCB_CFSR, .hfsr = SCB_HFSR,
                         .mmfar = SCB_MMFAR, .bfar = SCB_BFAR};
    rec.check = checksum(&rec);
    __asm volatile("dsb");
    SCB_AIRCR = AIRCR_SYSRESETREQ;
    __asm volatile("dsb");
    for (;;) {
    }
}

static const char *exception_name(uint32_t n)
{
    static const char *const names[] = {"", "reset", "NMI", "HardFault", "MemManage", "BusFault", "UsageFault"};
    return n < sizeof names / sizeof names[0] ? names[n] : n >= 16u ? "unhandled interrupt" : "unexpected exception";
}

int ks_fault_take(char *buf, unsigned n)
{
    if (rec.magic != MAGIC || rec.check != checksum(&rec)) return 0;
    if (rec.cause == KS_FAULT_LOOP_STALL)
        snprintf(buf, n, "loop watchdog: the main loop stopped %lu ms at pc 0x%08lx", (unsigned long)rec.stall_ms,
                 (unsigned long)rec.pc);
    else
        snprintf(buf, n, "%s %lu at pc 0x%08lx lr 0x%08lx (CFSR 0x%08lx HFSR 0x%08lx MMFAR 0x%08lx BFAR 0x%08lx)",
                 exception_name(rec.exception), (unsigned long)rec.exception, (unsigned long)rec.pc,
                 (unsigned long)rec.lr, (unsigned long)rec.cfsr, (unsigned long)rec.hfsr, (unsigned long)rec.mmfar,
                 (unsigned long)rec.bfar);
    rec.magic = 0;
    return 1;
}
