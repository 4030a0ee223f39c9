/* Pieces of the app loop shared by its source files (not for ports). */
#ifndef KS_APP_INTERNAL_H
#define KS_APP_INTERNAL_H

#include "ks_app.h"

/* Enters HOLD (from RUN) or records the cause (elsewhere), reports it with FW_FAULT. */
void ks_app_hold(ks_app *a, uint8_t reason, uint8_t node, uint16_t emcy_code);

/* Enters a state, resetting what the state starts from. */
void ks_app_enter(ks_app *a, uint8_t state);

/* Commands every drive to stay where it last said it is. */
void ks_app_hold_here(ks_app *a);

/* Handles a LINK_COMMAND frame. */
void ks_app_command(ks_app *a, const ks_can_frame *f);

/* Takes the task from the accumulated LINK_TASK setup once it is complete. */
void ks_app_load_task(ks_app *a);

/* The first active fault cause (a drive fault, silent drive): reason and node, KS_LINK_REASON_NONE if none. */
uint8_t ks_app_cause(const ks_app *a, uint8_t *node, uint16_t *emcy_code);

/* Sends this period's telemetry: FW_STATUS, FW_EE per EE, FW_LOOP. */
void ks_app_telemetry(ks_app *a);

#endif
