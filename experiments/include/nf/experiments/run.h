// Running one experiment config: `nfdrive run CONFIG`, and in-process from other commands and kinds.
//
// A run resolves the config (its `base:` chain and the --set overrides), makes a staging folder
// `<out>.partial-XXXXXX` next to the destination, calls the kind, writes metrics.json (with the claims
// evaluated), manifest.json and resolved_config.yaml, renders the figure, and only then renames the
// staging folder to the destination. On any error the staging folder is removed and an existing
// destination is left untouched. A destination that exists and is not an nfdrive run folder (no
// manifest.json written by nfdrive) is never replaced: that is an error.
#ifndef NF_EXPERIMENTS_RUN_H_
#define NF_EXPERIMENTS_RUN_H_

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nf/experiments/experiment_kind.h"

namespace nf {

struct RunOptions {
  // Destination folder; empty -> results/<config stem>.
  std::filesystem::path out_dir;
  // Overrides the config's `seed`.
  std::optional<std::uint64_t> seed;
  // `a.b=value` overrides, applied in order after the base chain (value parsed as a YAML scalar or flow
  // collection, e.g. `--set learner.options={alpha: 0.8}`). Those of the plant (key `plant` or
  // `plant.*`) are plant overrides, as if given in plant_sets.
  std::vector<std::string> sets;
  // Plant overrides `plant.KEY=value`, e.g. "plant.dead_zone_mechanism=flow_cutoff": applied to the
  // config's `plant:` map and to that of every run nested in it (RunNestedExperiment, e.g. the
  // acquisition behind an identification behind a learning run) whose plant is of the same model, so
  // that one override changes the one plant of the whole chain. A config without a `plant:` map takes
  // them only through its nested runs. An override that no run applies is an error (InputError).
  std::vector<std::string> plant_sets;
  // Copy the files of nested runs into the run folder (e.g. model_source/data_source/train.csv); false:
  // only their metrics.json and resolved_config.yaml (the kinds still read the files, from a folder of
  // the process that lives until it exits). Results are the same either way.
  bool copy_nested_files = true;
  // A folder where nested runs are shared by content: each distinct nested run (its resolved config,
  // seed and plant overrides) is computed once into nested_store/<hash> and the run folder's subfolder is
  // a relative symbolic link to it (copy_nested_files is then ignored). Runs that share a store must use
  // the same extra_kinds. Empty: not shared.
  std::filesystem::path nested_store;
  bool quiet = false;
  // Render the figure with Python after the run (the run still succeeds if no interpreter can).
  bool render_figures = true;
  // Extra kinds, searched before the built-in table (for tests and embedding programs).
  std::vector<ExperimentKind> extra_kinds;
  // Threads of the learners' batch evaluation and least-squares sums (RunContext::threads); <= 0: every
  // core. Results are the same for every count.
  int threads = 1;
};

// What a finished run produced.
struct RunResult {
  std::filesystem::path out_dir;
  nlohmann::json metrics;  // as written to metrics.json (including "claims")
  bool figures_rendered = false;
  std::string figure_message;  // why not, when not rendered
  double seconds = 0.0;        // wall time of the run
  // The kind's timings as written to manifest.json ("timing"), with "nested_runs_s": the wall time spent
  // in nested runs (computing them, or waiting for another thread computing a shared one).
  nlohmann::json timing = nlohmann::json::object();
};

// Reads a config file and resolves it: loads it, merges its `base:` chain underneath (maps merge
// recursively, scalars and lists are replaced; `base` paths are relative to the file naming them) and
// applies `sets`. Throws InputError (file:line for YAML errors, the override text for a bad --set).
YAML::Node ResolveConfig(const std::string& config_path, const std::vector<std::string>& sets);
// Applies one `a.b=value` override to `config` (creating maps along the path). Throws InputError.
void ApplyOverride(const std::string& assignment, YAML::Node* config);

// Sets `dotted_key` (e.g. "plant.mass", "claims.0.min") to `value` in `config`, creating maps along the
// path. `where` names the origin in messages (e.g. "--set 'plant.mass=3'"). Throws InputError.
void SetConfigValue(const std::string& dotted_key, const YAML::Node& value, YAML::Node* config,
                    const std::string& where);

// `path` relative to the working folder when it lies below it (reports then show paths and commands as
// the user types them from the repository root), else as given.
std::string DisplayPath(const std::filesystem::path& path);

// results/<config stem>.
std::filesystem::path DefaultOutDir(const std::string& config_path);

// Runs one config into options.out_dir (see above). Throws InputError for bad input and
// std::runtime_error for failures; the destination is then unchanged.
RunResult RunExperiment(const std::string& config_path, const RunOptions& options);
// RunExperiment for the CLI: prints a one-paragraph report unless options.quiet.
void RunExperimentFile(const std::string& config_path, const RunOptions& options);

// Runs another config's kind in-process into parent->out_dir / subdir (no figure, no atomic rename: the
// parent's staging folder is already atomic) and returns the folder holding its files (parent->out_dir
// / subdir, or with parent->copy_nested_files off a folder of the process's nested-run cache, or the
// shared folder of parent->nested_store that parent->out_dir / subdir links to). The time it takes is
// added to parent->timing["nested_runs_s"]. A
// relative `config_path` is resolved against the folder of the calling config (parent->config_file).
// The nested run writes its metrics.json and resolved_config.yaml there too; parent->files gains its
// files under `subdir/`. The nested run gets `seed` (kinds pass their own run's seed) and the parent's
// plant overrides (parent->plant_sets, see RunOptions::plant_sets).
std::filesystem::path RunNestedExperiment(const std::string& config_path, const std::string& subdir,
                                          std::uint64_t seed, RunContext* parent);

// A path named inside a config, resolved against that config's folder (absolute paths unchanged):
// for kinds reading e.g. `model: fig15_model.json`.
std::filesystem::path ResolveConfigPath(const RunContext& context, const std::string& path);

// Evaluates a config's `claims:` list against metrics: a JSON array of
// {claim, quote, line, metric, min?, max?, measured, holds} (holds false with measured null for a missing
// metric). Every claim needs `quote` (the chapter's words) and `line` (the 1-based chapter line where
// they start). `where` is the config file named in errors. The run evaluates `setup_checks:` (checks of
// a setting or a rig specification: quote and line, or a `source` instead) the same way into
// metrics.json's "setup_checks".
// `key` is "claims" or "setup_checks" (which of the two rules above applies).
// A claim's optional `why:` (the known cause when it does not hold) is copied into its row as "why".
nlohmann::json EvaluateClaims(const YAML::Node& claims, const nlohmann::json& metrics,
                              const std::string& where, const std::string& key = "claims");

}  // namespace nf

#endif  // NF_EXPERIMENTS_RUN_H_
