#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include "nf/identification/gradient_descent_learner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/test_problems.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

// One epoch over two samples in order, by hand with eq. (35) and phi = d / sum d from the core.
TEST(GradientDescentLearner, OneSequentialEpochIsEquation35) {
  FuzzySystem model = testing::StartSystem();
  model.EditConclusions([&](auto& w) { w.setLinSpaced(-1.0, 2.0); });
  Dataset data = testing::TargetData(2);
  FuzzySystem expected = model;
  const double alpha = 0.8;
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd phi;
    const std::vector<double> x = {data.inputs(k, 0), data.inputs(k, 1)};
    const double y_hat = expected.NormalizedBasis(x, &phi);
    expected.EditConclusions([&](auto& w) { w -= alpha * (y_hat - data.outputs[k]) * phi; });
  }
  GradientDescentLearner::Options options;
  options.max_epochs = 1;
  GradientDescentLearner gd(options);
  const LearnerSummary summary = gd.Fit(data, &model);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_EQ(summary.iterations, 1);
  for (int l = 0; l < model.num_rules(); ++l) {
    EXPECT_NEAR(model.conclusions()[l], expected.conclusions()[l], 1e-12) << "rule " << l;
  }
}

TEST(GradientDescentLearner, ChapterDefaultsAreK50Alpha08) {
  const GradientDescentLearner::Options options;
  EXPECT_EQ(options.max_epochs, 50);
  EXPECT_DOUBLE_EQ(options.alpha, 0.8);
  EXPECT_EQ(options.mode, GdMode::kSequential);
}

TEST(GradientDescentLearner, EveryModeLowersTheCost) {
  const Dataset data = testing::TargetData(200);
  for (const GdMode m : {GdMode::kSequential, GdMode::kShuffled, GdMode::kBatch}) {
    const std::string mode = ToString(m);
    FuzzySystem model = testing::StartSystem();
    GradientDescentLearner::Options options;
    options.mode = m;
    if (mode == "batch") options.alpha = 4.0;
    GradientDescentLearner gd(options);
    const LearnerSummary summary = gd.Fit(data, &model);
    ASSERT_TRUE(summary.IsSolutionUsable()) << mode << ": " << summary.message;
    EXPECT_LT(summary.final_cost, (mode == "batch" ? 0.5 : 0.2) * summary.initial_cost) << mode;
    EXPECT_EQ(static_cast<int>(summary.cost_history.size()), 50) << mode;
    EXPECT_DOUBLE_EQ(summary.final_cost, HalfMeanSquaredError(model, data)) << mode;
  }
}

TEST(GradientDescentLearner, ShuffledSeedChangesTheOrder) {
  const Dataset data = testing::TargetData(100);
  auto fit = [&](std::uint64_t seed) {
    FuzzySystem model = testing::StartSystem();
    GradientDescentLearner::Options options;
    options.mode = GdMode::kShuffled;
    options.max_epochs = 3;
    options.seed = seed;
    GradientDescentLearner(options).Fit(data, &model);
    return model;
  };
  EXPECT_TRUE(fit(1) == fit(1));
  EXPECT_FALSE(fit(1) == fit(2));
}

TEST(GradientDescentLearner, DivergenceFailsAndLeavesTheModel) {
  const Dataset data = testing::TargetData(50);
  FuzzySystem model = testing::StartSystem();
  GradientDescentLearner::Options options;
  options.mode = GdMode::kBatch;
  options.alpha = 1e305;
  options.max_epochs = 20;
  const FuzzySystem before = model;
  const LearnerSummary summary = GradientDescentLearner(options).Fit(data, &model);
  EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
  EXPECT_TRUE(model == before);
}

TEST(GradientDescentLearner, UpdateIsOneEquation35Step) {
  FuzzySystem model = testing::StartSystem();
  GradientDescentLearner gd;
  const std::vector<double> x = {0.1, 1.2};
  Eigen::VectorXd phi;
  model.NormalizedBasis(x, &phi);
  ASSERT_TRUE(gd.Update(x, 2.0, &model));
  for (int l = 0; l < model.num_rules(); ++l) EXPECT_NEAR(model.conclusions()[l], 0.8 * 2.0 * phi[l], 1e-15);
  EXPECT_FALSE(gd.Update(x, std::numeric_limits<double>::infinity(), &model));
}

TEST(GradientDescentLearner, InvalidModeIsRejected) {
  YamlReader options(YAML::Load("{mode: random}"), "gd.yaml");
  try {
    CreateLearner("gd", &options);
    FAIL() << "mode random accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::MatchesRegex(
                              "gd\\.yaml:1:8: key 'mode' = 'random': expected one of: sequential, shuffled, batch"))
        << e.what();
  }
}

TEST(GradientDescentLearner, ModeNamesRoundTrip) {
  for (const auto& entry : EnumNames(GdMode{})) {
    GdMode mode = GdMode::kBatch;
    ASSERT_TRUE(FromString(entry.name, &mode)) << entry.name;
    EXPECT_EQ(mode, entry.value);
    EXPECT_EQ(ToString(mode), entry.name);
  }
  GdMode mode = GdMode::kShuffled;
  EXPECT_FALSE(FromString("random", &mode));
  EXPECT_EQ(mode, GdMode::kShuffled);
}

}  // namespace
}  // namespace nf
