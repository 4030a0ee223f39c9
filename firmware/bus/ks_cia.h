/* Codecs of the joint-bus frames (CiA 301 NMT, SYNC, EMCY, SDO, heartbeat; CiA 402 PDOs)
 * exactly as firmware/bus/kinsync.dbc lays them out. Decoders check id and length and
 * return 0, or -1 for a frame that is not what they decode. */
#ifndef KS_CIA_H
#define KS_CIA_H

#include "ks_can.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { KS_NMT_START = 1, KS_NMT_STOP = 2, KS_NMT_PREOP = 0x80, KS_NMT_RESET_NODE = 0x81, KS_NMT_RESET_COMM = 0x82 };
enum { KS_NMT_STATE_BOOTUP = 0, KS_NMT_STATE_STOPPED = 4, KS_NMT_STATE_OPERATIONAL = 5, KS_NMT_STATE_PREOP = 0x7F };

typedef struct {
    uint8_t command;  /* SDO command specifier byte (CiA 301) */
    uint16_t index;
    uint8_t subindex;
    uint32_t data;    /* expedited data, or the abort code */
} ks_sdo;

typedef struct {
    uint16_t word;      /* statusword (TPDO) or controlword (RPDO) */
    int32_t position;   /* position actual (TPDO) or target position (RPDO), counts */
} ks_pdo;

typedef struct {
    uint16_t code;
    uint8_t reg;
    uint8_t vendor[5];
} ks_emcy;

/* Node id of a frame in function-code range base (base + 1 .. base + KS_BUS_MAX_NODE), or 0. */
uint8_t ks_node_of(uint32_t id, uint32_t base);

void ks_enc_nmt(ks_can_frame *f, uint8_t command, uint8_t node);
int ks_dec_nmt(const ks_can_frame *f, uint8_t *command, uint8_t *node);
void ks_enc_sync(ks_can_frame *f);
void ks_enc_heartbeat(ks_can_frame *f, uint8_t node, uint8_t state);
int ks_dec_heartbeat(const ks_can_frame *f, uint8_t *node, uint8_t *state);
void ks_enc_emcy(ks_can_frame *f, uint8_t node, const ks_emcy *e);
int ks_dec_emcy(const ks_can_frame *f, uint8_t *node, ks_emcy *e);
/* base: KS_ID_SDO_RX (request) or KS_ID_SDO_TX (response) */
void ks_enc_sdo(ks_can_frame *f, uint32_t base, uint8_t node, const ks_sdo *s);
int ks_dec_sdo(const ks_can_frame *f, uint32_t base, uint8_t *node, ks_sdo *s);
/* base: KS_ID_RPDO1 (controlword + target) or KS_ID_TPDO1 (statusword + actual) */
void ks_enc_pdo(ks_can_frame *f, uint32_t base, uint8_t node, const ks_pdo *p);
int ks_dec_pdo(const ks_can_frame *f, uint32_t base, uint8_t *node, ks_pdo *p);

#ifdef __cplusplus
}
#endif

#endif
