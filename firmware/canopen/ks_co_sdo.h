/* CiA 301 SDO client, expedited transfers only: one transfer outstanding, timeouts retried, aborts reported. */
#ifndef KS_CO_SDO_H
#define KS_CO_SDO_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_cia.h"
#include "ks_time.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_SDO_ABORT_TIMEOUT 0x05040000u     /* sent to the server when a transfer finally times out */
#define KS_SDO_ABORT_BAD_COMMAND 0x05040001u /* sent (and reported) when the server answers with a wrong specifier */
#define KS_SDO_ABORT_READ_ONLY 0x06010002u   /* server: attempt to write a read-only object */

typedef enum {
    KS_SDO_IDLE,    /* no transfer since init */
    KS_SDO_BUSY,    /* request sent, waiting for the response */
    KS_SDO_DONE,    /* confirmed; for an upload, value and size hold the data */
    KS_SDO_ABORTED, /* abort_code: the server's, or KS_SDO_ABORT_BAD_COMMAND for a protocol error */
    KS_SDO_TIMEOUT  /* no response after 1 + retries attempts */
} ks_sdo_status;

typedef struct {
    ks_can_tx tx;
    uint32_t timeout_us;   /* per attempt */
    uint8_t retries;       /* resends after a timeout */
    ks_sdo_status status;  /* of the current or last transfer */
    bool upload;           /* current or last transfer is a read */
    uint8_t node;
    uint16_t index;
    uint8_t subindex;
    uint32_t value;        /* written, or read (zero-extended to 32 bits) */
    uint8_t size;          /* bytes 1..4 */
    uint32_t abort_code;   /* when ABORTED */
    ks_age attempt_age;    /* since the current attempt was sent */
    uint8_t retries_left;
    uint32_t timeouts;     /* transfers failed by timeout */
    uint32_t aborts;       /* transfers aborted (server or protocol error) */
    uint32_t retries_used; /* requests resent after a timeout */
    uint32_t tx_errors;    /* requests the bus refused (the timeout resends them) */
} ks_sdo_client;

/* Idle client that sends through tx, waits timeout_us per attempt and resends retries times. */
void ks_sdo_init(ks_sdo_client *c, const ks_can_tx *tx, uint32_t timeout_us, uint8_t retries);

/* Starts an expedited download of size (1..4) bytes of value to node:index:subindex; -1 if busy or bad args. */
int ks_sdo_download(ks_sdo_client *c, uint8_t node, uint16_t index, uint8_t subindex, uint32_t value,
                    uint8_t size, uint32_t now_us);

/* Starts an expedited upload of node:index:subindex; -1 if busy or bad args. */
int ks_sdo_upload(ks_sdo_client *c, uint8_t node, uint16_t index, uint8_t subindex, uint32_t now_us);

/* Feeds a decoded SDO response from node; 1 if it settled the outstanding transfer, 0 if it was not for it. */
int ks_sdo_on_response(ks_sdo_client *c, uint8_t node, const ks_sdo *s);

/* Resends on timeout, or ends the transfer as KS_SDO_TIMEOUT (and sends an abort) when retries are spent. */
void ks_sdo_poll(ks_sdo_client *c, uint32_t now_us);

/* Forgets an outstanding transfer without telling the server (status becomes IDLE). */
void ks_sdo_cancel(ks_sdo_client *c);

#ifdef __cplusplus
}
#endif

#endif
