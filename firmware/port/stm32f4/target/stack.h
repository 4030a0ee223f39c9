/* The stack's high-water mark: the reset handler fills the free SRAM below the stack with a
 * pattern (ks_stack_paint); what the stack ever used no longer holds it. */
#ifndef KS_STACK_H
#define KS_STACK_H

#include <stdint.h>

void ks_stack_paint(void);     /* from the reset handler, before main */
uint32_t ks_stack_used(void);  /* bytes below the top that were ever written */
uint32_t ks_stack_size(void);  /* bytes from the end of .noinit to the top of SRAM */

#endif
