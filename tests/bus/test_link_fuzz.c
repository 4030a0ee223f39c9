/* 10^5 random frames (ids 0..0x7FF, DLC 0..15, random bytes; half of them aimed at the host-link
 * and joint-bus ids) through ks_link_rx_frame, ks_link_setup_frame and every decoder of
 * firmware/link and firmware/bus, under ASan + UBSan, with the frame-by-frame checks of
 * tests/fuzz/link_checks.c (the libFuzzer harness's). Besides: the counters account for every frame
 * over the whole run, held poses are sane, and every path was taken.
 * KS_FUZZ_SEED=N changes the frames. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_cia.h"
#include "ks_link.h"
#include "link_checks.h"

#define N_FRAMES 100000

static uint64_t rng_state;

static uint32_t rnd(void) /* xorshift64* */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (uint32_t)((rng_state * 0x2545F4914F6CDD1Dull) >> 32);
}

static const uint32_t aimed_ids[] = {
    KS_ID_LINK_COMMAND, KS_ID_LINK_TASK, KS_ID_LINK_POSE_X, KS_ID_LINK_POSE_Y, KS_ID_LINK_POSE_Z,
    KS_ID_LINK_POSE_STAMP, KS_ID_FW_STATUS, KS_ID_FW_EE, KS_ID_FW_LOOP, KS_ID_FW_FAULT,
    KS_ID_NMT, KS_ID_SYNC, KS_ID_EMCY + 1, KS_ID_TPDO1 + 5, KS_ID_RPDO1 + 24, KS_ID_SDO_TX + 3,
    KS_ID_SDO_RX + 13, KS_ID_HEARTBEAT + 7, KS_ID_HEARTBEAT + 25, 0x68F, 0x694, 0x6A4};

static ks_can_frame random_frame(void)
{
    ks_can_frame f;
    uint32_t r = rnd() % 8;
    if (r < 4)
        f.id = rnd() & 0x7FFu;                       /* any id */
    else if (r < 6)
        f.id = KS_ID_LINK_POSE_X + (rnd() % 4);      /* pose parts */
    else if (r == 6)
        f.id = KS_ID_LINK_TASK;
    else
        f.id = aimed_ids[rnd() % (sizeof aimed_ids / sizeof aimed_ids[0])];
    static uint8_t next_part, seq, fid;
    if (r >= 4 && r < 6 && rnd() % 2 == 0) { /* the next part of a pose in order (noise in between) */
        f.id = KS_ID_LINK_POSE_X + next_part;
        f.dlc = 8;
        for (int i = 0; i < 8; i++) f.data[i] = (uint8_t)rnd();
        f.data[0] = seq;
        f.data[1] = fid;
        if (++next_part == 4) {
            next_part = 0;
            seq++;
            fid = (uint8_t)(rnd() % 8);
        }
        return f;
    }
    uint32_t d = rnd() % 16;
    f.dlc = (uint8_t)((rnd() % 4 != 0) ? 8 : d); /* 8 most often: frames that get past the DLC check */
    for (int i = 0; i < 8; i++) f.data[i] = (uint8_t)rnd();
    if (rnd() % 4 != 0) { /* mostly plausible values, so that poses and tasks can complete */
        if (f.id == KS_ID_LINK_TASK) {
            f.data[0] &= 1;                              /* EE */
            f.data[1] = (rnd() % 8 != 0) ? f.data[0] : (uint8_t)(f.data[1] % 9); /* frame id, 8 invalid */
            f.data[2] %= 7;                              /* field, 6 invalid */
            f.data[3] = (uint8_t)((rnd() % 16 != 0) ? 2 : rnd() % 10); /* n_ees, 0 and 9 invalid */
            if (rnd() % 16 == 0) f.data[7] |= 0x7F;      /* often a NaN or inf */
            else f.data[7] = 0x3F;                       /* else a finite value */
        } else {
            f.data[0] &= 3;                              /* seq */
            f.data[1] %= 9;                              /* frame id, 8 invalid */
        }
    }
    return f;
}

static void test_fuzz(void **state)
{
    (void)state;
    const char *seed = getenv("KS_FUZZ_SEED");
    rng_state = seed ? strtoull(seed, NULL, 0) : 0x6B73796E63ull; /* "ksync" */
    if (rng_state == 0) rng_state = 1;
    printf("fuzz: %d frames, seed 0x%llx\n", N_FRAMES, (unsigned long long)rng_state);

    static ks_link_rx rx;
    static ks_link_setup setup;
    ks_link_rx_init(&rx);
    ks_link_setup_init(&setup);
    uint32_t pose_frames = 0, task_frames = 0, completed = 0, ready = 0;
    for (int n = 0; n < N_FRAMES; n++) {
        ks_can_frame f = random_frame();
        int rc = link_check_rx_frame(&rx, &f);
        pose_frames += (uint32_t)(rc != -1);
        completed += (uint32_t)(rc == 1);
        int rs = link_check_setup_frame(&setup, &f);
        task_frames += (uint32_t)(f.id == KS_ID_LINK_TASK);
        ready += (uint32_t)(rs == 1);
        link_check_decoders(&f);
        bus_check_decoders(&f);
    }
    /* every pose-id frame: dropped (counted), stored in a completed pose, in a dropped partial
     * (at most 3 parts each) or in a pose still being assembled (at most 3 per frame id) */
    uint32_t accounted = 4 * rx.complete + ks_link_rx_dropped(&rx) - rx.partial;
    assert_int_equal(rx.complete, completed);
    assert_true(accounted <= pose_frames);
    assert_true(pose_frames - accounted <= 3 * rx.partial + 3 * KS_LINK_MAX_FRAMES);
    for (uint8_t id = 0; id < KS_LINK_MAX_FRAMES; id++)
        for (unsigned age = 0; age < 2; age++) {
            const ks_link_pose *p = ks_link_rx_pose(&rx, id, age);
            if (p == NULL) continue;
            assert_int_equal(p->frame_id, id);
            for (int i = 0; i < 3; i++) assert_true(isfinite(p->p[i]) && isfinite(p->rv[i]));
        }
    /* every task frame accepted or refused (the ready flag is checked frame by frame) */
    assert_int_equal(setup.accepted + ks_link_setup_refused(&setup), task_frames);
    printf("fuzz: %u pose frames: %u complete, %u partial, %u out of order, %u bad frame id, %u malformed\n",
           pose_frames, rx.complete, rx.partial, rx.out_of_order, rx.bad_frame_id, rx.malformed);
    printf("fuzz: %u task frames: %u accepted (%u times ready), %u refused, %u resets\n", task_frames,
           setup.accepted, ready, ks_link_setup_refused(&setup), setup.resets);
    assert_true(rx.complete > 0 && rx.partial > 0 && rx.out_of_order > 0 && rx.bad_frame_id > 0 && rx.malformed > 0);
    assert_true(ready > 0 && setup.resets > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_fuzz)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
