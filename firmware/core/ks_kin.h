/* Forward kinematics and geometric Jacobians of a joint tree. */
#ifndef KS_KIN_H
#define KS_KIN_H

#include "ks_model.h"

/* Per-period kinematic state, in the base frame: every joint frame (after its motion) and axis, every EE frame.
 * A specialised fk (ks_kin_ops) turns each joint frame by a constant rotation about its origin so that the
 * axis is its z: its joint origins, axes and EE frames are ks_fk's, its joint rotations may not be. */
typedef struct ks_kin {
    ks_frame joint[KS_MAX_JOINTS];
    float axis[KS_MAX_JOINTS][3];   /* joint axis in the base frame */
    ks_frame ee[KS_MAX_EES];
} ks_kin;

/* Forward kinematics at joint positions theta (model's joint order): the generic reference. */
void ks_fk(const ks_model *m, const float *theta, ks_kin *k);

/* Geometric Jacobian of EE i from a computed ks_kin: jac[row][j], rows vx vy vz wx wy wz, zero for joints not upstream. */
void ks_jacobian(const ks_model *m, const ks_kin *k, int i, float jac[6][KS_MAX_JOINTS]);

/* The model's task rows among vx vy vz wx wy wz: all six, or x, y and wz for a planar robot (task_dim 3). */
const uint8_t *ks_task_rows(const ks_model *m);

/* Weighted stacked task Jacobian from a computed ks_kin: jw[i * task_dim + r][j] is EE i's task row r for
 * joint j (ks_task_rows), position rows times inv_len (1 / L). Writes only the entries of each EE's upstream
 * joints (a specialised one not even those that are always 0): the caller zeroes jw once per model. */
void ks_task_jacobian(const ks_model *m, const ks_kin *k, float inv_len, float jw[][KS_MAX_JOINTS]);

/* The model's own kinematics: its specialised ones (m->kin) when it has them, else ks_fk / ks_task_jacobian. */
void ks_kin_fk(const ks_model *m, const float *theta, ks_kin *k);
void ks_kin_task_jacobian(const ks_model *m, const ks_kin *k, float inv_len, float jw[][KS_MAX_JOINTS]);

#endif
