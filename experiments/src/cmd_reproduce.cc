#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "nf/experiments/commands.h"
#include "nf/experiments/reproduce.h"

namespace nf {

void AddReproduceCommand(CLI::App* app) {
  auto* cmd = app->add_subcommand(
      "reproduce", "Run every paper config, render every figure and write a report of the chapter's claims.");
  auto options = std::make_shared<ReproduceOptions>();
  auto only = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("results/reproduce");
  auto configs = std::make_shared<std::string>();
  auto no_figures = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "Output folder (one run folder per config, report.md)")
      ->capture_default_str();
  cmd->add_option("--only", *only, "Comma-separated figures to run, e.g. fig14,fig21 (default: all)");
  cmd->add_option("--jobs", options->jobs, "Runs in parallel on local threads (default: every core)");
  cmd->add_option("--configs", *configs, "Folder of paper configs (default: experiments/configs/paper)");
  cmd->add_flag("--no-figures", *no_figures, "Do not render figures");
  cmd->add_flag("--quiet", options->quiet, "No progress output");
  cmd->callback([options, only, out, configs, no_figures] {
    options->out_dir = *out;
    options->configs_dir = *configs;
    options->render_figures = !*no_figures;
    std::stringstream list(*only);
    for (std::string item; std::getline(list, item, ',');) {
      if (!item.empty()) options->only.push_back(item);
    }
    const ReproduceResult result = Reproduce(*options);
    std::cout << "nfdrive reproduce: " << result.runs.size() << " runs, " << result.claims_holding << " of "
              << result.claims << " claims hold, " << result.failed_runs << " runs failed; report "
              << result.report.string() << "\n"
              << "  figures: " << result.figures_message << "\n"
              << "  total time " << std::fixed << std::setprecision(1) << result.seconds << " s\n";
    if (result.failed_runs > 0) {
      std::ostringstream what;
      what << result.failed_runs << " of " << result.runs.size() << " runs failed:";
      for (const auto& run : result.runs) {
        if (!run.error.empty()) what << "\n  " << run.stem << ": " << run.error;
      }
      throw std::runtime_error(what.str());
    }
  });
}

}  // namespace nf
