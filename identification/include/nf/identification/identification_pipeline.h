// One identification run, shared by the `identification` experiment kind and `nfdrive fit`: build the
// initial model on the training data, run a chain of learners (each starting from the model the
// previous one left; the chapter's pipeline is `cluster` then `gd`), and measure every stage on the
// training and (optional) test sets, with coverage diagnostics for the model file.
//
//   nf::ModelStructure structure;               // 7, 11, 7 Gaussian sets at 60% width
//   structure.set_counts = {7, 11, 7};
//   nf::FuzzySystem model = nf::BuildInitialModel(train, structure);
//   nf::YamlReader config(YAML::Load("learners: [{name: cluster}, {name: gd, options: {K: 50}}]"), "cfg");
//   std::vector<nf::LearnerStep> steps = nf::ReadLearnerSteps(&config, "learners");
//   nf::PipelineResult result = nf::RunLearnerPipeline(train, &test, steps, &model);
//
// The pipeline works on any model kind (TunableModel, nf/core/io/model_kinds.h): BuildInitialAnyModel
// gives the kind the structure asks for, and SaveAnyModel writes whatever kind the learners leave.
#ifndef NF_IDENTIFICATION_IDENTIFICATION_PIPELINE_H_
#define NF_IDENTIFICATION_IDENTIFICATION_PIPELINE_H_

#include <yaml-cpp/yaml.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/core/membership_function.h"
#include "nf/core/t_norm.h"
#include "nf/identification/dataset.h"
#include "nf/identification/learner.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/metrics.h"

namespace nf {

// The grid structure of the model to identify.
struct ModelStructure {
  std::vector<int> set_counts;                         // sets per input (one count per input), each >= 1
  MembershipShape shape = MembershipShape::kGaussian;  // of every set
  double width_fraction = 0.6;                         // Gaussian width / spacing ("60%", section 6), > 0
  TNorm t_norm = TNorm::kProduct;
  // [lo, hi] per input; empty: the range of each input in the training data (UniversesFromData).
  std::vector<std::pair<double, double>> universes;
  // Consequent order: 0 (y_l = b_l) or 1 (y_l = a_l0 + sum_j a_lj x_j).
  int order = 0;
};

// Uniform partitions named after train.input_names, all conclusions 0, output train.output_name.
// Throws InputError if the counts or universes do not match the inputs.
FuzzySystem BuildInitialModel(const Dataset& train, const ModelStructure& structure);
// The initial model of the kind `structure` describes: the grid of BuildInitialModel (FuzzySystem) for
// order 0 with Gaussian or triangular sets, else a RuleBaseModel grid of the same uniform partitions
// (Partition::Uniform: generalised bells of width half the spacing and slope 2, as MATLAB's genfis1)
// with consequents of that order, all 0.
std::unique_ptr<TunableModel> BuildInitialAnyModel(const Dataset& train, const ModelStructure& structure);

struct PipelineStage {
  LearnerSummary summary;
  FitMetrics train;
  std::optional<FitMetrics> test;
};

struct PipelineResult {
  std::vector<PipelineStage> stages;  // one per learner, in order
  FitMetrics initial_train;           // the model before the first learner
  FitMetrics train;                   // the final model
  std::optional<FitMetrics> test;
  CoverageDiagnostics coverage;  // of the final model on the training data
  bool ok = true;                // false if a learner returned an unusable solution (chain stopped)
  std::string message;           // why not ok
  double seconds = 0.0;          // wall time of all learners
};

// Builds every learner first (throws InputError for an unknown name or bad options, before any fit),
// then runs them in order on `train`. `test` may be null. Stops at the first learner whose summary is
// not usable (the model is then what the previous learners left; result.ok = false).
// `callbacks` are passed to every learner. `checking` (may be null; must outlive the call) are checking
// data for the learners that take them (anfis: MATLAB anfis' checking FIS, the model of the least checking
// error is kept); the other learners do not see them. `threads` (<= 0: every core) is passed to every
// Learner::Fit and evaluates the metrics (EvaluateModel); the result is the same for every count.
PipelineResult RunLearnerPipeline(const Dataset& train, const Dataset* test,
                                  const std::vector<LearnerStep>& steps, TunableModel* model,
                                  const std::vector<LearnerCallback*>& callbacks = {},
                                  const Dataset* checking = nullptr, int threads = 1);

// The same chain on the model *model holds, which a learner that creates its model
// (LearnerSpecs::creates_model: subclust, fcm, arx) replaces: such a step calls Learner::Create on
// `train` (consequents of `order`, 0 or 1) and the chain goes on from the model it built (`subclust`
// then `lm`). *model may be null when the first step creates the model (a step that tunes a given model
// then fails the chain). In the overload above, which cannot replace the model, such a step is Fit()
// and refuses the given model.
PipelineResult RunLearnerPipeline(const Dataset& train, const Dataset* test,
                                  const std::vector<LearnerStep>& steps, int order,
                                  std::unique_ptr<TunableModel>* model,
                                  const std::vector<LearnerCallback*>& callbacks = {},
                                  const Dataset* checking = nullptr, int threads = 1);
// True if the first step's learner creates its model (then the chain needs no initial structure).
bool FirstStepCreatesModel(const std::vector<LearnerStep>& steps);
// True if some step's learner takes checking data (RunLearnerPipeline's `checking`; today: anfis).
bool ChainUsesCheckingData(const std::vector<LearnerStep>& steps);

// {"metadata": {...}, "diagnostics": {coverage, train/test metrics, learner reports}} for SaveModel.
nlohmann::json PipelineModelExtra(const PipelineResult& result, const nlohmann::json& metadata);

}  // namespace nf

#endif  // NF_IDENTIFICATION_IDENTIFICATION_PIPELINE_H_
