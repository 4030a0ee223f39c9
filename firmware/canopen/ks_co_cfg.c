#include "ks_co_cfg.h"

#include "ks_can.h"

/* How a table entry's value is made. */
enum { V_CONST, V_PLUS_NODE, V_PERIOD_VALUE, V_PERIOD_INDEX, V_HEARTBEAT };

typedef struct {
    uint16_t index;
    uint8_t subindex;
    uint8_t size;
    uint8_t kind;
    uint32_t value;
} entry;

/* Per drive, in order. PDO mapping follows CiA 301: invalidate the PDO (COB-ID bit 31), clear the
 * mapping count, write the entries, set the count, set the transmission type, validate the PDO. */
static const entry table[KS_CO_CFG_WRITES] = {
    {0x6060, 0x00, 1, V_CONST, 8u},                          /* modes of operation: 8 = cyclic sync position */
    {0x60C2, 0x01, 1, V_PERIOD_VALUE, 0u},                   /* interpolation time period value */
    {0x60C2, 0x02, 1, V_PERIOD_INDEX, 0u},                   /* interpolation time index (INT8) */
    {0x1400, 0x01, 4, V_PLUS_NODE, 0x80000000u | KS_ID_RPDO1}, /* RPDO1 COB-ID, not valid */
    {0x1600, 0x00, 1, V_CONST, 0u},                          /* RPDO1 mapping: no entries */
    {0x1600, 0x01, 4, V_CONST, 0x60400010u},                 /* controlword, 16 bits */
    {0x1600, 0x02, 4, V_CONST, 0x607A0020u},                 /* target position, 32 bits */
    {0x1600, 0x00, 1, V_CONST, 2u},                          /* RPDO1 mapping: 2 entries */
    {0x1400, 0x02, 1, V_CONST, 1u},                          /* RPDO1 synchronous: acted on at the next SYNC */
    {0x1400, 0x01, 4, V_PLUS_NODE, KS_ID_RPDO1},             /* RPDO1 COB-ID 0x200 + node, valid */
    {0x1800, 0x01, 4, V_PLUS_NODE, 0xC0000000u | KS_ID_TPDO1}, /* TPDO1 COB-ID, not valid, no RTR */
    {0x1A00, 0x00, 1, V_CONST, 0u},                          /* TPDO1 mapping: no entries */
    {0x1A00, 0x01, 4, V_CONST, 0x60410010u},                 /* statusword, 16 bits */
    {0x1A00, 0x02, 4, V_CONST, 0x60640020u},                 /* position actual value, 32 bits */
    {0x1A00, 0x00, 1, V_CONST, 2u},                          /* TPDO1 mapping: 2 entries */
    {0x1800, 0x02, 1, V_CONST, 1u},                          /* TPDO1 synchronous, every SYNC */
    {0x1800, 0x01, 4, V_PLUS_NODE, 0x40000000u | KS_ID_TPDO1}, /* TPDO1 COB-ID 0x180 + node, valid, no RTR */
    {0x1017, 0x00, 2, V_HEARTBEAT, 0u},                      /* producer heartbeat time, ms */
};

int ks_co_period_code(uint32_t period_us, uint8_t *value, int8_t *index)
{
    static const int8_t order[] = {-3, -4, -5, -6, -2, -1, 0}; /* ms first; 0.256 s and longer last */
    for (unsigned k = 0; k < sizeof order; k++) {
        uint32_t unit = 1u;
        for (int8_t e = -6; e < order[k]; e++) unit *= 10u;
        if (period_us % unit == 0u && period_us / unit >= 1u && period_us / unit <= 255u) {
            *value = (uint8_t)(period_us / unit);
            *index = order[k];
            return 0;
        }
    }
    return -1;
}

int ks_co_config_check(const ks_co_config *cfg)
{
    uint8_t v;
    int8_t e;
    if (ks_co_period_code(cfg->period_us, &v, &e) != 0) return -1;
    if (cfg->heartbeat_ms == 0 || cfg->heartbeat_timeout_ms <= cfg->heartbeat_ms) return -1;
    if (cfg->sdo_timeout_us == 0 || cfg->sdo_timeout_us > 0x7FFFFFFFu || cfg->boot_wait_us > 0x7FFFFFFFu) return -1;
    return 0;
}

int ks_co_cfg_write(unsigned step, uint8_t node, const ks_co_config *cfg, ks_co_write *w)
{
    uint8_t pv;
    int8_t pe;
    if (step >= KS_CO_CFG_WRITES || ks_co_period_code(cfg->period_us, &pv, &pe) != 0) return -1;
    const entry *t = &table[step];
    w->index = t->index;
    w->subindex = t->subindex;
    w->size = t->size;
    switch (t->kind) {
    case V_PLUS_NODE: w->value = t->value + node; break;
    case V_PERIOD_VALUE: w->value = pv; break;
    case V_PERIOD_INDEX: w->value = (uint8_t)pe; break; /* two's complement byte: -3 = 0xFD */
    case V_HEARTBEAT: w->value = cfg->heartbeat_ms; break;
    default: w->value = t->value; break;
    }
    return 0;
}
