// Figures and notebooks on small run folders made here: the figure script renders them, and every
// notebook in notebooks/ executes headless (/usr/bin/python3 + nbclient) so that none can go stale.
#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/test_kinds.h"
#include "experiments/test_util.h"
#include "nf/experiments/compare.h"
#include "nf/experiments/figures.h"
#include "nf/experiments/reproduce.h"
#include "nf/experiments/run.h"

namespace nf {
namespace {

using ::testing::HasSubstr;
using testing::Slurp;
using testing::TempDir;
namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";

// A reproduce folder (two runs, one figure each) and a compare folder in `dir`.
void MakeFolders(const TempDir& dir) {
  dir.Write("paper/fig21_test.yaml", "kind: test_trace\nfigure: fig21\ntitle: Learning\nduration: 2\nclaims:\n"
                                     "  - {claim: small error, metric: rms_error_m, max: 0.05}\n");
  dir.Write("paper/fig10_test.yaml", "kind: test_trace\nfigure: fig10\nduration: 1\n");
  ReproduceOptions repro;
  repro.configs_dir = dir / "paper";
  repro.out_dir = dir / "repro";
  repro.quiet = true;
  repro.render_figures = false;
  repro.extra_kinds = testing::TestKinds();
  ASSERT_EQ(Reproduce(repro).failed_runs, 0);
  const std::string compare = dir.Write(
      "compare.yaml", "seeds: [1, 2, 3]\nscenarios:\n  - {name: s, config: paper/fig21_test.yaml}\n"
                      "variants:\n  - {name: a}\n  - {name: b, set: {noise: 0.03}}\n");
  CompareOptions options;
  options.out_dir = dir / "compare";
  options.quiet = true;
  options.render_plots = false;
  options.extra_kinds = testing::TestKinds();
  ASSERT_EQ(RunComparison(compare, options).failed, 0);
}

bool IsPng(const fs::path& path) { return Slurp(path).rfind("\x89PNG", 0) == 0; }

TEST(Figures, NoInterpreterGivesAClearMessage) {
  std::string tried;
  EXPECT_EQ(FindPythonAmong({"/nonexistent/python3", "no-such-python-xyz"}, &tried), "");
  const std::string message = NoPythonMessage(tried);
  EXPECT_THAT(message, HasSubstr("/nonexistent/python3, no-such-python-xyz"));
  EXPECT_THAT(message, HasSubstr("python3-matplotlib python3-pandas"));
  EXPECT_EQ(FindPythonAmong({"/nonexistent/python3", kPython}, &tried), kPython);
}

TEST(Figures, RendersRunFoldersAndComparisonPlots) {
  TempDir dir;
  MakeFolders(dir);
  const FigureRendering runs = RenderFigures({dir / "repro" / "fig10_test", dir / "repro" / "fig21_test"});
  ASSERT_TRUE(runs.rendered) << runs.message;
  EXPECT_TRUE(IsPng(dir / "repro" / "fig10_test" / "fig10.png"));
  EXPECT_TRUE(IsPng(dir / "repro" / "fig21_test" / "fig21.png"));
  EXPECT_FALSE(fs::exists(dir / "repro" / "figures.log"));
  const FigureRendering plots = RenderComparisonPlots(dir / "compare");
  ASSERT_TRUE(plots.rendered) << plots.message;
  EXPECT_TRUE(IsPng(dir / "compare" / "plots" / "rms_error_m.png"));
}

TEST(Notebooks, ExecuteHeadlessOnSmallRunFolders) {
  TempDir dir;
  MakeFolders(dir);
  const fs::path notebooks = fs::path(NFDRIVE_SOURCE_DIR) / "notebooks";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(notebooks)) {
    if (entry.path().extension() != ".ipynb") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    const std::string log = (dir / (entry.path().stem().string() + ".log")).string();
    const std::string command =
        "NFDRIVE_RUN_DIR='" + (dir / "repro" / "fig21_test").string() + "' NFDRIVE_COMPARE_DIR='" +
        (dir / "compare").string() + "' NFDRIVE_REPRODUCE_DIR='" + (dir / "repro").string() + "' " + kPython +
        " -c \"import sys, nbformat, nbclient; nb = nbformat.read(sys.argv[1], as_version=4); "
        "nbclient.NotebookClient(nb, timeout=120, kernel_name='python3', "
        "resources={'metadata': {'path': sys.argv[2]}}).execute()\" '" +
        entry.path().string() + "' '" + notebooks.string() + "' > '" + log + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << Slurp(log);
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace nf
