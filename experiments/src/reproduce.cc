#include "nf/experiments/reproduce.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "nf/core/atomic_file.h"
#include "nf/core/check.h"
#include "nf/core/version.h"
#include "nf/experiments/figures.h"
#include "nf/experiments/parallel.h"
#include "nf/experiments/progress.h"
#include "nf/experiments/run.h"

namespace nf {
namespace fs = std::filesystem;

namespace {

std::string Number(const nlohmann::json& value) {
  if (value.is_null()) return "missing";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (!value.is_number()) return value.dump();
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  std::ostringstream os;
  os << std::setprecision(4) << value.get<double>();
  return os.str();
}

// The measured value of an evaluated claim: the number, "missing" (no such metric) or "none" (the
// metric is null: e.g. a time that never came).
std::string Measured(const nlohmann::json& claim) {
  const nlohmann::json& value = claim["measured"];
  if (!value.is_null()) return Number(value);
  const bool absent =
      claim.contains("note") && claim["note"].get<std::string>().find("not found") != std::string::npos;
  return absent ? "missing (no such metric)" : "none (null)";
}

std::string Expected(const nlohmann::json& claim) {
  const bool lo = claim.contains("min"), hi = claim.contains("max");
  if (lo && hi) return Number(claim["min"]) + " … " + Number(claim["max"]);
  if (lo) return "≥ " + Number(claim["min"]);
  return "≤ " + Number(claim["max"]);
}

std::string Cell(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\";
    out += c;
  }
  return out;
}

bool Selected(const std::vector<std::string>& only, const std::string& figure, const std::string& stem) {
  if (only.empty()) return true;
  for (const auto& want : only) {
    if (want == figure || stem.rfind(want, 0) == 0) return true;
  }
  return false;
}

std::string NowUtc() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &tm);
  return buffer;
}

}  // namespace

fs::path DefaultPaperConfigsDir() {
  if (const char* env = std::getenv("NFDRIVE_PAPER_CONFIGS_DIR"); env && *env) return env;
  return NFDRIVE_PAPER_CONFIGS_DIR;
}

std::vector<fs::path> PaperConfigs(const fs::path& dir) {
  NF_THROW_UNLESS(fs::is_directory(dir), dir.string() << ": no such configs folder");
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path& p = entry.path();
    if (!entry.is_regular_file() || (p.extension() != ".yaml" && p.extension() != ".yml")) continue;
    if (p.filename().string().starts_with("_")) continue;
    out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  return out;
}

ReproduceResult Reproduce(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path configs_dir = options.configs_dir.empty() ? DefaultPaperConfigsDir() : options.configs_dir;
  ReproduceResult result;
  for (const auto& config : PaperConfigs(configs_dir)) {
    ReproduceRun run;
    run.config = config.string();
    run.stem = config.stem().string();
    try {
      const YAML::Node resolved = ResolveConfig(run.config, {});
      if (resolved["figure"] && resolved["figure"].IsScalar()) run.figure = resolved["figure"].Scalar();
      if (resolved["title"] && resolved["title"].IsScalar()) run.title = resolved["title"].Scalar();
    } catch (const std::exception& e) {
      run.error = e.what();  // reported as a failed run below
    }
    if (!Selected(options.only, run.figure, run.stem)) continue;
    run.out_dir = options.out_dir / run.stem;
    result.runs.push_back(run);
  }
  NF_THROW_UNLESS(!result.runs.empty(),
                  "nothing to reproduce: no config in " << configs_dir.string() << " matches --only");
  fs::create_directories(options.out_dir);
  const int jobs = ResolveJobs(options.jobs);
  Progress progress("reproduce", static_cast<int>(result.runs.size()), options.quiet);
  std::vector<nlohmann::json> metrics(result.runs.size());
  ParallelFor(static_cast<int>(result.runs.size()), jobs, [&](int i) {
    ReproduceRun& run = result.runs[i];
    if (!run.error.empty()) {
      progress.Done(run.stem + " FAILED");
      return;
    }
    RunOptions run_options;
    run_options.out_dir = run.out_dir;
    run_options.quiet = true;
    run_options.render_figures = false;
    run_options.extra_kinds = options.extra_kinds;
    try {
      const RunResult r = RunExperiment(run.config, run_options);
      metrics[i] = r.metrics;
      run.seconds = r.seconds;
      for (const auto& claim : r.metrics["claims"]) {
        ++run.claims;
        run.claims_holding += claim["holds"].get<bool>() ? 1 : 0;
      }
    } catch (const std::exception& e) {
      run.error = e.what();
    }
    progress.Done(run.stem + (run.error.empty() ? "" : " FAILED"));
  });
  progress.Finish();

  // Figures: one Python process per job, each rendering a share of the run folders.
  std::vector<fs::path> rendered_dirs;
  for (const auto& run : result.runs) {
    if (run.error.empty()) rendered_dirs.push_back(run.out_dir);
  }
  bool all_rendered = true;
  if (options.render_figures && !rendered_dirs.empty()) {
    const int groups = std::min<int>(jobs, static_cast<int>(rendered_dirs.size()));
    std::vector<FigureRendering> renderings(groups);
    ParallelFor(groups, groups, [&](int g) {
      std::vector<fs::path> share;
      for (std::size_t i = g; i < rendered_dirs.size(); i += groups) share.push_back(rendered_dirs[i]);
      renderings[g] = RenderFigures(share);
    });
    for (const auto& r : renderings) {
      all_rendered = all_rendered && r.rendered;
      if (!r.rendered) result.figures_message = r.message;
    }
    if (all_rendered) result.figures_message = renderings[0].message;
  } else {
    all_rendered = false;
    result.figures_message =
        options.render_figures ? "no run succeeded" : "figures not rendered (--no-figures)";
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<std::string> failures;
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const ReproduceRun& run = result.runs[i];
    result.claims += run.claims;
    result.claims_holding += run.claims_holding;
    if (!run.error.empty()) {
      ++result.failed_runs;
      continue;
    }
    for (const auto& claim : metrics[i]["claims"]) {
      if (!claim["holds"].get<bool>()) {
        failures.push_back("**" + (run.figure.empty() ? run.stem : run.figure) + "**: “" +
                           Cell(claim["claim"].get<std::string>()) + "” does not reproduce: `" +
                           claim["metric"].get<std::string>() + "` = " + Measured(claim) + ", expected " +
                           Expected(claim) + ".");
      }
    }
  }

  std::ostringstream md;
  md << "# Reproduction report\n\n"
     << "Costa Branco & Dente, *Design of an electro-hydraulic system using neuro-fuzzy techniques*, "
        "reproduced on "
        "a simulated rig by nfdrive "
     << NfdriveVersion() << " (commit " << NfdriveGitCommit() << ") on " << NowUtc() << ".\n\n"
     << "- Configs: `" << DisplayPath(configs_dir) << "` (" << result.runs.size()
     << (result.runs.size() == 1 ? " run" : " runs");
  if (!options.only.empty()) {
    md << ", only";
    for (const auto& o : options.only) md << " " << o;
  }
  md << ")\n"
     << "- Claims: **" << result.claims_holding << " of " << result.claims << " hold**"
     << (result.claims_holding == result.claims
             ? ""
             : "; " + std::to_string(result.claims - result.claims_holding) + " do not reproduce")
     << "\n"
     << "- Runs that failed: " << result.failed_runs << "\n"
     << "- Figures: " << (all_rendered ? "rendered" : "NOT rendered — " + result.figures_message) << "\n"
     << "- Total time: " << std::fixed << std::setprecision(1) << result.seconds << " s on " << jobs
     << " job(s)\n\n";
  md.unsetf(std::ios::fixed);
  if (!failures.empty()) {
    md << "## Claims that do not reproduce\n\n";
    for (const auto& f : failures) md << "- " << f << "\n";
    md << "\n";
  }
  md << "## Overview\n\n| figure | config | claims holding | time [s] |\n|---|---|---|---|\n";
  for (const auto& run : result.runs) {
    std::ostringstream t;
    t << std::fixed << std::setprecision(2) << run.seconds;
    md << "| " << (run.figure.empty() ? "–" : run.figure) << " | `" << run.stem << ".yaml` | "
       << (run.error.empty() ? std::to_string(run.claims_holding) + " / " + std::to_string(run.claims)
                             : "**run failed**")
       << " | " << (run.error.empty() ? t.str() : "–") << " |\n";
  }
  md << "\n";
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const ReproduceRun& run = result.runs[i];
    md << "## " << (run.figure.empty() ? run.stem : run.figure)
       << (run.title.empty() ? "" : " — " + run.title) << "\n\n"
       << "Config `" << DisplayPath(run.config) << "`, run folder `" << run.stem
       << "/`. Command: `nfdrive run " << DisplayPath(run.config) << "`.\n\n";
    if (!run.error.empty()) {
      md << "**The run failed:** " << Cell(run.error) << "\n\n";
      continue;
    }
    for (const auto& png : ListFigureFiles(run.out_dir))
      md << "![" << png << "](" << run.stem << "/" << png << ")\n\n";
    const nlohmann::json& claims = metrics[i]["claims"];
    if (claims.empty()) {
      md << "No claims are stated for this run.\n\n";
      continue;
    }
    md << "| the chapter says | metric | expected | measured | holds |\n|---|---|---|---|---|\n";
    for (const auto& claim : claims) {
      md << "| " << Cell(claim["claim"].get<std::string>()) << " | `" << claim["metric"].get<std::string>()
         << "` | " << Expected(claim) << " | " << Measured(claim) << " | "
         << (claim["holds"].get<bool>() ? "yes" : "**NO — does not reproduce**") << " |\n";
    }
    md << "\n";
  }
  result.report = options.out_dir / "report.md";
  WriteFileAtomically(result.report.string(), md.str());
  return result;
}

}  // namespace nf
