/* Geometric Jacobian (ks_jacobian) against central finite differences of the core's own FK (ks_fk),
 * differences and log map evaluated in double from the float FK results.
 *
 * Step and exactness: h = 2^-10 (~9.8e-4 rad). Each configuration is quantized to multiples of
 * 2^-21, so with |q| < 4 both q + h and q - h are exact floats: the step is exactly 2h and
 * centred exactly on q.
 *
 * Error bound, per EE i (u = 2^-24 float unit roundoff, n = joints on the EE's chain, R = reach =
 * sum of the offset lengths along the chain):
 * - Truncation. A revolute joint moves the EE on a circle about its axis, so
 *   p(q+h) - p(q-h) = 2 sin(h) (z x d): the position difference quotient is sin(h)/h J, off by
 *   at most |J| h^2/6 <= R h^2/6 (~1.6e-7 R). The rotation R(q+h) R(q-h)^T is exactly a rotation by
 *   2h about the world axis z, so log(.)/(2h) has no truncation error at all.
 * - Rounding of the float FK. Per joint the core does two 3x3 float products (3-term dot products,
 *   <= 3u each) and one Rodrigues exp (~2u): the rotation error grows by <= 8u per joint, so
 *   |dR| <= E_R = (8n + 4) u, and the position error is <= E_p = (8n + 4) u R. The two FK calls
 *   round independently, so the difference quotient is off by up to 2 E / (2h) = E / h.
 * - The core Jacobian itself: z x (p_e - p_j) from float frames, <= 2 E_p (linear), E_R (angular).
 * Bound: linear  E_p / h + R h^2 / 6 + 2 E_p,   angular  E_R / h + E_R.
 * Rounding dominates (E / h ~ 2.4e-2 m/rad for the 6.46 m three-arm chains, 1.9e-3 m/rad for the
 * 0.51 m dual-arm chains, 3.7e-3 rad/rad angular), far below the O(link length) errors of any
 * wrong column. Joints not upstream of an EE must give exactly 0 in both. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ks_kin.h"
#include "ks_robots.h"
#include "ks_test_util.h"

#define N_CONFIGS 500
#define H 0x1p-10      /* step (rad) */
#define QUANTUM 0x1p-21 /* configuration grid: q +- H exact in float for |q| < 4 */

/* Joints on EE i's chain and the chain's reach (m): the sum of offset lengths from the base to the EE. */
static void chain_info(const ks_model *m, int i, int *n, double *reach)
{
    const float *p = m->ees[i].offset.p;
    double r = sqrt((double)(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
    int c = 0;
    for (int j = m->ees[i].parent; j >= 0; j = m->joints[j].parent) {
        const float *o = m->joints[j].origin.p;
        r += sqrt((double)(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]));
        c++;
    }
    *n = c;
    *reach = r;
}

/* 1 when joint j is upstream of EE i. */
static int upstream(const ks_model *m, int i, int j)
{
    for (int k = m->ees[i].parent; k >= 0; k = m->joints[k].parent)
        if (k == j) return 1;
    return 0;
}

static void check_robot(const char *name, uint64_t seed)
{
    const ks_model *m = ks_robot_find(name);
    assert_non_null(m);
    static ks_kin k0, kp, km;
    static float jac[KS_MAX_EES][6][KS_MAX_JOINTS];
    double bound_v[KS_MAX_EES], bound_w[KS_MAX_EES];
    for (int i = 0; i < m->n_ees; i++) {
        int n;
        double reach;
        chain_info(m, i, &n, &reach);
        const double e_r = (8.0 * n + 4.0) * KS_TEST_U_FLOAT, e_p = e_r * reach;
        bound_v[i] = e_p / H + reach * H * H / 6.0 + 2.0 * e_p;
        bound_w[i] = e_r / H + e_r;
    }
    double max_v = 0.0, max_w = 0.0, ratio = 0.0; /* worst errors, worst error / bound */
    long off_chain_nonzero = 0, over = 0;           /* entries that should be 0 but are not; entries over the bound (or NaN) */
    ks_test_rng g = {seed};
    float theta[KS_MAX_JOINTS];
    for (int c = 0; c < N_CONFIGS; c++) {
        for (int j = 0; j < m->n_joints; j++) {
            const double lo = (double)m->joints[j].lower + H, hi = (double)m->joints[j].upper - H;
            double q = ks_test_range(&g, lo, hi);
            if (c == 0) q = 0.0; /* arms fully stretched */
            theta[j] = (float)(QUANTUM * nearbyint(q / QUANTUM));
        }
        ks_fk(m, theta, &k0);
        for (int i = 0; i < m->n_ees; i++) ks_jacobian(m, &k0, i, jac[i]);
        for (int j = 0; j < m->n_joints; j++) {
            const float tj = theta[j];
            theta[j] = (float)((double)tj + H);
            ks_fk(m, theta, &kp);
            theta[j] = (float)((double)tj - H);
            ks_fk(m, theta, &km);
            theta[j] = tj;
            for (int i = 0; i < m->n_ees; i++) {
                const ks_frame *fp = &kp.ee[i], *fm = &km.ee[i];
                double fd[6], rp[9], rm[9], prod[9];
                for (int a = 0; a < 3; a++) fd[a] = ((double)fp->p[a] - (double)fm->p[a]) / (2.0 * H);
                for (int a = 0; a < 9; a++) {
                    rp[a] = (double)fp->r[a];
                    rm[a] = (double)fm->r[a];
                }
                for (int a = 0; a < 3; a++) /* R(q+h) R(q-h)^T */
                    for (int b = 0; b < 3; b++)
                        prod[3 * a + b] = rp[3 * a] * rm[3 * b] + rp[3 * a + 1] * rm[3 * b + 1] + rp[3 * a + 2] * rm[3 * b + 2];
                ks_test_rot_log_small_d(prod, fd + 3);
                for (int a = 3; a < 6; a++) fd[a] /= 2.0 * H;
                if (!upstream(m, i, j)) {
                    for (int r = 0; r < 6; r++)
                        if (fd[r] != 0.0 || jac[i][r][j] != 0.0f) off_chain_nonzero++;
                    continue;
                }
                for (int r = 0; r < 6; r++) {
                    const double e = fabs((double)jac[i][r][j] - fd[r]);
                    const double b = r < 3 ? bound_v[i] : bound_w[i];
                    if (r < 3) max_v = fmax(max_v, e);
                    else max_w = fmax(max_w, e);
                    ratio = fmax(ratio, e / b);
                    if (!(e <= b)) over++;
                }
            }
        }
    }
    double bv_min = bound_v[0], bv_max = bound_v[0], bw_min = bound_w[0], bw_max = bound_w[0];
    for (int i = 1; i < m->n_ees; i++) {
        bv_min = fmin(bv_min, bound_v[i]);
        bv_max = fmax(bv_max, bound_v[i]);
        bw_min = fmin(bw_min, bound_w[i]);
        bw_max = fmax(bw_max, bound_w[i]);
    }
    printf("  %s: %d configs, h = 2^-10: max |J - FD| linear rows = %.3e m/rad (bound %.2e..%.2e), angular rows = "
           "%.3e (bound %.2e..%.2e); worst error/bound = %.3f; entries over the bound: %ld; off-chain nonzero: %ld\n",
           name, N_CONFIGS, max_v, bv_min, bv_max, max_w, bw_min, bw_max, ratio, over, off_chain_nonzero);
    assert_int_equal(over, 0);
    assert_int_equal(off_chain_nonzero, 0);
}

static void test_three_arm_15(void **state)
{
    (void)state;
    check_robot("three_arm_15", 0xFD15ull);
}

static void test_dual_arm_13(void **state)
{
    (void)state;
    check_robot("dual_arm_13", 0xFD13ull);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_arm_15),
        cmocka_unit_test(test_dual_arm_13),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
