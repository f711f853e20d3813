#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include "nf/identification/rls_learner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "identification/test_problems.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

TEST(RlsLearner, OnePassApproachesTheBatchSolution) {
  const Dataset data = testing::TargetData(400, 5, 0.05);
  FuzzySystem rls_model = testing::StartSystem(), ls_model = testing::StartSystem();
  RlsLearner::Options options;
  options.forgetting_factor = 1.0;
  options.initial_covariance = 1e6;
  const LearnerSummary summary = RlsLearner(options).Fit(data, &rls_model);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  LsConclusionsLearner::Options ls;
  ls.regularization = 0.0;
  LsConclusionsLearner(ls).Fit(data, &ls_model);
  // Without forgetting, RLS from P = delta I is ridge regression with weight 1/delta: nearly the batch LS.
  EXPECT_NEAR(HalfMeanSquaredError(rls_model, data), HalfMeanSquaredError(ls_model, data), 1e-4);
}

TEST(RlsLearner, UpdateUsesTheAprioriErrorAndResets) {
  FuzzySystem model = testing::StartSystem();
  RlsLearner learner;
  const std::vector<double> x = {0.2, 0.7};
  const double target = 3.0;
  double previous = std::abs(target - model.Evaluate(x));
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(learner.Update(x, target - model.Evaluate(x), &model));
    const double error = std::abs(target - model.Evaluate(x));
    EXPECT_LE(error, previous + 1e-12);
    previous = error;
  }
  EXPECT_LT(previous, 0.01);
  learner.ResetOnlineState();
  EXPECT_TRUE(learner.Update(x, 0.0, &model));
  EXPECT_FALSE(learner.Update(x, std::nan(""), &model));
}

// A long stretch of one constant input, then a new input, outputs with measurement noise of sd 0.05:
// the Fig. 13 / square-wave plateau pattern.
Dataset PlateauThenNewInput(int plateau, int after) {
  const FuzzySystem target = testing::TargetSystem();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  Dataset d;
  d.input_names = {"a", "b"};
  d.output_name = "y";
  d.inputs.resize(plateau + after, 2);
  d.outputs.resize(plateau + after);
  for (int k = 0; k < plateau + after; ++k) {
    const double t = k - plateau;  // after the plateau: a slow sweep across the universe
    const std::vector<double> x = k < plateau
                                      ? std::vector<double>{0.2 + 1e-4 * noise(rng), 0.7}
                                      : std::vector<double>{std::sin(0.01 * t), 1.0 + std::cos(0.013 * t)};
    d.inputs(k, 0) = x[0];
    d.inputs(k, 1) = x[1];
    d.outputs[k] = target.Evaluate(x) + noise(rng);
  }
  return d;
}

TEST(RlsLearner, DefaultsStayBoundedAfterALongConstantInput) {
  // 20,000 samples at one input (lambda^-20000 = e^20 of windup without a bound), then a new input.
  const Dataset data = PlateauThenNewInput(20000, 2000);
  const double range = data.outputs.cwiseAbs().maxCoeff();
  FuzzySystem bounded = testing::StartSystem();
  const LearnerSummary summary = RlsLearner().Fit(data, &bounded);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  const double bounded_max = bounded.conclusions().cwiseAbs().maxCoeff();
  EXPECT_LE(bounded_max, 3.0 * range);
  // It still learns: the plateau's input and the end of the sweep are fitted to within the noise.
  const int last = data.num_samples() - 1;
  EXPECT_NEAR(
      bounded.Evaluate(std::vector<double>{data.inputs(0, 0), data.inputs(0, 1)}), data.outputs[0], 0.2);
  EXPECT_NEAR(bounded.Evaluate(std::vector<double>{data.inputs(last, 0), data.inputs(last, 1)}),
              data.outputs[last],
              0.2);
}

TEST(RlsLearner, InvalidForgettingFactorFails) {
  RlsLearner::Options options;
  options.forgetting_factor = 1.5;
  FuzzySystem model = testing::StartSystem();
  const LearnerSummary summary = RlsLearner(options).Fit(testing::TargetData(10), &model);
  EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
  EXPECT_NE(summary.message.find("forgetting_factor"), std::string::npos) << summary.message;
}

}  // namespace
}  // namespace nf
