#include "nf/control/learning_control_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "nf/core/check.h"

namespace nf {
namespace {

// A synthetic square-wave run: levels 0.05 / 0.15 m, half-period 1 s, dt 0.01 s. The "piston" moves to
// level - offset (upper) or level + offset (lower) with a first-order response; the offsets shrink with
// the plateau index as given.
struct Synthetic {
  std::vector<double> t, y_ref, y, omega_p, omega_ref;
};

// `pairs` (lower, upper) plateau pairs; the upper offset is 0 from pair `upper_clean_from` on, the lower
// one from pair `lower_clean_from` on. (Scalars rather than offset lists: GCC 12 with -mavx512f
// miscompiled braced lists such as {0.02, 0.02, 0.0, 0.0} in this file's SLP-vectorised code.)
Synthetic MakeRun(int pairs, double upper_offset, int upper_clean_from, double lower_offset,
                  int lower_clean_from, double overshoot = 0.0) {
  Synthetic s;
  const double dt = 0.01;
  const int per_plateau = 100;
  const int plateaus = 2 * pairs;
  double y = 0.05;
  for (int k = 0; k < plateaus; ++k) {
    const bool upper = k % 2 == 1;
    const double level = upper ? 0.15 : 0.05;
    const double offset = upper ? (k / 2 < upper_clean_from ? upper_offset : 0.0)
                                : (k / 2 < lower_clean_from ? lower_offset : 0.0);
    const double target = upper ? level - offset : level + offset;
    for (int i = 0; i < per_plateau; ++i) {
      const double t = (k * per_plateau + i) * dt;
      y += 0.2 * (target - y);
      // A bump beyond the level right after the step (the overshoot), decaying.
      const double bump = (upper && i == 10) ? overshoot : 0.0;
      s.t.push_back(t);
      s.y_ref.push_back(level);
      s.y.push_back(y + bump);
      const double e = level - (y + bump);
      s.omega_p.push_back(7e4 * e);
      s.omega_ref.push_back(7e4 * e + 500.0);
    }
  }
  return s;
}

TEST(LearningControlMetricsTest, FindsPlateausEndErrorsAndSides) {
  const Synthetic s = MakeRun(2, 0.02, 2, 0.01, 2);
  const SquareWaveAnalysis a = AnalyzeSquareWave(s.t, s.y_ref, s.y, s.omega_p, s.omega_ref, {}, {});
  ASSERT_EQ(a.plateaus.size(), 4u);
  for (const auto& p : a.plateaus) EXPECT_TRUE(p.complete);
  EXPECT_FALSE(a.plateaus[0].upper);
  EXPECT_TRUE(a.plateaus[1].upper);
  EXPECT_FALSE(a.plateaus[0].after_step);
  EXPECT_TRUE(a.plateaus[1].after_step);
  // Upper: y settles at 0.13 -> e = +0.02; lower: 0.06 -> e = -0.01 (after the first plateau).
  EXPECT_NEAR(a.plateaus[1].end_error_m, 0.02, 1e-6);
  EXPECT_NEAR(a.plateaus[2].end_error_m, -0.01, 1e-6);
  EXPECT_NEAR(a.MedianAbsEndError(true), 0.02, 1e-6);
  EXPECT_NEAR(a.MedianAbsEndError(false), 0.01, 1e-4);
  ASSERT_EQ(a.periods.size(), 2u);
  EXPECT_GT(a.periods[0].rms_error_m, 0.0);
  EXPECT_GT(a.periods[0].omega_p_rms_ratio, 0.0);
  // Period 1 spans plateaus 2 and 3: samples 200 .. 399.
  EXPECT_NEAR(a.periods[1].omega_p_rms_ratio,
              RmsOf(s.omega_p, {}, 200, 399) / RmsOf(s.omega_ref, {}, 200, 399),
              1e-12);
  EXPECT_NEAR(a.periods[1].rms_error_m, RmsOf(s.y_ref, s.y, 200, 399), 1e-12);
}

TEST(LearningControlMetricsTest, MeasuresOvershootOnlyBeyondTheLevel) {
  const Synthetic none = MakeRun(2, 0.0, 0, 0.0, 0);
  const Synthetic some = MakeRun(2, 0.0, 0, 0.0, 0, 0.5);  // way beyond 0.15 at sample 10
  const auto a = AnalyzeSquareWave(none.t, none.y_ref, none.y, none.omega_p, none.omega_ref, {}, {});
  const auto b = AnalyzeSquareWave(some.t, some.y_ref, some.y, some.omega_p, some.omega_ref, {}, {});
  EXPECT_NEAR(a.plateaus[1].overshoot_m, 0.0, 1e-12);
  EXPECT_GT(b.plateaus[1].overshoot_m, 0.3);
  EXPECT_NEAR(b.plateaus[1].overshoot_percent, 100.0 * b.plateaus[1].overshoot_m / 0.1, 1e-9);
}

TEST(LearningControlMetricsTest, OffsetRemovedTimeIsWhenTheErrorStaysSmall) {
  // Offsets vanish from the third upper plateau (index 5, t in [5, 6) s) on.
  const Synthetic s = MakeRun(4, 0.02, 2, 0.01, 3);
  const auto a = AnalyzeSquareWave(s.t, s.y_ref, s.y, s.omega_p, s.omega_ref, {}, {});
  // The lower plateau index 4 still has its offset, so the good tail starts at plateau 5.
  auto t = a.OffsetRemovedTime(s.t, s.y_ref, s.y, 0.02, 0.01, 0.1);
  ASSERT_TRUE(t.has_value());
  EXPECT_GE(*t, 5.0);
  EXPECT_LT(*t, 6.0);
  // Each side alone: the upper offset is gone from plateau 5 (index 5 is upper), the lower from plateau 6.
  const double inf = std::numeric_limits<double>::infinity();
  auto upper = a.OffsetRemovedTime(s.t, s.y_ref, s.y, 0.02, inf, 0.1);
  auto lower = a.OffsetRemovedTime(s.t, s.y_ref, s.y, inf, 0.01, 0.1);
  ASSERT_TRUE(upper.has_value());
  ASSERT_TRUE(lower.has_value());
  EXPECT_GE(*upper, 5.0);
  EXPECT_LT(*upper, 6.0);
  EXPECT_GE(*lower, 6.0);
  EXPECT_LT(*lower, 7.0);
  // A threshold nobody meets: never.
  EXPECT_FALSE(a.OffsetRemovedTime(s.t, s.y_ref, s.y, 1e-13, 1e-13, 0.1).has_value());
}

TEST(LearningControlMetricsTest, UnsaturatedRatioLeavesClippedSamplesOut) {
  Synthetic s = MakeRun(2, 0.02, 2, 0.01, 2);
  // Clip the command at 1000 rpm, as a saturated drive would.
  SquareWaveMetricsOptions o;
  o.saturation_rpm = 1000.0;
  int clipped = 0;
  for (double& w : s.omega_ref) {
    if (std::abs(w) >= 1000.0) {
      w = std::copysign(1000.0, w);
      ++clipped;
    }
  }
  ASSERT_GT(clipped, 0);
  const auto a = AnalyzeSquareWave(s.t, s.y_ref, s.y, s.omega_p, s.omega_ref, {}, o);
  ASSERT_EQ(a.periods.size(), 2u);
  // By hand over period 1 (samples 200 .. 399).
  double sp = 0.0, sr = 0.0;
  int n = 0;
  for (int i = 200; i <= 399; ++i) {
    if (std::abs(s.omega_ref[i]) >= 1000.0) continue;
    sp += s.omega_p[i] * s.omega_p[i];
    sr += s.omega_ref[i] * s.omega_ref[i];
    ++n;
  }
  ASSERT_GT(n, 0);
  ASSERT_LT(n, 200);
  EXPECT_EQ(a.periods[1].unsaturated_samples, n);
  EXPECT_NEAR(a.periods[1].omega_p_rms_ratio_unsaturated, std::sqrt(sp / sr), 1e-12);
  // The whole-period ratio includes the clipped samples and differs.
  EXPECT_GT(std::abs(a.periods[1].omega_p_rms_ratio - a.periods[1].omega_p_rms_ratio_unsaturated), 1e-3);
  // No omega column: the end pump speed is NaN; with one, it is the end-window mean.
  EXPECT_TRUE(std::isnan(a.plateaus[1].end_omega_rpm));
  std::vector<double> omega(s.t.size());
  for (std::size_t i = 0; i < omega.size(); ++i) omega[i] = s.y_ref[i] > 0.1 ? 900.0 : -700.0;
  const auto b = AnalyzeSquareWave(s.t, s.y_ref, s.y, s.omega_p, s.omega_ref, omega, o);
  EXPECT_DOUBLE_EQ(b.plateaus[1].end_omega_rpm, 900.0);
  EXPECT_DOUBLE_EQ(b.plateaus[2].end_omega_rpm, -700.0);
}

TEST(LearningControlMetricsTest, RejectsBadColumns) {
  std::vector<double> t = {0.0, 0.0}, z = {0.0, 0.0};
  EXPECT_THROW(AnalyzeSquareWave(t, z, z, z, z, {}, {}), InputError);
  std::vector<double> one = {0.0};
  EXPECT_THROW(AnalyzeSquareWave(one, one, one, one, one, {}, {}), InputError);
}

}  // namespace
}  // namespace nf
