/* The self-organizing competitive network (paper eqs 19-29, docs/planner.md "One period" step 6):
 * per period, the EEs whose velocity error exceeds the smallest one get their gain raised. */
#ifndef KS_NETWORK_H
#define KS_NETWORK_H

#include <stdbool.h>

typedef struct {
    float eta;    /* learning rate (paper's eta, 0.03) */
    float c;      /* tanh slope c_i */
    float sigma;  /* sigma_i, keeps the tanh argument finite */
    float delta;  /* delta_i, keeps the gain finite */
} ks_network_params;

/* From the n velocity-error norms w (>= 0) computes each gain factor g_i in [1, 1 + eta tanh(c)]
 * and the winner flags Y_i; the EE with the smallest w never wins. */
void ks_network_gains(const ks_network_params *np, int n, const float *w, float *gain, bool *winner);

#endif
