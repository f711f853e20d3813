#include <CLI/CLI.hpp>
#include <iostream>
#include <stdexcept>

#include "nf/core/check.h"
#include "nf/experiments/commands.h"
#include "nf/experiments/compare.h"

namespace nf {

void AddCompareCommand(CLI::App* app) {
  auto* cmd = app->add_subcommand(
      "compare",
      "Run a matrix of variants x scenarios x seeds and summarise every metric (local threads or MPI).");
  auto options = std::make_shared<CompareOptions>();
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto no_plots = std::make_shared<bool>(false);
  cmd->add_option(
         "config", *config, "Compare config, e.g. experiments/configs/compare/online_learners_fel.yaml")
      ->required();
  auto* out_option = cmd->add_option("--out", *out, "Output folder (default results/compare/<config stem>)");
  auto* jobs = cmd->add_option(
      "--jobs", options->jobs, "Runs in parallel on local threads per process, >= 1 (default: every core)");
  auto* threads = cmd->add_option("--threads",
                                  options->threads,
                                  "Threads of each run's learners, >= 1 (default 1: the runs themselves use the cores "
                                  "through --jobs); the results are the same for every count");
  cmd->add_flag("--no-plots", *no_plots, "Do not render the per-metric plots");
  cmd->add_flag("--quiet", options->quiet, "No progress output");
  cmd->callback([options, config, out, no_plots, jobs, out_option, threads] {
    NF_THROW_UNLESS(!threads->count() || options->threads >= 1,
                    "--threads " << options->threads << ": expected an integer >= 1");
    NF_THROW_UNLESS(!jobs->count() || options->jobs >= 1,
                    "--jobs " << options->jobs << ": expected an integer >= 1 (omit --jobs for every core)");
    NF_THROW_UNLESS(!out_option->count() || !out->empty(), "--out '': expected a folder to write");
    options->out_dir = *out;
    options->render_plots = !*no_plots;
    const CompareResult result = RunComparison(*config, *options);
    if (!result.wrote_summary) return;  // an MPI rank other than 0
    std::cout << "nfdrive compare: " << result.cells.size() << " runs -> "
              << (result.out_dir / "summary.md").string() << "\n";
    if (options->render_plots) std::cout << "  plots: " << result.plots_message << "\n";
    if (result.failed > 0) {
      throw std::runtime_error(std::to_string(result.failed) + " of " + std::to_string(result.cells.size()) +
                               " runs failed; see " + (result.out_dir / "timing.csv").string());
    }
  });
}

}  // namespace nf
