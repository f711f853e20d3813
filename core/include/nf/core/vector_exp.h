// exp on GCC/Clang vector-extension values, the kernel shared by core's Gaussian memberships and the
// feedback-error-learning controller's fast path.
//
// VectorExp(v) = exp(v[t]) in every lane, for |v[t]| <= 708 (the caller guarantees the range):
// exp(x) = 2^k exp(f), k = round(x / ln 2), |f| <= ln(2) / 2 reduced in two parts (Cody-Waite), exp(f)
// by its Taylor polynomial of degree 13 in Estrin's scheme (truncation < 5e-18 relative, short
// dependency chains), 2^k assembled in the exponent bits. Relative error about 2 ulp. `VecD` is a vector
// of doubles, `VecU` the vector of uint64 with the same number of lanes.
//
// Exp2N8(v) = 2^v[t] for vectors of 8 doubles, v[t] in [-2100, 1023] (below -1075 the result is 0):
// 2^v = 2^floor(r) 2^(j/16) 2^f with r = v rounded to a multiple of 1/16, j = 16 (r - floor(r)) and
// |f| = |v - r| <= 1/32; 2^(j/16) from a 16-entry table (one two-register permute), 2^f by a polynomial of
// degree 6 (the Taylor polynomial of degree 7 economised; below 9e-18 relative) in Estrin's scheme,
// 2^floor(r) applied by vscalefpd (exact, gradual underflow). Relative error below 6e-16 (4 ulp at most).
// AVX-512F when the target has it (a table permute and a scale instruction, no range fix-ups);
// otherwise 2^(v - r) = exp((v - r) ln 2) by VectorExp for the nearest integer r, times 2^r in two normal
// halves (gradual underflow as well).
#ifndef NF_CORE_VECTOR_EXP_H_
#define NF_CORE_VECTOR_EXP_H_

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace nf::internal {

// VectorExp of v[0 .. kCount) in place, stage by stage across the kCount vectors, so that their
// independent dependency chains are interleaved in the instruction stream (the processor overlaps only
// what is close together in it); each lane's value is VectorExp's.
template <typename VecD, typename VecU, int kCount>
__attribute__((always_inline)) inline void VectorExpN(VecD* v) {
  VecD kd[kCount], p[kCount];
  // + 1.5 * 2^52 rounds to an integer.
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) kd[c] = v[c] * 1.4426950408889634 + 6755399441055744.0;
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    const VecD k = kd[c] - 6755399441055744.0;
    p[c] = (v[c] - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;  // f
  }
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    const VecD f = p[c];
    const VecD f2 = f * f;
    const VecD f4 = f2 * f2;
    const VecD f8 = f4 * f4;
    const VecD q0 = 1.0 + f;
    const VecD q1 = 1.0 / 2 + f * (1.0 / 6);
    const VecD q2 = 1.0 / 24 + f * (1.0 / 120);
    const VecD q3 = 1.0 / 720 + f * (1.0 / 5040);
    const VecD q4 = 1.0 / 40320 + f * (1.0 / 362880);
    const VecD q5 = 1.0 / 3628800 + f * (1.0 / 39916800);
    const VecD q6 = 1.0 / 479001600 + f * (1.0 / 6227020800.0);
    p[c] = ((q0 + f2 * q1) + f4 * (q2 + f2 * q3)) + f8 * ((q4 + f2 * q5) + f4 * q6);
  }
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    const VecU bits = ((VecU)kd[c] + 1023) << 52;  // unsigned: the shift wraps by definition
    v[c] = p[c] * (VecD)bits;
  }
}

template <typename VecD, typename VecU>
inline VecD VectorExp(VecD v) {
  VectorExpN<VecD, VecU, 1>(&v);
  return v;
}

// Exp2N8: see the top of this file. VecD8 / VecU8 are vectors of 8 doubles / uint64.
template <typename VecD8, typename VecU8, int kCount>
__attribute__((always_inline)) inline void Exp2N8(VecD8* v) {
  static_assert(sizeof(VecD8) == 8 * sizeof(double), "Exp2N8 works on vectors of 8 doubles");
#if defined(__AVX512F__)
  // 2^f = sum_k c_k f^k on |f| <= h = 1/32: the Taylor polynomial of degree 7 (c_k = ln(2)^k / k!) with
  // its f^7 term economised (x^7 = (T_7(x) + 112 x^5 - 56 x^3 + 7 x) / 64, x = f / h, |T_7| <= 1): one
  // multiply-add fewer, c_0 = 1 (2^0 = 1 exactly), relative error below 9e-18 (the coefficients as
  // rounded here; 8e-18 unrounded) before the rounding of the evaluation.
  constexpr double c1 = 0x1.62e42fefa39fdp-1, c2 = 0x1.ebfbdff82c58fp-3, c3 = 0x1.c6b08d6e8a398p-5,
                   c4 = 0x1.3b2ab6fba4e77p-7, c5 = 0x1.5d89be4b23409p-10, c6 = 0x1.430912f86c787p-13;
  // 2^(j/16), j = 0 .. 7 and 8 .. 15 (correctly rounded), indexed by the low 4 bits of a lane.
  const __m512d table_lo = _mm512_set_pd(0x1.5ab07dd485429p+0,
                                         0x1.4bfdad5362a27p+0,
                                         0x1.3dea64c123422p+0,
                                         0x1.306fe0a31b715p+0,
                                         0x1.2387a6e756238p+0,
                                         0x1.172b83c7d517bp+0,
                                         0x1.0b5586cf9890fp+0,
                                         1.0);
  const __m512d table_hi = _mm512_set_pd(0x1.ea4afa2a490dap+0,
                                         0x1.d5818dcfba487p+0,
                                         0x1.c199bdd85529cp+0,
                                         0x1.ae89f995ad3adp+0,
                                         0x1.9c49182a3f090p+0,
                                         0x1.8ace5422aa0dbp+0,
                                         0x1.7a11473eb0187p+0,
                                         0x1.6a09e667f3bcdp+0);
  // + 1.5 * 2^48 rounds to a multiple of 1/16; the low 4 mantissa bits of the sum are then j.
  constexpr double kShifter = 0x1.8p48;
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    const VecD8 kd = v[c] + kShifter;
    const VecD8 r = kd - kShifter;
    const VecD8 t = (VecD8)_mm512_permutex2var_pd(table_lo, (__m512i)kd, table_hi);
    const VecD8 f = v[c] - r;
    const VecD8 f2 = f * f;
    const VecD8 p = ((1.0 + f * c1) + f2 * (c2 + f * c3)) + (f2 * f2) * ((c4 + f * c5) + f2 * c6);
    v[c] = (VecD8)_mm512_scalef_pd((__m512d)(t * p), (__m512d)r);
  }
#else
  // r = v rounded to an integer, 2^(v - r) = exp((v - r) ln 2) with |v - r| <= 1/2, then 2^r in two
  // halves (each a normal power of two) so that results below 2^-1022 underflow gradually.
  constexpr double kShifter = 0x1.8p52;
  constexpr double kLn2 = 0.6931471805599453094;
  VecD8 r[kCount];
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    // v = max(v, -1100) as bitwise select (a vector ?: of 8 doubles is lowered lane by lane on
    // targets whose vectors are narrower).
    const VecU8 low = (VecU8)(v[c] < -1100.0);
    v[c] = (VecD8)(((VecU8)(VecD8{} - 1100.0) & low) | ((VecU8)v[c] & ~low));
    r[c] = (v[c] + kShifter) - kShifter;
    v[c] = (v[c] - r[c]) * kLn2;
  }
  VectorExpN<VecD8, VecU8, kCount>(v);
  // The bits of x + 1.5 * 2^52 minus those of 1.5 * 2^52 are the integer x (wrapped in uint64).
  auto power_of_two = [](VecD8 integer) {
    const VecU8 k = (VecU8)(integer + kShifter) - (VecU8)(VecD8{} + kShifter);
    return (VecD8)((k + 1023) << 52);
  };
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    const VecD8 half = ((r[c] * 0.5 - 0.25) + kShifter) - kShifter;  // floor(r / 2), in [-550, 512]
    v[c] = v[c] * power_of_two(half) * power_of_two(r[c] - half);
  }
#endif
}

}  // namespace nf::internal

#endif  // NF_CORE_VECTOR_EXP_H_
