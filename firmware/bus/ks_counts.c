#include "ks_counts.h"

#include <math.h>

int ks_to_counts(float q, int prismatic, int32_t *counts)
{
    float c = q * (prismatic ? KS_COUNTS_PER_M : KS_COUNTS_PER_RAD);
    if (!(c >= -2147483520.0f && c <= 2147483520.0f)) return -1; /* also NaN and infinities */
    *counts = (int32_t)lrintf(c);
    return 0;
}

float ks_from_counts(int32_t counts, int prismatic)
{
    return (float)counts / (prismatic ? KS_COUNTS_PER_M : KS_COUNTS_PER_RAD);
}
