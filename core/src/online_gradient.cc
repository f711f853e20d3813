// Eq. (35): OnlineGradientStep and OnlineGradientEpoch (fuzzy_system.h); OnlineGradientUpdate and the
// control step of eq. (37) fused with the next prediction, OnlineGradientControlStep (online_gradient.h).
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (avx512fintrin.h).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "evaluation_policy.h"
#include "fuzzy_system_state.h"
#include "kernels/kronecker.h"
#include "kernels/kronecker_update.h"
#include "kernels/lanes.h"
#include "kernels/membership_lanes.h"
#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/online_gradient.h"
#include "nf/core/uniform_gaussian_grid.h"

namespace nf {

using internal::Broadcast;
using internal::kLanes;
using internal::KroneckerModel;
using internal::LoadV;
using internal::NormalizeMemberships;
using internal::Scratch;
using internal::StoreV;
using internal::ThreadScratch;
using internal::VecD;
#if defined(__AVX512F__)
using internal::EpochKernel;
using internal::UpdateKernel;
#endif

double FuzzySystem::OnlineGradientStep(std::span<const double> x, double target, double alpha,
                                       EvaluationStats* stats) {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  Scratch& s = ThreadScratch(state_->set_offsets.back(), state_->contraction_size);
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
  if (static_cast<int>(s.aux.size()) < state_->set_offsets.back()) s.aux.resize(state_->set_offsets.back());
  double* nu = s.aux.data();
  for (int j = 0; j < m; ++j)
    NormalizeMemberships(
        s.mu.data() + state_->set_offsets[j], inputs_[j].size(), nu + state_->set_offsets[j]);
#if defined(__AVX512F__)
  if (state_->kronecker != nullptr &&
      state_->kronecker->registers) {  // the same products and multiply-adds, P in registers
    DispatchShape<UpdateKernel>(state_->kronecker->group,
                                state_->kronecker->blocks,
                                *state_->kronecker,
                                nu,
                                step,
                                PaddedConclusions());
    state_->copies.set_behind(internal::CopyState::kFirst);  // conclusions() copies the rows back when asked
    return y;
  }
#endif
  double* halves[2] = {s.work.data(), s.work.data() + state_->contraction_size / 2};
  double* tail = halves[0];
  tail[0] = 1.0;
  int size = 1;
  for (int j = 1; j < m; ++j) {
    const double* nu_j = nu + state_->set_offsets[j];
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
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(state_->strides[0]) * inputs_[0].size());
  EvaluationStats local;
  double sse = 0.0;
#if defined(__AVX512F__)
  if (state_->kronecker != nullptr && state_->kronecker->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    // The steps run on the padded rows alone (as OnlineGradientStep's); conclusions_ is brought up to
    // date when asked (conclusions()).
    const KroneckerModel& km = *state_->kronecker;
    double* w_padded = PaddedConclusions();
    state_->copies.set_behind(internal::CopyState::kFirst);
    alignas(64) double mu[4 * kLanes], nu[4 * kLanes];
    // A sample the register kernel leaves to the general path: one OnlineGradientStep on the model itself,
    // after which the padded rows are brought up to date (if it changed conclusions_) and lead again.
    auto general_step = [&](std::ptrdiff_t k) {
      const double y = OnlineGradientStep(
          std::span<const double>(x.data() + k * x.outerStride(), 3), targets[k], alpha, &local);
      PaddedConclusions();
      state_->copies.set_behind(internal::CopyState::kFirst);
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

bool OnlineGradientUpdate(double alpha, std::span<const double> x, double error, TunableModel* model) {
  const double step = alpha * error;
  if (!std::isfinite(step)) return false;
  // Each conclusion moves by at most |step| (phi_l <= 1): none can leave the finite range unless the
  // largest could.
  const Eigen::VectorXd& omega = model->Consequents();
  const double largest = omega.size() ? omega.cwiseAbs().maxCoeff() : 0.0;
  if (!std::isfinite(largest + std::abs(step))) return false;
  model->ConsequentGradientStep(x, model->Output(x) + error, alpha);  // eq. (35), target - Y(x) = error
  return true;
}

OnlineStepResult FuzzySystem::ConsequentControlStep(double alpha, const OnlineStep& step,
                                                    OnlineGradientControlStep* cache) {
  return cache->Step(alpha, step, this);  // eq. (37) fused with the prediction
}

struct OnlineGradientControlStep::State {
  // The model the fused step is prepared for (constants and buffers sized for it).
  const FuzzySystem* model = nullptr;
  int num_rules = -1;
  bool fusable = false;         // three inputs, product t-norm
  std::array<int, 4> offset{};  // input j's memberships at [offset[j], offset[j + 1])
  std::vector<UniformGaussianGrid> grids;
  std::array<const UniformGaussianGrid*, 3> grid{};  // null: the input is not a uniform Gaussian grid
  // Per-input (unnormalised) memberships of x_next / the previous x_next (at offset), and the outer
  // products of the last two inputs' memberships (n1 n2 values, rule order) of the same points.
  std::vector<double> mu_cur, mu_prev, outer_cur, outer_prev;
  double scale_cur = 1.0, scale_prev = 1.0;  // 1 / sum_l d_l of the same points
  bool prev_valid = false;                   // mu_prev, outer_prev hold the memberships of x_prev
  std::array<double, 3> x_prev{};
  bool bound_valid = false;
  double max_abs_bound = 0.0;  // >= max_l |omega_l| where bound_valid
  Eigen::VectorXd candidate;   // the conclusions after a step whose bound is checked exactly
};

namespace {
// The kernels of OnlineGradientControlStep: 4-lane vectors of their own (the 8-lane kernels above are
// kernels/lanes.h's).
namespace fused {

typedef double Vec4 __attribute__((vector_size(4 * sizeof(double))));
typedef double Vec8 __attribute__((vector_size(8 * sizeof(double))));

// 4 doubles per operation (GCC/Clang vector extensions: one AVX2 register; 8 lanes would leave a tail
// of 5 in every block of 7 x 11 = 77 and spill to the stack without AVX-512). Loads and stores go through
// memcpy (unaligned, no aliasing issues); no function takes or returns a vector by value.
constexpr int kLanes = 4;

template <bool kUpdate>
using ConclusionPointer = std::conditional_t<kUpdate, double*, const double*>;

// kBlocks consecutive blocks i0 .. i0 + kBlocks - 1 of UpdateAndContract below, adding each block's
// c[i0] sum_m outer_cur[m] w[i0, m] to *y_vec (its whole vectors) and *y_tail (its last n12 % kLanes
// columns), block after block. Several blocks at once: their accumulators are independent dependency
// chains, interleaved (each block alone is latency-bound), and each outer_prev / outer_cur vector loaded
// serves all of them; every block's sums are those it would get alone (bit for bit).
template <bool kUpdate, int kBlocks>
inline void UpdateAndContractBlocks(ConclusionPointer<kUpdate> w, int n12, const double* a,
                                    const double* outer_prev, double step, const double* c,
                                    const double* outer_cur, Vec4* y_vec, double* y_tail) {
  const int nv = n12 / kLanes * kLanes;
  double s[kBlocks];
  Vec4 acc[kBlocks];
  double tail[kBlocks];
#pragma GCC unroll 4
  for (int b = 0; b < kBlocks; ++b) {
    s[b] = kUpdate ? step * a[b] : 0.0;
    acc[b] = Vec4{};
    tail[b] = 0.0;
  }
  for (int m = 0; m < nv; m += kLanes) {
    Vec4 pv, ov;
    if (kUpdate) std::memcpy(&pv, outer_prev + m, sizeof(pv));
    std::memcpy(&ov, outer_cur + m, sizeof(ov));
#pragma GCC unroll 4
    for (int b = 0; b < kBlocks; ++b) {
      const auto wb = w + b * n12 + m;
      Vec4 wv;
      std::memcpy(&wv, wb, sizeof(wv));
      if constexpr (kUpdate) {
        wv = wv + s[b] * pv;
        std::memcpy(wb, &wv, sizeof(wv));
      }
      acc[b] += ov * wv;
    }
  }
  for (int m = nv; m < n12; ++m) {
#pragma GCC unroll 4
    for (int b = 0; b < kBlocks; ++b) {
      const auto wb = w + b * n12 + m;
      double wm = *wb;
      if constexpr (kUpdate) *wb = wm = wm + s[b] * outer_prev[m];
      tail[b] += outer_cur[m] * wm;
    }
  }
#pragma GCC unroll 4
  for (int b = 0; b < kBlocks; ++b) {
    *y_vec += c[b] * acc[b];
    *y_tail += c[b] * tail[b];
  }
}

// The rank-1 update and contraction over the conclusion tensor w (n0 blocks of n12): if kUpdate,
// w[i0, m] += (step a[i0]) outer_prev[m]; returns sum_i0 c[i0] sum_m outer_cur[m] w[i0, m] (after the
// update). `a`, `c`: memberships of input 0 of the update point / x_next.
template <bool kUpdate>
double UpdateAndContract(ConclusionPointer<kUpdate> w, int n0, int n12, const double* a,
                         const double* outer_prev, double step, const double* c, const double* outer_cur) {
  Vec4 y_vec = {};
  double y_tail = 0.0;
  int i0 = 0;
  for (; i0 + 1 < n0; i0 += 2) {
    UpdateAndContractBlocks<kUpdate, 2>(
        w + i0 * n12, n12, a + i0, outer_prev, step, c + i0, outer_cur, &y_vec, &y_tail);
  }
  if (i0 < n0) {
    UpdateAndContractBlocks<kUpdate, 1>(
        w + i0 * n12, n12, a + i0, outer_prev, step, c + i0, outer_cur, &y_vec, &y_tail);
  }
  return ((y_vec[0] + y_vec[2]) + (y_vec[1] + y_vec[3])) + y_tail;
}

double ExactMaxAbs(const FuzzySystem& model) {
  const Eigen::VectorXd& w = model.conclusions();
  return w.size() ? w.cwiseAbs().maxCoeff() : 0.0;
}

// The current point's outer product b (x) c of the last two inputs' memberships into o (n1 n2 values;
// c and o have room for one 8-double vector past their ends).
void OuterProduct(const double* b, int n1, const double* c, int n2, double* o) {
  if (n2 <= 8) {
    // One 8-double vector per i1: each store's lanes past n2 are overwritten by the next one.
    Vec8 cv;
    std::memcpy(&cv, c, sizeof(cv));
    for (int i1 = 0; i1 < n1; ++i1, o += n2) {
      const Vec8 ov = b[i1] * cv;
      std::memcpy(o, &ov, sizeof(ov));
    }
  } else {
    for (int i1 = 0; i1 < n1; ++i1, o += n2) {
      const double bi = b[i1];
      for (int i2 = 0; i2 < n2; ++i2) o[i2] = bi * c[i2];
    }
  }
}

}  // namespace fused
}  // namespace

OnlineGradientControlStep::OnlineGradientControlStep() : state_(std::make_unique<State>()) {}
OnlineGradientControlStep::~OnlineGradientControlStep() = default;
void OnlineGradientControlStep::Reset() { *state_ = State{}; }

OnlineStepResult OnlineGradientControlStep::Step(double alpha, const OnlineStep& step, FuzzySystem* model) {
  using fused::ExactMaxAbs;
  using fused::OuterProduct;
  using fused::UpdateAndContract;
  OnlineStepResult result;  // the one object returned (constructed in place)
  State& s = *state_;
  // The generic update: eq. (35) with the given error, bounded.
  auto generic_update = [&] {
    return BoundedConclusionUpdate(
        step.max_abs_conclusion, model, [&] { return OnlineGradientUpdate(alpha, step.x, step.error, model); });
  };
  if (s.model != model || s.num_rules != model->num_rules()) {
    s = State{};
    s.model = model;
    s.num_rules = model->num_rules();
    s.fusable = model->num_inputs() == 3 && model->t_norm() == TNorm::kProduct;
    if (s.fusable) {
      s.grids.reserve(3);
      for (int j = 0; j < 3; ++j) {
        const Partition& p = model->input(j);
        s.offset[j + 1] = s.offset[j] + p.size();
        if (UniformGaussianGrid::Applies(p)) {
          s.grids.emplace_back(p);
          s.grid[j] = &s.grids.back();
        }
      }
      // Room for one whole 8-double vector past the end (OuterProduct).
      s.mu_cur.assign(s.offset[3] + 8, 0.0);
      s.mu_prev.assign(s.offset[3] + 8, 0.0);
      const int n12 = model->input(1).size() * model->input(2).size();
      s.outer_cur.assign(n12 + 8, 0.0);
      s.outer_prev.assign(n12 + 8, 0.0);
    }
  }
  if (!s.fusable) {
    if (step.update) result = generic_update();
    result.prediction = model->Evaluate(step.x_next);
    return result;
  }
  if (!s.bound_valid) {
    s.max_abs_bound = ExactMaxAbs(*model);
    s.bound_valid = true;
  }
  const double limit = step.max_abs_conclusion;
  double sum_product = 1.0;
  const bool cur_valid = UniformGridMemberships(
      model->inputs(), s.grid, step.x_next.data(), s.offset.data(), s.mu_cur.data(), &sum_product);
  s.scale_cur = 1.0 / sum_product;
  const bool cur_ok = cur_valid && sum_product > 1e-300 && std::isfinite(s.scale_cur);
  bool update = step.update;
  if (update &&
      !(s.prev_valid && step.x[0] == s.x_prev[0] && step.x[1] == s.x_prev[1] && step.x[2] == s.x_prev[2])) {
    // The update point's memberships are not at hand: the generic update.
    result = generic_update();
    s.max_abs_bound = ExactMaxAbs(*model);
    update = false;
  }
  if (cur_ok) {
    const int n0 = s.offset[1], n1 = s.offset[2] - s.offset[1], n2 = s.offset[3] - s.offset[2];
    const int n12 = n1 * n2;
    OuterProduct(s.mu_cur.data() + s.offset[1], n1, s.mu_cur.data() + s.offset[2], n2, s.outer_cur.data());
    const Eigen::VectorXd& w = model->conclusions();
    const double* a = s.mu_prev.data();
    const double* c = s.mu_cur.data();
    const double alpha_error = alpha * step.error;
    // The memberships are not normalised: the update point's scale goes into the step, x_next's into
    // the result (the bound |alpha_error| per update holds as before: the normalised products are <= 1).
    const double scaled_step = alpha_error * s.scale_prev;
    bool exact = false;
    if (update) {
      if (!std::isfinite(alpha_error)) {
        result.outcome = OnlineStepResult::Outcome::kNonFinite;
        update = false;
      } else if (!(s.max_abs_bound + std::abs(alpha_error) <= limit) ||
                 !std::isfinite(s.max_abs_bound + std::abs(alpha_error))) {
        exact = true;
      } else {
        s.max_abs_bound += std::abs(alpha_error);
      }
    }
    if (exact) {
      // Check the candidate conclusions before applying them: computed by the very update below, into
      // a copy, which replaces the conclusions only if every one passes.
      s.candidate = w;
      const double y =
          s.scale_cur *
          UpdateAndContract<true>(
              s.candidate.data(), n0, n12, a, s.outer_prev.data(), scaled_step, c, s.outer_cur.data());
      Eigen::Index worst_rule = 0;
      double worst = 0.0;
      for (Eigen::Index l = 0; l < s.candidate.size(); ++l) {
        const double value = std::abs(s.candidate[l]);
        if (std::isnan(value)) {
          worst = value;
          worst_rule = l;
          break;
        }
        if (value > worst) {
          worst = value;
          worst_rule = l;
        }
      }
      if (std::isfinite(worst) && worst <= limit) {
        model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) { omega.swap(s.candidate); });
        s.max_abs_bound = worst;
        result.outcome = OnlineStepResult::Outcome::kApplied;
        result.prediction = y;
      } else {
        result.outcome = OnlineStepResult::Outcome::kOutOfBound;
        result.worst_conclusion = worst_rule;
        result.worst_value = s.candidate[worst_rule];
        result.prediction =
            s.scale_cur *
            UpdateAndContract<false>(w.data(), n0, n12, a, s.outer_prev.data(), 0.0, c, s.outer_cur.data());
      }
    } else if (update) {
      result.outcome = OnlineStepResult::Outcome::kApplied;  // eq. (37), fused with the prediction
      result.prediction = s.scale_cur * model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) {
        return UpdateAndContract<true>(
            omega.data(), n0, n12, a, s.outer_prev.data(), scaled_step, c, s.outer_cur.data());
      });
    } else {
      result.prediction =
          s.scale_cur *
          UpdateAndContract<false>(w.data(), n0, n12, a, s.outer_prev.data(), 0.0, c, s.outer_cur.data());
    }
  } else {
    if (update) {
      result = generic_update();
      s.max_abs_bound = ExactMaxAbs(*model);
    }
    result.prediction = model->Evaluate(step.x_next);
  }
  s.mu_prev.swap(s.mu_cur);
  s.outer_prev.swap(s.outer_cur);
  std::swap(s.scale_prev, s.scale_cur);
  s.prev_valid = cur_ok;
  for (int j = 0; j < 3; ++j) s.x_prev[j] = step.x_next[j];
  return result;
}

}  // namespace nf
