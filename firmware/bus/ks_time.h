/* The one time base of firmware and drives: a wrapping uint32_t microsecond clock (wraps every
 * 2^32 us = 71.6 min). Every timeout and age goes through these helpers, never through a hand-written
 * subtraction of two stamps: a stamp difference is only meaningful while the two are close, so
 * - elapsed and offset are for spans known to be short (within a period or a validated limit);
 * - anything that may grow long (pose ages, heartbeat and SDO timeouts, bus-off hold-off, schedules)
 *   is a ks_age: it accumulates the time between updates and saturates, like CANopenNode's heartbeat
 *   consumer, so it only grows until restarted and no wait ever makes it look fresh again. */
#ifndef KS_TIME_H
#define KS_TIME_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define KS_AGE_MAX UINT32_MAX /* a saturated age: "longer than the clock can tell" */

/* Microseconds from since_us to now_us, now_us not before since_us and less than 2^32 us after it. */
static inline uint32_t ks_time_elapsed(uint32_t since_us, uint32_t now_us) { return now_us - since_us; }

/* a_us - b_us, signed: for two stamps known to be within 2^31 us (35.8 min) of each other. */
static inline int32_t ks_time_offset(uint32_t a_us, uint32_t b_us)
{
    uint32_t d = a_us - b_us;
    return d <= (uint32_t)INT32_MAX ? (int32_t)d : -(int32_t)(UINT32_MAX - d) - 1;
}

/* An age that counts up from a restart: age_us at instant at_us. */
typedef struct {
    uint32_t at_us;
    uint32_t age_us;
} ks_age;

/* The age is age_us now. */
static inline void ks_age_restart(ks_age *a, uint32_t now_us, uint32_t age_us)
{
    a->at_us = now_us;
    a->age_us = age_us;
}

static inline uint32_t ks_age_add(uint32_t age_us, uint32_t d_us)
{
    return age_us > KS_AGE_MAX - d_us ? KS_AGE_MAX : age_us + d_us;
}

/* The age at now_us without recording it. An instant up to 2^31 us before the last update (a frame
 * stamped before the last poll) adds nothing: an age never goes back. Updated at least every 35.8 min
 * (every period here), it is exact until it saturates at KS_AGE_MAX. */
static inline uint32_t ks_age_at(const ks_age *a, uint32_t now_us)
{
    uint32_t d = now_us - a->at_us;
    return d > (uint32_t)INT32_MAX ? a->age_us : ks_age_add(a->age_us, d);
}

/* Brings the age to now_us (see ks_age_at) and returns it. */
static inline uint32_t ks_age_update(ks_age *a, uint32_t now_us)
{
    uint32_t d = now_us - a->at_us;
    if (d > (uint32_t)INT32_MAX) return a->age_us;
    a->age_us = ks_age_add(a->age_us, d);
    a->at_us = now_us;
    return a->age_us;
}

/* The age at now_us has reached limit_us (brought up to date). */
static inline bool ks_age_reached(ks_age *a, uint32_t now_us, uint32_t limit_us)
{
    return ks_age_update(a, now_us) >= limit_us;
}

#ifdef __cplusplus
}
#endif

#endif
