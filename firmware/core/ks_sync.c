#include "ks_sync.h"

#include <math.h>
#include <string.h>

#include "ks_math.h"

#define KS_SYNC_MIN_LEVER 1e-3f   /* m: an object's lever arm below this weighs rotation as 1 mm does */
#define KS_SYNC_REPLAN_FACTOR 2.0f /* an error above twice what the plan left (plus p->replan) re-plans */

void ks_sync_params_default(ks_sync_params *p)
{
    p->profile = KS_PROFILE_MINJERK;
    p->accel_limit = 15.0f;
    p->speed_limit = 0.0f;
    p->rel_weight = 10.0f;
    p->lever = 0.3f;
    p->damping = 1e-3f;
    p->gain = 0.5f;
    p->integral = 0.2f;
    p->arrive = 1e-3f;
    p->replan = 0.005f;
    p->lag_comp = true;
    for (int i = 0; i < KS_MAX_EES; i++) p->group[i] = 0;
}

int ks_sync_params_ok(const ks_sync_params *p, int n_ees)
{
    if (p->profile != KS_PROFILE_MINJERK && p->profile != KS_PROFILE_COSINE) return 0;
    if (!(p->accel_limit > 0.0f) || !isfinite(p->accel_limit)) return 0;
    if (!(p->speed_limit >= 0.0f) || !isfinite(p->speed_limit)) return 0;
    if (!(p->rel_weight >= 1.0f) || !isfinite(p->rel_weight)) return 0;
    if (!(p->damping > 0.0f) || !isfinite(p->damping) || !(p->lever > 0.0f) || !isfinite(p->lever)) return 0;
    if (!(p->gain > 0.0f && p->gain <= 1.0f) || !(p->integral >= 0.0f && p->integral <= 1.0f)) return 0;
    if (!(p->replan > 0.0f) || !isfinite(p->replan) || !(p->arrive > 0.0f) || !isfinite(p->arrive)) return 0;
    for (int i = 0; i < KS_MAX_EES; i++)
        if (p->group[i] > KS_SYNC_MAX_GROUP || (i >= n_ees && p->group[i] != 0)) return 0;
    return 1;
}

void ks_sync_restart(ks_sync_state *s)
{
    s->planned = false;
    s->phase = (ks_phase){0.0f, 0.0f, 0.0f};
    s->progress = 0.0f;
    for (int j = 0; j < KS_MAX_JOINTS; j++) s->last_step[j] = 0.0f;
    s->have_ff = false;
    for (int r = 0; r < KS_DLS_MAX_ROWS; r++) s->integ[r] = 0.0f;
}

void ks_sync_limit_accel(const ks_sync_params *p, ks_sync_state *s, int n, float dt, float *step)
{
    const float a = p->accel_limit * dt * dt;
    for (int j = 0; j < n; j++) {
        const float lo = s->last_step[j] - a, hi = s->last_step[j] + a;
        step[j] = (step[j] < lo) ? lo : (step[j] > hi) ? hi : step[j];
        s->last_step[j] = step[j];
    }
}

/* Each EE's rotation weight against its position rows: the lever arm of the object it holds (the
 * largest distance of a member's target from the members' centroid), p->lever for a free EE. */
static void levers(const ks_sync_params *p, const ks_sync_in *in, float *lever)
{
    const int ne = in->model->n_ees;
    for (int i = 0; i < ne; i++) lever[i] = p->lever;
    for (int g = 1; g <= KS_SYNC_MAX_GROUP; g++) {
        float c[3] = {0.0f, 0.0f, 0.0f};
        int members = 0;
        for (int i = 0; i < ne; i++)
            if (p->group[i] == g) {
                for (int k = 0; k < 3; k++) c[k] += in->target_p[i][k];
                members++;
            }
        if (members < 2) continue; /* one EE alone holds nothing with another: free */
        float arm = KS_SYNC_MIN_LEVER;
        for (int k = 0; k < 3; k++) c[k] /= (float)members;
        for (int i = 0; i < ne; i++)
            if (p->group[i] == g) {
                const float d[3] = {in->target_p[i][0] - c[0], in->target_p[i][1] - c[1], in->target_p[i][2] - c[2]};
                const float r = ks_norm(d, 3);
                if (r > arm) arm = r;
            }
        for (int i = 0; i < ne; i++)
            if (p->group[i] == g) lever[i] = arm;
    }
}

/* dst += k src over len values */
static void block_axpy(float *dst, const float *src, float k, int len)
{
    for (int c = 0; c < len; c++) dst[c] = fmaf(k, src[c], dst[c]);
}

/* The object rows of each group with two or more members, in place over its members' blocks of the
 * system (rows of a[] with `cols` entries each): the first member's block becomes the members' mean
 * (the object's mid pose), every other member's its difference to the first times rel_weight. */
static void object_rows(const ks_sync_params *p, int ne, int b, float *a, int stride, int cols)
{
    for (int g = 1; g <= KS_SYNC_MAX_GROUP; g++) {
        int first = -1, members = 0;
        for (int i = 0; i < ne; i++)
            if (p->group[i] == g) {
                if (first < 0) first = i;
                members++;
            }
        if (members < 2) continue;
        for (int r = 0; r < b; r++) {
            float *f = a + (first * b + r) * stride;
            float base[KS_MAX_JOINTS];
            memcpy(base, f, (size_t)cols * sizeof *f);
            for (int c = 0; c < cols; c++) f[c] = 0.0f;
            for (int i = 0; i < ne; i++) {
                if (p->group[i] != g) continue;
                float *row = a + (i * b + r) * stride;
                block_axpy(f, row, 1.0f / (float)members, cols);
                if (i == first) continue;
                for (int c = 0; c < cols; c++) row[c] = p->rel_weight * (row[c] - base[c]);
            }
        }
    }
}

int ks_sync_step(const ks_sync_params *p, ks_sync_state *s, const ks_sync_in *in, ks_dls_work *dls,
                 float *dtheta)
{
    const ks_model *m = in->model;
    const int ne = m->n_ees, b = m->task_dim, n = m->n_joints, rows_n = ne * b;
    const uint8_t *rows = ks_task_rows(m);
    float lever[KS_MAX_EES], u[KS_DLS_MAX_ROWS], f[KS_DLS_MAX_ROWS];
    levers(p, in, lever);

    /* the weighted system: positions / L, rotations * lever / L; and each EE's error as ks_report has it */
    float e_max = 0.0f, e_report[KS_MAX_EES];
    for (int i = 0; i < ne; i++) {
        float e2 = 0.0f, r2 = 0.0f;
        for (int r = 0; r < b; r++) {
            const float w = (rows[r] < 3) ? in->inv_len : lever[i] * in->inv_len;
            const int row = i * b + r;
            u[row] = w * in->d_err[i][rows[r]];
            f[row] = w * in->d_ff[i][rows[r]];
            e2 = fmaf(u[row], u[row], e2);
            const float er = (rows[r] < 3) ? u[row] : in->d_err[i][rows[r]];
            r2 = fmaf(er, er, r2);
            const float jk = (rows[r] < 3) ? 1.0f : w; /* jw's position rows are / L already, its rotation rows not */
            for (int j = 0; j < n; j++) dls->a[row][j] = jk * in->jw[row][j];
        }
        const float e = sqrtf(e2);
        if (e > e_max) e_max = e;
        e_report[i] = sqrtf(r2);
    }
    /* a new plan when none runs or an error is well above what the plan left (the target jumped) */
    const float left = s->e0 * ks_profile_at(p->profile, 1.0f - s->phase.u);
    if (!s->planned || e_max > KS_SYNC_REPLAN_FACTOR * left + p->replan * in->inv_len) {
        s->planned = true;
        s->phase = (ks_phase){0.0f, 0.0f, 0.0f};
        s->e0 = e_max;
        for (int r = 0; r < rows_n; r++) s->integ[r] = 0.0f;
    }
    if (s->phase.u < 1.0f)
        /* the plan takes every EE to the arrival error, not to 0, so that all get there at its end
         * together (on the profile's slow tail, one that started 10x nearer would cross it periods early);
         * the rest is the gain's once the plan is done */
        for (int i = 0; i < ne; i++) {
            const float c = (e_report[i] > p->arrive) ? 1.0f - p->arrive / e_report[i] : 0.0f;
            for (int r = 0; r < b; r++) u[i * b + r] *= c;
        }
    object_rows(p, ne, b, &dls->a[0][0], KS_MAX_JOINTS, n);
    object_rows(p, ne, b, u, 1, 1);
    object_rows(p, ne, b, f, 1, 1);
    if (s->phase.u >= 1.0f && p->integral > 0.0f) {
        /* the summed error, each row's share of it at most the re-plan band: no wind-up */
        const float cap = p->replan * in->inv_len / p->integral;
        for (int r = 0; r < rows_n; r++) {
            const float i = s->integ[r] + u[r];
            s->integ[r] = (i > cap) ? cap : (i < -cap) ? -cap : i;
            u[r] = fmaf(p->integral, s->integ[r], u[r]);
        }
    }
    /* the way that is left and the target's motion, from one factorization; then the step for this
     * period's share of the way, refined */
    float x_left[KS_MAX_JOINTS], x_ff[KS_MAX_JOINTS];
    for (int r = 0; r < rows_n; r++) {
        dls->b[r] = u[r];
        dls->b2[r] = f[r];
    }
    const float lambda = (p->damping * in->inv_len) * (p->damping * in->inv_len);
    if (!(lambda > 0.0f) || ks_dls_solve_pair(dls, rows_n, n, lambda, x_left, x_ff) != 0) return -1;
    if (!ks_all_finite(x_left, n)) return -1;
    const float kappa = (s->phase.u < 1.0f) ? ks_profile_advance(p->profile, m, x_left, p->speed_limit,
                                                                  p->accel_limit, in->dt, &s->phase)
                                            : p->gain;
    for (int j = 0; j < n; j++) dtheta[j] = fmaf(kappa, x_left[j], x_ff[j]);
    for (int r = 0; r < rows_n; r++) dls->b[r] = fmaf(kappa, u[r], f[r]);
    ks_dls_refine(dls, rows_n, n, lambda, dtheta);
    s->progress = ks_profile_at(p->profile, s->phase.u);
    return 0;
}
