/* Manager settings and the drives' start-up configuration: the constant table of SDO writes per drive. */
#ifndef KS_CO_CFG_H
#define KS_CO_CFG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint32_t period_us;            /* SYNC period; also the drives' interpolation period (0x60C2) */
    uint16_t heartbeat_ms;         /* drives' heartbeat producer time (0x1017), > 0 */
    uint16_t heartbeat_timeout_ms; /* consumer: a drive is lost after this long silent, > heartbeat_ms */
    uint32_t sdo_timeout_us;       /* per SDO attempt, > 0 */
    uint8_t sdo_retries;           /* resends after a timeout before a transfer fails */
    uint32_t boot_wait_us;         /* after NMT reset communication: longest wait for every boot-up (0: none) */
} ks_co_config;

/* One expedited SDO write of the start-up configuration. */
typedef struct {
    uint16_t index;
    uint8_t subindex;
    uint8_t size;   /* bytes: 1, 2 or 4 */
    uint32_t value;
} ks_co_write;

#define KS_CO_CFG_WRITES 18 /* writes per drive */

/* 0 if cfg is usable (positive times, timeout above the heartbeat, representable period), else -1. */
int ks_co_config_check(const ks_co_config *cfg);

/* 0x60C2 encoding of period_us: value (sub 1) * 10^index (sub 2) s, index -3 preferred, then -4, -5, -6, -2, -1, 0; -1 if none fits. */
int ks_co_period_code(uint32_t period_us, uint8_t *value, int8_t *index);

/* Write number step (0 .. KS_CO_CFG_WRITES - 1) of drive `node` under cfg; -1 past the end or bad cfg. */
int ks_co_cfg_write(unsigned step, uint8_t node, const ks_co_config *cfg, ks_co_write *w);

#ifdef __cplusplus
}
#endif

#endif
