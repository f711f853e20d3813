// The Kronecker tail of three-input product models: the numerator of eq. (5) as the contraction over the
// first input, dotted with the Kronecker product of the other two inputs' memberships; and, on AVX-512
// targets, the register kernels that keep one whole evaluation in vector registers.
#ifndef NF_CORE_SRC_KERNELS_KRONECKER_H_
#define NF_CORE_SRC_KERNELS_KRONECKER_H_

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "evaluation_policy.h"
#include "kernels/contraction.h"
#include "kernels/lanes.h"
#include "kernels/membership_lanes.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/vector_exp.h"

namespace nf::internal {

// Most blocks (vectors of rules per set of the first input) the register kernels of the Kronecker tail
// (internal::KroneckerModel) unroll.
constexpr int kMaxKroneckerBlocks = 16;
// Most sets of the first input the register kernels unroll.
constexpr int kMaxKroneckerRows = 8;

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

// In memory, on any target; `work` has room for Padded(r) doubles.
inline double KroneckerNumerator(const KroneckerModel& km, const double* mu, const double* w, double* work) {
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
  auto block = [&](int j, VecD* u) __attribute__((always_inline)) {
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

struct FuzzySystemState;
// The KroneckerModel of a three-input model with at most kLanes sets of the last input (else null), from
// the model's partitions and the state RebuildCache has filled so far (strides, offsets, Gaussian
// parameters).
std::shared_ptr<const KroneckerModel> BuildKroneckerModel(const std::vector<Partition>& inputs,
                                                          const FuzzySystemState& state);

// The conclusions from the model's layout to the padded rows (to_padded) or back: the n_c rules of set b
// of b and set a of a at w[a r + b n_c] there, from lane (b % group) width of padded[(a blocks + b / group)
// kLanes] here (a masked vector each where there are padded rows: AVX-512 targets).
void CopyRows(const KroneckerModel& km, const double* from, double* to, bool to_padded);

}  // namespace nf::internal

#endif  // NF_CORE_SRC_KERNELS_KRONECKER_H_
