/* Small float geometry: 3-vectors, rotations (row-major 3x3), rigid frames, exp/log maps. */
#ifndef KS_MATH_H
#define KS_MATH_H

#include "ks_model.h"

/* Dot product of two 3-vectors. */
float ks_dot3(const float *a, const float *b);

/* Euclidean norm of an n-vector. */
float ks_norm(const float *v, int n);

/* out = a x b (out must not alias a or b). */
void ks_cross(const float *a, const float *b, float *out);

/* out = r v (out must not alias v). */
void ks_rot_apply(const float *r, const float *v, float *out);

/* out = a b (out must not alias a or b). */
void ks_rot_mul(const float *a, const float *b, float *out);

/* out = a b^T (out must not alias a or b). */
void ks_rot_mul_bt(const float *a, const float *b, float *out);

/* Identity frame. */
void ks_frame_identity(ks_frame *f);

/* out = a b (out must not alias a or b). */
void ks_frame_mul(const ks_frame *a, const ks_frame *b, ks_frame *out);

/* Rotation matrix of rotation vector rv (Rodrigues), accurate for tiny angles. */
void ks_rot_exp(const float *rv, float *r);

/* Rotation vector of r with angle in [0, pi], accurate near 0 and near pi. */
void ks_rot_log(const float *r, float *rv);

typedef struct {
    float s, c;
} ks_sin_cos;

/* sin x and cos x together, within 1.5e-7 of the exact values: one quadrant reduction and two short
 * polynomials where newlib's sinf and cosf reduce twice (|x| > 8192 or not finite: sinf and cosf). */
ks_sin_cos ks_sincos(float x);

/* 1 when all n values are finite, else 0. */
int ks_all_finite(const float *v, int n);

#endif
