/* Run-time actions of kinsync-jointsim (fault injection commands from --inject and the control FIFO/file)
 * and its status line. Pure C11 (C library only): parsing and formatting are unit-tested without a bus. */
#ifndef KS_JOINTSIM_CONTROL_H
#define KS_JOINTSIM_CONTROL_H

#include <stddef.h>
#include <stdint.h>

#include "drive.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    KS_ACT_SILENCE, /* silence NODE */
    KS_ACT_RESTORE, /* restore NODE: end silence, a muted heartbeat, stick, drop, clear a warning */
    KS_ACT_NOHEARTBEAT, /* noheartbeat NODE */
    KS_ACT_STICK,   /* stick NODE */
    KS_ACT_EMCY,    /* emcy NODE CODE [fault] */
    KS_ACT_FAULT,   /* fault NODE */
    KS_ACT_DROP,    /* drop FRACTION (every drive) | drop NODE FRACTION */
    KS_ACT_STATUS,  /* status: print the status line now */
    KS_ACT_QUIT     /* quit: stop the simulator */
} ks_action_kind;

typedef struct {
    ks_action_kind kind;
    uint8_t node;     /* 1..KS_BUS_MAX_NODE; 0: every drive ("all") */
    uint16_t code;    /* EMCY error code */
    uint8_t fault;    /* EMCY: also enter FAULT */
    double fraction;  /* drop: 0..1 */
} ks_action;

/* Parses one control line; '#' starts a comment. 1: parsed into a, 0: blank, -1: error (message in err). */
int ks_action_parse(const char *line, ks_action *a, char *err, size_t err_len);

/* Parses an --inject spec "T:ACTION ..." (T: seconds after start, >= 0). 0, or -1 with a message in err. */
int ks_inject_parse(const char *spec, double *t, ks_action *a, char *err, size_t err_len);

/* Applies a to the n drives (node k is drives[k - 1]) at now_us. 0, or -1 when a->node > n.
 * KS_ACT_STATUS and KS_ACT_QUIT do nothing here: they are the caller's. */
int ks_action_apply(const ks_action *a, ks_drive *drives, int n, uint32_t now_us);

/* Canonical text of a ("emcy 2 0x2310 fault", "drop all 0.100", ...) into buf. */
void ks_action_format(const ks_action *a, char *buf, size_t len);

/* One status line: frames in (frames_in, from the bus) and out, losses, then per drive
 * "NODE:NMT/STATE" (NMT B boot-up, P pre-operational, O operational, S stopped) and its injections. */
void ks_status_format(char *buf, size_t len, uint32_t frames_in, const ks_drive *drives, int n);

#ifdef __cplusplus
}
#endif

#endif
