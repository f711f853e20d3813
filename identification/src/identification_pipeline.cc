#include "nf/identification/identification_pipeline.h"

#include <memory>
#include <sstream>

#include "learner_util.h"
#include "nf/core/check.h"
#include "nf/core/rule_base_model.h"
#include "nf/core/yaml_reader.h"
#include "nf/identification/anfis_learner.h"
#include "nf/identification/dataset_io.h"
#include "nf/identification/learner_registry.h"

namespace nf {

FuzzySystem BuildInitialModel(const Dataset& train, const ModelStructure& structure) {
  NF_THROW_UNLESS(static_cast<int>(structure.set_counts.size()) == train.num_inputs(),
                  train.source << ": " << structure.set_counts.size() << " set counts given for "
                               << train.num_inputs() << " inputs; expected one count per input");
  std::vector<Partition> partitions =
      UniformPartitions(train.input_names,
                        structure.set_counts,
                        structure.universes.empty() ? UniversesFromData(train) : structure.universes,
                        structure.shape,
                        structure.width_fraction);
  return FuzzySystem(std::move(partitions), train.output_name, structure.t_norm);
}

std::unique_ptr<TunableModel> BuildInitialAnyModel(const Dataset& train, const ModelStructure& structure) {
  NF_THROW_UNLESS(structure.order == 0 || structure.order == 1,
                  "model order " << structure.order << ": expected 0 or 1");
  const bool grid_shape =
      structure.shape == MembershipShape::kGaussian || structure.shape == MembershipShape::kTriangular;
  if (structure.order == 0 && grid_shape) return std::make_unique<FuzzySystem>(BuildInitialModel(train, structure));
  NF_THROW_UNLESS(static_cast<int>(structure.set_counts.size()) == train.num_inputs(),
                  train.source << ": " << structure.set_counts.size() << " set counts given for "
                               << train.num_inputs() << " inputs; expected one count per input");
  const std::vector<Partition> partitions =
      UniformPartitions(train.input_names,
                        structure.set_counts,
                        structure.universes.empty() ? UniversesFromData(train) : structure.universes,
                        structure.shape,
                        structure.width_fraction);
  std::vector<RuleBaseInput> inputs;
  for (const Partition& p : partitions) inputs.push_back(RuleBaseInput{p.name, p.lo, p.hi, p.sets});
  return std::make_unique<RuleBaseModel>(
      RuleBaseModel::Grid(std::move(inputs), structure.order, train.output_name, structure.t_norm));
}

namespace {
// The chain on *model; `owner` (may be null) holds it, so that a step with LearnerSpecs::creates_model
// replaces it by Learner::Create (consequents of `order`); without an owner such a step is refused.
PipelineResult RunChain(const Dataset& train, const Dataset* test, const std::vector<LearnerStep>& steps,
                        int order, TunableModel* model, std::unique_ptr<TunableModel>* owner,
                        const std::vector<LearnerCallback*>& callbacks, const Dataset* checking,
                        int threads) {
  std::vector<std::unique_ptr<Learner>> learners;
  for (const auto& step : steps) learners.push_back(CreateLearner(step));
  if (checking != nullptr) {
    for (auto& learner : learners) {
      if (auto* anfis = dynamic_cast<AnfisLearner*>(learner.get())) anfis->set_checking_data(checking);
    }
  }
  PipelineResult result;
  internal::Stopwatch watch;
  if (model != nullptr) result.initial_train = EvaluateModel(*model, train, nullptr, threads);
  for (auto& learner : learners) {
    PipelineStage stage;
    if (learner->specs().creates_model && owner != nullptr) {
      stage.summary = learner->Create(train, order, owner, callbacks);
      model = owner->get();
    } else if (model == nullptr) {
      stage.summary.learner = learner->name();
      stage.summary.message =
          "no model to tune: the first learner must create one (" + learner->name() + " tunes a given model)";
    } else {
      stage.summary = learner->Fit(train, model, callbacks, threads);
    }
    stage.summary.learner = learner->name();
    const bool usable = stage.summary.IsSolutionUsable() && model != nullptr;
    if (model != nullptr) {
      stage.train = EvaluateModel(*model, train, nullptr, threads);
      if (test != nullptr) stage.test = EvaluateModel(*model, *test, nullptr, threads);
    }
    result.stages.push_back(std::move(stage));
    if (!usable) {
      result.ok = false;
      result.message = result.stages.back().summary.BriefReport();
      break;
    }
  }
  result.seconds = watch.Seconds();
  if (model == nullptr) return result;
  result.train = EvaluateModel(*model, train, nullptr, threads);
  if (test != nullptr) result.test = EvaluateModel(*model, *test, nullptr, threads);
  result.coverage = ComputeCoverage(*model, train);
  return result;
}
}  // namespace

PipelineResult RunLearnerPipeline(const Dataset& train, const Dataset* test,
                                  const std::vector<LearnerStep>& steps, TunableModel* model,
                                  const std::vector<LearnerCallback*>& callbacks, const Dataset* checking,
                                  int threads) {
  return RunChain(train, test, steps, 0, model, nullptr, callbacks, checking, threads);
}

PipelineResult RunLearnerPipeline(const Dataset& train, const Dataset* test,
                                  const std::vector<LearnerStep>& steps, int order,
                                  std::unique_ptr<TunableModel>* model,
                                  const std::vector<LearnerCallback*>& callbacks, const Dataset* checking,
                                  int threads) {
  return RunChain(train, test, steps, order, model->get(), model, callbacks, checking, threads);
}

bool FirstStepCreatesModel(const std::vector<LearnerStep>& steps) {
  return !steps.empty() && CreateLearner(steps.front())->specs().creates_model;
}

bool ChainUsesCheckingData(const std::vector<LearnerStep>& steps) {
  for (const auto& step : steps) {
    if (dynamic_cast<AnfisLearner*>(CreateLearner(step).get()) != nullptr) return true;
  }
  return false;
}

nlohmann::json PipelineModelExtra(const PipelineResult& result, const nlohmann::json& metadata) {
  nlohmann::json diagnostics;
  diagnostics["coverage"] = result.coverage.ToJson();
  diagnostics["train_metrics"] = result.train.ToJson();
  if (result.test) diagnostics["test_metrics"] = result.test->ToJson();
  nlohmann::json learners = nlohmann::json::array();
  for (const auto& stage : result.stages) {
    const LearnerSummary& s = stage.summary;
    // No wall time here: the model file stays identical for the same data and seed.
    learners.push_back({{"learner", s.learner},
                        {"termination", TerminationTypeToString(s.termination_type)},
                        {"message", s.message},
                        {"iterations", s.iterations},
                        {"iteration_unit", s.iteration_unit},
                        {"parameters_tuned", s.num_parameters_tuned},
                        {"initial_cost", s.initial_cost},
                        {"final_cost", s.final_cost}});
  }
  diagnostics["learners"] = learners;
  nlohmann::json extra = {{"diagnostics", diagnostics}};
  extra["metadata"] = metadata.is_object() ? metadata : nlohmann::json::object();
  return extra;
}

}  // namespace nf
