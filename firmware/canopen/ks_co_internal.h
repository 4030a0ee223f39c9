/* Between the manager's files only (not for the app). */
#ifndef KS_CO_INTERNAL_H
#define KS_CO_INTERNAL_H

#include "ks_canopen.h"

/* Configuration phases (co->cfg_phase) */
enum { KS_CO_PH_IDLE, KS_CO_PH_BOOT, KS_CO_PH_SDO, KS_CO_PH_DONE, KS_CO_PH_FAILED };

/* Moves the configuration on when its current step (boot-up wait or SDO write) has settled. */
void ks_co_cfg_advance(ks_canopen *co, uint32_t now_us);

/* Sends f, counting a refusal in co->tx_errors; -1 if refused. */
int ks_co_send(ks_canopen *co, const ks_can_frame *f);

#endif
