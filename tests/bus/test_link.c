/* firmware/link: pose reassembly (every drop path counted, the two poses the app interpolates
 * between), task-setup accumulator (every refusal counted, resets), encoder refusals and rounding,
 * command check and value names. Byte layouts against the DBC: tests/bus/test_dbc_codecs.py. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ks_link.h"

/* ---- helpers ---- */

static ks_can_frame part(uint8_t k, uint8_t seq, uint8_t frame_id, float pos, float rot)
{
    ks_can_frame f;
    ks_link_pose_part p = {.part = k, .seq = seq, .frame_id = frame_id, .pos = pos, .rot = rot,
                           .stamp_us = 1000u * seq, .quality = 200, .flags = 1};
    assert_int_equal(ks_link_enc_pose_part(&f, &p), 0);
    return f;
}

static ks_link_pose make_pose(uint8_t frame_id, uint8_t seq, float base)
{
    ks_link_pose p = {.frame_id = frame_id, .seq = seq, .stamp_us = 10000u * seq + 7u, .quality = 99, .flags = 2};
    for (int i = 0; i < 3; i++) {
        p.p[i] = base + 0.25f * (float)i;    /* multiples of 1/4: exact on the wire */
        p.rv[i] = -0.5f + 0.125f * (float)i;
    }
    return p;
}

/* Feeds the 4 frames of pose p; returns what the last one returned. */
static int feed_pose(ks_link_rx *rx, const ks_link_pose *p)
{
    ks_can_frame f[4];
    assert_int_equal(ks_link_enc_pose(f, p), 0);
    for (int k = 0; k < 3; k++) assert_int_equal(ks_link_rx_frame(rx, &f[k]), 0);
    return ks_link_rx_frame(rx, &f[3]);
}

static void expect_pose(const ks_link_pose *got, const ks_link_pose *want)
{
    assert_non_null(got);
    assert_int_equal(got->frame_id, want->frame_id);
    assert_int_equal(got->seq, want->seq);
    for (int i = 0; i < 3; i++) {
        assert_true(got->p[i] == want->p[i]);
        assert_true(got->rv[i] == want->rv[i]);
    }
    assert_int_equal(got->stamp_us, want->stamp_us);
    assert_int_equal(got->quality, want->quality);
    assert_int_equal(got->flags, want->flags);
}

static void expect_rx(const ks_link_rx *rx, uint32_t complete, uint32_t partial, uint32_t out_of_order,
                      uint32_t bad_frame_id, uint32_t malformed)
{
    assert_int_equal(rx->complete, complete);
    assert_int_equal(rx->partial, partial);
    assert_int_equal(rx->out_of_order, out_of_order);
    assert_int_equal(rx->bad_frame_id, bad_frame_id);
    assert_int_equal(rx->malformed, malformed);
    assert_int_equal(ks_link_rx_dropped(rx), partial + out_of_order + bad_frame_id + malformed);
}

/* ---- pose reassembly ---- */

static void test_pose_complete_and_history(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    assert_null(ks_link_rx_pose(&rx, 0, 0));
    ks_link_pose a = make_pose(3, 10, 0.5f), b = make_pose(3, 11, 1.5f), c = make_pose(3, 12, -2.0f);

    assert_int_equal(feed_pose(&rx, &a), 1);
    expect_pose(ks_link_rx_pose(&rx, 3, 0), &a);
    assert_null(ks_link_rx_pose(&rx, 3, 1)); /* one pose: nothing to interpolate from yet */
    assert_int_equal(rx.slot[3].n_complete, 1);

    assert_int_equal(feed_pose(&rx, &b), 1);
    expect_pose(ks_link_rx_pose(&rx, 3, 0), &b); /* newest */
    expect_pose(ks_link_rx_pose(&rx, 3, 1), &a); /* the one before */
    assert_int_equal(feed_pose(&rx, &c), 1);
    expect_pose(ks_link_rx_pose(&rx, 3, 0), &c);
    expect_pose(ks_link_rx_pose(&rx, 3, 1), &b);
    assert_null(ks_link_rx_pose(&rx, 3, 2));
    assert_null(ks_link_rx_pose(&rx, KS_LINK_MAX_FRAMES, 0));
    assert_null(ks_link_rx_pose(&rx, 2, 0)); /* other frame ids untouched */
    assert_int_equal(rx.slot[3].n_complete, 3);
    expect_rx(&rx, 3, 0, 0, 0, 0);
}

static void test_pose_values_on_the_wire(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    /* decimal values: the decoder returns the float nearest to raw * LSB */
    ks_link_pose p = {.frame_id = 0, .seq = 200, .p = {0.115841f, -1.5f, 12.000001f},
                      .rv = {1.2092f, -3.1416f, 0.0f}, .stamp_us = 0xFFFFFFFFu, .quality = 255, .flags = 0x80};
    assert_int_equal(feed_pose(&rx, &p), 1);
    const ks_link_pose *g = ks_link_rx_pose(&rx, 0, 0);
    assert_true(g->p[0] == 115841.0f / 1e6f);
    assert_true(g->p[1] == -1.5f);
    assert_true(g->p[2] == 12000001.0f / 1e6f);
    assert_true(g->rv[0] == 12092.0f / 1e4f);
    assert_true(g->rv[1] == -31416.0f / 1e4f);
    assert_int_equal(g->stamp_us, 0xFFFFFFFFu);
    assert_int_equal(g->quality, 255);
    assert_int_equal(g->flags, 0x80);
}

static void test_pose_out_of_order(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    ks_can_frame x = part(KS_LINK_PART_X, 1, 0, 1, 0), y = part(KS_LINK_PART_Y, 1, 0, 1, 0),
                 z = part(KS_LINK_PART_Z, 1, 0, 1, 0), s = part(KS_LINK_PART_STAMP, 1, 0, 0, 0);
    /* X Z: Z skips Y -> Z dropped, the partial (X) dropped */
    assert_int_equal(ks_link_rx_frame(&rx, &x), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &z), 0);
    expect_rx(&rx, 0, 1, 1, 0, 0);
    /* then Y, Z, STAMP without their X: each dropped, no partial (nothing assembled) */
    assert_int_equal(ks_link_rx_frame(&rx, &y), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &z), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &s), 0);
    expect_rx(&rx, 0, 1, 4, 0, 0);
    /* a repeated part: X Y Y -> second Y dropped with its partial */
    assert_int_equal(ks_link_rx_frame(&rx, &x), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &y), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &y), 0);
    expect_rx(&rx, 0, 2, 5, 0, 0);
    /* reversed order: STAMP Z Y X -> three orphans, then an X being assembled */
    assert_int_equal(ks_link_rx_frame(&rx, &s), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &z), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &y), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &x), 0);
    expect_rx(&rx, 0, 2, 8, 0, 0);
    /* ... which completes in order */
    assert_int_equal(ks_link_rx_frame(&rx, &y), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &z), 0);
    assert_int_equal(ks_link_rx_frame(&rx, &s), 1);
    expect_rx(&rx, 1, 2, 8, 0, 0);
    /* a STAMP again after completion: nothing is being assembled */
    assert_int_equal(ks_link_rx_frame(&rx, &s), 0);
    expect_rx(&rx, 1, 2, 9, 0, 0);
}

static void test_pose_other_seq(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    ks_link_pose a = make_pose(1, 5, 0.0f);
    assert_int_equal(feed_pose(&rx, &a), 1);
    /* X Y of seq 6, then Z of seq 7: Z dropped, partial dropped, history still a */
    ks_can_frame x6 = part(KS_LINK_PART_X, 6, 1, 2, 0), y6 = part(KS_LINK_PART_Y, 6, 1, 2, 0),
                 z7 = part(KS_LINK_PART_Z, 7, 1, 2, 0), s6 = part(KS_LINK_PART_STAMP, 6, 1, 0, 0);
    ks_link_rx_frame(&rx, &x6);
    ks_link_rx_frame(&rx, &y6);
    assert_int_equal(ks_link_rx_frame(&rx, &z7), 0);
    expect_rx(&rx, 1, 1, 1, 0, 0);
    assert_int_equal(ks_link_rx_frame(&rx, &s6), 0); /* the rest of seq 6 can no longer complete */
    expect_rx(&rx, 1, 1, 2, 0, 0);
    expect_pose(ks_link_rx_pose(&rx, 1, 0), &a);
    assert_null(ks_link_rx_pose(&rx, 1, 1));
    /* STAMP of another seq right before completion */
    ks_can_frame z6 = part(KS_LINK_PART_Z, 6, 1, 2, 0), s9 = part(KS_LINK_PART_STAMP, 9, 1, 0, 0);
    ks_link_rx_frame(&rx, &x6);
    ks_link_rx_frame(&rx, &y6);
    ks_link_rx_frame(&rx, &z6);
    assert_int_equal(ks_link_rx_frame(&rx, &s9), 0);
    expect_rx(&rx, 1, 2, 3, 0, 0);
    expect_pose(ks_link_rx_pose(&rx, 1, 0), &a);
}

static void test_pose_x_restarts(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    /* X Y of seq 1, then a whole pose of seq 2: the partial of seq 1 dropped, seq 2 complete */
    ks_can_frame x1 = part(KS_LINK_PART_X, 1, 4, 1, 0), y1 = part(KS_LINK_PART_Y, 1, 4, 1, 0);
    ks_link_rx_frame(&rx, &x1);
    ks_link_rx_frame(&rx, &y1);
    ks_link_pose b = make_pose(4, 2, 3.0f);
    assert_int_equal(feed_pose(&rx, &b), 1);
    expect_rx(&rx, 1, 1, 0, 0, 0);
    expect_pose(ks_link_rx_pose(&rx, 4, 0), &b);
    /* the same X twice: the second restarts, the pose still completes (seq need not change) */
    ks_can_frame f[4];
    ks_link_enc_pose(f, &b);
    ks_link_rx_frame(&rx, &f[0]);
    assert_int_equal(ks_link_rx_frame(&rx, &f[0]), 0);
    ks_link_rx_frame(&rx, &f[1]);
    ks_link_rx_frame(&rx, &f[2]);
    assert_int_equal(ks_link_rx_frame(&rx, &f[3]), 1);
    expect_rx(&rx, 2, 2, 0, 0, 0);
    expect_pose(ks_link_rx_pose(&rx, 4, 1), &b);
}

static void test_pose_bad_frame_id_and_malformed(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    ks_link_pose a = make_pose(0, 1, 0.0f);
    ks_can_frame f[4];
    ks_link_enc_pose(f, &a);
    ks_link_rx_frame(&rx, &f[0]);
    ks_link_rx_frame(&rx, &f[1]);
    /* in between: parts of unknown frame ids and malformed parts, none disturbs the pose */
    ks_can_frame bad = part(KS_LINK_PART_Z, 1, KS_LINK_MAX_FRAMES, 0, 0);
    assert_int_equal(ks_link_rx_frame(&rx, &bad), 0);
    bad = part(KS_LINK_PART_X, 1, 255, 0, 0);
    assert_int_equal(ks_link_rx_frame(&rx, &bad), 0);
    expect_rx(&rx, 0, 0, 0, 2, 0);
    for (uint8_t dlc = 0; dlc <= 15; dlc++) {
        if (dlc == 8) continue;
        ks_can_frame m = f[2];
        m.dlc = dlc;
        assert_int_equal(ks_link_rx_frame(&rx, &m), 0);
    }
    expect_rx(&rx, 0, 0, 0, 2, 15);
    ks_link_rx_frame(&rx, &f[2]);
    assert_int_equal(ks_link_rx_frame(&rx, &f[3]), 1);
    expect_rx(&rx, 1, 0, 0, 2, 15);
    expect_pose(ks_link_rx_pose(&rx, 0, 0), &a);
}

static void test_pose_not_a_pose_id(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    const uint32_t ids[] = {0x000, 0x080, 0x181, 0x68F, KS_ID_LINK_COMMAND, KS_ID_LINK_TASK, 0x694, KS_ID_FW_STATUS, 0x7FF};
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++) {
        ks_can_frame f = {.id = ids[i], .dlc = 8};
        assert_int_equal(ks_link_rx_frame(&rx, &f), -1);
    }
    expect_rx(&rx, 0, 0, 0, 0, 0);
}

static void test_pose_interleaved_frames(void **state)
{
    (void)state;
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    ks_link_pose a = make_pose(0, 7, 1.0f), b = make_pose(7, 7, -1.0f);
    ks_can_frame fa[4], fb[4];
    ks_link_enc_pose(fa, &a);
    ks_link_enc_pose(fb, &b);
    for (int k = 0; k < 4; k++) {
        assert_int_equal(ks_link_rx_frame(&rx, &fa[k]), k == 3);
        assert_int_equal(ks_link_rx_frame(&rx, &fb[k]), k == 3);
    }
    expect_pose(ks_link_rx_pose(&rx, 0, 0), &a);
    expect_pose(ks_link_rx_pose(&rx, 7, 0), &b);
    expect_rx(&rx, 2, 0, 0, 0, 0);
}

/* ---- encoders ---- */

static void test_enc_pose_order_and_refusal(void **state)
{
    (void)state;
    ks_link_pose p = make_pose(2, 9, 0.75f);
    ks_can_frame f[4];
    assert_int_equal(ks_link_enc_pose(f, &p), 0);
    for (uint8_t k = 0; k < 4; k++) {
        assert_int_equal(f[k].id, KS_ID_LINK_POSE_X + k);
        assert_int_equal(f[k].dlc, 8);
        assert_int_equal(f[k].data[0], 9);
        assert_int_equal(f[k].data[1], 2);
        ks_link_pose_part q;
        assert_int_equal(ks_link_dec_pose_part(&f[k], &q), 0);
        assert_int_equal(q.part, k);
    }
    /* any component it cannot carry: -1 and nothing written */
    const float bad_p[] = {NAN, INFINITY, -INFINITY, 2147.4839f, -2147.4839f, 1e10f};
    const float bad_rv[] = {NAN, INFINITY, -INFINITY, 3.27675f, -3.27686f, 10.0f};
    for (size_t i = 0; i < sizeof bad_p / sizeof bad_p[0]; i++) {
        for (int c = 0; c < 6; c++) {
            ks_link_pose q = p;
            if (c < 3) q.p[c] = bad_p[i]; else q.rv[c - 3] = bad_rv[i];
            ks_can_frame g[4];
            memset(g, 0xA5, sizeof g);
            assert_int_equal(ks_link_enc_pose(g, &q), -1);
            for (size_t b = 0; b < sizeof g; b++) assert_int_equal(((const uint8_t *)g)[b], 0xA5);
        }
    }
    ks_link_pose_part s = {.part = 4};
    assert_int_equal(ks_link_enc_pose_part(f, &s), -1);
}

static int32_t raw_pos(float x)
{
    ks_can_frame f;
    ks_link_pose_part p = {.part = 0, .pos = x};
    if (ks_link_enc_pose_part(&f, &p) != 0) return INT32_MIN;
    return (int32_t)ks_get_u32(f.data + 2);
}

static int16_t raw_rot(float x)
{
    ks_can_frame f;
    ks_link_pose_part p = {.part = 1, .rot = x};
    if (ks_link_enc_pose_part(&f, &p) != 0) return 0x5A5A;
    return (int16_t)ks_get_u16(f.data + 6);
}

static void test_enc_rounding(void **state)
{
    (void)state;
    /* nearest, ties away from zero, exactly from the float value */
    assert_int_equal(raw_pos(0.0078125f), 7813);     /* 7812.5 exactly */
    assert_int_equal(raw_pos(-0.0078125f), -7813);
    assert_int_equal(raw_pos(0.0234375f), 23438);    /* 23437.5 */
    assert_int_equal(raw_pos(4.9e-7f), 0);
    assert_int_equal(raw_pos(5.1e-7f), 1);
    assert_int_equal(raw_pos(-5.1e-7f), -1);
    assert_int_equal(raw_pos(-0.0f), 0);
    assert_int_equal(raw_pos(1e-40f), 0);            /* subnormal */
    assert_int_equal(raw_pos(0.115841f), 115841);
    /* 1000.0000610...: x * 1e6f in float would give 1000000064 */
    assert_int_equal(raw_pos(1000.00006103515625f), 1000000061);
    assert_int_equal(raw_pos(2147.4836425781f), 2147483643);
    assert_int_equal(raw_pos(2147.4838867188f), INT32_MIN);   /* refused: rounds above INT32_MAX */
    assert_int_equal(raw_pos(-2147.4838867188f), INT32_MIN);  /* refused */
    assert_int_equal(raw_rot(0.03125f), 313);        /* 312.5 */
    assert_int_equal(raw_rot(-0.03125f), -313);
    assert_int_equal(raw_rot(3.2767f), 32767);
    assert_int_equal(raw_rot(-3.2768f), -32768);
    assert_int_equal(raw_rot(3.27675f), 0x5A5A);     /* refused: rounds to 32768 */
    assert_int_equal(raw_rot(-3.27686f), 0x5A5A);    /* refused: rounds to -32769 */
    assert_int_equal(raw_rot(NAN), 0x5A5A);
}

static void test_enc_refusals_leave_frame(void **state)
{
    (void)state;
    ks_can_frame f, keep;
    memset(&f, 0x3C, sizeof f);
    keep = f;
    ks_link_command c = {.command = KS_LINK_CMD_SET_MODE, .method = 2};
    assert_int_equal(ks_link_enc_command(&f, &c), -1);
    c = (ks_link_command){.command = KS_LINK_CMD_SET_MODE, .network = 2};
    assert_int_equal(ks_link_enc_command(&f, &c), -1);
    c = (ks_link_command){.command = KS_LINK_CMD_SET_PARAM, .param = 1, .value = NAN};
    assert_int_equal(ks_link_enc_command(&f, &c), -1);
    ks_link_task t = {.n_ees = 1, .field = 6};
    assert_int_equal(ks_link_enc_task(&f, &t), -1);
    t = (ks_link_task){.n_ees = 1, .value = -INFINITY};
    assert_int_equal(ks_link_enc_task(&f, &t), -1);
    ks_link_status s = {.state = 7};
    assert_int_equal(ks_link_enc_status(&f, &s), -1);
    const float bad_gain[] = {0.5f, 0.999994f, 1.65536f, 2.0f, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_gain / sizeof bad_gain[0]; i++) {
        ks_link_ee e = {.gain = bad_gain[i]};
        assert_int_equal(ks_link_enc_ee(&f, &e), -1);
    }
    ks_link_ee e = {.gain = 1.0f, .err_norm = NAN};
    assert_int_equal(ks_link_enc_ee(&f, &e), -1);
    assert_memory_equal(&f, &keep, sizeof f);
    /* gains at the ends of the range */
    e = (ks_link_ee){.ee = 3, .winner = true, .gain = 0.999996f, .err_norm = 0.25f};
    assert_int_equal(ks_link_enc_ee(&f, &e), 0);
    assert_int_equal(ks_get_u16(f.data + 2), 0);
    e.gain = 1.65535f;
    assert_int_equal(ks_link_enc_ee(&f, &e), 0);
    assert_int_equal(ks_get_u16(f.data + 2), 65535);
    ks_link_ee d;
    assert_int_equal(ks_link_dec_ee(&f, &d), 0);
    assert_true(fabsf(d.gain - 1.65535f) < 2e-7f);
    assert_true(d.winner);
    assert_true(d.err_norm == 0.25f);
}

static void test_decoders_check_id_and_dlc(void **state)
{
    (void)state;
    ks_link_command c = {.command = 1};
    ks_can_frame f;
    ks_link_enc_command(&f, &c);
    ks_link_command cc;
    ks_link_task t;
    ks_link_pose_part p;
    ks_link_status s;
    ks_link_ee e;
    ks_link_loop l;
    ks_link_fault x;
    assert_int_equal(ks_link_dec_command(&f, &cc), 0);
    assert_int_equal(ks_link_dec_task(&f, &t), -1);
    assert_int_equal(ks_link_dec_pose_part(&f, &p), -1);
    assert_int_equal(ks_link_dec_status(&f, &s), -1);
    assert_int_equal(ks_link_dec_ee(&f, &e), -1);
    assert_int_equal(ks_link_dec_loop(&f, &l), -1);
    assert_int_equal(ks_link_dec_fault(&f, &x), -1);
    for (uint8_t dlc = 0; dlc < 16; dlc++) {
        if (dlc == 8) continue;
        f.dlc = dlc;
        assert_int_equal(ks_link_dec_command(&f, &cc), -1);
    }
}

static void test_command_check(void **state)
{
    (void)state;
    for (unsigned cmd = 0; cmd < 256; cmd++) {
        ks_link_command c = {.command = (uint8_t)cmd, .param = 1, .value = 0.5f};
        assert_int_equal(ks_link_command_check(&c), (cmd >= 1 && cmd <= 7) ? 0 : -1);
    }
    ks_link_command c = {.command = KS_LINK_CMD_SET_MODE, .method = 1, .network = 1};
    assert_int_equal(ks_link_command_check(&c), 0);
    c.method = 2;
    assert_int_equal(ks_link_command_check(&c), -1);
    c.method = 0;
    c.network = 9;
    assert_int_equal(ks_link_command_check(&c), -1);
    c = (ks_link_command){.command = KS_LINK_CMD_SET_PARAM, .param = KS_LINK_PARAM_NETWORK_ETA, .value = 0.03f};
    assert_int_equal(ks_link_command_check(&c), 0);
    c.param = 0;
    assert_int_equal(ks_link_command_check(&c), -1);
    c.param = 5;
    assert_int_equal(ks_link_command_check(&c), -1);
    c.param = KS_LINK_PARAM_MU;
    c.value = NAN;
    assert_int_equal(ks_link_command_check(&c), -1);
    c.value = -INFINITY;
    assert_int_equal(ks_link_command_check(&c), -1);
    /* a NaN value passes the decoder: the check is where it is caught */
    uint8_t nan_bits[4] = {0x00, 0x00, 0xC0, 0x7F};
    ks_can_frame f = {.id = KS_ID_LINK_COMMAND, .dlc = 8, .data = {KS_LINK_CMD_SET_PARAM, 0, 0, 2}};
    memcpy(f.data + 4, nan_bits, 4);
    ks_link_command d;
    assert_int_equal(ks_link_dec_command(&f, &d), 0);
    assert_true(isnan(d.value));
    assert_int_equal(ks_link_command_check(&d), -1);
}

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(ks_link_cmd_name(KS_LINK_CMD_FAULT_RESET), "fault_reset");
    assert_string_equal(ks_link_cmd_name(0), "unknown");
    assert_string_equal(ks_link_cmd_name(7), "watchdog_test");
    assert_string_equal(ks_link_cmd_name(8), "unknown");
    assert_string_equal(ks_link_param_name(KS_LINK_PARAM_SUBBASE_GAIN), "subbase_gain");
    assert_string_equal(ks_link_param_name(0), "unknown");
    assert_string_equal(ks_link_state_name(KS_LINK_STATE_HOLD), "hold");
    assert_string_equal(ks_link_state_name(7), "unknown");
    assert_string_equal(ks_link_reason_name(KS_LINK_REASON_TASK_MISSING), "task_missing");
    assert_string_equal(ks_link_reason_name(11), "unknown");
    assert_string_equal(ks_link_reason_name(0xFFFFFFFFu), "unknown");
}

/* ---- task setup ---- */

static ks_can_frame task(uint8_t ee, uint8_t frame_id, uint8_t field, uint8_t n_ees, float value)
{
    ks_can_frame f;
    ks_link_task t = {.ee = ee, .frame_id = frame_id, .field = field, .n_ees = n_ees, .value = value};
    assert_int_equal(ks_link_enc_task(&f, &t), 0);
    return f;
}

/* Sends every field of a task of n EEs (EE i follows frame i + 1, field f = 0.01 * (10 i + f)). */
static int send_task(ks_link_setup *s, uint8_t n)
{
    int rc = -2;
    for (uint8_t i = 0; i < n; i++)
        for (uint8_t fl = 0; fl < KS_LINK_N_FIELDS; fl++) {
            ks_can_frame f = task(i, (uint8_t)(i + 1), fl, n, 0.01f * (float)(10 * i + fl));
            rc = ks_link_setup_frame(s, &f);
            assert_int_equal(rc, (i == n - 1 && fl == KS_LINK_N_FIELDS - 1) ? 1 : 0);
        }
    return rc;
}

static void test_setup_ready(void **state)
{
    (void)state;
    ks_link_setup s;
    ks_link_setup_init(&s);
    assert_false(s.ready);
    assert_int_equal(send_task(&s, 2), 1);
    assert_true(s.ready);
    assert_int_equal(s.n_ees, 2);
    assert_int_equal(s.accepted, 12);
    assert_int_equal(s.version, 12);
    assert_int_equal(s.resets, 0);
    assert_int_equal(ks_link_setup_refused(&s), 0);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(s.ee[i].frame_id, i + 1);
        assert_int_equal(s.ee[i].have, 0x3F);
        for (int fl = 0; fl < 6; fl++) assert_true(s.ee[i].grasp[fl] == 0.01f * (float)(10 * i + fl));
    }
    /* a field sent again while ready: updated, still ready, version moves */
    ks_can_frame f = task(1, 2, KS_LINK_FIELD_RZ, 2, -0.5f);
    assert_int_equal(ks_link_setup_frame(&s, &f), 1);
    assert_true(s.ee[1].grasp[KS_LINK_FIELD_RZ] == -0.5f);
    assert_int_equal(s.version, 13);
    /* fields in any order, one EE */
    ks_link_setup_init(&s);
    const uint8_t order[] = {5, 0, 3, 1, 4};
    for (size_t k = 0; k < sizeof order; k++) {
        f = task(0, 0, order[k], 1, 1.0f);
        assert_int_equal(ks_link_setup_frame(&s, &f), 0);
    }
    assert_false(s.ready);
    f = task(0, 0, 2, 1, 1.0f);
    assert_int_equal(ks_link_setup_frame(&s, &f), 1);
    assert_true(s.ready);
}

/* A refused frame changes its counter (one of s's) by one, and nothing else. */
static void expect_refused(ks_link_setup *s, const ks_can_frame *f, uint32_t *counter)
{
    size_t off = (size_t)((char *)counter - (char *)s);
    ks_link_setup before, after;
    memcpy(&before, s, sizeof before);
    uint32_t refused = ks_link_setup_refused(s);
    assert_int_equal(ks_link_setup_frame(s, f), 0);
    assert_int_equal(ks_link_setup_refused(s), refused + 1);
    memcpy(&after, s, sizeof after);
    uint32_t was, now;
    memcpy(&was, (char *)&before + off, sizeof was);
    memcpy(&now, (char *)&after + off, sizeof now);
    assert_int_equal(now, was + 1);
    memcpy((char *)&after + off, &was, sizeof was);
    assert_memory_equal(&after, &before, sizeof after);
}

static void test_setup_refusals(void **state)
{
    (void)state;
    ks_link_setup s;
    ks_link_setup_init(&s);
    assert_int_equal(send_task(&s, 2), 1);
    ks_can_frame f = task(0, 1, 0, 2, 1.0f);
    f.dlc = 7;
    expect_refused(&s, &f, &s.malformed);
    f.dlc = 0;
    expect_refused(&s, &f, &s.malformed);
    f = task(0, 1, 0, 0, 1.0f);
    expect_refused(&s, &f, &s.bad_n_ees);
    f = task(0, 1, 0, KS_LINK_MAX_EES + 1, 1.0f);
    expect_refused(&s, &f, &s.bad_n_ees);
    f = task(2, 1, 0, 2, 1.0f); /* ee == n_ees */
    expect_refused(&s, &f, &s.bad_ee);
    f = task(200, 1, 0, 2, 1.0f);
    expect_refused(&s, &f, &s.bad_ee);
    f = task(0, 1, 0, 2, 1.0f);
    f.data[2] = 6; /* field 6: the encoder refuses it, so build it by hand */
    expect_refused(&s, &f, &s.bad_field);
    f = task(0, KS_LINK_MAX_FRAMES, 0, 2, 1.0f);
    expect_refused(&s, &f, &s.bad_frame_id);
    f = task(0, 1, 0, 2, 1.0f);
    const uint32_t nonfinite[] = {0x7FC00000u, 0xFF800001u, 0x7F800000u, 0xFF800000u};
    for (size_t i = 0; i < 4; i++) {
        ks_put_u32(f.data + 4, nonfinite[i]);
        expect_refused(&s, &f, &s.bad_value);
    }
    /* a refused frame with another n_ees does not reset the task */
    f = task(0, 1, 0, 3, 1.0f);
    ks_put_u32(f.data + 4, 0x7FC00000u);
    expect_refused(&s, &f, &s.bad_value);
    assert_true(s.ready);
    assert_int_equal(s.n_ees, 2);
    assert_int_equal(s.resets, 0);
    /* not a task frame */
    ks_can_frame other = {.id = KS_ID_LINK_COMMAND, .dlc = 8};
    assert_int_equal(ks_link_setup_frame(&s, &other), -1);
    assert_int_equal(s.malformed, 2);
    assert_int_equal(s.bad_n_ees, 2);
    assert_int_equal(s.bad_ee, 2);
    assert_int_equal(s.bad_field, 1);
    assert_int_equal(s.bad_frame_id, 1);
    assert_int_equal(s.bad_value, 5);
    assert_int_equal(ks_link_setup_refused(&s), 13);
}

static void test_setup_reset_and_frame_change(void **state)
{
    (void)state;
    ks_link_setup s;
    ks_link_setup_init(&s);
    assert_int_equal(send_task(&s, 2), 1);
    /* a valid frame with another n_ees starts a new task */
    ks_can_frame f = task(2, 5, KS_LINK_FIELD_Z, 3, 0.125f);
    assert_int_equal(ks_link_setup_frame(&s, &f), 0);
    assert_int_equal(s.resets, 1);
    assert_false(s.ready);
    assert_int_equal(s.n_ees, 3);
    assert_int_equal(s.ee[0].have, 0);
    assert_int_equal(s.ee[1].have, 0);
    assert_int_equal(s.ee[2].have, 1u << KS_LINK_FIELD_Z);
    assert_int_equal(s.ee[2].frame_id, 5);
    assert_int_equal(send_task(&s, 3), 1); /* EE 2 now follows frame 3: its field Z is cleared first */
    assert_int_equal(s.frame_changes, 1);
    assert_int_equal(s.resets, 1);
    assert_true(s.ee[2].grasp[KS_LINK_FIELD_Z] == 0.01f * 22.0f);
    /* an EE's frame id changed mid-way: that EE starts over, the task is no longer ready */
    f = task(1, 7, KS_LINK_FIELD_RX, 3, 0.0f);
    assert_int_equal(ks_link_setup_frame(&s, &f), 0);
    assert_false(s.ready);
    assert_int_equal(s.frame_changes, 2);
    assert_int_equal(s.ee[1].have, 1u << KS_LINK_FIELD_RX);
    assert_int_equal(s.ee[1].frame_id, 7);
    assert_int_equal(s.ee[0].have, 0x3F);
    /* back to 2 EEs: a second reset */
    f = task(0, 1, 0, 2, 0.0f);
    ks_link_setup_frame(&s, &f);
    assert_int_equal(s.resets, 2);
    assert_int_equal(s.n_ees, 2);
    assert_int_equal(ks_link_setup_refused(&s), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pose_complete_and_history),
        cmocka_unit_test(test_pose_values_on_the_wire),
        cmocka_unit_test(test_pose_out_of_order),
        cmocka_unit_test(test_pose_other_seq),
        cmocka_unit_test(test_pose_x_restarts),
        cmocka_unit_test(test_pose_bad_frame_id_and_malformed),
        cmocka_unit_test(test_pose_not_a_pose_id),
        cmocka_unit_test(test_pose_interleaved_frames),
        cmocka_unit_test(test_enc_pose_order_and_refusal),
        cmocka_unit_test(test_enc_rounding),
        cmocka_unit_test(test_enc_refusals_leave_frame),
        cmocka_unit_test(test_decoders_check_id_and_dlc),
        cmocka_unit_test(test_command_check),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_setup_ready),
        cmocka_unit_test(test_setup_refusals),
        cmocka_unit_test(test_setup_reset_and_frame_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
