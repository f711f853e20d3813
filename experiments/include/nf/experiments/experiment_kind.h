// Experiment kinds: what `nfdrive run CONFIG` can do. A config names its kind (`kind: closed_loop`);
// the runner (run.cc) reads the common keys, makes the run folder and hands the rest of the config to the
// kind's function, which reads its own keys strictly, writes its data files and fills the metrics.
//
// The table of kinds is in experiment_kinds.cc: one explicit, alphabetically sorted {name, description,
// function} list. An unknown kind is an error that lists the valid names.
//
// Adding a kind: write its function in experiments/src/kinds/<area>_kinds.cc (it reads its own keys
// from the config, strictly, and fills the metrics; conventions in kinds.h), declare it in kinds.h and
// add one row to the table. Tests and embedding programs pass extra kinds instead
// (RunOptions::extra_kinds).
#ifndef NF_EXPERIMENTS_EXPERIMENT_KIND_H_
#define NF_EXPERIMENTS_EXPERIMENT_KIND_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "nf/core/yaml_reader.h"

namespace nf {

struct ExperimentKind;

struct RunContext {
  std::string config_file;          // the config as the user named it
  std::filesystem::path out_dir;    // where the kind writes its files (a staging folder; the runner
                                    // moves it into place only when the whole run succeeded)
  std::uint64_t seed = 0;           // the run's seed (config `seed`, overridden by --seed)
  bool quiet = false;               // no progress output
  nlohmann::json metrics = nlohmann::json::object();  // the kind's measurements -> metrics.json
  // Files the kind wrote, relative to out_dir (for the manifest).
  std::vector<std::string> files;
  // Wall times and other measurements that differ from run to run (seconds, e.g. {"fit_s": 0.8}):
  // written to manifest.json, never to metrics.json, so that metrics stay byte-identical per seed.
  nlohmann::json timing = nlohmann::json::object();
  // Kinds searched before the built-in table (RunOptions::extra_kinds; tests), and how deep this run is
  // nested inside other runs (RunNestedExperiment; a cycle of configs is an error).
  const std::vector<ExperimentKind>* extra_kinds = nullptr;
  int nesting_depth = 0;
  // Plant overrides `plant.KEY=value` (RunOptions::plant_sets) for this run and every run nested in it
  // whose `plant:` is of model `plant_model` (the first plant met; empty until then);
  // `plant_sets_applied` becomes true once a run (this one or a nested one) applied them.
  std::vector<std::string> plant_sets;
  std::string plant_model;
  bool plant_sets_applied = false;
  // Copy the files of nested runs into out_dir (RunOptions::copy_nested_files).
  bool copy_nested_files = true;
  // Where nested runs are shared by content (RunOptions::nested_store); empty: not shared.
  std::filesystem::path nested_store;
  // Threads a kind may give its learners (RunOptions::threads, Learner::Fit); <= 0: every core. Results
  // are the same for every count.
  int threads = 1;

  // out_dir / name, recorded in `files`.
  std::string Output(const std::string& name);
};

using ExperimentFunction = std::function<void(YamlReader* config, RunContext* context)>;

struct ExperimentKind {
  std::string name;
  std::string description;  // one line
  ExperimentFunction run;
  // Every metric its runs can write to metrics.json (without `claims`), flattened with dots as compare
  // reads them (lists are not metrics); `*` stands for a config-dependent part of one segment
  // (references.*.model.rms_error_m). `nfdrive compare` refuses a metric or goal that none of its cells'
  // kinds declares. Empty: not declared (test kinds), nothing is refused.
  // tests/experiments/declared_metrics_test.cc checks the table's lists against what the runs write.
  std::vector<std::string> metrics;
};

// `pattern` (ExperimentKind::metrics) matches the flattened metric `name`.
bool MetricPatternMatches(std::string_view pattern, std::string_view name);
// `kind` declares `name` (false when it declares nothing).
bool DeclaresMetric(const ExperimentKind& kind, const std::string& name);

// Sorted by name.
const std::vector<ExperimentKind>& ExperimentKinds();
// The kind called `name`, searched in `extra_kinds` first, then in the table. Throws InputError (at
// `where`) listing the valid names.
const ExperimentKind& FindExperimentKind(const std::string& name, const std::string& where,
                                         const std::vector<ExperimentKind>* extra_kinds = nullptr);

}  // namespace nf

#endif  // NF_EXPERIMENTS_EXPERIMENT_KIND_H_
