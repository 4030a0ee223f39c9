/* kinsync's synchrony law, the planner's third method (docs/synchrony.md): one shared progress profile
 * for every EE, the relative pose of the EEs that hold one object as the dominant task, rotation rows
 * weighted by the object's lever arm, and each drive's lag estimated and compensated (ks_lag.h). */
#ifndef KS_SYNC_H
#define KS_SYNC_H

#include <stdbool.h>
#include <stdint.h>
#include "ks_dls.h"
#include "ks_kin.h"
#include "ks_lag.h"
#include "ks_profile.h"

typedef struct {
    ks_profile profile;
    float accel_limit;  /* joint acceleration the plan keeps within, rad/s^2 (m/s^2), > 0 */
    float speed_limit;  /* joint speed the plan keeps within, rad/s (m/s); 0: each joint's max_velocity */
    float rel_weight;   /* weight of the relative-pose rows against the object's mid pose, >= 1 */
    float lever;        /* m, > 0: the rotation rows' weight for an EE that holds nothing with another (an
                         * object's EEs: half their spacing) */
    float damping;      /* m, > 0: the DLS damping, lambda = (damping / L)^2 (the paper's lambda is for its
                         * methods): EE motions below this per rad of joint motion are damped */
    float gain;         /* share of the error corrected per period once a plan is done, (0, 1] */
    float integral;     /* once a plan is done, the summed error's weight next to the error's, [0, 1]:
                         * takes out the lag the damping leaves on a moving target (0: none) */
    float replan;       /* m: a new plan when an EE's error is this much above what the plan left */
    float arrive;       /* the error norm (as ks_report.err_norm) at which an EE has arrived, > 0: the plan
                         * ends in the period the first EE would cross it, when the rest fits that period */
    bool lag_comp;      /* compensate each drive's estimated lag */
    uint8_t group[KS_MAX_EES]; /* 0: the EE is free; EEs with the same group > 0 hold one object */
} ks_sync_params;

#define KS_SYNC_MAX_GROUP KS_MAX_EES /* groups are numbered 1..this */

typedef struct {
    bool planned;   /* a plan runs or has run to its end; false: the next period plans anew */
    ks_phase phase; /* the plan's phase (1: done) and rate */
    float e0;       /* the largest weighted EE error when it started */
    float progress; /* shared progress s(u) after this period */
    float last_step[KS_MAX_JOINTS]; /* the step each joint was last asked for (0 after a hold or reset) */
    float ff_prev[KS_MAX_EES][6];   /* each target's motion over the last period (SI), when have_ff */
    float integ[KS_DLS_MAX_ROWS];   /* the summed weighted error since the plan was done */
    bool have_ff;
    ks_lag lag;
} ks_sync_state;

/* Defaults: minimum-jerk, 15 rad/s^2, the joints' own speeds, relative rows 10x, free EEs' lever 0.3 m, damping 1 mm, gain 0.5,
 * integral 0.5, re-plan 5 mm, arrival at 1e-3, lag compensation on, every EE free. */
void ks_sync_params_default(ks_sync_params *p);

/* 1 when every field is finite and in range. */
int ks_sync_params_ok(const ks_sync_params *p, int n_ees);

/* Forgets the plan (the next period plans anew); keeps the lag estimate. */
void ks_sync_restart(ks_sync_state *s);

/* Keeps each joint's step (the motion asked of the joint, before any lag compensation) within
 * accel_limit dt^2 of its last one: the linearization turns between periods, a target jumps. */
void ks_sync_limit_accel(const ks_sync_params *p, ks_sync_state *s, int n, float dt, float *step);

/* The inputs of one period: the model, the kinematics at the measured joints, per EE the target's
 * position, the error d_err (target now - measured, SI: m and rotation vector) and the target's own
 * motion d_ff over the period (SI), the weighted task Jacobian jw (position rows / L), L's inverse and the
 * period. */
typedef struct {
    const ks_model *model;
    const float (*target_p)[3];
    const float (*d_err)[6];
    const float (*d_ff)[6];
    const float (*jw)[KS_MAX_JOINTS];
    float inv_len, dt;
} ks_sync_in;

/* The period's joint step dtheta (model's joints) towards the shared progress; 0 or -1 (solve failed). */
int ks_sync_step(const ks_sync_params *p, ks_sync_state *s, const ks_sync_in *in, ks_dls_work *dls,
                 float *dtheta);

#endif
