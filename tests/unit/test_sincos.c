/* ks_sincos against double sin and cos: the 4000 floats around each multiple of pi/4 in [-pi, pi],
 * 10^6 random floats within 6.3, 100 and the reduction's bound 8192, values past it (where sinf and
 * cosf take over) and 0, +-pi/2, +-pi, where the joints of the robots start. Bound: 1.5e-7 absolute, about
 * 2.5 float ulps of 1 (the C library's sinf and cosf on the same points are printed next to it). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "ks_math.h"
#include "ks_test_util.h"

#define TOL 1.5e-7

typedef struct {
    double ours, libm;
} worst;

static void check(float x, worst *w)
{
    ks_sin_cos sc = ks_sincos(x);
    double s = sin((double)x), c = cos((double)x);
    w->ours = fmax(w->ours, fmax(fabs((double)sc.s - s), fabs((double)sc.c - c)));
    w->libm = fmax(w->libm, fmax(fabs((double)sinf(x) - s), fabs((double)cosf(x) - c)));
}

static void test_sincos(void **state)
{
    (void)state;
    worst w = {0.0, 0.0};
    for (int q = -4; q <= 4; q++) { /* 2000 floats each side of every multiple of pi/4 */
        float x = (float)(q * 0.78539816339744830962);
        for (int i = 0; i < 2000; i++) {
            check(x, &w);
            check(-x, &w);
            x = nextafterf(x, INFINITY);
        }
        x = (float)(q * 0.78539816339744830962);
        for (int i = 0; i < 2000; i++) check(x = nextafterf(x, -INFINITY), &w);
    }
    ks_test_rng g = {0x51c05ull};
    for (int i = 0; i < 1000000; i++) {
        double hi = (i % 4 == 0) ? 8192.0 : (i % 4 == 1) ? 100.0 : 6.3;
        check((float)ks_test_range(&g, -hi, hi), &w);
    }
    const float special[] = {0.0f, -0.0f, 1e-30f, 1.5707964f, -1.5707964f, 3.1415927f, -3.1415927f, 8192.0f, 8192.001f, 1e6f};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) check(special[i], &w);
    printf("  ks_sincos: max |error| %.2e (the C library's sinf/cosf on the same points %.2e, tolerance %.1e)\n", w.ours,
           w.libm, TOL);
    assert_true(w.ours <= TOL);
    ks_sin_cos nan = ks_sincos(NAN);
    assert_true(isnan(nan.s) && isnan(nan.c));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_sincos)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
