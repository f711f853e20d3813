#include "nf/control/simple_plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "nf/control/analysis.h"
#include "nf/control/closed_loop.h"
#include "nf/control/open_loop_controller.h"
#include "nf/core/check.h"

namespace nf {
namespace {

TEST(SimplePlantTest, SweepRecoversTheDeadZoneBacklashAndGains) {
  ClosedLoopConfig c;
  c.plant = DefaultPlantConfig("simple");
  c.plant.set_stroke(20.0);
  c.plant.set_initial_position(10.0);
  c.duration = 32.0;
  ReferenceConfig profile;
  profile.type = "triangle";
  profile.offset = 0.0;
  profile.amplitude = 3000.0;
  profile.frequency = 1.0 / 16.0;
  OpenLoopController controller(Reference(profile, 0));
  const Trace trace = RunClosedLoop(c, &controller, 0);
  const SweepCharacteristic s = AnalyzeSweep(trace.omega, trace.omega_ref, trace.v, 1e-4);
  ASSERT_TRUE(s.valid) << s.message;
  const SimplePlantParams& p = c.plant.params<SimplePlant>();
  const double half = p.backlash_width_rpm / 2.0;
  // The motor lag (10 ms at 750 rpm/s) and the speed lag (5 ms) shift every edge by about 12 rpm in the
  // sweep direction.
  EXPECT_NEAR(s.rising_upper_rpm, p.dead_zone_upper_rpm + half, 20.0);
  EXPECT_NEAR(s.falling_upper_rpm, p.dead_zone_upper_rpm - half, 20.0);
  EXPECT_NEAR(s.falling_lower_rpm, p.dead_zone_lower_rpm - half, 20.0);
  EXPECT_NEAR(s.rising_lower_rpm, p.dead_zone_lower_rpm + half, 20.0);
  EXPECT_NEAR(s.hysteresis_upper_rpm, p.backlash_width_rpm, 30.0);
  EXPECT_NEAR(s.positive_slope, p.gain_positive, 0.03 * p.gain_positive);
  EXPECT_NEAR(s.negative_slope, p.gain_negative, 0.03 * p.gain_negative);
}

TEST(SimplePlantTest, StrokeLimitsClampPositionAndSpeed) {
  const SimplePlant plant{SimplePlantParams{}};
  Eigen::VectorXd x = plant.InitialState();
  plant.Advance(3000.0, 2.0, &x);
  EXPECT_DOUBLE_EQ(plant.Outputs(x).y, 0.20);
  EXPECT_EQ(plant.Outputs(x).v, 0.0);
  plant.Advance(-3000.0, 3.0, &x);
  EXPECT_DOUBLE_EQ(plant.Outputs(x).y, 0.0);
  EXPECT_EQ(plant.Outputs(x).v, 0.0);
  EXPECT_NEAR(plant.Outputs(x).omega, -3000.0, 1e-6);
}

TEST(SimplePlantTest, SpeedReferenceIsClampedAndInvalidParamsThrow) {
  const SimplePlant plant{SimplePlantParams{}};
  Eigen::VectorXd x = plant.InitialState();
  plant.Advance(9000.0, 0.2, &x);
  EXPECT_LE(plant.Outputs(x).omega, 3000.0);
  SimplePlantParams bad;
  bad.dead_zone_lower_rpm = 10.0;
  EXPECT_THROW(SimplePlant{bad}, InputError);
  bad = SimplePlantParams{};
  bad.stroke = -0.1;
  EXPECT_THROW(SimplePlant{bad}, InputError);
}

}  // namespace
}  // namespace nf
