#include "nf/control/closed_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "nf/control/analysis.h"
#include "nf/control/open_loop_controller.h"
#include "nf/core/check.h"
#include "nf/core/io/csv_table.h"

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
  EXPECT_THAT(trace.ToTable().columns(),
              ::testing::ElementsAre(
                  "t", "y_ref", "y", "v", "omega_ref", "omega", "omega_p", "omega_comp", "p_load"));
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
  EXPECT_LT(drift, -5e-3);          // retraction wins: smaller negative dead zone, larger rod-side slope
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

TEST(ClosedLoopTest, RunningIntoAReusedTraceGivesTheSameTrace) {
  const ClosedLoopConfig c = SineConfig(0.05, 0.5, 1.0);
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace fresh = RunClosedLoop(c, &p, 5);
  Trace reused = RunClosedLoop(SineConfig(0.02, 1.0, 2.0), &p, 9);  // longer, other values
  ClosedLoopOptions options;
  options.seed = 5;
  RunClosedLoopInto(c, &p, options, &reused);
  ASSERT_EQ(reused.size(), fresh.size());
  EXPECT_EQ(reused.y, fresh.y);
  EXPECT_EQ(reused.omega_ref, fresh.omega_ref);
  EXPECT_EQ(reused.y_sensor, fresh.y_sensor);
  EXPECT_EQ(reused.omega_sensor.size(), fresh.omega_sensor.size());
}

// A controller the harness cannot see through: it forwards to a ProportionalController, so the loop takes
// the generic path with virtual calls instead of the inlined SimplePlant + ProportionalController one.
class OpaqueProportional : public Controller {
 public:
  std::string name() const override { return "opaque"; }
  void Reset() override { inner_.Reset(); }
  ControllerOutput Step(const ControllerInput& in) override { return inner_.Step(in); }

 private:
  ProportionalController inner_{ProportionalControllerConfig{}};
};

TEST(ClosedLoopTest, InlinedSimpleLoopGivesTheGenericLoopsTraceBitForBit) {
  for (const char* reference : {"sine", "multi_sine"}) {
    ClosedLoopConfig c = SineConfig(0.08, 0.25, 6.0);
    c.plant.model = "simple";
    c.reference.type = reference;
    if (c.reference.type == "multi_sine") {
      c.reference.components = 3;
      c.reference.amplitude_range = {0.01, 0.03};
      c.reference.frequency_range = {0.1, 1.0};
    }
    ProportionalController fast{ProportionalControllerConfig{}};
    OpaqueProportional generic;
    const Trace a = RunClosedLoop(c, &fast, 7), b = RunClosedLoop(c, &generic, 7);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.t, b.t) << reference;
    EXPECT_EQ(a.y_ref, b.y_ref) << reference;
    EXPECT_EQ(a.y, b.y) << reference;
    EXPECT_EQ(a.v, b.v) << reference;
    EXPECT_EQ(a.omega_ref, b.omega_ref) << reference;
    EXPECT_EQ(a.omega, b.omega) << reference;
    EXPECT_EQ(a.y_sensor, b.y_sensor) << reference;
    EXPECT_EQ(a.v_sensor, b.v_sensor) << reference;
    EXPECT_EQ(a.omega_sensor, b.omega_sensor) << reference;
    // The recorded reference is the reference's own value at every sample.
    const Reference r(c.reference, ReferenceSeed(7));
    for (int k = 0; k < a.size(); k += 97) EXPECT_EQ(a.y_ref[k], r.Value(a.t[k])) << reference << " k=" << k;
  }
}

TEST(ClosedLoopTest, TraceMemoryIsRecycledButResizeStillZeroes) {
  const ClosedLoopConfig c = SineConfig(0.05, 0.5, 3.0);
  ProportionalController p{ProportionalControllerConfig{}};
  const double* first_y = nullptr;
  {
    const Trace dropped = RunClosedLoop(c, &p, 5);
    first_y = dropped.y.data();
    ASSERT_GT(dropped.size(), 2000);
  }
  // The next run on this thread records into the buffers the dropped trace gave back.
  const Trace again = RunClosedLoop(c, &p, 5);
  const Trace reference_run = RunClosedLoop(c, &p, 5);
  bool reused = false;
  for (const std::vector<double>* column :
       {&again.t, &again.y_ref, &again.y, &again.v, &again.omega_ref, &again.omega, &again.omega_p,
        &again.omega_comp, &again.p_load, &again.y_sensor, &again.v_sensor, &again.omega_sensor})
    reused = reused || column->data() == first_y;
  EXPECT_TRUE(reused);
  EXPECT_EQ(again.y, reference_run.y);
  // Resize documents zeroed new rows; it must not hand back a recycled buffer's old values.
  { const Trace dropped = RunClosedLoop(c, &p, 6); }
  Trace fresh;
  fresh.Resize(3000);
  for (const std::vector<double>* column : {&fresh.t, &fresh.y, &fresh.p_load, &fresh.omega_sensor}) {
    EXPECT_TRUE(std::all_of(column->begin(), column->end(), [](double v) { return v == 0.0; }));
  }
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
  YamlReader o(
      YAML::Load("{type: open_loop, profile: {type: sine, offset: 0, amplitude: 5000, frequency: 1}}"),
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

// Records what the controller is given, and answers as a P controller.
class SpyController final : public Controller {
 public:
  std::string name() const override { return "spy"; }
  void Reset() override { inputs.clear(); }
  ControllerOutput Step(const ControllerInput& input) override {
    inputs.push_back(input);
    ControllerOutput out;
    out.omega_ref = std::clamp(7.0e4 * (input.y_ref - input.y), -3000.0, 3000.0);
    out.omega_p = out.omega_ref;
    return out;
  }
  std::vector<ControllerInput> inputs;
};

TEST(ClosedLoopTest, ControllerSeesOnlySensorValues) {
  ClosedLoopConfig c = SineConfig(0.08, 0.25, 3.0);
  c.sensors.position_noise_std = 2e-4;  // large enough to tell sensor from truth at every sample
  c.sensors.omega_noise_std = 5.0;
  SpyController spy;
  const Trace trace = RunClosedLoop(c, &spy, 4);
  ASSERT_EQ(static_cast<int>(spy.inputs.size()), trace.size());
  int y_differs = 0, omega_differs = 0;
  for (int i = 0; i < trace.size(); ++i) {
    const ControllerInput& in = spy.inputs[i];
    ASSERT_EQ(in.t, trace.t[i]);
    ASSERT_EQ(in.y_ref, trace.y_ref[i]);
    ASSERT_EQ(in.y, trace.y_sensor[i]);
    ASSERT_EQ(in.v, trace.v_sensor[i]);
    ASSERT_EQ(in.omega, trace.omega_sensor[i]);
    y_differs += in.y != trace.y[i];
    omega_differs += in.omega != trace.omega[i];
  }
  // The trace's y / omega are the true values, which the controller never saw.
  EXPECT_GT(y_differs, 0.99 * trace.size());
  EXPECT_GT(omega_differs, 0.99 * trace.size());
  // Velocity by filtered differentiation of the noisy position: not the true speed either.
  EXPECT_NE(spy.inputs[1500].v, trace.v[1500]);
}

// Halving the integration step (1e-4 -> 5e-5 s) changes a P-controlled closed-loop trajectory with
// dead-zone crossings, stick-slip and speed reversals by less than kClosedLoopStepTolerance in position
// and kSpeedTolerance in speed.
TEST(ClosedLoopTest, HalvingTheIntegrationStepChangesTheClosedLoopTrajectoryLittle) {
  // Measured: 4.6e-8 m and 3.6e-6 m/s (RK4: the coarse run's own error, 16x the fine one's). The
  // tolerances leave a factor ~20-30 and stay far below the 5 µm position sensor resolution.
  constexpr double kClosedLoopStepTolerance = 1e-6;  // [m], 0.0005 % of the 0.2 m stroke
  constexpr double kSpeedTolerance = 1e-4;           // [m/s], 0.05 % of the 0.2 m/s top speed
  ClosedLoopConfig coarse = SineConfig(0.08, 0.5, 6.0);
  coarse.sensors.position_noise_std = 0.0;
  coarse.sensors.omega_noise_std = 0.0;
  ClosedLoopConfig fine = coarse;
  fine.plant.electro_hydraulic.integration_step = coarse.plant.electro_hydraulic.integration_step / 2.0;
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace a = RunClosedLoop(coarse, &p, 1), b = RunClosedLoop(fine, &p, 1);
  ASSERT_EQ(a.size(), b.size());
  double max_dy = 0.0, max_dv = 0.0, travel = 0.0;
  for (int i = 0; i < a.size(); ++i) {
    max_dy = std::max(max_dy, std::abs(a.y[i] - b.y[i]));
    max_dv = std::max(max_dv, std::abs(a.v[i] - b.v[i]));
    if (i > 0) travel += std::abs(b.y[i] - b.y[i - 1]);
  }
  EXPECT_LT(max_dy, kClosedLoopStepTolerance);
  EXPECT_LT(max_dv, kSpeedTolerance);
  EXPECT_GT(travel, 0.5);  // the piston did move: about 6 half-periods of 0.16 m minus the lag
}

TEST(ClosedLoopTest, TraceCsvHeaderIsExactlyTheContract) {
  ClosedLoopConfig c = SineConfig(0.05, 0.5, 0.05);
  ProportionalController p{ProportionalControllerConfig{}};
  const std::string path = (std::filesystem::temp_directory_path() / "nf_trace_header_test.csv").string();
  RunClosedLoop(c, &p, 1).WriteCsv(path);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,y_ref,y,v,omega_ref,omega,omega_p,omega_comp,p_load");
  std::filesystem::remove(path);
}

// Both plants behind the Plant interface: the same contract, the same runner.
class PlantContractTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PlantContractTest, HonoursThePlantInterface) {
  PlantConfig config;
  config.model = GetParam();
  const std::unique_ptr<Plant> plant = MakePlant(config);
  EXPECT_EQ(plant->name(), GetParam());
  Eigen::VectorXd x = plant->InitialState();
  EXPECT_EQ(static_cast<size_t>(x.size()), plant->state_names().size());
  EXPECT_DOUBLE_EQ(plant->stroke(), config.stroke());
  EXPECT_DOUBLE_EQ(plant->integration_step(), config.integration_step());
  EXPECT_DOUBLE_EQ(plant->Outputs(x).y, config.initial_position());
  // Zero input from rest: nothing moves.
  plant->Advance(0.0, 0.1, &x);
  EXPECT_DOUBLE_EQ(plant->Outputs(x).y, config.initial_position());
  // Full speed both ways: the motor follows, the piston moves in the commanded direction, and the speed
  // reference is clamped to ±3000 rpm.
  plant->Advance(5000.0, 0.3, &x);
  EXPECT_NEAR(plant->Outputs(x).omega, 3000.0, 30.0);
  EXPECT_GT(plant->Outputs(x).v, 0.15);
  const double y_up = plant->Outputs(x).y;
  EXPECT_GT(y_up, config.initial_position() + 0.02);
  plant->Advance(-5000.0, 0.4, &x);
  EXPECT_NEAR(plant->Outputs(x).omega, -3000.0, 30.0);
  EXPECT_LT(plant->Outputs(x).v, -0.15);
  EXPECT_LT(plant->Outputs(x).y, y_up - 0.02);
  // The runner drives either through the interface.
  ClosedLoopConfig loop = SineConfig(0.05, 0.5, 4.0);
  loop.plant = config;
  ProportionalController p{ProportionalControllerConfig{}};
  const Trace trace = RunClosedLoop(loop, &p, 2);
  const auto [lo, hi] = std::minmax_element(trace.y.begin() + 2000, trace.y.end());
  EXPECT_GT(*hi - *lo, 0.03);
  EXPECT_GE(*lo, 0.0);
  EXPECT_LE(*hi, config.stroke());
}

INSTANTIATE_TEST_SUITE_P(BothPlants, PlantContractTest, ::testing::Values("electro_hydraulic", "simple"));

TEST(FrequencyResponseTest, BandwidthOfAFirstOrderResponseIsItsCornerFrequency) {
  const std::vector<double> f = {0.1, 0.2, 0.5, 0.8, 1.0, 1.25, 2.0, 4.0};
  std::vector<double> r;
  for (double x : f) r.push_back(0.6 / std::sqrt(1.0 + x * x));  // corner at 1 Hz, static loss 0.6
  EXPECT_NEAR(BandwidthFromResponse(f, r), 1.0, 0.01);
  // Flat on the grid: no bandwidth.
  EXPECT_EQ(BandwidthFromResponse({0.1, 0.2}, {0.5, 0.49}), 0.0);
}

// Section 5.1: "for higher frequency values [than 1 Hz], the actuator begins filtering the reference
// signal"; the prototype's closed-loop bandwidth was near 1 Hz with the gain 7.0e4 rpm/m.
TEST(FrequencyResponseTest, PControlledRigHasABandwidthNearOneHertz) {
  ClosedLoopConfig loop;
  loop.sensors.position_noise_std = 0.0;
  ControllerConfig controller;  // proportional, 7.0e4 rpm/m
  FrequencyResponseOptions options;
  options.frequencies = {0.2, 0.5, 0.7, 1.0, 1.4, 2.0};
  const FrequencyResponse r = MeasureFrequencyResponse(loop, controller, options, 1);
  ASSERT_EQ(r.ratios.size(), 6u);
  EXPECT_GT(r.bandwidth_hz, 0.7);
  EXPECT_LT(r.bandwidth_hz, 1.4);
  // Low-pass: the ratio falls with frequency beyond 0.5 Hz.
  for (size_t i = 2; i < r.ratios.size(); ++i) EXPECT_LT(r.ratios[i], r.ratios[i - 1]);
  // A softer P gain lowers the bandwidth (the loop's velocity gain K_v ∝ gain). 50 mm, so that the half
  // gain still drives the pump out of the dead zone (3.5e4 rpm/m · 0.05 m = 1750 rpm).
  options.amplitude = 0.05;
  options.frequencies = {0.2, 0.5, 0.7, 1.0, 1.4};
  options.periods = 1;
  const double stiff = MeasureFrequencyResponse(loop, controller, options, 1).bandwidth_hz;
  controller.proportional.gain = 3.5e4;
  const double soft = MeasureFrequencyResponse(loop, controller, options, 1).bandwidth_hz;
  EXPECT_GT(soft, 0.2);
  EXPECT_LT(soft, 0.8 * stiff);
  // Bad options are input errors.
  options.amplitude = 0.15;
  EXPECT_THROW(MeasureFrequencyResponse(loop, controller, options, 1), InputError);
  options = FrequencyResponseOptions{};
  options.frequencies = {1.0, 0.5};
  EXPECT_THROW(MeasureFrequencyResponse(loop, controller, options, 1), InputError);
  // 10 mm with 7.0e4 rpm/m asks at most 700 rpm: inside the dead zone, the piston hardly moves.
  options = FrequencyResponseOptions{};
  options.frequencies = {0.1, 1.0};
  options.amplitude = 0.01;
  controller.proportional.gain = 7.0e4;
  EXPECT_THROW(MeasureFrequencyResponse(loop, controller, options, 1), InputError);
}

// The exact shape of a config error: "file:line:col: key 'path' = 'value': expected ...".
TEST(ClosedLoopTest, ConfigErrorsHaveTheDocumentedShape) {
  auto error_of = [](const std::string& yaml) -> std::string {
    try {
      ReadConfig(yaml);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  using ::testing::MatchesRegex;
  EXPECT_THAT(error_of("duration: -1\n"),
              MatchesRegex("loop\\.yaml:1:11: key 'duration' = '-1': expected > 0.*"));
  EXPECT_THAT(error_of("sampling_period: 0\n"),
              MatchesRegex("loop\\.yaml:1:18: key 'sampling_period' = '0': expected > 0.*"));
  EXPECT_THAT(
      error_of("reference:\n  type: wobble\n"),
      MatchesRegex("loop\\.yaml:2:9: key 'reference\\.type' = 'wobble': expected one of: .*multi_sine.*"));
  EXPECT_THAT(
      error_of("sampling_period: 0.00015\n"),
      MatchesRegex("loop\\.yaml:1:18: key 'sampling_period' = '0\\.00015': expected a positive multiple of "
                   "the plant's integration step 0\\.0001 s"));
  EXPECT_THAT(
      error_of("plant:\n  model: simple\n  integration_step: 0.002\nsampling_period: 0.001\n"),
      MatchesRegex(
          "loop\\.yaml:4:18: key 'sampling_period' = '0\\.001': expected a positive multiple .*0\\.002 s"));
  EXPECT_THAT(error_of("plant:\n  load_mass: -30\n"),
              MatchesRegex("loop\\.yaml:2:14: key 'plant\\.load_mass' = '-30': expected >= 0.*"));
  EXPECT_THAT(
      error_of("sensors:\n  velocity_mode: psychic\n"),
      MatchesRegex("loop\\.yaml:2:18: key 'sensors\\.velocity_mode' = 'psychic': expected one of: .*"));
  EXPECT_THAT(
      error_of("sensors:\n  position_noise_std: -1.0e-5\n"),
      MatchesRegex("loop\\.yaml:2:23: key 'sensors\\.position_noise_std' = '-1\\.0e-5': expected >= 0.*"));
  EXPECT_THAT(
      error_of("reference: {type: square, offset: 0.15, amplitude: 0.06, frequency: 1}\n"),
      MatchesRegex("loop\\.yaml:1:[0-9]+: key 'reference\\.amplitude' = '0\\.06': expected the reference "
                   "to stay inside the stroke \\[m\\] \\[0, 0\\.2\\]; it reaches 0\\.21 at t = 0 s"));
}

TEST(ClosedLoopTest, RunnerRejectsAPeriodThatIsNotAMultipleOfTheStep) {
  ClosedLoopConfig c = SineConfig(0.05, 0.5, 1.0);
  c.sampling_period = 2.5e-4 * 1.5;
  ProportionalController p{ProportionalControllerConfig{}};
  EXPECT_THROW(RunClosedLoop(c, &p, 0), InputError);
}

}  // namespace
}  // namespace nf
