// The two-core primitives (nf/core/parallel.h) and batch evaluation on threads (ParallelOutputBatch):
// every item once, commits in item order, and the same bits for 1, 2 and 3 threads.
#include "nf/core/parallel.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "core/random_models.h"
#include "core/random_rule_base.h"
#include "nf/core/linear_model.h"
#include "nf/core/tunable_model.h"

namespace nf {
namespace {

TEST(Parallel, EveryIndexRunsOnceForAnyNumberOfThreads) {
  for (int threads : {0, 1, 2, 3, 8}) {
    std::vector<int> hits(17, 0);
    ParallelFor(17, threads, [&](int i) { ++hits[i]; });
    for (int h : hits) EXPECT_EQ(h, 1) << "threads " << threads;
  }
  EXPECT_GE(ResolveJobs(0), 1);
  EXPECT_EQ(ResolveJobs(3), 3);
  EXPECT_EQ(WorkerCount(0, 4), 1);
  EXPECT_EQ(WorkerCount(3, 8), 3);
  EXPECT_EQ(WorkerCount(100, 2), 2);
}

// A sum of values of very different magnitudes, whose rounding depends on the order of the additions:
// each item's partial sum kept in its worker's slot, the partials added by commit.
double OrderedSum(int items, int threads, std::vector<int>* order) {
  const int workers = WorkerCount(items, threads);
  std::vector<double> slot(workers, 0.0);
  double total = 0.0;
  ParallelForInOrder(
      items, threads,
      [&](int i, int worker) {
        EXPECT_GE(worker, 0);
        EXPECT_LT(worker, workers);
        double s = 0.0;
        for (int k = 0; k < 100; ++k) s += std::ldexp(1.0 + 1e-3 * k, (i * 37 + k * 11) % 60 - 30);
        slot[worker] = s;
      },
      [&](int i, int worker) {
        order->push_back(i);
        total += slot[worker];
      });
  return total;
}

TEST(Parallel, InOrderCommitsInItemOrderAndGivesTheSameBitsOnAnyNumberOfThreads) {
  std::vector<int> order1;
  const double one = OrderedSum(50, 1, &order1);
  for (int threads : {2, 3, 8}) {
    std::vector<int> order;
    const double many = OrderedSum(50, threads, &order);
    EXPECT_EQ(std::memcmp(&one, &many, sizeof(double)), 0) << "threads " << threads;
    ASSERT_EQ(order.size(), 50u);
    for (int i = 0; i < 50; ++i) EXPECT_EQ(order[i], i) << "threads " << threads;
  }
  std::vector<int> none;
  EXPECT_EQ(OrderedSum(0, 2, &none), 0.0);
  EXPECT_TRUE(none.empty());
}

RowMatrixXd RandomRows(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-6.0, 6.0);  // beyond the universes too (clamping)
  RowMatrixXd x(rows, cols);
  for (int k = 0; k < rows; ++k) {
    for (int j = 0; j < cols; ++j) x(k, j) = unit(rng);
  }
  return x;
}

// ParallelOutputBatch on 1, 2 and 3 threads: the same bits; for models evaluated row by row also those
// of one OutputBatch call.
void ExpectSameBitsOnAnyThreads(const TunableModel& model, int rows, bool equals_one_call) {
  const RowMatrixXd x = RandomRows(rows, model.num_inputs(), 7);
  Eigen::VectorXd whole(rows), one(rows);
  model.OutputBatch(x, whole);
  ParallelOutputBatch(model, x, one, 1);
  if (equals_one_call) {
    EXPECT_EQ(std::memcmp(whole.data(), one.data(), sizeof(double) * rows), 0);
  }
  for (int threads : {2, 3}) {
    Eigen::VectorXd many = Eigen::VectorXd::Constant(rows, -1.0);
    ParallelOutputBatch(model, x, many, threads);
    for (int k = 0; k < rows; ++k) {
      ASSERT_EQ(one[k], many[k]) << "row " << k << ", threads " << threads;
    }
    EXPECT_EQ(std::memcmp(one.data(), many.data(), sizeof(double) * rows), 0);
  }
}

TEST(ParallelOutputBatch, GridModelsGiveTheSameBitsOnAnyNumberOfThreads) {
  std::mt19937_64 rng(11);
  // The chapter's shape (7 x 11 x 7 Gaussian sets, product: the lane kernels), then other t-norms and
  // shapes (the point-by-point path).
  const FuzzySystem chapter({Partition::Uniform("y_ref", 0.0, 0.2, 7), Partition::Uniform("y", 0.0, 0.2, 11),
                             Partition::Uniform("v", -0.5, 0.5, 7)},
                            "omega");
  FuzzySystem weighted = chapter;
  weighted.EditConclusions([&](auto& w) {
    for (int l = 0; l < weighted.num_rules(); ++l) w[l] = std::sin(0.37 * l) * 1000.0;
  });
  ExpectSameBitsOnAnyThreads(weighted, 2 * kOutputBatchBlockRows + 77, true);
  for (TNorm t_norm : {TNorm::kProduct, TNorm::kMinimum, TNorm::kBoundedDifference}) {
    for (MembershipShape shape : {MembershipShape::kGaussian, MembershipShape::kTriangular}) {
      test::RandomModelOptions o;
      o.t_norm = t_norm;
      o.shape = shape;
      o.uniform = false;
      const FuzzySystem model = test::RandomModel(o, &rng);
      SCOPED_TRACE(::testing::Message() << "t-norm " << static_cast<int>(t_norm) << ", shape "
                                        << static_cast<int>(shape));
      ExpectSameBitsOnAnyThreads(model, 3 * kOutputBatchBlockRows + 5, true);
    }
  }
}

TEST(ParallelOutputBatch, RuleBaseAndLinearModelsGiveTheSameBitsOnAnyNumberOfThreads) {
  std::mt19937_64 rng(12);
  for (bool scatter : {false, true}) {
    for (int order : {0, 1}) {
      test::RandomRuleBaseOptions o;
      o.scatter = scatter;
      o.order = order;
      o.mixed = true;
      o.max_sets = 4;
      const RuleBaseModel model = test::RandomRuleBase(o, &rng);
      SCOPED_TRACE(::testing::Message() << "scatter " << scatter << ", order " << order);
      ExpectSameBitsOnAnyThreads(model, 2 * kOutputBatchBlockRows + 300, true);
    }
  }
  Eigen::VectorXd a(3);
  a << 0.3, -1.7, 2.9;
  const LinearModel linear({"a", "b", "c"}, "y", 0.25, a);
  ExpectSameBitsOnAnyThreads(linear, 2 * kOutputBatchBlockRows + 3, false);
}

TEST(ParallelOutputBatch, FewerRowsThanABlockAndNoRows) {
  const FuzzySystem model({Partition::Uniform("a", 0.0, 1.0, 3), Partition::Uniform("b", 0.0, 1.0, 4)}, "y");
  ExpectSameBitsOnAnyThreads(model, 5, true);
  const RowMatrixXd x(0, 2);
  Eigen::VectorXd y(0);
  ParallelOutputBatch(model, x, y, 2);
  EXPECT_EQ(y.size(), 0);
}

}  // namespace
}  // namespace nf
