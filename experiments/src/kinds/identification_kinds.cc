// kind: identification — a fuzzy model identified from a dataset by a chain of learners (section 6 of
// the chapter: the inverse model omega = h(y_ref, y, v), Figs. 14 and 15).
//
// Keys:
//   data:
//     from: fig13_training_data.yaml   # optional: a config whose run writes the files below (run nested,
//                                      # files relative to its run folder); without it, paths are
//                                      # relative to this config's folder
//     train: train.csv                 # training table (CSV with named columns)
//     test: test.csv                   # optional test table; without it the training table is split
//     validation: check.csv            # optional checking table for the learners that take checking
//                                      # data (anfis keeps the model of the least checking error, as
//                                      # MATLAB anfis' checking FIS); may be the test table (Jang's
//                                      # protocol); refused when no learner of the chain takes it
//     train_fraction: 0.7              # (only without `test`) share of samples that train, (0, 1)
//     shuffle: false                   # (only without `test`) shuffle before splitting (run seed)
//     decimation: 1                    # use every k-th training sample, >= 1 (1: all)
//   inputs: [y_ref, y, v]              # input columns; `name@k` = column `name` k rows earlier
//   output: omega                      # output column
//   output_unit: rpm                   # suffix of the error metrics' names ("" for none)
//   model:
//     sets: [7, 11, 7]                 # sets per input, each >= 1
//     shape: gaussian                  # gaussian | triangular | gbell | trapezoid
//     order: 0                         # consequents: 0 constant, 1 linear in the inputs (first-order
//                                      # TSK); order 1 or gbell / trapezoid sets: a RuleBaseModel grid
//     width_fraction: 0.6              # Gaussian width / set spacing, > 0 ("60%")
//     t_norm: product                  # product | minimum | bounded_difference
//     universes: [[lo, hi], ...]       # optional, one per input; default: the training data's ranges
//   learners:                          # the chain, in order (each starts from the previous model)
//     - {name: cluster}
//     - {name: gd, options: {alpha: 0.8, max_epochs: 50}}   # options: the learner's (strict)
//   analysis:                          # optional: test errors by operating region
//     dead_zone_rpm: [-700, 900]       # measured output inside -> "in the dead zone" (test_dead_zone_errors)
//     few_examples_fraction: 0.1       # the test samples with the least training data around them
//   noise_free_data: {from, train, test, decimation}   # optional: the same chain on a second acquisition
//   evaluation:                        # optional (benchmarks)
//     benchmark_measures: false        # also mse and ndei (rmse / sd of the measured output) in train, test
//     free_run: false                  # also test_free_run: the test table simulated freely (lagged
//                                      # outputs from the model's own predictions; needs data.test)
// Files: model.json (with coverage diagnostics), prediction.csv (t, <output>, <output>_hat on the test
// set; t is the row number if the table has no `t`), learning_curve.csv (learner, iteration, cost; with
// data.validation also validation_cost, 0.5 * MSE on the checking table, where the learner has one).
// Metrics: train / test {samples, rmse_<unit>, nrmse_percent, max_abs_error_<unit>,
// max_error_percent_of_range, r2}, per stage the
// same on the test set, rules, parameters_tuned (the most of any stage), coverage (num_sparse_rules,
// num_empty_rules) and, with several stages,
// test_nrmse_last_over_first_stage and test_max_error_last_over_first_stage (last stage / first stage);
// last_stage_test_nrmse_per_iteration (test NRMSE [%] after each iteration of the last learner) and
// last_stage_test_nrmse_last_over_min; test_few_examples_errors and (with analysis.dead_zone_rpm)
// test_dead_zone_errors: {inside_rms, outside_rms, inside_over_outside, inside_samples, outside_samples}
// (nf/identification/metrics.h, SplitRmsErrors); with evaluation.free_run: test_free_run {samples,
// rmse_<unit>, ... as test} over the rows after the largest lag; with noise_free_data: noise_free.test {...},
// noise_free_over_noisy_test_nrmse and noise_free_over_noisy_test_max_error.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "nf/core/check.h"
#include "nf/core/io/csv_table.h"
#include "nf/core/io/model_io.h"
#include "nf/core/io/model_kinds.h"
#include "nf/experiments/kinds.h"
#include "nf/experiments/run.h"
#include "nf/identification/dataset_io.h"
#include "nf/identification/identification_pipeline.h"
#include "nf/identification/learner.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct DataSettings {
  fs::path train, test, validation;  // resolved; validation empty: none
  double train_fraction = 0.7;
  bool shuffle = false;
  int decimation = 1;
  std::string description;
};

DataSettings ReadDataSettings(YamlReader* r, RunContext* context, const std::string& subdir = "data_source") {
  DataSettings s;
  std::string from, train, test, validation;
  r->Read("from", &from);
  r->Require("train", &train);
  r->Read("test", &test);
  r->Read("validation", &validation);
  r->Read("train_fraction", &s.train_fraction);
  if (!(s.train_fraction > 0.0 && s.train_fraction < 1.0)) r->Fail("train_fraction", "expected in (0, 1)");
  r->Read("shuffle", &s.shuffle);
  r->Read("decimation", &s.decimation);
  if (s.decimation < 1) r->Fail("decimation", "expected an integer >= 1");
  if (!test.empty() && (r->Has("train_fraction") || r->Has("shuffle"))) {
    r->Fail(r->Has("train_fraction") ? "train_fraction" : "shuffle",
            "expected no split settings when a separate 'test' table is given");
  }
  fs::path folder;
  if (!from.empty()) {
    folder = RunNestedExperiment(from, subdir, context->seed, context);
    s.description = from;
  }
  auto resolve = [&](const std::string& name, const char* key) {
    fs::path p = from.empty() ? ResolveConfigPath(*context, name) : folder / name;
    NF_THROW_UNLESS(fs::is_regular_file(p),
                    r->Where(key) << ": key 'data." << key << "' = '" << name << "': no such file ("
                                  << p.string() << (from.empty() ? "" : ", in the run of " + from) << ")");
    return p;
  };
  s.train = resolve(train, "train");
  if (!test.empty()) s.test = resolve(test, "test");
  if (!validation.empty()) s.validation = resolve(validation, "validation");
  return s;
}

ModelStructure ReadStructure(YamlReader* r, int num_inputs) {
  ModelStructure s;
  r->Require("sets", &s.set_counts);
  if (static_cast<int>(s.set_counts.size()) != num_inputs) {
    r->Fail("sets", "expected one set count per input (" + std::to_string(num_inputs) + ")");
  }
  double rules = 1.0;
  for (int n : s.set_counts) {
    if (n < 1) r->Fail("sets", "expected every count >= 1");
    rules *= n;
  }
  if (rules > static_cast<double>(FuzzySystem::kMaxRules)) {
    std::ostringstream what;
    what << "gives " << std::setprecision(15) << rules << " rules (the product of the counts); expected at most "
         << FuzzySystem::kMaxRules;
    r->Fail("sets", what.str());
  }
  std::string shape = "gaussian", t_norm = "product";
  r->ReadChoice("shape", {"gaussian", "triangular", "gbell", "trapezoid"}, &shape);
  StringToMembershipShape(shape, &s.shape);
  r->Read("order", &s.order);
  if (s.order != 0 && s.order != 1) r->Fail("order", "expected 0 (constant consequents) or 1 (linear)");
  r->Read("width_fraction", &s.width_fraction);
  if (!(s.width_fraction > 0.0)) r->Fail("width_fraction", "expected > 0");
  r->ReadChoice("t_norm", {"bounded_difference", "minimum", "product"}, &t_norm);
  StringToTNorm(t_norm, &s.t_norm);
  if (r->Has("universes")) {
    const YAML::Node u = r->Node("universes");
    bool ok = u.IsSequence() && static_cast<int>(u.size()) == num_inputs;
    for (std::size_t j = 0; ok && j < u.size(); ++j) {
      ok = u[j].IsSequence() && u[j].size() == 2;
      if (!ok) break;
      try {
        s.universes.emplace_back(u[j][0].as<double>(), u[j][1].as<double>());
      } catch (const YAML::Exception&) {
        ok = false;
      }
      ok = ok && s.universes.back().first < s.universes.back().second;
    }
    if (!ok) r->Fail("universes", "expected one [lo, hi] pair with lo < hi per input");
  }
  return s;
}

Dataset Decimate(const Dataset& data, int k) {
  if (k == 1) return data;
  Dataset out = data;
  const int n = (data.num_samples() + k - 1) / k;
  out.inputs.resize(n, data.num_inputs());
  out.outputs.resize(n);
  for (int i = 0; i < n; ++i) {
    out.inputs.row(i) = data.inputs.row(i * k);
    out.outputs[i] = data.outputs[i * k];
  }
  return out;
}

// `range`: max - min of the measured output (for the max error in % of it).
json MetricsJson(const FitMetrics& m, const std::string& unit, double range) {
  const std::string suffix = unit.empty() ? "" : "_" + unit;
  return {{"samples", m.samples},
          {"rmse" + suffix, m.rmse},
          {"nrmse_percent", m.nrmse_percent},
          {"max_abs_error" + suffix, m.max_abs_error},
          {"max_error_percent_of_range", range > 0.0 ? 100.0 * m.max_abs_error / range : 0.0},
          {"r2", m.r2}};
}

double Range(const Eigen::VectorXd& y) { return y.maxCoeff() - y.minCoeff(); }

// The literature's measures: mse = rmse^2 and the non-dimensional error index ndei = rmse / sd(measured)
// (population sd; Jang 1993, Lapedes and Farber).
json BenchmarkMeasures(const FitMetrics& m, const Eigen::VectorXd& measured) {
  const double sd = std::sqrt((measured.array() - measured.mean()).square().mean());
  return {{"mse", m.rmse * m.rmse}, {"ndei", sd > 0.0 ? m.rmse / sd : 0.0}};
}

int MaxLag(const std::vector<std::string>& inputs) {
  int lag = 0;
  for (const auto& name : inputs) lag = std::max(lag, ParseLaggedName(name).lag);
  return lag;
}

// The test NRMSE [%] after every iteration of the last learner of the chain (a learner's iterations
// count up from 1; a count that does not rise starts the next learner's list).
class TestErrorPerIteration : public LearnerCallback {
 public:
  explicit TestErrorPerIteration(const Dataset* test) : test_(test) {}
  bool OnIteration(const IterationInfo& info) override {
    if (info.model == nullptr || test_->num_samples() == 0) return false;
    if (info.iteration <= last_iteration_) nrmse_.clear();
    last_iteration_ = info.iteration;
    nrmse_.push_back(EvaluateModel(*info.model, *test_).nrmse_percent);
    return false;
  }
  const std::vector<double>& nrmse() const { return nrmse_; }

 private:
  const Dataset* test_;
  int last_iteration_ = 0;
  std::vector<double> nrmse_;
};

// Tables of a data setting: the training set (decimated) and the test set (given, or the split).
std::pair<Dataset, Dataset> LoadData(const DataSettings& data, const std::vector<std::string>& inputs,
                                     const std::string& output, std::uint64_t seed) {
  Dataset train = MakeDataset(CsvTable::Read(data.train.string()), inputs, output);
  Dataset test;
  if (!data.test.empty()) {
    test = MakeDataset(CsvTable::Read(data.test.string()), inputs, output);
  } else {
    auto [a, b] = SplitDataset(train, data.train_fraction, seed, data.shuffle);
    train = std::move(a);
    test = std::move(b);
  }
  return {Decimate(train, data.decimation), std::move(test)};
}

}  // namespace

void RunIdentification(YamlReader* config, RunContext* context) {
  std::vector<std::string> inputs;
  std::string output, unit;
  config->Require("inputs", &inputs);
  if (inputs.empty()) config->Fail("inputs", "expected at least one input column");
  config->Require("output", &output);
  config->Read("output_unit", &unit);
  YamlReader model_reader = config->Child("model");
  const ModelStructure structure = ReadStructure(&model_reader, static_cast<int>(inputs.size()));
  model_reader.Finish();
  const std::vector<LearnerStep> steps = ReadLearnerSteps(config, "learners");
  if (steps.empty()) config->Fail("learners", "expected a list of at least one learner ({name: cluster})");
  YamlReader data_reader = config->Child("data");
  const DataSettings data = ReadDataSettings(&data_reader, context);
  data_reader.Finish();
  if (!data.validation.empty() && !ChainUsesCheckingData(steps)) {
    data_reader.Fail("validation", "expected a chain with a learner that takes checking data (anfis)");
  }
  // Optional: errors by operating region (section 6). dead_zone_rpm: [lower, upper] pump speeds; a test
  // sample whose measured output lies inside is "in the dead zone". few_examples_fraction: the share of
  // the test samples with the least training data around them, coverage(x) = sum_l phi_l(x) S_l (S_l =
  // sum over the training samples of rule l's firing strength, phi_l(x) the normalised firing at x), that
  // lies "in a region with few examples".
  YamlReader region_reader = config->Child("analysis");
  std::vector<double> dead_zone;
  double few_examples_fraction = 0.1;
  region_reader.Read("dead_zone_rpm", &dead_zone);
  if (region_reader.Has("dead_zone_rpm") && (dead_zone.size() != 2 || !(dead_zone[0] < dead_zone[1]))) {
    region_reader.Fail("dead_zone_rpm", "expected [lower, upper] with lower < upper");
  }
  region_reader.Read("few_examples_fraction", &few_examples_fraction);
  if (!(few_examples_fraction > 0.0 && few_examples_fraction < 1.0)) {
    region_reader.Fail("few_examples_fraction", "expected in (0, 1)");
  }
  region_reader.Finish();
  YamlReader evaluation_reader = config->Child("evaluation");
  bool benchmark_measures = false, free_run = false;
  evaluation_reader.Read("benchmark_measures", &benchmark_measures);
  evaluation_reader.Read("free_run", &free_run);
  if (free_run && data.test.empty()) {
    evaluation_reader.Fail("free_run", "expected a separate 'data.test' table to simulate");
  }
  evaluation_reader.Finish();
  // Optional: the same chain on a second acquisition (e.g. without sensor noise), same keys as data.
  std::optional<DataSettings> noise_free;
  if (config->Has("noise_free_data")) {
    YamlReader noise_free_reader = config->Child("noise_free_data");
    noise_free = ReadDataSettings(&noise_free_reader, context, "noise_free_data_source");
    noise_free_reader.Finish();
    if (!noise_free->validation.empty() && !ChainUsesCheckingData(steps)) {
      noise_free_reader.Fail("validation",
                             "expected a chain with a learner that takes checking data (anfis)");
    }
  }

  const CsvTable train_table = CsvTable::Read(data.train.string());
  Dataset train = MakeDataset(train_table, inputs, output);
  Dataset test;
  CsvTable test_table;
  int test_row_offset = MaxLag(inputs);  // table row of test sample 0
  if (!data.test.empty()) {
    test_table = CsvTable::Read(data.test.string());
    test = MakeDataset(test_table, inputs, output);
  } else {
    auto [a, b] = SplitDataset(train, data.train_fraction, context->seed, data.shuffle);
    NF_THROW_UNLESS(b.num_samples() >= 1 && a.num_samples() >= 1,
                    data_reader.Where("train_fraction")
                        << ": the split leaves an empty training or test set (" << train.num_samples()
                        << " samples)");
    if (!data.shuffle) test_row_offset += a.num_samples();
    test_table = train_table;
    train = std::move(a);
    test = std::move(b);
  }
  train = Decimate(train, data.decimation);
  std::optional<Dataset> checking;
  if (!data.validation.empty()) {
    checking = MakeDataset(CsvTable::Read(data.validation.string()), inputs, output);
  }

  std::unique_ptr<TunableModel> model = BuildInitialAnyModel(train, structure);
  TestErrorPerIteration per_iteration(&test);
  const PipelineResult result = RunLearnerPipeline(
      train, &test, steps, structure.order, &model, {&per_iteration}, checking ? &*checking : nullptr,
      context->threads);
  NF_THROW_UNLESS(result.ok, config->Where("learners") << ": the learner chain failed: " << result.message);

  // Files.
  json metadata = {{"created_by", "nfdrive run " + context->config_file},
                   {"train", data.train.filename().string()},
                   {"test", data.test.empty() ? "split of train" : data.test.filename().string()}};
  if (!data.validation.empty()) metadata["validation"] = data.validation.filename().string();
  if (!data.description.empty()) metadata["data_from"] = data.description;
  json learner_names = json::array();
  for (const auto& step : steps) learner_names.push_back(step.name);
  metadata["learners"] = learner_names;
  SaveAnyModel(*model, context->Output("model.json"), PipelineModelExtra(result, metadata));

  Eigen::VectorXd predicted(test.num_samples());
  ParallelOutputBatch(*model, test.inputs, predicted, context->threads);
  const bool has_t = test_table.HasColumn("t") && (!data.test.empty() || !data.shuffle);
  Eigen::MatrixXd values(test.num_samples(), 3);
  for (int i = 0; i < test.num_samples(); ++i) {
    const int row = test_row_offset + i;
    values(i, 0) = has_t ? test_table.values()(row, test_table.ColumnIndex("t")) : static_cast<double>(i);
    values(i, 1) = test.outputs[i];
    values(i, 2) = predicted[i];
  }
  CsvTable({"t", output, output + "_hat"}, values).Write(context->Output("prediction.csv"));

  int curve_rows = 0;
  for (const auto& stage : result.stages)
    curve_rows += static_cast<int>(stage.summary.cost_history.size()) + 1;
  // With checking data, a fourth column: the checking cost of the iterations that have one (empty else).
  const int curve_columns = checking ? 4 : 3;
  Eigen::MatrixXd curve =
      Eigen::MatrixXd::Constant(curve_rows, curve_columns, std::numeric_limits<double>::quiet_NaN());
  int row = 0;
  for (std::size_t s = 0; s < result.stages.size(); ++s) {
    const LearnerSummary& summary = result.stages[s].summary;
    curve.row(row).head(3) << static_cast<double>(s), 0.0, summary.initial_cost;
    ++row;
    for (std::size_t i = 0; i < summary.cost_history.size(); ++i, ++row) {
      curve.row(row).head(3) << static_cast<double>(s), static_cast<double>(i + 1), summary.cost_history[i];
      if (checking && i < summary.validation_cost_history.size()) {
        curve(row, 3) = summary.validation_cost_history[i];
      }
    }
  }
  std::vector<std::string> curve_names = {"stage", "iteration", "cost"};
  if (checking) curve_names.push_back("validation_cost");
  CsvTable(curve_names, curve).Write(context->Output("learning_curve.csv"));

  // Metrics (no wall times: those go to the manifest).
  json& m = context->metrics;
  m["inputs"] = inputs;
  m["output"] = output;
  m["rules"] = model->num_rules();
  m["train"] = MetricsJson(result.train, unit, Range(train.outputs));
  m["test"] = MetricsJson(*result.test, unit, Range(test.outputs));
  if (benchmark_measures) {
    m["train"].update(BenchmarkMeasures(result.train, train.outputs));
    m["test"].update(BenchmarkMeasures(*result.test, test.outputs));
  }
  if (free_run) {
    int first = 0;
    const Eigen::VectorXd simulated = SimulateFreeRun(*model, test_table, &first);
    const int rows = test_table.num_rows() - first;
    const Eigen::VectorXd measured = test_table.values().col(test_table.ColumnIndex(output)).segment(first, rows);
    const FitMetrics f = ComputeMetrics(measured, simulated.segment(first, rows));
    m["test_free_run"] = MetricsJson(f, unit, Range(measured));
    if (benchmark_measures) m["test_free_run"].update(BenchmarkMeasures(f, measured));
  }
  m["num_sparse_rules"] = result.coverage.num_sparse_rules;
  m["num_empty_rules"] = result.coverage.num_empty_rules;
  // A kind without rules (no firing strengths) has no sparse rules.
  const Eigen::Index covered_rules = result.coverage.firing_sums.size();
  m["sparse_rule_fraction"] =
      covered_rules > 0 ? static_cast<double>(result.coverage.num_sparse_rules) / covered_rules : 0.0;
  m["sparse_threshold"] = CoverageDiagnostics::kSparseThreshold;
  json stages = json::array();
  json timing = json::object();
  for (const auto& stage : result.stages) {
    const LearnerSummary& s = stage.summary;
    stages.push_back({{"learner", s.learner},
                      {"termination", TerminationTypeToString(s.termination_type)},
                      {"iterations", s.iterations},
                      {"parameters_tuned", s.num_parameters_tuned},
                      {"initial_cost", s.initial_cost},
                      {"final_cost", s.final_cost},
                      {"train", MetricsJson(stage.train, unit, Range(train.outputs))},
                      {"test", MetricsJson(*stage.test, unit, Range(test.outputs))}});
    timing[s.learner + "_s"] = s.wall_time_seconds;
  }
  m["stages"] = stages;
  int tuned = 0;  // the most parameters any stage tuned (the chain re-tunes the same conclusions)
  for (const auto& stage : result.stages) tuned = std::max(tuned, stage.summary.num_parameters_tuned);
  m["parameters_tuned"] = tuned;
  if (result.stages.size() >= 2) {
    const double first = result.stages.front().test->nrmse_percent;
    m["test_nrmse_last_over_first_stage"] =
        first > 0.0 ? result.stages.back().test->nrmse_percent / first : 1.0;
    const double first_max = result.stages.front().test->max_abs_error;
    m["test_max_error_last_over_first_stage"] =
        first_max > 0.0 ? result.stages.back().test->max_abs_error / first_max : 1.0;
  }
  // Overfitting (section 6): the test NRMSE after each iteration of the last learner, and the last over
  // the lowest (1: the test error was still at its minimum when the learner stopped).
  const std::vector<double>& curve_test = per_iteration.nrmse();
  m["last_stage_test_nrmse_per_iteration"] = curve_test;
  if (!curve_test.empty()) {
    const double lowest = *std::min_element(curve_test.begin(), curve_test.end());
    m["last_stage_test_nrmse_last_over_min"] = lowest > 0.0 ? curve_test.back() / lowest : 1.0;
    m["last_stage_test_nrmse_argmin_iteration"] =
        static_cast<int>(std::min_element(curve_test.begin(), curve_test.end()) - curve_test.begin()) + 1;
  }
  // Errors by operating region, on the test set (RMS inside / outside).
  auto split_json = [](const SplitErrors& e) {
    auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    return json{{"inside_rms", number(e.inside_rms)},
                {"outside_rms", number(e.outside_rms)},
                {"inside_over_outside", number(e.inside_over_outside)},
                {"inside_samples", e.inside_samples},
                {"outside_samples", e.outside_samples}};
  };
  if (!dead_zone.empty()) {
    std::vector<bool> inside(test.num_samples());
    for (int k = 0; k < test.num_samples(); ++k)
      inside[k] = test.outputs[k] >= dead_zone[0] && test.outputs[k] <= dead_zone[1];
    m["dead_zone_rpm"] = dead_zone;
    m["test_dead_zone_errors"] = split_json(SplitRmsErrors(test.outputs, predicted, inside));
  }
  const ModelKind& kind = KindOf(*model);
  if (test.num_samples() > 0 && kind.normalized_firing_strengths != nullptr) {
    std::vector<double> coverage(test.num_samples());
    Eigen::VectorXd phi;
    for (int k = 0; k < test.num_samples(); ++k) {
      const Eigen::VectorXd x = test.inputs.row(k).transpose();
      kind.normalized_firing_strengths(*model, std::span<const double>(x.data(), x.size()), &phi);
      coverage[k] = phi.dot(result.coverage.firing_sums);
    }
    std::vector<double> sorted = coverage;
    const std::size_t n_few = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::floor(few_examples_fraction * test.num_samples())));
    std::nth_element(sorted.begin(), sorted.begin() + (n_few - 1), sorted.end());
    const double threshold = sorted[n_few - 1];
    std::vector<bool> inside(test.num_samples());
    for (int k = 0; k < test.num_samples(); ++k) inside[k] = coverage[k] <= threshold;
    m["few_examples_fraction"] = few_examples_fraction;
    m["few_examples_coverage_threshold"] = threshold;
    m["test_few_examples_errors"] = split_json(SplitRmsErrors(test.outputs, predicted, inside));
  }
  if (noise_free) {
    auto [nf_train, nf_test] = LoadData(*noise_free, inputs, output, context->seed);
    std::unique_ptr<TunableModel> nf_model = BuildInitialAnyModel(nf_train, structure);
    std::optional<Dataset> nf_checking;
    if (!noise_free->validation.empty()) {
      nf_checking = MakeDataset(CsvTable::Read(noise_free->validation.string()), inputs, output);
    }
    const PipelineResult r = RunLearnerPipeline(
        nf_train, &nf_test, steps, structure.order, &nf_model, {}, nf_checking ? &*nf_checking : nullptr,
        context->threads);
    NF_THROW_UNLESS(
        r.ok, config->Where("noise_free_data") << ": the learner chain failed on that data: " << r.message);
    m["noise_free"] = {{"data_from", noise_free->description},
                       {"test", MetricsJson(*r.test, unit, Range(nf_test.outputs))}};
    const double noisy = result.test->nrmse_percent;
    m["noise_free_over_noisy_test_nrmse"] = noisy > 0.0 ? r.test->nrmse_percent / noisy : 1.0;
    const double noisy_max = result.test->max_abs_error;
    m["noise_free_over_noisy_test_max_error"] = noisy_max > 0.0 ? r.test->max_abs_error / noisy_max : 1.0;
  }
  timing["learners_s"] = result.seconds;
  context->timing["identification"] = timing;
}

const std::vector<std::string>& IdentificationMetrics() {
  static const std::vector<std::string> names = {
      "few_examples_coverage_threshold", "few_examples_fraction", "last_stage_test_nrmse_argmin_iteration",
      "last_stage_test_nrmse_last_over_min", "noise_free.data_from", "noise_free.test.max_abs_error_*",
      "noise_free.test.max_error_percent_of_range", "noise_free.test.nrmse_percent", "noise_free.test.r2",
      "noise_free.test.rmse_*", "noise_free.test.samples", "noise_free_over_noisy_test_max_error",
      "noise_free_over_noisy_test_nrmse", "num_empty_rules", "num_sparse_rules", "output", "parameters_tuned",
      "rules", "sparse_rule_fraction", "sparse_threshold", "test.max_abs_error", "test.max_abs_error_*",
      "test.max_abs_error_percent", "test.max_error_percent_of_range", "test.mse", "test.ndei",
      "test.nrmse_percent", "test.r2", "test.rmse", "test.rmse_*", "test.rmse_percent", "test.samples",
      "test_dead_zone_errors.inside_over_outside", "test_dead_zone_errors.inside_rms",
      "test_dead_zone_errors.inside_samples", "test_dead_zone_errors.outside_rms",
      "test_dead_zone_errors.outside_samples", "test_few_examples_errors.inside_over_outside",
      "test_few_examples_errors.inside_rms", "test_few_examples_errors.inside_samples",
      "test_few_examples_errors.outside_rms", "test_few_examples_errors.outside_samples",
      "test_free_run.max_abs_error_*", "test_free_run.max_error_percent_of_range", "test_free_run.mse",
      "test_free_run.ndei", "test_free_run.nrmse_percent", "test_free_run.r2", "test_free_run.rmse_*",
      "test_free_run.samples", "test_max_error_last_over_first_stage", "test_nrmse_last_over_first_stage",
      "train.max_abs_error", "train.max_abs_error_*", "train.max_abs_error_percent",
      "train.max_error_percent_of_range", "train.mse", "train.ndei", "train.nrmse_percent", "train.r2",
      "train.rmse", "train.rmse_*", "train.rmse_percent", "train.samples",
  };
  return names;
}

}  // namespace nf
