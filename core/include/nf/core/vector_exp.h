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

template <typename VecD, typename VecU>
inline VecD VectorExp(VecD v) {
  const VecD kd = v * 1.4426950408889634 + 6755399441055744.0;  // + 1.5 * 2^52 rounds to an integer
  const VecD k = kd - 6755399441055744.0;
  const VecD f = (v - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;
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
  const VecD p = ((q0 + f2 * q1) + f4 * (q2 + f2 * q3)) + f8 * ((q4 + f2 * q5) + f4 * q6);
  const VecU bits = ((VecU)kd + 1023) << 52;  // unsigned: the shift wraps by definition
  return p * (VecD)bits;
}

}  // namespace nf::internal

#endif  // NF_CORE_VECTOR_EXP_H_
