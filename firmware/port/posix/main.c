/* kinsync-fw: the firmware control loop as a Linux process on SocketCAN (the "native" board). */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ks_app.h"
#include "ks_co_cfg.h"
#include "ks_robots.h"
#include "lock_memory.h"
#include "socketcan.h"

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

/* 64 bits of CLOCK_MONOTONIC never wrap, so the loop's own schedule compares and subtracts them as
 * they are; the app gets the low 32 bits, its wrapping clock (ks_time.h). */
static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static uint32_t clock_us(void *ctx)
{
    (void)ctx;
    return (uint32_t)mono_us();
}

/* The app's frames of one loop pass leave together at its end (ks_socketcan_flush). */
static int send_frame(void *ctx, const ks_can_frame *f) { return ks_socketcan_queue(ctx, f); }

static void usage(FILE *f)
{
    fprintf(f, "usage: kinsync-fw --can IF --robot NAME [--rate HZ] [--silent-periods N] [--pose-timeout MS] [--help]\n"
               "Runs the kinsync planner loop on SocketCAN interface IF as the CANopen manager of the\n"
               "robot's CiA 402 drives (node j+1 drives joint j) and the end of the host link.\n"
               "  --can IF       CAN interface (can0 with a USB-CAN adapter, vcan0 in the rig)\n"
               "  --robot NAME   robot model:");
    for (const ks_model *const *m = ks_robots; *m; m++) fprintf(f, " %s", (*m)->name);
    fprintf(f, "\n  --rate HZ      control rate, SYNC period = 1/HZ (default 100, 1..1000)\n"
               "  --silent-periods N\n"
               "                 HOLD when a drive's TPDO1 is missing N periods in a row (default 3, 1..255)\n"
               "  --pose-timeout MS\n"
               "                 HOLD when an object pose is older than MS at a SYNC (default 200, 1..10000)\n");
}

/* v as a whole number from 1 to max, or 0 if it is not one */
static unsigned long whole_number(const char *v, unsigned long max)
{
    char *end;
    unsigned long n = strtoul(v, &end, 10);
    return (*v >= '0' && *v <= '9' && *end == '\0' && n <= max) ? n : 0;
}

typedef struct {
    const char *can;
    const ks_model *model;
    unsigned rate;
    unsigned silent_periods; /* 0: the app's default */
    unsigned pose_timeout_ms; /* 0: the app's default */
} options;

static int parse_args(int argc, char **argv, options *o)
{
    for (int a = 1; a < argc; a++) {
        const char *opt = argv[a];
        if (!strcmp(opt, "--help") || !strcmp(opt, "-h")) {
            usage(stdout);
            exit(0);
        }
        if (a + 1 >= argc) {
            fprintf(stderr, "kinsync-fw: %s needs a value (see --help)\n", opt);
            return -1;
        }
        const char *v = argv[++a];
        if (!strcmp(opt, "--can")) {
            o->can = v;
        } else if (!strcmp(opt, "--robot")) {
            o->model = ks_robot_find(v);
            if (!o->model) {
                fprintf(stderr, "kinsync-fw: unknown robot '%s' (see --help for the robots built in)\n", v);
                return -1;
            }
        } else if (!strcmp(opt, "--rate")) {
            unsigned long r = whole_number(v, 1000);
            if (r == 0) {
                fprintf(stderr, "kinsync-fw: --rate takes a whole number of Hz from 1 to 1000, not '%s'\n", v);
                return -1;
            }
            uint8_t pv;
            int8_t pe;
            if (1000000u % r != 0 || ks_co_period_code((uint32_t)(1000000u / r), &pv, &pe) != 0) {
                fprintf(stderr, "kinsync-fw: --rate %lu: the drives' interpolation period (0x60C2) cannot be %.1f us;"
                        " it must be a whole number of us of the form 1..255 x 10^e s (e.g. --rate 50, 100, 125, 200,"
                        " 250, 500, 1000)\n", r, 1e6 / (double)r);
                return -1;
            }
            o->rate = (unsigned)r;
        } else if (!strcmp(opt, "--silent-periods")) {
            unsigned long n = whole_number(v, 255);
            if (n == 0) {
                fprintf(stderr, "kinsync-fw: --silent-periods takes a whole number from 1 to 255, not '%s'\n", v);
                return -1;
            }
            o->silent_periods = (unsigned)n;
        } else if (!strcmp(opt, "--pose-timeout")) {
            unsigned long n = whole_number(v, 10000);
            if (n == 0) {
                fprintf(stderr, "kinsync-fw: --pose-timeout takes a whole number of ms from 1 to 10000, not '%s'\n", v);
                return -1;
            }
            o->pose_timeout_ms = (unsigned)n;
        } else {
            fprintf(stderr, "kinsync-fw: unknown option '%s' (see --help)\n", opt);
            return -1;
        }
    }
    if (!o->can || !o->model) {
        fprintf(stderr, "kinsync-fw: --can and --robot are required (see --help)\n");
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o = {.rate = 100, .silent_periods = 0};
    if (parse_args(argc, argv, &o) != 0) return 2;
    const char *can = o.can;
    const ks_model *model = o.model;
    const unsigned rate = o.rate;
    char why[256];
    static ks_socketcan bus;
    ks_lock_memory("kinsync-fw");
    if (ks_socketcan_open(&bus, can, why, sizeof why) != 0) {
        fprintf(stderr, "kinsync-fw: %s\n", why);
        return 1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    const uint64_t period = 1000000u / rate;
    ks_app_config cfg;
    ks_app_config_default(&cfg, model, (uint32_t)period);
    if (o.silent_periods) cfg.silent_periods = (uint8_t)o.silent_periods;
    if (o.pose_timeout_ms) cfg.targets.timeout_us = o.pose_timeout_ms * 1000u;
    cfg.clock = clock_us;
    static ks_app app;
    ks_can_tx tx = {send_frame, &bus};
    uint64_t now = mono_us(), next = now + period, next_status = now + 1000000u;
    ks_app_init(&app, &cfg, &tx, (uint32_t)now);
    fprintf(stderr, "kinsync-fw: %s on %s at %u Hz\n", model->name, can, rate);

    int status = 0; /* 1: the bus failed under the loop */
    while (!stop_requested) {
        /* sleep until the next period start or the app's next deadline, waking for frames */
        uint64_t wake = next, due = now + (bus.tx_n ? 1000u : ks_app_next_wakeup(&app, (uint32_t)now));
        if (due < wake) wake = due; /* frames the interface refused are retried within 1 ms */
        struct timespec ts = {0, 0};
        if (wake > now) ts = (struct timespec){(time_t)((wake - now) / 1000000u), (long)((wake - now) % 1000000u) * 1000};
        struct pollfd pfd = {bus.fd, POLLIN, 0};
        if (ppoll(&pfd, 1, &ts, NULL) < 0 && errno != EINTR) {
            fprintf(stderr, "kinsync-fw: poll on %s failed: %s\n", can, strerror(errno));
            status = 1;
            break;
        }
        ks_can_frame f;
        int r;
        while ((r = ks_socketcan_recv(&bus, &f)) == 1) ks_app_on_frame(&app, &f, (uint32_t)mono_us());
        if (r < 0) {
            fprintf(stderr, "kinsync-fw: reading %s failed: %s (interface down?)\n", can, strerror(errno));
            status = 1;
            break;
        }
        now = mono_us();
        if (now >= next) {
            uint32_t missed = (uint32_t)((now - next) / period); /* whole periods the loop slept through */
            next += (uint64_t)(missed + 1) * period;
            ks_socketcan_new_period(&bus); /* first: the app's frames from here on are the new period's */
            ks_app_period(&app, (uint32_t)now, missed);
        }
        ks_app_poll(&app, (uint32_t)now);
        ks_socketcan_flush(&bus);
        if (now >= next_status) {
            char line[200];
            ks_app_status_line(&app, line, sizeof line);
            fprintf(stderr, "kinsync-fw: %s | tx refused %lu stale %lu\n", line, (unsigned long)bus.tx_refused,
                    (unsigned long)bus.tx_stale);
            next_status += 1000000u;
        }
    }
    fprintf(stderr, "kinsync-fw: stopping: drives to a safe state\n");
    ks_socketcan_new_period(&bus); /* the shutdown's RPDOs and SYNC are a period of their own */
    ks_app_shutdown(&app, (uint32_t)mono_us());
    ks_socketcan_flush(&bus);
    ks_socketcan_close(&bus);
    return status;
}
