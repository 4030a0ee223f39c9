/* The specialised kinematics urdfgen writes (ks_model.kin) against the generic reference (ks_fk,
 * ks_task_jacobian) for every robot of the registry it is linked with: the shipped robots here, and
 * the fixtures with prismatic and tilted axes in tests/urdfgen/test_urdfgen.sh. EE frames, joint
 * origins and axes, and the weighted task Jacobian (in unweighted units) at the zero pose, both limits
 * and 10^4 random poses within them: lengths within 1e-6 of the robot's reach (at least 1 m), rotations
 * within 2e-6. The reference is no closer to the truth: on three_arm_15 (7 joints deep, 6.5 m reach)
 * the generic path alone is 2e-6 m and 8e-7 rad from KDL, the specialised one 1e-6 m and 3e-7 rad
 * (test_kdl). The specialised Jacobian writes nothing outside the joints upstream of each EE. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "ks_kin.h"
#include "ks_robots.h"
#include "ks_test_util.h"

#define POSES 10000
#define TOL 1e-6f     /* per metre of reach */
#define TOL_ROT 2e-6f /* rotation entries, axes, Jacobian rotation rows */
#define UNTOUCHED 7.0f /* what the specialised Jacobian must leave where no joint is upstream */

static const float LENGTHS[2] = {1.0f, 0.1f}; /* L: position rows times 1, then times 10 */

typedef struct {
    float p, r, axis, jv, jw; /* positions, rotation entries, axes, Jacobian position rows, rotation rows */
    float reach;              /* the largest distance of an EE from the base */
} worst;

static float max_diff(const float *a, const float *b, int n, float scale, float w)
{
    for (int i = 0; i < n; i++) w = fmaxf(w, fabsf(a[i] - b[i]) * scale);
    return w;
}

/* One pose: both paths, the largest differences into w; 0, or -1 when an entry outside the upstream
 * joints was written. */
static int compare(const ks_model *m, const float *theta, float len, worst *w)
{
    static ks_kin gk, sk;
    static float gj[6 * KS_MAX_EES][KS_MAX_JOINTS], sj[6 * KS_MAX_EES][KS_MAX_JOINTS];
    uint8_t up[KS_MAX_EES][KS_MAX_JOINTS] = {{0}};
    for (int i = 0; i < m->n_ees; i++)
        for (int j = m->ees[i].parent; j >= 0; j = m->joints[j].parent) up[i][j] = 1;
    int b = m->task_dim;
    for (int r = 0; r < b * m->n_ees; r++)
        for (int j = 0; j < m->n_joints; j++) {
            gj[r][j] = 0.0f;
            sj[r][j] = up[r / b][j] ? 0.0f : UNTOUCHED;
        }
    ks_fk(m, theta, &gk);
    m->kin->fk(theta, &sk);
    ks_task_jacobian(m, &gk, 1.0f / len, gj);
    m->kin->task_jacobian(&sk, 1.0f / len, sj);
    for (int i = 0; i < m->n_ees; i++) {
        w->p = max_diff(gk.ee[i].p, sk.ee[i].p, 3, 1.0f, w->p);
        w->reach = fmaxf(w->reach, sqrtf(gk.ee[i].p[0] * gk.ee[i].p[0] + gk.ee[i].p[1] * gk.ee[i].p[1] + gk.ee[i].p[2] * gk.ee[i].p[2]));
        w->r = max_diff(gk.ee[i].r, sk.ee[i].r, 9, 1.0f, w->r);
    }
    for (int j = 0; j < m->n_joints; j++) {
        const float *r = sk.joint[j].r, z[3] = {r[2], r[5], r[8]}; /* the turned frame's z is the axis */
        w->p = max_diff(gk.joint[j].p, sk.joint[j].p, 3, 1.0f, w->p);
        w->axis = max_diff(gk.axis[j], sk.axis[j], 3, 1.0f, w->axis);
        w->axis = max_diff(z, sk.axis[j], 3, 1.0f, w->axis);
    }
    const uint8_t *rows = ks_task_rows(m);
    for (int r = 0; r < b * m->n_ees; r++)
        for (int j = 0; j < m->n_joints; j++) {
            if (!up[r / b][j]) {
                if (sj[r][j] != UNTOUCHED) return -1;
                continue;
            }
            if (rows[r % b] < 3)
                w->jv = max_diff(&gj[r][j], &sj[r][j], 1, len, w->jv);
            else
                w->jw = max_diff(&gj[r][j], &sj[r][j], 1, 1.0f, w->jw);
        }
    return 0;
}

static void test_every_robot(void **state)
{
    (void)state;
    ks_test_rng g = {0x6b696e67ull};
    int robots = 0;
    for (const ks_model *const *mp = ks_robots; *mp; mp++, robots++) {
        const ks_model *m = *mp;
        assert_non_null(m->kin);
        worst w = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f};
        float theta[KS_MAX_JOINTS];
        for (int c = 0; c < POSES; c++) {
            for (int j = 0; j < m->n_joints; j++) {
                const ks_joint *jt = &m->joints[j];
                theta[j] = c == 0 ? 0.0f : c == 1 ? jt->lower : c == 2 ? jt->upper
                                                         : (float)ks_test_range(&g, (double)jt->lower, (double)jt->upper);
            }
            if (compare(m, theta, LENGTHS[c % 2], &w) != 0) fail_msg("%s: a Jacobian entry no joint moves was written", m->name);
        }
        float tol_len = TOL * w.reach;
        printf("  %s: %d poses, specialised - generic: max |d| positions %.2e m, Jacobian position rows %.2e m/rad "
               "(tolerance %.1e: reach %.2f m), rotations %.2e, axes %.2e, Jacobian rotation rows %.2e (tolerance %.0e)\n",
               m->name, POSES, (double)w.p, (double)w.jv, (double)tol_len, (double)w.reach, (double)w.r, (double)w.axis,
               (double)w.jw, (double)TOL_ROT);
        assert_true(w.p <= tol_len && w.jv <= tol_len && w.r <= TOL_ROT && w.axis <= TOL_ROT && w.jw <= TOL_ROT);
    }
    assert_true(robots >= 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_every_robot)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
