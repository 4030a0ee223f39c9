#include "ks_kin.h"

#include "ks_math.h"

/* Frame of a joint's own motion: rotation about its axis or translation along it. */
static void joint_motion(const ks_joint *jt, float q, ks_frame *out)
{
    ks_frame_identity(out);
    if (jt->type == KS_JOINT_PRISMATIC) {
        for (int i = 0; i < 3; i++) out->p[i] = jt->axis[i] * q;
    } else {
        float rv[3] = {jt->axis[0] * q, jt->axis[1] * q, jt->axis[2] * q};
        ks_rot_exp(rv, out->r);
    }
}

void ks_fk(const ks_model *m, const float *theta, ks_kin *k)
{
    ks_frame base, fixed, motion;
    ks_frame_identity(&base);
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint *jt = &m->joints[j];
        const ks_frame *parent = jt->parent < 0 ? &base : &k->joint[jt->parent];
        ks_frame_mul(parent, &jt->origin, &fixed);
        ks_rot_apply(fixed.r, jt->axis, k->axis[j]);
        joint_motion(jt, theta[j], &motion);
        ks_frame_mul(&fixed, &motion, &k->joint[j]);
    }
    for (int i = 0; i < m->n_ees; i++) {
        const ks_ee *ee = &m->ees[i];
        const ks_frame *parent = ee->parent < 0 ? &base : &k->joint[ee->parent];
        ks_frame_mul(parent, &ee->offset, &k->ee[i]);
    }
}

/* Column of joint j in EE i's geometric Jacobian (vx vy vz wx wy wz), j upstream of the EE. */
static void joint_column(const ks_model *m, const ks_kin *k, int i, int j, float *col)
{
    const float *z = k->axis[j];
    if (m->joints[j].type == KS_JOINT_PRISMATIC) {
        for (int r = 0; r < 3; r++) {
            col[r] = z[r];
            col[r + 3] = 0.0f;
        }
        return;
    }
    /* a revolute joint's origin does not move with its own rotation */
    const float *pe = k->ee[i].p, *pj = k->joint[j].p;
    float d[3] = {pe[0] - pj[0], pe[1] - pj[1], pe[2] - pj[2]};
    ks_cross(z, d, col);
    for (int r = 0; r < 3; r++) col[r + 3] = z[r];
}

void ks_jacobian(const ks_model *m, const ks_kin *k, int i, float jac[6][KS_MAX_JOINTS])
{
    for (int r = 0; r < 6; r++)
        for (int j = 0; j < m->n_joints; j++) jac[r][j] = 0.0f;
    for (int j = m->ees[i].parent; j >= 0; j = m->joints[j].parent) {
        float col[6];
        joint_column(m, k, i, j, col);
        for (int r = 0; r < 6; r++) jac[r][j] = col[r];
    }
}

static const uint8_t ROWS_PLANAR[3] = {0, 1, 5};
static const uint8_t ROWS_SPATIAL[6] = {0, 1, 2, 3, 4, 5};

const uint8_t *ks_task_rows(const ks_model *m) { return m->task_dim == 3 ? ROWS_PLANAR : ROWS_SPATIAL; }

void ks_task_jacobian(const ks_model *m, const ks_kin *k, float inv_len, float jw[][KS_MAX_JOINTS])
{
    const uint8_t *rows = ks_task_rows(m);
    int b = m->task_dim;
    for (int i = 0; i < m->n_ees; i++)
        for (int j = m->ees[i].parent; j >= 0; j = m->joints[j].parent) {
            float col[6];
            joint_column(m, k, i, j, col);
            for (int r = 0; r < b; r++) jw[i * b + r][j] = rows[r] < 3 ? col[rows[r]] * inv_len : col[rows[r]];
        }
}

void ks_kin_fk(const ks_model *m, const float *theta, ks_kin *k)
{
    if (m->kin)
        m->kin->fk(theta, k);
    else
        ks_fk(m, theta, k);
}

void ks_kin_task_jacobian(const ks_model *m, const ks_kin *k, float inv_len, float jw[][KS_MAX_JOINTS])
{
    if (m->kin)
        m->kin->task_jacobian(k, inv_len, jw);
    else
        ks_task_jacobian(m, k, inv_len, jw);
}
