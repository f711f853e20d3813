// The numerator of eq. (5) for the product t-norm as a tensor contraction of the conclusion array with
// the per-input membership vectors: one point at a time (ContractLeadingAxis, Dot) and 8 points at once,
// one per lane (NumeratorLanes), with the same operations in the same order per lane.
#ifndef NF_CORE_SRC_KERNELS_CONTRACTION_H_
#define NF_CORE_SRC_KERNELS_CONTRACTION_H_

#include <bit>
#include <cstddef>
#include <type_traits>

#include "kernels/lanes.h"

namespace nf::internal {

// dst[k] = sum_i mu[i] src[i * r + k] for kWidth consecutive k: one block of the (n x r) row-major
// matrix src contracted with mu along its leading axis. The block stays in registers while the n rows
// stream through; even and odd rows go to separate accumulators to halve the dependency chains.
template <int kWidth>
inline void ContractBlock(const double* mu, int n, const double* src, std::ptrdiff_t r, double* dst) {
  double even[kWidth], odd[kWidth];
#pragma GCC unroll 32
  for (int t = 0; t < kWidth; ++t) {
    even[t] = mu[0] * src[t];
    odd[t] = 0.0;
  }
  int i = 1;
  for (; i + 1 < n; i += 2) {
    const double a = mu[i], b = mu[i + 1];
    const double* row_a = src + i * r;
    const double* row_b = row_a + r;
#pragma GCC unroll 32
    for (int t = 0; t < kWidth; ++t) {
      odd[t] = MultiplyAdd(a, row_a[t], odd[t]);
      even[t] = MultiplyAdd(b, row_b[t], even[t]);
    }
  }
  if (i < n) {
    const double a = mu[i];
    const double* row_a = src + i * r;
#pragma GCC unroll 32
    for (int t = 0; t < kWidth; ++t) odd[t] = MultiplyAdd(a, row_a[t], odd[t]);
  }
#pragma GCC unroll 32
  for (int t = 0; t < kWidth; ++t) dst[t] = even[t] + odd[t];
}

// dst[k] = sum_i mu[i] src[i * r + k] for kBlocks * kLanes consecutive k, in kLanes-wide accumulators;
// even and odd rows go to separate accumulators to halve the dependency chains (evaluation of one point
// is latency-bound).
template <int kBlocks>
inline void ContractBlockV(const double* mu, int n, const double* src, std::ptrdiff_t r, double* dst) {
  VecD even[kBlocks], odd[kBlocks];
  const VecD a0 = Broadcast(mu[0]);
#pragma GCC unroll 8
  for (int b = 0; b < kBlocks; ++b) {
    even[b] = a0 * LoadV(src + b * kLanes);
    odd[b] = VecD{};
  }
  int i = 1;
  for (; i + 1 < n; i += 2) {
    const VecD a = Broadcast(mu[i]), c = Broadcast(mu[i + 1]);
    const double* row_a = src + i * r;
    const double* row_c = row_a + r;
#pragma GCC unroll 8
    for (int b = 0; b < kBlocks; ++b) {
      odd[b] += a * LoadV(row_a + b * kLanes);
      even[b] += c * LoadV(row_c + b * kLanes);
    }
  }
  if (i < n) {
    const VecD a = Broadcast(mu[i]);
    const double* row_a = src + i * r;
#pragma GCC unroll 8
    for (int b = 0; b < kBlocks; ++b) odd[b] += a * LoadV(row_a + b * kLanes);
  }
#pragma GCC unroll 8
  for (int b = 0; b < kBlocks; ++b) StoreV(dst + b * kLanes, even[b] + odd[b]);
}

// The whole contraction of one axis, r outputs. If `may_overread`, src and dst may be read and written
// up to the next multiple of kLanes past r (scratch buffers with room for it).
inline void ContractLeadingAxis(const double* mu, int n, const double* src, int r, double* dst,
                                bool may_overread) {
  const int end = may_overread ? Padded(r) : r;
  int k = 0;
  for (; k + 4 * kLanes <= end; k += 4 * kLanes) ContractBlockV<4>(mu, n, src + k, r, dst + k);
  for (; k + kLanes <= end; k += kLanes) ContractBlockV<1>(mu, n, src + k, r, dst + k);
  if (k < end && end >= kLanes) {
    // The last columns as one whole vector ending at `end`, overlapping the previous block: the
    // overlapped columns are recomputed with the same arithmetic (same values) and stored again.
    ContractBlockV<1>(mu, n, src + end - kLanes, r, dst + end - kLanes);
    return;
  }
  for (; k + 4 <= end; k += 4) ContractBlock<4>(mu, n, src + k, r, dst + k);
  for (; k < end; ++k) ContractBlock<1>(mu, n, src + k, r, dst + k);
}

// ProductNumerator for kLanes points at once, one point per lane: set i of input j of the points at
// mu[(offsets[j] + i) * kMuStride] (a vector of kLanes), `work` with room for 2 strides[0] vectors. Per
// lane the same operations in the same order as ProductNumerator (ContractLeadingAxis: even and odd
// sets in two chains; the last input: Dot's four chains), so every lane's value is its bit for bit.
// Columns go 4 at a time (independent chains interleaved); the conclusions are broadcast.
template <int kMuStride>
VecD NumeratorLanes(int m, const int* sizes, const int* strides, const int* offsets, const double* w,
                    const double* mu, bool kronecker, VecD* work) {
  auto mu_v = [&](int j, int i) { return LoadV(mu + (offsets[j] + i) * kMuStride); };
  // One level: dst[c] = sum_i mu_j[i] src(i * r + c) for c < r, src(k) a vector.
  auto level = [&](int j, int r, auto src, VecD* dst) {
    const int n = sizes[j];
    int c = 0;
    auto columns = [&](auto width_tag) {
      constexpr int kWidth = decltype(width_tag)::value;
      VecD even[kWidth], odd[kWidth];
      const VecD a0 = mu_v(j, 0);
#pragma GCC unroll 4
      for (int t = 0; t < kWidth; ++t) {
        even[t] = a0 * src(c + t);
        odd[t] = VecD{};
      }
      int i = 1;
      for (; i + 1 < n; i += 2) {
        const VecD a = mu_v(j, i), b = mu_v(j, i + 1);
#pragma GCC unroll 4
        for (int t = 0; t < kWidth; ++t) {
          odd[t] += a * src(i * r + c + t);
          even[t] += b * src((i + 1) * r + c + t);
        }
      }
      if (i < n) {
        const VecD a = mu_v(j, i);
#pragma GCC unroll 4
        for (int t = 0; t < kWidth; ++t) odd[t] += a * src(i * r + c + t);
      }
#pragma GCC unroll 4
      for (int t = 0; t < kWidth; ++t) dst[c + t] = even[t] + odd[t];
    };
    for (; c + 4 <= r; c += 4) columns(std::integral_constant<int, 4>{});
    for (; c < r; ++c) columns(std::integral_constant<int, 1>{});
  };
  auto last = [&](auto src) {  // Dot over the last input
    const int j = m - 1, n = sizes[j];
    VecD s0 = {}, s1 = {}, s2 = {}, s3 = {};
    int i = 0;
    for (; i + 4 <= n; i += 4) {
      s0 += mu_v(j, i) * src(i);
      s1 += mu_v(j, i + 1) * src(i + 1);
      s2 += mu_v(j, i + 2) * src(i + 2);
      s3 += mu_v(j, i + 3) * src(i + 3);
    }
    for (; i < n; ++i) s0 += mu_v(j, i) * src(i);
    return (s0 + s1) + (s2 + s3);
  };
  auto conclusion = [w](int k) { return Broadcast(w[k]); };
  if (m == 1) return last(conclusion);
  VecD* bufs[2] = {work, work + strides[0]};
  level(0, strides[0], conclusion, bufs[0]);
  if (kronecker) {  // KroneckerNumerator's tail (internal::KroneckerModel's lanes, n_c <= kLanes)
    const int n_b = sizes[1], n_c = sizes[2];
    const int width = static_cast<int>(std::bit_ceil(static_cast<unsigned>(n_c))), group = kLanes / width;
    const VecD* l = bufs[0];
    VecD u[2][kLanes] = {};
    for (int i = 0; i < n_b; ++i) {
      const VecD b = mu_v(1, i);
      VecD* chain = u[(i / group) & 1] + (i % group) * width;
      for (int k = 0; k < n_c; ++k) chain[k] += l[i * n_c + k] * b;
    }
    VecD lanes[kLanes] = {};
    for (int t = 0; t < kLanes; ++t) {
      if (t % width < n_c) lanes[t] = Unfused((u[0][t] + u[1][t]) * mu_v(2, t % width));
    }
    return PairwiseSum8(lanes);
  }
  int which = 0;
  for (int j = 1; j < m - 1; ++j) {
    const VecD* src = bufs[which];
    const auto previous = [src](int k) { return src[k]; };
    level(j, strides[j], previous, bufs[which ^ 1]);
    which ^= 1;
  }
  const VecD* src = bufs[which];
  return last([src](int k) { return src[k]; });
}

// Multiply-adds here and in the scalar contraction kernel are MultiplyAdd, those of the vector kernels
// `s += a * b`: fused on every target with FMA and on none without, so that EvaluateBatch's lane kernels
// match them bit for bit on every target.
inline double Dot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 = MultiplyAdd(a[i], b[i], s0);
    s1 = MultiplyAdd(a[i + 1], b[i + 1], s1);
    s2 = MultiplyAdd(a[i + 2], b[i + 2], s2);
    s3 = MultiplyAdd(a[i + 3], b[i + 3], s3);
  }
  for (; i < n; ++i) s0 = MultiplyAdd(a[i], b[i], s0);
  return (s0 + s1) + (s2 + s3);
}

}  // namespace nf::internal

#endif  // NF_CORE_SRC_KERNELS_CONTRACTION_H_
