/* In-memory joint bus for the canopen tests: a log of what the manager sent, a queue of frames for it,
 * and scripted fake drives (NMT, boot-up, an SDO server with dropped or aborted objects). */
#ifndef CO_FAKE_H
#define CO_FAKE_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_canopen.h"

#define CO_FAKE_SENT 4096
#define CO_FAKE_QUEUE 512
#define CO_FAKE_OD 64

typedef struct {
    uint16_t index;
    uint8_t subindex;
    uint8_t size;
    uint32_t value;
} co_fake_object;

typedef struct {
    uint8_t node;
    uint8_t nmt;             /* NMT state the fake is in */
    bool silent;             /* answers no SDO */
    bool no_bootup;          /* sends no boot-up after a reset */
    uint16_t drop_index;     /* requests to drop_index:drop_sub get no answer ... */
    uint8_t drop_sub;
    int drop_count;          /* ... this many times (-1: always) */
    uint16_t abort_index;    /* writes to abort_index:abort_sub are aborted with abort_code (if != 0) */
    uint8_t abort_sub;
    uint32_t abort_code;
    int requests;            /* SDO requests received (client aborts excluded) */
    co_fake_object od[CO_FAKE_OD];
    int n_od;
} co_fake_drive;

typedef struct {
    ks_can_frame sent[CO_FAKE_SENT];
    int n_sent;
    ks_can_frame queue[CO_FAKE_QUEUE];
    int q_head, q_tail;
    co_fake_drive drive[KS_BUS_MAX_NODE];
    int n_drives;
    bool refuse;             /* send() returns -1 (and the frame is not logged) */
    int refused;
    ks_can_tx tx;
} co_bus;

/* Empty bus with n_drives fake drives (nodes 1..n_drives) in pre-operational. */
void co_bus_init(co_bus *b, int n_drives);

/* Queues f for delivery to the manager. */
void co_bus_push(co_bus *b, const ks_can_frame *f);

/* Delivers queued frames (and the answers they cause) to the manager at now_us; returns how many. */
int co_bus_pump(co_bus *b, ks_canopen *co, uint32_t now_us);

/* Number of logged frames with this id. */
int co_bus_count(const co_bus *b, uint32_t id);

/* Presets object index:sub of fake drive `node` (size bytes, value v). */
void co_fake_set(co_bus *b, uint8_t node, uint16_t index, uint8_t sub, uint8_t size, uint32_t v);

/* Value the fake drive `node` holds for index:sub, or -1 if never written (stored in *v). */
int co_fake_get(const co_bus *b, uint8_t node, uint16_t index, uint8_t sub, uint32_t *v);

/* Frame helpers built by hand (not through the codecs under test). */
ks_can_frame co_frame(uint32_t id, uint8_t dlc, const uint8_t *data);
ks_can_frame co_heartbeat(uint8_t node, uint8_t state);
ks_can_frame co_tpdo(uint8_t node, uint16_t statusword, int32_t position);

/* Test defaults: 10 ms period, 50 ms heartbeat, 150 ms timeout, 20 ms SDO timeout, 2 retries, 100 ms boot wait. */
ks_co_config co_test_config(void);

/* init + configure + pump at now_us; asserts the configuration is DONE. */
void co_configured(ks_canopen *co, co_bus *b, int n_drives, uint32_t now_us);

#endif
