#include "nf/control/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "nf/control/analysis.h"
#include "nf/control/open_loop_controller.h"
#include "nf/core/check.h"
#include "nf/core/csv_table.h"

namespace nf {
namespace {
using ::testing::HasSubstr;

ClosedLoopConfig ReadConfig(const std::string& yaml, std::uint64_t seed = 0) {
  YamlReader reader(YAML::Load(yaml), "loop.yaml");
  ClosedLoopConfig c = ReadClosedLoopConfig(&reader, seed);
  reader.Finish();
  return c;
}

// Expects InputError whose message contains every fragment.
void ExpectConfigError(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    ReadConfig(yaml);
    ADD_FAILURE() << "expected an InputError for:\n" << yaml;
  } catch (const InputError& e) {
    for (const std::string& f : fragments) EXPECT_THAT(e.what(), HasSubstr(f)) << yaml;
  }
}

ClosedLoopConfig SineConfig(double amplitude, double frequency, double duration) {
  ClosedLoopConfig c;
  c.reference.type = "sine";
  c.reference.offset = 0.1;
  c.reference.amplitude = amplitude;
  c.reference.frequency = frequency;
  c.duration = duration;
  return c;
}

TEST(ClosedLoopTest, TraceHasExactlyTheContractColumns) {
  ClosedLoopConfig c = SineConfig(0.05, 0.5, 0.5);
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace trace = RunClosedLoop(c, &p, 1);
  EXPECT_EQ(trace.size(), 500);
  EXPECT_THAT(trace.ToTable().columns(), ::testing::ElementsAre("t", "y_ref", "y", "v", "omega_ref", "omega",
                                                                "omega_p", "omega_comp", "p_load"));
  EXPECT_THAT(trace.SensorTable().columns(), ::testing::ElementsAre("t", "y_ref", "omega", "v", "y"));
  EXPECT_DOUBLE_EQ(trace.t[1] - trace.t[0], 1e-3);
  for (int i = 0; i < trace.size(); ++i) {
    ASSERT_DOUBLE_EQ(trace.omega_ref[i], trace.omega_p[i] + trace.omega_comp[i]);
    ASSERT_LE(std::abs(trace.omega_ref[i]), 3000.0);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "nf_trace_test.csv").string();
  trace.WriteCsv(path);
  const Trace back = Trace::FromTable(CsvTable::Read(path));
  ASSERT_EQ(back.size(), trace.size());
  EXPECT_EQ(back.y[123], trace.y[123]);
}

TEST(ClosedLoopTest, ProportionalLoopTracksASineWithAsymmetricError) {
  const ClosedLoopConfig c = SineConfig(0.08, 0.25, 12.0);
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace trace = RunClosedLoop(c, &p, 3);
  const TrackingErrors e = AnalyzeTracking(trace, 0.2, 4.0);
  // Coarse tracking: errors of some 5-20 % of the stroke (Fig. 10b), bounded.
  EXPECT_GT(e.max_abs_percent, 5.0);
  EXPECT_LT(e.max_abs_percent, 25.0);
  // The larger positive dead zone delays the extending motion more (section 5.1).
  EXPECT_GT(e.max_positive_percent, 1.05 * e.max_negative_percent);
  EXPECT_GT(e.rising_rms_percent, 1.05 * e.falling_rms_percent);
  // The piston follows: position stays inside the stroke and moves over most of the reference's span.
  const auto [lo, hi] = std::minmax_element(trace.y.begin() + 4000, trace.y.end());
  EXPECT_GT(*hi - *lo, 0.10);
}

TEST(ClosedLoopTest, PumpTurnsWhilePistonStandsStillInsideTheDeadZone) {
  const ClosedLoopConfig c = SineConfig(0.08, 0.25, 12.0);
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace trace = RunClosedLoop(c, &p, 3);
  const std::vector<StillInterval> still = FindStillIntervals(trace, 50.0, 1e-4, 0.01, 4.0);
  ASSERT_GE(still.size(), 4u);  // at least at each reversal of two periods
  for (const StillInterval& s : still) {
    // Inside the dead zone measured on the sweep (about -710 .. +911 rpm), with a margin for the pressure
    // build-up while the speed is still rising.
    EXPECT_GT(s.omega_min, -760.0);
    EXPECT_LT(s.omega_max, 960.0);
  }
}

TEST(ClosedLoopTest, ClosedLoopBandwidthIsNearOneHertz) {
  // Amplitude ratio relative to the low-frequency ratio (the dead zone lowers the gain at every
  // frequency); the -3 dB point is the bandwidth.
  auto ratio = [](double f) {
    ClosedLoopConfig c = SineConfig(0.05, f, 2.0 / f + 3.0);
    c.sensors.position_noise_std = 0.0;
    ProportionalController p{ProportionalControllerConfig{}};
    const Trace t = RunClosedLoop(c, &p, 1);
    return AmplitudeRatio(t.t, t.y_ref, t.y, f, 3.0);
  };
  const double low = ratio(0.1);
  EXPECT_GT(low, 0.7);
  EXPECT_GT(ratio(0.5) / low, std::sqrt(0.5));
  EXPECT_LT(ratio(2.0) / low, std::sqrt(0.5));
}

TEST(ClosedLoopTest, OpenLoopSineDriftsToOneEndOfTheStroke) {
  ClosedLoopConfig c;
  c.duration = 16.0;
  ReferenceConfig profile;
  profile.type = "sine";
  profile.offset = 0.0;
  profile.amplitude = 2000.0;
  profile.frequency = 0.5;
  OpenLoopController controller(Reference(profile, 0));
  const Trace trace = RunClosedLoop(c, &controller, 1);
  // Net displacement per 2 s period, measured over the first two periods.
  const double drift = (trace.y[4000] - trace.y[0]) / 2.0;
  EXPECT_LT(drift, -5e-3);  // retraction wins: smaller negative dead zone, larger rod-side slope
  EXPECT_LT(trace.y.back(), 1e-3);  // ends at the lower end stop
  // The piston does move both ways within a period.
  const auto [lo, hi] = std::minmax_element(trace.y.begin(), trace.y.begin() + 2000);
  EXPECT_GT(*hi - trace.y[0], 5e-3);
  EXPECT_LT(*lo - trace.y[0], -5e-3);
}

TEST(ClosedLoopTest, SimplePlantLoopRuns) {
  ClosedLoopConfig c = SineConfig(0.08, 0.25, 8.0);
  c.plant.model = "simple";
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace trace = RunClosedLoop(c, &p, 3);
  const TrackingErrors e = AnalyzeTracking(trace, 0.2, 4.0);
  EXPECT_LT(e.max_abs_percent, 25.0);
  EXPECT_GT(e.max_positive_percent, e.max_negative_percent);
}

TEST(ClosedLoopTest, SameSeedSameTraceOtherSeedOtherNoise) {
  const ClosedLoopConfig c = SineConfig(0.05, 0.5, 1.0);
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace a = RunClosedLoop(c, &p, 5), b = RunClosedLoop(c, &p, 5), other = RunClosedLoop(c, &p, 6);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.y_sensor, b.y_sensor);
  EXPECT_NE(a.y_sensor, other.y_sensor);
}

TEST(ClosedLoopTest, ReadsAFullConfig) {
  const ClosedLoopConfig c = ReadConfig(R"(
duration: 3.0
sampling_period: 0.002
plant:
  model: electro_hydraulic
  load_mass: 10.0
  integration_step: 0.0001
sensors:
  velocity_mode: measured
  velocity_noise_std: 0.002
reference: {type: sine, offset: 0.1, amplitude: 0.05, frequency: 0.5}
)");
  EXPECT_DOUBLE_EQ(c.duration, 3.0);
  EXPECT_DOUBLE_EQ(c.sampling_period, 0.002);
  EXPECT_DOUBLE_EQ(c.plant.electro_hydraulic.load_mass, 10.0);
  EXPECT_EQ(c.sensors.velocity_mode, "measured");
  EXPECT_EQ(c.reference.type, "sine");
  ProportionalController p{ProportionalControllerConfig{}};
  EXPECT_EQ(RunClosedLoop(c, &p, 0).size(), 1500);
  const ClosedLoopConfig simple = ReadConfig("plant: {model: simple, gain_positive: 1.0e-4}\n");
  EXPECT_EQ(simple.plant.model, "simple");
  EXPECT_DOUBLE_EQ(simple.plant.simple.gain_positive, 1.0e-4);
}

TEST(ClosedLoopTest, ControllerConfigs) {
  YamlReader p(YAML::Load("{type: proportional, gain: 5.0e4}"), "c.yaml");
  const ControllerConfig pc = ReadControllerConfig(&p);
  p.Finish();
  EXPECT_DOUBLE_EQ(pc.proportional.gain, 5.0e4);
  YamlReader o(YAML::Load("{type: open_loop, profile: {type: sine, offset: 0, amplitude: 5000, frequency: 1}}"),
               "c.yaml");
  const ControllerConfig oc = ReadControllerConfig(&o);
  o.Finish();
  auto controller = MakeController(oc, 0);
  ControllerInput in;
  in.t = 0.25;
  EXPECT_DOUBLE_EQ(controller->Step(in).omega_ref, 3000.0);  // saturated
  YamlReader bad(YAML::Load("{type: proportional, gain: -1}"), "c.yaml");
  EXPECT_THROW(ReadControllerConfig(&bad), InputError);
  YamlReader missing(YAML::Load("{type: open_loop}"), "c.yaml");
  EXPECT_THROW(ReadControllerConfig(&missing), InputError);
}

TEST(ClosedLoopTest, ConfigErrorsNameFileLineKeyValueAndExpectation) {
  // Unknown key (caught by Finish()).
  ExpectConfigError("duration: 2\nplant:\n  model: electro_hydraulic\n  pistn_mass: 3\n",
                    {"loop.yaml", "pistn_mass"});
  // Negative mass.
  ExpectConfigError("plant:\n  piston_mass: -3\n", {"loop.yaml:2", "plant.piston_mass", "-3", "> 0"});
  // Negative area (diameter).
  ExpectConfigError("plant:\n  bore_diameter: -0.02\n", {"loop.yaml:2", "plant.bore_diameter", "-0.02"});
  // Stroke <= 0, both plants.
  ExpectConfigError("plant:\n  stroke: 0\n", {"loop.yaml:2", "plant.stroke", "0", "> 0"});
  ExpectConfigError("plant:\n  model: simple\n  stroke: -1\n", {"loop.yaml:3", "plant.stroke", "-1"});
  // Period not a multiple of the step.
  ExpectConfigError("sampling_period: 0.00105\n", {"loop.yaml:1", "sampling_period", "0.00105", "multiple"});
  // Reference leaving the stroke.
  ExpectConfigError("reference:\n  type: sine\n  offset: 0.1\n  amplitude: 0.12\n",
                    {"loop.yaml:4", "reference.amplitude", "0.12", "stroke"});
  ExpectConfigError("reference: {type: constant, value: 0.3}\n", {"reference.value", "0.3", "stroke"});
  ExpectConfigError("reference: {type: steps, times: [0, 1], values: [0.1, -0.01]}\n",
                    {"reference.values", "stroke"});
  // Bad choice.
  ExpectConfigError("plant: {model: tank}\n", {"plant.model", "tank"});
  ExpectConfigError("duration: -1\n", {"duration", "-1"});
}

TEST(ClosedLoopTest, RunnerRejectsAPeriodThatIsNotAMultipleOfTheStep) {
  ClosedLoopConfig c = SineConfig(0.05, 0.5, 1.0);
  c.sampling_period = 2.5e-4 * 1.5;
  ProportionalController p{ProportionalControllerConfig{}};
  EXPECT_THROW(RunClosedLoop(c, &p, 0), InputError);
}

}  // namespace
}  // namespace nf
