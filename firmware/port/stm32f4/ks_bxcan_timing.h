/* Bit timing of the STM32F4 bxCAN (RM0090 32.7.7): the CAN_BTR value for a bit rate from the APB1
 * clock, with the sample point nearest 87.5 % (CiA 301 recommendation). Pure C, host-testable. */
#ifndef KS_BXCAN_TIMING_H
#define KS_BXCAN_TIMING_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t brp;   /* prescaler, 1..1024: tq = brp / pclk */
    uint8_t ts1;    /* time segment 1, 1..16 tq */
    uint8_t ts2;    /* time segment 2, 1..8 tq */
    uint8_t sjw;    /* resynchronisation jump width, 1..4 tq (min(4, ts2)) */
} ks_bxcan_timing;

/* Timing that gives exactly bitrate from pclk_hz with 8..25 tq per bit; 0, or -1 when none exists. */
int ks_bxcan_timing_for(uint32_t pclk_hz, uint32_t bitrate, ks_bxcan_timing *t);

/* The CAN_BTR register value of t (normal mode: no loop-back, no silent). */
uint32_t ks_bxcan_btr(const ks_bxcan_timing *t);

/* Sample point of t in per mille of the bit. */
uint32_t ks_bxcan_sample_permille(const ks_bxcan_timing *t);

#ifdef __cplusplus
}
#endif

#endif
