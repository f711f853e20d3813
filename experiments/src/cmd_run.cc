#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>

#include "nf/core/check.h"
#include "nf/core/memory_budget.h"
#include "nf/experiments/commands.h"
#include "nf/experiments/run.h"

namespace nf {

void AddRunCommand(CLI::App* app) {
  auto* cmd =
      app->add_subcommand("run", "Run one experiment config into a run folder (data, metrics, figure).");
  struct Args {
    std::string config;
    std::string out;
    std::int64_t seed = 0;
    std::vector<std::string> sets;
    bool quiet = false;
    bool no_figures = false;
    std::string max_memory;
    int threads = 1;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("config",
                  args->config,
                  "Experiment config (YAML), e.g. experiments/configs/paper/fig08_dead_zone.yaml")
      ->required();
  auto* out = cmd->add_option("--out", args->out, "Run folder to write (default results/<config stem>)");
  auto* seed = cmd->add_option("--seed", args->seed, "Seed, overriding the config's `seed`");
  cmd->add_option(
      "--set", args->sets, "Override a config value: KEY.PATH=VALUE (YAML scalar or flow), repeatable");
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->add_flag("--no-figures", args->no_figures, "Do not render the figure");
  cmd->add_option(
      "--max-memory",
      args->max_memory,
      "Stop a learner whose fit would allocate more than this (e.g. 4G, 512M); default: the memory "
      "available");
  cmd->add_option("--threads",
                  args->threads,
                  "Threads of the learners' batch evaluation and least-squares sums, >= 1, or 0 for every core "
                  "(default 1); the results are the same for every count");
  cmd->callback([args, seed, out] {
    NF_THROW_UNLESS(args->threads >= 0, "--threads " << args->threads << ": expected an integer >= 0 (0: every core)");
    NF_THROW_UNLESS(seed->count() == 0 || args->seed >= 0,
                    "--seed " << args->seed << ": expected an integer >= 0");
    NF_THROW_UNLESS(out->count() == 0 || !args->out.empty(), "--out '': expected a run folder to write");
    std::optional<ScopedMemoryLimit> memory_limit;
    if (!args->max_memory.empty()) memory_limit.emplace(ParseMemorySize(args->max_memory, "--max-memory"));
    RunOptions options;
    options.out_dir = args->out;
    if (seed->count() > 0) options.seed = static_cast<std::uint64_t>(args->seed);
    options.sets = args->sets;
    options.quiet = args->quiet;
    options.render_figures = !args->no_figures;
    options.threads = args->threads;
    RunExperimentFile(args->config, options);
  });
}

}  // namespace nf
