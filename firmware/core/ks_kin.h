/* Forward kinematics and geometric Jacobians of a joint tree. */
#ifndef KS_KIN_H
#define KS_KIN_H

#include "ks_model.h"

/* Per-period kinematic state: every joint frame (after its motion) and every EE frame, in the base frame. */
typedef struct {
    ks_frame joint[KS_MAX_JOINTS];
    float axis[KS_MAX_JOINTS][3];   /* joint axis in the base frame */
    ks_frame ee[KS_MAX_EES];
} ks_kin;

/* Forward kinematics at joint positions theta (model's joint order). */
void ks_fk(const ks_model *m, const float *theta, ks_kin *k);

/* Geometric Jacobian of EE i from a computed ks_kin: jac[row][j], rows vx vy vz wx wy wz, zero for joints not upstream. */
void ks_jacobian(const ks_model *m, const ks_kin *k, int i, float jac[6][KS_MAX_JOINTS]);

#endif
