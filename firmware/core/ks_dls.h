/* Damped least squares: x = J^T (J J^T + lambda I)^-1 v, solved as the equivalent least-squares problem
 * min |J x - v|^2 + lambda |x|^2 by Householder QR of [J; sqrt(lambda) I], then one step of refinement
 * by the corrected semi-normal equations (x += R^-1 R^-T g) whose residual g = J^T (v - J x) - lambda x
 * is summed in about twice float precision (fma products, compensated sums). The QR alone was off by
 * up to percents of the step at singular poses, where its rounding reaches J's null direction; with the
 * step, every class of the planner's systems is within 1.3e-6 of double (docs/planner.md, "The DLS solve").
 * Every multiply-add of the QR and the triangular solves is an fmaf: one instruction on the Cortex-M4F
 * (and on x86 with -mfma), the same rounding on every target. */
#ifndef KS_DLS_H
#define KS_DLS_H

#include "ks_model.h"

#define KS_DLS_MAX_ROWS (6 * KS_MAX_EES) /* rows of J */

/* Workspace for one solve of up to KS_DLS_MAX_ROWS rows and KS_MAX_JOINTS columns. */
typedef struct {
    float a[KS_DLS_MAX_ROWS][KS_MAX_JOINTS];                 /* J, written by the caller, kept */
    float b[KS_DLS_MAX_ROWS];                                /* v, written by the caller, kept */
    float b2[KS_DLS_MAX_ROWS];                               /* a second right side (ks_dls_solve_pair) */
    /* [J v v2; sqrt(lambda) I 0 0] by columns (each reflection runs down contiguous memory), reduced to
     * [R Q^T v Q^T v2] */
    float qr[KS_MAX_JOINTS + 2][KS_DLS_MAX_ROWS + KS_MAX_JOINTS];
} ks_dls_work;

/* Solves the m x n system whose rows are in w->a[0..m) and right side in w->b[0..m); writes x[0..n).
 * Returns 0, or -1 when the sizes exceed the workspace or lambda <= 0. */
int ks_dls_solve(ks_dls_work *w, int m, int n, float lambda, float *x);

/* Two right sides of one system at the cost of about one solve: x for w->b and x2 for w->b2, both from
 * the QR alone (no refinement). A combination of them is then made accurate by ks_dls_refine. 0 or -1. */
int ks_dls_solve_pair(ks_dls_work *w, int m, int n, float lambda, float *x, float *x2);

/* The refinement step of ks_dls_solve for x, an approximate solution for the right side now in w->b,
 * after ks_dls_solve_pair factored the same rows and lambda. */
void ks_dls_refine(ks_dls_work *w, int m, int n, float lambda, float *x);

#endif
