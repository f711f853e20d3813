#include "nf/control/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace nf {
namespace {

// A sine reference around 0.1 m (0.25 Hz) and a piston that follows it delayed by `rise_lag` while the
// reference rises and by `fall_lag` while it falls (piecewise, at 1 ms).
Trace DelayedSine(double rise_lag, double fall_lag) {
  Trace trace;
  const int n = 16000;
  trace.Resize(n);
  const double w = 2.0 * std::numbers::pi * 0.25;
  for (int i = 0; i < n; ++i) {
    const double t = 1e-3 * i;
    trace.t[i] = t;
    trace.y_ref[i] = 0.1 + 0.08 * std::sin(w * t);
    const double lag = std::cos(w * t) >= 0.0 ? rise_lag : fall_lag;  // rising where dy_ref/dt >= 0
    trace.y[i] = 0.1 + 0.08 * std::sin(w * (t - lag));
  }
  return trace;
}

TEST(AnalysisTest, MidLevelLagsPerDirection) {
  const MidLevelLags lags = MeasureMidLevelLags(DelayedSine(0.3, 0.1), 0.1, 1.0);
  // Crossings upwards at t = 4, 8, 12 s (t = 0 is before t_start), downwards at 2, 6, 10, 14 s.
  EXPECT_EQ(lags.rising_crossings, 3);
  EXPECT_EQ(lags.falling_crossings, 4);
  EXPECT_NEAR(lags.rising_s, 0.3, 1e-6);
  EXPECT_NEAR(lags.falling_s, 0.1, 1e-6);
  // A piston that never comes back to the middle: no lag is measured.
  Trace stuck = DelayedSine(0.3, 0.1);
  for (double& y : stuck.y) y = 0.05;
  const MidLevelLags none = MeasureMidLevelLags(stuck, 0.1, 0.0);
  EXPECT_EQ(none.rising_crossings, 0);
  EXPECT_TRUE(std::isnan(none.rising_s));
  EXPECT_TRUE(std::isnan(none.falling_s));
}

TEST(AnalysisTest, DeadZonePressureSplitsByPumpSpeedAndMotion) {
  Trace trace;
  trace.Resize(6);
  // Samples: t, omega [rpm], v [m/s], p_load [bar].
  const double rows[6][4] = {{0.0, 500.0, 0.0, -4.0},        // before t_start: left out
                             {1.0, 500.0, 0.0, 2.0},         // inside the dead zone, still
                             {2.0, -600.0, 0.0, -6.0},       // inside, still
                             {3.0, 20.0, 0.0, 30.0},         // below turning_rpm: neither
                             {4.0, 1500.0, 0.05, 20.0},      // moving
                             {5.0, -1200.0, -0.05, -10.0}};  // moving
  for (int i = 0; i < 6; ++i) {
    trace.t[i] = rows[i][0];
    trace.omega[i] = rows[i][1];
    trace.v[i] = rows[i][2];
    trace.p_load[i] = rows[i][3];
  }
  const DeadZonePressure p = MeasureDeadZonePressure(trace, -700.0, 900.0, 50.0, 1e-4, 0.5);
  EXPECT_EQ(p.inside_samples, 2);
  EXPECT_EQ(p.moving_samples, 2);
  EXPECT_DOUBLE_EQ(p.inside_mean_abs_bar, 4.0);
  EXPECT_DOUBLE_EQ(p.moving_mean_abs_bar, 15.0);
  const DeadZonePressure late = MeasureDeadZonePressure(trace, -700.0, 900.0, 50.0, 1e-4, 10.0);
  EXPECT_TRUE(std::isnan(late.inside_mean_abs_bar));
}

}  // namespace
}  // namespace nf
