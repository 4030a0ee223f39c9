/* Online estimate of each joint drive's response for the sync method's lag compensation
 * (docs/synchrony.md). Per joint, two models are fitted by exponentially forgotten least squares,
 *     q_k+1 = q_k + a (c_k - q_k)       the command acts in the period it is sent (first-order lag), and
 *     q_k+1 = q_k + a (c_k-1 - q_k)     it acts a period late (the bus's and a CSP drive's dead time),
 * from command c vs feedback q; the better fit is used. The compensation then plans from the position
 * the joint will have when the new command starts acting (a Smith predictor for the late model) and asks
 * for 1 / a of the step. A fit that is not a plausible response (too little motion, frozen, noisy or
 * reversed feedback) gives no compensation; gains stay within [1, KS_LAG_GAIN_MAX]. */
#ifndef KS_LAG_H
#define KS_LAG_H

#include <stdbool.h>
#include "ks_model.h"

#define KS_LAG_GAIN_MAX 4.0f    /* 1 / a at the most: a drive slower than this keeps part of its lag */
#define KS_LAG_FORGET 0.97f     /* per period: the estimate follows a change within ~30 periods */

typedef struct {
    float sxx[2][KS_MAX_JOINTS]; /* per model (0: acts now, 1: a period late), forgotten sums of x^2, */
    float sxy[2][KS_MAX_JOINTS]; /* x y (x: the gap the model says the drive closed a share of), */
    float syy[KS_MAX_JOINTS];    /* and y^2 (y = q_k+1 - q_k) */
    float q_prev[KS_MAX_JOINTS]; /* the feedback of the last period */
    float c1[KS_MAX_JOINTS];     /* the commands sent one and two periods ago */
    float c2[KS_MAX_JOINTS];
    uint8_t history;             /* commands sent since the last break, up to 2 */
    bool have_q;                 /* q_prev holds the last period's feedback */
} ks_lag;

/* Each joint's response as the compensation uses it. */
typedef struct {
    float gain;  /* 1 / a (1: no compensation) */
    bool late;   /* the late model: plan from the predicted position */
} ks_lag_fit;

/* Forgets everything. */
void ks_lag_reset(ks_lag *l);

/* Forgets the command and feedback history (a hold or a reset in between: no pair to learn from); keeps
 * the fits. */
void ks_lag_break(ks_lag *l);

/* The period's feedback q (n joints), before planning: learns from the last period's motion. */
void ks_lag_observe(ks_lag *l, int n, const float *q);

/* The command c sent this period. */
void ks_lag_sent(ks_lag *l, int n, const float *c);

/* Joint j's response, or {1, false} while no fit is trusted. */
ks_lag_fit ks_lag_fit_of(const ks_lag *l, int j);

/* Where joint j will be when the next command starts acting: q itself, or for a late drive q moved by
 * its share of the last command. */
float ks_lag_predict(const ks_lag *l, int j, float q);

#endif
