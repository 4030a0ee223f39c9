/* Host link (gateway <-> firmware on the joint bus, ids 0x680..0x6A3): frame codecs exactly as
 * firmware/bus/kinsync.dbc lays them out, the receiver's pose reassembly and the task-setup
 * accumulator. C11, float only, no allocation, no recursion, no OS; the gateway and the test
 * tools (C/C++) use the same code for the other direction.
 *
 * Encoders return 0, or -1 for a value the frame cannot carry, and then leave the frame(s)
 * untouched: a non-finite float, a scaled value whose rounded raw value is outside the signal's
 * range, or an enumerated field above its DBC maximum. Scaled values are rounded to nearest, ties
 * away from zero, computed exactly from the float (never wrapped, never saturated).
 * Decoders return 0, or -1 for a frame with another id or another DLC; they do not judge values
 * (NaN floats, unknown commands pass through): consumers do (ks_link_command_check, ks_link_setup). */
#ifndef KS_LINK_H
#define KS_LINK_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_LINK_DLC 8             /* every host-link frame carries 8 bytes */
#define KS_LINK_MAX_FRAMES 8      /* object frame ids 0..KS_LINK_MAX_FRAMES-1 */
#define KS_LINK_MAX_EES 8         /* EEs of one task (the app checks KS_MAX_EES <= this) */
#define KS_LINK_POS_SCALE 1000000 /* LINK_POSE_* position: int32 raw per m (LSB 1e-6 m) */
#define KS_LINK_ROT_SCALE 10000   /* LINK_POSE_* rotation-vector component: int16 raw per rad (LSB 1e-4 rad) */
#define KS_LINK_GAIN_SCALE 100000 /* FW_EE GainExcess = gain - 1: uint16 raw per unit (LSB 1e-5), gain 1 .. 1.65535 */
#define KS_LINK_GAIN_MAX 1.65535f /* the largest gain FW_EE carries */

/* LINK_COMMAND.Command */
enum {
    KS_LINK_CMD_START = 1,
    KS_LINK_CMD_STOP = 2,
    KS_LINK_CMD_HOLD = 3,
    KS_LINK_CMD_FAULT_RESET = 4,
    KS_LINK_CMD_SET_MODE = 5,  /* Method, Network */
    KS_LINK_CMD_SET_PARAM = 6, /* Param, Value */
    KS_LINK_CMD_WATCHDOG_TEST = 7 /* stop the loop to prove the watchdog resets it (not in RUN or HOLD) */
};
/* LINK_COMMAND.Param (KS_LINK_CMD_SET_PARAM) */
enum { KS_LINK_PARAM_MU = 1, KS_LINK_PARAM_LAMBDA = 2, KS_LINK_PARAM_SUBBASE_GAIN = 3, KS_LINK_PARAM_NETWORK_ETA = 4 };
/* LINK_COMMAND.Method and FW_STATUS.Method (= ks_method of the core) */
enum { KS_LINK_METHOD_TRADITIONAL = 0, KS_LINK_METHOD_SUBBASE = 1 };
/* FW_STATUS.State */
enum {
    KS_LINK_STATE_BOOT = 0,
    KS_LINK_STATE_CONFIGURE = 1,
    KS_LINK_STATE_ENABLE = 2,
    KS_LINK_STATE_READY = 3,
    KS_LINK_STATE_RUN = 4,
    KS_LINK_STATE_HOLD = 5,
    KS_LINK_STATE_FAULT = 6
};
/* FW_STATUS.Reason and FW_FAULT.Reason */
enum {
    KS_LINK_REASON_NONE = 0,
    KS_LINK_REASON_DRIVE_SILENT = 1,
    KS_LINK_REASON_HEARTBEAT_LOST = 2,
    KS_LINK_REASON_DRIVE_FAULT = 3,
    KS_LINK_REASON_EMCY = 4,
    KS_LINK_REASON_TARGET_STALE = 5,
    KS_LINK_REASON_TARGET_INVALID = 6,
    KS_LINK_REASON_PLANNER_ERROR = 7,
    KS_LINK_REASON_CONFIG_FAILED = 8,
    KS_LINK_REASON_COMMAND = 9,
    KS_LINK_REASON_TASK_MISSING = 10
};
/* Parts of one object pose: frame id KS_ID_LINK_POSE_X + part */
enum { KS_LINK_PART_X = 0, KS_LINK_PART_Y = 1, KS_LINK_PART_Z = 2, KS_LINK_PART_STAMP = 3, KS_LINK_N_PARTS = 4 };
/* LINK_TASK.Field: grasp offset of the EE in its object frame */
enum {
    KS_LINK_FIELD_X = 0, KS_LINK_FIELD_Y, KS_LINK_FIELD_Z,   /* m */
    KS_LINK_FIELD_RX, KS_LINK_FIELD_RY, KS_LINK_FIELD_RZ,    /* rad, rotation vector */
    KS_LINK_N_FIELDS
};

/* The DBC's VAL_ name of a value ("start", "run", "drive_silent"...), or "unknown". */
const char *ks_link_cmd_name(unsigned v);
const char *ks_link_param_name(unsigned v);
const char *ks_link_state_name(unsigned v);
const char *ks_link_reason_name(unsigned v);

/* LINK_COMMAND (0x680) */
typedef struct {
    uint8_t command;  /* KS_LINK_CMD_* */
    uint8_t method;   /* set_mode: KS_LINK_METHOD_* (0..1) */
    uint8_t network;  /* set_mode: competitive network off/on (0..1) */
    uint8_t param;    /* set_param: KS_LINK_PARAM_* */
    float value;      /* set_param: the new value (float32 on the wire) */
} ks_link_command;

/* LINK_TASK (0x681): one field of one EE's task setup */
typedef struct {
    uint8_t ee;       /* EE index, < n_ees */
    uint8_t frame_id; /* object frame the EE follows */
    uint8_t field;    /* KS_LINK_FIELD_* (0..5) */
    uint8_t n_ees;    /* EEs in the task */
    float value;      /* grasp offset component (m or rad, float32 on the wire) */
} ks_link_task;

/* One part of an object pose (LINK_POSE_X/_Y/_Z/_STAMP, 0x690..0x693) */
typedef struct {
    uint8_t part;       /* KS_LINK_PART_* */
    uint8_t seq;        /* pose sequence counter, the same on all four parts */
    uint8_t frame_id;   /* object frame id */
    float pos;          /* X/Y/Z: position on that axis (m, LSB 1e-6, +-2147.48) */
    float rot;          /* X/Y/Z: rotation-vector component (rad, LSB 1e-4, -3.2768 .. 3.2767) */
    uint32_t stamp_us;  /* STAMP: capture time in firmware time (us, wraps) */
    uint8_t quality;    /* STAMP: 0..255 */
    uint8_t flags;      /* STAMP */
} ks_link_pose_part;

/* A complete object pose */
typedef struct {
    uint8_t frame_id, seq;
    float p[3];         /* position (m) */
    float rv[3];        /* rotation vector (rad) */
    uint32_t stamp_us;
    uint8_t quality, flags;
} ks_link_pose;

/* FW_STATUS (0x6A0), once per period */
typedef struct {
    uint8_t state;        /* KS_LINK_STATE_* (0..6) */
    uint8_t reason;       /* KS_LINK_REASON_* of the last hold or fault */
    uint8_t fault_node;   /* drive node of that reason, 0 none */
    bool method_subbase;  /* sub-base method (else traditional) */
    bool network;         /* competitive network on */
    bool task_ready;      /* the task setup is complete */
    uint32_t time_us;     /* firmware clock at this period's SYNC (wraps) */
} ks_link_status;

/* FW_EE (0x6A1), per EE once per period */
typedef struct {
    uint8_t ee;
    bool winner;          /* the network raised this EE's gain */
    float gain;           /* network gain factor, 1 .. 1.65535 on the wire (as gain - 1, LSB 1e-5) */
    float err_norm;       /* weighted error norm (float32 on the wire) */
} ks_link_ee;

/* FW_LOOP (0x6A2) */
typedef struct {
    uint16_t loop_time_us, overruns, rx_dropped, poses_dropped;
} ks_link_loop;

/* FW_FAULT (0x6A3), when a hold or fault happens */
typedef struct {
    uint8_t reason;       /* KS_LINK_REASON_* */
    uint8_t node;         /* drive node, 0 none */
    uint16_t emcy_code;   /* EMCY error code, 0 none */
    uint32_t detail;      /* the firmware's period counter when it happened */
} ks_link_fault;

/* LINK_COMMAND: -1 if method or network > 1 or value non-finite. */
int ks_link_enc_command(ks_can_frame *f, const ks_link_command *c);
/* LINK_COMMAND: -1 for another id or DLC. */
int ks_link_dec_command(const ks_can_frame *f, ks_link_command *c);
/* 0 when the firmware can act on c: a known command; set_mode with method and network 0..1;
 * set_param with a known param and a finite value. -1 otherwise (count it, drop it). */
int ks_link_command_check(const ks_link_command *c);

/* LINK_TASK: -1 if field > 5 or value non-finite. */
int ks_link_enc_task(ks_can_frame *f, const ks_link_task *t);
/* LINK_TASK: -1 for another id or DLC. */
int ks_link_dec_task(const ks_can_frame *f, ks_link_task *t);

/* One pose part (id from p->part): -1 if part > 3, or pos or rot non-finite or out of range. */
int ks_link_enc_pose_part(ks_can_frame *f, const ks_link_pose_part *p);
/* One pose part: -1 for an id outside 0x690..0x693 or another DLC. */
int ks_link_dec_pose_part(const ks_can_frame *f, ks_link_pose_part *p);
/* A whole pose: LINK_POSE_X, _Y, _Z, _STAMP in out[0..3] (send in this order); -1 (nothing
 * written) if any position or rotation component is non-finite or out of range. */
int ks_link_enc_pose(ks_can_frame out[4], const ks_link_pose *p);

/* FW_STATUS: -1 if state > 6. */
int ks_link_enc_status(ks_can_frame *f, const ks_link_status *s);
/* FW_STATUS: -1 for another id or DLC. */
int ks_link_dec_status(const ks_can_frame *f, ks_link_status *s);
/* FW_EE: -1 if gain or err_norm is non-finite or gain rounds outside 1 .. 1.65535. */
int ks_link_enc_ee(ks_can_frame *f, const ks_link_ee *e);
/* FW_EE: -1 for another id or DLC. */
int ks_link_dec_ee(const ks_can_frame *f, ks_link_ee *e);
/* FW_LOOP: always 0. */
int ks_link_enc_loop(ks_can_frame *f, const ks_link_loop *l);
/* FW_LOOP: -1 for another id or DLC. */
int ks_link_dec_loop(const ks_can_frame *f, ks_link_loop *l);
/* FW_FAULT: always 0. */
int ks_link_enc_fault(ks_can_frame *f, const ks_link_fault *x);
/* FW_FAULT: -1 for another id or DLC. */
int ks_link_dec_fault(const ks_can_frame *f, ks_link_fault *x);

/* ---- Pose reassembly (receiver side) ----
 * Per object frame id: a pose is complete when X, Y, Z, STAMP arrive in this order with one seq.
 * - an X always starts a new pose; a pose still being assembled is dropped (partial);
 * - a Y, Z or STAMP that does not continue the pose being assembled (nothing assembled, another
 *   seq, or not the next part) is dropped (out_of_order), and so is that pose (partial);
 * - a pose-id frame with DLC != 8 is dropped (malformed), one with frame id >= KS_LINK_MAX_FRAMES
 *   (bad_frame_id); neither touches a pose being assembled.
 * Seq values need not increase and stamps are not judged: the app checks freshness. */
typedef struct {
    ks_link_pose building;   /* the pose being assembled */
    uint8_t next_part;       /* part expected next; 0: none being assembled */
    uint8_t n_held;          /* complete poses held: 0, 1 or 2 */
    uint32_t n_complete;     /* poses completed for this frame id (wraps): changes when a new one lands */
    ks_link_pose last[2];    /* [0] the newest complete pose, [1] the one before */
} ks_link_rx_slot;

typedef struct {
    ks_link_rx_slot slot[KS_LINK_MAX_FRAMES];
    uint32_t complete;       /* poses completed */
    uint32_t partial;        /* incomplete poses dropped */
    uint32_t out_of_order;   /* parts dropped: out of order, without their X, or with another seq */
    uint32_t bad_frame_id;   /* parts dropped: frame id >= KS_LINK_MAX_FRAMES */
    uint32_t malformed;      /* parts dropped: DLC != 8 */
} ks_link_rx;

/* Empties every slot and zeroes the counters. */
void ks_link_rx_init(ks_link_rx *rx);
/* Feeds one received frame: 1 when it completed a pose, 0 when consumed (part stored or
 * dropped and counted), -1 when its id is not a pose id (not consumed, nothing counted). */
int ks_link_rx_frame(ks_link_rx *rx, const ks_can_frame *f);
/* The newest complete pose of frame_id (age 0) or the one before it (age 1), or NULL. */
const ks_link_pose *ks_link_rx_pose(const ks_link_rx *rx, uint8_t frame_id, unsigned age);
/* Drop events so far: partial + out_of_order + bad_frame_id + malformed (for FW_LOOP.PosesDropped). */
uint32_t ks_link_rx_dropped(const ks_link_rx *rx);

/* ---- Task-setup accumulator (LINK_TASK) ----
 * Ready when all 6 fields of each of the n_ees EEs are present. A frame is refused (counted,
 * nothing else changes) for: DLC != 8, n_ees 0 or > KS_LINK_MAX_EES, ee >= n_ees, field > 5,
 * frame id >= KS_LINK_MAX_FRAMES, a non-finite value. An accepted frame whose n_ees differs from
 * the task's starts a new task (resets); one that names another frame id for its EE than that
 * EE's earlier fields clears that EE's fields first (frame_changes): offsets are per object frame. */
typedef struct {
    uint8_t frame_id;    /* object frame this EE follows */
    uint8_t have;        /* bit f set: field f received */
    float grasp[KS_LINK_N_FIELDS]; /* grasp offset in the object frame: x y z (m), rx ry rz (rad) */
} ks_link_setup_ee;

typedef struct {
    uint8_t n_ees;       /* EEs of the task (0: no frame accepted yet) */
    bool ready;          /* every field of every EE present */
    uint32_t version;    /* +1 on each accepted frame: a task changed while running is visible */
    ks_link_setup_ee ee[KS_LINK_MAX_EES];
    uint32_t accepted, resets, frame_changes;
    /* refused frames */
    uint32_t malformed, bad_n_ees, bad_ee, bad_field, bad_frame_id, bad_value;
} ks_link_setup;

/* Empty task (n_ees 0, not ready), counters zeroed. */
void ks_link_setup_init(ks_link_setup *s);
/* Feeds one received frame: 1 when accepted and the task is ready, 0 when consumed otherwise
 * (stored, or refused and counted), -1 when its id is not LINK_TASK (nothing counted). */
int ks_link_setup_frame(ks_link_setup *s, const ks_can_frame *f);
/* Frames refused so far (the sum of the bad_* counters and malformed). */
uint32_t ks_link_setup_refused(const ks_link_setup *s);

#ifdef __cplusplus
}
#endif

#endif
