/* kinsync-soak: days of the firmware loop (app, CANopen manager, host link, 13 simulated drives of
 * dual_arm_13) on a virtual clock, with pose gaps from nothing to 2 h, operator commands, drive
 * faults, EMCYs, lost heartbeats, reboots and bus-offs at random instants; every period is checked
 * against the invariants of soak_check.h. Exit 0 when none was broken, 1 otherwise, 2 on bad usage. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ks_kin.h"
#include "ks_math.h"
#include "ks_robots.h"
#include "soak_check.h"

#define PERIOD_US 100000u   /* 10 Hz, the QEMU image's rate: a day is 864 000 periods */
#define TIMEOUT_US 250000u  /* poses stale after 250 ms */
#define HOUR 3600000000ull
#define TWO_PI 6.283185307179586

static const float GOAL[13] = {-2.0f, 1.97f, 0.0f, -1.76f, -0.01f, 0.22f, 0.01f, -0.33f, 0.01f, 0.47f, 0.0f, 2.58f, -3.14f};

typedef enum { F_DRIVE_FAULT, F_EMCY, F_EMCY_FAULT, F_HEARTBEAT, F_BUS_OFF, F_REBOOT, F_KINDS } fault_kind;
static const char *const FAULT_NAMES[F_KINDS] = {"drive fault", "EMCY", "EMCY+fault", "heartbeat lost", "bus-off",
                                                  "reboot"};

typedef struct {
    soak_bus bus;
    soak_check check;
    uint64_t rng;
    bool streaming;
    uint64_t next_toggle, longest_gap, gap_start;
    unsigned gaps;
    uint64_t next_fault, fault_end;
    int fault_node; /* drive of the fault in progress, -1: none */
    fault_kind fault;
    unsigned faults[F_KINDS];
    uint64_t next_operator;
    bool reset_sent;
    uint8_t seq, last_state;
    unsigned holds[16], runs, poses;
    uint64_t run_periods, periods;
} soak;

static uint64_t next_rand(soak *s)
{
    s->rng ^= s->rng << 13;
    s->rng ^= s->rng >> 7;
    s->rng ^= s->rng << 17;
    return s->rng;
}

static double uniform(soak *s, double lo, double hi) { return lo + (hi - lo) * (double)(next_rand(s) >> 11) * 0x1p-53; }

static uint64_t after(soak *s, double lo_s, double hi_s) { return s->bus.now + (uint64_t)(uniform(s, lo_s, hi_s) * 1e6); }

static void send_command(soak *s, uint8_t command)
{
    ks_link_command c = {command, 0, 0, 0, 0.0f};
    ks_can_frame f;
    if (ks_link_enc_command(&f, &c) == 0) soak_host_send(&s->bus, &f);
}

/* The task: EE i at its pose in GOAL, following frame 0 from the origin. */
static void send_task(soak *s)
{
    ks_kin k;
    ks_fk(s->bus.m, GOAL, &k);
    for (uint8_t i = 0; i < 2; i++) {
        float v[6];
        memcpy(v, k.ee[i].p, sizeof(float) * 3);
        ks_rot_log(k.ee[i].r, v + 3);
        for (uint8_t field = 0; field < KS_LINK_N_FIELDS; field++) {
            ks_link_task t = {i, 0, field, 2, v[field]};
            ks_can_frame f;
            if (ks_link_enc_task(&f, &t) == 0) soak_host_send(&s->bus, &f);
        }
    }
}

/* Frame 0 sways 2 cm along x and 0.05 rad about z: slow, always reachable. */
static void send_pose(soak *s)
{
    uint64_t stamp = s->bus.now - 2000u; /* captured 2 ms before the SYNC */
    double t = (double)(stamp % (600ull * 1000000u)) * 1e-6;
    ks_link_pose p = {.frame_id = 0, .seq = s->seq++, .stamp_us = (uint32_t)stamp};
    p.p[0] = (float)(0.02 * sin(TWO_PI * t / 20.0));
    p.rv[2] = (float)(0.05 * sin(TWO_PI * t / 30.0));
    ks_can_frame f[4];
    if (ks_link_enc_pose(f, &p) != 0) return;
    for (int k = 0; k < 4; k++) soak_host_send(&s->bus, &f[k]);
    s->check.last_pose_stamp = stamp;
    s->check.have_last = true;
    s->poses++;
}

/* Poses stream for 5 s to 10 min, then stop for up to 2 s or up to 2 h (half each). */
static void poses_step(soak *s)
{
    if (s->bus.now >= s->next_toggle) {
        s->streaming = !s->streaming;
        if (s->streaming) {
            uint64_t gap = s->bus.now - s->gap_start;
            if (gap > s->longest_gap) s->longest_gap = gap;
            s->next_toggle = after(s, 5.0, 600.0);
        } else {
            s->gaps++;
            s->gap_start = s->bus.now;
            s->next_toggle = next_rand(s) & 1 ? after(s, 0.0, 2.0) : after(s, 0.0, 7200.0);
        }
    }
    if (s->streaming) send_pose(s);
}

static void fault_start(soak *s)
{
    soak_bus *b = &s->bus;
    uint32_t t = (uint32_t)b->now;
    s->fault = (fault_kind)(next_rand(s) % F_KINDS);
    s->fault_node = (int)(next_rand(s) % b->m->n_joints);
    s->faults[s->fault]++;
    ks_drive *d = &b->drive[s->fault_node];
    switch (s->fault) {
    case F_DRIVE_FAULT: ks_drive_inject_fault(d, t); break;
    case F_EMCY: ks_drive_inject_emcy(d, 0x2310, 0, t); break;
    case F_EMCY_FAULT: ks_drive_inject_emcy(d, 0x4310, 1, t); break;
    case F_HEARTBEAT: ks_drive_set_silence(d, 1); break;
    case F_BUS_OFF: b->bus_off = true; break;
    case F_REBOOT: { /* power cycle: the drive's init clears what it is given from, so from copies */
        ks_drive_config c = d->cfg;
        ks_drive_init(d, &c, d->tx, t);
        break;
    }
    default: break;
    }
    s->fault_end = after(s, 0.05, 5.0);
}

static void fault_end(soak *s)
{
    s->bus.bus_off = false;
    ks_drive_restore(&s->bus.drive[s->fault_node], (uint32_t)s->bus.now);
    s->fault_node = -1;
    s->next_fault = after(s, 0.0, 2400.0); /* one every 20 min on average */
}

/* An operator who wants the robot running: fault reset, then start, every few seconds while it is not. */
static void operator_step(soak *s)
{
    if (s->bus.now < s->next_operator) return;
    s->next_operator = after(s, 1.0, 4.0);
    uint8_t st = s->bus.app.state;
    if (st == KS_LINK_STATE_RUN) {
        if (next_rand(s) % 400 == 0) send_command(s, next_rand(s) & 1 ? KS_LINK_CMD_STOP : KS_LINK_CMD_HOLD);
        return;
    }
    if (st == KS_LINK_STATE_FAULT || ((st == KS_LINK_STATE_HOLD || st == KS_LINK_STATE_READY) && !s->reset_sent)) {
        send_command(s, KS_LINK_CMD_FAULT_RESET);
        s->reset_sent = true;
    } else if (st == KS_LINK_STATE_HOLD || st == KS_LINK_STATE_READY) {
        send_command(s, KS_LINK_CMD_START);
        s->reset_sent = false;
    }
}

static void tally(soak *s)
{
    uint8_t st = s->bus.app.state;
    if (st == KS_LINK_STATE_RUN) s->run_periods++;
    if (st != s->last_state) {
        if (st == KS_LINK_STATE_HOLD || st == KS_LINK_STATE_FAULT) s->holds[s->bus.app.reason & 15u]++;
        if (st == KS_LINK_STATE_RUN) s->runs++;
        s->last_state = st;
    }
}

static void print_summary(const soak *s, FILE *f)
{
    const soak_bus *b = &s->bus;
    double days = (double)(s->periods * PERIOD_US) / 86400e6;
    fprintf(f, "soak: %.2f days, %llu periods, %llu clock wraps, RUN %.1f %% (%u entries), %u poses, %u pose gaps "
               "(longest %.2f h), %u queue losses\n",
            days, (unsigned long long)s->periods, (unsigned long long)(b->now >> 32), 100.0 * (double)s->run_periods / (double)s->periods,
            s->runs, s->poses, s->gaps, (double)s->longest_gap / (double)HOUR, b->lost);
    fprintf(f, "soak: faults injected:");
    for (int k = 0; k < F_KINDS; k++) fprintf(f, " %s %u,", FAULT_NAMES[k], s->faults[k]);
    fprintf(f, "\nsoak: holds and faults by reason:");
    for (int r = 1; r < 16; r++)
        if (s->holds[r]) fprintf(f, " %s %u,", ks_link_reason_name((uint8_t)r), s->holds[r]);
    fprintf(f, "\nsoak: app: poses bad stamp %lu, planner rejects %lu, commands blocked %lu, late plans %lu\n",
            (unsigned long)b->app.n.poses_bad_stamp, (unsigned long)b->app.n.planner_rejects,
            (unsigned long)b->app.n.commands_blocked, (unsigned long)b->app.n.late_plans);
    fprintf(f, "soak: invariants: %llu periods with motion, newest pose at most %.3f s old then (timeout %.3f s), "
               "largest target step %.2f of speed limit x period; %llu violations\n",
            (unsigned long long)s->check.motion_periods, (double)s->check.max_motion_age_us * 1e-6, TIMEOUT_US * 1e-6,
            s->check.max_step_ratio, (unsigned long long)s->check.violations);
}

int main(int argc, char **argv)
{
    double days = 3.0;
    unsigned long long seed = 1;
    int progress = 0;
    for (int i = 1; i < argc; i++) {
        char *end = NULL;
        if (!strcmp(argv[i], "--days") && i + 1 < argc) {
            days = strtod(argv[++i], &end);
            if (*end || !(days > 0.0 && days <= 3650.0)) {
                fprintf(stderr, "kinsync-soak: --days takes a number of days from 0 to 3650, not '%s'\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            seed = strtoull(argv[++i], &end, 10);
            if (*end || seed == 0) {
                fprintf(stderr, "kinsync-soak: --seed takes a whole number above 0, not '%s'\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(argv[i], "--progress")) {
            progress = 1;
        } else {
            fprintf(stderr, "usage: kinsync-soak [--days D] [--seed N] [--progress]\n");
            return 2;
        }
    }
    static soak s;
    memset(&s, 0, sizeof s);
    s.rng = seed * 0x9E3779B97F4A7C15ull;
    s.fault_node = -1;
    const ks_model *m = ks_robot_find("dual_arm_13");
    float q0[13];
    for (int j = 0; j < 13; j++) q0[j] = GOAL[j];
    soak_init(&s.bus, m, q0, PERIOD_US, TIMEOUT_US, 0x100000000ull - 30000000u); /* the first wrap after 30 s */
    uint64_t end = s.bus.now + (uint64_t)(days * 86400e6);
    s.next_fault = after(&s, 60.0, 600.0);
    uint64_t next_report = s.bus.now + 6 * HOUR;
    bool task_sent = false;
    while (s.bus.now < end) {
        if (!task_sent && s.bus.app.state == KS_LINK_STATE_READY) {
            send_task(&s);
            task_sent = true;
        }
        poses_step(&s);
        if (task_sent) operator_step(&s);
        if (s.fault_node < 0 && s.bus.now >= s.next_fault) fault_start(&s);
        else if (s.fault_node >= 0 && s.bus.now >= s.fault_end) fault_end(&s);
        soak_period(&s.bus);
        s.periods++;
        tally(&s);
        soak_check_period(&s.check, &s.bus, TIMEOUT_US);
        if (progress && s.bus.now >= next_report) {
            next_report += 6 * HOUR;
            fprintf(stderr, "soak: day %.2f of %.2f, RUN %.1f %%, %llu violations\n",
                    (double)(s.periods * PERIOD_US) / 86400e6, days, 100.0 * (double)s.run_periods / (double)s.periods,
                    (unsigned long long)s.check.violations);
        }
    }
    print_summary(&s, stdout);
    if (s.check.violations) printf("soak: FAILED, first violation: %s\n", s.check.first);
    return s.check.violations ? 1 : 0;
}
