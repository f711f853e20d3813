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
    mu_prev_.assign(mu_offset_[3], 0.0);
    mu_cur_.assign(mu_offset_[3], 0.0);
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
    for (int i = 0; i < p.size(); ++i) sum += m[i] = p.sets[i].Value(xc);
    if (!(sum > 1e-300) || !std::isfinite(sum)) return false;
    const double inv = 1.0 / sum;
    for (int i = 0; i < p.size(); ++i) m[i] *= inv;
  }
  return true;
}

double FeedbackErrorLearningController::FusedStep(bool update, double step, double t) {
  Eigen::VectorXd& w = model_.mutable_conclusions();
  const int n0 = mu_offset_[1] - mu_offset_[0], n1 = mu_offset_[2] - mu_offset_[1];
  const int n2 = mu_offset_[3] - mu_offset_[2];
  const double* p0 = mu_prev_.data();
  const double* p1 = p0 + mu_offset_[1];
  const double* p2 = p0 + mu_offset_[2];
  const double* c0 = mu_cur_.data();
  const double* c1 = c0 + mu_offset_[1];
  const double* c2 = c0 + mu_offset_[2];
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
      double worst = 0.0;
      int worst_rule = 0;
      for (int i0 = 0, l = 0; i0 < n0; ++i0) {
        for (int i1 = 0; i1 < n1; ++i1) {
          const double a = step * p0[i0] * p1[i1];
          for (int i2 = 0; i2 < n2; ++i2, ++l) {
            const double c = std::abs(w[l] + a * p2[i2]);
            if (!(c <= worst)) {
              worst = c;
              worst_rule = l;
            }
          }
        }
      }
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
  double y = 0.0;
  if (update) {
    for (int i0 = 0, l = 0; i0 < n0; ++i0) {
      for (int i1 = 0; i1 < n1; ++i1) {
        const double a = step * p0[i0] * p1[i1];
        const double b = c0[i0] * c1[i1];
        double acc = 0.0;
        for (int i2 = 0; i2 < n2; ++i2, ++l) {
          const double v = w[l] + a * p2[i2];
          w[l] = v;
          acc += c2[i2] * v;
        }
        y += b * acc;
      }
    }
    ++status_.updates;
  } else {
    for (int i0 = 0, l = 0; i0 < n0; ++i0) {
      for (int i1 = 0; i1 < n1; ++i1) {
        const double b = c0[i0] * c1[i1];
        double acc = 0.0;
        for (int i2 = 0; i2 < n2; ++i2, ++l) acc += c2[i2] * w[l];
        y += b * acc;
      }
    }
  }
  return y;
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
    mu_prev_.swap(mu_cur_);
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
