// Skipping the sets whose membership is exactly 0: FuzzySystem::AccumulateFiringStrengths equals the
// sums of the dense FiringStrengths, and the contraction that skips the rows of zero membership
// (single-point Evaluate) equals the batch path's contraction of every row and the naive sum.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/random_models.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/partition.h"

namespace nf {
namespace {

FuzzySystem Grid(const std::vector<int>& sets, MembershipShape shape, TNorm t_norm, unsigned seed) {
  return test::RandomGrid(sets, shape, t_norm, seed);
}

std::vector<std::vector<double>> Points(int inputs, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);  // some beyond the universes (clamped)
  std::vector<std::vector<double>> points(count, std::vector<double>(inputs));
  for (auto& p : points) {
    for (double& v : p) v = u(rng);
  }
  return points;
}

struct Case {
  std::vector<int> sets;
  MembershipShape shape;
  TNorm t_norm;
};

class SparseFiring : public ::testing::TestWithParam<int> {};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {{400, 3}, MembershipShape::kGaussian, TNorm::kProduct},     // input 0 underflows far from x
      {{3, 300}, MembershipShape::kGaussian, TNorm::kProduct},     // the last input does
      {{120, 4, 9}, MembershipShape::kGaussian, TNorm::kProduct},  // three inputs, no Kronecker path
      {{7, 11, 7}, MembershipShape::kGaussian, TNorm::kProduct},   // the chapter's grid: no zeros
      {{30, 25}, MembershipShape::kTriangular, TNorm::kProduct},   // compact supports
      {{30, 25}, MembershipShape::kTriangular, TNorm::kMinimum},
      {{30, 25}, MembershipShape::kTriangular, TNorm::kBoundedDifference},
      {{200}, MembershipShape::kGaussian, TNorm::kProduct},  // one input
  };
  return cases;
}

TEST_P(SparseFiring, AccumulatedStrengthsEqualTheDenseSumsExactly) {
  const Case& c = Cases()[GetParam()];
  const FuzzySystem model = Grid(c.sets, c.shape, c.t_norm, 1);
  const int rules = model.num_rules();
  Eigen::VectorXd dense_sums = Eigen::VectorXd::Zero(rules), dense_weighted = dense_sums;
  Eigen::VectorXd sums = dense_sums, weighted = dense_sums, unweighted_only = dense_sums, d;
  int zeros = 0;
  double weight = -1.5;
  for (const auto& x : Points(model.num_inputs(), 150, 2)) {
    model.FiringStrengths(x, &d);
    zeros += static_cast<int>((d.array() == 0.0).count());
    for (int l = 0; l < rules; ++l) {
      dense_sums[l] += d[l];
      dense_weighted[l] += weight * d[l];
    }
    model.AccumulateFiringStrengths(x, weight, weighted.data(), sums.data());
    model.AccumulateFiringStrengths(x, weight, nullptr, unweighted_only.data());
    weight += 0.37;
  }
  for (int l = 0; l < rules; ++l) {
    ASSERT_EQ(sums[l], dense_sums[l]) << "rule " << l;
    ASSERT_EQ(weighted[l], dense_weighted[l]) << "rule " << l;
    ASSERT_EQ(unweighted_only[l], dense_sums[l]) << "rule " << l;
  }
  if (c.sets != std::vector<int>{7, 11, 7}) {
    EXPECT_GT(zeros, 0);  // the skipping was exercised
  }
}

TEST_P(SparseFiring, SinglePointEvaluationEqualsTheBatchAndTheNaiveSum) {
  const Case& c = Cases()[GetParam()];
  const FuzzySystem model = Grid(c.sets, c.shape, c.t_norm, 3);
  const auto points = Points(model.num_inputs(), 100, 4);
  RowMatrixXd x(points.size(), model.num_inputs());
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int j = 0; j < model.num_inputs(); ++j) x(k, j) = points[k][j];
  }
  Eigen::VectorXd batch(points.size());
  model.EvaluateBatch(x, batch);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double y = model.Evaluate(points[k]);
    ASSERT_EQ(y, batch[k]) << "point " << k;
    EXPECT_NEAR(y, model.EvaluateNaive(points[k]), 1e-12 * (1.0 + std::abs(y))) << "point " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Grids, SparseFiring, ::testing::Range(0, static_cast<int>(Cases().size())));

}  // namespace
}  // namespace nf
