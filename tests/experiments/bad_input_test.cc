// Bad input through the `nfdrive` binary, one row per case of the reliability issue: every row must end
// with exit status 2, a one-line "nfdrive: error: ..." naming the option, key or file and what was
// expected, every input byte-for-byte unchanged, and no output (nor a staging folder) left behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/test_util.h"
#include "nf/core/io/csv_table.h"
#include "nf/core/io/model_io.h"

namespace nf {
namespace {

using ::testing::HasSubstr;
using testing::Nfdrive;
using testing::Outcome;
using testing::Slurp;
using testing::TempDir;
namespace fs = std::filesystem;

std::string StaticCsv(int rows) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::ostringstream csv;
  csv << "a,b,y\n";
  csv.precision(17);
  for (int k = 0; k < rows; ++k) {
    const double a = u(rng), b = u(rng);
    csv << a << "," << b << "," << std::sin(2.0 * a) + b * b << "\n";
  }
  return csv.str();
}

const std::string kPaper = std::string(NFDRIVE_SOURCE_DIR) + "/experiments/configs/paper/";

// The files every case starts from: data.csv, m.json (a fitted model), m.fll (its export), a config
// copied from the paper folder, and a folder that nfdrive did not make.
void Populate(const TempDir& dir) {
  dir.Write("data.csv", StaticCsv(200));
  const Outcome fit = Nfdrive(dir, "fit --data data.csv --inputs a,b --output y --mfs 3,3 --learner ls_conclusions --out m.json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  const Outcome exported = Nfdrive(dir, "export --model m.json --out m.fll");
  ASSERT_EQ(exported.status, 0) << exported.err;
  dir.Write("v.csv", StaticCsv(100));
  dir.Write("m.learning_curve.csv", StaticCsv(50));
  const Outcome exported_fis = Nfdrive(dir, "export --model m.json --out m.fis");
  ASSERT_EQ(exported_fis.status, 0) << exported_fis.err;
  // Model files of an unknown kind, and first-order terms of the wrong length (3 values for 2 inputs).
  nlohmann::json kind = nlohmann::json::parse(Slurp(dir.path() / "m.json"));
  kind["kind"] = "neural_net";
  dir.Write("kind.json", kind.dump(2));
  std::string fll = Slurp(dir.path() / "m.fll");
  fll.replace(fll.find("term: w0 Constant "), 18, "term: w0 Linear 1 ");
  dir.Write("lin.fll", fll);
  std::string fis = Slurp(dir.path() / "m.fis");
  fis.replace(fis.find("'constant',["), 12, "'linear',[1 ");
  dir.Write("lin.fis", fis);
  dir.Write("fig08.yaml", "base: " + kPaper + "fig08_dead_zone.yaml\n");
  dir.Write("escape.yaml", "base: " + kPaper + "fig08_dead_zone.yaml\nfigure: ../../escape\n");
  dir.Write("mine/notes.txt", "the user's own notes\n");
  dir.Write("broken/fig08_typo.yaml", "base: " + kPaper + "fig08_dead_zone.yaml\nduraton: 3\n");
  dir.Write("fig09.yaml", "base: " + kPaper + "fig09_open_loop_drift.yaml\n");
  dir.Write("fig10.yaml", "base: " + kPaper + "fig10_p_control_sine.yaml\n");
  dir.Write("fig14.yaml", "base: " + kPaper + "fig14_cluster_init.yaml\n");
  const std::string matrix = "scenarios:\n  - {name: s, config: fig08.yaml}\nvariants:\n  - {name: a}\n";
  dir.Write("dup_seeds.yaml", "seeds: [1, 1]\n" + matrix);
  dir.Write("one.yaml", "seeds: [1]\n" + matrix);
  dir.Write("typo.yaml", "seeds: [1, 2]\n" + matrix + "  - {name: b, set: {plant.modle: simple}}\n");
  dir.Write("unknown_metric.yaml", "seeds: [1]\n" + matrix + "metrics: [dead_zone_width_rpm, no_such_metric]\n");
  dir.Write("unknown_goal_metric.yaml",
            "seeds: [1]\n" + matrix + "goals:\n  - {goal: narrow, metric: dead_zone_widht_rpm, compare: '<', against: 2000}\n");
  dir.Write("goal_typo.yaml",
            "seeds: [1]\n" + matrix + "goals:\n  - {goal: narrow, metric: dead_zone_width_rpm, compare: '<', against: 2000, treshold: 1}\n");
  dir.Write("dup.yaml", "base: " + kPaper + "fig08_dead_zone.yaml\nseed: 2\nseed: 3\n");
  const std::string identification =
      "kind: identification\ninputs: [a, b]\noutput: y\nmodel: {sets: [2, 2], order: 1, shape: gbell}\n";
  dir.Write("checked.yaml",
            identification +
                "data: {train: data.csv, test: v.csv, validation: v.csv}\n"
                "learners: [{name: anfis, options: {max_epochs: 20}}]\n");
  dir.Write("unchecked.yaml",
            identification +
                "data: {train: data.csv, test: v.csv}\n"
                "learners: [{name: anfis, options: {max_epochs: 20}}]\n");
  dir.Write("validation_unused.yaml",
            identification +
                "data: {train: data.csv, validation: v.csv}\n"
                "learners: [{name: ls_conclusions}]\n");
  dir.Write("validation_missing.yaml",
            identification +
                "data: {train: data.csv, validation: w.csv}\n"
                "learners: [{name: anfis}]\n");
  dir.Write("latin1.yaml", "base: " + kPaper + "fig08_dead_zone.yaml\ntitle: caf\xe9\n");
}

struct Case {
  std::string name;
  std::string args;
  std::string error;  // a part of the error message
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      // Outputs never replace inputs.
      {"FitOutIsTheData", "fit --data data.csv --inputs a,b --output y --mfs 3,3 --learner ls_conclusions --out data.csv",
       "--out data.csv: is the input --data data.csv"},
      {"FitOutIsTheDataByAnotherPath",
       "fit --data data.csv --inputs a,b --output y --mfs 3,3 --learner ls_conclusions --out ./mine/../data.csv",
       "is the input --data data.csv"},
      {"EvalOutIsTheData", "eval --model m.json --data data.csv --out data.csv", "is the input --data data.csv"},
      {"EvalOutIsTheModel", "eval --model m.json --data data.csv --out m.json", "is the input --model m.json"},
      {"ExportOutIsTheModel", "export --model m.json --out m.json --format fll", "is the input --model m.json"},
      {"ImportOutIsTheInput", "import m.fll --out m.fll", "is the input --in m.fll"},
      {"RunOutContainsTheConfig", "run fig08.yaml --out . --no-figures", "contains the input config fig08.yaml"},
      {"ReproduceIntoAForeignFolder", "reproduce --out mine --only fig08 --seeds 1 --no-figures",
       "mine exists and was not made by nfdrive reproduce"},
      // Accepted silently before.
      {"FitWidthInfinite", "fit --data data.csv --inputs a,b --output y --mfs 3,3 --learner ls_conclusions --width inf --out w.json",
       "--width inf: expected a finite number > 0"},
      {"FitTrainFractionZero",
       "fit --data data.csv --inputs a,b --output y --mfs 3,3 --learner ls_conclusions --train-fraction 0 --out w.json",
       "--train-fraction 0: expected in (0, 1)"},
      {"FitTooLargeForMemory",
       "fit --data data.csv --inputs a,b --output y --mfs 1000,300 --learner ls_conclusions --out w.json",
       "the dense normal equations of 300000 conclusions would take"},
      {"FitOrderTwo", "fit --data data.csv --inputs a,b --output y --mfs 3,3 --order 2 --learner anfis --out w.json",
       "--order 2: expected 0 (constant consequents) or 1 (linear consequents)"},
      {"FitUnknownShape", "fit --data data.csv --inputs a,b --output y --mfs 3,3 --shape bell --learner anfis --out w.json",
       "--shape 'bell': expected gaussian, triangular, gbell or trapezoid"},
      {"FitOutIsTheValidation",
       "fit --data data.csv --validation v.csv --inputs a,b --output y --mfs 3,3 --learner anfis --out v.csv",
       "is the input --validation v.csv"},
      {"FitLearningCurveIsTheValidation",
       "fit --data data.csv --validation m.learning_curve.csv --inputs a,b --output y --mfs 3,3 --learner anfis --out m.json",
       "is the input --validation m.learning_curve.csv"},
      {"FitValidationMissing",
       "fit --data data.csv --validation missing.csv --inputs a,b --output y --mfs 3,3 --learner anfis --out w.json",
       "missing.csv"},
      {"FitInputIsTheOutput", "fit --data data.csv --inputs a,y@0 --output y --mfs 3,3 --learner ls_conclusions --out w.json",
       "input 'y@0' is the output column 'y' at lag 0"},
      {"FitNegativeThreads", "fit --data data.csv --inputs a,b --output y --mfs 3,3 --learner ls_conclusions --threads -1 --out w.json",
       "--threads -1: expected an integer >= 0 (0: every core)"},
      {"RunNegativeThreads", "run fig08.yaml --threads -2 --out r --no-figures",
       "--threads -2: expected an integer >= 0 (0: every core)"},
      {"CompareZeroThreads", "compare one.yaml --out c --threads 0 --no-plots", "--threads 0: expected an integer >= 1"},
      {"RunNegativeSeed", "run fig08.yaml --seed -1 --out r --no-figures", "--seed -1: expected an integer >= 0"},
      {"RunEmptyOut", "run fig08.yaml --out '' --no-figures", "--out '': expected a run folder"},
      {"RunFigureEscapes", "run escape.yaml --out r --no-figures", "'../../escape' is not a figure name"},
      {"ReproduceBrokenConfig", "reproduce --configs broken --out p --seeds 2 --no-figures --quiet",
       "key 'duraton': unknown key"},
      {"ReproduceUnknownFigure", "reproduce --out p --only fig08,fig999 --seeds 1 --no-figures",
       "--only: 'fig999' matches no config"},
      {"ReproduceEmptyOnly", "reproduce --out p --only '' --seeds 1 --no-figures", "--only '': expected one or more"},
      {"ReproduceZeroJobs", "reproduce --out p --only fig08 --jobs 0 --seeds 1 --no-figures", "--jobs 0: expected an integer >= 1"},
      // Crashes and hangs, from a one-value change to a paper config.
      {"OpenLoopPeriodLongerThanTheRun", "run fig09.yaml --set sampling_period=100 --out r --no-figures",
       "key 'sampling_period' = '100': 20 s at a sampling period of 100 s gives 0.2 samples; expected 10 to"},
      {"OpenLoopPeriodLongerThanTheSine", "run fig09.yaml --set sampling_period=5.0 --out r --no-figures",
       "gives 4 samples; expected 10 to"},
      {"OpenLoopSineAboveTheSamplingRate", "run fig09.yaml --set profile.frequency=400 --out r --no-figures",
       "key 'profile.frequency' = '400': frequency 400 Hz gives 2.5 samples a period"},
      {"BandwidthAboveTheSamplingRate", "run fig10.yaml --set 'bandwidth.frequencies=[0.1,5000]' --out r --no-figures",
       "key 'bandwidth.frequencies'"},
      {"SweepTooLong", "run fig10.yaml --set analysis.sweep_duration=4294967296 --out r --no-figures",
       "key 'analysis.sweep_duration' = '4294967296'"},
      {"DurationTooLong", "run fig09.yaml --set duration=1e300 --out r --no-figures",
       "key 'duration' = '1e300'"},
      {"DurationTooManySamples", "run fig09.yaml --set duration=1.0e7 --out r --no-figures",
       "gives 1e+10 samples; expected 10 to 10000000 samples"},
      // Errors that named neither file nor key.
      {"HugeListIndex", "run fig08.yaml --set claims.99999999999999999999.min=3 --out r --no-figures",
       "'99999999999999999999' is not an index in it"},
      {"DuplicateKey", "run dup.yaml --out r --no-figures", "dup.yaml:3:1: key 'seed' appears twice"},
      {"NotUtf8", "run latin1.yaml --out r --no-figures", "key 'title': the value is not UTF-8 text (byte 0xe9"},
      {"TooManyRules", "run fig14.yaml --set 'model.sets=[1000000,11,7]' --out r --no-figures",
       "key 'model.sets'"},
      {"CompareDuplicateSeeds", "compare dup_seeds.yaml --out c --no-plots", "seed 1 appears twice"},
      {"CompareMisspeltOverride", "compare typo.yaml --out c --no-plots --quiet", "key 'plant.modle': unknown key"},
      {"CompareUnknownMetric", "compare unknown_metric.yaml --out c --no-plots",
       "unknown_metric.yaml:6:32: key 'metrics[1]' = 'no_such_metric': no run of this comparison (kind pump_sweep) "
       "produces this metric; expected one of: branch_speed_gap_max_m_per_s, branches_falling,"},
      {"CompareUnknownGoalMetric", "compare unknown_goal_metric.yaml --out c --no-plots",
       "key 'goals[0].metric' = 'dead_zone_widht_rpm': no run of this comparison (kind pump_sweep)"},
      {"CompareGoalMisspeltKey", "compare goal_typo.yaml --out c --no-plots", "key 'goals[0].treshold': unknown key"},
      {"CompareZeroJobs", "compare one.yaml --out c --jobs 0 --no-plots", "--jobs 0: expected an integer >= 1"},
      {"CompareIntoAForeignFolder", "compare one.yaml --out mine --no-plots",
       "mine exists and was not made by nfdrive compare"},
      {"CompareOutContainsTheConfig", "compare one.yaml --out . --no-plots", "contains the input config one.yaml"},
      // Checking data of the identification kind.
      {"RunValidationWithoutAnfis", "run validation_unused.yaml --out r --no-figures",
       "key 'data.validation' = 'v.csv': expected a chain with a learner that takes checking data (anfis)"},
      {"RunValidationMissing", "run validation_missing.yaml --out r --no-figures",
       "key 'data.validation' = 'w.csv': no such file"},
      // Model kinds and first-order interchange files.
      {"EvalUnknownModelKind", "eval --model kind.json --data data.csv",
       "kind.json: kind: found \"neural_net\", expected one of the model kinds: grid"},
      {"ExportUnknownModelKind", "export --model kind.json --out k.fll", "kind.json: kind: found \"neural_net\""},
      {"ImportFllLinearWrongCount", "import lin.fll --out w.json",
       "lin.fll:25: term: w0 Linear 1 "},
      {"ImportFllLinearWrongCountExpectation", "import lin.fll --out w.json",
       "Linear with 2 coefficients, expected 3 (one per input variable above, then the constant)"},
      {"ImportFisLinearWrongLength", "import lin.fis --out w.json",
       "MF1 'w0' of the output: linear with 2 parameters, expected 3 (one per input, then the constant)"},
      {"ReproduceNegativeJobs", "reproduce --out p --only fig08 --jobs -4 --seeds 1 --no-figures", "--jobs -4: expected an integer >= 1"},
      // The C export's options.
      {"ExportCPrefixNotAnIdentifier", "export --model m.json --format c --out c --prefix 9x",
       "prefix = 9x, expected a C identifier"},
      {"ExportCUnknownType", "export --model m.json --format c --out c --c-type long",
       "--c-type: found 'long', expected double or float"},
      {"ExportCOptionWithoutFormatC", "export --model m.json --out w.fll --with-update",
       "apply to --format c only"},
  };
  return cases;
}

// Every file under `dir` with its contents.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = Slurp(e.path());
  }
  return files;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsWithStatus2NamingTheProblemAndWritesNothing) {
  const Case& c = GetParam();
  TempDir dir;
  Populate(dir);
  const auto before = Snapshot(dir.path());
  const Outcome o = Nfdrive(dir, c.args);
  EXPECT_EQ(o.status, 2) << c.args << "\n" << o.err;
  EXPECT_THAT(o.err, HasSubstr("nfdrive: error: ")) << c.args;
  EXPECT_THAT(o.err, HasSubstr(c.error)) << c.args;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "one line expected:\n" << o.err;
  EXPECT_EQ(Snapshot(dir.path()), before) << c.args << ": an input changed or an output was written";
}

INSTANTIATE_TEST_SUITE_P(ReliabilityIssue, BadInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// data.validation reaches anfis: with the test table as checking data (Jang's protocol) the model kept
// is the epoch of the least test error, so its test error is at most that of the model of the least
// training error (one of the same epochs); the run names its checking table.
TEST(RunValidation, TheCheckingDataReachAnfis) {
  TempDir dir;
  Populate(dir);
  std::vector<double> test_rmse;
  for (const char* config : {"checked.yaml", "unchecked.yaml"}) {
    const std::string out = std::string("r_") + config;
    const Outcome o = Nfdrive(dir, "run " + std::string(config) + " --out " + out + " --no-figures --quiet");
    ASSERT_EQ(o.status, 0) << o.err;
    const nlohmann::json metrics = nlohmann::json::parse(Slurp(dir.path() / out / "metrics.json"));
    test_rmse.push_back(metrics.at("test").at("rmse").get<double>());
    const nlohmann::json model = nlohmann::json::parse(Slurp(dir.path() / out / "model.json"));
    EXPECT_EQ(model.at("metadata").contains("validation"), std::string(config) == "checked.yaml");
    const std::string curve_text = Slurp(dir.path() / out / "learning_curve.csv");
    EXPECT_EQ(curve_text.rfind("stage,iteration,cost,validation_cost\n", 0) == 0,
              std::string(config) == "checked.yaml")
        << curve_text.substr(0, 80);
    if (std::string(config) == "checked.yaml") {
      // The checking cost of the kept epoch is the least of the curve and the test error (same table).
      const CsvTable curve = CsvTable::Parse(curve_text, "learning_curve.csv", /*allow_empty=*/true);
      const Eigen::VectorXd v = curve.Column("validation_cost");
      double least = std::numeric_limits<double>::infinity();
      int epochs = 0;
      for (int i = 0; i < v.size(); ++i) {
        if (!std::isnan(v[i])) least = std::min(least, v[i]), ++epochs;
      }
      EXPECT_EQ(epochs, 20);
      EXPECT_NEAR(std::sqrt(2.0 * least), test_rmse.back(), 1e-9 * test_rmse.back());
    }
  }
  EXPECT_LE(test_rmse[0], test_rmse[1] * (1.0 + 1e-12));
}

TEST(FitWidth, TheWidthOptionReachesTheModel) {
  TempDir dir;
  Populate(dir);
  std::vector<double> widths;
  for (const char* width : {"0.3", "2"}) {
    const Outcome o = Nfdrive(dir, std::string("fit --data data.csv --inputs a,b --output y --mfs 3,3 "
                                               "--learner ls_conclusions --width ") + width + " --out w.json");
    ASSERT_EQ(o.status, 0) << o.err;
    const FuzzySystem model = LoadModel((dir / "w.json").string());
    widths.push_back(model.inputs()[0].sets[0].width);
  }
  // Three sets on the data's range of a: spacing s, width = fraction * s.
  EXPECT_NEAR(widths[1] / widths[0], 2.0 / 0.3, 1e-9);
}

TEST(StaleStaging, AKilledRunsStagingFolderIsRemovedByTheNextRunThere) {
  TempDir dir;
  Populate(dir);
  // A staging folder whose owner is a process that has ended.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  dir.Write("r.partial-AbC123/.nfdrive-staging-owner", std::to_string(child) + " " + host + "\n");
  dir.Write("r.partial-AbC123/metrics.json", "{}");
  // And one of a running process (this test), which must stay.
  dir.Write("r.partial-XyZ789/.nfdrive-staging-owner", std::to_string(getpid()) + " " + host + "\n");
  const Outcome o = Nfdrive(dir, "run fig08.yaml --out r --no-figures --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("removed r.partial-AbC123, left by an interrupted run"));
  EXPECT_FALSE(fs::exists(dir / "r.partial-AbC123"));
  EXPECT_TRUE(fs::exists(dir / "r.partial-XyZ789"));
  EXPECT_TRUE(fs::exists(dir / "r" / "manifest.json"));
  EXPECT_FALSE(fs::exists(dir / "r" / ".nfdrive-staging-owner"));
}

}  // namespace
}  // namespace nf
