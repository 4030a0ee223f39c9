#include "ks_counts.h"

#include <math.h>

int32_t ks_to_counts(float q, int prismatic)
{
    float c = q * (prismatic ? KS_COUNTS_PER_M : KS_COUNTS_PER_RAD);
    if (!(c > -2147483520.0f)) return INT32_MIN; /* also NaN: the lowest value, never a silent 0 */
    if (c > 2147483520.0f) return INT32_MAX;
    return (int32_t)lrintf(c);
}

float ks_from_counts(int32_t counts, int prismatic)
{
    return (float)counts / (prismatic ? KS_COUNTS_PER_M : KS_COUNTS_PER_RAD);
}
