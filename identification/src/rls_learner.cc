// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/rls_learner.h"

#include <cmath>

#include "learner_util.h"
#include "nf/identification/metrics.h"

namespace nf {

LearnerSpecs RlsLearner::specs() const {
  LearnerSpecs s;
  s.online = true;
  s.tunes_conclusions = true;
  return s;
}

bool RlsLearner::Step(const Eigen::VectorXd& phi, double error, Eigen::Ref<Eigen::VectorXd> omega) {
  const Eigen::Index r = phi.size();
  if (covariance_.rows() != r) covariance_ = options_.initial_covariance * Eigen::MatrixXd::Identity(r, r);
  p_phi_.noalias() = covariance_.selfadjointView<Eigen::Lower>() * phi;
  const double denominator = options_.forgetting_factor + phi.dot(p_phi_);
  if (!(denominator > 0.0) || !std::isfinite(denominator) || !std::isfinite(error)) return false;
  const Eigen::VectorXd gain = p_phi_ / denominator;
  const Eigen::VectorXd next = omega + error * gain;
  if (!next.allFinite()) return false;
  omega = next;
  // P <- (P - k phi' P) / lambda = (P - p_phi p_phi' / denominator) / lambda (lower triangle kept).
  covariance_.selfadjointView<Eigen::Lower>().rankUpdate(p_phi_, -1.0 / denominator);
  if (options_.forgetting_factor < 1.0) {
    const double bound = options_.max_mean_covariance * static_cast<double>(r);
    if (bound <= 0.0 || covariance_.diagonal().sum() <= bound * options_.forgetting_factor) {
      covariance_ /= options_.forgetting_factor;
    }
  }
  return true;
}

LearnerSummary RlsLearner::Fit(const Dataset& data, FuzzySystem* model,
                               const std::vector<LearnerCallback*>& callbacks) {
  internal::Stopwatch watch;
  LearnerSummary summary;
  summary.iteration_unit = "passes";
  std::string error;
  const bool valid = options_.IsValid(&error);
  if (!internal::BeginFit(name(), valid, error, data, *model, &summary)) return summary;
  summary.initial_cost = HalfMeanSquaredError(*model, data);
  summary.num_parameters_tuned = model->num_rules();
  const internal::BasisCache basis(*model, data.inputs);
  Eigen::VectorXd omega = model->conclusions();
  const Eigen::MatrixXd saved_covariance = covariance_;
  Eigen::VectorXd phi(model->num_rules());
  summary.termination_type = TerminationType::kConvergence;
  summary.message = "one pass per requested pass";
  for (int pass = 1; pass <= options_.passes; ++pass) {
    double sse = 0.0;
    for (int k = 0; k < data.num_samples(); ++k) {
      basis.Basis(k, phi.data());
      const double e = data.outputs[k] - phi.dot(omega);
      sse += e * e;
      if (!Step(phi, e, omega)) {
        covariance_ = saved_covariance;
        summary.termination_type = TerminationType::kFailure;
        summary.message = "non-finite update at sample " + std::to_string(k);
        summary.final_cost = summary.initial_cost;
        summary.wall_time_seconds = watch.Seconds();
        return summary;
      }
    }
    model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) { w = omega; });
    const double cost = 0.5 * sse / data.num_samples();
    summary.cost_history.push_back(cost);
    summary.iterations = pass;
    if (internal::NotifyCallbacks(callbacks, IterationInfo{pass, cost, watch.Seconds(), model})) {
      summary.termination_type = TerminationType::kUserSuccess;
      summary.message = "stopped by a callback";
      break;
    }
  }
  summary.final_cost = HalfMeanSquaredError(*model, data);
  summary.wall_time_seconds = watch.Seconds();
  return summary;
}

bool RlsLearner::Update(std::span<const double> x, double error, FuzzySystem* model) {
  phi_.resize(model->num_rules());
  model->NormalizedBasis(x, &phi_);
  return model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) { return Step(phi_, error, omega); });
}

}  // namespace nf
