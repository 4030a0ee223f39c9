#include "ks_cia402.h"

ks_402_state ks_402_decode(uint16_t sw)
{
    /* bit 3 (fault) decides first: x0xx 1111 is fault reaction active, every other pattern is a fault */
    if (sw & KS_402_SW_FAULT) return ((sw & 0x4Fu) == 0x0Fu) ? KS_402_FAULT_REACTION_ACTIVE : KS_402_FAULT;
    if ((sw & 0x4Fu) == 0x00u) return KS_402_NOT_READY;          /* x0xx 0000 */
    if ((sw & 0x4Fu) == 0x40u) return KS_402_SWITCH_ON_DISABLED; /* x1xx 0000 */
    switch (sw & 0x6Fu) {
    case 0x21u: return KS_402_READY_TO_SWITCH_ON;                /* x01x 0001 */
    case 0x23u: return KS_402_SWITCHED_ON;                       /* x01x 0011 */
    case 0x27u: return KS_402_OPERATION_ENABLED;                 /* x01x 0111 */
    case 0x07u: return KS_402_QUICK_STOP_ACTIVE;                 /* x00x 0111 */
    default: return KS_402_UNKNOWN;
    }
}

uint16_t ks_402_controlword(ks_402_state s, bool enable, bool fault_reset, uint16_t previous)
{
    switch (s) {
    case KS_402_SWITCH_ON_DISABLED: return enable ? KS_402_CMD_SHUTDOWN : KS_402_CMD_DISABLE_VOLTAGE;
    case KS_402_READY_TO_SWITCH_ON: return enable ? KS_402_CMD_SWITCH_ON : KS_402_CMD_DISABLE_VOLTAGE;
    case KS_402_SWITCHED_ON: return enable ? KS_402_CMD_ENABLE_OPERATION : KS_402_CMD_SHUTDOWN;
    case KS_402_OPERATION_ENABLED: return enable ? KS_402_CMD_ENABLE_OPERATION : KS_402_CMD_DISABLE_OPERATION;
    /* let the drive finish its quick stop ramp either way; it leaves on its own (option codes 1..4) */
    case KS_402_QUICK_STOP_ACTIVE: return KS_402_CMD_QUICK_STOP;
    case KS_402_FAULT:
        if (fault_reset && !(previous & KS_402_CMD_FAULT_RESET)) return KS_402_CMD_FAULT_RESET;
        return enable ? KS_402_CMD_SHUTDOWN : KS_402_CMD_DISABLE_VOLTAGE;
    /* not ready, fault reaction active: the drive ignores commands; unknown: command nothing */
    default: return KS_402_CMD_DISABLE_VOLTAGE;
    }
}

const char *ks_402_name(ks_402_state s)
{
    switch (s) {
    case KS_402_NOT_READY: return "not_ready_to_switch_on";
    case KS_402_SWITCH_ON_DISABLED: return "switch_on_disabled";
    case KS_402_READY_TO_SWITCH_ON: return "ready_to_switch_on";
    case KS_402_SWITCHED_ON: return "switched_on";
    case KS_402_OPERATION_ENABLED: return "operation_enabled";
    case KS_402_QUICK_STOP_ACTIVE: return "quick_stop_active";
    case KS_402_FAULT_REACTION_ACTIVE: return "fault_reaction_active";
    case KS_402_FAULT: return "fault";
    default: return "unknown";
    }
}
