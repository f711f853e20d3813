// Three-input models with at most 8 sets of the last input evaluate their numerator as a contraction over
// the first input whose columns are dotted with the Kronecker product of the other two inputs'
// memberships (internal::KroneckerModel): in vector registers where the shape allows it (AVX-512), from
// memory otherwise, in lanes of 8 points in EvaluateBatch, and with the conclusions in padded rows (kept
// beside the model's own layout for the register kernels; the online gradient steps change them alone).
// Every one of these must agree with the rule-by-rule loop, and with each other bit for bit, on every
// shape: the register shapes at their limits (8 x 16 x 8 sets), the shapes just past them, and shapes
// with no Kronecker tail at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "nf/core/fuzzy_system.h"

namespace nf {
namespace {

struct Shape {
  int a, b, c;
};

// Shapes: the chapter's, the register limits, one past each limit (9 sets of the first input or 17 of
// the second: the tail from memory; 9 or 20 of the last: no tail, the general contraction), 1 rule per
// set of the first input, 1 to 4 sets of the last (2 to 8 sets of the second per vector, whole and
// partial last blocks), and fewer than 8 rules per set of the first with more than 8 sets of it (the
// memory path's short rows).
const Shape kShapes[] = {{7, 11, 7}, {8, 16, 8}, {8, 10, 8}, {8, 16, 5}, {9, 8, 8},  {9, 17, 8},
                         {3, 17, 4}, {2, 4, 9},  {2, 4, 20}, {8, 16, 1}, {8, 16, 2}, {8, 16, 3},
                         {3, 5, 2},  {2, 15, 4}, {6, 7, 1},  {5, 1, 1},  {1, 16, 5}, {4, 9, 1},
                         {6, 3, 3},  {7, 12, 7}, {9, 1, 3},  {10, 7, 1}};

FuzzySystem ShapedModel(const Shape& s, MembershipShape shape, bool irregular, double width_fraction,
                        std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int sizes[3] = {s.a, s.b, s.c};
  std::vector<Partition> inputs;
  for (int j = 0; j < 3; ++j) {
    const double lo = -2.0 + unit(*rng), hi = lo + 0.5 + 3.0 * unit(*rng);
    Partition p = Partition::Uniform("x" + std::to_string(j), lo, hi, sizes[j], shape, width_fraction);
    if (irregular) {
      for (MembershipFunction& f : p.sets) {
        f.width *= 0.7 + 0.6 * unit(*rng);
        f.width_right *= 0.7 + 0.6 * unit(*rng);
        f.height = 0.5 + 0.5 * unit(*rng);
      }
    }
    inputs.push_back(std::move(p));
  }
  FuzzySystem model(std::move(inputs), "y");
  model.EditConclusions([&](auto& w) {
    for (int l = 0; l < model.num_rules(); ++l) w[l] = 1000.0 * (2.0 * unit(*rng) - 1.0);
  });
  return model;
}

// Points inside the universe, and a quarter of the coordinates up to half a universe outside it.
RowMatrixXd Points(const FuzzySystem& model, int count, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RowMatrixXd x(count, 3);
  for (int p = 0; p < count; ++p) {
    for (int j = 0; j < 3; ++j) {
      const Partition& in = model.input(j);
      const double u = unit(*rng) < 0.25 ? 2.0 * unit(*rng) - 0.5 : unit(*rng);
      x(p, j) = in.lo + (in.hi - in.lo) * u;
    }
  }
  return x;
}

struct Variant {
  MembershipShape shape;
  bool irregular;
  double width_fraction;  // 0.01: memberships underflow between centres (the rescaled general path)
};

const Variant kVariants[] = {{MembershipShape::kGaussian, false, 0.6},
                             {MembershipShape::kGaussian, true, 0.6},
                             {MembershipShape::kGaussian, false, 0.01},
                             {MembershipShape::kTriangular, true, 1.0}};

TEST(KroneckerTailTest, EveryPathAgreesWithTheRuleLoopAndWithEachOther) {
  std::mt19937_64 rng(2024);
  for (const Shape& s : kShapes) {
    for (const Variant& v : kVariants) {
      const FuzzySystem model = ShapedModel(s, v.shape, v.irregular, v.width_fraction, &rng);
      const std::string where = std::to_string(s.a) + "x" + std::to_string(s.b) + "x" + std::to_string(s.c) +
                                " " + MembershipShapeToString(v.shape) + (v.irregular ? " irregular" : "") +
                                " width " + std::to_string(v.width_fraction);
      const RowMatrixXd x = Points(model, 45, &rng);
      const double scale = model.conclusions().cwiseAbs().maxCoeff();
      Eigen::VectorXd y(x.rows());
      EvaluationStats batch_stats, single_stats;
      model.EvaluateBatch(x, y, &batch_stats);
      for (int p = 0; p < x.rows(); ++p) {
        const std::span<const double> point(x.row(p).data(), 3);
        const double single = model.Evaluate(point, &single_stats);
        ASSERT_TRUE(std::isfinite(single)) << where;
        // (Where memberships underflow, the rule loop's products of subnormal numbers are the inaccurate
        // side: the rescaled paths are checked against each other only.)
        if (v.width_fraction > 0.1) {
          EXPECT_NEAR(single, model.EvaluateNaive(point), 1e-12 * scale) << where << " point " << p;
        }
        EXPECT_EQ(y[p], single) << where << " point " << p << ": batch and single-point paths differ";
      }
      EXPECT_EQ(batch_stats.evaluations, single_stats.evaluations) << where;
      EXPECT_EQ(batch_stats.clamped_inputs, single_stats.clamped_inputs) << where;
      EXPECT_EQ(batch_stats.rescaled_inputs, single_stats.rescaled_inputs) << where;
      EXPECT_GT(single_stats.clamped_inputs, 0) << where;
      if (v.width_fraction < 0.1 && v.shape == MembershipShape::kGaussian) {
        EXPECT_GT(single_stats.rescaled_inputs, 0) << where << ": the rescaled path was not exercised";
      }
    }
  }
}

TEST(KroneckerTailTest, EpochIsTheSameAsStepByStep) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Shape& s : kShapes) {
    for (const Variant& v : kVariants) {
      FuzzySystem epoch = ShapedModel(s, v.shape, v.irregular, v.width_fraction, &rng);
      FuzzySystem steps = epoch;
      const std::string where = std::to_string(s.a) + "x" + std::to_string(s.b) + "x" + std::to_string(s.c) +
                                " " + MembershipShapeToString(v.shape) + " width " +
                                std::to_string(v.width_fraction);
      const RowMatrixXd x = Points(epoch, 300, &rng);
      Eigen::VectorXd targets(x.rows());
      for (int k = 0; k < x.rows(); ++k) targets[k] = 1000.0 * (2.0 * unit(rng) - 1.0);
      targets[7] = std::numeric_limits<double>::infinity();  // a non-finite step changes nothing
      EvaluationStats epoch_stats, step_stats;
      const double sse = epoch.OnlineGradientEpoch(x, targets, 0.3, &epoch_stats);
      for (int k = 0; k < x.rows(); ++k) {
        steps.OnlineGradientStep(std::span<const double>(x.row(k).data(), 3), targets[k], 0.3, &step_stats);
      }
      EXPECT_TRUE(epoch == steps) << where << ": the conclusions differ";
      // However small sum d_l is (narrow sets between centres), the step's factors stay finite.
      EXPECT_TRUE(epoch.conclusions().allFinite()) << where;
      EXPECT_EQ(std::isinf(sse), true) << where << ": the infinite target's error belongs in the sum";
      EXPECT_EQ(epoch_stats.evaluations, step_stats.evaluations) << where;
      EXPECT_EQ(epoch_stats.clamped_inputs, step_stats.clamped_inputs) << where;
      EXPECT_EQ(epoch_stats.rescaled_inputs, step_stats.rescaled_inputs) << where;
      // The sum of squared errors of the finite targets.
      Eigen::VectorXd finite = targets;
      finite[7] = 0.0;
      FuzzySystem again = ShapedModel(s, v.shape, v.irregular, v.width_fraction, &rng);
      FuzzySystem again_steps = again;
      const double finite_sse = again.OnlineGradientEpoch(x, finite, 0.3);
      double finite_expected = 0.0;
      for (int k = 0; k < x.rows(); ++k) {
        const double y =
            again_steps.OnlineGradientStep(std::span<const double>(x.row(k).data(), 3), finite[k], 0.3);
        finite_expected += (finite[k] - y) * (finite[k] - y);
      }
      EXPECT_NEAR(finite_sse, finite_expected, 1e-12 * finite_expected) << where;
      EXPECT_TRUE(again == again_steps) << where;
    }
  }
}

// The padded rows the register kernels read follow every change of the conclusions: after each, Evaluate
// (padded rows) equals EvaluateBatch (the model's own layout) and a model given the same conclusions by
// set_conclusions, bit for bit.
TEST(KroneckerTailTest, PaddedConclusionsFollowEveryChange) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Shape& s : kShapes) {
    for (const MembershipShape set_shape : {MembershipShape::kGaussian, MembershipShape::kTriangular}) {
      FuzzySystem model = ShapedModel(s, set_shape, false, 0.6, &rng);
      const RowMatrixXd x = Points(model, 40, &rng);
      const std::string shape = std::to_string(s.a) + "x" + std::to_string(s.b) + "x" + std::to_string(s.c) +
                                " " + MembershipShapeToString(set_shape);
      // The batch first: it must bring the conclusions up to date itself.
      auto expect_coherent = [&](const std::string& after) {
        Eigen::VectorXd batch(x.rows());
        model.EvaluateBatch(x, batch);
        FuzzySystem fresh(model.inputs(), model.output_name(), model.t_norm());
        fresh.set_conclusions(model.conclusions());
        for (int k = 0; k < x.rows(); ++k) {
          const std::span<const double> xk(x.row(k).data(), 3);
          const double y = model.Evaluate(xk);
          ASSERT_EQ(std::bit_cast<std::uint64_t>(y), std::bit_cast<std::uint64_t>(batch[k]))
              << shape << " after " << after << ", point " << k;
          ASSERT_EQ(std::bit_cast<std::uint64_t>(y), std::bit_cast<std::uint64_t>(fresh.Evaluate(xk)))
              << shape << " after " << after << ", point " << k;
        }
      };
      expect_coherent("construction");
      model.EditConclusions([&](auto& w) {
        for (Eigen::Index l = 0; l < w.size(); l += 3) w[l] = 500.0 * unit(rng);
      });
      expect_coherent("EditConclusions");
      model.EditConclusions([&](auto& w) {
        w[0] += 1.0;
        model.Evaluate(std::span<const double>(x.row(0).data(), 3));  // brings the padded rows up to date
        w[w.size() - 1] += 2.0;                                       // ... which this puts behind again
      });
      expect_coherent("EditConclusions with an evaluation inside");
      model.set_conclusions(Eigen::VectorXd::LinSpaced(model.num_rules(), -300.0, 700.0));
      expect_coherent("set_conclusions");
      for (int k = 0; k < x.rows(); ++k)
        model.OnlineGradientStep(std::span<const double>(x.row(k).data(), 3), 1000.0 * unit(rng), 0.4);
      expect_coherent("OnlineGradientStep");
      for (int k = 0; k < x.rows(); ++k)
        model.OnlineGradientStep(std::span<const double>(x.row(k).data(), 3), 1000.0 * unit(rng), 0.4);
      // Const calls on two threads at once, one on the model and one on a copy it makes, where one of the
      // model's two copies of the conclusions is behind (AVX-512): both see the same, current values.
      auto expect_race_free = [&](const std::string& after) {
        const FuzzySystem& shared = model;
        Eigen::VectorXd seen[2];
        Eigen::VectorXd batch[2] = {Eigen::VectorXd(x.rows()), Eigen::VectorXd(x.rows())};
        std::vector<double> single[2];
        std::thread threads[2];
        for (int t = 0; t < 2; ++t) {
          threads[t] = std::thread([&, t] {
            const FuzzySystem* m = &shared;
            std::optional<FuzzySystem> copy;
            if (t == 1) m = &copy.emplace(shared);
            for (int k = 0; k < x.rows(); ++k)
              single[t].push_back(m->Evaluate(std::span<const double>(x.row(k).data(), 3)));
            m->EvaluateBatch(x, batch[t]);
            seen[t] = m->conclusions();
          });
        }
        for (std::thread& thread : threads) thread.join();
        for (int t = 0; t < 2; ++t) {
          ASSERT_TRUE(seen[t] == model.conclusions()) << shape << " after " << after << ", thread " << t;
          ASSERT_TRUE(batch[t] == batch[0]) << shape << " after " << after << ", thread " << t;
          for (int k = 0; k < x.rows(); ++k) {
            ASSERT_EQ(std::bit_cast<std::uint64_t>(single[t][k]), std::bit_cast<std::uint64_t>(batch[0][k]))
                << shape << " after " << after << ", thread " << t << ", point " << k;
          }
        }
      };
      expect_race_free("OnlineGradientStep");
      model.EditConclusions([&](auto& w) { w *= 0.5; });
      expect_race_free("EditConclusions");
      Eigen::VectorXd targets(x.rows());
      for (int k = 0; k < x.rows(); ++k) targets[k] = 1000.0 * unit(rng);
      model.OnlineGradientEpoch(x, targets, 0.4);
      expect_coherent("OnlineGradientEpoch");
      Partition moved = model.input(1);
      moved.sets[0].center +=
          0.25 * (moved.sets.size() > 1 ? moved.sets[1].center - moved.sets[0].center : 0.1);
      model.SetPartition(1, moved);
      expect_coherent("SetPartition");
      model.set_t_norm(TNorm::kMinimum);  // OnlineGradientStep's dense path
      model.OnlineGradientStep(std::span<const double>(x.row(0).data(), 3), 900.0, 0.4);
      model.set_t_norm(TNorm::kProduct);
      expect_coherent("OnlineGradientStep with the minimum t-norm");
      {
        // A move takes both copies and the record of which is behind; the moved-from model stays usable.
        const std::span<const double> x0(x.row(0).data(), 3);
        FuzzySystem donor = model, stepped = model;
        donor.OnlineGradientStep(x0, 900.0, 0.4);
        stepped.OnlineGradientStep(x0, 900.0, 0.4);
        FuzzySystem taker = std::move(donor);
        EXPECT_TRUE(taker == stepped) << shape;
        donor.conclusions();  // NOLINT(bugprone-use-after-move): valid, unspecified
      }
      FuzzySystem copy = ShapedModel(s, MembershipShape::kGaussian, false, 0.6, &rng);
      copy = model;
      copy.OnlineGradientStep(std::span<const double>(x.row(1).data(), 3), -900.0, 0.4);
      std::swap(copy, model);
      expect_coherent("copy assignment and a step on the copy");
    }
  }
}

}  // namespace
}  // namespace nf
