/* The parts of one planner period (bench.h), each re-run on its own with what that period's
 * ks_planner_step used: the model's FK (ks_kin_fk: the specialised one) on its theta, its weighted task
 * Jacobian (ks_kin_task_jacobian) on that FK, ks_dls_solve on the
 * systems it solved, ks_limit_step on its previous command and carry and the step those solves give.
 * Each output is compared with the planner's, bit for bit. */
#include <string.h>

#include "bench.h"
#include "ks_limits.h"

#define SYSTEMS 3 /* DLS systems in a period: the traditional method's one, a sub-base one per segment with EEs (dual_arm_13: 3) */

typedef struct {
    ks_dls_work w;
    int rows, cols;
    const uint8_t *joints; /* the model's joint of each column; NULL: column j is joint j */
    float x[KS_MAX_JOINTS];
} dls_system;

static ks_kin kin;
static float jw[6 * KS_MAX_EES][KS_MAX_JOINTS]; /* one model: where no joint is upstream it stays 0, as the planner's */
static ks_planner trial;
static dls_system sys[SYSTEMS];

/* The period's DLS systems, as ks_planner.c built them, into sys: how many, or -1. The traditional
 * method's stacked system is still in after->dls. The sub-base method overwrites the planner's dls
 * segment by segment, so segment s's is left there by the planner itself: the same period replayed
 * from before with the segment list cut after s. */
static int systems(const ks_planner *before, const ks_planner *after, const float *theta, const ks_target *tg)
{
    const ks_model *m = after->model;
    if (after->params.method == KS_METHOD_TRADITIONAL) {
        sys[0] = (dls_system){.w = after->dls, .rows = m->n_ees * m->task_dim, .cols = m->n_joints};
        return 1;
    }
    int n = 0;
    for (int s = 0; s < after->seg.count; s++) {
        const ks_segment *sg = &after->seg.s[s];
        if (sg->n_ees == 0) continue; /* the planner solves nothing for it */
        float cmd[KS_MAX_JOINTS];
        trial = *before;
        trial.seg.count = (uint8_t)(s + 1);
        if (n == SYSTEMS || ks_planner_step(&trial, theta, tg, cmd) != KS_OK) return -1;
        sys[n++] = (dls_system){.w = trial.dls, .rows = m->task_dim, .cols = sg->n_joints, .joints = sg->joints};
    }
    return n;
}

int bench_parts(const ks_planner *before, const ks_planner *after, const float *theta, const ks_target *tg,
                const float *cmd, int32_t counts[BENCH_PARTS])
{
    const ks_model *m = after->model;
    const size_t joints = (size_t)m->n_joints * sizeof(float);
    int same = 1;
    uint32_t t = bench_start();
    ks_kin_fk(m, theta, &kin);
    counts[BENCH_FK] = bench_stop(t);
    same &= !memcmp(&kin, &after->kin, sizeof kin);

    t = bench_start();
    ks_kin_task_jacobian(m, &after->kin, 1.0f / after->params.char_length, jw);
    counts[BENCH_JACOBIANS] = bench_stop(t);
    same &= !memcmp(jw, after->jw, (size_t)(m->n_ees * m->task_dim) * sizeof jw[0]);

    int n = systems(before, after, theta, tg), rc = 0;
    if (n < 0) return -1;
    t = bench_start();
    for (int k = 0; k < n; k++) rc |= ks_dls_solve(&sys[k].w, sys[k].rows, sys[k].cols, after->params.lambda, sys[k].x);
    counts[BENCH_DLS] = bench_stop(t);

    /* the planner's dtheta: each system's x at its joints, 0 for joints no system moves (step_subbase) */
    float dtheta[KS_MAX_JOINTS] = {0}, carry[KS_MAX_JOINTS], out[KS_MAX_JOINTS];
    for (int k = 0; k < n; k++)
        for (int c = 0; c < sys[k].cols; c++) dtheta[sys[k].joints ? sys[k].joints[c] : c] = sys[k].x[c];
    memcpy(carry, before->theta_carry, joints);
    int clamped;
    t = bench_start();
    ks_limit_step(m, before->params.dt, before->theta_cmd, dtheta, carry, out, &clamped);
    counts[BENCH_LIMITS] = bench_stop(t);
    same &= !memcmp(out, cmd, joints) && !memcmp(carry, after->theta_carry, joints);
    return (rc == 0 && same) ? 0 : -1;
}
