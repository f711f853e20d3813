// The eq. (35) epoch on threads (FuzzySystem::OnlineGradientEpoch's `threads`): the steps stay
// sequential, each step's contraction with the first input's memberships and its rank-1 update are
// shared among the threads over ranges of the rules, and the conclusions, the returned sum of squared
// errors and the evaluation counts are those of one thread and of OnlineGradientStep row by row, bit
// for bit, on models wide enough to be shared (internal::kMinThreadedColumns rules per thread after the
// first input) and on one too narrow to be.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "nf/core/fuzzy_system.h"

namespace nf {
namespace {

// A grid with sets[j] sets of input j on [-1, 1] (Gaussian, or triangular for the inputs in
// `triangular`), random conclusions.
FuzzySystem Grid(const std::vector<int>& sets, const std::vector<int>& triangular = {}) {
  std::vector<Partition> inputs;
  for (std::size_t j = 0; j < sets.size(); ++j) {
    bool tri = false;
    for (int t : triangular) tri = tri || t == static_cast<int>(j);
    inputs.push_back(Partition::Uniform("x" + std::to_string(j), -1.0, 1.0, sets[j],
                                        tri ? MembershipShape::kTriangular : MembershipShape::kGaussian));
  }
  FuzzySystem model(inputs, "y");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd omega(model.num_rules());
  for (Eigen::Index l = 0; l < omega.size(); ++l) omega[l] = u(rng);
  model.set_conclusions(omega);
  return model;
}

// n points in [-1.2, 1.2]^m (some outside the universe: clamped) and targets, one of them NaN (a step
// that is not finite, skipped) and one infinite.
void Samples(int m, int n, RowMatrixXd* x, Eigen::VectorXd* targets) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  x->resize(n, m);
  targets->resize(n);
  for (int k = 0; k < n; ++k) {
    double y = 0.0;
    for (int j = 0; j < m; ++j) {
      (*x)(k, j) = u(rng);
      y += std::sin(3.0 * (*x)(k, j));
    }
    (*targets)[k] = y;
  }
  (*targets)[n / 3] = std::numeric_limits<double>::quiet_NaN();
  (*targets)[n / 2] = std::numeric_limits<double>::infinity();
}

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

struct Case {
  std::vector<int> sets, triangular;
};

class ThreadedEpoch : public ::testing::TestWithParam<Case> {};

TEST_P(ThreadedEpoch, SameBitsOnEveryThreadCountAsStepByStep) {
  const Case c = GetParam();
  const FuzzySystem start = Grid(c.sets, c.triangular);
  RowMatrixXd x;
  Eigen::VectorXd targets;
  Samples(static_cast<int>(c.sets.size()), 61, &x, &targets);

  FuzzySystem by_step = start;
  EvaluationStats step_stats;
  double step_sse = 0.0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y = by_step.OnlineGradientStep(std::span<const double>(x.row(k).data(), x.cols()), targets[k],
                                                0.3, &step_stats);
    step_sse += (targets[k] - y) * (targets[k] - y);
  }
  ASSERT_FALSE(SameBits(by_step.conclusions(), start.conclusions()));
  for (int threads : {1, 2, 3}) {
    FuzzySystem model = start;
    EvaluationStats stats;
    const double sse = model.OnlineGradientEpoch(x, targets, 0.3, &stats, threads);
    EXPECT_TRUE(SameBits(model.conclusions(), by_step.conclusions())) << threads << " threads";
    EXPECT_EQ(std::bit_cast<std::uint64_t>(sse), std::bit_cast<std::uint64_t>(step_sse)) << threads;
    EXPECT_EQ(stats.evaluations, step_stats.evaluations);
    EXPECT_EQ(stats.clamped_inputs, step_stats.clamped_inputs);
    EXPECT_EQ(stats.rescaled_inputs, step_stats.rescaled_inputs);
    EXPECT_EQ(stats.empty_firing, step_stats.empty_firing);
    // Through the model interface, as gd calls it.
    FuzzySystem tunable = start;
    static_cast<TunableModel&>(tunable).ConsequentGradientEpoch(x, targets, 0.3, threads);
    EXPECT_TRUE(SameBits(tunable.conclusions(), by_step.conclusions())) << threads << " threads";
  }
  // Each step sees the previous one's conclusions: the same epoch on a model whose conclusions are
  // updated only at the end (every sample at the start's conclusions) differs.
  FuzzySystem frozen = start;
  Eigen::VectorXd sum = start.conclusions();
  Eigen::VectorXd phi;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y = start.NormalizedBasis(std::span<const double>(x.row(k).data(), x.cols()), &phi);
    const double step = 0.3 * (targets[k] - y);
    if (std::isfinite(step)) sum += step * phi;
  }
  frozen.set_conclusions(sum);
  EXPECT_FALSE(SameBits(frozen.conclusions(), by_step.conclusions()));
}

// 13,000 rules after the first input (3 ranges of whole vectors and a partial last one on 3 threads),
// the same with a triangular input (the general membership path), and 2,048 (one range: not shared).
INSTANTIATE_TEST_SUITE_P(Models, ThreadedEpoch,
                         ::testing::Values(Case{{3, 10, 10, 10, 13}, {}}, Case{{3, 10, 10, 10, 13}, {2}},
                                           Case{{4, 8, 8, 8, 4}, {}}));

}  // namespace
}  // namespace nf
