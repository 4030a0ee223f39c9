#include "ks_network.h"

#include <math.h>

void ks_network_gains(const ks_network_params *np, int n, const float *w, float *gain, bool *winner)
{
    float p = w[0], sum = 0.0f;
    for (int i = 0; i < n; i++) {
        if (w[i] < p) p = w[i];
        sum += w[i];
    }
    for (int i = 0; i < n; i++) {
        winner[i] = w[i] * p > p * p;                        /* eqs 20-21: Y_i */
        float dw = winner[i] ? np->eta * (p - w[i]) : 0.0f;  /* eq 19, <= 0 */
        float dwh = dw * tanhf(np->c * w[i] / (sum + np->sigma)); /* eq 27 */
        gain[i] = 1.0f - dwh / (w[i] + np->delta);           /* eq 28's factor, >= 1 */
    }
}
