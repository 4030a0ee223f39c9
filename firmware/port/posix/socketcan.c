#define _GNU_SOURCE
#include "socketcan.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

int ks_socketcan_open(const char *ifname, char *why, unsigned n)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (fd < 0) {
        snprintf(why, n, "cannot open a CAN socket (%s): %s", strerror(errno),
                 errno == EAFNOSUPPORT ? "this kernel has no CAN support; run inside the rig (make hil)" : "check CAN modules");
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    if (strlen(ifname) >= sizeof ifr.ifr_name) {
        snprintf(why, n, "CAN interface name '%s' is too long", ifname);
        close(fd);
        return -1;
    }
    strcpy(ifr.ifr_name, ifname);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(why, n, "no CAN interface '%s' (%s); create it, e.g. ip link add %s type vcan && ip link set up %s",
                 ifname, strerror(errno), ifname, ifname);
        close(fd);
        return -1;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(why, n, "cannot bind to CAN interface '%s': %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

int ks_socketcan_send(int fd, const ks_can_frame *f)
{
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id & CAN_SFF_MASK;
    cf.can_dlc = f->dlc;
    memcpy(cf.data, f->data, 8);
    return write(fd, &cf, sizeof cf) == (ssize_t)sizeof cf ? 0 : -1;
}

int ks_socketcan_recv(int fd, ks_can_frame *f)
{
    for (;;) {
        struct can_frame cf;
        ssize_t r = read(fd, &cf, sizeof cf);
        if (r < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -1;
        if (r != (ssize_t)sizeof cf || (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) || cf.can_dlc > 8)
            continue;
        f->id = cf.can_id & CAN_SFF_MASK;
        f->dlc = cf.can_dlc;
        memcpy(f->data, cf.data, 8);
        return 1;
    }
}
