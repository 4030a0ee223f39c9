/* ks_rot_exp / ks_rot_log against a double-precision Rodrigues reference (ks_test_util.h).
 *
 * Angle classes: uniform in (0, pi]; tiny (1e-12 .. 1e-6, log-uniform); within 1e-6 of pi; around
 * the core's branch points (1e-4 in both maps, 2pi/3 in the log); exactly 0 and exactly pi.
 * Checks, for random unit axes n and rv = angle * n:
 *   exp:       ks_rot_exp(rv) vs exp_d(rv), element-wise, and its orthonormality;
 *   log:       ks_rot_log(float(exp_d(rv))) vs rv as vectors where the sign is defined (relative to
 *              the angle for tiny angles), and always as rotations: exp_d(log) vs exp_d(rv);
 *   log(exp):  ks_rot_log(ks_rot_exp(rv)) vs rv, the same way;
 *   exp(log):  ks_rot_exp(ks_rot_log(R)) vs R for R = float(exp_d(rv)).
 * At and near pi, rv and -rv are (nearly) the same rotation: the log takes the sign from
 * sin(angle) n = (R - R^T)/2, which the float matrix only resolves when pi - angle exceeds its
 * rounding: u/2 per element for the exactly computed matrix (ambiguous below AMBIG_EXACT = 4u),
 * the core exp's own error for log(exp(rv)) (measured ~10u, ambiguous below AMBIG_CORE = 64u). In
 * the ambiguous band only rotations are compared and the sign flips are counted; outside it a
 * flip is an error.
 *
 * Bounds (u = 2^-24): the float input matrix already carries u/2 per element, the core's
 * formulas a handful of float operations per element (Rodrigues: sinf, products, sums of up to
 * three terms with |rv|^2 <= pi^2), i.e. O(10 u) ~ 6e-7. TOL = 32 u ~ 1.9e-6 leaves headroom (x2.4) over
 * the measured worst cases (printed) while a wrong sign, a swapped index or a wrong branch
 * formula gives errors of 1e-4 .. 1. Tiny angles: the vector error relative to the angle must
 * stay below TOL too (the log's first-order term is exact to float precision there). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "ks_math.h"
#include "ks_test_util.h"

#define PI 3.14159265358979323846
#define TOL (32.0 * KS_TEST_U_FLOAT)
#define AMBIG_EXACT (4.0 * KS_TEST_U_FLOAT) /* closer to pi: sign of log(float(exact R)) undetermined */
#define AMBIG_CORE (64.0 * KS_TEST_U_FLOAT) /* closer to pi: sign of log(ks_rot_exp(rv)) undetermined */
#define N_PER_CLASS 20000

typedef enum { C_UNIFORM, C_TINY, C_NEAR_PI, C_CLOSE_PI, C_BRANCH_1E4, C_BRANCH_2PI3, C_ZERO, C_PI, N_CLASSES } angle_class;
static const char *const CLASS_NAME[N_CLASSES] = {"uniform (0,pi]", "tiny 1e-12..1e-6", "pi - 1e-9..1e-6",
                                                  "pi - 1e-6..1e-2", "1e-4 +- 50%", "2pi/3 +- 1e-3",
                                                  "exactly 0", "exactly pi"};

/* Worst errors of one angle class. */
typedef struct {
    double exp_elem, exp_orth;      /* ks_rot_exp vs exp_d (element), |R^T R - I| (element) */
    double log_vec, log_rot;        /* ks_rot_log of the exact matrix: vector (abs, or rel for tiny), rotation */
    double rt_vec, rt_rot;          /* log(exp(rv)) through the core only */
    double el_rot;                  /* exp(log(R)) vs R (rotation distance) */
    double max_angle_excess;        /* max(|log| - pi, 0) */
    long sign_flips;                /* within the ambiguous band of pi: log returned ~ -rv (allowed) */
} class_err;

static double angle_of_class(ks_test_rng *g, angle_class c)
{
    switch (c) {
    case C_UNIFORM: return PI * (1.0 - ks_test_uniform(g)); /* (0, pi] */
    case C_TINY: return pow(10.0, ks_test_range(g, -12.0, -6.0));
    case C_NEAR_PI: return PI - pow(10.0, ks_test_range(g, -9.0, -6.0));
    case C_CLOSE_PI: return PI - pow(10.0, ks_test_range(g, -6.0, -2.0));
    case C_BRANCH_1E4: return 1e-4 * ks_test_range(g, 0.5, 1.5);
    case C_BRANCH_2PI3: return 2.0 * PI / 3.0 + ks_test_range(g, -1e-3, 1e-3);
    case C_ZERO: return 0.0;
    case C_PI: return PI;
    default: return 0.0;
    }
}

/* Axis: random, except that every 8th draw takes a special axis (coordinate axes, equal components,
 * zero components), where the near-pi formulas have ties and zero off-diagonal elements. */
static void axis_of_draw(ks_test_rng *g, int k, double *n)
{
    static const double special[8][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {1, -1, 0}, {0, 1, 1}, {-1, 2, 2}, {3, 0, -4}};
    if (k % 8 != 0) {
        ks_test_unit3(g, n);
        return;
    }
    const double *s = special[(k / 8) % 8];
    const double l = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int i = 0; i < 3; i++) n[i] = s[i] / l;
}

static void to_double9(const float *f, double *d)
{
    for (int i = 0; i < 9; i++) d[i] = (double)f[i];
}

/* Errors of a log result out (float) for the true rotation vector rv (double, angle th). */
static void log_errors(const float *out, const double *rv, double th, double ambig, angle_class c, double *vec,
                       double *rot, long *flips, double *excess)
{
    double o[3] = {(double)out[0], (double)out[1], (double)out[2]}, ro[9], rr[9];
    ks_test_rot_exp_d(o, ro);
    ks_test_rot_exp_d(rv, rr);
    *rot = fmax(*rot, ks_test_rot_dist(ro, rr));
    const double no = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
    *excess = fmax(*excess, no - PI);
    double dm = 0.0, dp = 0.0;
    for (int i = 0; i < 3; i++) {
        dm += (o[i] - rv[i]) * (o[i] - rv[i]);
        dp += (o[i] + rv[i]) * (o[i] + rv[i]);
    }
    dm = sqrt(dm);
    dp = sqrt(dp);
    if (PI - th < ambig) { /* sign undetermined: rotations only; count the flips */
        if (dp < dm) (*flips)++;
        return;
    }
    if (c == C_TINY || c == C_BRANCH_1E4) dm /= th; /* relative */
    *vec = fmax(*vec, dm);
}

static void run_class(angle_class c, ks_test_rng *g, class_err *e)
{
    const int count = (c == C_ZERO) ? 1 : N_PER_CLASS;
    for (int k = 0; k < count; k++) {
        double n[3], rvd[3], rd[9], rref[9], tmp[9];
        axis_of_draw(g, k, n);
        const double th_wanted = angle_of_class(g, c);
        float rv[3], r[9], out[3], r2[9];
        for (int i = 0; i < 3; i++) rvd[i] = th_wanted * n[i];

        /* exp: reference is the double Rodrigues of the very float vector the core sees */
        for (int i = 0; i < 3; i++) rv[i] = (float)rvd[i];
        double rvf[3] = {(double)rv[0], (double)rv[1], (double)rv[2]};
        ks_rot_exp(rv, r);
        ks_test_rot_exp_d(rvf, rref);
        to_double9(r, tmp);
        for (int i = 0; i < 9; i++) e->exp_elem = fmax(e->exp_elem, fabs(tmp[i] - rref[i]));
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                double s = -(a == b ? 1.0 : 0.0);
                for (int i = 0; i < 3; i++) s += tmp[3 * i + a] * tmp[3 * i + b];
                e->exp_orth = fmax(e->exp_orth, fabs(s));
            }
        if (c == C_ZERO)
            for (int i = 0; i < 9; i++) assert_true(r[i] == ((i % 4 == 0) ? 1.0f : 0.0f)); /* exp(0) = I exactly */

        /* log of the exactly computed rotation (rounded once to float); reference rv in double */
        ks_test_rot_exp_d(rvd, rd);
        float rf[9];
        for (int i = 0; i < 9; i++) rf[i] = (float)rd[i];
        ks_rot_log(rf, out);
        log_errors(out, rvd, th_wanted, AMBIG_EXACT, c, &e->log_vec, &e->log_rot, &e->sign_flips, &e->max_angle_excess);
        if (c == C_ZERO)
            for (int i = 0; i < 3; i++) assert_true(out[i] == 0.0f); /* log(I) = 0 exactly */

        /* exp(log(R)) vs R */
        ks_rot_exp(out, r2);
        to_double9(r2, tmp);
        e->el_rot = fmax(e->el_rot, ks_test_rot_dist(tmp, rd));

        /* log(exp(rv)) through the core only, against the float input vector */
        ks_rot_log(r, out);
        const double thf = sqrt(rvf[0] * rvf[0] + rvf[1] * rvf[1] + rvf[2] * rvf[2]);
        log_errors(out, rvf, thf, AMBIG_CORE, c, &e->rt_vec, &e->rt_rot, &e->sign_flips, &e->max_angle_excess);
    }
}

static void test_exp_log(void **state)
{
    (void)state;
    ks_test_rng g = {0xA0A0ull};
    class_err all = {0};
    printf("  %-18s %9s %9s %9s %9s %9s %9s %9s %6s\n", "class", "exp", "orth", "log vec", "log rot", "l(e) vec",
           "l(e) rot", "e(l) rot", "flips");
    for (int c = 0; c < N_CLASSES; c++) {
        class_err e = {0};
        run_class((angle_class)c, &g, &e);
        printf("  %-18s %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %6ld\n", CLASS_NAME[c], e.exp_elem, e.exp_orth,
               e.log_vec, e.log_rot, e.rt_vec, e.rt_rot, e.el_rot, e.sign_flips);
        all.exp_elem = fmax(all.exp_elem, e.exp_elem);
        all.exp_orth = fmax(all.exp_orth, e.exp_orth);
        all.log_vec = fmax(all.log_vec, e.log_vec);
        all.log_rot = fmax(all.log_rot, e.log_rot);
        all.rt_vec = fmax(all.rt_vec, e.rt_vec);
        all.rt_rot = fmax(all.rt_rot, e.rt_rot);
        all.el_rot = fmax(all.el_rot, e.el_rot);
        all.max_angle_excess = fmax(all.max_angle_excess, e.max_angle_excess);
    }
    printf("  worst: exp %.2e, log %.2e (vector) %.2e (rotation), log(exp) %.2e / %.2e, exp(log) %.2e, "
           "|log| - pi <= %.2e; tolerance %.2e (32 u)\n",
           all.exp_elem, all.log_vec, all.log_rot, all.rt_vec, all.rt_rot, all.el_rot, all.max_angle_excess, TOL);
    assert_true(all.exp_elem <= TOL);
    assert_true(all.exp_orth <= TOL);
    assert_true(all.log_vec <= TOL);
    assert_true(all.log_rot <= TOL);
    assert_true(all.rt_vec <= TOL);
    assert_true(all.rt_rot <= TOL);
    assert_true(all.el_rot <= TOL);
    assert_true(all.max_angle_excess <= TOL); /* angle in [0, pi] up to float rounding */
}

/* Angles beyond pi (exp only: the log folds them back into [0, pi] about the opposite axis). */
static void test_exp_large_angles(void **state)
{
    (void)state;
    ks_test_rng g = {0xB1B1ull};
    double worst = 0.0, worst_log_rot = 0.0;
    for (int k = 0; k < N_PER_CLASS; k++) {
        double n[3], rvd[3], rref[9], tmp[9];
        ks_test_unit3(&g, n);
        const double th = ks_test_range(&g, PI, 4.0 * PI);
        float rv[3], r[9], out[3];
        for (int i = 0; i < 3; i++) rv[i] = (float)(th * n[i]);
        for (int i = 0; i < 3; i++) rvd[i] = (double)rv[i];
        ks_rot_exp(rv, r);
        ks_test_rot_exp_d(rvd, rref);
        to_double9(r, tmp);
        for (int i = 0; i < 9; i++) worst = fmax(worst, fabs(tmp[i] - rref[i]));
        ks_rot_log(r, out);
        double o[3] = {(double)out[0], (double)out[1], (double)out[2]}, ro[9];
        ks_test_rot_exp_d(o, ro);
        worst_log_rot = fmax(worst_log_rot, ks_test_rot_dist(ro, rref));
    }
    printf("  angles pi..4pi: exp element error %.2e, log(exp) rotation error %.2e (tolerance %.2e)\n", worst,
           worst_log_rot, 2.0 * TOL);
    /* |rv| up to 4pi: the K^2 terms grow with |rv|^2, twice the headroom */
    assert_true(worst <= 2.0 * TOL);
    assert_true(worst_log_rot <= 2.0 * TOL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exp_log),
        cmocka_unit_test(test_exp_large_angles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
