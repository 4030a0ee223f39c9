/* Damped least squares: x = J^T (J J^T + lambda I)^-1 v, solved as the equivalent
 * least-squares problem min |J x - v|^2 + lambda |x|^2 by Householder QR of [J; sqrt(lambda) I],
 * which keeps float accuracy where forming J J^T would square the condition number. */
#ifndef KS_DLS_H
#define KS_DLS_H

#include "ks_model.h"

#define KS_DLS_MAX_ROWS (6 * KS_MAX_EES + KS_MAX_JOINTS)

/* Workspace for one solve of up to 6*KS_MAX_EES rows and KS_MAX_JOINTS columns. */
typedef struct {
    float a[KS_DLS_MAX_ROWS][KS_MAX_JOINTS];
    float b[KS_DLS_MAX_ROWS];
} ks_dls_work;

/* Solves the m x n system whose rows are in w->a[0..m) and right side in w->b[0..m);
 * writes x[0..n). Returns 0, or -1 when the sizes exceed the workspace or lambda <= 0. */
int ks_dls_solve(ks_dls_work *w, int m, int n, float lambda, float *x);

#endif
