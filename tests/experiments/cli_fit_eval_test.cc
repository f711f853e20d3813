// The `nfdrive fit`, `nfdrive learners` and `nfdrive eval` commands through the binary: what they
// print and write, lagged inputs and free runs, seeded splits, given universes, and bad input ->
// exit status 2, "nfdrive: error: ..." naming what is wrong, and no file written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "experiments/test_util.h"
#include "nf/core/io/csv_table.h"
#include "nf/core/io/model_io.h"
#include "nf/identification/learner_registry.h"

namespace nf {
namespace {

using ::testing::HasSubstr;
using testing::Nfdrive;
using testing::Outcome;
using testing::Slurp;
using testing::TempDir;
namespace fs = std::filesystem;

// A static map y = sin(2a) + b^2 on [-1, 1] x [0, 1], `rows` random rows (columns t, a, b, y).
std::string WriteStatic(const TempDir& dir, const std::string& name, int rows, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ua(-1.0, 1.0), ub(0.0, 1.0);
  std::ostringstream csv;
  csv << "t,a,b,y\n";
  csv.precision(17);
  for (int k = 0; k < rows; ++k) {
    const double a = ua(rng), b = ub(rng);
    csv << 0.01 * k << "," << a << "," << b << "," << std::sin(2.0 * a) + b * b << "\n";
  }
  return dir.Write(name, csv.str());
}

// A first-order time series y(k) = 0.6 y(k-1) + 0.5 tanh(u(k)), u random in [-1, 1].
std::string WriteSeries(const TempDir& dir, const std::string& name, int rows) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uu(-1.0, 1.0);
  std::ostringstream csv;
  csv << "u,y\n";
  csv.precision(17);
  double y = 0.0;
  for (int k = 0; k < rows; ++k) {
    const double u = uu(rng);
    y = 0.6 * y + 0.5 * std::tanh(u);
    csv << u << "," << y << "\n";
  }
  return dir.Write(name, csv.str());
}

const char* kFitStatic = "fit --data train.csv --test test.csv --inputs a,b --output y --mfs 5,4";

TEST(CliFit, PrintsReportsAndMetricsAndEvalReproducesTheTestError) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 400, 1);
  WriteStatic(dir, "test.csv", 200, 2);
  const Outcome fit = Nfdrive(
      dir, std::string(kFitStatic) + " --learner cluster --learner gd --set gd.max_epochs=5 --out m.json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_THAT(fit.out, HasSubstr("cluster: CONVERGENCE"));
  EXPECT_THAT(fit.out, HasSubstr("gd: NO_CONVERGENCE, 5 epochs"));
  EXPECT_THAT(fit.out, HasSubstr("train: 400 samples, RMSE "));
  EXPECT_THAT(fit.out, HasSubstr("test: 200 samples, RMSE "));
  EXPECT_THAT(fit.out, HasSubstr("rules with almost no data"));
  nlohmann::json extra;
  const FuzzySystem model = LoadModel((dir / "m.json").string(), &extra);
  EXPECT_EQ(model.num_rules(), 20);
  EXPECT_EQ(model.input_names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(extra["diagnostics"]["coverage"]["rule_firing_sums"].size(), 20u);
  EXPECT_EQ(extra["diagnostics"]["learners"].size(), 2u);

  const Outcome eval = Nfdrive(dir, "eval --model m.json --data test.csv --out p.csv");
  ASSERT_EQ(eval.status, 0) << eval.err;
  // The same RMSE, printed by both with the same format.
  const auto rmse = [](const std::string& text, const std::string& key) {
    const auto at = text.find(key);
    return at == std::string::npos
               ? std::string()
               : text.substr(at + key.size(), text.find(',', at + key.size()) - at - key.size());
  };
  const std::string fit_rmse = rmse(fit.out.substr(fit.out.find("test: ")), "RMSE ");
  ASSERT_FALSE(fit_rmse.empty()) << fit.out;
  EXPECT_EQ(rmse(eval.out, "RMSE "), fit_rmse) << eval.out;
  EXPECT_THAT(eval.out, HasSubstr("NRMSE"));
  EXPECT_THAT(eval.out, HasSubstr("max error"));
  const CsvTable p = CsvTable::Read((dir / "p.csv").string());
  EXPECT_EQ(p.columns(), (std::vector<std::string>{"a", "b", "prediction"}));
  ASSERT_EQ(p.num_rows(), 200);
  const CsvTable test = CsvTable::Read((dir / "test.csv").string());
  for (int r = 0; r < 200; r += 37) {
    EXPECT_EQ(p.values()(r, 2),
              model.Evaluate(std::vector<double>{test.values()(r, 1), test.values()(r, 2)}));
  }
}

// --threads runs the learners' batch evaluation and least-squares sums on threads; the model is the
// same, bit for bit, for every count (ls_conclusions then gd in batch mode, on more samples than one
// chunk of their sums).
TEST(CliFit, ThreadsGiveTheSameModel) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 3000, 1);
  WriteStatic(dir, "test.csv", 200, 2);
  std::vector<FuzzySystem> models;
  for (const char* threads : {"1", "2", "0"}) {
    const std::string out = std::string("m") + threads + ".json";
    const Outcome fit = Nfdrive(dir, std::string(kFitStatic) +
                                         " --learner ls_conclusions --learner '{name: gd, options: {mode: batch, "
                                         "K: 3}}' --threads " + threads + " --out " + out);
    ASSERT_EQ(fit.status, 0) << fit.err;
    models.push_back(LoadModel((dir / out).string()));
  }
  for (const FuzzySystem& model : models) {
    ASSERT_EQ(model.num_rules(), models[0].num_rules());
    for (int l = 0; l < model.num_rules(); ++l) EXPECT_EQ(model.conclusions()[l], models[0].conclusions()[l]);
  }
}

// --validation keeps the model best on the validation table and writes the learning curve beside the
// model: one row per iteration of each learner that shows its model, with both errors; the model
// written is the best of them there.
TEST(CliFit, ValidationKeepsTheBestModelAndWritesTheLearningCurve) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 300, 1);
  WriteStatic(dir, "test.csv", 200, 2);
  WriteStatic(dir, "validation.csv", 200, 3);
  const Outcome fit = Nfdrive(dir, std::string(kFitStatic) +
                                       " --validation validation.csv --learner cluster --learner anfis "
                                       "--set anfis.max_epochs=12 --set anfis.initial_step=0.3 --out m.json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_THAT(fit.out, HasSubstr("anfis: NO_CONVERGENCE, 12 epochs"));
  EXPECT_THAT(fit.out, HasSubstr("validation: 200 samples, RMSE "));
  EXPECT_THAT(fit.out, HasSubstr("wrote m.learning_curve.csv"));
  const CsvTable curve = CsvTable::Read((dir / "m.learning_curve.csv").string());
  EXPECT_EQ(curve.columns(),
            (std::vector<std::string>{"stage", "iteration", "train_rmse", "validation_rmse"}));
  ASSERT_EQ(curve.num_rows(), 1 + 12);  // cluster's one iteration, anfis' epochs
  double best = curve.values()(0, 3);
  for (int r = 0; r < curve.num_rows(); ++r) best = std::min(best, curve.values()(r, 3));
  EXPECT_EQ(curve.values()(0, 0), 0);
  EXPECT_EQ(curve.values()(12, 0), 1);
  const Outcome eval = Nfdrive(dir, "eval --model m.json --data validation.csv --out p.csv");
  ASSERT_EQ(eval.status, 0) << eval.err;
  const auto at = eval.out.find("RMSE ");
  ASSERT_NE(at, std::string::npos) << eval.out;
  EXPECT_NEAR(std::stod(eval.out.substr(at + 5)), best, 1e-5 * best) << eval.out;
  if (fit.out.find("wrote m.learning_curve.png") != std::string::npos) {
    EXPECT_GT(fs::file_size(dir / "m.learning_curve.png"), 1000u);
  } else {
    EXPECT_THAT(fit.out, HasSubstr("learning-curve figure not drawn"));
  }
}

// --order 1 --shape gbell gives a first-order rule-base grid; without them the model stays the grid
// FuzzySystem (zero order).
TEST(CliFit, OrderAndShapeChooseTheModel) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 300, 1);
  WriteStatic(dir, "test.csv", 200, 2);
  const Outcome first = Nfdrive(dir, std::string(kFitStatic) +
                                         " --order 1 --shape gbell --learner anfis --set anfis.max_epochs=20 "
                                         "--out first.json");
  ASSERT_EQ(first.status, 0) << first.err;
  const Outcome zero = Nfdrive(dir, std::string(kFitStatic) +
                                        " --learner anfis --set anfis.max_epochs=20 --out zero.json");
  ASSERT_EQ(zero.status, 0) << zero.err;
  const nlohmann::json a = nlohmann::json::parse(Slurp(dir / "first.json"));
  const nlohmann::json b = nlohmann::json::parse(Slurp(dir / "zero.json"));
  EXPECT_EQ(a.value("kind", ""), "rule_base") << a.dump().substr(0, 300);
  EXPECT_EQ(a.value("order", -1), 1);
  EXPECT_FALSE(b.contains("kind") && b["kind"] != "grid");
  const auto rmse = [](const std::string& text) {
    const auto at = text.find("test: ");
    return std::stod(text.substr(text.find("RMSE ", at) + 5));
  };
  // Linear consequents fit sin(2a) + b^2 better on the same 5 x 4 grid.
  EXPECT_LT(rmse(first.out), rmse(zero.out)) << first.out << zero.out;
}

TEST(CliFit, LearnersListsEveryRegisteredLearnerOnePerLine) {
  TempDir dir;
  const Outcome o = Nfdrive(dir, "learners");
  ASSERT_EQ(o.status, 0) << o.err;
  std::istringstream lines(o.out);
  std::string line;
  std::size_t i = 0;
  const auto& table = AvailableLearners();
  while (std::getline(lines, line)) {
    ASSERT_LT(i, table.size()) << line;
    EXPECT_EQ(line.rfind(table[i].name + " ", 0), 0u) << line;
    EXPECT_THAT(line, HasSubstr(table[i].description));
    ++i;
  }
  EXPECT_EQ(i, table.size());
}

// `nfdrive learners --describe gd` prints every option of gd with its alias, unit, range and default.
TEST(CliFit, DescribeListsEveryOptionWithUnitRangeDefaultAndAlias) {
  TempDir dir;
  const Outcome o = Nfdrive(dir, "learners --describe gd");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("gd: " + FindLearner("gd")->description));
  EXPECT_THAT(o.out,
              ::testing::MatchesRegex("(.|\n)*option +alias +unit +range +default +description\n(.|\n)*"));
  EXPECT_THAT(o.out,
              ::testing::MatchesRegex("(.|\n)*\nalpha +- +1 +\\(0, inf\\) +0\\.8 +learning rate(.|\n)*"));
  EXPECT_THAT(o.out, ::testing::MatchesRegex("(.|\n)*\nmax_epochs +K +epochs +\\[1, inf\\) +50 +(.|\n)*"));
  EXPECT_THAT(
      o.out,
      ::testing::MatchesRegex("(.|\n)*\nmode +- +- +sequential \\| shuffled \\| batch +sequential +(.|\n)*"));
  const OptionDescriber described = FindLearner("gd")->describe_options();
  for (const auto& d : described.docs()) {
    EXPECT_THAT(o.out, HasSubstr("\n" + d.name + " ")) << d.name;
    EXPECT_THAT(o.out, HasSubstr(d.doc)) << d.name;
  }
  const Outcome bad = Nfdrive(dir, "learners --describe annealing");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("--describe 'annealing': unknown learner; valid learners: " + LearnerNamesList()));
}

// The chapter's K sets gd's max_epochs in nfdrive fit and in nfdrive run, replacing a value already given.
TEST(CliFit, TheChaptersKSetsMaxEpochsOnTheCommandLine) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 200, 1);
  WriteStatic(dir, "test.csv", 100, 2);
  const Outcome fit =
      Nfdrive(dir,
              std::string(kFitStatic) +
                  " --learner cluster --learner gd --set gd.max_epochs=9 --set gd.K=3 --out m.json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_THAT(fit.out, HasSubstr("gd: NO_CONVERGENCE, 3 epochs"));
  // A learner step, as in configs.
  const Outcome step = Nfdrive(
      dir, std::string(kFitStatic) + " --learner cluster --learner '{name: gd, options: {K: 4}}' --out s.json");
  ASSERT_EQ(step.status, 0) << step.err;
  EXPECT_THAT(step.out, HasSubstr("gd: NO_CONVERGENCE, 4 epochs"));
  const Outcome bad_step =
      Nfdrive(dir, std::string(kFitStatic) + " --learner '{name: gd, option: {K: 4}}' --out b.json");
  EXPECT_EQ(bad_step.status, 2);
  EXPECT_THAT(bad_step.err, HasSubstr("key 'option': unknown key; valid keys here: name, options"));
  EXPECT_FALSE(fs::exists(dir / "b.json"));
  const Outcome zero = Nfdrive(dir, std::string(kFitStatic) + " --learner gd --set gd.K=0 --out z.json");
  EXPECT_EQ(zero.status, 2);
  EXPECT_THAT(zero.err, HasSubstr("key 'gd.max_epochs' = '0': expected >= 1 (learner gd)"));
  EXPECT_FALSE(fs::exists(dir / "z.json"));
  dir.Write("ident.yaml",
            "kind: identification\nseed: 1\ndata: {train: train.csv, test: test.csv}\n"
            "inputs: [a, b]\noutput: y\nmodel: {sets: [5, 4]}\n"
            "learners:\n  - {name: cluster}\n  - {name: gd, options: {alpha: 0.8, max_epochs: 5}}\n");
  const Outcome run =
      Nfdrive(dir, "run ident.yaml --out run --no-figures --quiet --set learners.1.options.K=2");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir / "run/metrics.json"));
  EXPECT_EQ(m["stages"][1]["iterations"], 2);
  const std::string resolved = Slurp(dir / "run/resolved_config.yaml");
  EXPECT_THAT(resolved, HasSubstr("max_epochs: 2"));
  EXPECT_THAT(resolved, ::testing::Not(HasSubstr("K:")));
  // In a config, the alias and the name of one option together are an error naming both.
  dir.Write("both.yaml",
            "kind: identification\nseed: 1\ndata: {train: train.csv, test: test.csv}\n"
            "inputs: [a, b]\noutput: y\nmodel: {sets: [5, 4]}\n"
            "learners:\n  - {name: gd, options: {K: 4, max_epochs: 5}}\n");
  const Outcome both = Nfdrive(dir, "run both.yaml --out both --no-figures --quiet");
  EXPECT_EQ(both.status, 2);
  EXPECT_THAT(both.err,
              HasSubstr("both.yaml:8:29: key 'learners[0].options.K' = '4': 'K' is the chapter's name "
                        "of 'max_epochs', which is also given"));
  EXPECT_FALSE(fs::exists(dir / "both"));
}

TEST(CliFit, SplitByFractionIsSeededAndUniversesCanBeGiven) {
  TempDir dir;
  WriteStatic(dir, "all.csv", 300, 3);
  const std::string fit =
      "fit --data all.csv --inputs a,b --output y --mfs 4,3 --learner cluster --train-fraction 0.7";
  ASSERT_EQ(Nfdrive(dir, fit + " --seed 4 --out s4a.json").status, 0);
  ASSERT_EQ(Nfdrive(dir, fit + " --seed 4 --out s4b.json").status, 0);
  const Outcome other = Nfdrive(dir, fit + " --seed 5 --universe a=-2,2 --universe b=0,1.5 --out s5.json");
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_THAT(other.out, HasSubstr("210 training samples, 90 test samples"));
  EXPECT_TRUE(LoadModel((dir / "s4a.json").string()) == LoadModel((dir / "s4b.json").string()));
  const FuzzySystem s5 = LoadModel((dir / "s5.json").string());
  EXPECT_FALSE(LoadModel((dir / "s4a.json").string()).conclusions() == s5.conclusions());
  EXPECT_EQ(s5.input(0).lo, -2.0);
  EXPECT_EQ(s5.input(0).hi, 2.0);
  EXPECT_EQ(s5.input(1).hi, 1.5);
}

TEST(CliFit, LaggedInputsAndFreeRunSimulation) {
  TempDir dir;
  WriteSeries(dir, "series.csv", 600);
  const Outcome fit = Nfdrive(dir,
                              "fit --data series.csv --inputs y@1,u --output y --mfs 7,7 --learner cluster "
                              "--learner ls_conclusions --out ts.json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_THAT(fit.out, HasSubstr("599 training samples"));  // the first row lacks its lag
  const FuzzySystem model = LoadModel((dir / "ts.json").string());
  EXPECT_EQ(model.input_names(), (std::vector<std::string>{"y_lag1", "u"}));

  ASSERT_EQ(Nfdrive(dir, "eval --model ts.json --data series.csv --out one.csv").status, 0);
  const Outcome sim = Nfdrive(dir, "eval --model ts.json --data series.csv --simulate --out free.csv");
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_THAT(sim.out, HasSubstr("free run"));
  const CsvTable one = CsvTable::Read((dir / "one.csv").string()),
                 free = CsvTable::Read((dir / "free.csv").string());
  const CsvTable data = CsvTable::Read((dir / "series.csv").string());
  ASSERT_EQ(free.num_rows(), 599);
  EXPECT_EQ(free.columns(), (std::vector<std::string>{"y_lag1", "u", "prediction"}));
  // One-step: the lag is the measurement. Free run: the first predicted row uses the measured history,
  // every later row the model's own previous prediction.
  for (int r = 0; r < 599; r += 50) {
    EXPECT_EQ(one.values()(r, 0), data.values()(r, 1));
    EXPECT_EQ(one.values()(r, 2),
              model.Evaluate(std::vector<double>{data.values()(r, 1), data.values()(r + 1, 0)}));
  }
  EXPECT_EQ(free.values()(0, 2), one.values()(0, 2));
  for (int r = 1; r < 599; r += 41) {
    EXPECT_EQ(free.values()(r, 2),
              model.Evaluate(std::vector<double>{free.values()(r - 1, 2), data.values()(r + 1, 0)}));
  }
  EXPECT_NE(free.values()(598, 2), one.values()(598, 2));
}

struct BadCase {
  std::string args, message1, message2;
};

TEST(CliFit, BadInputExitsWithStatusTwoNamingTheProblemAndWritesNothing) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 100, 1);
  WriteStatic(dir, "test.csv", 50, 2);
  dir.Write("bad.json", "{\"format\": \"nfdrive-model\"");
  std::string all_names;
  for (const auto& e : AvailableLearners()) all_names += (all_names.empty() ? "" : ", ") + e.name;
  const std::string fit = std::string(kFitStatic);
  const std::vector<BadCase> cases = {
      {fit + " --learner annealing --out m.json", "unknown learner", all_names},
      {fit + " --learner gd --set gd.alpha --out m.json", "--set 'gd.alpha'", "LEARNER.OPTION=VALUE"},
      {fit + " --learner gd --set rls.passes=2 --out m.json", "'rls' is not in the chain", "gd"},
      {fit + " --learner gd --set gd.beta=1 --out m.json", "beta", "alpha"},
      {fit + " --learner gd --set gd.alpha=-1 --out m.json", "alpha", "expected > 0"},
      {"fit --data train.csv --inputs a,c --output y --mfs 5,4 --learner cluster --out m.json",
       "train.csv",
       "no column 'c'"},
      {"fit --data train.csv --inputs a,b --output z --mfs 5,4 --learner cluster --out m.json",
       "train.csv",
       "no column 'z'"},
      {"fit --data nothere.csv --inputs a,b --output y --mfs 5,4 --learner cluster --out m.json",
       "nothere.csv",
       ""},
      {fit.substr(0, fit.size() - 3) + "5 --learner cluster --out m.json",
       "--mfs '5'",
       "one count per input"},
      {fit.substr(0, fit.size() - 3) + "5,x --learner cluster --out m.json", "'x'", "not a number"},
      {fit + " --learner cluster --width 0 --out m.json", "--width", "> 0"},
      {fit + " --learner cluster --universe q=0,1 --out m.json", "'q'", "--inputs"},
      {fit + " --learner cluster --train-fraction 0.5 --out m.json", "--train-fraction", "--test"},
      {"eval --model nothere.json --data test.csv --out p.csv", "nothere.json", ""},
      {"eval --model bad.json --data test.csv --out p.csv", "bad.json", ""},
  };
  for (const auto& c : cases) {
    const Outcome o = Nfdrive(dir, c.args);
    EXPECT_EQ(o.status, 2) << c.args << "\n" << o.out << o.err;
    EXPECT_THAT(o.err, HasSubstr("nfdrive: error: ")) << c.args;
    EXPECT_THAT(o.err, HasSubstr(c.message1)) << c.args;
    EXPECT_THAT(o.err, HasSubstr(c.message2)) << c.args;
    EXPECT_FALSE(fs::exists(dir / "m.json")) << c.args;
    EXPECT_FALSE(fs::exists(dir / "p.csv")) << c.args;
  }
  // A model whose input is missing from the table: eval names the table and the column.
  ASSERT_EQ(Nfdrive(dir, fit + " --learner cluster --out m.json").status, 0);
  dir.Write("other.csv", "a,q\n0.1,0.2\n");
  const Outcome o = Nfdrive(dir, "eval --model m.json --data other.csv --out p.csv");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, HasSubstr("other.csv"));
  EXPECT_THAT(o.err, HasSubstr("'b'"));
  EXPECT_FALSE(fs::exists(dir / "p.csv"));
}

// The identification kind's optional measurements (section 6): test NRMSE after every epoch, errors by
// region (a band of the output, the tenth of the test samples with the least training data), and the
// same chain on a second acquisition.
TEST(IdentificationKind, MeasuresPerEpochByRegionAndOnASecondAcquisition) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 400, 1);
  WriteStatic(dir, "test.csv", 200, 2);
  WriteStatic(dir, "train2.csv", 400, 3);
  WriteStatic(dir, "test2.csv", 200, 4);
  dir.Write("ident.yaml",
            "kind: identification\nseed: 1\ndata: {train: train.csv, test: test.csv}\n"
            "inputs: [a, b]\noutput: y\nmodel: {sets: [5, 4], width_fraction: 0.6}\n"
            "learners:\n  - {name: cluster}\n  - {name: gd, options: {alpha: 0.8, max_epochs: 5}}\n"
            "analysis: {dead_zone_rpm: [0.0, 0.5], few_examples_fraction: 0.1}\n"
            "noise_free_data: {train: train2.csv, test: test2.csv}\n");
  const Outcome o = Nfdrive(dir, "run ident.yaml --out run --no-figures --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir / "run/metrics.json"));
  // One test NRMSE per gd epoch; the last is the final model's.
  const std::vector<double> curve = m["last_stage_test_nrmse_per_iteration"].get<std::vector<double>>();
  ASSERT_EQ(curve.size(), 5u);
  EXPECT_NEAR(curve.back(), m["test"]["nrmse_percent"].get<double>(), 1e-9);
  EXPECT_DOUBLE_EQ(m["last_stage_test_nrmse_last_over_min"].get<double>(),
                   curve.back() / *std::min_element(curve.begin(), curve.end()));
  // The band [0, 0.5] of the measured output, and the 20 least covered of the 200 test samples.
  const CsvTable test = CsvTable::Read((dir / "test.csv").string());
  int in_band = 0;
  for (int r = 0; r < test.num_rows(); ++r)
    in_band += test.values()(r, 3) >= 0.0 && test.values()(r, 3) <= 0.5;
  EXPECT_EQ(m["test_dead_zone_errors"]["inside_samples"], in_band);
  EXPECT_EQ(m["test_dead_zone_errors"]["outside_samples"], 200 - in_band);
  EXPECT_EQ(m["test_few_examples_errors"]["inside_samples"], 20);
  const nlohmann::json& few = m["test_few_examples_errors"];
  EXPECT_DOUBLE_EQ(few["inside_over_outside"].get<double>(),
                   few["inside_rms"].get<double>() / few["outside_rms"].get<double>());
  // The second acquisition: its own test metrics and the ratio to this one's.
  ASSERT_TRUE(m.contains("noise_free"));
  EXPECT_DOUBLE_EQ(
      m["noise_free_over_noisy_test_nrmse"].get<double>(),
      m["noise_free"]["test"]["nrmse_percent"].get<double>() / m["test"]["nrmse_percent"].get<double>());
  // A bad band is an error naming the key.
  dir.Write("bad.yaml",
            "kind: identification\nseed: 1\ndata: {train: train.csv, test: test.csv}\n"
            "inputs: [a, b]\noutput: y\nmodel: {sets: [3, 3]}\nlearners: [{name: cluster}]\n"
            "analysis: {dead_zone_rpm: [1.0, 0.5]}\n");
  const Outcome bad = Nfdrive(dir, "run bad.yaml --out bad --no-figures --quiet");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("key 'analysis.dead_zone_rpm'"));
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// The `identification` experiment kind (figs. 14, 15) on a small problem: its files and metrics.
TEST(IdentificationKind, WritesModelPredictionAndStageMetrics) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 400, 1);
  WriteStatic(dir, "test.csv", 200, 2);
  dir.Write("ident.yaml",
            "kind: identification\nfigure: fig15\nseed: 1\n"
            "data: {train: train.csv, test: test.csv}\n"
            "inputs: [a, b]\noutput: y\noutput_unit: u\n"
            "model: {sets: [5, 4], width_fraction: 0.6}\n"
            "learners:\n  - {name: cluster}\n  - {name: gd, options: {alpha: 0.8, max_epochs: 5}}\n"
            "claims:\n  - {claim: tuned beats initial, quote: 'the words', line: 1, metric: "
            "test_nrmse_last_over_first_stage, max: 1.0}\n");
  const Outcome o = Nfdrive(dir, "run ident.yaml --out run --no-figures --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  nlohmann::json extra;
  const FuzzySystem model = LoadModel((dir / "run/model.json").string(), &extra);
  EXPECT_EQ(model.num_rules(), 20);
  EXPECT_EQ(extra["diagnostics"]["coverage"]["num_rules"], 20);
  const CsvTable p = CsvTable::Read((dir / "run/prediction.csv").string());
  EXPECT_EQ(p.columns(), (std::vector<std::string>{"t", "y", "y_hat"}));
  ASSERT_EQ(p.num_rows(), 200);
  const CsvTable test = CsvTable::Read((dir / "test.csv").string());
  for (int r = 0; r < 200; r += 29) {
    EXPECT_EQ(p.values()(r, 0), test.values()(r, 0));
    EXPECT_EQ(p.values()(r, 1), test.values()(r, 3));
    EXPECT_EQ(p.values()(r, 2),
              model.Evaluate(std::vector<double>{test.values()(r, 1), test.values()(r, 2)}));
  }
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir / "run/metrics.json"));
  ASSERT_EQ(m["stages"].size(), 2u);
  EXPECT_EQ(m["stages"][0]["learner"], "cluster");
  EXPECT_EQ(m["stages"][1]["iterations"], 5);
  EXPECT_LT(m["test"]["rmse_u"].get<double>(), m["stages"][0]["test"]["rmse_u"].get<double>());
  EXPECT_EQ(m["test"]["rmse_u"], m["stages"][1]["test"]["rmse_u"]);
  EXPECT_EQ(m["rules"], 20);
  EXPECT_EQ(m["parameters_tuned"], 20);
  EXPECT_TRUE(m["claims"][0]["holds"].get<bool>());
  // Without a test table the training table is split in row order: the test rows are the last ones.
  dir.Write("split.yaml",
            "kind: identification\nseed: 1\ndata: {train: train.csv, train_fraction: 0.75}\n"
            "inputs: [a, b]\noutput: y\nmodel: {sets: [3, 3]}\nlearners: [{name: cluster}]\n");
  ASSERT_EQ(Nfdrive(dir, "run split.yaml --out split --no-figures --quiet").status, 0);
  const CsvTable q = CsvTable::Read((dir / "split/prediction.csv").string());
  ASSERT_EQ(q.num_rows(), 100);
  EXPECT_EQ(q.values()(0, 0), CsvTable::Read((dir / "train.csv").string()).values()(300, 0));
}

TEST(IdentificationKind, BadConfigsExitWithStatusTwo) {
  TempDir dir;
  WriteStatic(dir, "train.csv", 100, 1);
  const std::string head =
      "kind: identification\nseed: 1\ndata: {train: train.csv}\ninputs: [a, b]\noutput: y\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "model: {sets: [5]}\nlearners: [{name: cluster}]\n", "one set count per input"},
      {head + "model: {sets: [5, 4]}\nlearners: [{name: annealing}]\n", "expected one of the learners: " + LearnerNamesList()},
      {head + "model: {sets: [5, 4]}\nlearners: []\n", "at least one learner"},
      {head + "model: {sets: [5, 4]}\nlearners: [{name: gd, options: {alpha: -1}}]\n",
       "bad.yaml:7:40: key 'learners[0].options.alpha' = '-1': expected > 0 (learner gd)"},
      {head + "model: {sets: [5, 4], typo: 1}\nlearners: [{name: cluster}]\n", "typo"},
      {"kind: identification\nseed: 1\ndata: {train: missing.csv}\ninputs: [a, b]\noutput: y\n"
       "model: {sets: [5, 4]}\nlearners: [{name: cluster}]\n",
       "missing.csv"},
  };
  for (const auto& [config, message] : cases) {
    dir.Write("bad.yaml", config);
    const Outcome o = Nfdrive(dir, "run bad.yaml --out run --no-figures --quiet");
    EXPECT_EQ(o.status, 2) << config << o.err;
    EXPECT_THAT(o.err, HasSubstr(message)) << config;
    EXPECT_FALSE(fs::exists(dir / "run")) << config;
  }
}

}  // namespace
}  // namespace nf
