/* The per-period planner of docs/planner.md: FK, errors, competitive network,
 * Jacobians, traditional or sub-base DLS step, integration and joint limits.
 * Pure C11, float only, no allocation: every buffer lives in ks_planner. */
#ifndef KS_PLANNER_H
#define KS_PLANNER_H

#include <stdbool.h>
#include "ks_model.h"
#include "ks_dls.h"
#include "ks_kin.h"
#include "ks_network.h"
#include "ks_segments.h"
#include "ks_sync.h"

/* The paper's two methods, and kinsync's synchrony law (ks_sync.h, docs/synchrony.md). */
typedef enum { KS_METHOD_TRADITIONAL = 0, KS_METHOD_SUBBASE = 1, KS_METHOD_SYNC = 2 } ks_method;

typedef enum {
    KS_OK = 0,
    KS_ERR_PARAMS,             /* a parameter is non-finite or out of range */
    KS_ERR_MODEL,              /* the model breaks an invariant (sizes, parent order, axes) */
    KS_ERR_FEEDBACK_NONFINITE, /* a measured joint position is NaN or infinite */
    KS_ERR_TARGET_NONFINITE,   /* a target pose (now or next) has a NaN or infinite value */
    KS_ERR_SOLVE               /* the DLS solve produced a non-finite step */
} ks_status;

/* Pose as it crosses boundaries: position (m) and rotation vector (rad). */
typedef struct {
    float p[3];
    float rv[3];
} ks_pose;

/* Target of one EE: its pose at this period's instant T and at T + dt. */
typedef struct {
    ks_pose now;
    ks_pose next;
} ks_target;

/* A target pose and its frame, kept so the pose the next period repeats is not turned into a
 * rotation again (this period's next is usually the next period's now). */
typedef struct {
    ks_pose pose[2];
    ks_frame frame[2];
    uint8_t valid; /* bit k: slot k holds a pose */
} ks_target_frames;

typedef struct {
    ks_method method;
    bool network;               /* competitive network on/off */
    float mu;                   /* per-period proportional gain k_p * dt, 0 < mu < 1 */
    float lambda;               /* DLS damping, > 0 */
    float dt;                   /* period (s) */
    float char_length;          /* L (m): position rows are divided by L, rotation rows kept */
    float subbase_gain[KS_MAX_SEGMENTS]; /* eta of each shared segment, indexed like ks_segments */
    ks_network_params net;
    ks_sync_params sync;        /* the sync method's (the network takes no part in it) */
} ks_params;

/* What one period computed, for telemetry and logs (weighted task units). The fields marked "full"
 * are report-only: computed when ks_planner.full_report is set (vel_err and ee_vel also whenever the
 * network runs, which needs them), 0 otherwise. */
typedef struct {
    float err_norm[KS_MAX_EES];   /* ||W e_i|| at the period's start */
    float vel_err[KS_MAX_EES];    /* full: w_i = ||W (v_i - tdot_i)||, 0 on the first period */
    float gain[KS_MAX_EES];       /* network gain factor g_i (1 when off or first period) */
    bool winner[KS_MAX_EES];      /* Y_i: the network raised this EE's gain */
    ks_pose ee[KS_MAX_EES];       /* full: measured EE poses (SI) */
    float ee_vel[KS_MAX_EES][6];  /* full: measured EE velocities v_i (m/s, rad/s), 0 on the first period */
    float vel_scale;              /* uniform scale applied for velocity limits (1 = none) */
    uint16_t clamped;             /* joints clamped at a position limit this period */
    float progress;               /* sync: the shared progress s after this period (1: no plan running); else 0 */
} ks_report;

typedef struct {
    const ks_model *model;
    ks_params params;
    ks_segments seg;
    float theta_cmd[KS_MAX_JOINTS];  /* last command, integrated by each step (eq. 17) */
    float theta_carry[KS_MAX_JOINTS]; /* rounding lost by theta_cmd, carried into the next step */
    ks_frame ee_prev[KS_MAX_EES];    /* EE frames of the previous period, for v_i */
    bool have_prev;
    bool full_report;                /* compute the report-only fields too (false after init) */
    ks_report report;
    ks_target_frames target_cache[KS_MAX_EES]; /* the last two target poses of each EE and their frames */
    ks_sync_state sync;              /* the sync method's plan and drive lag estimate */
    /* scratch for one period */
    ks_kin kin;
    float jw[6 * KS_MAX_EES][KS_MAX_JOINTS]; /* weighted stacked task Jacobian (ks_task_jacobian), zeroed at init */
    ks_dls_work dls;
} ks_planner;

/* Default parameters: sub-base method with the network, the paper's Table 3 and 6 values, L = 1 m. */
void ks_params_default(ks_params *params);

/* Checks every parameter is finite and in range; KS_OK or KS_ERR_PARAMS. */
ks_status ks_params_check(const ks_params *params);

/* Binds model and params, finds the segments, starts the command at theta (measured). */
ks_status ks_planner_init(ks_planner *pl, const ks_model *model, const ks_params *params, const float *theta);

/* Replaces the parameters (method, network, gains) between periods; keeps the command, the sync method
 * plans anew. */
ks_status ks_planner_set_params(ks_planner *pl, const ks_params *params);

/* Restarts integration from measured theta and forgets the previous EE poses. */
void ks_planner_reset(ks_planner *pl, const float *theta);

/* One period: measured theta and targets (one per EE) -> theta_cmd (n_joints values).
 * On any error theta_cmd is the previous command (no motion) and the status says why. */
ks_status ks_planner_step(ks_planner *pl, const float *theta, const ks_target *targets, float *theta_cmd);

/* Human-readable name of a status. */
const char *ks_status_str(ks_status s);

#endif
