// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (avx512fintrin.h).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nf/core/fuzzy_system.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "nf/core/check.h"
#include "nf/core/vector_exp.h"

namespace nf {
namespace {

constexpr int kMaxRules = 1 << 26;
constexpr int kMaxInputs = 64;
// Plain memberships whose largest value is below this count as "underflowed" (EvaluationStats).
constexpr double kTinyMembership = 1e-300;
// 0.5 z^2 above which exp(-0.5 z^2) < kTinyMembership: -log(1e-300).
constexpr double kTinyHalfSquare = 690.77552789821368;
// The uniform-grid recurrence multiplies by exp(+-s delta); beyond this the factor could overflow (inf * 0 =
// NaN), so the per-set log-domain path is used instead.
constexpr double kMaxRecurrenceExponent = 600.0;

// Sets of one input are stored from a multiple of kLanes in flat membership arrays, so that whole
// vectors can be computed past the last set (the padding lanes are scratch).
constexpr int kLanes = 8;
constexpr bool kUseVectorExp = true;
inline int Padded(int n) { return (n + kLanes - 1) / kLanes * kLanes; }

// Memberships use exp on GCC/Clang vector extensions (kLanes doubles per operation, nf/core/vector_exp.h):
// GCC 12 does not if-convert the scalar form, and a scalar exp per set would cost most of an evaluation.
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
inline double HorizontalSum(VecD v) {
  return ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]));
}

// exp(in[t]) for in[t] <= 0; 0 below -708 (where exp is subnormal).
inline VecD ExpV(VecD in) {
  const VecI underflow = in < Broadcast(-708.0);
  const VecD r = internal::VectorExp<VecD, VecU>(underflow ? Broadcast(-708.0) : in);
  return underflow ? Broadcast(0.0) : r;
}

// ExpV of kCount vectors at once, stage by stage: the independent dependency chains are interleaved in
// the instruction stream, so that they overlap within the processor's (small) window of floating-point
// operations; one at a time they would run almost back to back. Same values as ExpV, lane by lane.
template <int kCount>
inline void ExpVN(VecD* v) {
  VecI underflow[kCount];
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) {
    underflow[c] = v[c] < Broadcast(-708.0);
    v[c] = underflow[c] ? Broadcast(-708.0) : v[c];
  }
  internal::VectorExpN<VecD, VecU, kCount>(v);
#pragma GCC unroll 8
  for (int c = 0; c < kCount; ++c) v[c] = underflow[c] ? Broadcast(0.0) : v[c];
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
      odd[t] = std::fma(a, row_a[t], odd[t]);
      even[t] = std::fma(b, row_b[t], even[t]);
    }
  }
  if (i < n) {
    const double a = mu[i];
    const double* row_a = src + i * r;
#pragma GCC unroll 32
    for (int t = 0; t < kWidth; ++t) odd[t] = std::fma(a, row_a[t], odd[t]);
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

// ContractBlockV<kBlocks> for kPoints points at once: point p contracts src[p] (one shared array if
// kSharedSrc: each loaded vector then serves every point) with mu[p] into dst[p]. The points' chains are
// independent and interleaved in the instruction stream, so that they overlap; every value is computed
// as by ContractBlockV (bit for bit).
template <int kPoints, int kBlocks, bool kSharedSrc>
inline void ContractBlockVP(const double* const* mu, int n, const double* const* src, std::ptrdiff_t r,
                            double* const* dst) {
  auto source = [&](int p) { return kSharedSrc ? src[0] : src[p]; };
  VecD even[kPoints][kBlocks], odd[kPoints][kBlocks];
#pragma GCC unroll 8
  for (int p = 0; p < kPoints; ++p) {
    const VecD a0 = Broadcast(mu[p][0]);
#pragma GCC unroll 8
    for (int b = 0; b < kBlocks; ++b) {
      even[p][b] = a0 * LoadV(source(p) + b * kLanes);
      odd[p][b] = VecD{};
    }
  }
  int i = 1;
  for (; i + 1 < n; i += 2) {
#pragma GCC unroll 8
    for (int p = 0; p < kPoints; ++p) {
      const VecD a = Broadcast(mu[p][i]), c = Broadcast(mu[p][i + 1]);
      const double* row_a = source(p) + i * r;
      const double* row_c = row_a + r;
#pragma GCC unroll 8
      for (int b = 0; b < kBlocks; ++b) {
        odd[p][b] += a * LoadV(row_a + b * kLanes);
        even[p][b] += c * LoadV(row_c + b * kLanes);
      }
    }
  }
  if (i < n) {
#pragma GCC unroll 8
    for (int p = 0; p < kPoints; ++p) {
      const VecD a = Broadcast(mu[p][i]);
      const double* row_a = source(p) + i * r;
#pragma GCC unroll 8
      for (int b = 0; b < kBlocks; ++b) odd[p][b] += a * LoadV(row_a + b * kLanes);
    }
  }
#pragma GCC unroll 8
  for (int p = 0; p < kPoints; ++p) {
#pragma GCC unroll 8
    for (int b = 0; b < kBlocks; ++b) StoreV(dst[p] + b * kLanes, even[p][b] + odd[p][b]);
  }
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

// ContractLeadingAxis for kPoints points (ContractBlockVP): every column computed as there (same values).
template <int kPoints, bool kSharedSrc>
inline void ContractLeadingAxisP(const double* const* mu, int n, const double* const* src, int r,
                                 double* const* dst, bool may_overread) {
  const int end = may_overread ? Padded(r) : r;
  if (end < kLanes) {
    for (int p = 0; p < kPoints; ++p) {
      ContractLeadingAxis(mu[p], n, src[kSharedSrc ? 0 : p], r, dst[p], may_overread);
    }
    return;
  }
  // Blocks of kWide vectors keep 2 kPoints kWide accumulators in registers.
  constexpr int kWide = kPoints >= 4 ? 2 : 4;
  const double* at_src[kPoints];
  double* at_dst[kPoints];
  auto shift = [&](int k) {
    for (int p = 0; p < kPoints; ++p) {
      at_src[p] = src[kSharedSrc ? 0 : p] + k;
      at_dst[p] = dst[p] + k;
    }
  };
  int k = 0;
  for (; k + kWide * kLanes <= end; k += kWide * kLanes) {
    shift(k);
    ContractBlockVP<kPoints, kWide, kSharedSrc>(mu, n, at_src, r, at_dst);
  }
  for (; k + kLanes <= end; k += kLanes) {
    shift(k);
    ContractBlockVP<kPoints, 1, kSharedSrc>(mu, n, at_src, r, at_dst);
  }
  if (k < end) {
    // As in ContractLeadingAxis: one whole vector ending at `end`, overlapping the previous block.
    shift(end - kLanes);
    ContractBlockVP<kPoints, 1, kSharedSrc>(mu, n, at_src, r, at_dst);
  }
}

inline double Dot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 = std::fma(a[i], b[i], s0);
    s1 = std::fma(a[i + 1], b[i + 1], s1);
    s2 = std::fma(a[i + 2], b[i + 2], s2);
    s3 = std::fma(a[i + 3], b[i + 3], s3);
  }
  for (; i < n; ++i) s0 = std::fma(a[i], b[i], s0);
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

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

bool FuzzySystem::InputMemberships(int j, double x, bool scalable, double* mu) const {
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
    const bool tiny = largest < -kTinyHalfSquare;
    if (tiny && scalable) {
      for (int t = 0; t < np; ++t) mu[t] -= largest;  // exact rescaling for the product t-norm
    }
    ExpNonPositive(mu, mu, np);
    return tiny && scalable;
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
  if (largest > 0.0 && largest < kTinyMembership) {
    const double inv = 1.0 / largest;
    for (int i = 0; i < n; ++i) mu[i] *= inv;
  }
  return largest < kTinyMembership;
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
  // Every input's exponents and one vectorised exp per kLanes sets, for kGroup blocks of kLanes sets at
  // a time whatever input they belong to (ExpVN). Inputs whose memberships underflow are redone rescaled
  // (exact for the product t-norm). (A per-input recurrence from the nearest centre, one exp per input,
  // measured slower than this on the chapter's model: its dependency chain is longer.)
  constexpr int kGroup = 4;
  const int m = num_inputs();
  const int num_blocks = set_offsets_[m] / kLanes;
  const double* b = gaussian_center_.data();
  const double* ic = gaussian_inv_width_.data();
  const double* lh = gaussian_log_height_.data();
  int j = 0;  // input of the block being gathered
  for (int start = 0; start < num_blocks; start += kGroup) {
    const int count = std::min(kGroup, num_blocks - start);
    VecD e[kGroup];
    for (int c = 0; c < kGroup; ++c) {
      const int o = (start + std::min(c, count - 1)) * kLanes;  // a short group repeats its last block
      while (set_offsets_[j + 1] <= o) ++j;
      const VecD z = (Broadcast(xc[j]) - LoadV(b + o)) * LoadV(ic + o);
      e[c] = LoadV(lh + o) - 0.5 * z * z;
    }
    ExpVN<kGroup>(e);
    for (int c = 0; c < count; ++c) StoreV(mu + (start + c) * kLanes, e[c]);
  }
  double den = 1.0;
  for (j = 0; j < m; ++j) {
    const int o = set_offsets_[j];
    VecD acc = {};
    for (int base = o; base < set_offsets_[j + 1]; base += kLanes) acc += LoadV(mu + base);
    double sum = HorizontalSum(acc);
    if (sum < kTinyMembership) {
      *rescaled += InputMemberships(j, xc[j], true, mu + o);
      sum = 0.0;
      for (int i = 0; i < inputs_[j].size(); ++i) sum += mu[o + i];
    }
    den *= sum;
  }
  return den;
}

double FuzzySystem::ProductNumerator(const double* mu, double* work) const {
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
  const int m = num_inputs();
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(strides_[0]) * inputs_[0].size());
  double xc[kMaxInputs];
  std::int64_t clamped = 0;
  std::int64_t rescaled = 0;
  const bool product = t_norm_ == TNorm::kProduct;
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
  if (product && all_gaussian_) den = GaussianProductMemberships(xc, mu, &rescaled);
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
  Scratch& s = ThreadScratch(set_offsets_.back(), contraction_size_);
  return EvaluateKernel(x.data(), s.mu.data(), s.work.data(), stats);
}

void FuzzySystem::EvaluateBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                                EvaluationStats* stats) const {
  NF_DEMAND(x.cols() == num_inputs());
  NF_DEMAND(y.size() == x.rows());
  const int m = num_inputs();
  const int num_sets = set_offsets_.back();
  constexpr int kBlock = 16;  // points per block
  const bool fast = t_norm_ == TNorm::kProduct && all_gaussian_;
  // kGroup points' contraction buffers (two halves each) on the fast path.
  constexpr int kGroup = 4;
  const int half = contraction_size_ / 2;
  Scratch& s = ThreadScratch(fast ? kBlock * num_sets : num_sets,
                             fast ? kGroup * contraction_size_ : contraction_size_);
  if (!fast) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) {
      y[r] = EvaluateKernel(x.data() + r * x.outerStride(), s.mu.data(), s.work.data(), stats);
    }
    return;
  }
  // Same arithmetic as EvaluateKernel (so the results are identical), in two phases per block: every
  // point's memberships, then every point's contraction. Each phase is a run of independent,
  // latency-bound pieces that the processor overlaps.
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(strides_[0]) * inputs_[0].size());
  EvaluationStats local;
  double den[kBlock];
  double xc[kBlock][kMaxInputs];
  for (Eigen::Index start = 0; start < x.rows(); start += kBlock) {
    const int count = static_cast<int>(std::min<Eigen::Index>(kBlock, x.rows() - start));
    for (int p = 0; p < count; ++p) {
      const double* x_in = x.data() + (start + p) * x.outerStride();
      for (int j = 0; j < m; ++j) {
        xc[p][j] = std::clamp(x_in[j], inputs_[j].lo, inputs_[j].hi);
        local.clamped_inputs += xc[p][j] != x_in[j];
      }
      den[p] = GaussianProductMemberships(xc[p], s.mu.data() + p * num_sets, &local.rescaled_inputs);
    }
    double num[kBlock];
    int p = 0;
    for (; p + kGroup <= count; p += kGroup) {
      // kGroup points at a time: each conclusion vector loaded serves all of them (same values as
      // ProductNumerator, bit for bit).
      const double* mu_j[kGroup];
      const double* src[kGroup];
      double* dst[kGroup];
      int which = 0;
      for (int q = 0; q < kGroup; ++q) src[q] = conclusions_.data();
      for (int j = 0; j < m; ++j) {
        const int n = inputs_[j].size();
        for (int q = 0; q < kGroup; ++q) mu_j[q] = s.mu.data() + (p + q) * num_sets + set_offsets_[j];
        if (j == m - 1) {
          for (int q = 0; q < kGroup; ++q) num[p + q] = Dot(mu_j[q], src[q], n);
          break;
        }
        for (int q = 0; q < kGroup; ++q) dst[q] = s.work.data() + (2 * q + which) * half;
        if (j == 0) {
          ContractLeadingAxisP<kGroup, true>(mu_j, n, src, strides_[j], dst, /*may_overread=*/false);
        } else {
          ContractLeadingAxisP<kGroup, false>(mu_j, n, src, strides_[j], dst, /*may_overread=*/true);
        }
        for (int q = 0; q < kGroup; ++q) src[q] = dst[q];
        which ^= 1;
      }
    }
    for (; p < count; ++p) num[p] = ProductNumerator(s.mu.data() + p * num_sets, s.work.data());
    for (int p = 0; p < count; ++p) {
      if (den[p] > 0.0 && std::isfinite(den[p])) {
        y[start + p] = num[p] / den[p];
      } else {
        y[start + p] = conclusions_[FallbackRule(xc[p])];
        ++local.empty_firing;
      }
    }
  }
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
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  const int num_sets = set_offsets_.back();
  const bool product = t_norm_ == TNorm::kProduct;
  std::vector<double> xc(m);
  std::vector<MembershipDerivatives> md(num_sets);
  std::vector<double> mu(num_sets);
  std::int64_t clamped = 0;
  std::int64_t rescaled = 0;
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    xc[j] = std::clamp(x[j], p.lo, p.hi);
    clamped += xc[j] != x[j];
    double* mu_j = mu.data() + set_offsets_[j];
    rescaled += InputMemberships(j, xc[j], product, mu_j);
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
    NormalizedBasis(x, &phi);
    conclusions_.noalias() += step * phi;
    return y;
  }
  // EvaluateKernel left the (possibly rescaled) memberships of every input in s.mu; phi is the Kronecker
  // product of mu_j / sum_i mu_ji. tail = inputs 1..m-1 (last fastest), built forward, alternating
  // between the two halves of s.work.
  double* halves[2] = {s.work.data(), s.work.data() + contraction_size_ / 2};
  double* tail = halves[0];
  tail[0] = 1.0;
  int size = 1;
  double scale = step;
  for (int j = 0; j < m; ++j) {
    const double* mu_j = s.mu.data() + set_offsets_[j];
    const int n = inputs_[j].size();
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += mu_j[i];
    scale /= sum;
    if (j == 0) continue;
    double* next = tail == halves[0] ? halves[1] : halves[0];
    if (n <= kLanes) {
      // One whole vector per a (the padding lanes of mu_j are finite): each store's lanes past n are
      // overwritten by the next one, the last one's land in the buffer's spare room.
      const VecD mu_v = LoadV(mu_j);
      for (int a = 0; a < size; ++a) StoreV(next + a * n, Broadcast(tail[a]) * mu_v);
    } else {
      for (int a = 0; a < size; ++a) {
        const double pa = tail[a];
        double* out = next + a * n;
        for (int b = 0; b < n; ++b) out[b] = pa * mu_j[b];
      }
    }
    tail = next;
    size *= n;
  }
  const double* mu_0 = s.mu.data();
  double* w = conclusions_.data();
  const int full = size / kLanes * kLanes;
  for (int i = 0; i < inputs_[0].size(); ++i) {
    const double f = scale * mu_0[i];
    const VecD fv = Broadcast(f);
    double* block = w + static_cast<std::ptrdiff_t>(i) * size;
    int t = 0;
    for (; t < full; t += kLanes) StoreV(block + t, LoadV(block + t) + fv * LoadV(tail + t));
    for (; t < size; ++t) block[t] += f * tail[t];
  }
  return y;
}

double FuzzySystem::EvaluateNaive(std::span<const double> x) const {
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
