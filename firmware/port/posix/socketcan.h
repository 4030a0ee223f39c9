/* Raw SocketCAN access for the posix port and the host tools: frames read and written in batches
 * (recvmmsg/sendmmsg), so a burst of PDOs costs one system call, not one per frame. */
#ifndef KS_SOCKETCAN_H
#define KS_SOCKETCAN_H

#include <linux/can.h>
#include <stdint.h>
#include <sys/socket.h>

#include "ks_can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_SOCKETCAN_BATCH 64

typedef struct {
    int fd;
    unsigned rx_n, rx_next;   /* frames read by the last recvmmsg, the next one to hand out */
    unsigned tx_n;            /* frames queued for the next flush */
    uint32_t tx_refused;      /* frames ks_socketcan_queue refused: the queue was full */
    uint32_t tx_stale;        /* period-bound frames still queued when their period ended, dropped */
    struct can_frame rx[KS_SOCKETCAN_BATCH], tx[KS_SOCKETCAN_BATCH];
    struct mmsghdr rx_msg[KS_SOCKETCAN_BATCH];
    struct iovec rx_iov[KS_SOCKETCAN_BATCH];
} ks_socketcan;

/* Opens a non-blocking raw CAN socket bound to interface ifname: 0, or -1 with a message naming the
 * interface, the cause and the fix written to why (size n). */
int ks_socketcan_open(ks_socketcan *s, const char *ifname, char *why, unsigned n);

/* Receive only the frames matching one of the n filters (id & mask); 0, or -1 with errno. */
int ks_socketcan_filter(ks_socketcan *s, const struct can_filter *filters, unsigned n);

/* Sends one frame now; 0, or -1 when the socket refused it (buffer full, interface down). */
int ks_socketcan_send(ks_socketcan *s, const ks_can_frame *f);

/* Queues one frame for the next flush; 0, or -1 (counted in tx_refused) when the queue is full even
 * after a flush. */
int ks_socketcan_queue(ks_socketcan *s, const ks_can_frame *f);

/* Sends the queued frames in order, as many as the interface takes; what it refuses stays queued,
 * first, for the next flush. Returns the number still queued. */
unsigned ks_socketcan_flush(ks_socketcan *s);

/* As a period starts, before its frames are queued: sends what is queued if the interface takes it,
 * then drops the period-bound frames (SYNC, RPDO1: ks_can_period_bound) it still refuses, which
 * belonged to the period that ended, and counts them in tx_stale; the other frames stay queued, in
 * order. */
void ks_socketcan_new_period(ks_socketcan *s);

/* Hands out the next pending standard data frame: 1, 0 when none is pending, -1 on a read error
 * (errno set). Extended, RTR, error and malformed frames are read and skipped. */
int ks_socketcan_recv(ks_socketcan *s, ks_can_frame *f);

void ks_socketcan_close(ks_socketcan *s);

#ifdef __cplusplus
}
#endif

#endif
