/* The firmware control loop shared by every port (docs/firmware.md):
 * BOOT -> CONFIGURE (SDO) -> ENABLE -> READY -> RUN <-> HOLD, FAULT; one planner period per SYNC.
 * A port calls ks_app_period at each period start, ks_app_on_frame for every received frame and
 * ks_app_poll whenever ks_app_next_wakeup says; the app sends through the ks_can_tx it was given.
 * Time is a wrapping uint32_t in microseconds, the same clock for every call. */
#ifndef KS_APP_H
#define KS_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_can.h"
#include "ks_canopen.h"
#include "ks_link.h"
#include "ks_planner.h"
#include "ks_targets.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const ks_model *model;
    ks_params params;              /* planner parameters at start (the gateway may change them) */
    uint32_t period_us;            /* control period = SYNC period */
    uint32_t tpdo_deadline_us;     /* after SYNC: plan with the feedback that has arrived by then */
    uint8_t silent_periods;        /* a drive without TPDO for this many periods in a row: HOLD */
    ks_targets_limits targets;     /* stale and jump limits of object poses (timeout 1 us .. 60 s) */
    uint8_t stale_resume_periods;  /* a hold on stale poses ends by itself after this many periods of
                                      usable ones (a camera back from a drop-out); 0: only start ends it */
    ks_co_config co;               /* joint-bus timing */
    uint32_t (*clock)(void *ctx);  /* reads the clock, for the loop time; NULL: not measured */
    void *clock_ctx;
    void (*watchdog_test)(void);   /* KS_LINK_CMD_WATCHDOG_TEST: the port stops its loop; NULL: no watchdog, refused */
} ks_app_config;

typedef struct {
    uint32_t periods, overruns;    /* periods started; periods the port slept through */
    uint32_t late_plans;           /* periods planned at the deadline with feedback missing */
    uint32_t rx_unknown;           /* frames with an id nobody here handles */
    uint32_t rx_malformed;         /* frames in a known id range with a bad length or content */
    uint32_t commands, commands_refused;
    uint32_t planner_rejects;      /* planner steps that returned a non-ok status */
    uint32_t commands_blocked;     /* planner commands kept off the bus: not finite, or outside the limits */
    uint32_t poses_bad_stamp;      /* poses stamped older than the pose timeout, or as far ahead */
    uint16_t loop_time_us;         /* SYNC to RPDOs sent, last period */
    uint16_t loop_time_max_us;
} ks_app_counters;

typedef struct {
    ks_app_config cfg;
    ks_can_tx tx;
    ks_canopen co;
    ks_link_rx rx;
    ks_link_setup setup;
    ks_planner pl;
    ks_task task;
    bool init_ok;                  /* the bus manager and the planner accepted the configuration */
    bool task_ok;                  /* the task setup is complete and fits the robot */
    ks_frame_track track[KS_TARGETS_MAX_FRAMES];
    uint8_t state;                 /* KS_LINK_STATE_* */
    uint8_t reason, fault_node;    /* of the last hold or fault (KS_LINK_REASON_*, drive node) */
    uint16_t emcy_code;
    bool synced;                   /* a SYNC went out this period */
    bool planned;                  /* this period's plan is done */
    bool fault_reset;              /* the next RPDOs carry a fault reset */
    uint32_t sync_us;              /* this period's SYNC instant */
    uint8_t missing[KS_MAX_JOINTS];/* periods in a row without each drive's TPDO */
    uint8_t fresh_periods;         /* HOLD on stale poses: periods in a row with usable ones since */
    float theta[KS_MAX_JOINTS];    /* measured joint positions (last known) */
    int32_t hold[KS_MAX_JOINTS];   /* the command held outside RUN, counts */
    ks_app_counters n;
} ks_app;

/* Defaults for model at period_us: planner defaults with mu 0.02 and lambda 1e-4, 60 % deadline, HOLD after 3 silent
 * periods, poses stale after 200 ms or faster than 1 m/s / 3 rad/s, a stale hold over after 3 periods of usable
 * poses, heartbeats every 100 ms. */
void ks_app_config_default(ks_app_config *c, const ks_model *model, uint32_t period_us);

/* Starts the app: configuration of the drives begins now. */
void ks_app_init(ks_app *a, const ks_app_config *c, const ks_can_tx *tx, uint32_t now_us);

/* Period start (the SYNC instant); missed = whole periods the port slept through before it. */
void ks_app_period(ks_app *a, uint32_t now_us, uint32_t missed);

/* A received frame. */
void ks_app_on_frame(ks_app *a, const ks_can_frame *f, uint32_t now_us);

/* Time step between frames: SDO timeouts, heartbeat supervision, the feedback deadline. */
void ks_app_poll(ks_app *a, uint32_t now_us);

/* Microseconds from now until ks_app_poll is next needed: at most 1 ms while the drives are being
 * configured (SDO timeouts), else the feedback deadline or at most one period (heartbeat supervision
 * needs no finer step). */
uint32_t ks_app_next_wakeup(const ks_app *a, uint32_t now_us);

/* Leaves the drives safe: operation disabled holding position, then NMT pre-operational. */
void ks_app_shutdown(ks_app *a, uint32_t now_us);

/* One line for logs: state, reason, counters. */
void ks_app_status_line(const ks_app *a, char *buf, unsigned n);

#ifdef __cplusplus
}
#endif

#endif
