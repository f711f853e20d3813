// `nfdrive compare CONFIG`: a matrix of variants × scenarios × seeds through the run harness.
//
// Compare config (experiments/configs/compare/*.yaml; read strictly):
//
//   title: Online learners in the feedback-error loop   # one line, for summary.md
//   seeds: [1, 2, 3, 4, 5]          # list of seeds; or  seeds: {first: 1, count: 5}
//   scenarios:                      # >= 1; each is an experiment config run by the harness
//     - name: fig21                 # [a-z0-9_-]+, unique
//       config: ../paper/fig21_learning_fast.yaml   # relative to this file
//       set: {duration: 20}         # optional overrides, dotted key -> YAML value (as --set)
//       plant_tolerances:           # optional: plant parameters drawn per seed (below)
//         coulomb_friction: 0.1     # relative half-width: nominal * (1 + 0.1 u), u uniform in [-1, 1]
//         load_mass: {nominal: 30.0, tolerance: 0.1}   # nominal given where the config has none
//   variants:                       # >= 1; overrides applied after the scenario's
//     - name: gd
//       set: {controller.learner.name: gd}
//       plant_tolerances: {}        # optional, merged over the scenario's (e.g. per plant model)
//   metrics:                        # optional: the metrics to summarise (dotted); default every
//     - rms_error_m                 # numeric metric of metrics.json (nested objects flattened with
//     - {name: offset_removed_time_s, domain: nonnegative, better: lower, censored_at: duration}
//                                   # dots, lists skipped) plus claims_holding
//   bootstrap: {resamples: 4000, seed: 1, method: bca}  # optional (BootstrapOptions, statistics.h)
//   run_files: all                  # or small: drop the runs' CSV data and traces (RunFiles)
//   goals: [...]                    # optional: goals evaluated per scenario and variant (compare_goals.h)
//
// A metric is a name or a map {name, domain, better, censored_at}: `domain` (real | nonnegative |
// unit_interval | at_most_one | boolean; default real) bounds its intervals; `better` (lower | higher |
// none; default none) turns differences into verdicts and orders the ranks across scenarios;
// `censored_at` (a dotted key of the cell's resolved config, e.g. duration, or a number) marks a time
// that a run may never reach: a run without it is censored at that value, not dropped.
//
// Plant tolerances: for seed s every listed parameter p of the plant is set (a plant override, so that it
// reaches the nested runs too) to nominal * (1 + t u), u = 2 U - 1 with U uniform in [0, 1) drawn from
// a generator seeded by s and p only: every variant sees the same plant for the same seed. The nominal is
// the value under `plant:` of the resolved cell config unless given. The draws are in each run's
// manifest.json (plant_overrides).
//
// Cell i (scenario-major, then variant, then seed) runs into DIR/runs/<scenario>/<variant>/seed-<n>.
// Nested runs (an acquisition behind an identification ...) are computed once per content (the hash of
// their resolved config, seed and plant overrides) into DIR/nested/<hash>; the run folders link to them.
// Outputs: DIR/summary.csv (variant, scenario, seed, then one column per metric, sorted; identical for
// any --jobs and any number of MPI ranks), DIR/timing.csv (wall, nested-run and own times per run, which
// differ from run to run), DIR/intervals.csv and DIR/ranks.csv (what the plots draw), DIR/goals.csv (with
// `goals:`), DIR/summary.md (the goals first, then per metric, variant and scenario: runs that produced it / runs, mean and median with seeded bootstrap
// intervals within the metric's domain, proportions with Wilson intervals, censored metrics as success
// rate and Kaplan-Meier median; every pair of variants: the paired difference with its interval, the
// Wilcoxon signed-rank p, Holm-adjusted over the scenario's family, the rank-biserial effect size and a
// verdict; flags for variants that did not move and for trade-offs; across scenarios: average ranks, the
// Friedman test and the Nemenyi critical difference) and DIR/plots/<metric>.png, DIR/plots/cd_<metric>.png.
//
// MPI (built with NFDRIVE_HAVE_MPI and started by mpirun): rank r runs cells r, r+K, ...; the results
// are gathered to rank 0, which writes the same summary files.
#ifndef NF_EXPERIMENTS_COMPARE_H_
#define NF_EXPERIMENTS_COMPARE_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "nf/experiments/compare_goals.h"
#include "nf/experiments/experiment_kind.h"
#include "nf/experiments/statistics.h"

namespace nf {

struct CompareOptions {
  std::filesystem::path out_dir;  // empty -> results/compare/<config stem>
  int jobs = 0;                   // local threads per process; <= 0: every core
  int threads = 1;                // threads of each run's learners (RunOptions::threads); <= 0: every core
  bool quiet = false;
  bool render_plots = true;
  std::vector<ExperimentKind> extra_kinds;  // passed to every run (tests)
};

// Which way a metric improves.
enum class MetricDirection { kNone, kLower, kHigher };
inline constexpr EnumName<MetricDirection> kMetricDirectionNames[] = {
    {MetricDirection::kNone, "none"},
    {MetricDirection::kLower, "lower"},
    {MetricDirection::kHigher, "higher"},
};
inline std::span<const EnumName<MetricDirection>> EnumNames(MetricDirection) { return kMetricDirectionNames; }

// One summarised metric, as declared in the compare config (see above).
struct MetricSpec {
  std::string name;  // dotted path into metrics.json, or claims_holding
  MetricDomain domain = MetricDomain::kReal;
  MetricDirection better = MetricDirection::kNone;
  std::string censored_at;  // "" (not censored), a dotted config key or a number
  std::string where;        // "file:line:col: key 'metrics[i]'", for messages
};

struct CompareCell {
  std::string scenario, variant;
  std::uint64_t seed = 0;
  std::string config;                       // scenario config path
  std::string kind;                         // the resolved config's experiment kind
  std::vector<std::string> sets;            // --set style overrides (scenario's, then variant's)
  std::vector<std::string> plant_draws;     // plant.KEY=value from plant_tolerances (RunOptions::plant_sets)
  std::map<std::string, double> censoring;  // censored metric -> the value a run without it is censored at
  // Filled by the run:
  std::map<std::string, double> metrics;  // flattened numeric metrics
  double wall_time_s = 0.0;               // the whole run
  double nested_time_s = 0.0;  // of it, inside nested runs (acquisition, identification; shared ones
                               // computed by another cell count as the wait for them)
  std::map<std::string, double> timing;  // the kind's own timings (manifest.json "timing"), flattened
  std::string error;                     // non-empty if the run failed
};

struct CompareResult {
  std::vector<CompareCell> cells;  // in cell order (complete on rank 0 only under MPI)
  std::filesystem::path out_dir;
  int failed = 0;
  int ranks = 1;               // MPI ranks that shared the cells (1 without MPI)
  bool wrote_summary = false;  // false on MPI ranks other than 0
  std::string plots_message;
};

// Which files of the runs a comparison keeps (config key `run_files`).
enum class RunFiles {
  kAll,    // every file the runs wrote
  kSmall,  // metrics, manifests, configs and models; the CSV data and traces of a run are removed as it
           // finishes, those of the shared nested runs once every cell has run (a run is reproduced by `nfdrive run`
           // with the config, overrides and seed of its manifest.json, which still lists them)
};
inline constexpr EnumName<RunFiles> kRunFilesNames[] = {{RunFiles::kAll, "all"}, {RunFiles::kSmall, "small"}};
inline std::span<const EnumName<RunFiles>> EnumNames(RunFiles) { return kRunFilesNames; }

// A read compare config: its cells in order and what to summarise.
struct ComparePlan {
  std::string title;
  RunFiles run_files = RunFiles::kAll;
  std::vector<MetricSpec> metrics;  // empty: every numeric metric, domain real
  std::vector<CompareCell> cells;
  BootstrapOptions bootstrap;
  std::vector<GoalSpec> goals;
};
// Reads the compare config and lists its cells (no runs). Throws InputError for a bad config, including a
// metric or goal metric that no kind of the cells declares (ExperimentKind::metrics; `extra_kinds` are
// searched first, as by the runs).
ComparePlan ReadComparePlan(const std::string& config_path,
                            const std::vector<ExperimentKind>* extra_kinds = nullptr);
// The same, with only the metrics' names.
std::vector<CompareCell> PlanComparison(const std::string& config_path, std::vector<std::string>* metrics,
                                        std::string* title);
// Runs every cell and writes the summary (see above). Throws InputError for a bad config.
CompareResult RunComparison(const std::string& config_path, const CompareOptions& options);

// Writes summary.csv, timing.csv, intervals.csv, ranks.csv and summary.md of finished cells into `dir`.
void WriteComparisonSummary(const std::filesystem::path& dir, const std::string& config_path,
                            const ComparePlan& plan, const std::vector<CompareCell>& cells);

}  // namespace nf

#endif  // NF_EXPERIMENTS_COMPARE_H_
