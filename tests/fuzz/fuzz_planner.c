/* libFuzzer harness: the planner (firmware/core) with arbitrary feedback and targets, non-finite ones
 * included, and arbitrary parameters. The input: robot, method (the sync method's options too) and network, parameters, the start
 * position, then periods (feedback per joint, targets per EE, now and next); each value is either a
 * perturbation of a plausible one (the last command, the EEs where the command puts them) or raw float
 * bits (NaN, infinities, 1e38...). Invariants: the command is never NaN or infinite; a step refused for
 * any reason repeats the previous command; an accepted step moves no joint faster than its speed and
 * never out of its limits (from outside them, only towards them); the network's gains stay finite. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_input.h"
#include "fz_check.h"
#include "ks_math.h"
#include "ks_planner.h"
#include "ks_robots.h"

/* near (by up to +-scale) or raw float bits, as the next byte says */
static float pick(fz_input *in, float near, float scale)
{
    uint8_t how = fz_u8(in);
    if (how < 64) return near;
    if (how < 224) return near + scale * (float)(int8_t)fz_u8(in) / 128.0f;
    return fz_f32(in);
}

static void params_from(fz_input *in, ks_params *p)
{
    uint8_t mode = fz_u8(in);
    p->method = (mode & 4) ? KS_METHOD_SYNC : (mode & 1) ? KS_METHOD_SUBBASE : KS_METHOD_TRADITIONAL;
    p->network = (mode & 2) != 0;
    p->sync.lag_comp = (mode & 8) == 0;
    p->sync.profile = (mode & 16) ? KS_PROFILE_COSINE : KS_PROFILE_MINJERK;
    p->sync.group[0] = p->sync.group[1] = (mode & 32) ? 1 : 0; /* every robot has two EEs at least */
    p->sync.accel_limit = pick(in, p->sync.accel_limit, 10.0f);
    p->sync.damping = pick(in, p->sync.damping, 1e-3f);
    p->sync.gain = pick(in, p->sync.gain, 0.5f);
    p->sync.integral = pick(in, p->sync.integral, 0.5f);
    p->mu = pick(in, p->mu, 0.05f);
    p->lambda = pick(in, p->lambda, 0.01f);
    p->dt = pick(in, p->dt, 0.02f);
    p->char_length = pick(in, p->char_length, 0.5f);
    p->subbase_gain[0] = pick(in, p->subbase_gain[0], 0.2f);
    p->net.eta = pick(in, p->net.eta, 0.03f);
}

static void pose_near(fz_input *in, const ks_pose *near, ks_pose *out)
{
    for (int k = 0; k < 3; k++) out->p[k] = pick(in, near->p[k], 0.05f);
    for (int k = 0; k < 3; k++) out->rv[k] = pick(in, near->rv[k], 0.1f);
}

/* One joint's accepted step from prev to cmd within its speed and limits. */
static void check_joint(const ks_joint *jt, float dt, float prev, float cmd)
{
    float reach = jt->max_velocity * dt;
    FZ_CHECK(cmd >= prev - reach && cmd <= prev + reach);
    if (prev >= jt->lower && prev <= jt->upper) FZ_CHECK(cmd >= jt->lower && cmd <= jt->upper);
    else if (prev > jt->upper) FZ_CHECK(cmd <= prev && cmd >= jt->lower);
    else FZ_CHECK(cmd >= prev && cmd <= jt->upper);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ks_planner pl;
    static ks_kin kin;
    fz_input in = {data, size};
    int n_robots = 0;
    while (ks_robots[n_robots]) n_robots++;
    const ks_model *m = ks_robots[fz_u8(&in) % n_robots];
    ks_params p;
    ks_params_default(&p);
    params_from(&in, &p);
    float theta[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS], prev[KS_MAX_JOINTS];
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint *jt = &m->joints[j];
        theta[j] = pick(&in, 0.5f * (jt->lower + jt->upper), jt->upper - jt->lower);
    }
    ks_status st = ks_planner_init(&pl, m, &p, theta);
    FZ_CHECK(st == (ks_params_check(&p) != KS_OK ? KS_ERR_PARAMS
                    : !ks_all_finite(theta, m->n_joints) ? KS_ERR_FEEDBACK_NONFINITE : KS_OK));
    if (st != KS_OK) return 0;
    memcpy(cmd, theta, sizeof cmd);
    while (fz_more(&in)) {
        if (fz_u8(&in) == 0xFF) { /* new parameters between periods */
            ks_params q = pl.params;
            params_from(&in, &q);
            FZ_CHECK(ks_planner_set_params(&pl, &q) == ks_params_check(&q));
        }
        memcpy(prev, pl.theta_cmd, sizeof prev);
        for (int j = 0; j < m->n_joints; j++) theta[j] = pick(&in, cmd[j], 0.05f);
        ks_fk(m, cmd, &kin);
        ks_target tg[KS_MAX_EES];
        for (int i = 0; i < m->n_ees; i++) {
            ks_pose at;
            memcpy(at.p, kin.ee[i].p, sizeof at.p);
            ks_rot_log(kin.ee[i].r, at.rv);
            pose_near(&in, &at, &tg[i].now);
            pose_near(&in, &tg[i].now, &tg[i].next);
        }
        st = ks_planner_step(&pl, theta, tg, cmd);
        FZ_CHECK(ks_all_finite(cmd, m->n_joints));
        if (!ks_all_finite(theta, m->n_joints)) FZ_CHECK(st == KS_ERR_FEEDBACK_NONFINITE);
        else if (!ks_all_finite(&tg[0].now.p[0], 12 * m->n_ees)) /* ks_target: 12 floats */
            FZ_CHECK(st == KS_ERR_TARGET_NONFINITE);
        if (st != KS_OK) {
            FZ_CHECK(memcmp(cmd, prev, (size_t)m->n_joints * sizeof cmd[0]) == 0);
            continue;
        }
        for (int j = 0; j < m->n_joints; j++) check_joint(&m->joints[j], pl.params.dt, prev[j], cmd[j]);
        for (int i = 0; i < m->n_ees; i++) FZ_CHECK(isfinite(pl.report.gain[i]) && pl.report.gain[i] >= 1.0f);
    }
    return 0;
}
