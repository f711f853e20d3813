#include "nf/control/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nf/core/check.h"

namespace nf {
namespace {

TEST(SensorsTest, PositionIsQuantised) {
  SensorConfig c;
  c.position_noise_std = 0.0;
  c.position_resolution = 1e-3;
  c.omega_noise_std = 0.0;
  Sensors s(c, 1e-3, 1);
  PlantOutputs truth;
  truth.y = 0.12345;
  truth.omega = 1234.0;
  const SensorReading r = s.Measure(truth);
  EXPECT_NEAR(r.y, 0.123, 1e-12);
  EXPECT_DOUBLE_EQ(r.omega, 1234.0);
}

TEST(SensorsTest, NoiseHasTheConfiguredSpreadAndIsSeeded) {
  SensorConfig c;
  c.position_resolution = 0.0;
  c.position_noise_std = 1e-3;
  c.omega_noise_std = 5.0;
  Sensors a(c, 1e-3, 7), b(c, 1e-3, 7), other(c, 1e-3, 8);
  PlantOutputs truth;
  truth.y = 0.1;
  double sum = 0, sum2 = 0, osum2 = 0;
  bool differs = false;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const SensorReading ra = a.Measure(truth), rb = b.Measure(truth), ro = other.Measure(truth);
    ASSERT_EQ(ra.y, rb.y);
    differs |= ra.y != ro.y;
    sum += ra.y - 0.1;
    sum2 += (ra.y - 0.1) * (ra.y - 0.1);
    osum2 += ra.omega * ra.omega;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0.0, 5e-5);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1e-3, 3e-5);
  EXPECT_NEAR(std::sqrt(osum2 / n), 5.0, 0.15);
  a.Reset();
  Sensors fresh(c, 1e-3, 7);
  EXPECT_EQ(a.Measure(truth).y, fresh.Measure(truth).y);
}

TEST(SensorsTest, DerivativeModeFollowsARamp) {
  SensorConfig c;
  c.position_resolution = 0.0;
  c.position_noise_std = 0.0;
  c.velocity_mode = "derivative";
  c.velocity_filter_cutoff_hz = 20.0;
  Sensors s(c, 1e-3, 1);
  PlantOutputs truth;
  SensorReading r;
  for (int k = 0; k < 500; ++k) {
    truth.y = 0.05 + 0.1 * k * 1e-3;  // 0.1 m/s
    r = s.Measure(truth);
  }
  EXPECT_NEAR(r.v, 0.1, 1e-6);
}

TEST(SensorsTest, MeasuredModeAddsNoiseToTheTrueSpeed) {
  SensorConfig c;
  c.velocity_mode = "measured";
  c.velocity_noise_std = 0.0;
  Sensors s(c, 1e-3, 1);
  PlantOutputs truth;
  truth.v = -0.17;
  EXPECT_DOUBLE_EQ(s.Measure(truth).v, -0.17);
}

TEST(SensorsTest, MeasuredSpeedNoiseHasTheConfiguredSpread) {
  SensorConfig c;
  c.velocity_mode = "measured";
  c.velocity_noise_std = 2e-3;
  Sensors s(c, 1e-3, 3);
  PlantOutputs truth;
  truth.v = 0.05;
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = s.Measure(truth).v - 0.05;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(sum2 / n), 2e-3, 6e-5);
}

// Filtered differentiation of a quantised, noisy position: unbiased on a ramp, and the filter cut-off
// sets how much of the position noise reaches the speed (lower cut-off, less noise).
TEST(SensorsTest, DerivativeModeFiltersQuantisedNoisyPosition) {
  auto speed_spread = [](double cutoff_hz) {
    SensorConfig c;
    c.position_resolution = 5e-6;
    c.position_noise_std = 1e-5;
    c.velocity_mode = "derivative";
    c.velocity_filter_cutoff_hz = cutoff_hz;
    Sensors s(c, 1e-3, 9);
    PlantOutputs truth;
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int k = 0; k < 20000; ++k) {
      truth.y = 0.02 + 0.05 * k * 1e-3;  // 0.05 m/s
      const double v = s.Measure(truth).v;
      if (k < 1000) continue;  // filter start-up
      sum += v - 0.05;
      sum2 += (v - 0.05) * (v - 0.05);
      ++n;
    }
    EXPECT_NEAR(sum / n, 0.0, 1e-3) << cutoff_hz;
    return std::sqrt(sum2 / n);
  };
  const double wide = speed_spread(100.0), narrow = speed_spread(10.0);
  EXPECT_GT(wide, 1e-3);  // 1e-5 m noise differentiated at 1 kHz is ~1.4e-2 m/s before the filter
  EXPECT_LT(narrow, 0.5 * wide);
}

TEST(SensorsTest, InvalidConfigThrows) {
  SensorConfig c;
  c.position_noise_std = -1.0;
  EXPECT_THROW(Sensors(c, 1e-3, 1), InputError);
  c = SensorConfig{};
  c.velocity_mode = "magic";
  EXPECT_THROW(Sensors(c, 1e-3, 1), InputError);
}

}  // namespace
}  // namespace nf
