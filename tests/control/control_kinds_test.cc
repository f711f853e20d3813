// The control experiment kinds (experiments/src/kinds/control_kinds.cc) through the run harness: bad
// control keys are InputErrors of the documented shape ("file:line:col: key 'k' = 'v': expected ...",
// which the CLI prints as "nfdrive: error: ..." with exit status 2) and leave no run folder behind;
// a good config writes the documented files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "nf/core/check.h"
#include "nf/experiments/run.h"

namespace nf {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

class ControlKindsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("nf_control_kinds_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& text) {
    const std::string path = (dir_ / "cfg.yaml").string();
    std::ofstream(path) << text;
    return path;
  }
  RunOptions Options() const {
    RunOptions o;
    o.out_dir = dir_ / "out";
    o.quiet = true;
    o.render_figures = false;
    return o;
  }
  // Runs the config and returns the InputError's message ("(no error)" if it ran).
  std::string ErrorOf(const std::string& yaml) {
    const std::string path = Write(yaml);
    try {
      RunExperiment(path, Options());
    } catch (const InputError& e) {
      EXPECT_FALSE(fs::exists(dir_ / "out")) << "a failed run left its folder";
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

constexpr char kLoop[] =
    "kind: closed_loop\n"
    "duration: 5.0\n"
    "reference: {type: sine, offset: 0.1, amplitude: 0.05, frequency: 0.5}\n"
    "controller: {type: proportional, gain: 7.0e4}\n"
    "analysis: {t_start: 1.0, sweep_duration: 20.0}\n";

TEST_F(ControlKindsTest, BadControlKeysAreLocatedErrorsAndLeaveNothing) {
  const std::string file = (dir_ / "cfg.yaml").string();
  auto starts = [&](const std::string& rest) { return MatchesRegex(".*cfg\\.yaml:" + rest); };
  EXPECT_THAT(ErrorOf(std::string(kLoop) + "sampling_period: 0.00025\n"),
              starts("6:18: key 'sampling_period' = '0\\.00025': expected a positive multiple of the plant's "
                     "integration step 0\\.0001 s"));
  std::string negative = kLoop;
  negative.replace(negative.find("duration: 5.0"), 13, "duration: -5");
  EXPECT_THAT(ErrorOf(negative), starts("2:11: key 'duration' = '-5': expected > 0.*"));
  std::string unknown_type = kLoop;
  unknown_type.replace(unknown_type.find("type: sine"), 10, "type: sinus");
  EXPECT_THAT(ErrorOf(unknown_type), starts("3:19: key 'reference\\.type' = 'sinus': expected one of: .*"));
  EXPECT_THAT(ErrorOf(std::string(kLoop) + "plant: {piston_mass: -3}\n"),
              starts("6:22: key 'plant\\.piston_mass' = '-3': expected > 0.*"));
  EXPECT_THAT(ErrorOf(std::string(kLoop) + "plant: {model: simple, stroke: 0}\n"),
              starts("6:32: key 'plant\\.stroke' = '0': expected > 0.*"));
  EXPECT_THAT(ErrorOf(std::string(kLoop) + "plant: {pistonmass: 3}\n"), HasSubstr("pistonmass"));
  EXPECT_THAT(
      ErrorOf(std::string(kLoop) + "bandwidth: {frequencies: [0.1, 1.0], amplitude: 0.12}\n"),
      starts("6:[0-9]+: key 'bandwidth\\.amplitude' = '0\\.12': expected offset ± amplitude inside the "
             "stroke.*"));
  // Found only by running: a sine too small to get the piston out of the dead zone.
  EXPECT_THAT(ErrorOf(std::string(kLoop) + "bandwidth: {frequencies: [0.1, 1.0], amplitude: 0.01}\n"),
              starts("6:[0-9]+: key 'bandwidth\\.amplitude' = '0\\.01': expected an amplitude the loop can "
                     "follow: .*hardly leaves the dead zone.*"));
  EXPECT_THAT(ErrorOf("kind: pump_sweep\nduration: 32\nanalysis: {still_speed: -1}\n"),
              starts("3:25: key 'analysis\\.still_speed' = '-1': expected > 0 m/s"));
  EXPECT_THAT(ErrorOf("kind: open_loop\nduration: 4\nprofile: {type: sine, offset: 0, amplitude: 2000, "
                      "frequency: -0.5}\n"),
              starts("3:[0-9]+: key 'profile\\.frequency' = '-0\\.5': expected > 0.*"));
  EXPECT_THAT(
      ErrorOf("kind: acquisition\nsampling_period: 0.00015\ntrain: {duration: 1, reference: {type: "
              "constant, value: 0.1}}\ntest: {duration: 1, reference: {type: constant, value: 0.1}}\n"),
      starts("2:18: key 'sampling_period' = '0\\.00015': expected a positive multiple.*"));
  EXPECT_THAT(
      ErrorOf("kind: acquisition\ntrain: {duration: 1, reference: {type: constant, value: 0.25}}\n"
              "test: {duration: 1, reference: {type: constant, value: 0.1}}\n"),
      starts("2:[0-9]+: key 'train\\.reference\\.value' = '0\\.25': expected the reference to stay inside "
             "the stroke.*"));
}

TEST_F(ControlKindsTest, ClosedLoopRunWritesTraceMetricsAndFrequencyResponse) {
  const std::string path =
      Write(std::string(kLoop) + "bandwidth: {frequencies: [0.2, 1.0, 2.0], periods: 1}\n");
  RunExperiment(path, Options());
  std::ifstream trace(dir_ / "out" / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header, "t,y_ref,y,v,omega_ref,omega,omega_p,omega_comp,p_load");
  std::ifstream metrics_file(dir_ / "out" / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(metrics_file);
  ASSERT_TRUE(m.contains("bandwidth_hz"));
  EXPECT_GT(m["bandwidth_hz"].get<double>(), 0.5);
  EXPECT_LT(m["bandwidth_hz"].get<double>(), 2.0);
  EXPECT_EQ(m["frequency_response"].size(), 3u);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "frequency_response.csv"));
  EXPECT_GT(m["still_intervals_count"].get<int>(), 0);
}

TEST_F(ControlKindsTest, ClosedLoopMeasuresTheLagPerDirectionAndTheDeadZonePressure) {
  RunExperiment(Write(kLoop), Options());
  std::ifstream metrics_file(dir_ / "out" / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(metrics_file);
  // 4 s analysed at 0.5 Hz: the reference crosses the middle level upwards at 2 and 4 s and downwards at
  // 3 s (and at 1 s, the start of the analysis, which may fall either side of it).
  EXPECT_EQ(m["lag_rising_crossings"].get<int>(), 2);
  EXPECT_GE(m["lag_falling_crossings"].get<int>(), 1);
  EXPECT_LE(m["lag_falling_crossings"].get<int>(), 2);
  EXPECT_GT(m["lag_rising_s"].get<double>(), 0.0);
  EXPECT_GT(m["lag_falling_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(m["lag_rising_over_falling"].get<double>(),
                   m["lag_rising_s"].get<double>() / m["lag_falling_s"].get<double>());
  EXPECT_GT(m["dead_zone_load_pressure_samples"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(m["dead_zone_load_pressure_over_circuit"].get<double>(),
                   m["dead_zone_load_pressure_mean_abs_bar"].get<double>() / 40.0);
  EXPECT_DOUBLE_EQ(m["dead_zone_over_moving_load_pressure"].get<double>(),
                   m["dead_zone_load_pressure_mean_abs_bar"].get<double>() /
                       m["moving_load_pressure_mean_abs_bar"].get<double>());
  fs::remove_all(dir_ / "out");
  EXPECT_THAT(ErrorOf("kind: closed_loop\nduration: 5.0\n"
                      "reference: {type: sine, offset: 0.1, amplitude: 0.05, frequency: 0.5}\n"
                      "controller: {type: proportional, gain: 7.0e4}\n"
                      "analysis: {t_start: 1.0, sweep_duration: 20.0, circuit_pressure_bar: 0}\n"),
              HasSubstr("key 'analysis.circuit_pressure_bar' = '0': expected > 0 bar"));
}

TEST_F(ControlKindsTest, OpenLoopDriftIsComparedWithTheShorterSideOfTheDeadZone) {
  constexpr char kOpen[] =
      "kind: open_loop\nduration: 6.0\nplant: {initial_position: 0.1}\n"
      "profile: {type: sine, offset: 0.0, amplitude: 2000.0, frequency: 0.5}\n";
  RunExperiment(Write(std::string(kOpen) + "analysis: {sweep_duration: 20.0}\n"), Options());
  std::ifstream metrics_file(dir_ / "out" / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(metrics_file);
  const double side =
      m["dead_zone_upper_rpm"].get<double>() < -m["dead_zone_lower_rpm"].get<double>() ? 1.0 : -1.0;
  EXPECT_EQ(m["shorter_dead_zone_side"].get<double>(), side);
  EXPECT_EQ(m["drift_towards_shorter_dead_zone_side"].get<bool>(),
            m["drift_per_period_mm"].get<double>() * side > 0);
  EXPECT_NE(m["drift_per_period_mm"].get<double>(), 0.0);
  // Without analysis.sweep_duration there is no sweep and no such metric; a short sweep is an error.
  fs::remove_all(dir_ / "out");
  RunExperiment(Write(kOpen), Options());
  std::ifstream plain_file(dir_ / "out" / "metrics.json");
  EXPECT_FALSE(nlohmann::json::parse(plain_file).contains("drift_towards_shorter_dead_zone_side"));
  fs::remove_all(dir_ / "out");
  EXPECT_THAT(ErrorOf(std::string(kOpen) + "analysis: {sweep_duration: 10.0}\n"),
              HasSubstr("key 'analysis.sweep_duration' = '10.0': expected >= 20 s"));
}

}  // namespace
}  // namespace nf
