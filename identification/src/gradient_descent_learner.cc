// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/gradient_descent_learner.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "learner_util.h"
#include "nf/core/options.h"
#include "nf/identification/metrics.h"

namespace nf {

bool GradientDescentLearner::Options::IsValid(std::string* error) const {
  NF_OPTION_GT(alpha, 0.0);
  NF_OPTION_GE(max_epochs, 1);
  NF_OPTION_CHECK(mode == "sequential" || mode == "shuffled" || mode == "batch",
                  "mode = " + mode + ", expected one of sequential, shuffled, batch");
  NF_OPTION_GE(tolerance, 0.0);
  return true;
}

LearnerSpecs GradientDescentLearner::specs() const {
  LearnerSpecs s;
  s.online = true;
  s.tunes_conclusions = true;
  return s;
}

LearnerSummary GradientDescentLearner::Fit(const Dataset& data, FuzzySystem* model,
                                           const std::vector<LearnerCallback*>& callbacks) {
  internal::Stopwatch watch;
  LearnerSummary summary;
  summary.iteration_unit = "epochs";
  std::string error;
  const bool valid = options_.IsValid(&error);
  if (!internal::BeginFit(name(), valid, error, data, *model, &summary)) return summary;
  const int n = data.num_samples(), rules = model->num_rules();
  summary.num_parameters_tuned = rules;
  const internal::BasisCache basis(*model, data.inputs);  // memberships do not change: cache them once
  Eigen::VectorXd omega = model->conclusions();
  const Eigen::VectorXd start = omega;
  Eigen::VectorXd phi(rules), gradient(rules);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(options_.seed);
  const bool batch = options_.mode == "batch";
  auto epoch_cost = [&](const Eigen::VectorXd& w) {
    double sse = 0.0;
    for (int k = 0; k < n; ++k) {
      basis.Basis(k, phi.data());
      const double e = phi.dot(w) - data.outputs[k];
      sse += e * e;
    }
    return 0.5 * sse / n;
  };
  summary.initial_cost = epoch_cost(omega);
  double previous = summary.initial_cost;
  summary.termination_type = TerminationType::kNoConvergence;
  summary.message = "epoch budget reached";
  for (int epoch = 1; epoch <= options_.max_epochs; ++epoch) {
    if (options_.mode == "shuffled") std::shuffle(order.begin(), order.end(), rng);
    double sse = 0.0;  // per-sample mode: the a-priori errors of this epoch
    if (batch) gradient.setZero();
    for (int i = 0; i < n; ++i) {
      const int k = order[i];
      basis.Basis(k, phi.data());
      const double e = data.outputs[k] - phi.dot(omega);  // y - Y
      sse += e * e;
      if (batch) {
        gradient.noalias() += e * phi;
      } else {
        omega.noalias() += (options_.alpha * e) * phi;  // eq. (35): phi = d / sum d
      }
    }
    if (batch) omega.noalias() += (options_.alpha / n) * gradient;
    if (!omega.allFinite()) {
      summary.termination_type = TerminationType::kFailure;
      summary.message = "conclusions became non-finite at epoch " + std::to_string(epoch) + " (alpha too large?)";
      summary.iterations = epoch;
      summary.final_cost = summary.initial_cost;
      summary.wall_time_seconds = watch.Seconds();
      model->mutable_conclusions() = start;
      return summary;  // model unchanged
    }
    // Per-sample mode reports the mean a-priori error of the epoch (no extra pass); batch the exact cost.
    const double cost = batch ? epoch_cost(omega) : 0.5 * sse / n;
    summary.cost_history.push_back(cost);
    summary.iterations = epoch;
    model->mutable_conclusions() = omega;
    IterationInfo info{epoch, cost, watch.Seconds(), model};
    if (internal::NotifyCallbacks(callbacks, info)) {
      summary.termination_type = TerminationType::kUserSuccess;
      summary.message = "stopped by a callback";
      break;
    }
    if (options_.tolerance > 0.0 && epoch > 1 && previous - cost <= options_.tolerance * previous) {
      summary.termination_type = TerminationType::kConvergence;
      summary.message = "relative cost decrease below tolerance";
      break;
    }
    previous = cost;
  }
  model->mutable_conclusions() = omega;
  summary.final_cost = HalfMeanSquaredError(*model, data);
  summary.wall_time_seconds = watch.Seconds();
  return summary;
}

bool GradientDescentLearner::Update(std::span<const double> x, double error, FuzzySystem* model) {
  phi_.resize(model->num_rules());
  model->NormalizedBasis(x, &phi_);
  const double step = options_.alpha * error;
  if (!std::isfinite(step)) return false;
  Eigen::VectorXd& omega = model->mutable_conclusions();
  for (Eigen::Index l = 0; l < phi_.size(); ++l) {
    if (!std::isfinite(omega[l] + step * phi_[l])) return false;
  }
  omega.noalias() += step * phi_;  // eq. (35) / (37) with error = desired - predicted
  return true;
}

}  // namespace nf
