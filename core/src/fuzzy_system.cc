// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (avx512fintrin.h).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nf/core/fuzzy_system.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <type_traits>
#include <utility>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "nf/core/check.h"
#include "nf/core/lane_vector.h"
#include "nf/core/vector_exp.h"

namespace nf {
namespace {

constexpr int kMaxRules = 1 << 26;
constexpr int kMaxInputs = 64;
// Plain memberships whose largest value is below this count as "underflowed" (EvaluationStats).
constexpr double kTinyMembership = 1e-300;
// Below the smallest normal double sum_l d_l loses precision: then every input is rescaled.
constexpr double kMinNormal = std::numeric_limits<double>::min();
// The largest finite double (den <= kHugeValue: not infinite, not NaN).
constexpr double kHugeValue = std::numeric_limits<double>::max();
// 0.5 z^2 above which exp(-0.5 z^2) < kTinyMembership: -log(1e-300).
constexpr double kTinyHalfSquare = 690.77552789821368;
// The uniform-grid recurrence multiplies by exp(+-s delta); beyond this the factor could overflow (inf * 0 =
// NaN), so the per-set log-domain path is used instead.
constexpr double kMaxRecurrenceExponent = 600.0;
// Base-2 exponents of memberships are clamped from below here (2^-2100 = 0 in double; Exp2N8's range).
constexpr double kMinExponent2 = -2100.0;

// Sets of one input are stored from a multiple of kLanes in flat membership arrays, so that whole
// vectors can be computed past the last set (the padding lanes are scratch).
constexpr int kLanes = 8;
// Most vectors of scratch EvaluateBatch's lane-wise contraction may use (8 MiB).
constexpr std::int64_t kMaxLaneWork = 1 << 17;
constexpr bool kUseVectorExp = true;
// Most blocks (vectors of rules per set of the first input) the register kernels of the Kronecker tail
// (internal::KroneckerModel) unroll.
constexpr int kMaxKroneckerBlocks = 16;
// Most sets of the first input the register kernels unroll.
constexpr int kMaxKroneckerRows = 8;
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

struct Scratch {
  internal::AlignedDoubles mu;
  internal::AlignedDoubles work;
  std::vector<double> aux;
  std::vector<int> index;
};

Scratch& ThreadScratch(int mu_size, int work_size) {
  thread_local Scratch scratch;
  if (static_cast<int>(scratch.mu.size()) < mu_size) scratch.mu.resize(mu_size);
  if (static_cast<int>(scratch.work.size()) < work_size) scratch.work.resize(work_size);
  return scratch;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool SameBits(const MembershipFunction& a, const MembershipFunction& b) {
  return a.shape == b.shape && SameBits(a.height, b.height) && SameBits(a.center, b.center) &&
         SameBits(a.width, b.width) &&
         (a.shape == MembershipShape::kGaussian || SameBits(a.width_right, b.width_right));
}

// Walks the rule grid for min / bounded difference, skipping sub-grids whose prefix strength is 0
// (T(0, u) = 0 for both). Accumulates sum d_l w_l and sum d_l.
void WalkGrid(TNorm t_norm, const double* mu, const int* offsets, const int* sizes, const int* strides, int m,
              int level, double prefix, int base, const double* w, double* num, double* den) {
  const double* mu_j = mu + offsets[level];
  const int n = sizes[level];
  for (int i = 0; i < n; ++i) {
    const double v = level == 0 ? mu_j[i] : ApplyTNorm(t_norm, prefix, mu_j[i]);
    if (!(v > 0.0)) continue;
    const int index = base + i * strides[level];
    if (level == m - 1) {
      *num += v * w[index];
      *den += v;
    } else {
      WalkGrid(t_norm, mu, offsets, sizes, strides, m, level + 1, v, index, w, num, den);
    }
  }
}

// d_l for every rule from per-input memberships (flat, offsets as in FuzzySystem), in place into d.
void ExpandGrid(TNorm t_norm, const double* mu, const int* offsets, const int* sizes, int m, double* d) {
  int s = sizes[0];
  std::copy(mu, mu + s, d);
  for (int j = 1; j < m; ++j) {
    const int n = sizes[j];
    const double* mu_j = mu + offsets[j];
    for (int a = s - 1; a >= 0; --a) {
      const double da = d[a];
      for (int i = n - 1; i >= 0; --i) d[a * n + i] = ApplyTNorm(t_norm, da, mu_j[i]);
    }
    s *= n;
  }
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

}  // namespace

namespace internal {
// What the Kronecker tail of a three-input model (inputs a, b, c with n_c <= kLanes sets of c) needs
// besides the memberships and the conclusions, built by RebuildCache. With L the conclusion array
// (n_a x r, r = n_b n_c) contracted with mu_a in ContractLeadingAxis's order and L_{i,k} its column
// i n_c + k, the numerator is sum_k mu_c[k] sum_i mu_b[i] L_{i,k}, in kLanes lanes: each set of b has
// `width` lanes (the least power of two >= n_c), `group` = kLanes / width sets of b share a block, and
// lane t of block j is set t % width of c and set group j + t / width of b. Per lane, two chains of
// multiply-adds from +0 run over the blocks (the even ones, the odd ones); their sum times mu_c[t % width]
// is the lane's term (0 where t % width >= n_c), and the lanes are added pairwise (PairwiseSum8). mu_b
// factors out of n_c terms and mu_c out of n_b, so the tail costs one multiply-add per column of L. The
// register kernels and the padded rows hold one block per vector.
struct KroneckerModel {
  int n_a = 0, n_b = 0, n_c = 0, r = 0;
  int width = 0;           // lanes per set of b
  int group = 0;           // sets of b per block: kLanes / width
  int blocks = 0;          // ceil(n_b / group): the padded rows' vectors per set of a
  int offset[3] = {};      // FuzzySystem::set_offsets_
  bool registers = false;  // n_a <= kMaxKroneckerRows, n_b <= 2 kLanes (AVX-512 kernels)
  double lo[3] = {}, hi[3] = {};
  // Where `registers`: block j's lane t holds set b_set[j][t] of b (set 0 where group j + t / width is
  // past n_b: the rows are 0 there), and a rule where bit t of rule_lanes[j] is set; lane t holds set
  // c_set[t] of c, a rule where bit t of c_lanes is set.
  alignas(64) std::int64_t b_set[kMaxKroneckerBlocks][kLanes] = {};
  std::uint8_t rule_lanes[kMaxKroneckerBlocks] = {};
  alignas(64) std::int64_t c_set[kLanes] = {};
  std::uint8_t c_lanes = 0;
  // KroneckerEvaluateRegisters<blocks> (AVX-512 targets with `registers`, every set Gaussian; else null).
  double (*evaluate)(const KroneckerModel&, const double* x, const double* w, double* mu, double* den,
                     std::int64_t* clamped, bool* general) = nullptr;
  // For KroneckerEvaluateRegisters: 4 blocks of kLanes (a's sets, b's sets 0-7 and 8-15, c's sets) of
  // centres, then of sqrt(log2(e) / 2) / width, then of log2(height); padding: exponent kMinExponent2.
  alignas(64) double membership[12 * kLanes] = {};
};
}  // namespace internal

namespace {
using internal::KroneckerModel;

// In memory, on any target; `work` has room for Padded(r) doubles.
double KroneckerNumerator(const KroneckerModel& km, const double* mu, const double* w, double* work) {
  const double* mu_b = mu + km.offset[1];
  const double* mu_c = mu + km.offset[2];
  ContractLeadingAxis(mu + km.offset[0], km.n_a, w, km.r, work, /*may_overread=*/false);
  double u[2][kLanes] = {};
  for (int i = 0; i < km.n_b; ++i) {
    const double b = mu_b[i];
    double* chain = u[(i / km.group) & 1] + (i % km.group) * km.width;
    for (int k = 0; k < km.n_c; ++k) chain[k] = MultiplyAdd(work[i * km.n_c + k], b, chain[k]);
  }
  double lanes[kLanes] = {};
  for (int t = 0; t < kLanes; ++t) {
    if (t % km.width < km.n_c) lanes[t] = Unfused((u[0][t] + u[1][t]) * mu_c[t % km.width]);
  }
  return PairwiseSum8(lanes);
}

// f(std::integral_constant<int, i>) for i = kBegin, kBegin + 1, ... < kEnd while it returns true.
template <int kBegin, int kEnd, typename F>
inline void StaticForWhile(F&& f) {
  if constexpr (kBegin < kEnd) {
    if (f(std::integral_constant<int, kBegin>{})) StaticForWhile<kBegin + 1, kEnd>(f);
  }
}

// NumeratorLanes' Kronecker case (the same operations per lane) for kNa sets of a and kNc of c, the
// sets of a and the 2 kLanes chains in registers: each column's contraction over a goes straight into its
// chain. Row k of the point-interleaved memberships at mu[k * kMuStride].
template <int kMuStride, int kNa, int kNc>
VecD KroneckerNumeratorLanes(const KroneckerModel& km, const double* w, const double* mu) {
  constexpr int kWidth = static_cast<int>(std::bit_ceil(static_cast<unsigned>(kNc)));
  constexpr int kGroup = kLanes / kWidth;
  const int r = km.r, n_b = km.n_b;
  VecD a[kNa];
#pragma GCC unroll 8
  for (int i = 0; i < kNa; ++i) a[i] = LoadV(mu + (km.offset[0] + i) * kMuStride);
  VecD u0[kLanes] = {}, u1[kLanes] = {};
  auto block = [&](int j, VecD* u) {
#pragma GCC unroll 8
    for (int g = 0; g < kGroup; ++g) {
      const int i = j * kGroup + g;
      if (i == n_b) break;
      const VecD b = LoadV(mu + (km.offset[1] + i) * kMuStride);
#pragma GCC unroll 8
      for (int k = 0; k < kNc; ++k) {
        const double* wq = w + i * kNc + k;
        // even starts at +0 so that GCC fuses each product into the sum that follows it (given a0 w0 +
        // a2 w2 it may round either product first); the sign of an all-zero L never reaches a chain.
        VecD even = {}, odd = {};
        even += a[0] * Broadcast(wq[0]);
        int s = 1;
#pragma GCC unroll 4
        for (; s + 1 < kNa; s += 2) {
          odd += a[s] * Broadcast(wq[s * r]);
          even += a[s + 1] * Broadcast(wq[(s + 1) * r]);
        }
        if (s < kNa) odd += a[s] * Broadcast(wq[s * r]);
        u[g * kWidth + k] += (even + odd) * b;
      }
    }
  };
  const int blocks = km.blocks;
  int j = 0;
  for (; j + 2 <= blocks; j += 2) {
    block(j, u0);
    block(j + 1, u1);
  }
  if (j < blocks) block(j, u0);
  VecD lanes[kLanes] = {};
#pragma GCC unroll 8
  for (int t = 0; t < kLanes; ++t) {
    if (t % kWidth < kNc)
      lanes[t] = Unfused((u0[t] + u1[t]) * LoadV(mu + (km.offset[2] + t % kWidth) * kMuStride));
  }
  return PairwiseSum8(lanes);
}

// KroneckerNumeratorLanes for km.n_a <= kMaxKroneckerRows (else false: NumeratorLanes does it).
template <int kMuStride>
bool KroneckerNumeratorLanesFor(const KroneckerModel& km, const double* w, const double* mu, VecD* num) {
  bool done = false;
  StaticForWhile<1, kMaxKroneckerRows + 1>([&](auto n) {
    if (km.n_a != n) return true;
    StaticForWhile<1, kLanes + 1>([&](auto n_c) {
      if (km.n_c != n_c) return true;
      *num = KroneckerNumeratorLanes<kMuStride, decltype(n)::value, decltype(n_c)::value>(km, w, mu);
      done = true;
      return false;
    });
    return false;
  });
  return done;
}

#if defined(__AVX512F__)
// GCC 12 reports the _mm512_undefined_pd() inside _mm512_scalef_pd (Exp2N8) as uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
// The same in vector registers (km.registers; kBlocks = km.blocks, kGroup = km.group), one block per
// vector; the padded rows are 0 in the lanes that hold no rule.

// f(std::integral_constant<int, i>) for i = kBegin, kBegin + 1, ... < kEnd.
template <int kBegin, int kEnd, typename F>
__attribute__((always_inline)) inline void StaticFor(F&& f) {
  if constexpr (kBegin < kEnd) {
    f(std::integral_constant<int, kBegin>{});
    StaticFor<kBegin + 1, kEnd>(f);
  }
}

// mu_a(std::integral_constant<int, i>): set i of a's membership in every lane (i a constant, so that a
// lane of a register is broadcast by a constant permute); mu_b(std::integral_constant<int, j>): lane t
// the membership of set km.b_set[j][t] of b; c0: lane t that of set km.c_set[t] of c, 0 outside c_lanes.
// The conclusions are in padded rows, w[(i * kBlocks + j) * kLanes + t] = the model's w[i r + b n_c + c]
// for lane t of block j (sets b and c), 0 where the lane holds no rule (the model's padded_conclusions_:
// whole, aligned vectors only).
template <int kBlocks, typename MuA, typename MuB>
__attribute__((always_inline)) inline double KroneckerNumeratorRegisters(const KroneckerModel& km,
                                                                         const double* w, MuA mu_a, MuB mu_b,
                                                                         VecD c0) {
  const int n = km.n_a;
  VecD a[kMaxKroneckerRows];
  StaticFor<0, kMaxKroneckerRows>([&](auto set) {
    if (decltype(set)::value < n) a[decltype(set)::value] = mu_a(set);
  });
  VecD u[2] = {};
  StaticFor<0, kBlocks>([&](auto block) {
    constexpr int k = decltype(block)::value;
    const double* row = w + k * kLanes;
    // Sets 1, 3, 5, ... into `odd`, 2, 4, ... into `even`, in order (ContractBlockV's chains); the first
    // product rounded on its own, so that the multiply-add of set 2 fuses set 2's.
    VecD even = Unfused(a[0] * LoadV(row)), odd = {};
    StaticForWhile<1, kMaxKroneckerRows>([&](auto set) {
      constexpr int i = decltype(set)::value;
      if (i >= n) return false;
      if constexpr (i % 2 == 1) {
        odd += a[i] * LoadV(row + i * kBlocks * kLanes);
      } else {
        even += a[i] * LoadV(row + i * kBlocks * kLanes);
      }
      return true;
    });
    u[k % 2] += (even + odd) * mu_b(block);
  });
  return HorizontalSum(Unfused((u[0] + u[1]) * c0));
}

// Block j's lanes of the 16 values b0, b1 (b's sets 0-7, 8-15) and the lanes of c's 8 values c0, for
// kGroup > 1 (else the set of b is j in every lane, the set of c the lane).
inline VecD BlockOfB(const KroneckerModel& km, int j, VecD b0, VecD b1) {
  return (VecD)_mm512_permutex2var_pd((__m512d)b0, _mm512_load_si512(km.b_set[j]), (__m512d)b1);
}
inline VecD LanesOfC(const KroneckerModel& km, VecD c0) {
  return (VecD)_mm512_maskz_permutexvar_pd(km.c_lanes, _mm512_load_si512(km.c_set), (__m512d)c0);
}

// From memberships in memory (flat, at km.offset; b's two vectors may reach into c's), the conclusions in
// padded rows.
template <int kBlocks, int kGroup>
double KroneckerNumeratorFromMemory(const KroneckerModel& km, const double* mu, const double* w) {
  const double* mu_a = mu + km.offset[0];
  const double* mu_b = mu + km.offset[1];
  const VecD c0 = LoadV(mu + km.offset[2]);
  return KroneckerNumeratorRegisters<kBlocks>(
      km,
      w,
      [&](auto i) { return Broadcast(mu_a[decltype(i)::value]); },
      [&](auto j) {
        if constexpr (kGroup == 1) return Broadcast(mu_b[decltype(j)::value]);
        return BlockOfB(km, decltype(j)::value, LoadV(mu_b), LoadV(mu_b + kLanes));
      },
      kGroup == 1 ? FirstLanes(c0, km.n_c) : LanesOfC(km, c0));
}

// eq. (35)'s rank-1 update w[i, q] += (step nu_a[i]) P_q of every rule, P_{b n_c + c} = nu_b[b] nu_c[c],
// from the normalised memberships nu (NormalizeMemberships, flat at km.offset: 0 in the padding lanes; b's
// two vectors may reach into c's), w in padded rows (P is 0 in the lanes that hold no rule, so the
// padding stays 0).
template <int kBlocks, int kGroup>
inline void KroneckerUpdateRegisters(const KroneckerModel& km, const double* mu, double step, double* w) {
  const double* mu_a = mu + km.offset[0];
  const double* mu_b = mu + km.offset[1];
  const VecD c = LoadV(mu + km.offset[2]);
  VecD p[kBlocks];
  if constexpr (kGroup == 1) {
#pragma GCC unroll 16
    for (int k = 0; k < kBlocks; ++k) p[k] = Broadcast(mu_b[k]) * c;
  } else {
    const VecD b0 = LoadV(mu_b), b1 = LoadV(mu_b + kLanes), lanes_of_c = LanesOfC(km, c);
#pragma GCC unroll 16
    for (int k = 0; k < kBlocks; ++k) {
      p[k] = (VecD)_mm512_maskz_mov_pd(km.rule_lanes[k], (__m512d)(BlockOfB(km, k, b0, b1) * lanes_of_c));
    }
  }
  for (int i = 0; i < km.n_a; ++i) {
    const VecD f = Broadcast(step * mu_a[i]);
    double* row = w + i * kBlocks * kLanes;
#pragma GCC unroll 16
    for (int k = 0; k < kBlocks; ++k) StoreV(row + k * kLanes, LoadV(row + k * kLanes) + f * p[k]);
  }
}

// One point of a three-input product model whose sets are all Gaussian (km.evaluate; km.registers),
// in registers: EvaluateKernel's clamps, GaussianProductMemberships' arithmetic and the numerator in one
// function, so that the processor overlaps them. The memberships come in four fixed blocks (a's sets,
// b's sets 0-7 and 8-15, c's sets; km.membership), 0 in the padding lanes, so that every block is one
// register and the sums are GaussianProductMemberships' (a block of zeros adds exactly nothing). Leaves
// the memberships in `mu` (flat, at km.offset) unless it is null, sum_l d_l in *den and the number of
// clamped coordinates in *clamped. Sets *general (and the value is not to be used) if some input's
// memberships underflow or sum_l d_l is 0 or not finite: the general path then rescales or falls back.
template <int kBlocks, int kGroup>
__attribute__((always_inline)) inline double KroneckerEvaluateRegisters(const KroneckerModel& km,
                                                                        const double* x, const double* w,
                                                                        double* mu, double* den_out,
                                                                        std::int64_t* clamped,
                                                                        bool* general) {
  double xc[3];
  std::int64_t outside = 0;
  for (int j = 0; j < 3; ++j) {
    xc[j] = std::clamp(x[j], km.lo[j], km.hi[j]);
    outside += xc[j] != x[j];
  }
  const double* g = km.membership;
  VecD e[4];
#pragma GCC unroll 4
  for (int c = 0; c < 4; ++c) {
    e[c] = MembershipExponent2(Broadcast(xc[c == 0 ? 0 : (c < 3 ? 1 : 2)]),
                               LoadV(g + c * kLanes),
                               LoadV(g + (4 + c) * kLanes),
                               LoadV(g + (8 + c) * kLanes));
  }
  internal::Exp2N8<VecD, VecU, 4>(e);
  // All four before the contraction in the instruction stream (GCC would otherwise sink the last three
  // below it, where the processor no longer overlaps them with it).
  asm("" : "+v"(e[0]), "+v"(e[1]), "+v"(e[2]), "+v"(e[3]));
  if (mu != nullptr) {
    StoreV(mu + km.offset[0], e[0]);
    StoreV(mu + km.offset[1], e[1]);
    StoreV(mu + km.offset[1] + kLanes, e[2]);  // overwritten by c's where b has one block
    StoreV(mu + km.offset[2], e[3]);
  }
  const double num = KroneckerNumeratorRegisters<kBlocks>(
      km,
      w,
      [&](auto i) {
        constexpr int t = decltype(i)::value;
        return __builtin_shufflevector(e[0], e[0], t, t, t, t, t, t, t, t);
      },
      [&](auto j) {
        if constexpr (kGroup == 1) {
          constexpr int t = decltype(j)::value % kLanes;
          const VecD block = decltype(j)::value < kLanes ? e[1] : e[2];
          return __builtin_shufflevector(block, block, t, t, t, t, t, t, t, t);
        }
        return BlockOfB(km, decltype(j)::value, e[1], e[2]);
      },
      kGroup == 1 ? e[3] : LanesOfC(km, e[3]));
  const double sum_a = HorizontalSum(e[0]), sum_b = HorizontalSum(e[1] + e[2]), sum_c = HorizontalSum(e[3]);
  const double den = sum_a * sum_b * sum_c;
  *clamped = outside;
  *den_out = den;
  *general = std::min({sum_a, sum_b, sum_c}) < kTinyMembership || !(den >= kMinNormal && den <= kHugeValue);
  return num / den;
}

// OnlineGradientEpoch where km.evaluate is set, on the model's padded rows of conclusions alone (whole
// vectors, so that every load of an evaluation finds the update's store of the same vector): per
// sample KroneckerEvaluateRegisters and KroneckerUpdateRegisters, the same arithmetic as
// OnlineGradientStep. The evaluation is called through km.evaluate, not inlined (which measured slower:
// the one loop body then holds both kernels' registers). A sample that needs the general path goes
// through `general_step(k)`.
// Returns the sum of squared errors before the steps.
template <int kBlocks, int kGroup, typename GeneralStep>
double KroneckerEpoch(const KroneckerModel& km, const double* x, std::ptrdiff_t x_stride,
                      const double* targets, std::ptrdiff_t count, double alpha, double* w_padded, double* mu,
                      double* nu, EvaluationStats* stats, GeneralStep general_step) {
  double sse = 0.0;
  std::int64_t clamped_total = 0, evaluations = 0;
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    double den = 0.0;
    std::int64_t clamped = 0;
    bool general = false;
    const double y = km.evaluate(km, x + k * x_stride, w_padded, mu, &den, &clamped, &general);
    if (general) {
      sse += general_step(k);
      continue;
    }
    ++evaluations;
    clamped_total += clamped;
    const double error = targets[k] - y;
    sse += error * error;
    const double step = alpha * error;
    if (!std::isfinite(step)) continue;
    NormalizeMemberships(mu + km.offset[0], km.n_a, nu + km.offset[0]);
    NormalizeMemberships(mu + km.offset[1], km.n_b, nu + km.offset[1]);
    NormalizeMemberships(mu + km.offset[2], km.n_c, nu + km.offset[2]);
    KroneckerUpdateRegisters<kBlocks, kGroup>(km, nu, step, w_padded);
  }
  stats->evaluations += evaluations;
  stats->clamped_inputs += clamped_total;
  return sse;
}

// Kernel<blocks, group>::Run(args...) for group in 1, 2, 4, 8 and blocks in 1 .. kMaxKroneckerBlocks / group
// (km.registers; larger: the last).
template <template <int, int> class Kernel, int kGroup = 1, int kBlocks = 1, typename... Args>
auto DispatchShape(int group, int blocks, Args&&... args) {
  if constexpr (kGroup < kLanes) {
    if (group != kGroup) return DispatchShape<Kernel, 2 * kGroup, 1>(group, blocks, args...);
  }
  if constexpr (kBlocks < kMaxKroneckerBlocks / kGroup) {
    if (blocks != kBlocks) return DispatchShape<Kernel, kGroup, kBlocks + 1>(group, blocks, args...);
  }
  return Kernel<kBlocks, kGroup>::Run(args...);
}
template <int kBlocks, int kGroup>
struct NumeratorKernel {
  static double Run(const KroneckerModel& km, const double* mu, const double* w) {
    return KroneckerNumeratorFromMemory<kBlocks, kGroup>(km, mu, w);
  }
};
template <int kBlocks, int kGroup>
struct EvaluateKernelRegisters {
  static double Run(const KroneckerModel& km, const double* x, const double* w, double* mu, double* den,
                    std::int64_t* clamped, bool* general) {
    return KroneckerEvaluateRegisters<kBlocks, kGroup>(km, x, w, mu, den, clamped, general);
  }
};
// KroneckerModel::evaluate's value.
template <int kBlocks, int kGroup>
struct EvaluateKernelPointer {
  static auto Run() { return &EvaluateKernelRegisters<kBlocks, kGroup>::Run; }
};
template <int kBlocks, int kGroup>
struct UpdateKernel {
  static void Run(const KroneckerModel& km, const double* mu, double scale, double* w_padded) {
    KroneckerUpdateRegisters<kBlocks, kGroup>(km, mu, scale, w_padded);
  }
};
template <int kBlocks, int kGroup>
struct EpochKernel {
  template <typename... Args>
  static double Run(Args&&... args) {
    return KroneckerEpoch<kBlocks, kGroup>(args...);
  }
};
#pragma GCC diagnostic pop
#endif

// The register kernel of a Kronecker model (km.evaluate) at one point, with EvaluationStats; sets
// *general (and returns 0) where the general path must take over. w: the padded rows.
inline double EvaluateKronecker(const KroneckerModel& km, const double* x, const double* w, double* mu,
                                EvaluationStats* stats, bool* general) {
  double den = 0.0;
  std::int64_t clamped = 0;
  const double y = km.evaluate(km, x, w, mu, &den, &clamped, general);
  if (*general) return 0.0;
  if (stats != nullptr) {
    ++stats->evaluations;
    stats->clamped_inputs += clamped;
  }
  return y;
}
}  // namespace

namespace internal {
RefreshOnCopy::RefreshOnCopy(const RefreshOnCopy& other) {
  const FuzzySystem& model = static_cast<const FuzzySystem&>(other);
  model.conclusions();
  model.PaddedConclusions();
}
}  // namespace internal

static_assert(std::is_nothrow_move_constructible_v<FuzzySystem> &&
                  std::is_nothrow_move_assignable_v<FuzzySystem>,
              "containers of models move them, not copy");

FuzzySystem& FuzzySystem::operator=(const FuzzySystem& other) {
  if (this != &other) *this = FuzzySystem(other);
  return *this;
}

void EvaluationStats::Merge(const EvaluationStats& other) {
  evaluations += other.evaluations;
  clamped_inputs += other.clamped_inputs;
  rescaled_inputs += other.rescaled_inputs;
  empty_firing += other.empty_firing;
}

FuzzySystem::FuzzySystem(std::vector<Partition> inputs, std::string output_name, TNorm t_norm)
    : inputs_(std::move(inputs)), output_name_(std::move(output_name)), t_norm_(t_norm) {
  NF_THROW_UNLESS(!inputs_.empty(), "FuzzySystem::FuzzySystem(): no inputs, expected at least one");
  NF_THROW_UNLESS(
      num_inputs() <= kMaxInputs,
      "FuzzySystem::FuzzySystem(): " << num_inputs() << " inputs, expected at most " << kMaxInputs);
  NF_THROW_UNLESS(!output_name_.empty(), "FuzzySystem::FuzzySystem(): empty output name");
  std::set<std::string> names;
  std::int64_t rules = 1;
  for (int j = 0; j < num_inputs(); ++j) {
    std::string error;
    NF_THROW_UNLESS(inputs_[j].IsValid(&error), "FuzzySystem::FuzzySystem(): input " << j << ": " << error);
    NF_THROW_UNLESS(names.insert(inputs_[j].name).second,
                    "FuzzySystem::FuzzySystem(): input name '" << inputs_[j].name << "' repeats");
    rules *= inputs_[j].size();
    NF_THROW_UNLESS(
        rules <= kMaxRules,
        "FuzzySystem::FuzzySystem(): more than 2^26 rules (" << rules << " after input " << j << ")");
  }
  conclusions_ = Eigen::VectorXd::Zero(rules);
  RebuildCache();
}

std::vector<std::string> FuzzySystem::input_names() const {
  std::vector<std::string> names;
  for (const Partition& p : inputs_) names.push_back(p.name);
  return names;
}

void FuzzySystem::SetPartition(int j, Partition partition) {
  NF_THROW_UNLESS(j >= 0 && j < num_inputs(),
                  "FuzzySystem::SetPartition(): input index " << j << ", expected 0.." << num_inputs() - 1);
  NF_THROW_UNLESS(partition.size() == inputs_[j].size(),
                  "FuzzySystem::SetPartition(): input '" << partition.name << "' has " << partition.size()
                                                         << " sets, expected " << inputs_[j].size());
  std::string error;
  NF_THROW_UNLESS(partition.IsValid(&error), "FuzzySystem::SetPartition(): input " << j << ": " << error);
  for (int k = 0; k < num_inputs(); ++k) {
    NF_THROW_UNLESS(k == j || inputs_[k].name != partition.name,
                    "FuzzySystem::SetPartition(): input name '" << partition.name << "' repeats");
  }
  inputs_[j] = std::move(partition);
  conclusions();  // up to date before RebuildCache copies them into padded rows
  RebuildCache();
}

void FuzzySystem::set_conclusions(const Eigen::VectorXd& conclusions) {
  NF_THROW_UNLESS(conclusions.size() == conclusions_.size(),
                  "FuzzySystem::set_conclusions(): " << conclusions.size() << " conclusions, expected "
                                                     << conclusions_.size());
  for (Eigen::Index l = 0; l < conclusions.size(); ++l) {
    NF_THROW_UNLESS(std::isfinite(conclusions[l]),
                    "FuzzySystem::set_conclusions(): conclusion " << l << " = " << conclusions[l]
                                                                  << ", expected a finite number");
  }
  conclusions_ = conclusions;
  MarkPaddedBehind();
}

namespace {
// The conclusions from the model's layout to the padded rows (to_padded) or back: the n_c rules of set b
// of b and set a of a at w[a r + b n_c] there, from lane (b % group) width of padded[(a blocks + b / group)
// kLanes] here (a masked vector each where there are padded rows: AVX-512 targets).
void CopyRows(const KroneckerModel& km, const double* from, double* to, bool to_padded) {
#if defined(__AVX512F__)
  const __mmask8 lanes = static_cast<__mmask8>((1u << km.n_c) - 1);
#endif
  for (int a = 0; a < km.n_a; ++a) {
    for (int b = 0; b < km.n_b; ++b) {
      const std::ptrdiff_t model = static_cast<std::ptrdiff_t>(a) * km.r + b * km.n_c;
      const std::ptrdiff_t padded =
          (static_cast<std::ptrdiff_t>(a) * km.blocks + b / km.group) * kLanes + (b % km.group) * km.width;
      const std::ptrdiff_t source = to_padded ? model : padded, target = to_padded ? padded : model;
#if defined(__AVX512F__)
      _mm512_mask_storeu_pd(to + target, lanes, _mm512_maskz_loadu_pd(lanes, from + source));
#else
      std::copy_n(from + source, km.n_c, to + target);
#endif
    }
  }
}
}  // namespace

void FuzzySystem::RefreshConclusions() const {
  copies_.Bring(internal::CopyState::kFirst, [&] {
    const KroneckerModel& km = *kronecker_;
    CopyRows(km, padded_conclusions_.data(), conclusions_.data(), /*to_padded=*/false);
  });
}

void FuzzySystem::RefreshPaddedConclusions() const {
  copies_.Bring(internal::CopyState::kSecond, [&] {
    const KroneckerModel& km = *kronecker_;
    CopyRows(km, conclusions_.data(), padded_conclusions_.data(), /*to_padded=*/true);
  });
}

void FuzzySystem::MarkPaddedBehind() {
  copies_.set_behind(padded_conclusions_.empty() ? internal::CopyState::kNone : internal::CopyState::kSecond);
}

int FuzzySystem::RuleSetIndex(int rule, int j) const {
  NF_DEMAND(j >= 0 && j < num_inputs());
  return (rule / strides_[j]) % inputs_[j].size();
}

int FuzzySystem::RuleIndex(std::span<const int> set_indices) const {
  NF_DEMAND(static_cast<int>(set_indices.size()) == num_inputs());
  int rule = 0;
  for (int j = 0; j < num_inputs(); ++j) {
    NF_DEMAND(set_indices[j] >= 0 && set_indices[j] < inputs_[j].size());
    rule += set_indices[j] * strides_[j];
  }
  return rule;
}

void FuzzySystem::RebuildCache() {
  const int m = num_inputs();
  strides_.assign(m, 1);
  for (int j = m - 2; j >= 0; --j) strides_[j] = strides_[j + 1] * inputs_[j + 1].size();
  set_offsets_.assign(m + 1, 0);
  for (int j = 0; j < m; ++j) set_offsets_[j + 1] = set_offsets_[j] + Padded(inputs_[j].size());
  // Gaussian parameters for the vectorised memberships (padding lanes give exp(0) = 1, unused).
  gaussian_input_.assign(m, 0);
  all_gaussian_ = true;
  gaussian_center_.assign(set_offsets_.back(), 0.0);
  gaussian_inv_width_.assign(set_offsets_.back(), 0.0);
  gaussian_log_height_.assign(set_offsets_.back(), 0.0);
  gaussian_inv_width2_.assign(set_offsets_.back(), 0.0);
  gaussian_log2_height_.assign(set_offsets_.back(), kMinExponent2);
  const double half_log2e_root = std::sqrt(0.5 / std::log(2.0));  // (s z)^2 = log2(e) z^2 / 2
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    gaussian_input_[j] = std::all_of(p.sets.begin(), p.sets.end(), [](const MembershipFunction& f) {
      return f.shape == MembershipShape::kGaussian;
    });
    all_gaussian_ = all_gaussian_ && gaussian_input_[j];
    for (int i = 0; i < p.size(); ++i) {
      gaussian_center_[set_offsets_[j] + i] = p.sets[i].center;
      gaussian_inv_width_[set_offsets_[j] + i] = 1.0 / p.sets[i].width;
      gaussian_log_height_[set_offsets_[j] + i] = std::log(p.sets[i].height);
      gaussian_inv_width2_[set_offsets_[j] + i] = half_log2e_root / p.sets[i].width;
      gaussian_log2_height_[set_offsets_[j] + i] = std::log2(p.sets[i].height);
    }
    // Padding lanes: exp(-1e300) = 0, so they add nothing to sums.
    for (int i = p.size(); i < set_offsets_[j + 1] - set_offsets_[j]; ++i) {
      gaussian_log_height_[set_offsets_[j] + i] = -1e300;
    }
  }
  // Contraction buffers: level j leaves prod_{k > j} n_k values; two of them in turn.
  contraction_size_ = 0;
  for (int j = 0; j < m; ++j) contraction_size_ = std::max(contraction_size_, strides_[j]);
  // Room to over-read past each level; each half starts on a cache line.
  contraction_size_ = 2 * Padded(contraction_size_ + 2 * kLanes);
  kronecker_.reset();
  if (m == 3 && inputs_[2].size() <= kLanes) {
    auto km = std::make_unique<KroneckerModel>();
    const int r = strides_[0], n_b = inputs_[1].size(), n_c = inputs_[2].size();
    km->n_a = inputs_[0].size();
    km->n_b = n_b;
    km->n_c = n_c;
    km->r = r;
    km->width = static_cast<int>(std::bit_ceil(static_cast<unsigned>(n_c)));
    km->group = kLanes / km->width;
    km->blocks = (n_b + km->group - 1) / km->group;
    km->registers = km->n_a <= kMaxKroneckerRows && n_b <= 2 * kLanes;
    for (int j = 0; j < km->blocks && km->registers; ++j) {
      for (int t = 0; t < kLanes; ++t) {
        const int b = j * km->group + t / km->width;
        km->b_set[j][t] = b < n_b ? b : 0;
        if (b < n_b && t % km->width < n_c) km->rule_lanes[j] |= static_cast<std::uint8_t>(1u << t);
      }
    }
    for (int t = 0; t < kLanes; ++t) {
      km->c_set[t] = t % km->width;
      if (t % km->width < n_c) km->c_lanes |= static_cast<std::uint8_t>(1u << t);
    }
    for (int j = 0; j < 3; ++j) {
      km->offset[j] = set_offsets_[j];
      km->lo[j] = inputs_[j].lo;
      km->hi[j] = inputs_[j].hi;
    }
    for (int c = 0; c < 4 && km->registers && all_gaussian_; ++c) {
      const int j = c == 0 ? 0 : (c < 3 ? 1 : 2);
      const int first = c == 2 ? kLanes : 0;  // b's second block: its sets 8-15
      for (int t = 0; t < kLanes; ++t) {
        const int i = first + t;
        const bool set = i < inputs_[j].size();
        const int o = set_offsets_[j] + i;
        km->membership[c * kLanes + t] = set ? gaussian_center_[o] : 0.0;
        km->membership[(4 + c) * kLanes + t] = set ? gaussian_inv_width2_[o] : 0.0;
        km->membership[(8 + c) * kLanes + t] = set ? gaussian_log2_height_[o] : kMinExponent2;
      }
    }
#if defined(__AVX512F__)
    if (km->registers && all_gaussian_)
      km->evaluate = DispatchShape<EvaluateKernelPointer>(km->group, km->blocks);
#endif
    kronecker_ = std::move(km);
  }
  padded_conclusions_.clear();
#if defined(__AVX512F__)
  if (kronecker_ != nullptr && kronecker_->registers) {
    padded_conclusions_.assign(static_cast<std::size_t>(kronecker_->n_a) * kronecker_->blocks * kLanes, 0.0);
  }
#endif
  MarkPaddedBehind();
  uniform_.assign(m, UniformGaussianCache{});
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    UniformGaussianCache& u = uniform_[j];
    u.unit_height = std::all_of(
        p.sets.begin(), p.sets.end(), [](const MembershipFunction& s) { return s.height == 1.0; });
    if (p.sets[0].shape != MembershipShape::kGaussian || !p.IsUniformGrid()) continue;
    const int n = p.size();
    const double c = p.sets[0].width;
    const double h = n == 1 ? 1.0 : (p.sets.back().center - p.sets[0].center) / (n - 1);
    u.enabled = true;
    u.b0 = p.sets[0].center;
    u.inv_c = 1.0 / c;
    u.inv_spacing = 1.0 / h;
    u.delta = h / c;
    u.q.assign(n, 1.0);
    for (int i = 1; i < n; ++i) u.q[i] = std::exp(-0.5 * u.delta * u.delta * (2.0 * i - 1.0));
  }
}

bool FuzzySystem::InputMemberships(int j, double x, bool scalable, double* mu, bool force_rescale) const {
  const Partition& p = inputs_[j];
  const int n = p.size();
  const MembershipFunction* sets = p.sets.data();
  if (gaussian_input_[j] && kUseVectorExp) {
    const int np = Padded(n);
    const int o = set_offsets_[j];
    const double* b = gaussian_center_.data() + o;
    const double* ic = gaussian_inv_width_.data() + o;
    const double* lh = gaussian_log_height_.data() + o;
    for (int t = 0; t < np; ++t) {
      const double z = (x - b[t]) * ic[t];
      mu[t] = lh[t] - 0.5 * z * z;
    }
    double largest = mu[0];
    for (int t = 1; t < n; ++t) largest = std::max(largest, mu[t]);
    const bool rescale = scalable && (largest < -kTinyHalfSquare || (force_rescale && largest < 0.0));
    if (rescale) {
      for (int t = 0; t < np; ++t) mu[t] -= largest;  // exact rescaling for the product t-norm
    }
    ExpNonPositive(mu, mu, np);
    return rescale;
  }
  if (!scalable) {
    for (int i = 0; i < n; ++i) {
      mu[i] = sets[i].Value(x);
    }
    return false;  // plain values: min / bounded difference are not scale invariant
  }
  const UniformGaussianCache& u = uniform_[j];
  int k = 0;
  double s = 0.0;
  if (u.enabled) {
    k = std::clamp(
        static_cast<int>(std::lround(std::clamp((x - u.b0) * u.inv_spacing, -1.0, n + 1.0))), 0, n - 1);
    s = (x - u.b0) * u.inv_c - k * u.delta;
  }
  if (u.enabled && std::abs(s * u.delta) < kMaxRecurrenceExponent) {
    // Relative to the nearest centre k: mu_{k+m} / mu_{k+m-1} = exp(s delta) q_m with s = z - k delta,
    // and downwards with exp(-s delta). mu_k itself is scaled to 1 (exact for the product t-norm).
    const double* q = u.q.data();
    mu[k] = 1.0;
    if (k < n - 1) {
      const double r = std::exp(s * u.delta);
      double v = 1.0;
      for (int m = 1; m < n - k; ++m) {
        v *= r * q[m];
        mu[k + m] = v;
      }
    }
    if (k > 0) {
      const double r = std::exp(-s * u.delta);
      double v = 1.0;
      for (int m = 1; m <= k; ++m) {
        v *= r * q[m];
        mu[k - m] = v;
      }
    }
    if (!u.unit_height) {
      for (int i = 0; i < n; ++i) mu[i] *= sets[i].height;
    }
    return 0.5 * s * s > kTinyHalfSquare;
  }
  if (sets[0].shape == MembershipShape::kGaussian) {
    // Non-uniform Gaussian sets (all one shape is not required: triangles handled below per set).
    bool all_gaussian = true;
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (sets[i].shape != MembershipShape::kGaussian) {
        all_gaussian = false;
        break;
      }
      const double z = (x - sets[i].center) / sets[i].width;
      mu[i] = 0.5 * z * z;
      smallest = std::min(smallest, mu[i]);
    }
    if (all_gaussian) {
      for (int i = 0; i < n; ++i) mu[i] = sets[i].height * std::exp(smallest - mu[i]);
      return smallest > kTinyHalfSquare;
    }
  }
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    mu[i] = sets[i].Value(x);
    largest = std::max(largest, mu[i]);
  }
  const bool rescale = largest > 0.0 && (largest < kTinyMembership || (force_rescale && largest < 1.0));
  if (rescale) {
    const double inv = 1.0 / largest;
    for (int i = 0; i < n; ++i) mu[i] *= inv;
  }
  return largest < kTinyMembership || rescale;
}

int FuzzySystem::FallbackRule(const double* x_clamped) const {
  int rule = 0;
  for (int j = 0; j < num_inputs(); ++j) {
    const Partition& p = inputs_[j];
    const double x = x_clamped[j];
    int best = 0;
    double best_log = -std::numeric_limits<double>::infinity();
    double best_distance = std::numeric_limits<double>::infinity();
    for (int i = 0; i < p.size(); ++i) {
      const MembershipFunction& s = p.sets[i];
      double log_mu;
      double distance = 0.0;
      if (s.shape == MembershipShape::kGaussian) {
        const double z = (x - s.center) / s.width;
        log_mu = std::log(s.height) - 0.5 * z * z;
      } else {
        const double v = s.Value(x);
        log_mu = v > 0.0 ? std::log(v) : -std::numeric_limits<double>::infinity();
        distance = x < s.center ? (s.center - x) / s.width : (x - s.center) / s.width_right;
      }
      if (log_mu > best_log || (log_mu == best_log && distance < best_distance)) {
        best = i;
        best_log = log_mu;
        best_distance = distance;
      }
    }
    rule += best * strides_[j];
  }
  return rule;
}

double FuzzySystem::GaussianProductMemberships(const double* xc, double* mu, std::int64_t* rescaled) const {
  // Every input's exponents in base 2 (MembershipExponent2) and one vectorised 2^t per kLanes sets, for
  // kGroup blocks of kLanes sets at a time whatever input they belong to (Exp2N8). Inputs whose memberships
  // underflow are redone rescaled (exact for the product t-norm). (A per-input recurrence from the nearest
  // centre, one exp per input, measured slower than this on the chapter's model: its dependency chain is
  // longer.)
  constexpr int kGroup = 4;
  const int m = num_inputs();
  const int num_blocks = set_offsets_[m] / kLanes;
  const double* b = gaussian_center_.data();
  const double* s2 = gaussian_inv_width2_.data();
  const double* lh2 = gaussian_log2_height_.data();
  int j = 0;  // input of the block being gathered
  for (int start = 0; start < num_blocks; start += kGroup) {
    const int count = std::min(kGroup, num_blocks - start);
    VecD e[kGroup];
    for (int c = 0; c < kGroup; ++c) {
      const int o = (start + std::min(c, count - 1)) * kLanes;  // a short group repeats its last block
      while (set_offsets_[j + 1] <= o) ++j;
      e[c] = MembershipExponent2(Broadcast(xc[j]), LoadV(b + o), LoadV(s2 + o), LoadV(lh2 + o));
    }
    internal::Exp2N8<VecD, VecU, kGroup>(e);
    for (int c = 0; c < count; ++c) StoreV(mu + (start + c) * kLanes, e[c]);
  }
  double den = 1.0;
  std::int64_t count = 0;
  for (j = 0; j < m; ++j) {
    const int o = set_offsets_[j];
    double sum = InputSum(mu + o, inputs_[j].size());
    if (sum < kTinyMembership) {
      count += InputMemberships(j, xc[j], true, mu + o);
      sum = 0.0;
      for (int i = 0; i < inputs_[j].size(); ++i) sum += mu[o + i];
    }
    den *= sum;
  }
  if (den < kMinNormal) {
    count = 0;
    den = RescaleEveryInput(xc, mu, &count);
  }
  *rescaled += count;
  return den;
}

double FuzzySystem::RescaleEveryInput(const double* xc, double* mu, std::int64_t* rescaled) const {
  double den = 1.0;
  for (int j = 0; j < num_inputs(); ++j) {
    double* mu_j = mu + set_offsets_[j];
    *rescaled += InputMemberships(j, xc[j], true, mu_j, /*force_rescale=*/true);
    double sum = 0.0;
    for (int i = 0; i < inputs_[j].size(); ++i) sum += mu_j[i];
    den *= sum;
  }
  return den;
}

double FuzzySystem::ProductNumerator(const double* mu, double* work) const {
  if (kronecker_ != nullptr) {
#if defined(__AVX512F__)
    if (kronecker_->registers)
      return DispatchShape<NumeratorKernel>(
          kronecker_->group, kronecker_->blocks, *kronecker_, mu, PaddedConclusions());
#endif
    return KroneckerNumerator(*kronecker_, mu, conclusions_.data(), work);
  }
  // Contract the leading axis first. Level j turns a (n_j x stride_j) row-major matrix into a vector of
  // stride_j values.
  const int m = num_inputs();
  const double* src = conclusions_.data();
  double* bufs[2] = {work, work + contraction_size_ / 2};
  int which = 0;
  for (int j = 0; j < m; ++j) {
    const int n = inputs_[j].size();
    const double* mu_j = mu + set_offsets_[j];
    if (j == m - 1) return Dot(mu_j, src, n);
    double* dst = bufs[which];
    ContractLeadingAxis(mu_j, n, src, strides_[j], dst, /*may_overread=*/j > 0);
    src = dst;
    which ^= 1;
  }
  return 0.0;
}

double FuzzySystem::EvaluateKernel(const double* x_in, double* mu, double* work,
                                   EvaluationStats* stats) const {
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(strides_[0]) * inputs_[0].size());
  if (kronecker_ != nullptr && kronecker_->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    bool general = false;
    const double y = EvaluateKronecker(*kronecker_, x_in, PaddedConclusions(), mu, stats, &general);
    if (!general) return y;
  }
  return EvaluateGeneral(x_in, mu, work, stats);
}

double FuzzySystem::EvaluateGeneral(const double* x_in, double* mu, double* work,
                                    EvaluationStats* stats) const {
  conclusions();  // up to date (the register kernels read the padded rows only)
  const int m = num_inputs();
  const bool product = t_norm_ == TNorm::kProduct;
  double xc[kMaxInputs];
  std::int64_t clamped = 0;
  std::int64_t rescaled = 0;
  double den = 1.0;
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    const double v = std::clamp(x_in[j], p.lo, p.hi);
    clamped += v != x_in[j];
    xc[j] = v;
    if (product && all_gaussian_) continue;  // fast path below
    double* mu_j = mu + set_offsets_[j];
    rescaled += InputMemberships(j, v, product, mu_j);
    if (product) {
      double sum = 0.0;
      for (int i = 0; i < p.size(); ++i) sum += mu_j[i];
      den *= sum;
    }
  }
  double y;
  bool empty = false;
  if (product && all_gaussian_) {
    den = GaussianProductMemberships(xc, mu, &rescaled);
  } else if (product && den < kMinNormal) {
    rescaled = 0;
    den = RescaleEveryInput(xc, mu, &rescaled);
  }
  if (product) {
    const double num = ProductNumerator(mu, work);
    if (den > 0.0 && std::isfinite(den)) {
      y = num / den;
    } else {
      empty = true;
    }
  } else {
    double num = 0.0;
    den = 0.0;
    int sizes[kMaxInputs];
    for (int j = 0; j < m; ++j) sizes[j] = inputs_[j].size();
    WalkGrid(t_norm_,
             mu,
             set_offsets_.data(),
             sizes,
             strides_.data(),
             m,
             0,
             1.0,
             0,
             conclusions_.data(),
             &num,
             &den);
    if (den > 0.0) {
      y = num / den;
    } else {
      empty = true;
    }
  }
  if (empty) y = conclusions_[FallbackRule(xc)];
  if (stats != nullptr) {
    ++stats->evaluations;
    stats->clamped_inputs += clamped;
    stats->rescaled_inputs += rescaled;
    stats->empty_firing += empty;
  }
  return y;
}

double FuzzySystem::Evaluate(std::span<const double> x, EvaluationStats* stats) const {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(strides_[0]) * inputs_[0].size());
  if (kronecker_ != nullptr && kronecker_->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    bool general = false;
    const double y = EvaluateKronecker(*kronecker_, x.data(), PaddedConclusions(), nullptr, stats, &general);
    if (!general) return y;
    Scratch& s = ThreadScratch(set_offsets_.back(), contraction_size_);
    return EvaluateGeneral(x.data(), s.mu.data(), s.work.data(), stats);
  }
  Scratch& s = ThreadScratch(set_offsets_.back(), contraction_size_);
  return EvaluateKernel(x.data(), s.mu.data(), s.work.data(), stats);
}

void FuzzySystem::EvaluateBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                                EvaluationStats* stats) const {
  conclusions();  // up to date
  NF_DEMAND(x.cols() == num_inputs());
  NF_DEMAND(y.size() == x.rows());
  const int m = num_inputs();
  const int num_sets = set_offsets_.back();
  constexpr int kBlock = 16;  // points per block, two vectors of kLanes points
  const bool fast = t_norm_ == TNorm::kProduct && all_gaussian_;
  Scratch& s = ThreadScratch(fast ? kBlock * num_sets + num_sets : num_sets, contraction_size_);
  if (!fast) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) {
      y[r] = EvaluateKernel(x.data() + r * x.outerStride(), s.mu.data(), s.work.data(), stats);
    }
    return;
  }
  // Same values as EvaluateKernel, bit for bit, in two phases per block:
  //  1. memberships with one point per lane (kLanes points per vector operation, set after set, with
  //     the same arithmetic per lane as GaussianProductMemberships), stored point-interleaved in the
  //     flat layout: set i of input j of point p at mu[(set_offsets_[j] + i) * kBlock + p], padding
  //     rows 0; per-input sums in the same order as there;
  //  2. the contractions, kLanes points at a time, one point per lane (NumeratorLanes), unless the
  //     rules are so many that its buffers (2 x rules / n_1 vectors) would not fit in kMaxLaneWork:
  //     then one point at a time (ProductNumerator).
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(strides_[0]) * inputs_[0].size());
  const bool lanes = 2 * static_cast<std::int64_t>(strides_[0]) <= kMaxLaneWork;
  thread_local std::vector<VecD, internal::CacheAlignedAllocator<VecD>> lane_buffer;
  if (lanes && lane_buffer.size() < 2 * static_cast<std::size_t>(strides_[0])) {
    lane_buffer.resize(2 * strides_[0]);
  }
  VecD* lane_work = lane_buffer.data();
  int sizes[kMaxInputs];
  for (int j = 0; j < m; ++j) sizes[j] = inputs_[j].size();
  // The k-th set of the model (input after input): its input and its row (flat index).
  int num_rows = 0;
  for (int j = 0; j < m; ++j) num_rows += sizes[j];
  thread_local std::vector<int> row_map;
  row_map.resize(2 * static_cast<std::size_t>(num_rows));
  int* row_input = row_map.data();
  int* row_set = row_input + num_rows;
  for (int j = 0, k = 0; j < m; ++j) {
    for (int i = 0; i < sizes[j]; ++i, ++k) {
      row_input[k] = j;
      row_set[k] = set_offsets_[j] + i;
    }
  }
  double* mu = s.mu.data();
  for (int j = 0; j < m; ++j) {  // padding rows: exactly 0, as in the flat layout
    std::fill(mu + (set_offsets_[j] + sizes[j]) * kBlock, mu + set_offsets_[j + 1] * kBlock, 0.0);
  }
  double* single_mu = mu + kBlock * num_sets;  // one point's memberships (rescaled inputs, leftovers)
  const double* b = gaussian_center_.data();
  const double* s2 = gaussian_inv_width2_.data();
  const double* lh2 = gaussian_log2_height_.data();
  EvaluationStats local;
  alignas(64) double den[kBlock];
  alignas(64) double xcs[kMaxInputs][kBlock];  // clamped inputs, input by input
  double xc[kMaxInputs];                       // one point's, for the rare paths
  auto point_inputs = [&](int p) {
    for (int j = 0; j < m; ++j) xc[j] = xcs[j][p];
    return xc;
  };
  const VecI lane_index = {0, 1, 2, 3, 4, 5, 6, 7};
  VecI clamped_lanes = {};
  for (Eigen::Index start = 0; start < x.rows(); start += kBlock) {
    const int count = static_cast<int>(std::min<Eigen::Index>(kBlock, x.rows() - start));
    // The block's inputs input by input; lanes past count repeat the last point (computed, unused).
    const double* first = x.data() + start * x.outerStride();
#if defined(__AVX512F__)
    alignas(64) std::int64_t offsets[kBlock];  // of each lane's point from the block's first
    for (int p = 0; p < kBlock; ++p) offsets[p] = std::min(p, count - 1) * x.outerStride();
    for (int h = 0; h < kBlock; h += kLanes) {
      const __m512i index = _mm512_load_si512(offsets + h);
      for (int j = 0; j < m; ++j) _mm512_store_pd(xcs[j] + h, _mm512_i64gather_pd(index, first + j, 8));
    }
#else
    for (int p = 0; p < kBlock; ++p) {
      const double* row = first + std::min(p, count - 1) * x.outerStride();
      for (int j = 0; j < m; ++j) xcs[j][p] = row[j];
    }
#endif
    for (int g = 0; g < count; g += kLanes) {
      // Clamped inputs, one point per lane.
      VecD xv[kMaxInputs];
      for (int j = 0; j < m; ++j) {
        const VecD raw = LoadV(xcs[j] + g);
        const VecD lo = Broadcast(inputs_[j].lo), hi = Broadcast(inputs_[j].hi);
        xv[j] = Select(raw < lo, lo, Select(hi < raw, hi, raw));     // std::clamp, lane by lane
        clamped_lanes -= (xv[j] != raw) & (lane_index + g < count);  // -1 where clamped
        StoreV(xcs[j] + g, xv[j]);
      }
      // Every set's exponent, then 2^t, kLanes rows at a time (the last group only as many as there are).
      auto exp_rows = [&](int k0, auto count_tag) {
        constexpr int kCount = decltype(count_tag)::value;
        VecD e[kCount];
#pragma GCC unroll 8
        for (int c = 0; c < kCount; ++c) {
          const int o = row_set[k0 + c];
          e[c] = MembershipExponent2(
              xv[row_input[k0 + c]], Broadcast(b[o]), Broadcast(s2[o]), Broadcast(lh2[o]));
        }
        internal::Exp2N8<VecD, VecU, kCount>(e);
#pragma GCC unroll 8
        for (int c = 0; c < kCount; ++c) StoreV(mu + row_set[k0 + c] * kBlock + g, e[c]);
      };
      int k0 = 0;
      for (; k0 + kLanes <= num_rows; k0 += kLanes) exp_rows(k0, std::integral_constant<int, kLanes>{});
      for (; k0 < num_rows; ++k0) exp_rows(k0, std::integral_constant<int, 1>{});
      VecD block_den = Broadcast(1.0);
      VecI tiny = {};
      for (int j = 0; j < m; ++j) {
        const int o = set_offsets_[j], n = set_offsets_[j + 1] - o;
        // GaussianProductMemberships' order: lane t of the set vectors summed over blocks, then the
        // lanes pairwise (HorizontalSum); padding sets are exactly 0, here as there.
        VecD lane[kLanes];
#pragma GCC unroll 8
        for (int t = 0; t < kLanes; ++t) lane[t] = LoadV(mu + (o + t) * kBlock + g);
        for (int base = kLanes; base < n; base += kLanes) {
#pragma GCC unroll 8
          for (int t = 0; t < kLanes; ++t) lane[t] += LoadV(mu + (o + base + t) * kBlock + g);
        }
        const VecD sum = PairwiseSum8(lane);
        tiny |= sum < Broadcast(kTinyMembership);
        block_den *= sum;
      }
      tiny |= block_den < Broadcast(kMinNormal);
      StoreV(den + g, block_den);
      if (!AnyLane(tiny)) continue;
      alignas(64) std::int64_t tiny_lanes[kLanes];
      std::memcpy(tiny_lanes, &tiny, sizeof(tiny));
      for (int t = 0; t < kLanes; ++t) {
        const int p = g + t;
        if (tiny_lanes[t] == 0 || p >= count) continue;
        // Some input underflowed: this point as the single-point path does it (rescaled), copied in.
        den[p] = GaussianProductMemberships(point_inputs(p), single_mu, &local.rescaled_inputs);
        for (int j = 0; j < m; ++j) {
          for (int i = 0; i < sizes[j]; ++i)
            mu[(set_offsets_[j] + i) * kBlock + p] = single_mu[set_offsets_[j] + i];
        }
      }
    }
    alignas(64) double num[kBlock];
    if (lanes) {
      for (int g = 0; g < count; g += kLanes) {
        VecD v;
        if (kronecker_ != nullptr &&
            KroneckerNumeratorLanesFor<kBlock>(*kronecker_, conclusions_.data(), mu + g, &v)) {
          StoreV(num + g, v);
          continue;
        }
        StoreV(num + g,
               NumeratorLanes<kBlock>(m,
                                      sizes,
                                      strides_.data(),
                                      set_offsets_.data(),
                                      conclusions_.data(),
                                      mu + g,
                                      kronecker_ != nullptr,
                                      lane_work));
      }
    } else {
      for (int p = 0; p < count; ++p) {
        for (int j = 0; j < m; ++j) {
          for (int i = 0; i < sizes[j]; ++i)
            single_mu[set_offsets_[j] + i] = mu[(set_offsets_[j] + i) * kBlock + p];
        }
        num[p] = ProductNumerator(single_mu, s.work.data());
      }
    }
    int done = 0;  // whole vectors of points whose denominators are all positive and finite
    for (; done + kLanes <= count; done += kLanes) {
      const VecD d = LoadV(den + done);
      if (AnyLane(!((d > Broadcast(0.0)) & (d <= Broadcast(std::numeric_limits<double>::max()))))) break;
      StoreV(y.data() + start + done, LoadV(num + done) / d);
    }
    for (int p = done; p < count; ++p) {
      if (den[p] > 0.0 && std::isfinite(den[p])) {
        y[start + p] = num[p] / den[p];
      } else {
        y[start + p] = conclusions_[FallbackRule(point_inputs(p))];
        ++local.empty_firing;
      }
    }
  }
  for (int t = 0; t < kLanes; ++t) local.clamped_inputs += clamped_lanes[t];
  local.evaluations = x.rows();
  if (stats != nullptr) stats->Merge(local);
}

double FuzzySystem::FiringStrengths(std::span<const double> x, Eigen::VectorXd* d) const {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  Scratch& s = ThreadScratch(set_offsets_.back(), contraction_size_);
  std::vector<int> sizes(m);
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    InputMemberships(j, std::clamp(x[j], p.lo, p.hi), false, s.mu.data() + set_offsets_[j]);
    sizes[j] = p.size();
  }
  d->resize(conclusions_.size());
  ExpandGrid(t_norm_, s.mu.data(), set_offsets_.data(), sizes.data(), m, d->data());
  return d->sum();
}

double FuzzySystem::NormalizedBasis(std::span<const double> x, Eigen::VectorXd* phi,
                                    EvaluationStats* stats) const {
  conclusions();  // up to date
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  Scratch& s = ThreadScratch(set_offsets_.back(), contraction_size_);
  if (static_cast<int>(s.index.size()) < m) s.index.resize(m);
  if (static_cast<int>(s.aux.size()) < m) s.aux.resize(m);
  int* sizes = s.index.data();
  double* xc = s.aux.data();
  const bool product = t_norm_ == TNorm::kProduct;
  std::int64_t clamped = 0;
  std::int64_t rescaled = 0;
  double den = 1.0;
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    xc[j] = std::clamp(x[j], p.lo, p.hi);
    clamped += xc[j] != x[j];
    double* mu_j = s.mu.data() + set_offsets_[j];
    rescaled += InputMemberships(j, xc[j], product, mu_j);
    sizes[j] = p.size();
    if (product) {
      double sum = 0.0;
      for (int i = 0; i < p.size(); ++i) sum += mu_j[i];
      den *= sum;
    }
  }
  if (product && den < kMinNormal) {
    rescaled = 0;
    den = RescaleEveryInput(xc, s.mu.data(), &rescaled);
  }
  if (phi->size() != conclusions_.size()) phi->resize(conclusions_.size());
  ExpandGrid(t_norm_, s.mu.data(), set_offsets_.data(), sizes, m, phi->data());
  if (!product) den = phi->sum();
  bool empty = false;
  if (den > 0.0 && std::isfinite(den)) {
    *phi *= 1.0 / den;
  } else {
    empty = true;
    phi->setZero();
    (*phi)[FallbackRule(xc)] = 1.0;
  }
  if (stats != nullptr) {
    ++stats->evaluations;
    stats->clamped_inputs += clamped;
    stats->rescaled_inputs += rescaled;
    stats->empty_firing += empty;
  }
  return phi->dot(conclusions_);
}

double FuzzySystem::EvaluateWithGradient(std::span<const double> x, ModelGradient* gradient,
                                         EvaluationStats* stats) const {
  conclusions();  // up to date
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  const int num_sets = set_offsets_.back();
  const bool product = t_norm_ == TNorm::kProduct;
  std::vector<double> xc(m);
  std::vector<MembershipDerivatives> md(num_sets);
  std::vector<double> mu(num_sets);
  std::int64_t clamped = 0;
  std::int64_t rescaled = 0;
  double sums = 1.0;  // product of the inputs' membership sums (product t-norm)
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    xc[j] = std::clamp(x[j], p.lo, p.hi);
    clamped += xc[j] != x[j];
    double* mu_j = mu.data() + set_offsets_[j];
    rescaled += InputMemberships(j, xc[j], product, mu_j);
    double sum = 0.0;
    for (int i = 0; i < p.size(); ++i) sum += mu_j[i];
    sums *= sum;
  }
  // Where that product would be subnormal, every input is rescaled (as in Evaluate).
  if (product && sums < kMinNormal) {
    rescaled = 0;
    RescaleEveryInput(xc.data(), mu.data(), &rescaled);
  }
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    const double* mu_j = mu.data() + set_offsets_[j];
    for (int i = 0; i < p.size(); ++i) {
      const MembershipFunction& f = p.sets[i];
      MembershipDerivatives& d = md[set_offsets_[j] + i];
      if (f.shape == MembershipShape::kGaussian) {
        // Every derivative is proportional to the (possibly rescaled) value.
        const double u = xc[j] - f.center;
        const double c2 = f.width * f.width;
        d.value = mu_j[i];
        d.d_height = mu_j[i] / f.height;
        d.d_center = mu_j[i] * u / c2;
        d.d_width = mu_j[i] * u * u / (c2 * f.width);
      } else {
        d = f.ValueAndDerivatives(xc[j]);
        if (d.value > 0.0 && mu_j[i] != d.value) {  // rescaled triangle memberships (tiny support values)
          const double scale = mu_j[i] / d.value;
          d.d_height *= scale;
          d.d_center *= scale;
          d.d_width *= scale;
          d.d_width_right *= scale;
        }
        d.value = mu_j[i];
      }
    }
  }
  const int num_rules_local = static_cast<int>(conclusions_.size());
  gradient->d_conclusions.resize(num_rules_local);
  Eigen::VectorXd& phi = gradient->d_conclusions;
  std::vector<int> sizes(m);
  for (int j = 0; j < m; ++j) sizes[j] = inputs_[j].size();
  ExpandGrid(t_norm_, mu.data(), set_offsets_.data(), sizes.data(), m, phi.data());
  const double den = phi.sum();
  gradient->d_centers.resize(m);
  gradient->d_widths.resize(m);
  gradient->d_widths_right.resize(m);
  gradient->d_heights.resize(m);
  for (int j = 0; j < m; ++j) {
    gradient->d_centers[j] = Eigen::VectorXd::Zero(sizes[j]);
    gradient->d_widths[j] = Eigen::VectorXd::Zero(sizes[j]);
    gradient->d_widths_right[j] = Eigen::VectorXd::Zero(sizes[j]);
    gradient->d_heights[j] = Eigen::VectorXd::Zero(sizes[j]);
  }
  const bool empty = !(den > 0.0 && std::isfinite(den));
  double y;
  if (empty) {
    const int l = FallbackRule(xc.data());
    phi.setZero();
    phi[l] = 1.0;
    y = conclusions_[l];
  } else {
    y = phi.dot(conclusions_) / den;
    // G[j][i] = sum over rules using set i of input j of (d d_l / d mu_ji) (omega_l - Y).
    std::vector<double> g(num_sets, 0.0);
    std::vector<int> idx(m, 0);
    if (product) {
      // Separable: with E = omega - Y as an n_0 x ... x n_{m-1} tensor, F_0 = E and F_{j+1} = sum_i
      // mu_j[i] F_j[i, :], G_j[i] = F_j[i, :] . T_{j+1}, where T_{j+1} is the Kronecker product of the
      // memberships of inputs j+1 .. m-1 (T_m = [1]). About 2 x num_rules multiply-adds in all.
      std::vector<std::vector<double>> tails(m + 1);
      tails[m] = {1.0};
      for (int j = m - 1; j >= 1; --j) {
        const double* mu_j = mu.data() + set_offsets_[j];
        const std::vector<double>& next = tails[j + 1];
        tails[j].resize(static_cast<std::size_t>(sizes[j]) * next.size());
        for (int i = 0; i < sizes[j]; ++i) {
          for (std::size_t t = 0; t < next.size(); ++t) tails[j][i * next.size() + t] = mu_j[i] * next[t];
        }
      }
      std::vector<double> f(conclusions_.data(), conclusions_.data() + num_rules_local), f_next;
      for (double& v : f) v -= y;
      for (int j = 0; j < m; ++j) {
        const int r = strides_[j];
        const double* mu_j = mu.data() + set_offsets_[j];
        for (int i = 0; i < sizes[j]; ++i)
          g[set_offsets_[j] + i] = Dot(f.data() + i * r, tails[j + 1].data(), r);
        if (j == m - 1) break;
        f_next.assign(r, 0.0);
        for (int i = 0; i < sizes[j]; ++i) {
          const double* row = f.data() + static_cast<std::ptrdiff_t>(i) * r;
          for (int t = 0; t < r; ++t) f_next[t] += mu_j[i] * row[t];
        }
        f.swap(f_next);
      }
    }
    for (int l = 0; l < num_rules_local && !product; ++l) {  // min / bounded difference: rule by rule
      const double e = conclusions_[l] - y;
      if (t_norm_ == TNorm::kMinimum) {
        int arg = 0;
        for (int j = 1; j < m; ++j) {
          if (mu[set_offsets_[j] + idx[j]] < mu[set_offsets_[arg] + idx[arg]]) arg = j;
        }
        if (mu[set_offsets_[arg] + idx[arg]] > 0.0) g[set_offsets_[arg] + idx[arg]] += e;
      } else {
        double sum = 0.0;
        for (int j = 0; j < m; ++j) sum += mu[set_offsets_[j] + idx[j]];
        if (sum - (m - 1) > 0.0) {
          for (int j = 0; j < m; ++j) g[set_offsets_[j] + idx[j]] += e;
        }
      }
      for (int j = m - 1; j >= 0; --j) {  // odometer, last input fastest
        if (++idx[j] < sizes[j]) break;
        idx[j] = 0;
      }
    }
    const double inv_den = 1.0 / den;
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < sizes[j]; ++i) {
        const double gi = g[set_offsets_[j] + i] * inv_den;
        const MembershipDerivatives& d = md[set_offsets_[j] + i];
        gradient->d_centers[j][i] = gi * d.d_center;
        gradient->d_widths[j][i] = gi * d.d_width;
        gradient->d_widths_right[j][i] = gi * d.d_width_right;
        gradient->d_heights[j][i] = gi * d.d_height;
      }
    }
    phi *= inv_den;
  }
  if (stats != nullptr) {
    ++stats->evaluations;
    stats->clamped_inputs += clamped;
    stats->rescaled_inputs += rescaled;
    stats->empty_firing += empty;
  }
  return y;
}

double FuzzySystem::OnlineGradientStep(std::span<const double> x, double target, double alpha,
                                       EvaluationStats* stats) {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  Scratch& s = ThreadScratch(set_offsets_.back(), contraction_size_);
  EvaluationStats local;
  const double y = EvaluateKernel(x.data(), s.mu.data(), s.work.data(), &local);
  if (stats != nullptr) stats->Merge(local);
  const double step = alpha * (target - y);
  if (!std::isfinite(step)) return y;
  if (t_norm_ != TNorm::kProduct || local.empty_firing > 0) {
    thread_local Eigen::VectorXd phi;
    NormalizedBasis(x, &phi);  // (brings conclusions_ up to date)
    conclusions_.noalias() += step * phi;
    MarkPaddedBehind();
    return y;
  }
  // EvaluateKernel left the (possibly rescaled) memberships of every input in s.mu. phi = d / sum d is the
  // Kronecker product of the normalised memberships nu_j (NormalizeMemberships), each at most 1, so that
  // no factor overflows however small sum d is (step / sum d would). tail = nu_1 (x) ... (x) nu_{m-1}
  // (last fastest), built forward, alternating between the two halves of s.work.
  if (static_cast<int>(s.aux.size()) < set_offsets_.back()) s.aux.resize(set_offsets_.back());
  double* nu = s.aux.data();
  for (int j = 0; j < m; ++j)
    NormalizeMemberships(s.mu.data() + set_offsets_[j], inputs_[j].size(), nu + set_offsets_[j]);
#if defined(__AVX512F__)
  if (kronecker_ != nullptr &&
      kronecker_->registers) {  // the same products and multiply-adds, P in registers
    DispatchShape<UpdateKernel>(
        kronecker_->group, kronecker_->blocks, *kronecker_, nu, step, PaddedConclusions());
    copies_.set_behind(internal::CopyState::kFirst);  // conclusions() copies the rows back when asked
    return y;
  }
#endif
  double* halves[2] = {s.work.data(), s.work.data() + contraction_size_ / 2};
  double* tail = halves[0];
  tail[0] = 1.0;
  int size = 1;
  for (int j = 1; j < m; ++j) {
    const double* nu_j = nu + set_offsets_[j];
    const int n = inputs_[j].size();
    double* next = tail == halves[0] ? halves[1] : halves[0];
    if (n <= kLanes) {
      // One whole vector per a (the padding lanes of nu_j are 0): each store's lanes past n are
      // overwritten by the next one, the last one's land in the buffer's spare room.
      const VecD nu_v = LoadV(nu_j);
      for (int a = 0; a < size; ++a) StoreV(next + a * n, Broadcast(tail[a]) * nu_v);
    } else {
      for (int a = 0; a < size; ++a) {
        const double pa = tail[a];
        double* out = next + a * n;
        for (int b = 0; b < n; ++b) out[b] = pa * nu_j[b];
      }
    }
    tail = next;
    size *= n;
  }
  double* w = conclusions_.data();
  const int full = size / kLanes * kLanes;
  for (int i = 0; i < inputs_[0].size(); ++i) {
    const double f = step * nu[i];
    const VecD fv = Broadcast(f);
    double* block = w + static_cast<std::ptrdiff_t>(i) * size;
    int t = 0;
    for (; t < full; t += kLanes) StoreV(block + t, LoadV(block + t) + fv * LoadV(tail + t));
    for (; t < size; ++t) block[t] += f * tail[t];
  }
  return y;
}

double FuzzySystem::OnlineGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha,
                                        EvaluationStats* stats) {
  NF_DEMAND(x.cols() == num_inputs());
  NF_DEMAND(targets.size() == x.rows());
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(strides_[0]) * inputs_[0].size());
  EvaluationStats local;
  double sse = 0.0;
#if defined(__AVX512F__)
  if (kronecker_ != nullptr && kronecker_->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    // The steps run on the padded rows alone (as OnlineGradientStep's); conclusions_ is brought up to
    // date when asked (conclusions()).
    const KroneckerModel& km = *kronecker_;
    double* w_padded = PaddedConclusions();
    copies_.set_behind(internal::CopyState::kFirst);
    alignas(64) double mu[4 * kLanes], nu[4 * kLanes];
    // A sample the register kernel leaves to the general path: one OnlineGradientStep on the model itself,
    // after which the padded rows are brought up to date (if it changed conclusions_) and lead again.
    auto general_step = [&](std::ptrdiff_t k) {
      const double y = OnlineGradientStep(
          std::span<const double>(x.data() + k * x.outerStride(), 3), targets[k], alpha, &local);
      PaddedConclusions();
      copies_.set_behind(internal::CopyState::kFirst);
      return (targets[k] - y) * (targets[k] - y);
    };
    sse = DispatchShape<EpochKernel>(km.group,
                                     km.blocks,
                                     km,
                                     x.data(),
                                     static_cast<std::ptrdiff_t>(x.outerStride()),
                                     targets.data(),
                                     static_cast<std::ptrdiff_t>(x.rows()),
                                     alpha,
                                     w_padded,
                                     mu,
                                     nu,
                                     &local,
                                     general_step);
    if (stats != nullptr) stats->Merge(local);
    return sse;
  }
#endif
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y = OnlineGradientStep(
        std::span<const double>(x.data() + k * x.outerStride(), x.cols()), targets[k], alpha, &local);
    sse += (targets[k] - y) * (targets[k] - y);
  }
  if (stats != nullptr) stats->Merge(local);
  return sse;
}

double FuzzySystem::EvaluateNaive(std::span<const double> x) const {
  conclusions();  // up to date
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  std::vector<double> xc(m);
  for (int j = 0; j < m; ++j) xc[j] = std::clamp(x[j], inputs_[j].lo, inputs_[j].hi);
  double num = 0.0;
  double den = 0.0;
  for (int l = 0; l < num_rules(); ++l) {
    double d = 0.0;
    for (int j = 0; j < m; ++j) {
      const double v = inputs_[j].sets[RuleSetIndex(l, j)].Value(xc[j]);
      d = j == 0 ? v : ApplyTNorm(t_norm_, d, v);
    }
    num += d * conclusions_[l];
    den += d;
  }
  if (den > 0.0) return num / den;
  return conclusions_[FallbackRule(xc.data())];
}

bool FuzzySystem::operator==(const FuzzySystem& other) const {
  conclusions();  // both up to date
  other.conclusions();
  if (output_name_ != other.output_name_ || t_norm_ != other.t_norm_ ||
      inputs_.size() != other.inputs_.size() || conclusions_.size() != other.conclusions_.size()) {
    return false;
  }
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    const Partition& a = inputs_[j];
    const Partition& b = other.inputs_[j];
    if (a.name != b.name || !SameBits(a.lo, b.lo) || !SameBits(a.hi, b.hi) ||
        a.sets.size() != b.sets.size()) {
      return false;
    }
    for (std::size_t i = 0; i < a.sets.size(); ++i) {
      if (!SameBits(a.sets[i], b.sets[i])) return false;
    }
  }
  for (Eigen::Index l = 0; l < conclusions_.size(); ++l) {
    if (!SameBits(conclusions_[l], other.conclusions_[l])) return false;
  }
  return true;
}

}  // namespace nf
