#include "ks_segments.h"

void ks_downstream_ees(const ks_model *m, uint8_t *mask)
{
    for (int j = 0; j < m->n_joints; j++) mask[j] = 0;
    for (int i = 0; i < m->n_ees; i++)
        for (int j = m->ees[i].parent; j >= 0; j = m->joints[j].parent) mask[j] |= (uint8_t)(1u << i);
}

static uint8_t popcount8(uint8_t x)
{
    uint8_t n = 0;
    for (; x; x &= (uint8_t)(x - 1)) n++;
    return n;
}

int ks_segments_find(const ks_model *m, ks_segments *out)
{
    /* In a tree, joints with the same downstream-EE set lie on one contiguous chain. */
    uint8_t mask[KS_MAX_JOINTS];
    ks_downstream_ees(m, mask);
    out->count = 0;
    for (int j = 0; j < m->n_joints; j++) {
        int s = 0;
        while (s < out->count && out->s[s].ee_mask != mask[j]) s++;
        if (s == out->count) {
            if (out->count == KS_MAX_SEGMENTS) return -1;
            out->s[s].n_joints = 0;
            out->s[s].ee_mask = mask[j];
            out->s[s].n_ees = popcount8(mask[j]);
            out->count++;
        }
        out->s[s].joints[out->s[s].n_joints++] = (uint8_t)j;
    }
    return 0;
}
