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
//   variants:                       # >= 1; overrides applied after the scenario's
//     - name: gd
//       set: {controller.learner.name: gd}
//   metrics: [rms_error_m]          # optional: the metrics to summarise (dotted); default every
//                                   # numeric metric of metrics.json (nested objects flattened with
//                                   # dots, lists skipped) plus claims_holding
//
// Cell i (scenario-major, then variant, then seed) runs into DIR/runs/<scenario>/<variant>/seed-<n>.
// Outputs: DIR/summary.csv (variant, scenario, seed, then one column per metric, sorted; identical for
// any --jobs and any number of MPI ranks), DIR/timing.csv (wall times, which differ from run to run),
// DIR/summary.md (mean, standard deviation and Student-t 95% interval per metric, variant and scenario;
// then, per scenario, the same statistics of the per-seed differences against the first variant) and
// DIR/plots/<metric>.png.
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

#include "nf/experiments/experiment_kind.h"

namespace nf {

struct CompareOptions {
  std::filesystem::path out_dir;  // empty -> results/compare/<config stem>
  int jobs = 0;                   // local threads per process; <= 0: every core
  bool quiet = false;
  bool render_plots = true;
  std::vector<ExperimentKind> extra_kinds;  // passed to every run (tests)
};

struct CompareCell {
  std::string scenario, variant;
  std::uint64_t seed = 0;
  std::string config;             // scenario config path
  std::vector<std::string> sets;  // --set style overrides (scenario's, then variant's)
  // Filled by the run:
  std::map<std::string, double> metrics;  // flattened numeric metrics
  double wall_time_s = 0.0;
  std::string error;  // non-empty if the run failed
};

struct CompareResult {
  std::vector<CompareCell> cells;  // in cell order (complete on rank 0 only under MPI)
  std::filesystem::path out_dir;
  int failed = 0;
  int ranks = 1;               // MPI ranks that shared the cells (1 without MPI)
  bool wrote_summary = false;  // false on MPI ranks other than 0
  std::string plots_message;
};

// Reads the compare config and lists its cells (no runs).
std::vector<CompareCell> PlanComparison(const std::string& config_path, std::vector<std::string>* metrics,
                                        std::string* title);
// Runs every cell and writes the summary (see above). Throws InputError for a bad config.
CompareResult RunComparison(const std::string& config_path, const CompareOptions& options);

// Statistics of one sample: mean, standard deviation (n - 1) and the 95% Student-t interval half-width.
struct SampleStats {
  int n = 0;
  double mean = 0.0, sd = 0.0, half_width = 0.0;
};
SampleStats ComputeStats(const std::vector<double>& values);
// Two-sided 95% quantile of Student's t with `dof` degrees of freedom (t_{0.975}).
double StudentT975(int dof);

}  // namespace nf

#endif  // NF_EXPERIMENTS_COMPARE_H_
