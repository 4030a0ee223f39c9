/* Raw SocketCAN access for the posix port. */
#ifndef KS_SOCKETCAN_H
#define KS_SOCKETCAN_H

#include "ks_can.h"

/* Opens a non-blocking raw CAN socket bound to interface ifname; returns the fd, or -1 with a
 * message naming the interface and the cause written to why (size n). */
int ks_socketcan_open(const char *ifname, char *why, unsigned n);

/* Sends one frame; 0, or -1 when the socket refused it (buffer full, interface down). */
int ks_socketcan_send(int fd, const ks_can_frame *f);

/* Reads the next pending standard data frame: 1 read, 0 none pending, -1 error.
 * Extended, RTR and error frames are read and skipped. */
int ks_socketcan_recv(int fd, ks_can_frame *f);

#endif
