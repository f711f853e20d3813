#include "nf/identification/online_learner.h"

#include <cmath>

#include "nf/core/check.h"
#include "nf/identification/learner.h"
#include "nf/identification/learner_registry.h"

namespace nf {

OnlineStepResult BoundedUpdate(OnlineLearner* learner, std::span<const double> x, double error,
                               double max_abs_conclusion, FuzzySystem* model) {
  OnlineStepResult result;
  const bool check = !(max_abs_conclusion == std::numeric_limits<double>::infinity());
  Eigen::VectorXd saved;
  if (check) saved = model->conclusions();
  if (!learner->Update(x, error, model)) {
    result.outcome = OnlineStepResult::Outcome::kNonFinite;
    return result;
  }
  if (check) {
    const Eigen::VectorXd& w = model->conclusions();
    if (!(w.array().abs() <= max_abs_conclusion).all()) {
      Eigen::Index worst = 0;
      for (Eigen::Index l = 0; l < w.size(); ++l) {
        if (!std::isfinite(w[l])) {
          worst = l;
          break;
        }
        if (std::abs(w[l]) > std::abs(w[worst])) worst = l;
      }
      result.outcome = OnlineStepResult::Outcome::kOutOfBound;
      result.worst_conclusion = worst;
      result.worst_value = w[worst];
      model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) { omega = saved; });
      return result;
    }
  }
  result.outcome = OnlineStepResult::Outcome::kApplied;
  return result;
}

OnlineStepResult OnlineLearner::UpdateThenPredict(const OnlineStep& step, FuzzySystem* model) {
  OnlineStepResult result;
  if (step.update) result = BoundedUpdate(this, step.x, step.error, step.max_abs_conclusion, model);
  result.prediction = model->Evaluate(step.x_next);
  return result;
}

std::unique_ptr<OnlineLearner> CreateOnlineLearner(const std::string& name, YamlReader* options) {
  std::unique_ptr<Learner> learner = CreateLearner(name, options);
  OnlineLearner* online = learner->online();
  if (online == nullptr) {
    std::string names;
    for (const LearnerEntry& entry : AvailableLearners()) {
      if (entry.factory(nullptr)->online() != nullptr) names += (names.empty() ? "" : ", ") + entry.name;
    }
    NF_THROW_UNLESS(false, "learner '" << name << "' has no online step; online learners: " << names);
  }
  learner.release();  // now owned through its OnlineLearner base
  return std::unique_ptr<OnlineLearner>(online);
}

}  // namespace nf
