/* Writes a candump -L log (what `candump -L can0` prints) of the in-memory rig of tests/app: the drives'
 * configuration, enable, the task upload, poses, START and the carry reach in RUN, then HOLD, a fault
 * reset after an EMCY, and STOP. The seed log of tests/fuzz/seeds.py until a log of the real rig replaces it:
 *   rig_candump > rig.candump */
#include <stdio.h>

#include "rig_carry.h"

static loop_rig rig;
static unsigned printed;

/* The frames delivered since the last call, stamped with the rig's time (1 ms steps). */
static void print_new(const loop_rig *r)
{
    for (; printed < r->n_log; printed++) {
        const ks_can_frame *f = &r->log[printed].f;
        printf("(%010u.%06u) vcan0 %03X#", 1700000000u + r->now_us / 1000000u, r->now_us % 1000000u, (unsigned)f->id);
        for (int k = 0; k < f->dlc && k < 8; k++) printf("%02X", f->data[k]);
        printf("\n");
    }
}

static void run(uint32_t us)
{
    for (uint32_t t = 0; t < us; t += 1000u) {
        rig_run(&rig, 1000u);
        print_new(&rig);
    }
}

int main(void)
{
    if (!rig_start_carry(&rig, print_new)) {
        fprintf(stderr, "rig_candump: the rig did not reach RUN\n");
        return 1;
    }
    run(500000u);
    rig_send_command(&rig, KS_LINK_CMD_HOLD);
    run(50000u);
    ks_drive_inject_emcy(&rig.drive[2], 0x2310, 1, rig.now_us);
    run(50000u);
    rig_send_command(&rig, KS_LINK_CMD_FAULT_RESET);
    run(200000u);
    rig_send_command(&rig, KS_LINK_CMD_START);
    run(200000u);
    rig_send_command(&rig, KS_LINK_CMD_STOP);
    run(50000u);
    rig_free(&rig);
    return 0;
}
