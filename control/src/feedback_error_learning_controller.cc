#include "nf/control/feedback_error_learning_controller.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <type_traits>
#include <utility>

#include "nf/core/check.h"
#include "nf/core/options.h"
#include "nf/core/vector_exp.h"
#include "nf/identification/gradient_descent_learner.h"

namespace nf {

const char* FelActivationToString(FelActivation activation) {
  switch (activation) {
    case FelActivation::kPrevious:
      return "previous";
    case FelActivation::kCurrent:
      return "current";
  }
  return "previous";
}

bool StringToFelActivation(const std::string& name, FelActivation* activation) {
  if (name == "previous") {
    *activation = FelActivation::kPrevious;
  } else if (name == "current") {
    *activation = FelActivation::kCurrent;
  } else {
    return false;
  }
  return true;
}

bool FeedbackErrorLearningController::Options::IsValid(std::string* error) const {
  NF_OPTION_GT(p_gain, 0.0);
  NF_OPTION_GT(omega_max_rpm, 0.0);
  NF_OPTION_GT(max_abs_conclusion_rpm, 0.0);
  NF_OPTION_GE(snapshot_period_steps, 1);
  NF_OPTION_CHECK(!learning || compensation, "learning = true requires compensation = true");
  NF_OPTION_CHECK(std::isfinite(p_gain) && std::isfinite(omega_max_rpm),
                  "p_gain and omega_max_rpm must be finite");
  return true;
}

FeedbackErrorLearningController::FeedbackErrorLearningController(const Options& options, FuzzySystem model,
                                                                 std::unique_ptr<Learner> learner)
    : options_(options), initial_model_(std::move(model)), learner_(std::move(learner)) {
  std::string error;
  NF_THROW_UNLESS(options_.IsValid(&error), "FeedbackErrorLearningController: invalid options: " << error);
  const std::vector<std::string> names = initial_model_.input_names();
  static const char* const kSignals[3] = {"y_ref", "y", "v"};
  bool permutation = names.size() == 3;
  std::array<bool, 3> used{};
  for (int j = 0; permutation && j < 3; ++j) {
    const auto* it =
        std::find_if(std::begin(kSignals), std::end(kSignals), [&](const char* s) { return names[j] == s; });
    if (it == std::end(kSignals) || used[it - std::begin(kSignals)]) {
      permutation = false;
      break;
    }
    source_[j] = static_cast<int>(it - std::begin(kSignals));
    used[source_[j]] = true;
  }
  if (!permutation) {
    std::ostringstream os;
    for (std::size_t j = 0; j < names.size(); ++j) os << (j ? ", " : "") << names[j];
    NF_THROW_UNLESS(false,
                    "FeedbackErrorLearningController: the inverse model's inputs are ["
                        << os.str() << "], expected a permutation of [y_ref, y, v]");
  }
  if (options_.learning) {
    NF_THROW_UNLESS(learner_ != nullptr, "FeedbackErrorLearningController: learning = true needs a learner");
    NF_THROW_UNLESS(learner_->specs().online,
                    "FeedbackErrorLearningController: learner '"
                        << learner_->name()
                        << "' has no online step (specs().online is false); "
                           "use an online learner such as gd or rls");
  }
  const auto* gd = dynamic_cast<const GradientDescentLearner*>(learner_.get());
  fused_ = options_.fused_gradient_step && options_.learning && gd != nullptr &&
           options_.activation == FelActivation::kPrevious && options_.snapshot_period_steps == 1 &&
           initial_model_.t_norm() == TNorm::kProduct;
  if (fused_) {
    fused_alpha_ = gd->options().alpha;
    mu_offset_[0] = 0;
    for (int j = 0; j < 3; ++j) mu_offset_[j + 1] = mu_offset_[j] + initial_model_.input(j).size();
    // Room for one whole 8-double vector past the end (FusedStep's outer product: loads of the last
    // input's memberships and overlapping stores).
    mu_cur_.assign(mu_offset_[3] + 8, 0.0);
    mu_prev_.assign(mu_offset_[3] + 8, 0.0);
    const int n12 = initial_model_.input(1).size() * initial_model_.input(2).size();
    outer_cur_.assign(n12 + 8, 0.0);
    outer_prev_.assign(n12 + 8, 0.0);
    for (int j = 0; j < 3; ++j) {
      const Partition& p = initial_model_.input(j);
      UniformGaussian& u = uniform_[j];
      u.enabled = p.size() >= 2 && p.IsUniformGrid() && p.sets[0].shape == MembershipShape::kGaussian;
      if (!u.enabled) continue;
      u.b0 = p.sets[0].center;
      u.inv_c = 1.0 / p.sets[0].width;
      u.delta = (p.sets[1].center - p.sets[0].center) * u.inv_c;
      u.inv_delta = 1.0 / u.delta;
      u.unit_height = std::all_of(
          p.sets.begin(), p.sets.end(), [](const MembershipFunction& f) { return f.height == 1.0; });
      // Relative to the nearest centre k, the step from k + s to k + s + 1 (s >= 0) multiplies by
      // e q[s] and the step from k - s to k - s - 1 by q[s] / e, with e = exp(delta dz) and
      // q[s] = exp(-delta^2 (s + 1/2)).
      u.q.resize(p.size());
      for (int i = 0; i < p.size(); ++i) u.q[i] = std::exp(-u.delta * u.delta * (i + 0.5));
    }
  }
  Reset();
}

std::string FeedbackErrorLearningController::name() const {
  if (!options_.compensation) return "p";
  if (!options_.learning) return "p+model";
  return "fel(" + learner_->name() + ")";
}

void FeedbackErrorLearningController::Reset() {
  model_ = initial_model_;
  if (learner_ != nullptr) learner_->ResetOnlineState();
  snapshot_ = model_.conclusions();
  since_snapshot_ = 0;
  have_prev_ = false;
  prev_saturated_ = false;
  status_ = FelLearningStatus{};
  status_.learning_enabled = options_.learning;
  mu_prev_valid_ = false;
  max_abs_bound_ = ExactMaxAbsConclusion();
}

double FeedbackErrorLearningController::ExactMaxAbsConclusion() const {
  const Eigen::VectorXd& w = model_.conclusions();
  return w.size() ? w.cwiseAbs().maxCoeff() : 0.0;
}

namespace {

typedef double Vec4 __attribute__((vector_size(4 * sizeof(double))));
typedef std::uint64_t Vec4u __attribute__((vector_size(4 * sizeof(double))));
typedef double Vec8 __attribute__((vector_size(8 * sizeof(double))));

// y[t] = exp(x[t]) for t < 8 and |x[t]| <= 700 (the caller guarantees it), by core's vector exp in two
// 4-lane operations (8 lanes spill without AVX-512); they replace 6 calls of std::exp per step.
void Exp8(const double* x, double* y) {
  for (int base = 0; base < 8; base += 4) {
    Vec4 v;
    std::memcpy(&v, x + base, sizeof(v));
    const Vec4 r = internal::VectorExp<Vec4, Vec4u>(v);
    std::memcpy(y + base, &r, sizeof(r));
  }
}

}  // namespace

bool FeedbackErrorLearningController::Memberships(const double* x, double* mu, double* scale) const {
  // Uniform Gaussian grids: mu_i = h_i exp(-0.5 (z - i delta)^2), z = (x - b_0) / c, built from the
  // nearest centre k outwards with mu_{i+1} / mu_i = e q[i - k] and mu_{i-1} / mu_i = q[k - i] / e,
  // e = exp(delta dz): the 2 exp calls per input (exp(-dz^2 / 2) and e) are done together, vectorised.
  double arg[8] = {}, ex[8];
  int k[3] = {};
  double xc[3];
  for (int j = 0; j < 3; ++j) {
    const Partition& p = model_.input(j);
    xc[j] = std::clamp(x[j], p.lo, p.hi);
    const UniformGaussian& u = uniform_[j];
    if (!u.enabled) continue;
    const double z = (xc[j] - u.b0) * u.inv_c;
    // The truncation of z / delta + 1/2 rounds to nearest for z >= 0; below, the clamp gives k = 0.
    k[j] = std::clamp(static_cast<int>(z * u.inv_delta + 0.5), 0, p.size() - 1);
    const double dz = z - k[j] * u.delta;
    arg[2 * j] = -0.5 * dz * dz;
    arg[2 * j + 1] = u.delta * dz;
  }
  // Far outside the grid (a universe much wider than its centres) the exponents leave Exp8's range.
  bool in_range = true;
  for (int t = 0; t < 6; ++t) in_range = in_range && std::abs(arg[t]) <= 700.0;
  if (in_range) {
    Exp8(arg, ex);
  } else {
    for (int t = 0; t < 6; ++t) ex[t] = std::exp(arg[t]);
  }
  double product = 1.0;
  for (int j = 0; j < 3; ++j) {
    const Partition& p = model_.input(j);
    const int n = p.size();
    double* m = mu + mu_offset_[j];
    double sum = 0.0;
    const UniformGaussian& u = uniform_[j];
    if (u.enabled) {
      const int kj = k[j];
      const double mk = ex[2 * j], e = ex[2 * j + 1], inv_e = 1.0 / e;
      m[kj] = mk;
      double up = mk, down = mk, s_up = 0.0, s_down = 0.0;
      // One multiplication per set on each chain (the factors e q[s] do not depend on the chain).
      for (int i = kj + 1, s = 0; i < n; ++i, ++s) s_up += m[i] = up = up * (e * u.q[s]);
      for (int i = kj - 1, s = 0; i >= 0; --i, ++s) s_down += m[i] = down = down * (inv_e * u.q[s]);
      if (u.unit_height) {
        sum = mk + s_up + s_down;
      } else {
        for (int i = 0; i < n; ++i) sum += m[i] *= p.sets[i].height;
      }
    } else {
      for (int i = 0; i < n; ++i) sum += m[i] = p.sets[i].Value(xc[j]);
    }
    if (!(sum > 1e-300) || !std::isfinite(sum)) return false;
    product *= sum;
  }
  *scale = 1.0 / product;
  return product > 1e-300 && std::isfinite(*scale);
}

namespace {

// 4 doubles per operation (GCC/Clang vector extensions: one AVX2 register; 8 lanes would leave a tail
// of 5 in every block of 7 x 11 = 77 and spill to the stack without AVX-512). Loads and stores go through
// memcpy (unaligned, no aliasing issues); no function takes or returns a vector by value.
constexpr int kLanes = 4;

// kBlocks consecutive blocks i0 .. i0 + kBlocks - 1 of UpdateAndContract below, adding each block's
// c[i0] sum_m outer_cur[m] w[i0, m] to *y_vec (its whole vectors) and *y_tail (its last n12 % kLanes
// columns), block after block. Several blocks at once: their accumulators are independent dependency
// chains, interleaved (each block alone is latency-bound), and each outer_prev / outer_cur vector loaded
// serves all of them; every block's sums are those it would get alone (bit for bit).
template <bool kUpdate>
using ConclusionPointer = std::conditional_t<kUpdate, double*, const double*>;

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

// The rank-1 update and contraction of the header comment over the conclusion tensor w (n0 blocks of
// n12): if kUpdate, w[i0, m] += (step a[i0]) outer_prev[m]; returns sum_i0 c[i0] sum_m outer_cur[m] w[i0, m]
// (after the update). `a`, `c`: memberships of input 0 of the previous / current point.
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

}  // namespace

double FeedbackErrorLearningController::FusedStep(bool update, double step, double t) {
  const Eigen::VectorXd& w = model_.conclusions();
  const int n0 = mu_offset_[1] - mu_offset_[0], n1 = mu_offset_[2] - mu_offset_[1];
  const int n2 = mu_offset_[3] - mu_offset_[2], n12 = n1 * n2;
  {
    // The current point's outer product b (x) c of the last two inputs.
    const double* c1 = mu_cur_.data() + mu_offset_[1];
    const double* c2 = mu_cur_.data() + mu_offset_[2];
    double* o = outer_cur_.data();
    if (n2 <= 8) {
      // One 8-double vector per i1 (mu_cur_ and outer_cur_ have room past their ends): each store's
      // lanes past n2 are overwritten by the next one.
      Vec8 cv;
      std::memcpy(&cv, c2, sizeof(cv));
      for (int i1 = 0; i1 < n1; ++i1, o += n2) {
        const Vec8 ov = c1[i1] * cv;
        std::memcpy(o, &ov, sizeof(ov));
      }
    } else {
      for (int i1 = 0; i1 < n1; ++i1, o += n2) {
        const double b = c1[i1];
        for (int i2 = 0; i2 < n2; ++i2) o[i2] = b * c2[i2];
      }
    }
  }
  const double* a = mu_prev_.data();
  // The memberships are not normalised: the previous point's scale goes into the step, the current one's
  // into the result (the guard's bound |step| per update holds as before: the normalised products are <= 1).
  const double scaled_step = step * scale_prev_;
  if (update) {
    const double limit = options_.max_abs_conclusion_rpm;
    if (!std::isfinite(step)) {
      std::ostringstream os;
      os << "learner '" << learner_->name()
         << "' refused the step (a parameter would become non-finite), step = " << step << " rpm";
      Trip(t, os.str(), false);
      update = false;
    } else if (max_abs_bound_ + std::abs(step) > limit) {
      // Check the candidate conclusions exactly before applying them: they are computed by the very
      // update below, into a copy, which replaces the conclusions only if every one passes.
      candidate_ = w;
      const double y = scale_cur_ * UpdateAndContract<true>(candidate_.data(),
                                                            n0,
                                                            n12,
                                                            a,
                                                            outer_prev_.data(),
                                                            scaled_step,
                                                            mu_cur_.data(),
                                                            outer_cur_.data());
      Eigen::Index worst_rule = 0;
      double worst = 0.0;
      for (Eigen::Index l = 0; l < candidate_.size(); ++l) {
        const double value = std::abs(candidate_[l]);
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
      if (worst <= limit) {
        model_.EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) { omega.swap(candidate_); });
        max_abs_bound_ = worst;
        ++status_.updates;
        return y;
      }
      std::ostringstream os;
      os << "conclusion omega_" << worst_rule << " would reach |omega_" << worst_rule << "| = " << worst
         << " rpm, expected finite and |omega_l| <= " << limit << " rpm (max_abs_conclusion_rpm)";
      Trip(t, os.str(), false);
      update = false;
    } else {
      max_abs_bound_ += std::abs(step);
    }
  }
  const double* c = mu_cur_.data();
  if (update) {
    ++status_.updates;  // eq. (37) with the anterior activation, fused with the inference
    return scale_cur_ * model_.EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) {
      return UpdateAndContract<true>(
          omega.data(), n0, n12, a, outer_prev_.data(), scaled_step, c, outer_cur_.data());
    });
  }
  return scale_cur_ *
         UpdateAndContract<false>(w.data(), n0, n12, a, outer_prev_.data(), 0.0, c, outer_cur_.data());
}

void FeedbackErrorLearningController::Trip(double t, const std::string& what, bool restore_snapshot) {
  if (restore_snapshot) model_.EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) { omega = snapshot_; });
  if (learner_ != nullptr) learner_->ResetOnlineState();
  status_.learning_enabled = false;
  status_.diverged = true;
  status_.diverged_at_t = t;
  std::ostringstream os;
  os << "learning stopped at t = " << t << " s after " << status_.updates << " updates: " << what
     << "; the last good model (snapshot every " << options_.snapshot_period_steps
     << " updates) is kept and control continues with it";
  status_.message = os.str();
}

bool FeedbackErrorLearningController::UpdateModel(const double* x, double omega_p, double t) {
  if (!learner_->Update(std::span<const double>(x, 3), omega_p, &model_)) {
    std::ostringstream os;
    os << "learner '" << learner_->name()
       << "' refused the step (a parameter would become non-finite), omega_p = " << omega_p << " rpm";
    Trip(t, os.str());
    return false;
  }
  const Eigen::VectorXd& w = model_.conclusions();
  const double limit = options_.max_abs_conclusion_rpm;
  if (!(w.array().abs() <= limit).all()) {
    Eigen::Index worst = 0;
    for (Eigen::Index l = 0; l < w.size(); ++l) {
      if (!std::isfinite(w[l])) {
        worst = l;
        break;
      }
      if (std::abs(w[l]) > std::abs(w[worst])) worst = l;
    }
    std::ostringstream os;
    os << "conclusion omega_" << worst << " = " << w[worst]
       << " rpm, expected finite and |omega_l| <= " << limit << " rpm (max_abs_conclusion_rpm)";
    Trip(t, os.str());
    return false;
  }
  ++status_.updates;
  if (++since_snapshot_ >= options_.snapshot_period_steps) {
    snapshot_ = w;
    since_snapshot_ = 0;
  }
  return true;
}

ControllerOutput FeedbackErrorLearningController::Step(const ControllerInput& input) {
  ++status_.steps;
  ControllerOutput out;
  out.omega_p = options_.p_gain * (input.y_ref - input.y);
  const double signals[3] = {input.y_ref, input.y, input.v};
  double x[3];
  for (int j = 0; j < 3; ++j) x[j] = signals[source_[j]];

  const bool previous = options_.activation == FelActivation::kPrevious;
  if (fused_) {
    bool update = false;
    if (status_.learning_enabled && have_prev_) {
      if (options_.freeze_when_saturated && prev_saturated_) {
        ++status_.frozen_steps;
      } else {
        update = true;
      }
    }
    const bool cur_valid = Memberships(x, mu_cur_.data(), &scale_cur_);
    if (update && !mu_prev_valid_) {
      // The previous point took the generic path: so does its update.
      snapshot_ = model_.conclusions();
      UpdateModel(x_prev_.data(), out.omega_p, input.t);
      max_abs_bound_ = ExactMaxAbsConclusion();
      update = false;
    }
    if (cur_valid) {
      out.omega_comp = FusedStep(update, fused_alpha_ * out.omega_p, input.t);
    } else {
      if (update) {
        snapshot_ = model_.conclusions();
        UpdateModel(x_prev_.data(), out.omega_p, input.t);
        max_abs_bound_ = ExactMaxAbsConclusion();
      }
      out.omega_comp = model_.Evaluate(std::span<const double>(x, 3));
    }
    mu_prev_.swap(mu_cur_);
    outer_prev_.swap(outer_cur_);
    std::swap(scale_prev_, scale_cur_);
    mu_prev_valid_ = cur_valid;
  } else if (status_.learning_enabled && previous && have_prev_) {
    if (options_.freeze_when_saturated && prev_saturated_) {
      ++status_.frozen_steps;
    } else {
      UpdateModel(x_prev_.data(), out.omega_p, input.t);
    }
  }
  if (options_.compensation && !fused_) out.omega_comp = model_.Evaluate(std::span<const double>(x, 3));
  const double raw = out.omega_p + out.omega_comp;
  const double lim = options_.omega_max_rpm;
  out.omega_ref = std::clamp(raw, -lim, lim);
  const bool saturated = raw != out.omega_ref;
  if (status_.learning_enabled && !previous) {
    if (options_.freeze_when_saturated && saturated) {
      ++status_.frozen_steps;
    } else {
      UpdateModel(x, out.omega_p, input.t);
    }
  }
  std::copy(x, x + 3, x_prev_.begin());
  have_prev_ = true;
  prev_saturated_ = saturated;
  return out;
}

}  // namespace nf
