/* A classical CAN frame and the ids of the kinsync bus (firmware/bus/kinsync.dbc is the source). */
#ifndef KS_CAN_H
#define KS_CAN_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint32_t id;      /* 11-bit standard id */
    uint8_t dlc;      /* 0..8 */
    uint8_t data[8];
} ks_can_frame;

/* Where a port sends frames: returns 0 when queued, -1 when the bus refused (full, down). */
typedef struct {
    int (*send)(void *ctx, const ks_can_frame *f);
    void *ctx;
} ks_can_tx;

/* CiA 301 function codes (id = base + node id, node ids 1..KS_BUS_MAX_NODE) */
#define KS_BUS_MAX_NODE 24
#define KS_ID_NMT 0x000u
#define KS_ID_SYNC 0x080u
#define KS_ID_EMCY 0x080u
#define KS_ID_TPDO1 0x180u
#define KS_ID_RPDO1 0x200u
#define KS_ID_SDO_TX 0x580u /* server (drive) -> client (firmware) */
#define KS_ID_SDO_RX 0x600u /* client -> server */
#define KS_ID_HEARTBEAT 0x700u

/* Host link (gateway <-> firmware), outside the drives' ranges */
#define KS_ID_LINK_COMMAND 0x680u
#define KS_ID_LINK_TASK 0x681u
#define KS_ID_LINK_POSE_X 0x690u
#define KS_ID_LINK_POSE_Y 0x691u
#define KS_ID_LINK_POSE_Z 0x692u
#define KS_ID_LINK_POSE_STAMP 0x693u
#define KS_ID_FW_STATUS 0x6A0u
#define KS_ID_FW_EE 0x6A1u
#define KS_ID_FW_LOOP 0x6A2u
#define KS_ID_FW_FAULT 0x6A3u

/* Period-bound: the frames that act at one SYNC instant and are wrong at any other. A SYNC makes
 * every drive apply its last RPDO1 and sample its TPDO1; an RPDO1 (transmission type 1) is the target
 * for the next SYNC. Sent a period late, either moves the drives to an old target at the wrong
 * instant, so a port drops them once a new period has started (docs/firmware.md#period-bound-frames).
 * The rest (NMT, SDO, the host link's status, EE, loop and fault frames) is still right when late. */
static inline bool ks_can_period_bound(uint32_t id)
{
    return id == KS_ID_SYNC || (id > KS_ID_RPDO1 && id <= KS_ID_RPDO1 + KS_BUS_MAX_NODE);
}

/* Little-endian field access used by every codec. */
static inline void ks_put_u16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); }
static inline void ks_put_u32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static inline uint16_t ks_get_u16(const uint8_t *p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static inline uint32_t ks_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

#ifdef __cplusplus
}
#endif

#endif
