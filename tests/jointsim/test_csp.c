/* Cyclic synchronous position following of the simulated drive, against closed-form answers worked out here:
 * the first-order lag x(t) = T - E exp(-t / tau), the ramp at the velocity limit before it, the steady lag of a
 * staircase ramp, encoder rounding to counts (the times the reading steps), the clamp at the position limits
 * with statusword bit 11, and the count of target steps faster than the velocity limit. */
#include "fixture.h"

#include <stdio.h>

static fixture X;

/* a drive on node FX_NODE, enabled in CSP and holding its start position */
static void start_drive(double vmax, double tau, int prismatic, double lower, double upper, int32_t start)
{
    ks_drive_config c;
    fx_config(&c, FX_NODE, tau);
    c.max_velocity = vmax;
    c.prismatic = (uint8_t)prismatic;
    c.lower = lower;
    c.upper = upper;
    c.start_counts = start;
    fx_init_cfg(&X, &c);
    fx_enable(&X);
}

static void target(int32_t t) { fx_rpdo(&X, 0x0F, t); }

/* position actual as the manager sees it: TPDO1 at a SYNC */
static int32_t tpdo_position(uint16_t *sw)
{
    ks_pdo p;
    assert_int_equal(fx_sync(&X, &p), 1);
    if (sw != NULL) *sw = p.word;
    return p.position;
}

static int32_t velocity_actual(void) { return (int32_t)fx_read_value(&X, 0x606C, 0); }

/* |a - b| <= tol, with both values in the failure message */
static void near(double a, double b, double tol)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%.6f is not within %.6f of %.6f\n", a, tol, b);
        fail();
    }
}

/* pure lag (no velocity limit): x(t) = x0 + E (1 - exp(-t / tau)) at every ms, read rounded in TPDO1 */
static void lag_is_exponential(void **state)
{
    (void)state;
    const double tau = 0.02;
    const int32_t x0 = 1000, e0 = 100000;
    start_drive(0.0, tau, 0, -10.0, 10.0, x0);
    target(x0 + e0);
    for (int ms = 1; ms <= 200; ms++) {
        fx_run(&X, 1000, 1000);
        double want = x0 + e0 * (1.0 - exp(-ms * 1e-3 / tau));
        near(X.d.pos, want, 1e-6 * e0);
        near(tpdo_position(NULL), want, 0.5 + 1e-6 * e0); /* the encoder rounds to counts */
    }
    /* one time constant: 63.2 % of the step */
    start_drive(0.0, tau, 0, -10.0, 10.0, 0);
    target(e0);
    fx_run(&X, 20000, 1000);
    near(ks_drive_position(&X.d), 0.6321205588 * e0, 1.0);
    /* five: within 0.7 %; settled after 50: exactly the target count */
    fx_run(&X, 80000, 1000);
    near(ks_drive_position(&X.d), 0.9932620530 * e0, 1.0);
    fx_run(&X, 900000, 1000);
    assert_int_equal(tpdo_position(NULL), e0);
}

/* the solution is exact: one long advance, 1 ms steps and uneven steps reach the same place */
static void step_size_does_not_matter(void **state)
{
    (void)state;
    const uint32_t steps[] = {300000, 1000, 13, 7919};
    double at[4];
    for (int k = 0; k < 4; k++) {
        start_drive(FX_VMAX, FX_TAU, 0, -10.0, 10.0, 0);
        target(50000); /* beyond the band vmax * tau: 130 ms of ramp, then the lag */
        fx_run(&X, 300000, steps[k]);
        at[k] = X.d.pos;
    }
    near(at[0], 50000.0 - FX_TAU * fx_vmax_counts() * exp(-(0.3 - (50000.0 / fx_vmax_counts() - FX_TAU)) / FX_TAU),
         1e-6);
    for (int k = 1; k < 4; k++) near(at[k], at[0], 1e-5);
}

/* velocity actual (0x606C) is the mean velocity over the last advance: E / h (exp(-t0/tau) - exp(-t1/tau)) */
static void velocity_actual_of_the_lag(void **state)
{
    (void)state;
    const double tau = 0.05;
    const int32_t e0 = 200000;
    start_drive(0.0, tau, 0, -10.0, 10.0, 0);
    assert_int_equal(velocity_actual(), 0);
    target(e0);
    for (int ms = 1; ms <= 100; ms++) {
        fx_run(&X, 1000, 1000);
        double want = e0 * (exp(-(ms - 1) * 1e-3 / tau) - exp(-ms * 1e-3 / tau)) / 1e-3;
        near(velocity_actual(), want, 1.0);
    }
}

/* step larger than vmax * tau: ramp at vmax for (E - vmax tau) / vmax, then exponential from vmax tau */
static void velocity_limit_ramp_then_lag(void **state)
{
    (void)state;
    const double vmax = fx_vmax_counts(), tau = FX_TAU;
    for (int sign = 1; sign >= -1; sign -= 2) {
        const int32_t x0 = 20000, e0 = sign * 166886; /* 1 rad */
        start_drive(FX_VMAX, tau, 0, -10.0, 10.0, x0);
        target(x0 + e0);
        const double band = vmax * tau, t_ramp = (fabs((double)e0) - band) / vmax;
        int32_t prev = tpdo_position(NULL);
        double fastest = 0.0;
        int ramp_steps = 0;
        for (int ms = 1; ms <= 700; ms++) {
            fx_run(&X, 1000, 1000);
            double t = ms * 1e-3, want;
            if (t <= t_ramp)
                want = x0 + sign * vmax * t;
            else
                want = x0 + e0 - sign * band * exp(-(t - t_ramp) / tau);
            near(X.d.pos, want, 1e-6 * fabs((double)e0));
            int32_t pos = tpdo_position(NULL);
            double step = fabs((double)pos - (double)prev);
            if (step > fastest) fastest = step;
            if (t <= t_ramp) {
                /* 1 ms at vmax = 333.77 counts: 333 or 334 on the encoder */
                assert_true(step >= 333.0 && step <= 334.0);
                assert_int_equal(velocity_actual(), sign * (int32_t)lround(vmax));
                ramp_steps++;
            }
            prev = pos;
        }
        assert_int_equal(ramp_steps, (int)floor(t_ramp * 1000.0)); /* 480 ms of ramp */
        assert_true(fastest <= vmax * 1e-3 + 1.0);                /* never faster than vmax */
        assert_int_equal(tpdo_position(NULL), x0 + e0);
    }
}

/* tau 0: a pure ramp that stops exactly on the target; prismatic: 1 count = 1 um, vmax in m/s */
static void velocity_limit_only(void **state)
{
    (void)state;
    start_drive(0.5, 0.0, 1, -1.0, 1.0, 0); /* 0.5 m/s = 500000 counts/s */
    target(100000);                         /* 0.1 m: 0.2 s */
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), 50000);
    assert_int_equal(velocity_actual(), 500000);
    fx_run(&X, 99000, 1000);
    assert_int_equal(tpdo_position(NULL), 99500);
    fx_run(&X, 1000, 1000);
    assert_int_equal(tpdo_position(NULL), 100000);
    fx_run(&X, 1000, 1000);
    assert_int_equal(velocity_actual(), 0);
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), 100000); /* no overshoot, no drift */
    assert_true(X.d.pos == 100000.0);
}

/* a staircase ramp (step s every h) settles to the lag e = s a / (1 - a), a = exp(-h / tau), just before a step */
static void ramp_tracking_lag(void **state)
{
    (void)state;
    const double tau = FX_TAU, h = 1e-3, a = exp(-h / tau);
    const int32_t s = 167; /* about 1 rad/s: below vmax, inside the band */
    start_drive(FX_VMAX, tau, 0, -10.0, 10.0, 0);
    int32_t t = 0;
    for (int k = 0; k < 1000; k++) {
        t += s;
        target(t);
        fx_run(&X, 1000, 1000);
    }
    near((double)t - X.d.pos, s * a / (1.0 - a), 1e-3);
    near((double)t - tpdo_position(NULL), s * a / (1.0 - a), 0.5 + 1e-3);
    assert_int_equal(X.d.stats.target_jumps, 0);
}

/* the reading steps from k to k + 1 when the continuous position crosses k + 1/2:
 * t_k = -tau ln(1 - (k + 1/2) / E) for a step of E counts */
static void encoder_quantization(void **state)
{
    (void)state;
    const double tau = 0.02;
    const int e0 = 4;
    start_drive(0.0, tau, 0, -10.0, 10.0, 777);
    target(777 + e0);
    uint32_t t0 = X.t;
    for (int k = 0; k < e0; k++) {
        double tk = -tau * log(1.0 - (k + 0.5) / e0);
        uint32_t before = t0 + (uint32_t)floor(tk * 1e6) - 20, after = t0 + (uint32_t)ceil(tk * 1e6) + 20;
        fx_run(&X, before - X.t, 1000);
        assert_int_equal(tpdo_position(NULL), 777 + k);
        fx_run(&X, after - X.t, 1000);
        assert_int_equal(tpdo_position(NULL), 777 + k + 1);
    }
    /* the reading changes exactly e0 times on the way */
    start_drive(0.0, tau, 0, -10.0, 10.0, 777);
    target(777 + e0);
    int changes = 0;
    int32_t prev = tpdo_position(NULL);
    for (int i = 0; i < 2000; i++) {
        fx_run(&X, 100, 100);
        int32_t p = tpdo_position(NULL);
        if (p != prev) changes++;
        assert_true(p >= prev);
        prev = p;
    }
    assert_int_equal(changes, e0);
    assert_int_equal(prev, 777 + e0);
}

/* prismatic limits -0.25 .. 0.5 m are -250000 .. 500000 counts exactly */
static void clamp_at_limits_sets_internal_limit(void **state)
{
    (void)state;
    const uint16_t oe = 0x1237, oe_limit = 0x1237 | KS_SW_INTERNAL_LIMIT;
    start_drive(1.0, 0.01, 1, -0.25, 0.5, 0);
    uint16_t sw;
    target(400000);
    fx_run(&X, 1000000, 1000);
    assert_int_equal(tpdo_position(&sw), 400000);
    assert_int_equal(sw, oe);
    target(600000);
    tpdo_position(&sw);
    assert_int_equal(sw, oe_limit);
    assert_int_equal(fx_read_value(&X, 0x607A, 0), 600000);     /* 0x607A keeps what was sent */
    assert_int_equal(fx_read_value(&X, 0x6041, 0), oe_limit);
    int32_t highest = 0;
    for (int ms = 0; ms < 1000; ms++) {
        fx_run(&X, 1000, 1000);
        int32_t p = tpdo_position(&sw);
        assert_int_equal(sw, oe_limit);
        if (p > highest) highest = p;
    }
    assert_int_equal(highest, 500000); /* reaches the limit, never beyond */
    target(500000);                    /* on the limit: allowed */
    tpdo_position(&sw);
    assert_int_equal(sw, oe);
    target(500001);
    tpdo_position(&sw);
    assert_int_equal(sw, oe_limit);
    target(-300000);
    fx_run(&X, 2000000, 1000);
    assert_int_equal(tpdo_position(&sw), -250000);
    assert_int_equal(sw, oe_limit);
    target(-250000);
    tpdo_position(&sw);
    assert_int_equal(sw, oe);
    target(INT32_MIN);
    tpdo_position(&sw);
    assert_int_equal(sw, oe_limit);
    /* bit 11 belongs to following: switched on shows neither it nor bit 12, and enabling again clears it */
    fx_rpdo(&X, 0x07, INT32_MIN);
    tpdo_position(&sw);
    assert_int_equal(sw, 0x0233);
    fx_rpdo(&X, 0x0F, -250000);
    tpdo_position(&sw);
    assert_int_equal(sw, oe);

    /* revolute +-2 pi: the limit is 2 pi rad in counts, rounded inwards */
    start_drive(FX_VMAX, FX_TAU, 0, -6.283185307179586, 6.283185307179586, 0);
    target(INT32_MAX);
    fx_run(&X, 4000000, 1000);
    double hi = 6.283185307179586 * fx_counts_per_rad();
    int32_t p = tpdo_position(&sw);
    assert_int_equal(sw, oe_limit);
    assert_true(p <= hi && p > hi - 1.0);

    /* no limits (lower >= upper): anything goes, no bit */
    start_drive(0.0, 0.0, 0, 0.0, 0.0, 0);
    target(100000000);
    fx_run(&X, 1000, 1000);
    assert_int_equal(tpdo_position(&sw), 100000000);
    assert_int_equal(sw, oe);
}

/* a target step is a jump when it is more than 10 % (+ 2 counts) above vmax times the interpolation period */
static void target_jumps_counted(void **state)
{
    (void)state;
    const double budget = fx_vmax_counts() * 1e-3; /* 333.77 counts per 1 ms period (0x60C2 default) */
    start_drive(FX_VMAX, FX_TAU, 0, -10.0, 10.0, 0);
    int32_t t = 0;
    for (int k = 0; k < 20; k++) {
        t += (int32_t)(0.9 * budget);
        target(t);
    }
    t += (int32_t)(1.05 * budget);
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 0);
    t += (int32_t)(1.2 * budget);
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 1);
    t -= (int32_t)(3.0 * budget);
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 2);
    target(t); /* no step */
    t += 100000;
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 3);
    /* a jump is still followed: at vmax, then the lag */
    fx_run(&X, 1000000, 1000);
    assert_int_equal(tpdo_position(NULL), t);

    /* 0x60C2 = 1 x 10^-2 s: ten times the budget per target */
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, (uint8_t)-2), 0);
    t += (int32_t)(9.0 * budget);
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 3);
    t += (int32_t)(15.0 * budget);
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 4);
    /* 0x60C2 = 5 x 10^-2 s */
    assert_int_equal(fx_write(&X, 0x60C2, 1, 1, 5), 0);
    t -= (int32_t)(45.0 * budget);
    target(t);
    assert_int_equal(X.d.stats.target_jumps, 4);

    /* targets outside operation enabled are ignored, not counted; enabling holds, so no jump either */
    fx_rpdo(&X, 0x07, t + 1000000);
    assert_int_equal(X.d.stats.target_jumps, 4);
    fx_rpdo(&X, 0x0F, ks_drive_position(&X.d));
    assert_int_equal(X.d.stats.target_jumps, 4);

    /* no velocity limit: nothing is a jump */
    start_drive(0.0, FX_TAU, 0, -10.0, 10.0, 0);
    target(1000000);
    target(-1000000);
    assert_int_equal(X.d.stats.target_jumps, 0);
}

/* only operation enabled in CSP follows; the target sent before enabling is not jumped to */
static void follows_only_when_enabled_in_csp(void **state)
{
    (void)state;
    ks_drive_config c;
    fx_config(&c, FX_NODE, 0.0);
    fx_init_cfg(&X, &c);
    fx_nmt(&X, KS_NMT_START, 0);
    fx_rpdo(&X, 0x06, 0);
    fx_rpdo(&X, 0x0F, 50000); /* enabled, but mode 0: target ignored */
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), 0);
    assert_int_equal(fx_write(&X, 0x6060, 0, 1, KS_DRIVE_MODE_CSP), 0); /* CSP: hold where it is */
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), 0);
    target(50000); /* 0.15 s at vmax */
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), (int32_t)lround(0.1 * fx_vmax_counts()));
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), 50000);
    fx_rpdo(&X, 0x07, 0); /* disable operation: holds */
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(NULL), 50000);
}

/* times wrap every 2^32 us: following goes on across the wrap; a time before the last one moves nothing */
static void time_wraps_and_never_runs_back(void **state)
{
    (void)state;
    ks_drive_config c;
    fx_config(&c, FX_NODE, 0.02);
    c.max_velocity = 0.0;
    fx_init_at(&X, &c, 0xFFFF0000u);
    fx_enable(&X);
    target(10000);
    fx_run(&X, 200000, 1000); /* crosses 2^32 after 65.5 ms */
    assert_true(X.t < 0x10000000u);
    near(X.d.pos, 10000.0 * (1.0 - exp(-0.2 / 0.02)), 1e-6);
    double here = X.d.pos;
    ks_drive_advance(&X.d, X.t - 5000);
    assert_true(X.d.pos == here);
    fx_run(&X, 10000, 1000);
    near(X.d.pos, 10000.0 * (1.0 - exp(-0.21 / 0.02)), 1e-6);
}

/* the drive of joint j: node j + 1, the joint's type, limits, velocity; power-on at zero or the nearest limit */
static void config_from_the_robot_model(void **state)
{
    (void)state;
    ks_model m;
    memset(&m, 0, sizeof m);
    m.n_joints = 4;
    m.joints[0] = (ks_joint){.type = KS_JOINT_REVOLUTE, .lower = -1.0f, .upper = 1.0f, .max_velocity = 1.5f};
    m.joints[1] = (ks_joint){.type = KS_JOINT_PRISMATIC, .lower = 0.125f, .upper = 0.5f, .max_velocity = 0.25f};
    m.joints[2] = (ks_joint){.type = KS_JOINT_REVOLUTE, .lower = -2.0f, .upper = -0.5f, .max_velocity = 2.0f};
    m.joints[3] = (ks_joint){.type = KS_JOINT_REVOLUTE, .lower = 0.0f, .upper = 0.0f, .max_velocity = 3.0f};
    ks_drive_config c;
    ks_drive_config_joint(&c, &m, 0, 0.03, 9);
    assert_int_equal(c.node, 1);
    assert_int_equal(c.prismatic, 0);
    assert_true(c.max_velocity == 1.5 && c.lower == -1.0 && c.upper == 1.0 && c.tau == 0.03);
    assert_int_equal(c.start_counts, 0);
    assert_int_equal(c.seed, 9);
    assert_int_equal(c.heartbeat_ms, 0);
    ks_drive_config_joint(&c, &m, 1, 0.03, 9);
    assert_int_equal(c.node, 2);
    assert_int_equal(c.prismatic, 1);
    assert_int_equal(c.start_counts, 125000); /* lower limit, 1 um per count */
    ks_drive_config_joint(&c, &m, 2, 0.03, 9);
    assert_int_equal(c.start_counts, (int32_t)lround(-0.5 * fx_counts_per_rad())); /* upper limit */
    ks_drive_config_joint(&c, &m, 3, 0.03, 9);
    assert_int_equal(c.node, 4);
    assert_int_equal(c.start_counts, 0);
    /* and the drive starts there */
    ks_drive_config_joint(&c, &m, 1, 0.03, 9);
    fx_init_cfg(&X, &c);
    assert_int_equal(fx_read_value(&X, 0x6064, 0), 125000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lag_is_exponential),
        cmocka_unit_test(step_size_does_not_matter),
        cmocka_unit_test(velocity_actual_of_the_lag),
        cmocka_unit_test(velocity_limit_ramp_then_lag),
        cmocka_unit_test(velocity_limit_only),
        cmocka_unit_test(ramp_tracking_lag),
        cmocka_unit_test(encoder_quantization),
        cmocka_unit_test(clamp_at_limits_sets_internal_limit),
        cmocka_unit_test(target_jumps_counted),
        cmocka_unit_test(follows_only_when_enabled_in_csp),
        cmocka_unit_test(time_wraps_and_never_runs_back),
        cmocka_unit_test(config_from_the_robot_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
