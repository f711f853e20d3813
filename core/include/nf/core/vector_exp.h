// exp on GCC/Clang vector-extension values, the kernel shared by core's Gaussian memberships and the
// feedback-error-learning controller's fast path.
//
// VectorExp(v) = exp(v[t]) in every lane, for |v[t]| <= 708 (the caller guarantees the range):
// exp(x) = 2^k exp(f), k = round(x / ln 2), |f| <= ln(2) / 2 reduced in two parts (Cody-Waite), exp(f)
// by its Taylor polynomial of degree 13 in Estrin's scheme (truncation < 5e-18 relative, short
// dependency chains), 2^k assembled in the exponent bits. Relative error about 2 ulp. `VecD` is a vector
// of doubles, `VecU` the vector of uint64 with the same number of lanes.
#ifndef NF_CORE_VECTOR_EXP_H_
#define NF_CORE_VECTOR_EXP_H_

namespace nf::internal {

// VectorExp of v[0 .. kCount) in place, stage by stage across the kCount vectors, so that their
// independent dependency chains are interleaved in the instruction stream (the processor overlaps only
// what is close together in it); each lane's value is VectorExp's.
template <typename VecD, typename VecU, int kCount>
inline void VectorExpN(VecD* v) {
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

}  // namespace nf::internal

#endif  // NF_CORE_VECTOR_EXP_H_
