/* A libFuzzer input read as a stream of fields (little-endian); past its end every field reads as 0. */
#ifndef FUZZ_INPUT_H
#define FUZZ_INPUT_H

#include <stddef.h>
#include <stdint.h>

#include "ks_can.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const uint8_t *p;
    size_t n;
} fz_input;

int fz_more(const fz_input *in);
uint8_t fz_u8(fz_input *in);
uint16_t fz_u16(fz_input *in);
uint32_t fz_u32(fz_input *in);
/* The next 4 bytes as a float's bits: NaN, infinities and subnormals included. */
float fz_f32(fz_input *in);
/* A frame from 11 bytes: id (2 bytes, any 16-bit value), DLC (the low nibble: 0..15 as on the wire), 8 data bytes. */
ks_can_frame fz_frame(fz_input *in);

#ifdef __cplusplus
}
#endif

#endif
