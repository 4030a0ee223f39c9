/* firmware/bus/ks_counts: joint positions to CiA 402 counts. A value that is not finite or does not
 * fit an INT32 is refused and the output left alone (it once became INT32_MIN: ~2048 turns away). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_counts.h"

static void test_refuses_what_has_no_count(void **state)
{
    (void)state;
    const float bad[] = {NAN, -NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 2147483648.0f / KS_COUNTS_PER_RAD * 1.001f};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++)
        for (int prismatic = 0; prismatic < 2; prismatic++) {
            int32_t c = 12345;
            assert_int_equal(ks_to_counts(bad[i], prismatic, &c), -1);
            assert_int_equal(c, 12345);
        }
}

static void test_rounds_and_round_trips(void **state)
{
    (void)state;
    int32_t c = 0;
    assert_int_equal(ks_to_counts(0.0f, 0, &c), 0);
    assert_int_equal(c, 0);
    assert_int_equal(ks_to_counts(3.14159265f, 0, &c), 0);
    assert_int_equal(c, 524288); /* half a turn of a 20-bit encoder */
    assert_int_equal(ks_to_counts(-0.25f, 1, &c), 0);
    assert_int_equal(c, -250000); /* 1 um per count */
    assert_int_equal(ks_to_counts(2147.0f, 1, &c), 0); /* near the top of the range */
    assert_int_equal(c, 2147000064); /* 2147 * 1e6 in float */
    assert_int_equal(ks_to_counts(2148.0f, 1, &c), -1);
    for (int32_t k = -1000000; k <= 1000000; k += 977) {
        int32_t back;
        assert_int_equal(ks_to_counts(ks_from_counts(k, 0), 0, &back), 0);
        assert_int_equal(back, k);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refuses_what_has_no_count),
        cmocka_unit_test(test_rounds_and_round_trips),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
