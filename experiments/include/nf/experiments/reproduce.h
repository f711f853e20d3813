// `nfdrive reproduce`: every paper config, every figure, and a report of the chapter's claims.
//
// Runs each experiment config of the configs folder (default experiments/configs/paper/, sorted by
// file name; files whose name starts with '_' are shared `base:` files, not experiments) into
// DIR/<config stem>/ through the same harness as `nfdrive run`, renders the figures, and writes
// DIR/report.md: per figure, each claim of the config's `claims:` list in the chapter's words, the
// metric measured, the expected range, and whether it holds. Claims that do not hold are listed again
// at the top, plainly. Nothing in the report is typed in by hand: it is built from the configs' claims
// and the runs' metrics.json.
#ifndef NF_EXPERIMENTS_REPRODUCE_H_
#define NF_EXPERIMENTS_REPRODUCE_H_

#include <filesystem>
#include <string>
#include <vector>

#include "nf/experiments/experiment_kind.h"

namespace nf {

struct ReproduceOptions {
  std::filesystem::path out_dir = "results/reproduce";
  std::filesystem::path configs_dir;  // empty -> the source tree's experiments/configs/paper
  // Only these figures (a config's `figure:` value, e.g. "fig14", or its file-name prefix); empty: all.
  std::vector<std::string> only;
  int jobs = 0;  // local threads; <= 0: every core
  bool quiet = false;
  bool render_figures = true;
  std::vector<ExperimentKind> extra_kinds;  // tests
};

struct ReproduceRun {
  std::string config, stem, figure, title;
  std::filesystem::path out_dir;
  double seconds = 0.0;
  std::string error;  // non-empty if the run failed
  int claims = 0, claims_holding = 0;
};

struct ReproduceResult {
  std::vector<ReproduceRun> runs;
  int failed_runs = 0, claims = 0, claims_holding = 0;
  double seconds = 0.0;
  std::filesystem::path report;
  std::string figures_message;
};

// The experiment configs of a folder, sorted (see above).
std::vector<std::filesystem::path> PaperConfigs(const std::filesystem::path& dir);
std::filesystem::path DefaultPaperConfigsDir();

ReproduceResult Reproduce(const ReproduceOptions& options);

}  // namespace nf

#endif  // NF_EXPERIMENTS_REPRODUCE_H_
