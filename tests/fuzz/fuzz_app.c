/* libFuzzer harness: the firmware app loop (firmware/app) fed arbitrary frames while it runs the carry
 * reach on the in-memory rig of tests/app (13 simulated CiA 402 drives, a host streaming poses). Every
 * input starts from the same snapshot in RUN. Operations (one byte each, with their fields): a raw frame
 * to the app, a well-formed LINK_COMMAND with fuzzed fields, time passing (at most RUN_BUDGET_US per
 * input), the host's pose moved or made huge, pose streaming on or off, a drive fault, EMCY or silence.
 * Invariants: a joint command that is NaN or infinite is never turned into bus counts (ks_to_counts is
 * wrapped at link time: it must refuse, and the app must block that period's command); every frame lands in exactly one of the app's counters by its id range; the
 * state stays one of FW_STATUS's. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_input.h"
#include "fz_check.h"
#include "rig_carry.h"

#define RUN_BUDGET_US 200000u /* simulated time per input: 20 periods of 10 ms */

static uint32_t nonfinite_commands; /* non-finite positions the app asked to convert */

int __real_ks_to_counts(float q, int prismatic, int32_t *counts);
int __wrap_ks_to_counts(float q, int prismatic, int32_t *counts);
int __wrap_ks_to_counts(float q, int prismatic, int32_t *counts)
{
    int rc = __real_ks_to_counts(q, prismatic, counts);
    if (!isfinite(q)) {
        FZ_CHECK(rc != 0);
        nonfinite_commands++;
    }
    return rc;
}

static loop_rig rig, snapshot;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    FZ_CHECK(rig_start_carry(&rig, NULL));
    snapshot = rig;
    return 0;
}

static int joint_bus_id(uint32_t id)
{
    return id == 0x000 || (id >= 0x080 && id <= 0x0FF) || (id >= 0x180 && id <= 0x67F) || (id >= 0x700 && id <= 0x77F);
}

/* f to the app; it must land in the counter its id range names (docs/firmware.md, docs/bus.md) */
static void frame(const ks_can_frame *f)
{
    ks_app *a = &rig.app;
    ks_app_counters n = a->n;
    uint32_t co_malformed = a->co.malformed, task_frames = a->setup.accepted + ks_link_setup_refused(&a->setup);
    ks_app_on_frame(a, f, rig.now_us);
    int joint = f->id <= 0x7FFu && joint_bus_id(f->id), pose = f->id >= KS_ID_LINK_POSE_X && f->id <= KS_ID_LINK_POSE_STAMP;
    int task = f->id == KS_ID_LINK_TASK, command = f->id == KS_ID_LINK_COMMAND;
    FZ_CHECK(a->n.rx_malformed - n.rx_malformed == a->co.malformed - co_malformed);
    FZ_CHECK(joint || a->co.malformed == co_malformed);
    FZ_CHECK(a->setup.accepted + ks_link_setup_refused(&a->setup) - task_frames == (uint32_t)task);
    FZ_CHECK(a->n.commands - n.commands == (uint32_t)command);
    FZ_CHECK(a->n.rx_unknown - n.rx_unknown == (uint32_t)!(joint || pose || task || command));
}

static void command(fz_input *in)
{
    ks_link_command c = {(uint8_t)(fz_u8(in) % 9), (uint8_t)(fz_u8(in) % 3), (uint8_t)(fz_u8(in) % 3),
                         (uint8_t)(fz_u8(in) % 6), fz_f32(in)};
    ks_can_frame f;
    if (ks_link_enc_command(&f, &c) == 0) frame(&f);
}

/* the host's object pose: moved a little, or any float the link can carry */
static void move_pose(fz_input *in)
{
    float *v[6] = {&rig.pose.p[0], &rig.pose.p[1], &rig.pose.p[2], &rig.pose.rv[0], &rig.pose.rv[1], &rig.pose.rv[2]};
    uint8_t which = fz_u8(in);
    for (int k = 0; k < 6; k++) {
        if (!(which & (1u << k))) continue;
        *v[k] = (which & 0x80) ? fz_f32(in) : *v[k] + (float)(int8_t)fz_u8(in) / 256.0f;
    }
}

static void drive_event(fz_input *in)
{
    uint8_t op = fz_u8(in);
    ks_drive *d = &rig.drive[fz_u8(in) % rig.m->n_joints];
    switch (op % 6) {
    case 0: rig.host_sends_poses = !rig.host_sends_poses; break;
    case 1: ks_drive_inject_emcy(d, fz_u16(in), op & 8, rig.now_us); break;
    case 2: ks_drive_inject_fault(d, rig.now_us); break;
    case 3: ks_drive_set_silence(d, 1); break;
    case 4: ks_drive_set_stick(d, 1); break;
    default: ks_drive_restore(d, rig.now_us); break;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    rig = snapshot;
    uint32_t ran = 0;
    while (fz_more(&in)) {
        uint8_t op = fz_u8(&in);
        ks_can_frame f;
        switch (op % 6) {
        case 2: {
            uint32_t us = (1u + fz_u8(&in) % 100u) * 100u;
            if (ran + us > RUN_BUDGET_US) us = RUN_BUDGET_US - ran;
            uint32_t nonfinite = nonfinite_commands, blocked = rig.app.n.commands_blocked;
            rig_run(&rig, us);
            FZ_CHECK(nonfinite_commands == nonfinite || rig.app.n.commands_blocked > blocked);
            ran += us;
            break;
        }
        case 3: command(&in); break;
        case 4: move_pose(&in); break;
        case 5: drive_event(&in); break;
        default: f = fz_frame(&in); frame(&f); break;
        }
        FZ_CHECK(rig.app.state <= KS_LINK_STATE_FAULT);
    }
    return 0;
}
