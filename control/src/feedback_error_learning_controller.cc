#include "nf/control/feedback_error_learning_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "nf/core/check.h"
#include "nf/core/options.h"
#include "nf/identification/gradient_descent_learner.h"

namespace nf {

const char* FelActivationToString(FelActivation activation) {
  switch (activation) {
    case FelActivation::kPrevious: return "previous";
    case FelActivation::kCurrent: return "current";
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
  NF_OPTION_CHECK(std::isfinite(p_gain) && std::isfinite(omega_max_rpm), "p_gain and omega_max_rpm must be finite");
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
    const auto* it = std::find_if(std::begin(kSignals), std::end(kSignals),
                                  [&](const char* s) { return names[j] == s; });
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
    NF_THROW_UNLESS(false, "FeedbackErrorLearningController: the inverse model's inputs are ["
                               << os.str() << "], expected a permutation of [y_ref, y, v]");
  }
  if (options_.learning) {
    NF_THROW_UNLESS(learner_ != nullptr, "FeedbackErrorLearningController: learning = true needs a learner");
    NF_THROW_UNLESS(learner_->specs().online, "FeedbackErrorLearningController: learner '"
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
    mu_cur_.assign(mu_offset_[3], 0.0);
    phi_prev_.setZero(initial_model_.num_rules());
    phi_cur_.setZero(initial_model_.num_rules());
    for (int j = 0; j < 3; ++j) {
      const Partition& p = initial_model_.input(j);
      UniformGaussian& u = uniform_[j];
      u.enabled = p.size() >= 2 && p.IsUniformGrid() && p.sets[0].shape == MembershipShape::kGaussian;
      if (!u.enabled) continue;
      u.b0 = p.sets[0].center;
      u.inv_c = 1.0 / p.sets[0].width;
      u.delta = (p.sets[1].center - p.sets[0].center) * u.inv_c;
      // Relative to the nearest centre k, the step from k + s to k + s + 1 (s >= 0) multiplies by
      // e exp(-delta^2 (s + 1/2)) and the step from k - s to k - s - 1 by exp(-delta^2 (s + 1/2)) / e.
      u.q_up.resize(p.size());
      u.q_down.resize(p.size());
      for (int i = 0; i < p.size(); ++i) u.q_up[i] = u.q_down[i] = std::exp(-u.delta * u.delta * (i + 0.5));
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

bool FeedbackErrorLearningController::Memberships(const double* x, double* mu) const {
  for (int j = 0; j < 3; ++j) {
    const Partition& p = model_.input(j);
    const double xc = std::clamp(x[j], p.lo, p.hi);
    double* m = mu + mu_offset_[j];
    double sum = 0.0;
    const UniformGaussian& u = uniform_[j];
    if (u.enabled) {
      // mu_i = h_i exp(-0.5 (z - i delta)^2), z = (x - b_0) / c: from the nearest centre k outwards with
      // mu_{i+1} / mu_i = e q_up[i] and mu_{i-1} / mu_i = q_down[i] / e, e = exp(delta z) (2 exp calls).
      const int n = p.size();
      const double z = (xc - u.b0) * u.inv_c;
      const int k = std::clamp(static_cast<int>(std::lround(z / u.delta)), 0, n - 1);
      const double dz = z - k * u.delta;
      const double e = std::exp(u.delta * dz), inv_e = 1.0 / e;
      m[k] = std::exp(-0.5 * dz * dz);
      for (int i = k; i + 1 < n; ++i) m[i + 1] = m[i] * e * u.q_up[i - k];
      for (int i = k; i > 0; --i) m[i - 1] = m[i] * inv_e * u.q_down[k - i];
      for (int i = 0; i < n; ++i) sum += m[i] *= p.sets[i].height;
    } else {
      for (int i = 0; i < p.size(); ++i) sum += m[i] = p.sets[i].Value(xc);
    }
    if (!(sum > 1e-300) || !std::isfinite(sum)) return false;
    const double inv = 1.0 / sum;
    for (int i = 0; i < p.size(); ++i) m[i] *= inv;
  }
  return true;
}

double FeedbackErrorLearningController::FusedStep(bool update, double step, double t) {
  Eigen::VectorXd& w = model_.mutable_conclusions();
  // The current point's normalised basis, flat: phi_l = c0[i0] c1[i1] c2[i2], rule l = (i0 n1 + i1) n2 + i2.
  const int n0 = mu_offset_[1] - mu_offset_[0], n1 = mu_offset_[2] - mu_offset_[1];
  const int n2 = mu_offset_[3] - mu_offset_[2];
  const double* c0 = mu_cur_.data();
  const double* c1 = c0 + mu_offset_[1];
  const double* c2 = c0 + mu_offset_[2];
  double* phi = phi_cur_.data();
  for (int i0 = 0; i0 < n0; ++i0) {
    for (int i1 = 0; i1 < n1; ++i1, phi += n2) {
      const double b = c0[i0] * c1[i1];
      for (int i2 = 0; i2 < n2; ++i2) phi[i2] = b * c2[i2];
    }
  }
  if (update) {
    const double limit = options_.max_abs_conclusion_rpm;
    if (!std::isfinite(step)) {
      std::ostringstream os;
      os << "learner '" << learner_->name() << "' refused the step (a parameter would become non-finite), step = "
         << step << " rpm";
      Trip(t, os.str(), false);
      update = false;
    } else if (max_abs_bound_ + std::abs(step) > limit) {
      // Check the candidate conclusions exactly before applying them.
      Eigen::Index worst_rule = 0;
      const double worst = (w + step * phi_prev_).cwiseAbs().maxCoeff(&worst_rule);
      if (!(worst <= limit)) {
        std::ostringstream os;
        os << "conclusion omega_" << worst_rule << " would reach |omega_" << worst_rule << "| = " << worst
           << " rpm, expected finite and |omega_l| <= " << limit << " rpm (max_abs_conclusion_rpm)";
        Trip(t, os.str(), false);
        update = false;
      } else {
        max_abs_bound_ = worst;
      }
    } else {
      max_abs_bound_ += std::abs(step);
    }
  }
  if (update) {
    w.noalias() += step * phi_prev_;  // eq. (37) with the anterior activation
    ++status_.updates;
  }
  return phi_cur_.dot(w);
}

void FeedbackErrorLearningController::Trip(double t, const std::string& what, bool restore_snapshot) {
  if (restore_snapshot) model_.mutable_conclusions() = snapshot_;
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
    os << "learner '" << learner_->name() << "' refused the step (a parameter would become non-finite), omega_p = "
       << omega_p << " rpm";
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
    os << "conclusion omega_" << worst << " = " << w[worst] << " rpm, expected finite and |omega_l| <= "
       << limit << " rpm (max_abs_conclusion_rpm)";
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
    const bool cur_valid = Memberships(x, mu_cur_.data());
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
    phi_prev_.swap(phi_cur_);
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
