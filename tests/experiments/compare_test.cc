#include "nf/experiments/compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "experiments/test_kinds.h"
#include "experiments/test_util.h"
#include "nf/core/check.h"
#include "nf/experiments/run.h"

namespace nf {
namespace {

// OpenMPI keeps its own allocations until exit by design (its plugins are unloaded at MPI_Finalize,
// so LeakSanitizer cannot even name them): leak checking is off for the ranks, every other
// sanitizer check stays on. Elsewhere the variable is ignored.
constexpr const char* kMpirun = "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -n 2 ";

using ::testing::HasSubstr;
using testing::Slurp;
using testing::TempDir;
namespace fs = std::filesystem;

// Writes a scenario and a compare config (2 variants x 2 scenarios x 3 seeds) into `dir`.
std::string WriteCompareConfig(const TempDir& dir) {
  dir.Write(
      "scenario.yaml",
      "kind: test_trace\nduration: 0.4\nnoise: 0.01\n"
      "claims:\n  - {claim: small error, quote: 'the words', line: 1, metric: rms_error_m, max: 0.011}\n");
  return dir.Write("compare.yaml",
                   "title: Test comparison\n"
                   "seeds: {first: 11, count: 3}\n"
                   "scenarios:\n"
                   "  - {name: short, config: scenario.yaml}\n"
                   "  - {name: long, config: scenario.yaml, set: {duration: 0.8}}\n"
                   "variants:\n"
                   "  - {name: quiet, set: {noise: 0.001}}\n"
                   "  - {name: loud, set: {noise: 0.02, extra.scale: 2}}\n");
}

CompareOptions Options(const fs::path& out, int jobs) {
  CompareOptions options;
  options.out_dir = out;
  options.jobs = jobs;
  options.quiet = true;
  options.render_plots = false;
  options.extra_kinds = testing::TestKinds();
  return options;
}

TEST(Compare, PlansScenarioMajorCellsWithOverrides) {
  TempDir dir;
  std::vector<std::string> metrics;
  std::string title;
  const auto cells = PlanComparison(WriteCompareConfig(dir), &metrics, &title);
  ASSERT_EQ(cells.size(), 12u);
  EXPECT_EQ(title, "Test comparison");
  EXPECT_EQ(cells[0].scenario, "short");
  EXPECT_EQ(cells[0].variant, "quiet");
  EXPECT_EQ(cells[0].seed, 11u);
  EXPECT_EQ(cells[2].seed, 13u);
  EXPECT_EQ(cells[3].variant, "loud");
  EXPECT_EQ(cells[6].scenario, "long");
  EXPECT_THAT(cells[9].sets, ::testing::ElementsAre("duration=0.8", "noise=0.02", "extra.scale=2"));
}

// Every shipped compare config plans, and every override of its variants and scenarios names a key that
// the scenario config (with its base chain) already has: a misspelt key would otherwise only fail when
// that cell runs.
TEST(Compare, ShippedConfigsPlanAndOverrideOnlyExistingKeys) {
  const fs::path folder = fs::path(NFDRIVE_SOURCE_DIR) / "experiments" / "configs" / "compare";
  int configs = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    ++configs;
    SCOPED_TRACE(entry.path().filename().string());
    std::vector<std::string> metrics;
    std::string title;
    const auto cells = PlanComparison(entry.path().string(), &metrics, &title);
    EXPECT_FALSE(cells.empty());
    EXPECT_FALSE(metrics.empty());
    EXPECT_FALSE(title.empty());
    for (const CompareCell& cell : cells) {
      const YAML::Node scenario = ResolveConfig(cell.config, {});
      for (const std::string& set : cell.sets) {
        const std::string key = set.substr(0, set.find('='));
        YAML::Node node = YAML::Clone(scenario);
        std::stringstream path(key);
        std::string part;
        bool found = true;
        while (found && std::getline(path, part, '.')) {
          found = node.IsMap() && node[part].IsDefined();
          if (found) node = node[part];
        }
        EXPECT_TRUE(found) << cell.variant << ": '" << key << "' is not a key of " << cell.config;
      }
    }
  }
  EXPECT_GE(configs, 4);
}

TEST(Compare, SummaryDoesNotDependOnJobs) {
  TempDir dir;
  const std::string config = WriteCompareConfig(dir);
  const CompareResult one = RunComparison(config, Options(dir / "one", 1));
  const CompareResult two = RunComparison(config, Options(dir / "two", 2));
  EXPECT_EQ(one.failed, 0);
  const std::string csv = Slurp(dir / "one" / "summary.csv");
  EXPECT_EQ(csv, Slurp(dir / "two" / "summary.csv"));
  EXPECT_THAT(csv, ::testing::StartsWith("variant,scenario,seed,"));
  EXPECT_THAT(csv, HasSubstr("rms_error_m"));
  EXPECT_THAT(csv, HasSubstr("nested.scale"));
  EXPECT_THAT(csv, HasSubstr("claims_holding"));
  // 12 rows + header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
  // Every cell is an ordinary run folder.
  EXPECT_TRUE(fs::is_regular_file(dir / "one" / "runs" / "long" / "loud" / "seed-12" / "manifest.json"));
  const std::string md = Slurp(dir / "one" / "summary.md");
  EXPECT_THAT(md, HasSubstr("## Scenario short"));
  EXPECT_THAT(md, HasSubstr("95% interval"));
  EXPECT_THAT(md, HasSubstr("| `rms_error_m` | loud | 3 |"));
  // Paired by seed against the first variant: loud - quiet > 0 in every seed, so the interval is above 0.
  EXPECT_THAT(md, HasSubstr("### Paired differences against quiet (same seed; variant − quiet)"));
  const auto paired = md.find("| `rms_error_m` | loud | 3 | ", md.find("### Paired differences"));
  ASSERT_NE(paired, std::string::npos);
  const std::string row = md.substr(paired, md.find('\n', paired) - paired);
  const double low = std::stod(row.substr(row.find('[') + 1));
  EXPECT_GT(low, 0.0) << row;
  // The loud variant has the larger error in every seed.
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(one.cells[i].metrics.at("rms_error_m"), one.cells[3 + i].metrics.at("rms_error_m"));
  }
}

TEST(Compare, FailedCellsAreReportedNotHidden) {
  TempDir dir;
  dir.Write("scenario.yaml", "kind: test_trace\nduration: 0.2\n");
  const std::string config = dir.Write("compare.yaml",
                                       "seeds: [1, 2]\nscenarios:\n  - {name: s, config: scenario.yaml}\n"
                                       "variants:\n  - {name: ok}\n  - {name: broken, set: {fail: true}}\n");
  const CompareResult result = RunComparison(config, Options(dir / "out", 2));
  EXPECT_EQ(result.failed, 2);
  EXPECT_THAT(Slurp(dir / "out" / "summary.md"), HasSubstr("2 run(s) failed"));
}

TEST(Compare, BadConfigsAreErrors) {
  TempDir dir;
  dir.Write("scenario.yaml", "kind: test_trace\n");
  for (const std::string text :
       {"seeds: []\nscenarios: [{name: s, config: scenario.yaml}]\nvariants: [{name: a}]\n",
        "seeds: [1]\nscenarios: [{name: s, config: missing.yaml}]\nvariants: [{name: a}]\n",
        "seeds: [1]\nscenarios: [{name: s, config: scenario.yaml}]\nvariants: [{name: a}, {name: a}]\n",
        "seeds: [1]\nscenarios: [{name: s, config: scenario.yaml}]\nvariants: [{name: 'A B'}]\n",
        "seeds: [1]\nscenarios: [{name: s, config: scenario.yaml}]\nvariants: [{name: a, set: {x..y: 1}}]\n",
        "seeds: [1]\nscenarios: [{name: s, config: scenario.yaml}]\nvariants: [{name: a}]\ntypo: 1\n"}) {
    SCOPED_TRACE(text);
    const std::string config = dir.Write("compare.yaml", text);
    std::vector<std::string> metrics;
    std::string title;
    EXPECT_THROW(PlanComparison(config, &metrics, &title), InputError);
  }
}

TEST(CompareStats, MeanSdAndStudentInterval) {
  const SampleStats s = ComputeStats({1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(s.half_width, 2.776 * std::sqrt(2.5) / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(StudentT975(1), 12.706, 1e-9);
  EXPECT_NEAR(StudentT975(40), 2.0211, 2e-4);
  EXPECT_NEAR(StudentT975(120), 1.9799, 2e-4);
  EXPECT_NEAR(StudentT975(100000), 1.95996, 1e-4);
  EXPECT_EQ(ComputeStats({}).n, 0);
  EXPECT_EQ(ComputeStats({2.0}).sd, 0.0);
}

#ifdef NFDRIVE_HAVE_MPI
TEST(CompareMpi, TwoRanksGiveTheLocalSummary) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) {
    GTEST_FAIL() << "built with MPI but mpirun is not on PATH";
  }
  TempDir dir;
  const std::string config = WriteCompareConfig(dir);
  RunComparison(config, Options(dir / "local", 2));
  const std::string command = std::string(kMpirun) +
                              std::string(NFDRIVE_COMPARE_WORKER) + " " + config + " " +
                              (dir / "mpi").string() + " > " + (dir / "mpirun.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << Slurp(dir / "mpirun.log");
  EXPECT_EQ(Slurp(dir / "local" / "summary.csv"), Slurp(dir / "mpi" / "summary.csv"));
  // Both ranks ran cells: rank 1 owns the odd cells, e.g. cell 1 = short / quiet / seed 12.
  EXPECT_TRUE(fs::is_regular_file(dir / "mpi" / "runs" / "short" / "quiet" / "seed-12" / "metrics.json"));
  EXPECT_THAT(Slurp(dir / "mpirun.log"), HasSubstr("ranks 2"));
}

// The command itself, `mpirun -n 2 nfdrive compare CONFIG`, on the real (simulated) rig.
TEST(CompareMpi, NfdriveUnderMpirunGivesTheLocalSummary) {
  TempDir dir;
  dir.Write("open_loop.yaml",
            "kind: open_loop\nseed: 1\nduration: 1.0\nplant: {model: electro_hydraulic, initial_position: 0.1}\n"
            "profile: {type: sine, offset: 0.0, amplitude: 2000.0, frequency: 0.5}\nsaturation_rpm: 3000.0\n");
  const std::string config = dir.Write("compare.yaml",
                                       "seeds: [1, 2, 3]\nscenarios:\n  - {name: drift, config: open_loop.yaml}\n"
                                       "variants:\n  - {name: small, set: {profile.amplitude: 1500}}\n"
                                       "  - {name: large, set: {profile.amplitude: 2500}}\n");
  CompareOptions local;
  local.out_dir = dir / "local";
  local.jobs = 2;
  local.quiet = true;
  local.render_plots = false;
  ASSERT_EQ(RunComparison(config, local).failed, 0);
  const std::string command = std::string(kMpirun) + std::string(NFDRIVE_BINARY) +
                              " compare " + config + " --out " + (dir / "mpi").string() +
                              " --jobs 1 --no-plots --quiet > " + (dir / "mpirun.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << Slurp(dir / "mpirun.log");
  const std::string csv = Slurp(dir / "local" / "summary.csv");
  EXPECT_EQ(csv, Slurp(dir / "mpi" / "summary.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  // One summary line, from rank 0 only.
  const std::string log = Slurp(dir / "mpirun.log");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_THAT(log, HasSubstr("nfdrive compare: 6 runs"));
}
#endif

}  // namespace
}  // namespace nf
