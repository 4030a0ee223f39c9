/* One simulated CiA 402 joint drive on the kinsync bus: a CiA 301 NMT slave (boot-up, pre-operational,
 * operational, stopped; reset node / communication), heartbeat producer (0x1017), expedited SDO server
 * for the objects the firmware configures, RPDO1 (controlword + target position) and TPDO1 (statusword +
 * position actual) at SYNC, the CiA 402 drive state machine, and cyclic synchronous position following
 * (first-order lag, velocity limit, encoder quantization). Fault injection: silence, stick, EMCY, fault,
 * dropped frames. Pure C11: no OS calls, no allocation; the caller passes the time in and provides the
 * frame sink. Frames use the codecs of firmware/bus/ks_cia.h; docs/jointsim.md describes the behaviour. */
#ifndef KS_JOINTSIM_DRIVE_H
#define KS_JOINTSIM_DRIVE_H

#include <stdint.h>

#include "ks_can.h"
#include "ks_model.h"
#include "ks_time.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CiA 402 drive (PDS) states */
typedef enum {
    KS_DS_NOT_READY = 0,          /* not ready to switch on (only before power-on completes) */
    KS_DS_SWITCH_ON_DISABLED,
    KS_DS_READY_TO_SWITCH_ON,
    KS_DS_SWITCHED_ON,
    KS_DS_OPERATION_ENABLED,
    KS_DS_QUICK_STOP_ACTIVE,
    KS_DS_FAULT_REACTION_ACTIVE,
    KS_DS_FAULT
} ks_drive_state;

/* Statusword bits (CiA 402 0x6041) */
#define KS_SW_READY_TO_SWITCH_ON 0x0001u
#define KS_SW_SWITCHED_ON 0x0002u
#define KS_SW_OPERATION_ENABLED 0x0004u
#define KS_SW_FAULT 0x0008u
#define KS_SW_VOLTAGE_ENABLED 0x0010u
#define KS_SW_QUICK_STOP 0x0020u      /* 1: quick stop NOT active */
#define KS_SW_SWITCH_ON_DISABLED 0x0040u
#define KS_SW_WARNING 0x0080u
#define KS_SW_REMOTE 0x0200u
#define KS_SW_INTERNAL_LIMIT 0x0800u  /* target clamped to the joint's position limits */
#define KS_SW_CSP_FOLLOWING 0x1000u   /* CSP: target position used as the position loop's input */

/* Controlword bits (CiA 402 0x6040) */
#define KS_CW_SWITCH_ON 0x0001u
#define KS_CW_ENABLE_VOLTAGE 0x0002u
#define KS_CW_QUICK_STOP 0x0004u      /* 0: quick stop */
#define KS_CW_ENABLE_OPERATION 0x0008u
#define KS_CW_FAULT_RESET 0x0080u     /* acts on its 0 -> 1 edge */

/* Objects and values */
#define KS_DRIVE_DEVICE_TYPE 0x00020192u /* 0x1000: CiA 402 servo drive */
#define KS_DRIVE_MODE_CSP 8
#define KS_MAP_CONTROLWORD 0x60400010u   /* 0x1600:01 */
#define KS_MAP_TARGET 0x607A0020u        /* 0x1600:02 */
#define KS_MAP_STATUSWORD 0x60410010u    /* 0x1A00:01 */
#define KS_MAP_POSITION 0x60640020u      /* 0x1A00:02 */
#define KS_PDO_INVALID 0x80000000u       /* COB-ID bit 31 of 0x1400:01 / 0x1800:01 */
#define KS_EMCY_FAULT_GENERIC 0x1000u    /* 0x603F after an injected fault without EMCY */

/* SDO abort codes (CiA 301) the server sends */
#define KS_SDO_ABORT_COMMAND 0x05040001u    /* client command specifier not valid (segmented, block) */
#define KS_SDO_ABORT_READ_ONLY 0x06010002u  /* attempt to write a read-only object */
#define KS_SDO_ABORT_NO_OBJECT 0x06020000u  /* object does not exist */
#define KS_SDO_ABORT_NOT_MAPPABLE 0x06040041u /* mapping other than the DBC's layout */
#define KS_SDO_ABORT_LENGTH 0x06070010u     /* data length does not match the object's */
#define KS_SDO_ABORT_NO_SUBINDEX 0x06090011u /* object exists, sub-index does not */
#define KS_SDO_ABORT_VALUE 0x06090030u      /* value range of parameter exceeded */

typedef struct {
    uint8_t node;           /* 1..KS_BUS_MAX_NODE */
    uint8_t prismatic;      /* 0: rad and KS_COUNTS_PER_RAD, 1: m and KS_COUNTS_PER_M */
    double max_velocity;    /* rad/s or m/s; <= 0: no limit */
    double lower, upper;    /* position limits, rad or m; lower >= upper: none */
    double tau;             /* first-order lag time constant, s; 0: velocity limit only */
    int32_t start_counts;   /* position at power-on, counts */
    uint16_t heartbeat_ms;  /* 0x1017 after power-on / reset (CiA 301 default 0: off) */
    uint32_t seed;          /* random stream of the drop fraction */
} ks_drive_config;

typedef struct {
    uint32_t rx;            /* frames for this drive processed (NMT, SYNC, its SDO and RPDO) */
    uint32_t rx_ignored;    /* frames for this drive not processed: malformed, wrong NMT state, PDO off */
    uint32_t rx_silenced;   /* frames for this drive not seen because it is silenced */
    uint32_t tx;            /* frames handed to the bus */
    uint32_t tx_dropped;    /* frames lost on purpose (drop fraction) */
    uint32_t tx_silenced;   /* frames not sent because silenced */
    uint32_t beats_muted;   /* heartbeats not sent because the heartbeat is muted */
    uint32_t tx_failed;     /* frames the bus refused */
    uint32_t syncs;         /* SYNCs processed */
    uint32_t sdo_aborts;    /* SDO aborts sent (or that would have been sent) */
    uint32_t target_jumps;  /* target steps faster than the velocity limit over the 0x60C2 period */
} ks_drive_stats;

/* Drive data. Callers read fields, never write them: use the functions below. */
typedef struct {
    ks_drive_config cfg;
    ks_can_tx tx;
    double counts_per_unit;
    double vmax;            /* counts/s, 0: none */
    uint8_t limited;        /* the joint has position limits: lo..hi */
    int32_t lo, hi;         /* position limits, counts */
    uint32_t now_us;        /* time of the last advance */
    /* CiA 301 */
    uint8_t nmt;            /* KS_NMT_STATE_* */
    uint16_t heartbeat_ms;  /* 0x1017 */
    ks_age heartbeat_age;   /* since the last heartbeat's due instant */
    uint32_t rpdo_cobid, tpdo_cobid;   /* 0x1400:01, 0x1800:01 */
    uint8_t rpdo_type, tpdo_type;      /* 0x1400:02, 0x1800:02 */
    uint8_t rpdo_map_n, tpdo_map_n;    /* 0x1600:00, 0x1A00:00 */
    uint32_t rpdo_map[2], tpdo_map[2]; /* 0x1600:01..02, 0x1A00:01..02 */
    uint8_t sync_count;     /* SYNCs since the last TPDO (transmission type 2..240) */
    uint8_t tpdo_sent;      /* a TPDO went out since the last reset (type 0: send on change) */
    uint16_t last_sw;
    int32_t last_pos;
    uint8_t rpdo_pending;   /* synchronous RPDO received, applied at the next SYNC */
    uint16_t pending_word;
    int32_t pending_pos;
    uint8_t error_register; /* 0x1001 */
    uint16_t error_code;    /* 0x603F */
    uint8_t error_announced;/* the active error went out as EMCY: its reset sends EMCY 0x0000 */
    uint16_t last_abort_index;
    uint8_t last_abort_sub;
    uint32_t last_abort_code;
    /* CiA 402 */
    ks_drive_state state;
    uint16_t controlword;   /* 0x6040 */
    int8_t mode;            /* 0x6060 = 0x6061 */
    uint8_t interp_value;   /* 0x60C2:01 */
    int8_t interp_index;    /* 0x60C2:02: period = value * 10^index s */
    int32_t target_raw;     /* 0x607A as last received */
    int32_t demand;         /* position the drive follows (target after limits), counts */
    uint8_t limit_active;
    double pos;             /* actual position, counts, continuous (the encoder rounds it) */
    double vel;             /* counts/s over the last advance */
    /* fault injection */
    uint8_t silenced, stuck, beat_muted;
    double drop;            /* fraction of outgoing frames lost, 0..1 */
    uint32_t rng;
    ks_drive_stats stats;
} ks_drive;

/* Fills c for joint `joint` of robot m (node joint + 1, its type, limits and velocity), lag tau, seed. */
void ks_drive_config_joint(ks_drive_config *c, const ks_model *m, int joint, double tau, uint32_t seed);

/* Powers the drive on at now_us: defaults, boot-up frame (0x700 + node, state 0), pre-operational. */
void ks_drive_init(ks_drive *d, const ks_drive_config *c, ks_can_tx tx, uint32_t now_us);

/* Advances the drive to now_us (dynamics, automatic 402 transitions, heartbeat), then handles f:
 * NMT (broadcast, to its node, or malformed), SYNC, and its own SDO request and RPDO1. Every other frame,
 * a well-formed NMT command to another node too, is not the drive's: no counter changes. */
void ks_drive_on_frame(ks_drive *d, const ks_can_frame *f, uint32_t now_us);

/* Advances the drive to now_us: CSP following, quick stop / fault reaction completion, heartbeats due.
 * Times are wrap-safe; a time before the last one is taken as no time passed. */
void ks_drive_advance(ks_drive *d, uint32_t now_us);

/* Statusword (0x6041) of the current state. */
uint16_t ks_drive_statusword(const ks_drive *d);

/* Position actual (0x6064): the position rounded to encoder counts. */
int32_t ks_drive_position(const ks_drive *d);

/* Silence on: the drive sends nothing and sees no frame (its dynamics and timers go on). */
void ks_drive_set_silence(ks_drive *d, int on);

/* Heartbeat muted: the producer keeps its phase but sends no heartbeat; everything else goes on. */
void ks_drive_set_beat_muted(ks_drive *d, int on);

/* Stick on: the position is frozen although the drive reports following. */
void ks_drive_set_stick(ks_drive *d, int on);

/* Fraction 0..1 of outgoing frames lost (clamped; NaN is 0). */
void ks_drive_set_drop(ks_drive *d, double fraction);

/* Sends EMCY (0x80 + node) with `code`; enter_fault: the drive also enters fault reaction -> FAULT.
 * Without a fault the error stays in 0x1001/0x603F (statusword warning) until ks_drive_restore. */
void ks_drive_inject_emcy(ks_drive *d, uint16_t code, int enter_fault, uint32_t now_us);

/* Fault without EMCY: fault reaction active, then FAULT; 0x603F = KS_EMCY_FAULT_GENERIC. */
void ks_drive_inject_fault(ks_drive *d, uint32_t now_us);

/* Ends silence, a muted heartbeat, stick and drop; clears a warning left by ks_drive_inject_emcy without
 * fault (EMCY 0x0000). A latched FAULT stays until the manager's fault reset. */
void ks_drive_restore(ks_drive *d, uint32_t now_us);

/* Short name of a 402 state ("SOD", "RTSO", "SO", "OE", "QSA", "FRA", "FAULT", "NRTSO"). */
const char *ks_drive_state_name(ks_drive_state s);

/* Name of an NMT state byte ("boot-up", "pre-operational", "operational", "stopped", "?"). */
const char *ks_drive_nmt_name(uint8_t nmt);

#ifdef __cplusplus
}
#endif

#endif
