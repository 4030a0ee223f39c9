#include "stack.h"

#define PATTERN 0xA5A5A5A5u

extern uint32_t _stack_bottom, _stack_top;

void ks_stack_paint(void)
{
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t *p = &_stack_bottom; p < sp - 16; p++) *p = PATTERN; /* 64 bytes spare below this frame */
}

uint32_t ks_stack_used(void)
{
    const uint32_t *p = &_stack_bottom;
    while (p < &_stack_top && *p == PATTERN) p++;
    return (uint32_t)((uintptr_t)&_stack_top - (uintptr_t)p);
}

uint32_t ks_stack_size(void) { return (uint32_t)((uintptr_t)&_stack_top - (uintptr_t)&_stack_bottom); }
