#define _GNU_SOURCE
#include "socketcan.h"

#include <errno.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

/* Closes the socket; -1, for the error paths of ks_socketcan_open. */
static int close_fd(ks_socketcan *s)
{
    close(s->fd);
    s->fd = -1;
    return -1;
}

int ks_socketcan_open(ks_socketcan *s, const char *ifname, char *why, unsigned n)
{
    memset(s, 0, sizeof *s);
    s->fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (s->fd < 0) {
        int e = errno;
        snprintf(why, n, "cannot open a CAN socket for '%s' (%s): %s", ifname, strerror(e),
                 e == EAFNOSUPPORT || e == EPROTONOSUPPORT ? "this kernel has no CAN support; run inside the rig (make hil)"
                                                          : "are the can and can-raw modules loadable?");
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    if (strlen(ifname) >= sizeof ifr.ifr_name) {
        snprintf(why, n, "CAN interface name '%s' is longer than %d characters", ifname, (int)sizeof ifr.ifr_name - 1);
        return close_fd(s);
    }
    strcpy(ifr.ifr_name, ifname);
    if (ioctl(s->fd, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(why, n, "no CAN interface '%s' (%s); create it, e.g. ip link add %s type vcan && ip link set up %s",
                 ifname, strerror(errno), ifname, ifname);
        return close_fd(s);
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (ioctl(s->fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
        snprintf(why, n, "CAN interface '%s' is down: ip link set up %s", ifname, ifname);
        return close_fd(s);
    }
    if (bind(s->fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(why, n, "cannot bind to CAN interface '%s': %s (is it a CAN interface?)", ifname, strerror(errno));
        return close_fd(s);
    }
    for (unsigned i = 0; i < KS_SOCKETCAN_BATCH; i++) {
        s->rx_iov[i] = (struct iovec){&s->rx[i], sizeof s->rx[i]};
        s->rx_msg[i].msg_hdr.msg_iov = &s->rx_iov[i];
        s->rx_msg[i].msg_hdr.msg_iovlen = 1;
    }
    return 0;
}

int ks_socketcan_filter(ks_socketcan *s, const struct can_filter *filters, unsigned n)
{
    return setsockopt(s->fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, (socklen_t)(n * sizeof *filters));
}

static void to_linux(struct can_frame *cf, const ks_can_frame *f)
{
    memset(cf, 0, sizeof *cf);
    cf->can_id = f->id & CAN_SFF_MASK;
    cf->can_dlc = f->dlc > 8 ? 8 : f->dlc;
    memcpy(cf->data, f->data, cf->can_dlc);
}

int ks_socketcan_send(ks_socketcan *s, const ks_can_frame *f)
{
    struct can_frame cf;
    to_linux(&cf, f);
    return write(s->fd, &cf, sizeof cf) == (ssize_t)sizeof cf ? 0 : -1;
}

int ks_socketcan_queue(ks_socketcan *s, const ks_can_frame *f)
{
    if (s->tx_n == KS_SOCKETCAN_BATCH && ks_socketcan_flush(s) == KS_SOCKETCAN_BATCH) {
        s->tx_refused++;
        return -1;
    }
    to_linux(&s->tx[s->tx_n++], f);
    return 0;
}

unsigned ks_socketcan_flush(ks_socketcan *s)
{
    struct mmsghdr msg[KS_SOCKETCAN_BATCH];
    struct iovec iov[KS_SOCKETCAN_BATCH];
    unsigned sent = 0;
    while (sent < s->tx_n) {
        unsigned k = s->tx_n - sent;
        for (unsigned i = 0; i < k; i++) {
            iov[i] = (struct iovec){&s->tx[sent + i], sizeof s->tx[0]};
            memset(&msg[i], 0, sizeof msg[i]);
            msg[i].msg_hdr.msg_iov = &iov[i];
            msg[i].msg_hdr.msg_iovlen = 1;
        }
        int r = sendmmsg(s->fd, msg, k, MSG_DONTWAIT);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break; /* refused (ENOBUFS: the interface queue is full): the rest waits */
        sent += (unsigned)r;
    }
    s->tx_n -= sent;
    memmove(s->tx, s->tx + sent, s->tx_n * sizeof s->tx[0]);
    return s->tx_n;
}

void ks_socketcan_new_period(ks_socketcan *s)
{
    ks_socketcan_flush(s); /* a plan at the period's very end (a late loop pass) still gets its try */
    unsigned kept = 0;
    for (unsigned i = 0; i < s->tx_n; i++) {
        if (ks_can_period_bound(s->tx[i].can_id & CAN_SFF_MASK)) s->tx_stale++;
        else s->tx[kept++] = s->tx[i];
    }
    s->tx_n = kept;
}

int ks_socketcan_recv(ks_socketcan *s, ks_can_frame *f)
{
    for (;;) {
        if (s->rx_next == s->rx_n) {
            s->rx_next = s->rx_n = 0;
            int r = recvmmsg(s->fd, s->rx_msg, KS_SOCKETCAN_BATCH, MSG_DONTWAIT, NULL);
            if (r < 0) return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
            if (r == 0) return 0;
            s->rx_n = (unsigned)r;
        }
        unsigned i = s->rx_next++;
        const struct can_frame *cf = &s->rx[i];
        if (s->rx_msg[i].msg_len != sizeof *cf || (cf->can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) ||
            cf->can_dlc > 8)
            continue;
        f->id = cf->can_id & CAN_SFF_MASK;
        f->dlc = cf->can_dlc;
        memcpy(f->data, cf->data, 8);
        return 1;
    }
}

void ks_socketcan_close(ks_socketcan *s)
{
    if (s->fd >= 0) close_fd(s);
}
