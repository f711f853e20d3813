#include "nf/experiments/reproduce.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/test_kinds.h"
#include "experiments/test_util.h"

namespace nf {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::Slurp;
using testing::TempDir;
namespace fs = std::filesystem;

ReproduceOptions Options(const TempDir& dir) {
  ReproduceOptions options;
  options.configs_dir = dir / "paper";
  options.out_dir = dir / "out";
  options.jobs = 2;
  options.quiet = true;
  options.render_figures = false;
  options.extra_kinds = testing::TestKinds();
  return options;
}

void WritePaper(const TempDir& dir) {
  dir.Write("paper/_shared.yaml", "kind: test_trace\nduration: 0.3\n");
  dir.Write(
      "paper/fig01_good.yaml",
      "base: _shared.yaml\nfigure: fig01\ntitle: Good\nnoise: 0\nclaims:\n"
      "  - {claim: 'The error is zero.', quote: 'the words', line: 1, metric: rms_error_m, max: 1e-12}\n");
  dir.Write(
      "paper/fig02_bad.yaml",
      "base: _shared.yaml\nfigure: fig02\ntitle: Bad\nnoise: 0.05\nclaims:\n"
      "  - {claim: 'The error is below one millimetre.', quote: 'the words', line: 1, metric: rms_error_m, "
      "max: 0.001}\n"
      "  - {claim: 'Enough samples.', quote: 'the words', line: 1, metric: samples, min: 10}\n"
      "  - {claim: 'It happens.', quote: 'the words', line: 1, metric: never_s, max: 3}\n"
      "  - {claim: 'Typo.', quote: 'the words', line: 1, metric: no_such_metric, max: 3}\n");
}

TEST(Reproduce, ListsExperimentConfigsSortedWithoutBases) {
  TempDir dir;
  WritePaper(dir);
  const auto configs = PaperConfigs(dir / "paper");
  ASSERT_EQ(configs.size(), 2u);
  EXPECT_EQ(configs[0].filename(), "fig01_good.yaml");
  EXPECT_EQ(configs[1].filename(), "fig02_bad.yaml");
}

TEST(Reproduce, ReportSaysPlainlyWhichClaimsDoNotReproduce) {
  TempDir dir;
  WritePaper(dir);
  const ReproduceResult result = Reproduce(Options(dir));
  EXPECT_EQ(result.failed_runs, 0);
  EXPECT_EQ(result.claims, 5);
  EXPECT_EQ(result.claims_holding, 2);
  const std::string report = Slurp(dir / "out" / "report.md");
  EXPECT_THAT(report, HasSubstr("**2 of 5 hold**; 3 do not reproduce"));
  EXPECT_THAT(report,
              HasSubstr("| It happens. | `never_s` | ≤ 3 | none (null) | **NO — does not reproduce** |"));
  EXPECT_THAT(report, HasSubstr("“Typo.” does not reproduce: `no_such_metric` = missing (no such metric)"));
  EXPECT_THAT(report, HasSubstr("## Claims that do not reproduce"));
  EXPECT_THAT(report, HasSubstr("“The error is below one millimetre.” does not reproduce"));
  EXPECT_THAT(report, HasSubstr("| The error is zero. | `rms_error_m` | ≤ 1e-12 | 0 | yes |"));
  EXPECT_THAT(report, HasSubstr("**NO — does not reproduce**"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "fig01_good" / "manifest.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "fig02_bad" / "trace.csv"));
}

TEST(Reproduce, OnlySelectsFigures) {
  TempDir dir;
  WritePaper(dir);
  ReproduceOptions options = Options(dir);
  options.only = {"fig02"};
  const ReproduceResult result = Reproduce(options);
  ASSERT_EQ(result.runs.size(), 1u);
  EXPECT_EQ(result.runs[0].figure, "fig02");
  EXPECT_FALSE(fs::exists(dir / "out" / "fig01_good"));
  EXPECT_THAT(Slurp(dir / "out" / "report.md"), Not(HasSubstr("fig01")));
  options.only = {"fig77"};
  EXPECT_THROW(Reproduce(options), InputError);
}

TEST(Reproduce, AFailingRunIsCountedAndReported) {
  TempDir dir;
  WritePaper(dir);
  dir.Write("paper/fig03_broken.yaml", "base: _shared.yaml\nfigure: fig03\nfail: true\n");
  dir.Write("paper/fig04_typo.yaml", "base: _shared.yaml\nfigure: fig04\nnoize: 1\n");
  const ReproduceResult result = Reproduce(Options(dir));
  EXPECT_EQ(result.failed_runs, 2);
  const std::string report = Slurp(dir / "out" / "report.md");
  EXPECT_THAT(report, HasSubstr("**The run failed:**"));
  EXPECT_THAT(report, HasSubstr("noize"));
  EXPECT_FALSE(fs::exists(dir / "out" / "fig03_broken"));
}

}  // namespace
}  // namespace nf
