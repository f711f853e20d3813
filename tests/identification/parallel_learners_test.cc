// The learners' work on two cores: the normal equations' assembly (SolveConclusionsNormalEquations),
// ls_conclusions and gd's batch mode give the same bits on 1, 2 and 3 threads (fixed chunks of samples,
// sums added in chunk order).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "identification/test_problems.h"
#include "nf/core/fuzzy_system.h"
#include "nf/identification/gradient_descent_learner.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// A three-input grid (5 x 4 x 3 sets) and samples of a smooth function, more than four chunks of them.
FuzzySystem ThreeInputModel(TNorm t_norm) {
  return FuzzySystem({Partition::Uniform("a", -1.0, 1.0, 5), Partition::Uniform("b", 0.0, 2.0, 4),
                      Partition::Uniform("c", 0.0, 1.0, 3)},
                     "y", t_norm);
}

Dataset ThreeInputData(int n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Dataset d;
  d.input_names = {"a", "b", "c"};
  d.output_name = "y";
  d.inputs.resize(n, 3);
  d.outputs.resize(n);
  for (int k = 0; k < n; ++k) {
    d.inputs(k, 0) = -1.2 + 2.4 * unit(rng);
    d.inputs(k, 1) = 2.0 * unit(rng);
    d.inputs(k, 2) = unit(rng);
    d.outputs[k] = std::sin(3.0 * d.inputs(k, 0)) * d.inputs(k, 1) + std::exp(d.inputs(k, 2)) * 1e3;
  }
  return d;
}

TEST(ParallelLearners, NormalEquationsGiveTheSameBitsOnAnyNumberOfThreads) {
  const int n = 4 * kNormalEquationsChunk + 123;
  const Dataset data = ThreeInputData(n);
  Eigen::VectorXd weights(n);
  for (int k = 0; k < n; ++k) weights[k] = 0.5 + std::abs(std::cos(0.1 * k));
  // The product t-norm (the separable assembly) and the minimum (every sample a rank update).
  for (TNorm t_norm : {TNorm::kProduct, TNorm::kMinimum}) {
    const FuzzySystem model = ThreeInputModel(t_norm);
    const Eigen::VectorXd reference = Eigen::VectorXd::Zero(model.num_rules());
    for (const Eigen::VectorXd& w : {Eigen::VectorXd(), weights}) {
      Eigen::VectorXd one;
      ASSERT_TRUE(SolveConclusionsNormalEquations(model, data, w, 1e-6, reference, &one, 1));
      ASSERT_TRUE(one.allFinite());
      for (int threads : {2, 3}) {
        Eigen::VectorXd many;
        ASSERT_TRUE(SolveConclusionsNormalEquations(model, data, w, 1e-6, reference, &many, threads));
        EXPECT_TRUE(SameBits(one, many)) << "t-norm " << static_cast<int>(t_norm) << ", weighted "
                                         << (w.size() > 0) << ", threads " << threads
                                         << ", max difference " << (one - many).cwiseAbs().maxCoeff();
      }
    }
  }
}

TEST(ParallelLearners, NormalEquationsOfOneChunkAreThoseOfTheWholeData) {
  // Within one chunk the sums are formed as before the chunks, sample block after sample block; the
  // fit also reproduces the target system, so the chunked path solves the right equations.
  const Dataset small = testing::TargetData(kNormalEquationsChunk);
  const Dataset large = testing::TargetData(5 * kNormalEquationsChunk, 9);
  const FuzzySystem start = testing::StartSystem(), target = testing::TargetSystem();
  for (const Dataset* data : {&small, &large}) {
    Eigen::VectorXd omega;
    ASSERT_TRUE(SolveConclusionsNormalEquations(start, *data, Eigen::VectorXd(), 0.0,
                                                Eigen::VectorXd::Zero(start.num_rules()), &omega, 2));
    EXPECT_LT((omega - target.conclusions()).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(ParallelLearners, LsConclusionsAndGdBatchGiveTheSameBitsOnAnyNumberOfThreads) {
  const Dataset data = ThreeInputData(3 * kBatchGradientChunk + 17);
  const FuzzySystem start = ThreeInputModel(TNorm::kProduct);
  LsConclusionsLearner::Options ls_options;
  ls_options.loss = RobustLoss::kHuber;  // IRLS: several assemblies with weights
  ls_options.loss_scale = 50.0;
  ls_options.max_iterations = 4;
  GradientDescentLearner::Options gd_options;
  gd_options.mode = GdMode::kBatch;
  gd_options.max_epochs = 5;
  gd_options.alpha = 0.5;
  LsConclusionsLearner ls(ls_options);
  GradientDescentLearner gd(gd_options);
  for (Learner* learner : {static_cast<Learner*>(&ls), static_cast<Learner*>(&gd)}) {
    FuzzySystem one = start;
    const LearnerSummary s1 = learner->Fit(data, &one, {}, 1);
    ASSERT_TRUE(s1.IsSolutionUsable()) << s1.message;
    EXPECT_LT(s1.final_cost, s1.initial_cost);
    for (int threads : {2, 3}) {
      FuzzySystem many = start;
      const LearnerSummary s = learner->Fit(data, &many, {}, threads);
      EXPECT_TRUE(SameBits(one.conclusions(), many.conclusions()))
          << learner->name() << ", threads " << threads;
      EXPECT_EQ(s.iterations, s1.iterations);
      ASSERT_EQ(s.cost_history.size(), s1.cost_history.size());
      for (std::size_t i = 0; i < s.cost_history.size(); ++i) EXPECT_EQ(s.cost_history[i], s1.cost_history[i]);
      EXPECT_EQ(s.initial_cost, s1.initial_cost);
      EXPECT_EQ(s.final_cost, s1.final_cost);
    }
  }
}

TEST(ParallelLearners, MetricsGiveTheSameBitsOnAnyNumberOfThreads) {
  const Dataset data = ThreeInputData(2000);
  FuzzySystem model = ThreeInputModel(TNorm::kProduct);
  model.EditConclusions([&](auto& w) {
    for (int l = 0; l < model.num_rules(); ++l) w[l] = 100.0 * std::cos(l);
  });
  Eigen::VectorXd one, many;
  const FitMetrics m1 = EvaluateModel(model, data, &one, 1);
  const FitMetrics m2 = EvaluateModel(model, data, &many, 2);
  EXPECT_TRUE(SameBits(one, many));
  EXPECT_EQ(m1.rmse, m2.rmse);
  EXPECT_EQ(HalfMeanSquaredError(model, data, 1), HalfMeanSquaredError(model, data, 2));
}

}  // namespace
}  // namespace nf
