/* A frame on an in-memory test bus, with who sent it (CAN is a broadcast bus: nobody hears itself). */
#ifndef TEST_BUS_FRAME_H
#define TEST_BUS_FRAME_H

#include <stdint.h>

#include "ks_can.h"

#define BUS_FROM_APP 0u    /* 1..24: a drive's node */
#define BUS_FROM_HOST 255u

typedef struct {
    ks_can_frame f;
    uint8_t from;
} bus_frame;

#endif
