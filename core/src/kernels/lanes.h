// The lane type of core's vector kernels: 8 doubles per vector operation (one AVX-512 register, or
// LaneVector's native parts on narrower targets), with the lane-wise primitives every kernel uses.
#ifndef NF_CORE_SRC_KERNELS_LANES_H_
#define NF_CORE_SRC_KERNELS_LANES_H_

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "kernels/lane_vector.h"

namespace nf::internal {

// Sets of one input are stored from a multiple of kLanes in flat membership arrays, so that whole
// vectors can be computed past the last set (the padding lanes are scratch).
constexpr int kLanes = 8;
inline int Padded(int n) { return (n + kLanes - 1) / kLanes * kLanes; }

// Memberships use exp on GCC/Clang vector extensions (kLanes doubles per operation, nf/core/vector_exp.h):
// GCC 12 does not if-convert the scalar form, and a scalar exp per set would cost most of an evaluation.
// With AVX-512 a VecD is one register; on narrower targets it is LaneVector's native parts (the same
// arithmetic lane by lane; a vector_size(64) type would live in memory there).
#if defined(__AVX512F__)
typedef double VecD __attribute__((vector_size(kLanes * sizeof(double))));
typedef std::int64_t VecI __attribute__((vector_size(kLanes * sizeof(double))));
typedef std::uint64_t VecU __attribute__((vector_size(kLanes * sizeof(double))));

// v in every lane (VecD{} + v would add 0.0 first: one more instruction, and -0 would become +0).
inline VecD Broadcast(double v) { return VecD{v, v, v, v, v, v, v, v}; }

inline VecD LoadV(const double* p) {
  VecD v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void StoreV(double* p, VecD v) { std::memcpy(p, &v, sizeof(v)); }
#else
#if defined(__AVX__)
constexpr int kPartBytes = 32;
#else
constexpr int kPartBytes = 16;
#endif
typedef internal::LaneVector<double, kPartBytes> VecD;
typedef internal::LaneVector<std::int64_t, kPartBytes> VecI;
typedef internal::LaneVector<std::uint64_t, kPartBytes> VecU;

inline VecD Broadcast(double v) { return VecD::Splat(v); }
inline VecD LoadV(const double* p) { return VecD::Load(p); }
inline void StoreV(double* p, VecD v) { v.Store(p); }
#endif
// a[0] + ... + a[7] pairwise, in a fixed order (the lanes of a vector, or lane vectors of 8 points).
template <typename T>
inline T PairwiseSum8(const T* a) {
  return ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]));
}
inline double HorizontalSum(VecD v) {
  double lanes[kLanes];
  std::memcpy(lanes, &v, sizeof(v));
  return PairwiseSum8(lanes);
}

// Whether some lane of v is not 0.
inline bool AnyLane(VecI v) {
#if defined(__AVX512F__)
  __m512i u;
  std::memcpy(&u, &v, sizeof(u));
  return _mm512_test_epi64_mask(u, u) != 0;
#else
  std::int64_t any = 0;
  for (int t = 0; t < kLanes; ++t) any |= v[t];
  return any != 0;
#endif
}

// mask ? a : b lane by lane (mask from a comparison): a masked blend with AVX-512; elsewhere bitwise
// operations on LaneVector's parts.
inline VecD Select(VecI mask, VecD a, VecD b) {
#if defined(__AVX512F__)
  return mask ? a : b;
#else
  return (VecD)(((VecI)a & mask) | ((VecI)b & ~mask));
#endif
}

// v with the lanes from `count` on set to 0.
inline VecD FirstLanes(VecD v, int count) {
  const VecI lane = {0, 1, 2, 3, 4, 5, 6, 7};
  return Select(lane < count, v, VecD{});
}

// x as it is, through an empty asm: GCC contracts a product into the addition that consumes it, even
// across statements, and may do so in one kernel and not in another; a product passed through Unfused
// is rounded on its own in all of them.
inline double Unfused(double x) {
#if defined(__AVX512F__)
  asm("" : "+v"(x));
#else
  asm("" : "+x"(x));
#endif
  return x;
}
inline VecD Unfused(VecD x) {
#if defined(__AVX512F__)
  asm("" : "+v"(x));
#else
  for (auto& part : x.part) asm("" : "+x"(part));
#endif
  return x;
}

// c + a * b for the scalar kernels below, fused exactly where the vector kernels' `s += a * b` is (targets
// with FMA): written as std::fma there, because GCC may vectorize a scalar loop's `s += a * b` into a
// vector product followed by in-order additions, which is not fused.
inline double MultiplyAdd(double a, double b, double c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  return c + a * b;
#endif
}

}  // namespace nf::internal

#endif  // NF_CORE_SRC_KERNELS_LANES_H_
