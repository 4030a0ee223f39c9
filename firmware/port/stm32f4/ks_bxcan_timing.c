#include "ks_bxcan_timing.h"

uint32_t ks_bxcan_sample_permille(const ks_bxcan_timing *t)
{
    uint32_t n = 1u + t->ts1 + t->ts2;
    return (1000u * (1u + t->ts1) + n / 2u) / n;
}

int ks_bxcan_timing_for(uint32_t pclk_hz, uint32_t bitrate, ks_bxcan_timing *t)
{
    int found = 0;
    uint32_t best_err = 0;
    for (uint32_t n = 25; n >= 8; n--) { /* more tq per bit first: finer placement of the sample point */
        if (bitrate == 0 || pclk_hz % (bitrate * n) != 0) continue;
        uint32_t brp = pclk_hz / (bitrate * n);
        if (brp < 1 || brp > 1024) continue;
        for (uint32_t ts2 = 1; ts2 <= 8; ts2++) {
            uint32_t ts1 = n - 1u - ts2;
            if (ts1 < 1 || ts1 > 16) continue;
            ks_bxcan_timing c = {(uint16_t)brp, (uint8_t)ts1, (uint8_t)ts2, (uint8_t)(ts2 < 4 ? ts2 : 4)};
            uint32_t sp = ks_bxcan_sample_permille(&c);
            uint32_t err = sp > 875u ? sp - 875u : 875u - sp;
            if (!found || err < best_err) {
                *t = c;
                best_err = err;
                found = 1;
            }
        }
    }
    return found ? 0 : -1;
}

uint32_t ks_bxcan_btr(const ks_bxcan_timing *t)
{
    return (uint32_t)(t->sjw - 1u) << 24 | (uint32_t)(t->ts2 - 1u) << 20 | (uint32_t)(t->ts1 - 1u) << 16 |
           (uint32_t)(t->brp - 1u);
}
