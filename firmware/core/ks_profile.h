/* Shared progress profiles of the sync method (docs/synchrony.md): s(u) from 0 to 1 over the phase u in
 * [0, 1], at rest at both ends, and the rate du/dt at which every joint stays within its speed and an
 * acceleration limit, re-timed every period from the joint motion that is left. */
#ifndef KS_PROFILE_H
#define KS_PROFILE_H

#include <stdbool.h>
#include "ks_model.h"

typedef enum {
    KS_PROFILE_MINJERK = 0, /* 10u^3 - 15u^4 + 6u^5: acceleration 0 at both ends too */
    KS_PROFILE_COSINE = 1   /* (1 - cos(pi u)) / 2: lower peaks, acceleration jumps at the ends */
} ks_profile;

/* The share of a period's acceleration budget within which a plan covers its rest in one period. */
#define KS_PROFILE_FINISH_SHARE 0.2f

/* s(u), u clamped to [0, 1]; both profiles are symmetric, s(1 - u) = 1 - s(u). */
float ks_profile_at(ks_profile p, float u);

/* ds/du at u, and the largest ds/du and |d2s/du2| over [from, 1]. */
float ks_profile_slope(ks_profile p, float u);
float ks_profile_peak_slope(ks_profile p, float from);
float ks_profile_peak_curve(ks_profile p, float from);

/* A plan's phase u in [0, 1] (1: done), carried with its rounding (u + u_lo) so that steps far below
 * u's resolution still add up, and its rate du/dt (1/s). */
typedef struct {
    float u, u_lo, rate;
} ks_phase;

/* 1 when every joint j can move by dq[j] in one period from rest to rest: within accel_limit dt^2 and its
 * speed (speed_limit as for ks_profile_advance). */
bool ks_profile_fits(const ks_model *m, const float *dq, float speed_limit, float accel_limit, float dt);

/* s(u + du) - s(u), accurate for a du far below u's resolution (no difference of two values of s). */
float ks_profile_span(ks_profile p, float u, float du);

/* One period of a plan at phase ph->u moving at ph->rate (0 at a plan's start) with dq_left[j] of
 * joint j's motion left: the new rate, at most what keeps every joint within min(speed_limit, its
 * max_velocity) (speed_limit 0: its max_velocity) and accel_limit over the rest of the profile (half of
 * it for the profile's curve, half for the rate's own change), and at most 1 / dt. Returns the fraction
 * of what is left that the period covers, and moves the phase on: to 1, covering all that is left, once every
 * joint's rest is within KS_PROFILE_FINISH_SHARE of a period's acceleration budget (accel_limit dt^2) and its
 * speed, so that every EE arrives in that same period. */
float ks_profile_advance(ks_profile p, const ks_model *m, const float *dq_left, float speed_limit,
                         float accel_limit, float dt, ks_phase *ph);

#endif
