#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include "nf/identification/nlopt_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlopt.hpp>
#include <set>

#include "identification/test_problems.h"
#include "nf/identification/callbacks.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

// The target's partitions with widened sets: the optimum (the target) is reachable.
FuzzySystem Perturbed() {
  FuzzySystem model = testing::StartSystem();
  for (int j = 0; j < 2; ++j) {
    Partition p = model.input(j);
    for (auto& s : p.sets) s.width *= 1.5;
    model.SetPartition(j, p);
  }
  return model;
}

TEST(NloptLearner, EncodeDecodeRoundTripsAndKeepsCentresOrdered) {
  const FuzzySystem model = testing::TargetSystem();
  NloptLearner learner;
  const std::vector<double> theta = learner.Encode(model);
  std::vector<double> lower, upper;
  learner.Bounds(model, &lower, &upper);
  ASSERT_EQ(theta.size(), lower.size());
  for (size_t i = 0; i < theta.size(); ++i) {
    EXPECT_GE(theta[i], lower[i]);
    EXPECT_LE(theta[i], upper[i]);
  }
  FuzzySystem decoded = model;
  const Dataset data = testing::TargetData(50);
  learner.Objective(theta, data, model.conclusions(), 1e-6, &decoded, nullptr);
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < model.input(j).size(); ++i) {
      EXPECT_NEAR(decoded.input(j).sets[i].center, model.input(j).sets[i].center, 1e-12);
      EXPECT_NEAR(decoded.input(j).sets[i].width, model.input(j).sets[i].width, 1e-12);
    }
  }
  // Any point of the box decodes to ordered centres inside the universe.
  std::vector<double> mid(theta.size());
  for (size_t i = 0; i < mid.size(); ++i) mid[i] = lower[i] + 0.37 * (upper[i] - lower[i]);
  EXPECT_TRUE(std::isfinite(learner.Objective(mid, data, model.conclusions(), 1e-6, &decoded, nullptr)));
  for (const auto& p : decoded.inputs()) {
    std::string error;
    EXPECT_TRUE(p.IsValid(&error)) << error;
    EXPECT_GE(p.sets.front().center, p.lo);
    EXPECT_LE(p.sets.back().center, p.hi);
  }
}

TEST(NloptLearner, EnvelopeGradientMatchesFiniteDifferences) {
  const Dataset data = testing::TargetData(80);
  FuzzySystem model = Perturbed();
  NloptLearner learner;
  std::vector<double> theta = learner.Encode(model), lower, upper;
  learner.Bounds(model, &lower, &upper);
  for (size_t i = 0; i < theta.size(); ++i)
    theta[i] = lower[i] + (0.3 + 0.05 * (i % 5)) * (upper[i] - lower[i]);
  const Eigen::VectorXd reference = Eigen::VectorXd::Zero(model.num_rules());
  std::vector<double> gradient;
  FuzzySystem work = model;
  learner.Objective(theta, data, reference, 1e-4, &work, &gradient);
  for (size_t i = 0; i < theta.size(); ++i) {
    const double h = 1e-6 * (upper[i] - lower[i]);
    std::vector<double> plus = theta, minus = theta;
    plus[i] += h;
    minus[i] -= h;
    const double fd = (learner.Objective(plus, data, reference, 1e-4, &work, nullptr) -
                       learner.Objective(minus, data, reference, 1e-4, &work, nullptr)) /
                      (2 * h);
    EXPECT_NEAR(gradient[i], fd, 1e-5 * (1.0 + std::abs(fd))) << "parameter " << i;
  }
}

TEST(NloptLearner, EveryAlgorithmLowersTheCostWithinItsBudget) {
  const Dataset data = testing::TargetData(150);
  for (const auto& [value, algorithm] : EnumNames(NloptAlgorithm{})) {
    FuzzySystem model = Perturbed();
    NloptLearner::Options options;
    options.algorithm = value;
    options.max_evaluations = 60;
    const LearnerSummary summary = NloptLearner(options).Fit(data, &model);
    ASSERT_TRUE(summary.IsSolutionUsable()) << algorithm << ": " << summary.message;
    EXPECT_LT(summary.final_cost, summary.initial_cost) << algorithm;
    EXPECT_LE(summary.iterations, 60 + 2) << algorithm;
    for (const auto& p : model.inputs()) {
      std::string error;
      EXPECT_TRUE(p.IsValid(&error)) << algorithm << ": " << error;
    }
  }
}

class StopAfter : public LearnerCallback {
 public:
  explicit StopAfter(int n) : n_(n) {}
  bool OnIteration(const IterationInfo& info) override { return info.iteration >= n_; }

 private:
  int n_;
};

TEST(NloptLearner, ForcedStopKeepsTheBestPoint) {
  const Dataset data = testing::TargetData(100);
  FuzzySystem model = Perturbed();
  StopAfter stop(5);
  const LearnerSummary summary = NloptLearner().Fit(data, &model, {&stop});
  EXPECT_EQ(summary.termination_type, TerminationType::kUserSuccess) << summary.message;
  EXPECT_EQ(summary.iterations, 5);
  EXPECT_LE(summary.final_cost, summary.initial_cost);
}

// NLopt reports a roundoff-limited run by throwing nlopt::roundoff_limited out of optimize(); a callback
// raising it inside the objective produces exactly that outcome.
class RoundoffAfter : public LearnerCallback {
 public:
  explicit RoundoffAfter(int n) : n_(n) {}
  bool OnIteration(const IterationInfo& info) override {
    if (info.iteration >= n_) throw nlopt::roundoff_limited();
    return false;
  }

 private:
  int n_;
};

TEST(NloptLearner, RoundoffLimitedKeepsTheBestPoint) {
  const Dataset data = testing::TargetData(100);
  FuzzySystem model = Perturbed();
  RoundoffAfter roundoff(8);
  const LearnerSummary summary = NloptLearner().Fit(data, &model, {&roundoff});
  EXPECT_EQ(summary.termination_type, TerminationType::kNoConvergence) << summary.message;
  EXPECT_NE(summary.message.find("roundoff"), std::string::npos) << summary.message;
  ASSERT_EQ(summary.cost_history.size(), 8u);
  // The model is the best of the 8 evaluated points.
  const double best = *std::min_element(summary.cost_history.begin(), summary.cost_history.end());
  NloptLearner learner;
  const double lambda = NloptLearner::Options{}.regularization * MeanBasisEnergy(Perturbed(), data);
  FuzzySystem check = model;
  EXPECT_NEAR(
      learner.Objective(learner.Encode(model), data, Perturbed().conclusions(), lambda, &check, nullptr),
      best,
      1e-9 * best);
}

// The budget is far below what convergence takes on any machine (thousands of evaluations on 20,000
// samples), so that the time budget, not roundoff, ends the run however fast the host is.
TEST(NloptLearner, TimeBudgetStopsWithTheBestPoint) {
  const Dataset data = testing::TargetData(20000);
  FuzzySystem model = Perturbed();
  NloptLearner::Options options;
  options.max_evaluations = 1000000;
  options.relative_tolerance = 0.0;
  options.max_seconds = 0.01;
  const LearnerSummary summary = NloptLearner(options).Fit(data, &model);
  EXPECT_EQ(summary.termination_type, TerminationType::kNoConvergence) << summary.message;
  EXPECT_EQ(summary.message, "time budget reached");
  EXPECT_LT(summary.iterations, 1000000);
  EXPECT_LE(summary.final_cost, summary.initial_cost);
}

TEST(NloptLearner, UnknownAlgorithmIsRejected) {
  YamlReader options(YAML::Load("{algorithm: LN_MAGIC}"), "nlopt.yaml");
  try {
    CreateLearner("nlopt", &options);
    FAIL() << "LN_MAGIC accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nlopt.yaml:1:13: key 'algorithm' = 'LN_MAGIC': expected one of: "), std::string::npos)
        << what;
    EXPECT_NE(what.find("LN_BOBYQA"), std::string::npos) << what;
  }
}

// The names are NLopt's own and the map to nlopt_algorithm is one to one.
TEST(NloptLearner, AlgorithmNamesAreNloptsAndTheMapIsBijective) {
  std::set<int> seen;
  for (const auto& [value, name] : EnumNames(NloptAlgorithm{})) {
    const nlopt_algorithm a = ToNloptAlgorithm(value);
    EXPECT_STREQ(nlopt_algorithm_to_string(a), name);
    EXPECT_TRUE(seen.insert(static_cast<int>(a)).second) << name;
    NloptAlgorithm back = NloptAlgorithm::kLnSbplx;
    ASSERT_TRUE(FromString(name, &back));
    EXPECT_EQ(back, value);
  }
}

}  // namespace
}  // namespace nf
