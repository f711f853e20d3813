#include "nf/identification/arx_learner.h"

#include "learner_util.h"
#include "nf/core/linear_model.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/metrics.h"

namespace nf {

LearnerSpecs ArxLearner::specs() const {
  LearnerSpecs s;
  s.tunes_conclusions = true;
  s.creates_model = true;
  s.iteration_unit = "solves";
  return s;
}

namespace {
// The normal equations of `coefficients` coefficients, two copies of the model and vectors per sample.
MemoryEstimate ArxMemory(double samples, double coefficients) {
  MemoryEstimate estimate;
  estimate.bytes = DenseNormalEquationsBytes(coefficients) + 2.0 * internal::ModelBytes(1.0, 0.0) +
                   internal::Doubles(5.0 * samples + 3.0 * coefficients);
  estimate.what =
      "the normal equations of " + std::to_string(static_cast<long long>(coefficients)) + " ARX coefficients";
  estimate.advice = "use fewer samples or fewer regressors";
  return estimate;
}
}  // namespace

MemoryEstimate ArxLearner::EstimateMemory(const Dataset& data, const TunableModel& model) const {
  return ArxMemory(data.num_samples(), model.ParameterBlockSize(ParameterBlock::kConsequents));
}

MemoryEstimate ArxLearner::EstimateCreateMemory(const Dataset& data, int) const {
  return ArxMemory(data.num_samples(), data.num_inputs() + 1.0);
}

namespace {
// theta by the ridge normal equations into *model; false (model unchanged) if they are singular.
bool SolveArx(const Dataset& data, double ridge, const Learner::FitContext& context, LinearModel* model,
              LearnerSummary* summary) {
  const int size = model->ParameterBlockSize(ParameterBlock::kConsequents);
  summary->num_parameters_tuned = size;
  Eigen::VectorXd theta;
  if (!SolveConclusionsNormalEquations(
          *model, data, Eigen::VectorXd(), ridge, Eigen::VectorXd::Zero(size), &theta)) {
    summary->termination_type = TerminationType::kFailure;
    summary->message = "singular normal equations (collinear regressors and ridge = 0)";
    return false;
  }
  model->SetParameterBlock(ParameterBlock::kConsequents, theta);
  summary->iterations = 1;
  const double cost = HalfMeanSquaredError(*model, data);
  summary->cost_history.push_back(cost);
  summary->termination_type = TerminationType::kConvergence;
  summary->message = "normal equations solved";
  if (context.Notify(IterationInfo{1, cost, 0.0, model})) {
    summary->termination_type = TerminationType::kUserSuccess;
    summary->message = "stopped by a callback";
  }
  return true;
}
}  // namespace

void ArxLearner::FitImpl(const Dataset& data, TunableModel* model, const FitContext& context,
                         LearnerSummary* summary) {
  auto* linear = dynamic_cast<LinearModel*>(model);
  if (linear == nullptr) {
    summary->message =
        "arx creates its own model (a linear one) and re-estimates only such a model; "
        "put it first in the chain";
    return;
  }
  LinearModel trial = *linear;
  if (SolveArx(data, options_.ridge, context, &trial, summary)) *linear = trial;
}

std::unique_ptr<TunableModel> ArxLearner::CreateImpl(const Dataset& data, int, const FitContext& context,
                                                     LearnerSummary* summary) {
  auto model = std::make_unique<LinearModel>(data.input_names, data.output_name);
  if (!SolveArx(data, options_.ridge, context, model.get(), summary)) return nullptr;
  return model;
}

}  // namespace nf
