// The feedback-error-learning controller inside the closed loop, on the simple dead-zone plant.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "nf/control/closed_loop.h"
#include "nf/control/feedback_error_learning_controller.h"
#include "nf/control/learning_control_metrics.h"
#include "nf/core/partition.h"
#include "nf/core/yaml_reader.h"
#include "nf/identification/learner_registry.h"

namespace nf {
namespace {

// Square wave 0.05 <-> 0.15 m, 2 s plateaus, on the simple plant with exact sensors (no noise, no
// quantisation; the speed as measured).
ClosedLoopConfig SquareWaveLoop(double duration) {
  ClosedLoopConfig c;
  c.plant = DefaultPlantConfig("simple");
  c.sensors.position_resolution = 0.0;
  c.sensors.position_noise_std = 0.0;
  c.sensors.velocity_mode = "measured";
  c.sensors.velocity_noise_std = 0.0;
  c.sensors.omega_noise_std = 0.0;
  c.reference.type = "square";
  c.reference.offset = 0.10;
  c.reference.amplitude = 0.05;
  c.reference.frequency = 0.25;
  c.duration = duration;
  c.sampling_period = 1e-3;
  // Start at rest on the lower level, so that every step of the square wave (which starts upper) has the
  // same size and the periods compare.
  c.plant.set_initial_position(0.05);
  return c;
}

// An inverse model that knows nothing: every conclusion 0 (so P + model = P until it learns).
FuzzySystem BlankModel(int n) {
  return FuzzySystem({Partition::Uniform("y_ref", 0.0, 0.2, n),
                      Partition::Uniform("y", 0.0, 0.2, n),
                      Partition::Uniform("v", -0.25, 0.25, n)},
                     "omega");
}

std::unique_ptr<OnlineLearner> Make(const std::string& name, const std::string& options) {
  YamlReader reader(YAML::Load(options), "test");
  return CreateOnlineLearner(name, &reader);
}

SquareWaveAnalysis Analyze(const Trace& t) {
  return AnalyzeSquareWave(t.t, t.y_ref, t.y, t.omega_p, t.omega_ref, t.omega, SquareWaveMetricsOptions{});
}

double LastEndError(const SquareWaveAnalysis& a, bool upper) {
  for (auto it = a.plateaus.rbegin(); it != a.plateaus.rend(); ++it) {
    if (it->complete && it->upper == upper) return std::abs(it->end_error_m);
  }
  return NAN;
}

struct LoopResult {
  Trace trace;
  SquareWaveAnalysis analysis;
  FuzzySystem model;
  FelLearningStatus status;
};

LoopResult RunFel(const ClosedLoopConfig& loop, bool compensation, std::unique_ptr<OnlineLearner> learner,
                  int n = 3) {
  FeedbackErrorLearningController::Options o;
  o.compensation = compensation;
  o.learning = learner != nullptr;
  FeedbackErrorLearningController c(o, BlankModel(n), std::move(learner));
  LoopResult r;
  r.trace = RunClosedLoop(loop, &c, 7);
  r.analysis = Analyze(r.trace);
  r.model = c.model();
  r.status = c.learning_status();
  return r;
}

TEST(LearningControlClosedLoopTest, POnlyLeavesAnAsymmetricDeadZoneOffset) {
  const LoopResult p = RunFel(SquareWaveLoop(8.0), false, nullptr);
  const double upper = p.analysis.MedianAbsEndError(true), lower = p.analysis.MedianAbsEndError(false);
  // The piston stops as soon as |P e| falls inside the dead zone [-640, +850] rpm (+- backlash): an
  // offset of order 850 / 7e4 = 12 mm above and 640 / 7e4 = 9 mm below, the upper one larger.
  EXPECT_GT(upper, 0.005);
  EXPECT_GT(lower, 0.005);
  EXPECT_GT(upper, lower);
}

TEST(LearningControlClosedLoopTest, GradientLearningRemovesTheOffset) {
  const ClosedLoopConfig loop = SquareWaveLoop(24.0);
  const LoopResult p = RunFel(loop, false, nullptr);
  const LoopResult fel = RunFel(loop, true, Make("gd", "{alpha: 0.02}"));
  EXPECT_FALSE(fel.status.diverged) << fel.status.message;
  EXPECT_GT(fel.status.updates, 1000);
  for (bool upper : {true, false}) {
    const double p_only = p.analysis.MedianAbsEndError(upper);
    const double learned = LastEndError(fel.analysis, upper);
    EXPECT_LT(learned, 0.5 * p_only) << (upper ? "upper" : "lower") << " plateau: " << learned
                                     << " vs P only " << p_only;
  }
  // The feedforward takes over: omega_p's share of the unclipped command falls from the first to the
  // last period (under P only it is exactly 1). The whole-period ratio is dominated by the saturated
  // steps, where omega_p is up to 2.3 x the command limit whatever the model does (see
  // learning_control_metrics.h), so it is not the measure of the takeover.
  ASSERT_GE(fel.analysis.periods.size(), 3u);
  EXPECT_NEAR(p.analysis.periods.back().omega_p_rms_ratio_unsaturated, 1.0, 1e-12);
  EXPECT_LT(fel.analysis.periods.back().omega_p_rms_ratio_unsaturated,
            0.7 * fel.analysis.periods.front().omega_p_rms_ratio_unsaturated);
}

TEST(LearningControlClosedLoopTest, SlowerLearningRemovesTheOffsetGradually) {
  // alpha = 0.002: the conclusions integrate omega_p ten times more slowly; the end errors fall plateau
  // after plateau on both sides instead of vanishing within the first ones.
  const ClosedLoopConfig loop = SquareWaveLoop(24.0);
  const LoopResult fel = RunFel(loop, true, Make("gd", "{alpha: 0.002}"));
  std::vector<double> upper, lower;
  for (const auto& q : fel.analysis.plateaus) {
    if (q.complete) (q.upper ? upper : lower).push_back(std::abs(q.end_error_m));
  }
  ASSERT_GE(upper.size(), 4u);
  ASSERT_GE(lower.size(), 4u);
  for (std::size_t k = 1; k < upper.size(); ++k) EXPECT_LT(upper[k], upper[k - 1]) << "upper plateau " << k;
  for (std::size_t k = 1; k < lower.size(); ++k) EXPECT_LT(lower[k], lower[k - 1]) << "lower plateau " << k;
  EXPECT_LT(upper.back(), 0.3 * upper.front());
  EXPECT_LT(lower.back(), 0.3 * lower.front());
}

TEST(LearningControlClosedLoopTest, RecursiveLeastSquaresAlsoDrivesTheLoop) {
  // RLS with an initial covariance equal to gd's alpha (so its first steps are gd's), a 1 s forgetting
  // time and bounded-trace forgetting (max_mean_covariance, see rls_learner.h).
  const ClosedLoopConfig loop = SquareWaveLoop(24.0);
  const LoopResult p = RunFel(loop, false, nullptr);
  const LoopResult fel =
      RunFel(loop,
             true,
             Make("rls", "{forgetting_factor: 0.999, initial_covariance: 0.02, max_mean_covariance: 0.02}"));
  EXPECT_GT(fel.status.updates, 1000);
  EXPECT_FALSE(fel.status.diverged) << fel.status.message;
  EXPECT_NE(fel.model.conclusions(), BlankModel(3).conclusions());
  for (bool upper : {true, false}) {
    const double p_only = p.analysis.MedianAbsEndError(upper);
    const double learned = LastEndError(fel.analysis, upper);
    EXPECT_LT(learned, 0.2 * p_only) << (upper ? "upper" : "lower") << " plateau: " << learned
                                     << " vs P only " << p_only;
  }
  ASSERT_GE(fel.analysis.periods.size(), 3u);
  EXPECT_LT(fel.analysis.periods.back().omega_p_rms_ratio_unsaturated,
            0.7 * fel.analysis.periods.front().omega_p_rms_ratio_unsaturated);
}

TEST(LearningControlClosedLoopTest, UnboundedRlsWindsUpOnThePlateausAndTripsTheGuard) {
  // Plain exponential forgetting: on each 2 s plateau the input is constant, every other direction of
  // the covariance grows as lambda^-k (e^1 per plateau here), the gain grows with it and the conclusions
  // run away. The guard stops learning and keeps the last good model.
  const ClosedLoopConfig loop = SquareWaveLoop(24.0);
  const LoopResult fel =
      RunFel(loop, true, Make("rls", "{forgetting_factor: 0.9995, initial_covariance: 1.0}"));
  ASSERT_TRUE(fel.status.diverged);
  EXPECT_NE(fel.status.message.find("max_abs_conclusion_rpm"), std::string::npos) << fel.status.message;
  EXPECT_TRUE(fel.model.conclusions().allFinite());
  EXPECT_LE(fel.model.conclusions().cwiseAbs().maxCoeff(), 30000.0);
  EXPECT_FALSE(fel.status.learning_enabled);
}

TEST(LearningControlClosedLoopTest, HugeLearningRateTripsTheGuardAndKeepsAFiniteModel) {
  const ClosedLoopConfig loop = SquareWaveLoop(4.0);
  FeedbackErrorLearningController::Options o;
  o.freeze_when_saturated = false;
  FeedbackErrorLearningController c(o, BlankModel(3), Make("gd", "{alpha: 1000.0}"));
  const Trace trace = RunClosedLoop(loop, &c, 7);
  const FelLearningStatus& s = c.learning_status();
  ASSERT_TRUE(s.diverged);
  EXPECT_FALSE(s.message.empty());
  EXPECT_GT(s.diverged_at_t, 0.0);
  EXPECT_TRUE((c.model().conclusions().array().abs() <= o.max_abs_conclusion_rpm).all());
  EXPECT_TRUE(c.model().conclusions().allFinite());
  // The loop went on after the trip with bounded commands.
  ASSERT_EQ(trace.size(), 4000);
  for (double w : trace.omega_ref) ASSERT_LE(std::abs(w), 3000.0);
}

TEST(LearningControlClosedLoopTest, IsDeterministic) {
  const ClosedLoopConfig loop = SquareWaveLoop(3.0);
  const LoopResult a = RunFel(loop, true, Make("gd", "{alpha: 0.02}"));
  const LoopResult b = RunFel(loop, true, Make("gd", "{alpha: 0.02}"));
  EXPECT_EQ(a.trace.y, b.trace.y);
  EXPECT_EQ(a.trace.omega_comp, b.trace.omega_comp);
  EXPECT_TRUE(a.model == b.model);
  // Reset() and a second run of the same controller give the same result too.
  FeedbackErrorLearningController::Options o;
  FeedbackErrorLearningController c(o, BlankModel(3), Make("gd", "{alpha: 0.02}"));
  const Trace first = RunClosedLoop(loop, &c, 7);
  const Trace second = RunClosedLoop(loop, &c, 7);
  EXPECT_EQ(first.y, second.y);
  EXPECT_EQ(first.y, a.trace.y);
}

}  // namespace
}  // namespace nf
