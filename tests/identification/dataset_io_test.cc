#include "nf/identification/dataset_io.h"

#include <gtest/gtest.h>

#include "nf/core/check.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

CsvTable Table() {
  return CsvTable::Parse("u,y\n1,10\n2,20\n3,30\n4,40\n5,50\n", "t.csv");
}

TEST(DatasetIo, LaggedInputsDropTheFirstRows) {
  const Dataset d = MakeDataset(Table(), {"u", "y@1", "u@2"}, "y");
  ASSERT_EQ(d.num_samples(), 3);
  EXPECT_EQ(d.input_names, (std::vector<std::string>{"u", "y_lag1", "u_lag2"}));  // identifiers
  // Sample 0 is row 2 (0-based): u = 3, y@1 = 20, u@2 = 1, y = 30.
  EXPECT_EQ(d.inputs(0, 0), 3.0);
  EXPECT_EQ(d.inputs(0, 1), 20.0);
  EXPECT_EQ(d.inputs(0, 2), 1.0);
  EXPECT_EQ(d.outputs[0], 30.0);
  EXPECT_EQ(d.outputs[2], 50.0);
}

TEST(DatasetIo, BadNamesAreInputErrors) {
  EXPECT_THROW(ParseLaggedName("y@-1"), InputError);
  EXPECT_THROW(ParseLaggedName("y@x"), InputError);
  EXPECT_THROW(ParseLaggedName("@2"), InputError);
  EXPECT_EQ(ParseLaggedName("y@12").lag, 12);
  EXPECT_THROW(MakeDataset(Table(), {"v"}, "y"), InputError);
  EXPECT_THROW(MakeDataset(Table(), {"u@9"}, "y"), InputError);
  EXPECT_THROW(MakeDataset(Table(), {"u"}, "y@1"), InputError);
}

TEST(DatasetIo, SplitIsSeededAndComplete) {
  Dataset d = MakeDataset(CsvTable::Parse("u,y\n1,1\n2,2\n3,3\n4,4\n5,5\n6,6\n7,7\n8,8\n9,9\n10,10\n", "s"), {"u"}, "y");
  auto [train, test] = SplitDataset(d, 0.7, 42);
  EXPECT_EQ(train.num_samples(), 7);
  EXPECT_EQ(test.num_samples(), 3);
  EXPECT_DOUBLE_EQ(train.outputs.sum() + test.outputs.sum(), 55.0);
  auto [train2, test2] = SplitDataset(d, 0.7, 42);
  EXPECT_EQ(train.outputs, train2.outputs);
  auto [head, tail] = SplitDataset(d, 0.7, 42, false);
  EXPECT_EQ(head.outputs[6], 7.0);
  EXPECT_EQ(tail.outputs[0], 8.0);
  EXPECT_THROW(SplitDataset(d, 1.0, 1), InputError);
}

TEST(DatasetIo, UniversesAndPartitions) {
  const Dataset d = MakeDataset(Table(), {"u", "y@1"}, "y");
  const auto u = UniversesFromData(d);
  EXPECT_EQ(u[0], std::make_pair(2.0, 5.0));
  EXPECT_EQ(u[1], std::make_pair(10.0, 40.0));
  const auto parts = UniformPartitions(d.input_names, {3, 4}, u, MembershipShape::kGaussian, 0.6);
  EXPECT_EQ(parts[1].size(), 4);
  EXPECT_EQ(parts[1].name, "y_lag1");
  EXPECT_THROW(UniformPartitions(d.input_names, {3}, u, MembershipShape::kGaussian, 0.6), InputError);
}

TEST(DatasetIo, FreeRunFeedsBackPredictionsOfTheOutput) {
  // y(t) = Y(y(t-1)) with Y the identity: one-step predictions repeat the previous measurement, the
  // free run repeats its own first prediction.
  FuzzySystem model({Partition::Uniform("y_lag1", 0.0, 100.0, 2, MembershipShape::kTriangular)}, "y");
  model.set_conclusions((Eigen::VectorXd(2) << 0.0, 100.0).finished());  // Y(x) = x on [0, 100]
  int first = -1;
  const Eigen::VectorXd one_step = PredictOnTable(model, Table(), &first);
  EXPECT_EQ(first, 1);
  EXPECT_TRUE(std::isnan(one_step[0]));
  EXPECT_NEAR(one_step[2], 20.0, 1e-12);  // the measured y of row 1
  const Eigen::VectorXd free_run = SimulateFreeRun(model, Table());
  // Row 1 needs row 0 (before the first predicted row): data, 10. Then it feeds back: 10, 10, 10.
  EXPECT_NEAR(free_run[1], 10.0, 1e-12);
  EXPECT_NEAR(free_run[4], 10.0, 1e-12);
}

TEST(DatasetIo, ModelInputNamesResolveToLaggedColumns) {
  const CsvTable t = Table();
  EXPECT_EQ(ResolveModelInput("y_lag3", t).column, "y");
  EXPECT_EQ(ResolveModelInput("y_lag3", t).lag, 3);
  EXPECT_EQ(ResolveModelInput("u", t).lag, 0);
  EXPECT_THROW(ResolveModelInput("w_lag1", t), InputError);
  EXPECT_EQ(LaggedInputIdentifier("CO2@4"), "CO2_lag4");
  EXPECT_EQ(LaggedInputIdentifier("CO2@0"), "CO2");
}

TEST(Metrics, KnownValues) {
  const Eigen::VectorXd y = (Eigen::VectorXd(4) << 0.0, 1.0, 2.0, 3.0).finished();
  const Eigen::VectorXd p = (Eigen::VectorXd(4) << 0.0, 1.0, 2.0, 5.0).finished();
  const FitMetrics m = ComputeMetrics(y, p);
  EXPECT_DOUBLE_EQ(m.rmse, 1.0);
  EXPECT_DOUBLE_EQ(m.nrmse_percent, 100.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.max_abs_error, 2.0);
  EXPECT_DOUBLE_EQ(m.r2, 1.0 - 4.0 / 5.0);
}

TEST(Metrics, CoverageCountsRulesWithoutData) {
  FuzzySystem model({Partition::Uniform("u", 0.0, 10.0, 3, MembershipShape::kTriangular)}, "y");
  Dataset d = MakeDataset(CsvTable::Parse("u,y\n0,1\n0.5,1\n1,1\n", "c"), {"u"}, "y");
  const CoverageDiagnostics c = ComputeCoverage(model, d);
  EXPECT_NEAR(c.firing_sums[0], 1.0 + 0.9 + 0.8, 1e-12);
  EXPECT_NEAR(c.firing_sums[1], 0.3, 1e-12);
  EXPECT_EQ(c.firing_sums[2], 0.0);
  EXPECT_EQ(c.num_sparse_rules, 2);
  EXPECT_EQ(c.num_empty_rules, 1);
  EXPECT_EQ(c.ToJson()["num_sparse_rules"], 2);
}

}  // namespace
}  // namespace nf
