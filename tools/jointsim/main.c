/* kinsync-jointsim: simulated CiA 402 drives, one per joint of a robot, on one SocketCAN interface.
 * The drive logic is drive.c (no OS); this file is the Linux side: options, the raw CAN socket, the event
 * loop (poll on the socket, a 1 ms timer, the control FIFO and the signals), logging. docs/jointsim.md. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>


#include "control.h"
#include "drive.h"
#include "ks_cia.h"
#include "ks_counts.h"
#include "ks_robots.h"
#include "lock_memory.h"
#include "socketcan.h"

#define PROG "kinsync-jointsim"
#define MAX_INJECTS 64
#define TICK_NS 5000000L /* 5 ms: heartbeats and injections; the dynamics are exact at any step */

static const char usage_text[] =
    "usage: " PROG " --can IF --robot NAME [options]\n"
    "Simulated CiA 402 drives (CSP) for every joint of a robot on SocketCAN interface IF:\n"
    "joint j is node j+1. NMT, heartbeat (0x1017), expedited SDO server, RPDO1/TPDO1 at SYNC,\n"
    "first-order lag following with the robot's velocity limits, fault injection.\n"
    "\n"
    "  --can IF            CAN interface (vcan0 in the rig, can0 on a real bus)\n"
    "  --robot NAME        robot model (its joint count, limits and velocities)\n"
    "  --nodes N           simulate the first N joints only (default: all)\n"
    "  --tau S             lag time constant in seconds (default 0.02; 0: velocity limit only)\n"
    "  --start Q1,Q2,...   joint positions at power-on, rad (or m), one per drive (default 0)\n"
    "  --control PATH      read actions, one per line, from PATH: a FIFO (created when missing)\n"
    "                      or a regular file that is followed as it grows\n"
    "  --inject 'T:ACTION' run ACTION T seconds after start (repeatable), e.g. '2.5:silence 3'\n"
    "  --seed N            seed of the frame-drop random streams (default 1)\n"
    "  --log FILE          log actions, state changes and the 1 s status line to FILE (default stderr)\n"
    "  --help              this text\n"
    "\n"
    "Actions (NODE is 1..N or all):\n"
    "  silence NODE        the drive sends nothing and answers nothing\n"
    "  restore NODE        end silence, a muted heartbeat, stick and drop; clear an EMCY warning\n"
    "  noheartbeat NODE    the drive sends no heartbeat; PDOs, SDO answers and EMCY go on\n"
    "  stick NODE          position frozen although enabled\n"
    "  emcy NODE CODE [fault]  send EMCY 0x80+NODE with CODE (e.g. 0x2310); fault: enter FAULT\n"
    "  fault NODE          FAULT state (statusword fault bit), no EMCY\n"
    "  drop FRACTION       every drive loses that fraction of its outgoing frames (0..1)\n"
    "  drop NODE FRACTION  one drive does\n"
    "  status              print the status line now\n"
    "  quit                stop (as SIGINT / SIGTERM do)\n"
    "\n"
    "Exit status: 0 stopped by signal or quit, 1 runtime error (no CAN, no interface), 2 bad option.\n";

typedef struct {
    double t;
    ks_action a;
    int done;
} inject;

static FILE *log_fp;
static struct timespec t0;
static ks_socketcan bus;

static double elapsed_s(void)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(now.tv_sec - t0.tv_sec) + (double)(now.tv_nsec - t0.tv_nsec) * 1e-9;
}

static uint32_t now_us(void)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    int64_t us = (int64_t)(now.tv_sec - t0.tv_sec) * 1000000 + (now.tv_nsec - t0.tv_nsec) / 1000;
    return (uint32_t)us;
}

static void logf_(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void logf_(const char *fmt, ...)
{
    fprintf(log_fp, "[%9.3f] ", elapsed_s());
    va_list ap;
    va_start(ap, fmt);
    vfprintf(log_fp, fmt, ap);
    va_end(ap);
    fputc('\n', log_fp);
    fflush(log_fp);
}

#define EXIT_RUNTIME 1 /* no CAN, no interface, a file that cannot be opened */
#define EXIT_USAGE 2   /* bad option */

/* Prints "kinsync-jointsim: error: MESSAGE" on stderr and exits with status; a usage error also points to
 * --help. */
static void die(int status, const char *fmt, ...) __attribute__((format(printf, 2, 3), noreturn));
static void die(int status, const char *fmt, ...)
{
    fprintf(stderr, PROG ": error: ");
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    if (status == EXIT_USAGE) fprintf(stderr, "(" PROG " --help lists the options)\n");
    exit(status);
}

/* ---- CAN ---------------------------------------------------------------------------------------- */

/* Answers go out together when the event that caused them is handled (one sendmmsg for the 13
 * TPDOs of a SYNC): the frames of one loop pass are queued, then flushed. */
static int can_send(void *ctx, const ks_can_frame *f)
{
    (void)ctx;
    return ks_socketcan_queue(&bus, f);
}

/* The drives hear NMT, SYNC, their RPDO1 and SDO requests; the socket filters out the rest. */
static void open_can(const char *ifname)
{
    char why[256];
    if (ks_socketcan_open(&bus, ifname, why, sizeof why) != 0) die(EXIT_RUNTIME, "%s", why);
    const struct can_filter only[] = {{KS_ID_NMT, CAN_SFF_MASK}, {KS_ID_SYNC, CAN_SFF_MASK},
                                      {KS_ID_RPDO1, 0x780}, {KS_ID_SDO_RX, 0x780}};
    if (ks_socketcan_filter(&bus, only, sizeof only / sizeof only[0]) != 0)
        die(EXIT_RUNTIME, "cannot set the CAN filter on '%s': %s", ifname, strerror(errno));
}

/* ---- control input ------------------------------------------------------------------------------ */

typedef struct {
    const char *path;
    int fd;
    int is_fifo;
    int created;
    char line[256];
    size_t used;
    int overflow;
} control_in;

static void open_control(control_in *c, const char *path)
{
    memset(c, 0, sizeof *c);
    c->fd = -1;
    c->path = path;
    if (path == NULL) return;
    struct stat st;
    if (stat(path, &st) != 0) {
        if (errno != ENOENT) die(EXIT_RUNTIME, "control '%s': %s", path, strerror(errno));
        if (mkfifo(path, 0600) != 0)
            die(EXIT_RUNTIME, "cannot create the control FIFO '%s': %s", path, strerror(errno));
        c->created = 1;
        if (stat(path, &st) != 0) die(EXIT_RUNTIME, "control '%s': %s", path, strerror(errno));
    }
    if (S_ISFIFO(st.st_mode)) {
        /* read-write: we hold a writer ourselves, so writers coming and going never make it hang up */
        c->fd = open(path, O_RDWR | O_NONBLOCK | O_CLOEXEC);
        c->is_fifo = 1;
    } else if (S_ISREG(st.st_mode)) {
        c->fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    } else {
        die(EXIT_RUNTIME, "control '%s' is neither a FIFO nor a regular file", path);
    }
    if (c->fd < 0) die(EXIT_RUNTIME, "cannot open control '%s': %s", path, strerror(errno));
}

typedef struct {
    ks_drive *drives;
    int n;
    uint32_t frames_in;
    int quit;
} sim;

static void status_line(const sim *s)
{
    char buf[2048];
    ks_status_format(buf, sizeof buf, s->frames_in, s->drives, s->n);
    logf_("status %s", buf);
}

static void run_action(sim *s, const ks_action *a, const char *origin)
{
    char text[96];
    ks_action_format(a, text, sizeof text);
    if (a->kind == KS_ACT_STATUS) {
        status_line(s);
        return;
    }
    if (a->kind == KS_ACT_QUIT) {
        logf_("%s: quit", origin);
        s->quit = 1;
        return;
    }
    if (ks_action_apply(a, s->drives, s->n, now_us()) != 0) {
        logf_("%s: %s: no node %u (drives are 1..%d)", origin, text, (unsigned)a->node, s->n);
        return;
    }
    logf_("%s: %s", origin, text);
}

static void control_line(sim *s, const char *line)
{
    ks_action a;
    char err[200];
    int r = ks_action_parse(line, &a, err, sizeof err);
    if (r < 0)
        logf_("control: ignored '%s': %s", line, err);
    else if (r > 0)
        run_action(s, &a, "control");
}

static void read_control(control_in *c, sim *s)
{
    if (c->fd < 0) return;
    char buf[512];
    for (;;) {
        ssize_t r = read(c->fd, buf, sizeof buf);
        if (r <= 0) {
            if (r < 0 && errno != EAGAIN && errno != EINTR) logf_("control: read: %s", strerror(errno));
            return;
        }
        for (ssize_t i = 0; i < r; i++) {
            char ch = buf[i];
            if (ch == '\n') {
                c->line[c->used] = '\0';
                if (c->overflow)
                    logf_("control: ignored a line longer than %zu characters", sizeof c->line - 1);
                else
                    control_line(s, c->line);
                c->used = 0;
                c->overflow = 0;
            } else if (c->used + 1 < sizeof c->line) {
                c->line[c->used++] = ch == '\r' ? ' ' : ch;
            } else {
                c->overflow = 1;
            }
        }
    }
}

/* ---- state change log --------------------------------------------------------------------------- */

typedef struct {
    uint8_t nmt;
    ks_drive_state state;
    uint32_t aborts;
} snapshot;

static void log_changes(const sim *s, snapshot *snap)
{
    for (int i = 0; i < s->n; i++) {
        const ks_drive *d = &s->drives[i];
        if (d->nmt != snap[i].nmt)
            logf_("node %u: NMT %s -> %s", (unsigned)d->cfg.node, ks_drive_nmt_name(snap[i].nmt),
                  ks_drive_nmt_name(d->nmt));
        if (d->state != snap[i].state)
            logf_("node %u: 402 %s -> %s (statusword 0x%04X)", (unsigned)d->cfg.node, ks_drive_state_name(snap[i].state),
                  ks_drive_state_name(d->state), (unsigned)ks_drive_statusword(d));
        if (d->stats.sdo_aborts != snap[i].aborts)
            logf_("node %u: SDO abort 0x%04X:%02X code 0x%08X", (unsigned)d->cfg.node, (unsigned)d->last_abort_index,
                  (unsigned)d->last_abort_sub, (unsigned)d->last_abort_code);
        snap[i].nmt = d->nmt;
        snap[i].state = d->state;
        snap[i].aborts = d->stats.sdo_aborts;
    }
}

/* ---- options ------------------------------------------------------------------------------------ */

static long parse_long(const char *opt, const char *s, long lo, long hi)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi)
        die(EXIT_USAGE, "%s '%s' is not an integer in %ld..%ld", opt, s, lo, hi);
    return v;
}

static int parse_start(const char *s, double *q, int max)
{
    int n = 0;
    const char *p = s;
    for (;;) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (errno != 0 || end == p || !isfinite(v)) die(EXIT_USAGE, "--start '%s': '%s' is not a number", s, p);
        if (n == max) die(EXIT_USAGE, "--start '%s': more than %d values", s, max);
        q[n++] = v;
        if (*end == '\0') return n;
        if (*end != ',') die(EXIT_USAGE, "--start '%s': values are separated by commas", s);
        p = end + 1;
    }
}

/* The log is created only once the bus is open, so that a failed start leaves an earlier log as it was.
 * Until then this checks, without touching it, that it can be: a file we may write, or a new one in a
 * directory we may write. */
static void check_log_path(const char *path)
{
    struct stat st;
    char dir[PATH_MAX];
    int err = 0;
    if (*path == '\0')
        err = ENOENT;
    else if (stat(path, &st) == 0)
        err = S_ISDIR(st.st_mode) ? EISDIR : access(path, W_OK) != 0 ? errno : 0;
    else if (errno != ENOENT)
        err = errno;
    else if (snprintf(dir, sizeof dir, "%s", path) >= (int)sizeof dir)
        err = ENAMETOOLONG;
    else if (access(dirname(dir), W_OK | X_OK) != 0)
        err = errno;
    if (err != 0) die(EXIT_RUNTIME, "cannot write the log '%s': %s", path, strerror(err));
}

static void list_robots(void)
{
    fprintf(stderr, "robots:");
    for (int i = 0; ks_robots[i] != NULL; i++) fprintf(stderr, " %s", ks_robots[i]->name);
    fprintf(stderr, "\n");
}

int main(int argc, char **argv)
{
    const char *ifname = NULL, *robot = NULL, *control_path = NULL, *log_path = NULL, *start_arg = NULL;
    long nodes = -1, seed = 1;
    double tau = 0.02;
    static inject injects[MAX_INJECTS];
    int n_injects = 0;

    enum { O_CAN = 1, O_ROBOT, O_NODES, O_TAU, O_CONTROL, O_INJECT, O_SEED, O_LOG, O_START, O_HELP };
    static const struct option opts[] = {
        {"can", required_argument, NULL, O_CAN},       {"robot", required_argument, NULL, O_ROBOT},
        {"nodes", required_argument, NULL, O_NODES},   {"tau", required_argument, NULL, O_TAU},
        {"control", required_argument, NULL, O_CONTROL}, {"inject", required_argument, NULL, O_INJECT},
        {"seed", required_argument, NULL, O_SEED},     {"log", required_argument, NULL, O_LOG},
        {"start", required_argument, NULL, O_START},   {"help", no_argument, NULL, O_HELP},
        {NULL, 0, NULL, 0}};
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":", opts, NULL)) != -1) {
        switch (c) {
        case O_CAN: ifname = optarg; break;
        case O_ROBOT: robot = optarg; break;
        case O_NODES: nodes = parse_long("--nodes", optarg, 1, KS_BUS_MAX_NODE); break;
        case O_TAU: {
            char *end;
            errno = 0;
            tau = strtod(optarg, &end);
            if (errno != 0 || end == optarg || *end != '\0' || !(tau >= 0.0 && tau <= 10.0))
                die(EXIT_USAGE, "--tau '%s' is not a time constant in 0..10 s", optarg);
            break;
        }
        case O_CONTROL: control_path = optarg; break;
        case O_INJECT: {
            if (n_injects == MAX_INJECTS) die(EXIT_USAGE, "more than %d --inject actions", MAX_INJECTS);
            char err[256];
            inject *in = &injects[n_injects];
            if (ks_inject_parse(optarg, &in->t, &in->a, err, sizeof err) != 0) die(EXIT_USAGE, "%s", err);
            n_injects++;
            break;
        }
        case O_SEED: seed = parse_long("--seed", optarg, 0, 0xFFFFFFFFL); break;
        case O_LOG: log_path = optarg; break;
        case O_START: start_arg = optarg; break;
        case O_HELP: fputs(usage_text, stdout); return 0;
        case ':': die(EXIT_USAGE, "option %s needs a value", argv[optind - 1]);
        default:
            /* optopt: the letter of an unknown short option (argv[optind - 1] may be an earlier word when it
             * stands in a group such as -xy), the value of a long option given "=VALUE" it does not take */
            if (optopt > ' ' && optopt < 0x7F) die(EXIT_USAGE, "unknown option '-%c'", optopt);
            if (optopt == O_HELP) die(EXIT_USAGE, "option --help takes no value ('%s')", argv[optind - 1]);
            die(EXIT_USAGE, "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc) die(EXIT_USAGE, "unexpected argument '%s'", argv[optind]);
    if (ifname == NULL) die(EXIT_USAGE, "--can IF is required (e.g. --can vcan0)");
    if (robot == NULL) die(EXIT_USAGE, "--robot NAME is required");
    const ks_model *m = ks_robot_find(robot);
    if (m == NULL) {
        list_robots();
        die(EXIT_USAGE, "unknown robot '%s'", robot);
    }
    int n_max = m->n_joints < KS_BUS_MAX_NODE ? m->n_joints : KS_BUS_MAX_NODE;
    if (nodes > n_max) die(EXIT_USAGE, "--nodes %ld: robot %s has %d joints", nodes, m->name, n_max);
    int n = nodes > 0 ? (int)nodes : n_max;
    double start[KS_MAX_JOINTS];
    int n_start = 0;
    if (start_arg != NULL) {
        n_start = parse_start(start_arg, start, KS_MAX_JOINTS);
        if (n_start != n) die(EXIT_USAGE, "--start has %d values for %d drives", n_start, n);
    }
    for (int i = 0; i < n_injects; i++)
        if (injects[i].a.node > n)
            die(EXIT_USAGE, "--inject: node %u does not exist (drives are 1..%d)", (unsigned)injects[i].a.node, n);

    if (log_path != NULL) check_log_path(log_path);
    clock_gettime(CLOCK_MONOTONIC, &t0);

    ks_lock_memory(PROG);
    open_can(ifname);
    control_in ctl;
    open_control(&ctl, control_path);
    log_fp = stderr;
    if (log_path != NULL && (log_fp = fopen(log_path, "w")) == NULL) {
        int err = errno;
        if (ctl.created) unlink(ctl.path);
        die(EXIT_RUNTIME, "cannot write the log '%s': %s", log_path, strerror(err));
    }

    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGTERM);
    sigprocmask(SIG_BLOCK, &mask, NULL);
    int sig_fd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    int tick_fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (sig_fd < 0 || tick_fd < 0) die(EXIT_RUNTIME, "signalfd / timerfd: %s", strerror(errno));
    struct itimerspec its = {.it_interval = {0, TICK_NS}, .it_value = {0, TICK_NS}};
    if (timerfd_settime(tick_fd, 0, &its, NULL) != 0) die(EXIT_RUNTIME, "timerfd_settime: %s", strerror(errno));

    static ks_drive drives[KS_BUS_MAX_NODE];
    static snapshot snap[KS_BUS_MAX_NODE];
    sim s = {.drives = drives, .n = n};
    ks_can_tx tx = {.send = can_send, .ctx = NULL};
    logf_("%s: %d drives (nodes 1..%d) of %s on %s, tau %.3f s, seed %ld%s%s", PROG, n, n, m->name, ifname, tau, seed,
          control_path ? ", control " : "", control_path ? control_path : "");
    for (int j = 0; j < n; j++) {
        ks_drive_config cfg;
        ks_drive_config_joint(&cfg, m, j, tau, (uint32_t)seed);
        if (n_start && ks_to_counts((float)start[j], cfg.prismatic, &cfg.start_counts) != 0)
            die(EXIT_USAGE, "--start: %g for drive %d is beyond the INT32 position range", start[j], j + 1);
        ks_drive_init(&drives[j], &cfg, tx, now_us());
        snap[j].nmt = drives[j].nmt;
        snap[j].state = drives[j].state;
    }
    logf_("boot-up sent: drives pre-operational, 402 %s", ks_drive_state_name(drives[0].state));

    double next_status = 1.0, next_file_poll = 0.0;
    const char *stop_reason = "quit";
    while (!s.quit) {
        struct pollfd pfd[4] = {{.fd = bus.fd, .events = POLLIN}, {.fd = tick_fd, .events = POLLIN},
                                {.fd = sig_fd, .events = POLLIN}, {.fd = ctl.is_fifo ? ctl.fd : -1, .events = POLLIN}};
        if (poll(pfd, 4, -1) < 0) {
            if (errno == EINTR) continue;
            die(EXIT_RUNTIME, "poll: %s", strerror(errno));
        }
        if (pfd[2].revents & POLLIN) {
            struct signalfd_siginfo si;
            if (read(sig_fd, &si, sizeof si) == (ssize_t)sizeof si) {
                stop_reason = si.ssi_signo == SIGINT ? "SIGINT" : "SIGTERM";
                break;
            }
        }
        if (pfd[0].revents & (POLLERR | POLLHUP | POLLNVAL)) die(EXIT_RUNTIME, "CAN socket on '%s' failed", ifname);
        if (pfd[0].revents & POLLIN) {
            ks_can_frame f;
            int r;
            while ((r = ks_socketcan_recv(&bus, &f)) == 1) {
                s.frames_in++;
                uint32_t t = now_us();
                for (int j = 0; j < n; j++) ks_drive_on_frame(&drives[j], &f, t);
            }
            if (r < 0) die(EXIT_RUNTIME, "reading '%s': %s", ifname, strerror(errno));
        }
        if (pfd[3].revents & POLLIN) read_control(&ctl, &s);
        if (pfd[1].revents & POLLIN) {
            uint64_t expirations;
            if (read(tick_fd, &expirations, sizeof expirations) < 0 && errno != EAGAIN)
                die(EXIT_RUNTIME, "timerfd: %s", strerror(errno));
            uint32_t t = now_us();
            for (int j = 0; j < n; j++) ks_drive_advance(&drives[j], t);
            double el = elapsed_s();
            for (int i = 0; i < n_injects; i++) {
                if (injects[i].done || el < injects[i].t) continue;
                injects[i].done = 1;
                char origin[48];
                snprintf(origin, sizeof origin, "inject at %.3f s", injects[i].t);
                run_action(&s, &injects[i].a, origin);
            }
            if (!ctl.is_fifo && ctl.fd >= 0 && el >= next_file_poll) {
                read_control(&ctl, &s);
                next_file_poll = el + 0.1;
            }
            if (el >= next_status) {
                status_line(&s);
                next_status += 1.0;
                if (next_status < el) next_status = el + 1.0;
            }
        }
        ks_socketcan_flush(&bus);
        log_changes(&s, snap);
    }
    ks_socketcan_flush(&bus);
    log_changes(&s, snap);
    logf_("stopping (%s)", stop_reason);
    status_line(&s);
    if (ctl.created) unlink(ctl.path);
    ks_socketcan_close(&bus);
    if (log_fp != stderr) fclose(log_fp);
    return 0;
}
