#include "nf/identification/learner.h"

#include <cstdio>
#include <sstream>

#include "learner_util.h"
#include "nf/core/check.h"
#include "nf/core/memory_budget.h"
#include "nf/identification/metrics.h"

namespace nf {

const char* TerminationTypeToString(TerminationType type) {
  switch (type) {
    case TerminationType::kConvergence:
      return "CONVERGENCE";
    case TerminationType::kNoConvergence:
      return "NO_CONVERGENCE";
    case TerminationType::kUserSuccess:
      return "USER_SUCCESS";
    case TerminationType::kUserFailure:
      return "USER_FAILURE";
    case TerminationType::kFailure:
      return "FAILURE";
  }
  return "UNKNOWN";
}

std::string LearnerSummary::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer,
                sizeof(buffer),
                "%s: %s, %d %s, cost %.4g -> %.4g, %.3g s",
                learner.c_str(),
                TerminationTypeToString(termination_type),
                iterations,
                iteration_unit.c_str(),
                initial_cost,
                final_cost,
                wall_time_seconds);
  std::string report = buffer;
  if (termination_type == TerminationType::kFailure || termination_type == TerminationType::kUserFailure) {
    report += " (" + message + ")";
  }
  return report;
}

std::string LearnerSummary::FullReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "Learner summary (" << learner << ")\n"
     << "  termination:        " << TerminationTypeToString(termination_type) << "\n"
     << "  message:            " << message << "\n"
     << "  " << iteration_unit << ": " << iterations << "\n"
     << "  parameters tuned:   " << num_parameters_tuned << "\n"
     << "  initial cost:       " << initial_cost << "\n"
     << "  final cost:         " << final_cost << "\n"
     << "  wall time (s):      " << wall_time_seconds << "\n";
  if (!cost_history.empty()) {
    os << "  cost history:      ";
    for (double c : cost_history) os << " " << c;
    os << "\n";
  }
  return os.str();
}

namespace {

// "" if data fits model (names, sizes, finite values), else what is wrong.
std::string CheckDataMatchesModel(const Dataset& data, const TunableModel& model) {
  std::ostringstream os;
  if (data.input_names != model.input_names()) {
    os << "data inputs (";
    for (size_t i = 0; i < data.input_names.size(); ++i) os << (i ? "," : "") << data.input_names[i];
    os << ") differ from the model's (";
    const auto names = model.input_names();
    for (size_t i = 0; i < names.size(); ++i) os << (i ? "," : "") << names[i];
    os << ")";
    return os.str();
  }
  if (data.inputs.rows() != data.outputs.size() || data.inputs.cols() != model.num_inputs()) {
    os << "data has " << data.inputs.rows() << "x" << data.inputs.cols() << " inputs and "
       << data.outputs.size() << " outputs";
    return os.str();
  }
  if (data.num_samples() < 1) return "data has no samples";
  if (!data.inputs.allFinite() || !data.outputs.allFinite()) return "data holds a non-finite value";
  return "";
}

// "" if the learner can tune every set of model, else the rest of a message after the learner's name.
std::string CheckSetShapes(const LearnerSpecs& specs, const TunableModel& model) {
  if (!specs.gaussian_sets_only) return "";
  const int j = model.FirstNonGaussianInput();
  if (j < 0) return "";
  return " tunes Gaussian sets only; input '" + model.input_names()[j] + "' has triangular sets";
}

class Context final : public Learner::FitContext {
 public:
  Context(const std::vector<LearnerCallback*>* callbacks, int threads)
      : callbacks_(callbacks), threads_(threads) {}
  double Seconds() const override { return watch_.Seconds(); }
  int threads() const override { return threads_; }
  bool Notify(IterationInfo info) const override {
    info.elapsed_seconds = watch_.Seconds();
    bool stop = false;
    for (LearnerCallback* callback : *callbacks_) {
      if (callback != nullptr && callback->OnIteration(info)) stop = true;
    }
    return stop;
  }

 private:
  internal::Stopwatch watch_;
  const std::vector<LearnerCallback*>* callbacks_;
  int threads_ = 1;
};

}  // namespace

FuzzySystem& RequireGridModel(TunableModel* model, const std::string& learner) {
  auto* grid = dynamic_cast<FuzzySystem*>(model);
  NF_THROW_UNLESS(grid != nullptr,
                  "learner '" << learner << "' initialises grid models (FuzzySystem) only; "
                              << "this model is not one (" << model->num_inputs() << " inputs, "
                              << model->num_rules() << " rules)");
  return *grid;
}

MemoryEstimate Learner::EstimateMemory(const Dataset& data, const TunableModel& model) const {
  MemoryEstimate estimate;
  estimate.bytes = 2.0 * internal::ModelBytes(model) + internal::Doubles(4.0 * data.num_samples());
  estimate.what = "two copies of the model (" + std::to_string(model.num_rules()) + " rules)";
  estimate.advice = "use fewer sets per input";
  return estimate;
}

LearnerSummary Learner::Fit(const Dataset& data, TunableModel* model,
                            const std::vector<LearnerCallback*>& callbacks, int threads) {
  const Context context(&callbacks, threads);
  LearnerSummary summary;
  summary.learner = name();
  summary.iteration_unit = specs().iteration_unit;
  summary.termination_type = TerminationType::kFailure;
  std::string error;
  if (!OptionsAreValid(&error)) {
    summary.message = "invalid options: " + error;
  } else if (const std::string data_error = CheckDataMatchesModel(data, *model); !data_error.empty()) {
    summary.message = data_error;
  } else if (const std::string shape_error = CheckSetShapes(specs(), *model); !shape_error.empty()) {
    summary.message = name() + shape_error;
  } else {
    const MemoryEstimate memory = EstimateMemory(data, *model);
    RequireMemory(memory.bytes, "learner '" + name() + "': " + memory.what, memory.advice);
    summary.initial_cost = HalfMeanSquaredError(*model, data, threads);
    FitImpl(data, model, context, &summary);
    summary.final_cost = summary.termination_type == TerminationType::kFailure
                             ? summary.initial_cost
                             : HalfMeanSquaredError(*model, data, threads);
  }
  summary.wall_time_seconds = context.Seconds();
  return summary;
}

LearnerSummary Learner::Create(const Dataset& data, int order, std::unique_ptr<TunableModel>* model,
                               const std::vector<LearnerCallback*>& callbacks) {
  const Context context(&callbacks, 1);
  LearnerSummary summary;
  summary.learner = name();
  summary.iteration_unit = specs().iteration_unit;
  summary.termination_type = TerminationType::kFailure;
  std::string error;
  if (!specs().creates_model) {
    summary.message = name() + " does not create models; it tunes a given one (Fit)";
  } else if (!OptionsAreValid(&error)) {
    summary.message = "invalid options: " + error;
  } else if (order != 0 && order != 1) {
    summary.message = "order = " + std::to_string(order) + ", expected 0 or 1";
  } else if (data.num_inputs() < 1 || data.inputs.rows() != data.outputs.size() ||
             data.inputs.cols() != data.num_inputs()) {
    summary.message = "data has " + std::to_string(data.inputs.rows()) + "x" +
                      std::to_string(data.inputs.cols()) + " inputs for " +
                      std::to_string(data.num_inputs()) + " input names and " +
                      std::to_string(data.outputs.size()) + " outputs";
  } else if (data.num_samples() < 1) {
    summary.message = "data has no samples";
  } else if (!data.inputs.allFinite() || !data.outputs.allFinite()) {
    summary.message = "data holds a non-finite value";
  } else {
    summary.initial_cost = 0.5 * data.outputs.squaredNorm() / data.num_samples();
    std::unique_ptr<TunableModel> created = CreateImpl(data, order, context, &summary);
    if (created == nullptr && summary.termination_type != TerminationType::kFailure) {
      summary.termination_type = TerminationType::kFailure;
      summary.message = name() + " built no model";
    }
    if (!summary.IsSolutionUsable()) {
      summary.final_cost = summary.initial_cost;
    } else {
      summary.final_cost = HalfMeanSquaredError(*created, data);
      *model = std::move(created);
    }
  }
  summary.wall_time_seconds = context.Seconds();
  return summary;
}

std::unique_ptr<TunableModel> Learner::CreateImpl(const Dataset&, int, const FitContext&,
                                                  LearnerSummary* summary) {
  summary->termination_type = TerminationType::kFailure;
  summary->message = name() + " does not create models";
  return nullptr;
}

}  // namespace nf
