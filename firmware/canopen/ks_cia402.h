/* CiA 402 drive state machine, seen from the manager: statusword -> state, state -> next controlword. */
#ifndef KS_CIA402_H
#define KS_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    KS_402_NOT_READY,           /* not ready to switch on: drive initialising (automatic exit) */
    KS_402_SWITCH_ON_DISABLED,
    KS_402_READY_TO_SWITCH_ON,
    KS_402_SWITCHED_ON,
    KS_402_OPERATION_ENABLED,
    KS_402_QUICK_STOP_ACTIVE,
    KS_402_FAULT_REACTION_ACTIVE,
    KS_402_FAULT,
    KS_402_UNKNOWN              /* statusword bits 0..6 match no CiA 402 state (and bit 3 is clear) */
} ks_402_state;

/* Controlword commands (0x6040), CiA 402 command coding */
#define KS_402_CMD_DISABLE_VOLTAGE 0x0000u   /* transitions 7, 9, 10, 12 */
#define KS_402_CMD_QUICK_STOP 0x0002u        /* transitions 7, 10, 11; keeps a quick stop active */
#define KS_402_CMD_SHUTDOWN 0x0006u          /* transitions 2, 6, 8 */
#define KS_402_CMD_SWITCH_ON 0x0007u         /* transition 3 */
#define KS_402_CMD_DISABLE_OPERATION 0x0007u /* transition 5 */
#define KS_402_CMD_ENABLE_OPERATION 0x000Fu  /* transitions 4, 16 */
#define KS_402_CMD_FAULT_RESET 0x0080u       /* transition 15 on the 0 -> 1 edge of bit 7 */

#define KS_402_SW_FAULT 0x0008u             /* statusword bit 3: fault or fault reaction active */

/* The drive state a statusword reports; any statusword with bit 3 set is FAULT or FAULT_REACTION_ACTIVE. */
ks_402_state ks_402_decode(uint16_t statusword);

/* Next controlword for a drive in state s: walks to Operation Enabled when enable, down to Switch On
 * Disabled when not; in FAULT with fault_reset it sends 0x80 if the previous controlword had bit 7 clear. */
uint16_t ks_402_controlword(ks_402_state s, bool enable, bool fault_reset, uint16_t previous);

/* Short constant name of a state, for logs ("operation_enabled", ...). */
const char *ks_402_name(ks_402_state s);

#ifdef __cplusplus
}
#endif

#endif
