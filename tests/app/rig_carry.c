#include "rig_carry.h"

#include <string.h>

#include "ks_math.h"
#include "ks_robots.h"

const float rig_carry_goal[13] = {-2.0f, 1.97f, 0.0f, -1.76f, -0.01f, 0.22f, 0.01f, -0.33f, 0.01f, 0.47f, 0.0f, 2.58f, -3.14f};

/* us of rig time in 1 ms steps, calling each_ms after each (when not NULL); stops early on state. */
static void advance(loop_rig *r, uint32_t us, uint8_t state, void (*each_ms)(const loop_rig *))
{
    for (uint32_t t = 0; t < us && r->app.state != state; t += 1000u) {
        rig_run(r, 1000u);
        if (each_ms) each_ms(r);
    }
}

int rig_start_carry(loop_rig *r, void (*each_ms)(const loop_rig *))
{
    const float *goal = rig_carry_goal;
    const ks_model *m = ks_robot_find("dual_arm_13");
    float q0[13];
    for (int j = 0; j < 13; j++) q0[j] = goal[j] + ((j % 2) ? -0.1f : 0.1f);
    rig_init(r, m, q0, 10000u);
    advance(r, 3000000u, KS_LINK_STATE_READY, each_ms);
    if (r->app.state != KS_LINK_STATE_READY) return 0;
    ks_kin k;
    ks_fk(m, goal, &k);
    ks_pose grasp[2];
    for (int i = 0; i < 2; i++) {
        memcpy(grasp[i].p, k.ee[i].p, sizeof grasp[i].p);
        ks_rot_log(k.ee[i].r, grasp[i].rv);
    }
    rig_send_task(r, grasp);
    r->host_sends_poses = true;
    advance(r, 100000u, 0xFF, each_ms);
    rig_send_command(r, KS_LINK_CMD_START);
    advance(r, 20000u, 0xFF, each_ms);
    return r->app.state == KS_LINK_STATE_RUN;
}
