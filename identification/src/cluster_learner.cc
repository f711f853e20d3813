#include "nf/identification/cluster_learner.h"

#include <span>

#include "learner_util.h"
#include "nf/identification/metrics.h"

namespace nf {

LearnerSpecs ClusterLearner::specs() const {
  LearnerSpecs s;
  s.tunes_conclusions = true;
  return s;
}

LearnerSummary ClusterLearner::Fit(const Dataset& data, FuzzySystem* model,
                                   const std::vector<LearnerCallback*>& callbacks) {
  internal::Stopwatch watch;
  LearnerSummary summary;
  summary.iteration_unit = "passes";
  std::string error;
  const bool valid = options_.IsValid(&error);
  if (!internal::BeginFit(name(), valid, error, data, *model, &summary)) return summary;
  summary.initial_cost = HalfMeanSquaredError(*model, data);
  const int rules = model->num_rules();
  numerators_ = Eigen::VectorXd::Zero(rules);
  denominators_ = Eigen::VectorXd::Zero(rules);
  Eigen::VectorXd d(rules);
  for (int k = 0; k < data.num_samples(); ++k) {
    // eq. (9), then (10-11)
    model->FiringStrengths(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), &d);
    numerators_ += data.outputs[k] * d;
    denominators_ += d;
  }
  int kept = 0;
  model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) {
    for (int l = 0; l < rules; ++l) {
      if (denominators_[l] > options_.min_firing_sum) {
        omega[l] = numerators_[l] / denominators_[l];  // eq. (13)
      } else {
        ++kept;
      }
    }
  });
  summary.iterations = 1;
  summary.num_parameters_tuned = rules;
  summary.final_cost = HalfMeanSquaredError(*model, data);
  summary.cost_history = {summary.final_cost};
  summary.termination_type = TerminationType::kConvergence;
  summary.message = std::to_string(rules - kept) + " rules extracted, " + std::to_string(kept) +
                    " without data kept their previous conclusion";
  summary.wall_time_seconds = watch.Seconds();
  IterationInfo info{1, summary.final_cost, summary.wall_time_seconds, model};
  internal::NotifyCallbacks(callbacks, info);
  return summary;
}

}  // namespace nf
