// Eq. (1) in lanes: Gaussian memberships of 8 sets (or 8 points) per vector operation, and the
// per-input sums and normalised memberships built from them.
#ifndef NF_CORE_SRC_KERNELS_MEMBERSHIP_LANES_H_
#define NF_CORE_SRC_KERNELS_MEMBERSHIP_LANES_H_

#include "kernels/lanes.h"
#include "nf/core/vector_exp.h"

namespace nf::internal {

// Base-2 exponents of memberships are clamped from below here (2^-2100 = 0 in double; Exp2N8's range).
constexpr double kMinExponent2 = -2100.0;

// sum_i mu_j[i] over the n sets of one input in GaussianProductMemberships' order (lane t of the blocks
// of kLanes sets summed over the blocks, then the lanes pairwise).
inline double InputSum(const double* mu_j, int n) {
  VecD acc = {};
  for (int base = 0; base < n; base += kLanes) acc += FirstLanes(LoadV(mu_j + base), n - base);
  return HorizontalSum(acc);
}
// nu_j = mu_j / InputSum(mu_j) for the n sets of one input (0 in the padding lanes up to Padded(n)):
// the normalised memberships whose Kronecker product over the inputs is phi = d / sum d, each at most 1.
inline void NormalizeMemberships(const double* mu_j, int n, double* nu_j) {
  const VecD sum = Broadcast(InputSum(mu_j, n));
  for (int base = 0; base < n; base += kLanes)
    StoreV(nu_j + base, FirstLanes(LoadV(mu_j + base), n - base) / sum);
}

// The base-2 exponent of Gaussian memberships, t = log2(h) - (s (x - b))^2 with s = sqrt(log2(e) / 2) / c,
// clamped below at Exp2N8's range; the single-point and the batch path both compute it here.
inline VecD MembershipExponent2(VecD x, VecD center, VecD scale, VecD log2_height) {
  const VecD z = (x - center) * scale;
  const VecD t = log2_height - z * z;
#if defined(__AVX512F__)
  // vmaxpd (one instruction; GCC does not turn the select below into it): the same for every t but NaN
  // (from a NaN input), which becomes kMinExponent2 here and stays NaN below.
  return (VecD)__builtin_ia32_maxpd512_mask(t, Broadcast(kMinExponent2), t, 0xFF, _MM_FROUND_CUR_DIRECTION);
#else
  return Select(t < Broadcast(kMinExponent2), Broadcast(kMinExponent2), t);
#endif
}

// exp(in[t]) for in[t] <= 0; 0 below -708 (where exp is subnormal).
inline VecD ExpV(VecD in) {
  const VecI underflow = in < Broadcast(-708.0);
  const VecD r = internal::VectorExp<VecD, VecU>(Select(underflow, Broadcast(-708.0), in));
  return Select(underflow, Broadcast(0.0), r);
}

inline void ExpNonPositive(const double* x, double* y, int count) {
  for (int base = 0; base < count; base += kLanes) StoreV(y + base, ExpV(LoadV(x + base)));
}

}  // namespace nf::internal

#endif  // NF_CORE_SRC_KERNELS_MEMBERSHIP_LANES_H_
