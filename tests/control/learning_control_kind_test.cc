// The learning_control kind (experiments/src/kinds/learning_control_kinds.cc) chooses its analyses by the
// reference: plateau metrics (offsets, overshoot, stick-slip) for piecewise-constant references, per-period
// tracking for periodic ones, "not applicable" with the reason otherwise; the PI baseline runs through the
// same harness and metrics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/io/model_io.h"
#include "nf/core/partition.h"
#include "nf/experiments/run.h"

namespace nf {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

class LearningControlKindTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nf_lc_kind_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A small inverse model: the dead-zone edges as a function of the position error (y_ref - y).
    FuzzySystem model({Partition::Uniform("y_ref", 0.0, 0.2, 3),
                       Partition::Uniform("y", 0.0, 0.2, 3),
                       Partition::Uniform("v", -0.25, 0.25, 3)},
                      "omega");
    model.EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) {
      for (int l = 0; l < model.num_rules(); ++l) w[l] = (l % 2 == 0 ? 800.0 : -600.0);
    });
    SaveModel(model, (dir_ / "model.json").string(), json::object());
  }
  void TearDown() override { fs::remove_all(dir_); }

  json Run(const std::string& yaml) {
    const std::string path = (dir_ / "cfg.yaml").string();
    std::ofstream(path) << yaml;
    RunOptions o;
    o.out_dir = dir_ / "out";
    o.quiet = true;
    o.render_figures = false;
    fs::remove_all(o.out_dir);
    return RunExperiment(path, o).metrics;
  }
  std::string ErrorOf(const std::string& yaml) {
    try {
      Run(yaml);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

constexpr char kHead[] =
    "kind: learning_control\n"
    "duration: 6.0\n"
    "plant: {model: electro_hydraulic, initial_position: 0.05}\n"
    "model: {file: model.json}\n";

TEST_F(LearningControlKindTest, SineReferenceGetsPeriodMetricsNotPlateauMetrics) {
  const json m = Run(std::string(kHead) +
                     "reference: {type: sine, offset: 0.1, amplitude: 0.05, frequency: 0.5}\n"
                     "controller: {mode: learning, learners: [{name: gd, options: {alpha: 0.02}}]}\n");
  EXPECT_THAT(m.at("plateau_analysis").get<std::string>(), HasSubstr("not applicable"));
  EXPECT_THAT(m.at("plateau_analysis").get<std::string>(), HasSubstr("sine"));
  EXPECT_EQ(m.at("periodic_analysis"), "applies");
  EXPECT_FALSE(m.contains("max_overshoot_percent"));
  EXPECT_FALSE(m.contains("offset_removed_time_s"));
  ASSERT_TRUE(m.contains("rms_error_per_reference_period_m"));
  EXPECT_EQ(m.at("rms_error_per_reference_period_m").size(), 3u);  // 6 s at 2 s per period
  EXPECT_EQ(m.at("p_only_rms_error_per_reference_period_m").size(), 3u);
  EXPECT_GT(m.at("rms_error_over_p_only").get<double>(), 0.0);
}

TEST_F(LearningControlKindTest, MultiSineHasNeitherAnalysisAndSaysWhy) {
  const json m =
      Run(std::string(kHead) +
          "reference: {type: multi_sine, offset: 0.1, components: 3, amplitude_range: [0.01, 0.02]}\n"
          "controller: {mode: model}\n");
  EXPECT_THAT(m.at("plateau_analysis").get<std::string>(), HasSubstr("not applicable"));
  EXPECT_THAT(m.at("periodic_analysis").get<std::string>(), HasSubstr("no period"));
  EXPECT_FALSE(m.contains("rms_error_per_reference_period_m"));
  EXPECT_GT(m.at("rms_error_m").get<double>(), 0.0);
}

TEST_F(LearningControlKindTest, PiBaselineRunsThroughThePlateauAnalysis) {
  const json m = Run(std::string(kHead) +
                     "reference: {type: square, offset: 0.1, amplitude: 0.05, frequency: 0.25}\n"
                     "controller: {mode: pi, integral_time_s: 0.5}\n");
  EXPECT_EQ(m.at("controller"), "pi");
  EXPECT_EQ(m.at("plateau_analysis"), "applies");
  EXPECT_TRUE(m.contains("max_overshoot_percent"));
  EXPECT_TRUE(m.contains("stick_slip_events"));
  EXPECT_TRUE(m.contains("tail_offset_removed_time_s"));
  EXPECT_TRUE(m.contains("overshoot_trend_percent_per_step"));
  EXPECT_TRUE(m.at("p_only_stick_slip_events").is_number_integer());
  // PI removes the P-only offset on the plateau ends.
  EXPECT_LT(m.at("last_upper_error_over_p_only").get<double>(), 0.5);
}

TEST_F(LearningControlKindTest, KeysThatDoNotFitAreErrors) {
  EXPECT_THAT(
      ErrorOf(std::string(kHead) + "reference: {type: sine, offset: 0.1, amplitude: 0.05, frequency: 0.5}\n"
                                   "controller: {mode: model}\n"
                                   "p_only_reference: {upper_error_m: 0.01, lower_error_m: 0.01}\n"),
      HasSubstr("piecewise-constant"));
  EXPECT_THAT(
      ErrorOf("kind: learning_control\nduration: 2.0\nmodel: {file: model.json, identify_on: nominal}\n"
              "reference: {type: square, offset: 0.1, amplitude: 0.05, frequency: 0.25}\n"),
      HasSubstr("identify_on"));
  EXPECT_THAT(ErrorOf(std::string(kHead) +
                      "reference: {type: square, offset: 0.1, amplitude: 0.05, frequency: 0.25}\n"
                      "controller: {mode: model, integral_time_s: 0.5}\n"),
              HasSubstr("integral_time_s"));
}

// model.identify_on on the shipped settling config (its nested Fig. 15 -> Fig. 13 runs take seconds): a
// plant override reaches the nested acquisition with this_plant and does not with nominal, and the
// choice is recorded.
TEST_F(LearningControlKindTest, IdentifyOnChoosesThePlantOfTheNestedIdentification) {
  const char* source = std::getenv("NFDRIVE_SOURCE_DIR");
  ASSERT_NE(source, nullptr);
  const fs::path configs = fs::path(source) / "experiments" / "configs";
  const fs::path config = configs / "control" / "fig21_settling.yaml";
  // The nested chain of fig21_settling (fig15 -> fig13) shortened: 1.5 s + 1 s of acquisition and the
  // cluster initialisation alone, so that the test checks which plant the chain sees without the full
  // tuning.
  std::ifstream fig13_in(configs / "paper" / "fig13_training_data.yaml");
  std::string fig13((std::istreambuf_iterator<char>(fig13_in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : {std::pair{"duration: 60.0 ", "duration: 1.5 "}, std::pair{"duration: 30.0 ", "duration: 1.0 "}}) {
    const std::size_t at = fig13.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    fig13.replace(at, std::string(from).size(), to);
  }
  std::ofstream(dir_ / "tiny13.yaml") << fig13;
  std::ofstream(dir_ / "tiny15.yaml") << "kind: identification\nseed: 1\n"
                                         "data: {from: tiny13.yaml, train: train.csv, test: test.csv}\n"
                                         "inputs: [y_ref, y, v]\noutput: omega\n"
                                         "model: {sets: [7, 11, 7]}\nlearners: [{name: cluster}]\n";
  for (const std::string where : {"nominal", "this_plant"}) {
    RunOptions o;
    o.out_dir = dir_ / ("out_" + where);
    o.quiet = true;
    o.render_figures = false;
    o.sets = {
        "duration=2.0", "claims=[]", "model.from=" + (dir_ / "tiny15.yaml").string(), "model.identify_on=" + where, "plant.leakage_coefficient=2.86e-11"};
    const RunResult r = RunExperiment(config.string(), o);
    EXPECT_EQ(r.metrics.at("model_identified_on"), where);
    std::ifstream in(o.out_dir / "model_source" / "data_source" / "resolved_config.yaml");
    ASSERT_TRUE(in.good());
    const std::string nested((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const bool overridden = nested.find("2.86e-11") != std::string::npos;
    EXPECT_EQ(overridden, where == "this_plant") << where;
    // This run's own plant takes the override either way.
    std::ifstream own(o.out_dir / "resolved_config.yaml");
    const std::string mine((std::istreambuf_iterator<char>(own)), std::istreambuf_iterator<char>());
    EXPECT_NE(mine.find("2.86e-11"), std::string::npos) << where;
  }
}

}  // namespace
}  // namespace nf
