#include "ks_limits.h"

#include <math.h>

static float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

float ks_limit_step(const ks_model *m, float dt, const float *prev, const float *dtheta, float *carry, float *cmd,
                    int *clamped)
{
    float scale = 1.0f;
    for (int j = 0; j < m->n_joints; j++) {
        float reach = m->joints[j].max_velocity * dt;
        if (fabsf(dtheta[j]) * scale > reach) scale = reach / fabsf(dtheta[j]);
    }
    *clamped = 0;
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint *jt = &m->joints[j];
        float reach = jt->max_velocity * dt;
        float step = scale * dtheta[j] + carry[j];
        float want = prev[j] + step;
        float q = clampf(want, jt->lower, jt->upper);
        q = clampf(q, prev[j] - reach, prev[j] + reach);
        if (q != want) (*clamped)++;
        /* without this, steps below half an ulp of theta vanish: small mu stalls a float planner */
        carry[j] = (q == want) ? step - (q - prev[j]) : 0.0f;
        cmd[j] = q;
    }
    return scale;
}
