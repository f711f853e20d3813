#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include "nf/identification/rls_learner.h"

#include <gtest/gtest.h>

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
