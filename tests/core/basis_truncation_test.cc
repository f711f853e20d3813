// The truncated basis (nf/core/basis_truncation.h): tau = 0 is the exact normalised basis; tau > 0 drops
// only firing strengths below tau * the row's largest, renormalises the kept ones, reports the row's
// eps, and keeps |Y~ - Y| <= eps (max omega - min omega) with eps <= TruncationMassBound; for the product
// t-norm the row is the Kronecker product of TruncatedFactors, bit for bit. The eq. (35)
// epoch over the kept rules is the exact epoch at tau = 0 (bit for bit) and the step-by-step update of
// the truncated basis otherwise.
#include "nf/core/basis_truncation.h"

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

FuzzySystem Grid(const std::vector<int>& sets, MembershipShape shape, TNorm t_norm, double width,
                 unsigned seed) {
  return test::RandomGrid(sets, shape, t_norm, seed, width);
}

RowMatrixXd Points(int inputs, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);  // some beyond the universes (clamped)
  RowMatrixXd x(count, inputs);
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    for (int j = 0; j < inputs; ++j) x(k, j) = u(rng);
  }
  return x;
}

std::span<const double> Row(const RowMatrixXd& x, Eigen::Index k) {
  return std::span<const double>(x.row(k).data(), x.cols());
}

struct Case {
  std::vector<int> sets;
  MembershipShape shape;
  TNorm t_norm;
  double width;
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {{5, 5, 5, 5}, MembershipShape::kGaussian, TNorm::kProduct, 0.6},
      {{7, 11, 7}, MembershipShape::kGaussian, TNorm::kProduct, 0.6},  // the chapter's grid
      {{9, 6}, MembershipShape::kGaussian, TNorm::kProduct, 0.3},
      {{300, 3}, MembershipShape::kGaussian, TNorm::kProduct, 0.6},  // memberships that underflow
      {{12, 10}, MembershipShape::kTriangular, TNorm::kProduct, 0.6},
      {{6, 5, 4}, MembershipShape::kGaussian, TNorm::kMinimum, 0.6},
      {{12, 10}, MembershipShape::kTriangular, TNorm::kBoundedDifference, 0.6},
  };
  return cases;
}

class BasisTruncation : public ::testing::TestWithParam<int> {};

TEST_P(BasisTruncation, ZeroThresholdIsTheExactBasis) {
  const Case& c = Cases()[GetParam()];
  const FuzzySystem model = Grid(c.sets, c.shape, c.t_norm, c.width, 1);
  const RowMatrixXd x = Points(model.num_inputs(), 200, 2);
  SparseBasisRow row;
  Eigen::VectorXd phi, dense(model.num_rules());
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y = model.TruncatedBasis(Row(x, k), 0.0, &row);
    model.NormalizedBasis(Row(x, k), &phi);
    dense.setZero();
    for (std::size_t e = 0; e < row.rules.size(); ++e) {
      if (e > 0) {
        ASSERT_LT(row.rules[e - 1], row.rules[e]);
      }
      dense[row.rules[e]] = row.phi[e];
    }
    EXPECT_EQ(row.dropped_fraction, 0.0);
    for (int l = 0; l < model.num_rules(); ++l) {
      ASSERT_NEAR(dense[l], phi[l], 1e-14) << "point " << k << " rule " << l;
      if (phi[l] > 0.0) {
        ASSERT_GT(dense[l], 0.0) << "a rule that fires was dropped";
      }
    }
    ASSERT_NEAR(y, model.Evaluate(Row(x, k)), 1e-12 * (1.0 + std::abs(y))) << "point " << k;
  }
}

TEST_P(BasisTruncation, DropsOnlySmallFiringStrengthsWithinTheBound) {
  const Case& c = Cases()[GetParam()];
  const FuzzySystem model = Grid(c.sets, c.shape, c.t_norm, c.width, 3);
  const RowMatrixXd x = Points(model.num_inputs(), 200, 4);
  const Eigen::VectorXd& omega = model.conclusions();
  const double range = omega.maxCoeff() - omega.minCoeff();
  SparseBasisRow row;
  Eigen::VectorXd d;
  int dropped_rows = 0;
  for (double tau : {1e-6, 1e-3, 3e-2, 0.2}) {
    const double bound = TruncationMassBound(model, tau);
    EXPECT_GT(bound, 0.0);
    for (Eigen::Index k = 0; k < x.rows(); ++k) {
      const double y_trunc = model.TruncatedBasis(Row(x, k), tau, &row);
      const double sum = model.FiringStrengths(Row(x, k), &d);
      if (!(sum > 0.0) || sum < 1e-280) continue;  // empty or rescaled rows: checked by the exact test
      const double largest = d.maxCoeff();
      std::vector<char> kept(model.num_rules(), 0);
      double kept_mass = 0.0;
      for (int l : row.rules) {
        kept[l] = 1;
        kept_mass += d[l];
      }
      for (int l = 0; l < model.num_rules(); ++l) {
        if (!kept[l]) {
          ASSERT_LT(d[l], tau * largest) << "tau " << tau << " point " << k << " rule " << l;
        }
      }
      for (std::size_t e = 0; e < row.rules.size(); ++e) {
        ASSERT_NEAR(row.phi[e], d[row.rules[e]] / kept_mass, 1e-13);
      }
      const double eps = 1.0 - kept_mass / sum;
      ASSERT_NEAR(row.dropped_fraction, eps, 1e-12);
      ASSERT_LE(row.dropped_fraction, bound + 1e-15) << "tau " << tau << " point " << k;
      ASSERT_LE(std::abs(y_trunc - model.Evaluate(Row(x, k))), eps * range + 1e-12)
          << "tau " << tau << " point " << k;
      dropped_rows += eps > 0.0;
    }
  }
  EXPECT_GT(dropped_rows, 0);  // truncation was exercised
}

TEST_P(BasisTruncation, FactorsAreTheRowAndSizesItsLength) {
  const Case& c = Cases()[GetParam()];
  // Triangles also with feet at 0.3 spacings, with gaps between the sets (rows that fall back).
  const bool gaps = c.t_norm == TNorm::kProduct && c.shape == MembershipShape::kTriangular;
  const FuzzySystem grid = Grid(c.sets, c.shape, c.t_norm, c.width, 5);
  std::vector<FuzzySystem> models{grid};
  if (gaps) {
    std::vector<Partition> narrow = grid.inputs();
    for (Partition& p : narrow) {
      const int n = p.size();
      const double spacing = (p.hi - p.lo) / (n - 1);
      for (int i = 0; i < n; ++i) {
        const double center = p.lo + i * spacing;
        p.sets[i] = MembershipFunction::Triangular(center - 0.3 * spacing, center, center + 0.3 * spacing);
      }
    }
    models.emplace_back(narrow, "y", TNorm::kProduct);
  }
  int fallback_rows = 0;
  for (const FuzzySystem& model : models) {
    const RowMatrixXd x = Points(model.num_inputs(), 200, 6);
    SparseBasisRow row;
    FactoredBasisRow factors;
    for (double tau : {0.0, 1e-3, 0.2}) {
      for (Eigen::Index k = 0; k < x.rows(); ++k) {
        model.TruncatedBasis(Row(x, k), tau, &row);
        ASSERT_EQ(model.TruncatedRowSize(Row(x, k), tau), static_cast<int>(row.rules.size()));
        if (c.t_norm != TNorm::kProduct) continue;
        model.TruncatedFactors(Row(x, k), tau, &factors);
        if (factors.fallback_rule >= 0) {
          ++fallback_rows;
          ASSERT_EQ(row.rules, std::vector<int>{factors.fallback_rule});
          ASSERT_EQ(row.phi, std::vector<double>{1.0});
          continue;
        }
        // The Kronecker product of the factors, input after input, in the rules' order.
        std::vector<int> rules{0};
        std::vector<double> phi{1.0};
        int o = 0;
        for (int j = 0; j < model.num_inputs(); o += factors.counts[j], ++j) {
          int stride = 1;
          for (int i = j + 1; i < model.num_inputs(); ++i) stride *= model.input(i).size();
          std::vector<int> next_rules;
          std::vector<double> next_phi;
          for (std::size_t a = 0; a < rules.size(); ++a) {
            for (int t = 0; t < factors.counts[j]; ++t) {
              next_rules.push_back(rules[a] + factors.sets[o + t] * stride);
              next_phi.push_back(phi[a] * factors.values[o + t]);
            }
          }
          rules.swap(next_rules);
          phi.swap(next_phi);
        }
        ASSERT_EQ(rules, row.rules) << "tau " << tau << " point " << k;
        ASSERT_EQ(phi, row.phi) << "tau " << tau << " point " << k;  // the same products: the same bits
        ASSERT_EQ(factors.dropped_fraction, row.dropped_fraction);
      }
    }
  }
  if (gaps) {
    EXPECT_GT(fallback_rows, 0);  // the fallback row was exercised
  }
}

INSTANTIATE_TEST_SUITE_P(Grids, BasisTruncation, ::testing::Range(0, static_cast<int>(Cases().size())));

TEST(BasisTruncationBound, IsTheProductOfThePerInputBounds) {
  const FuzzySystem model = Grid({5, 3}, MembershipShape::kGaussian, TNorm::kProduct, 0.6, 1);
  EXPECT_EQ(TruncationMassBound(model, 0.0), 0.0);
  EXPECT_NEAR(TruncationMassBound(model, 0.01), 1.0 - (1.0 - 4 * 0.01) * (1.0 - 2 * 0.01), 1e-15);
  EXPECT_EQ(TruncationMassBound(model, 0.5), 1.0);
  const FuzzySystem minimum = Grid({5, 3}, MembershipShape::kGaussian, TNorm::kMinimum, 0.6, 1);
  EXPECT_NEAR(TruncationMassBound(minimum, 0.01), 14 * 0.01, 1e-15);
  EXPECT_TRUE(IsValidTruncation(0.0));
  EXPECT_FALSE(IsValidTruncation(1.0));
  EXPECT_FALSE(IsValidTruncation(-1e-9));
  EXPECT_FALSE(IsValidTruncation(std::nan("")));
}

TEST(TruncatedGradientEpoch, ZeroThresholdIsTheExactEpochBitForBit) {
  for (const std::vector<int>& sets : {std::vector<int>{7, 11, 7}, std::vector<int>{5, 5, 5, 5}}) {
    FuzzySystem exact = Grid(sets, MembershipShape::kGaussian, TNorm::kProduct, 0.6, 5);
    FuzzySystem truncated = exact;
    const RowMatrixXd x = Points(exact.num_inputs(), 300, 6);
    Eigen::VectorXd targets(x.rows());
    for (Eigen::Index k = 0; k < x.rows(); ++k) targets[k] = std::sin(2.0 * x(k, 0)) + x(k, 1);
    const double sse_exact = exact.OnlineGradientEpoch(x, targets, 0.8);
    const double sse = truncated.TruncatedGradientEpoch(x, targets, 0.8, 0.0);
    EXPECT_EQ(sse, sse_exact);
    for (int l = 0; l < exact.num_rules(); ++l) ASSERT_EQ(truncated.conclusions()[l], exact.conclusions()[l]);
  }
}

TEST(TruncatedGradientEpoch, IsTheStepByStepUpdateOfTheKeptRulesWithinTheBound) {
  FuzzySystem model = Grid({5, 5, 5, 5}, MembershipShape::kGaussian, TNorm::kProduct, 0.6, 7);
  FuzzySystem reference = model;
  const RowMatrixXd x = Points(model.num_inputs(), 300, 8);
  Eigen::VectorXd targets(x.rows());
  for (Eigen::Index k = 0; k < x.rows(); ++k) targets[k] = std::cos(x(k, 0) * x(k, 1)) - x(k, 2) * x(k, 3);
  const double tau = 1e-2, alpha = 0.8;
  // The reference: every step by hand from TruncatedBasis, checking the bound before it.
  SparseBasisRow row;
  double sse_reference = 0.0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y = reference.TruncatedBasis(Row(x, k), tau, &row);
    const Eigen::VectorXd& omega = reference.conclusions();
    ASSERT_LE(std::abs(y - reference.Evaluate(Row(x, k))),
              row.dropped_fraction * (omega.maxCoeff() - omega.minCoeff()) + 1e-12);
    ASSERT_LE(row.dropped_fraction, TruncationMassBound(reference, tau));
    sse_reference += (targets[k] - y) * (targets[k] - y);
    const double step = alpha * (targets[k] - y);
    reference.EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) {
      for (std::size_t e = 0; e < row.rules.size(); ++e) w[row.rules[e]] += step * row.phi[e];
    });
  }
  const double sse = model.TruncatedGradientEpoch(x, targets, alpha, tau);
  EXPECT_NEAR(sse, sse_reference, 1e-12 * sse_reference);
  for (int l = 0; l < model.num_rules(); ++l) {
    ASSERT_NEAR(model.conclusions()[l], reference.conclusions()[l], 1e-12) << "rule " << l;
  }
  // And it learns: a second epoch has a smaller a-priori error.
  EXPECT_LT(model.TruncatedGradientEpoch(x, targets, alpha, tau), sse);
}

}  // namespace
}  // namespace nf
