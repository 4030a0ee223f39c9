#include "fuzz_input.h"

#include <string.h>

int fz_more(const fz_input *in) { return in->n > 0; }

uint8_t fz_u8(fz_input *in)
{
    if (in->n == 0) return 0;
    in->n--;
    return *in->p++;
}

uint16_t fz_u16(fz_input *in)
{
    uint16_t lo = fz_u8(in);
    return (uint16_t)(lo | (uint16_t)(fz_u8(in) << 8));
}

uint32_t fz_u32(fz_input *in)
{
    uint32_t lo = fz_u16(in);
    return lo | ((uint32_t)fz_u16(in) << 16);
}

float fz_f32(fz_input *in)
{
    uint32_t b = fz_u32(in);
    float x;
    memcpy(&x, &b, sizeof x);
    return x;
}

ks_can_frame fz_frame(fz_input *in)
{
    ks_can_frame f;
    f.id = fz_u16(in);
    f.dlc = (uint8_t)(fz_u8(in) & 0x0Fu);
    for (int i = 0; i < 8; i++) f.data[i] = fz_u8(in);
    return f;
}
