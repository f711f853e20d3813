// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (avx512fintrin.h).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nf/core/fuzzy_system.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "evaluation_policy.h"
#include "fuzzy_system_state.h"
#include "kernels/contraction.h"
#include "kernels/kronecker.h"
#include "kernels/lanes.h"
#include "kernels/membership_lanes.h"
#include "nf/core/check.h"

namespace nf {

using internal::ContractLeadingAxis;
using internal::Dot;
using internal::kLanes;
using internal::kMinExponent2;
using internal::kMinNormal;
using internal::KroneckerModel;
using internal::Padded;
using internal::Scratch;
using internal::ThreadScratch;
using internal::UniformGaussianCache;
#if defined(__AVX512F__)
using internal::NumeratorKernel;
#endif

namespace {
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
}  // namespace

static_assert(std::is_nothrow_move_constructible_v<FuzzySystem> &&
                  std::is_nothrow_move_assignable_v<FuzzySystem>,
              "containers of models move them, not copy");

FuzzySystem::FuzzySystem() : state_(std::make_unique<internal::FuzzySystemState>()) {}
FuzzySystem::~FuzzySystem() = default;
FuzzySystem::FuzzySystem(FuzzySystem&& other) noexcept = default;
FuzzySystem& FuzzySystem::operator=(FuzzySystem&& other) noexcept = default;

FuzzySystem::FuzzySystem(const FuzzySystem& other)
    : inputs_(other.inputs_), output_name_(other.output_name_), t_norm_(other.t_norm_) {
  // Both copies up to date before either is read: a const call on another thread may otherwise refresh
  // one while it is copied.
  other.conclusions();
  if (other.state_ != nullptr) {
    other.PaddedConclusions();
    state_ = std::make_unique<internal::FuzzySystemState>(*other.state_);
  }
  conclusions_ = other.conclusions_;
}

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

namespace {
// The grid's kernels compute Gaussian and triangular sets only; the other shapes are RuleBaseModel's
// (nf/core/rule_base_model.h, whose Grid() is the same grid with any shape).
bool GridShapesSupported(const Partition& p, std::string* error) {
  for (int i = 0; i < p.size(); ++i) {
    const MembershipShape shape = p.sets[i].shape;
    if (shape != MembershipShape::kGaussian && shape != MembershipShape::kTriangular) {
      *error = "input '" + p.name + "' set " + std::to_string(i) + ": shape = '" +
               MembershipShapeToString(shape) +
               "', expected 'gaussian' or 'triangular' (FuzzySystem; RuleBaseModel::Grid takes every shape)";
      return false;
    }
  }
  return true;
}
}  // namespace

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
    NF_THROW_UNLESS(GridShapesSupported(inputs_[j], &error), "FuzzySystem::FuzzySystem(): input " << j << ": " << error);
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

int FuzzySystem::FirstNonGaussianInput() const {
  for (int j = 0; j < num_inputs(); ++j) {
    for (const MembershipFunction& s : inputs_[j].sets) {
      if (s.shape != MembershipShape::kGaussian) return j;
    }
  }
  return -1;
}

void FuzzySystem::SetPartition(int j, Partition partition) {
  NF_THROW_UNLESS(j >= 0 && j < num_inputs(),
                  "FuzzySystem::SetPartition(): input index " << j << ", expected 0.." << num_inputs() - 1);
  NF_THROW_UNLESS(partition.size() == inputs_[j].size(),
                  "FuzzySystem::SetPartition(): input '" << partition.name << "' has " << partition.size()
                                                         << " sets, expected " << inputs_[j].size());
  std::string error;
  NF_THROW_UNLESS(partition.IsValid(&error), "FuzzySystem::SetPartition(): input " << j << ": " << error);
  NF_THROW_UNLESS(GridShapesSupported(partition, &error), "FuzzySystem::SetPartition(): input " << j << ": " << error);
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

const Eigen::VectorXd& FuzzySystem::conclusions() const {
  if (state_ != nullptr && state_->copies.behind() == internal::CopyState::kFirst) RefreshConclusions();
  return conclusions_;
}

double* FuzzySystem::PaddedConclusions() const {
  if (state_->copies.behind() == internal::CopyState::kSecond) RefreshPaddedConclusions();
  return state_->padded_conclusions.data();
}

void FuzzySystem::RefreshPaddedConclusions() const {
  internal::FuzzySystemState& state = *state_;
  state.copies.Bring(internal::CopyState::kSecond, [&] {
    CopyRows(*state.kronecker, conclusions_.data(), state.padded_conclusions.data(), /*to_padded=*/true);
  });
}

void FuzzySystem::RefreshConclusions() const {
  state_->copies.Bring(internal::CopyState::kFirst, [&] {
    const KroneckerModel& km = *state_->kronecker;
    CopyRows(km, state_->padded_conclusions.data(), conclusions_.data(), /*to_padded=*/false);
  });
}

void FuzzySystem::MarkPaddedBehind() {
  if (state_ == nullptr) return;
  state_->copies.set_behind(state_->padded_conclusions.empty() ? internal::CopyState::kNone
                                                               : internal::CopyState::kSecond);
}

int FuzzySystem::RuleSetIndex(int rule, int j) const {
  NF_DEMAND(j >= 0 && j < num_inputs());
  return (rule / state_->strides[j]) % inputs_[j].size();
}

int FuzzySystem::RuleIndex(std::span<const int> set_indices) const {
  NF_DEMAND(static_cast<int>(set_indices.size()) == num_inputs());
  int rule = 0;
  for (int j = 0; j < num_inputs(); ++j) {
    NF_DEMAND(set_indices[j] >= 0 && set_indices[j] < inputs_[j].size());
    rule += set_indices[j] * state_->strides[j];
  }
  return rule;
}

void FuzzySystem::RebuildCache() {
  if (state_ == nullptr) state_ = std::make_unique<internal::FuzzySystemState>();
  const int m = num_inputs();
  state_->strides.assign(m, 1);
  for (int j = m - 2; j >= 0; --j) state_->strides[j] = state_->strides[j + 1] * inputs_[j + 1].size();
  state_->set_offsets.assign(m + 1, 0);
  for (int j = 0; j < m; ++j) state_->set_offsets[j + 1] = state_->set_offsets[j] + Padded(inputs_[j].size());
  // Gaussian parameters for the vectorised memberships (padding lanes give exp(0) = 1, unused).
  state_->gaussian_input.assign(m, 0);
  state_->all_gaussian = true;
  state_->gaussian_center.assign(state_->set_offsets.back(), 0.0);
  state_->gaussian_inv_width.assign(state_->set_offsets.back(), 0.0);
  state_->gaussian_log_height.assign(state_->set_offsets.back(), 0.0);
  state_->gaussian_inv_width2.assign(state_->set_offsets.back(), 0.0);
  state_->gaussian_log2_height.assign(state_->set_offsets.back(), kMinExponent2);
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    state_->gaussian_input[j] = std::all_of(p.sets.begin(), p.sets.end(), [](const MembershipFunction& f) {
      return f.shape == MembershipShape::kGaussian;
    });
    state_->all_gaussian = state_->all_gaussian && state_->gaussian_input[j];
    for (int i = 0; i < p.size(); ++i) {
      state_->gaussian_center[state_->set_offsets[j] + i] = p.sets[i].center;
      state_->gaussian_inv_width[state_->set_offsets[j] + i] = 1.0 / p.sets[i].width;
      state_->gaussian_log_height[state_->set_offsets[j] + i] = std::log(p.sets[i].height);
      state_->gaussian_inv_width2[state_->set_offsets[j] + i] = internal::GaussianExponent2Scale(p.sets[i].width);
      state_->gaussian_log2_height[state_->set_offsets[j] + i] = internal::GaussianExponent2Offset(p.sets[i].height);
    }
    // Padding lanes: exp(-1e300) = 0, so they add nothing to sums.
    for (int i = p.size(); i < state_->set_offsets[j + 1] - state_->set_offsets[j]; ++i) {
      state_->gaussian_log_height[state_->set_offsets[j] + i] = -1e300;
    }
  }
  // Contraction buffers: level j leaves prod_{k > j} n_k values; two of them in turn.
  state_->contraction_size = 0;
  for (int j = 0; j < m; ++j)
    state_->contraction_size = std::max(state_->contraction_size, state_->strides[j]);
  // Room to over-read past each level; each half starts on a cache line.
  state_->contraction_size = 2 * Padded(state_->contraction_size + 2 * kLanes);
  state_->kronecker = BuildKroneckerModel(inputs_, *state_);
  state_->padded_conclusions.clear();
#if defined(__AVX512F__)
  if (state_->kronecker != nullptr && state_->kronecker->registers) {
    state_->padded_conclusions.assign(
        static_cast<std::size_t>(state_->kronecker->n_a) * state_->kronecker->blocks * kLanes, 0.0);
  }
#endif
  MarkPaddedBehind();
  state_->uniform.assign(m, UniformGaussianCache{});
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    UniformGaussianCache& u = state_->uniform[j];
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
    u.q.resize(n);
    for (int t = 0; t < n; ++t) u.q[t] = internal::GaussianRecurrenceFactor(u.delta, t);
  }
}

double FuzzySystem::ProductNumerator(const double* mu, double* work) const {
  if (state_->kronecker != nullptr) {
#if defined(__AVX512F__)
    if (state_->kronecker->registers)
      return DispatchShape<NumeratorKernel>(
          state_->kronecker->group, state_->kronecker->blocks, *state_->kronecker, mu, PaddedConclusions());
#endif
    return KroneckerNumerator(*state_->kronecker, mu, conclusions_.data(), work);
  }
  // Contract the leading axis first. Level j turns a (n_j x stride_j) row-major matrix into a vector of
  // stride_j values. Rows whose membership is 0 at either end are skipped (far from a point, Gaussian
  // memberships underflow to 0): from an even row on, so that every remaining row stays in its chain of
  // ContractLeadingAxis (even / odd rows) and of Dot (index mod 4, from a multiple of 4 to the end), and
  // the sums are those of the whole contraction.
  const int m = num_inputs();
  const double* src = conclusions_.data();
  double* bufs[2] = {work, work + state_->contraction_size / 2};
  int which = 0;
  for (int j = 0; j < m; ++j) {
    const int n = inputs_[j].size();
    const double* mu_j = mu + state_->set_offsets[j];
    int lo = 0, hi = n - 1;
    while (lo <= hi && mu_j[lo] == 0.0) ++lo;
    while (hi >= lo && mu_j[hi] == 0.0) --hi;
    if (lo > hi) return 0.0;  // no rule fires (the denominator is 0 too)
    if (j == m - 1) {
      const int from = lo & ~3;
      return Dot(mu_j + from, src + from, n - from);
    }
    double* dst = bufs[which];
    const int from = lo & ~1;
    const std::ptrdiff_t stride = state_->strides[j];
    ContractLeadingAxis(mu_j + from,
                        hi - from + 1,
                        src + from * stride,
                        state_->strides[j],
                        dst,
                        /*may_overread=*/j > 0);
    src = dst;
    which ^= 1;
  }
  return 0.0;
}

double FuzzySystem::EvaluateKernel(const double* x_in, double* mu, double* work,
                                   EvaluationStats* stats) const {
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(state_->strides[0]) * inputs_[0].size());
  if (state_->kronecker != nullptr && state_->kronecker->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    bool general = false;
    const double y = EvaluateKronecker(*state_->kronecker, x_in, PaddedConclusions(), mu, stats, &general);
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
    if (product && state_->all_gaussian) continue;  // fast path below
    double* mu_j = mu + state_->set_offsets[j];
    rescaled += InputMemberships(j, v, product, mu_j);
    if (product) {
      double sum = 0.0;
      for (int i = 0; i < p.size(); ++i) sum += mu_j[i];
      den *= sum;
    }
  }
  double y;
  bool empty = false;
  if (product && state_->all_gaussian) {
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
             state_->set_offsets.data(),
             sizes,
             state_->strides.data(),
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
  if (stats != nullptr) stats->Count(clamped, rescaled, empty);
  return y;
}

double FuzzySystem::Evaluate(std::span<const double> x, EvaluationStats* stats) const {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(state_->strides[0]) * inputs_[0].size());
  if (state_->kronecker != nullptr && state_->kronecker->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    bool general = false;
    const double y =
        EvaluateKronecker(*state_->kronecker, x.data(), PaddedConclusions(), nullptr, stats, &general);
    if (!general) return y;
    Scratch& s = ThreadScratch(state_->set_offsets.back(), state_->contraction_size);
    return EvaluateGeneral(x.data(), s.mu.data(), s.work.data(), stats);
  }
  Scratch& s = ThreadScratch(state_->set_offsets.back(), state_->contraction_size);
  return EvaluateKernel(x.data(), s.mu.data(), s.work.data(), stats);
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