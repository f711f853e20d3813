// The behaviour the chapter reports for the rig (section 5, Figs. 8-9) must emerge from the physical model;
// these tests measure it from simulated outputs only.
#include "nf/control/electro_hydraulic_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "nf/control/analysis.h"
#include "nf/control/closed_loop.h"
#include "nf/control/open_loop_controller.h"
#include "nf/core/check.h"

namespace nf {
namespace {

// Tolerances, named per quantity.
constexpr double kStandStillDisplacement = 1e-9;  // [m] "no motion" over a hold
constexpr double kMotionDisplacement = 5e-3;      // [m] "motion" over a 2 s hold
constexpr double kDeadZoneEdgeTolerance = 60.0;   // [rpm] around the chapter's -700 / +900 rpm

// Holds the speed reference for `seconds` from rest at mid-stroke; returns the displacement.
double HoldDisplacement(const ElectroHydraulicPlant& plant, double omega_rpm, double seconds) {
  Eigen::VectorXd x = plant.InitialState();
  const double y0 = plant.Outputs(x).y;
  plant.Advance(omega_rpm, seconds, &x);
  return plant.Outputs(x).y - y0;
}

Trace Sweep(double amplitude_rpm, double period, double duration) {
  ClosedLoopConfig c;
  // Long stroke: away from the stops the dynamics do not depend on the position, and a slow sweep needs
  // more travel than the rig's 0.2 m.
  c.plant.set_stroke(20.0);
  c.plant.set_initial_position(10.0);
  c.duration = duration;
  ReferenceConfig profile;
  profile.type = "triangle";
  profile.offset = 0.0;
  profile.amplitude = amplitude_rpm;
  profile.frequency = 1.0 / period;
  OpenLoopController controller(Reference(profile, 0));
  return RunClosedLoop(c, &controller, 1);
}

TEST(ElectroHydraulicPlantTest, NoMotionInsideTheDeadZoneMotionJustOutside) {
  const ElectroHydraulicPlant plant{ElectroHydraulicParams{}};
  EXPECT_LT(std::abs(HoldDisplacement(plant, -700.0, 2.0)), kStandStillDisplacement);
  EXPECT_LT(std::abs(HoldDisplacement(plant, 900.0, 2.0)), kStandStillDisplacement);
  EXPECT_LT(std::abs(HoldDisplacement(plant, 300.0, 1.0)), kStandStillDisplacement);
  EXPECT_LT(HoldDisplacement(plant, -750.0, 2.0), -kMotionDisplacement);
  EXPECT_GT(HoldDisplacement(plant, 950.0, 2.0), kMotionDisplacement);
}

TEST(ElectroHydraulicPlantTest, StuckPistonHasExactlyZeroSpeed) {
  const ElectroHydraulicPlant plant{ElectroHydraulicParams{}};
  Eigen::VectorXd x = plant.InitialState();
  plant.Advance(800.0, 0.5, &x);
  for (int k = 0; k < 100; ++k) {
    plant.Advance(800.0, 1e-3, &x);
    ASSERT_EQ(plant.Outputs(x).v, 0.0);
    ASSERT_EQ(plant.Outputs(x).y, 0.10);
  }
  EXPECT_GT(plant.Outputs(x).p_load, 5.0);  // the pump does build pressure
  EXPECT_NEAR(plant.Outputs(x).omega, 800.0, 5.0);
}

TEST(ElectroHydraulicPlantTest, SpeedsAtFullPumpSpeedAreAsymmetric) {
  const ElectroHydraulicPlant plant{ElectroHydraulicParams{}};
  Eigen::VectorXd up = plant.InitialState(), down = plant.InitialState();
  plant.Advance(3000.0, 0.3, &up);
  plant.Advance(-3000.0, 0.3, &down);
  EXPECT_NEAR(plant.Outputs(up).v, 0.20, 0.015);
  EXPECT_NEAR(plant.Outputs(down).v, -0.23, 0.015);
  EXPECT_GT(-plant.Outputs(down).v, plant.Outputs(up).v);
}

TEST(ElectroHydraulicPlantTest, SweepShowsAsymmetricDeadZoneHysteresisAndTwoSlopes) {
  const Trace trace = Sweep(3000.0, 16.0, 32.0);
  const SweepCharacteristic s = AnalyzeSweep(trace.omega, trace.omega_ref, trace.v);
  ASSERT_TRUE(s.valid) << s.message;
  // Breakaway edges: where the piston starts moving (rising branch up, falling branch down).
  EXPECT_NEAR(s.rising_upper_rpm, 900.0, kDeadZoneEdgeTolerance);
  EXPECT_NEAR(s.falling_lower_rpm, -700.0, kDeadZoneEdgeTolerance);
  EXPECT_GT(s.rising_upper_rpm, -s.falling_lower_rpm + 100.0);  // asymmetric
  // Hysteresis: a moving piston stops at a smaller |speed| than it needs to start.
  EXPECT_GT(s.hysteresis_upper_rpm, 20.0);
  EXPECT_GT(s.hysteresis_lower_rpm, 20.0);
  // Slopes per direction: retraction (rod side, smaller area) is steeper.
  EXPECT_GT(s.positive_slope, 0.0);
  EXPECT_GT(s.negative_slope, s.positive_slope * 1.02);
  EXPECT_NEAR(s.speed_at_max_omega, 0.20, 0.015);
  EXPECT_NEAR(s.speed_at_min_omega, -0.23, 0.015);
}

TEST(ElectroHydraulicPlantTest, EndStopsHoldThePiston) {
  const ElectroHydraulicPlant plant{ElectroHydraulicParams{}};
  Eigen::VectorXd x = plant.InitialState();
  plant.Advance(3000.0, 1.5, &x);
  EXPECT_NEAR(plant.Outputs(x).y, 0.20, 1e-3);
  EXPECT_LT(std::abs(plant.Outputs(x).v), 1e-3);
  plant.Advance(-3000.0, 2.0, &x);
  EXPECT_NEAR(plant.Outputs(x).y, 0.0, 1e-3);
  // Against the stop the pump runs into the torque limit or the relief valve: pressure is bounded.
  EXPECT_LT(std::abs(plant.Outputs(x).p_load), 41.0);
  EXPECT_GT(std::abs(plant.Outputs(x).p_load), 20.0);
}

// Halving the integration step (1e-4 -> 5e-5 s) changes an open-loop trajectory (with stick-slip, end
// stops and speed reversals) by less than kStepHalvingTolerance in position and kPressureTolerance of the
// peak in pressure. Measured: 1.4e-8 m and 3.4e-4 bar (8.5e-6 of the peak): the tolerances keep a margin
// of about 30x / 10x.
TEST(ElectroHydraulicPlantTest, HalvingTheStepConverges) {
  constexpr double kStepHalvingTolerance = 5e-7;  // [m], 0.00025 % of the stroke, 1/10 of the sensor step
  constexpr double kPressureTolerance = 1e-4;     // relative to the peak load pressure
  ElectroHydraulicParams coarse_params;
  ElectroHydraulicParams fine_params;
  fine_params.integration_step = coarse_params.integration_step / 2.0;
  const ElectroHydraulicPlant coarse(coarse_params), fine(fine_params);
  Eigen::VectorXd xc = coarse.InitialState(), xf = fine.InitialState();
  double max_dy = 0.0, max_dp = 0.0, max_p = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 1e-3;
    const double omega = 2500.0 * std::sin(2.0 * 3.141592653589793 * 0.5 * t);
    coarse.Advance(omega, 1e-3, &xc);
    fine.Advance(omega, 1e-3, &xf);
    max_dy = std::max(max_dy, std::abs(coarse.Outputs(xc).y - fine.Outputs(xf).y));
    max_dp = std::max(max_dp, std::abs(coarse.Outputs(xc).p_load - fine.Outputs(xf).p_load));
    max_p = std::max(max_p, std::abs(fine.Outputs(xf).p_load));
  }
  EXPECT_LT(max_dy, kStepHalvingTolerance);
  EXPECT_LT(max_dp, kPressureTolerance * max_p);
  EXPECT_GT(max_p, 10.0);
}

TEST(ElectroHydraulicPlantTest, InvalidParametersThrow) {
  ElectroHydraulicParams p;
  p.piston_mass = -1.0;
  EXPECT_THROW(ElectroHydraulicPlant{p}, InputError);
  p = ElectroHydraulicParams{};
  p.rod_diameter = 0.03;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("rod_diameter"), std::string::npos);
  p = ElectroHydraulicParams{};
  p.stroke = 0.0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("stroke"), std::string::npos);
}

TEST(ElectroHydraulicPlantTest, DerivedAreasMatchTheGeometry) {
  const ElectroHydraulicParams p;
  EXPECT_NEAR(p.cap_area(), 3.14159e-4, 1e-8);
  EXPECT_NEAR(p.annulus_area(), 2.85885e-4, 1e-8);
  EXPECT_EQ(ElectroHydraulicPlant(p).state_names().size(), 7u);
}

// ---- The chapter's dead-zone mechanism: the pump's delivered flow vanishes inside the dead zone -------

ElectroHydraulicParams FlowCutoffParams() {
  ElectroHydraulicParams p;
  p.dead_zone_mechanism = DeadZoneMechanism::kFlowCutoff;
  return p;
}

// Mean piston speed at a constant pump speed over [1 s, 3 s], on a long stroke (no end stop within the
// hold). A mean, since near the edges the Stribeck friction makes the piston stick and slip.
double MeanSpeed(const ElectroHydraulicPlant& plant, double omega_rpm) {
  Eigen::VectorXd x = plant.InitialState();
  plant.Advance(omega_rpm, 1.0, &x);
  const double y1 = plant.Outputs(x).y;
  plant.Advance(omega_rpm, 2.0, &x);
  return (plant.Outputs(x).y - y1) / 2.0;
}

ElectroHydraulicParams LongStroke(ElectroHydraulicParams p) {
  p.stroke = 20.0;
  p.initial_position = 10.0;
  return p;
}

TEST(ElectroHydraulicPlantFlowCutoffTest, MechanismNamesRoundTrip) {
  for (DeadZoneMechanism m : {DeadZoneMechanism::kLoadPressure, DeadZoneMechanism::kFlowCutoff}) {
    DeadZoneMechanism back = m == DeadZoneMechanism::kLoadPressure ? DeadZoneMechanism::kFlowCutoff
                                                                   : DeadZoneMechanism::kLoadPressure;
    ASSERT_TRUE(FromString(ToString(m), &back));
    EXPECT_EQ(back, m);
  }
  DeadZoneMechanism m = DeadZoneMechanism::kFlowCutoff;
  EXPECT_FALSE(FromString("friction", &m));
  EXPECT_EQ(m, DeadZoneMechanism::kFlowCutoff);
}

TEST(ElectroHydraulicPlantFlowCutoffTest, NoFlowAndNoPressureInsideTheDeadZone) {
  const ElectroHydraulicPlant plant{FlowCutoffParams()};
  // 50 rpm inside the edges: the speed loop's overshoot on the way up stays inside too.
  for (double omega : {-650.0, -400.0, 300.0, 600.0, 850.0}) {
    Eigen::VectorXd x = plant.InitialState();
    plant.Advance(omega, 2.0, &x);
    EXPECT_EQ(plant.Outputs(x).y, 0.10) << omega << " rpm";
    EXPECT_EQ(plant.Outputs(x).v, 0.0) << omega << " rpm";
    EXPECT_NEAR(plant.Outputs(x).omega, omega, 5.0);
    EXPECT_LT(std::abs(plant.Outputs(x).p_load), 1e-9) << omega << " rpm: pressure built up";
  }
  // The load-pressure mechanism, for contrast, builds pressure against the stuck piston.
  const ElectroHydraulicPlant load_pressure{ElectroHydraulicParams{}};
  Eigen::VectorXd x = load_pressure.InitialState();
  load_pressure.Advance(600.0, 2.0, &x);
  EXPECT_GT(load_pressure.Outputs(x).p_load, 5.0);
}

TEST(ElectroHydraulicPlantFlowCutoffTest, PressureRelaxesWhenThePumpReentersTheDeadZone) {
  const ElectroHydraulicPlant plant{LongStroke(FlowCutoffParams())};
  for (double outside : {2000.0, -2000.0}) {
    Eigen::VectorXd x = plant.InitialState();
    plant.Advance(outside, 0.5, &x);
    ASSERT_GT(std::abs(plant.Outputs(x).p_load), 5.0);  // moving against friction needs pressure
    ASSERT_NE(plant.Outputs(x).v, 0.0);
    plant.Advance(outside > 0 ? 500.0 : -500.0, 1.0, &x);
    EXPECT_EQ(plant.Outputs(x).v, 0.0) << outside;
    EXPECT_LT(std::abs(plant.Outputs(x).p_load), 1e-3) << outside;  // bar
    const double y = plant.Outputs(x).y;
    plant.Advance(outside > 0 ? 500.0 : -500.0, 1.0, &x);
    EXPECT_EQ(plant.Outputs(x).y, y);
  }
}

TEST(ElectroHydraulicPlantFlowCutoffTest, FlowIsContinuousAtTheEdgesWithTheDisplacementSlope) {
  const ElectroHydraulicParams params = LongStroke(FlowCutoffParams());
  const ElectroHydraulicPlant plant{params};
  // Outside the dead zone the mean piston speed is the delivered flow over the area, v = D/60 (ω - ω_±)
  // / A: it grows from zero at each edge (continuity), with the same flow slope on both sides. 1 %: the
  // oil compressed by pressure changes within the window.
  const double per_rpm = params.pump_displacement / 60.0;  // [m³/s per rpm]
  for (double delta : {25.0, 100.0, 400.0, 2000.0}) {
    const double up = MeanSpeed(plant, params.flow_cutoff_upper_rpm + delta);
    const double down = MeanSpeed(plant, params.flow_cutoff_lower_rpm - delta);
    EXPECT_NEAR(up, per_rpm * delta / params.cap_area(), 1e-2 * per_rpm * delta / params.cap_area()) << delta;
    EXPECT_NEAR(
        down, -per_rpm * delta / params.annulus_area(), 1e-2 * per_rpm * delta / params.annulus_area())
        << delta;
  }
}

TEST(ElectroHydraulicPlantFlowCutoffTest, SweepShowsTheChaptersEdgesAndSlightlyDifferentSlopes) {
  ClosedLoopConfig c;
  c.plant.mutable_params<ElectroHydraulicPlant>() = LongStroke(FlowCutoffParams());
  c.duration = 32.0;
  ReferenceConfig profile;
  profile.type = "triangle";
  profile.offset = 0.0;
  profile.amplitude = 3000.0;
  profile.frequency = 1.0 / 16.0;
  OpenLoopController controller(Reference(profile, 0));
  const Trace trace = RunClosedLoop(c, &controller, 1);
  const SweepCharacteristic s = AnalyzeSweep(trace.omega, trace.omega_ref, trace.v);
  ASSERT_TRUE(s.valid) << s.message;
  EXPECT_NEAR(s.rising_upper_rpm, 900.0, kDeadZoneEdgeTolerance);
  EXPECT_NEAR(s.falling_upper_rpm, 900.0, kDeadZoneEdgeTolerance);
  EXPECT_NEAR(s.falling_lower_rpm, -700.0, kDeadZoneEdgeTolerance);
  EXPECT_NEAR(s.rising_lower_rpm, -700.0, kDeadZoneEdgeTolerance);
  // "the pump debits slightly more hydraulic fluid when rotating in one direction": the speed slopes
  // differ by the area ratio A_cap / A_ann (1.10 with the default bore and rod).
  const double area_ratio = c.plant.params<ElectroHydraulicPlant>().cap_area() / c.plant.params<ElectroHydraulicPlant>().annulus_area();
  EXPECT_NEAR(s.negative_slope / s.positive_slope, area_ratio, 0.02);
  EXPECT_GT(s.negative_slope, s.positive_slope);
  EXPECT_LT(s.negative_slope, 1.2 * s.positive_slope);
}

TEST(ElectroHydraulicPlantFlowCutoffTest, InvalidEdgesThrow) {
  ElectroHydraulicParams p = FlowCutoffParams();
  p.flow_cutoff_lower_rpm = 100.0;
  EXPECT_THROW(ElectroHydraulicPlant{p}, InputError);
  p = FlowCutoffParams();
  p.flow_cutoff_upper_rpm = 3500.0;
  EXPECT_THROW(ElectroHydraulicPlant{p}, InputError);
}

}  // namespace
}  // namespace nf
