#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
// The learners' building blocks on a model known only through TunableModel's pure virtual members: a
// test-only model that delegates those to a FuzzySystem and keeps every default (no RegressorFactors, no
// fused steps, generic batch members). What the learners compute on it must match what they compute on
// the FuzzySystem itself (its factored and fused paths), so that a new model type needs only the
// interface.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include "identification/test_problems.h"
#include "nf/core/check.h"
#include "nf/core/tunable_model.h"
#include "nf/identification/fuzzy_residuals.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/metrics.h"
#include "nf/identification/online_learner.h"

namespace nf {
namespace {

class InterfaceOnlyModel final : public TunableModel {
 public:
  explicit InterfaceOnlyModel(FuzzySystem model) : model_(std::move(model)) {}
  int num_inputs() const override { return model_.num_inputs(); }
  int num_rules() const override { return model_.num_rules(); }
  std::vector<std::string> input_names() const override { return model_.input_names(); }
  int FirstNonGaussianInput() const override { return model_.FirstNonGaussianInput(); }
  double Output(std::span<const double> x) const override { return model_.Output(x); }
  double Regressor(std::span<const double> x, Eigen::VectorXd* r) const override {
    return model_.Regressor(x, r);
  }
  double BlockGradient(std::span<const double> x, ParameterBlock block, Eigen::VectorXd* g) const override {
    return model_.BlockGradient(x, block, g);
  }
  int ParameterBlockSize(ParameterBlock block) const override { return model_.ParameterBlockSize(block); }
  Eigen::VectorXd GetParameterBlock(ParameterBlock block) const override {
    return model_.GetParameterBlock(block);
  }
  const Eigen::VectorXd& Consequents() const override { return model_.Consequents(); }
  std::vector<PremiseScale> PremiseScales() const override { return model_.PremiseScales(); }
  void SetParameterBlock(ParameterBlock block, const Eigen::Ref<const Eigen::VectorXd>& values) override {
    model_.SetParameterBlock(block, values);
  }
  std::unique_ptr<TunableModel> Clone() const override { return std::make_unique<InterfaceOnlyModel>(model_); }

 private:
  FuzzySystem model_;
};

double MaxAbs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

TEST(TunableModelLearners, NormalEquationsWithoutFactorsMatchTheFactoredPath) {
  const Dataset data = testing::TargetData(300);
  const FuzzySystem model = testing::StartSystem();
  const InterfaceOnlyModel generic(model);
  FactoredRegressors factors;
  ASSERT_TRUE(model.RegressorFactors(data.inputs, &factors));
  ASSERT_FALSE(generic.RegressorFactors(data.inputs, &factors));
  const Eigen::VectorXd reference = Eigen::VectorXd::Zero(model.num_rules());
  Eigen::VectorXd a, b;
  ASSERT_TRUE(SolveConclusionsNormalEquations(model, data, Eigen::VectorXd(), 1e-4, reference, &a));
  ASSERT_TRUE(SolveConclusionsNormalEquations(generic, data, Eigen::VectorXd(), 1e-4, reference, &b));
  EXPECT_LT(MaxAbs(a - b), 1e-8 * (1.0 + MaxAbs(a)));
  EXPECT_NEAR(MeanBasisEnergy(model, data), MeanBasisEnergy(generic, data), 1e-14);
}

TEST(TunableModelLearners, FactorsMultiplyToTheRegressor) {
  const Dataset data = testing::TargetData(50);
  const FuzzySystem model = testing::StartSystem();
  FactoredRegressors f;
  ASSERT_TRUE(model.RegressorFactors(data.inputs, &f));
  ASSERT_EQ(f.sizes.size(), 2u);
  for (int k = 0; k < data.num_samples(); ++k) {
    ASSERT_TRUE(f.factored[k]);
    Eigen::VectorXd r;
    model.Regressor(std::span<const double>(data.inputs.row(k).data(), 2), &r);
    for (int a = 0; a < f.sizes[0]; ++a) {
      for (int b = 0; b < f.sizes[1]; ++b) {
        EXPECT_NEAR(f.factors(k, f.offsets[0] + a) * f.factors(k, f.offsets[1] + b), r[a * f.sizes[1] + b], 1e-14);
      }
    }
  }
  FuzzySystem minimum = model;
  minimum.set_t_norm(TNorm::kMinimum);
  EXPECT_FALSE(minimum.RegressorFactors(data.inputs, &f));
}

TEST(TunableModelLearners, GenericEq35EpochAndBatchOutputMatchTheModelsKernels) {
  const Dataset data = testing::TargetData(200);
  FuzzySystem model = testing::StartSystem();
  InterfaceOnlyModel generic(model);
  const double sse_model = model.ConsequentGradientEpoch(data.inputs, data.outputs, 0.5);
  const double sse_generic = generic.ConsequentGradientEpoch(data.inputs, data.outputs, 0.5);
  EXPECT_NEAR(sse_model, sse_generic, 1e-9 * sse_model);
  EXPECT_LT(MaxAbs(model.Consequents() - generic.Consequents()), 1e-10 * (1.0 + MaxAbs(model.Consequents())));
  EXPECT_NEAR(HalfMeanSquaredError(model, data), HalfMeanSquaredError(generic, data),
              1e-10 * HalfMeanSquaredError(model, data));
}

// Residuals and Jacobian (all blocks side by side) of `cost` at `parameters`.
void EvaluateAll(const ceres::CostFunction& cost, const double* const* parameters, Eigen::VectorXd* r,
                 RowMatrixXd* jacobian) {
  const int n = cost.num_residuals();
  std::vector<RowMatrixXd> blocks;
  std::vector<double*> pointers;
  for (int size : cost.parameter_block_sizes()) blocks.emplace_back(n, size);
  for (auto& b : blocks) pointers.push_back(b.data());
  r->resize(n);
  ASSERT_TRUE(cost.Evaluate(parameters, r->data(), pointers.data()));
  int columns = 0;
  for (const auto& b : blocks) columns += static_cast<int>(b.cols());
  jacobian->resize(n, columns);
  for (std::size_t b = 0, column = 0; b < blocks.size(); column += blocks[b].cols(), ++b) {
    jacobian->middleCols(column, blocks[b].cols()) = blocks[b];
  }
}

// Both residual forms of ls_widths and lm on the interface alone (the generic BlockGradients, and the
// normal equations without RegressorFactors) against the same on the model's kernels: the sample rows
// entry by entry; the square-root form by what Ceres takes from it (cost, J'r, J'J), as its factor's
// smallest pivots follow rounding.
TEST(TunableModelLearners, ResidualBlocksOnTheInterfaceMatchTheModel) {
  const Dataset data = testing::TargetData(40);
  FuzzySystem model = testing::StartSystem();
  model.SetParameterBlock(ParameterBlock::kConsequents, Eigen::VectorXd::LinSpaced(model.num_rules(), -1, 1));
  const std::vector<ParameterBlock> blocks = {
      ParameterBlock::kConsequents, ParameterBlock::kWidths, ParameterBlock::kCenters};
  FuzzySystem work_a = model;
  InterfaceOnlyModel work_b(model);
  std::vector<std::vector<double>> values;
  for (ParameterBlock block : blocks) {
    const Eigen::VectorXd v = model.GetParameterBlock(block);
    values.emplace_back(v.data(), v.data() + v.size());
  }
  const double* parameters[] = {values[0].data(), values[1].data(), values[2].data()};
  Eigen::VectorXd ra, rb;
  RowMatrixXd ja, jb;
  EvaluateAll(TunableModelResiduals(&work_a, &data, 0, 40, blocks), parameters, &ra, &ja);
  EvaluateAll(TunableModelResiduals(&work_b, &data, 0, 40, blocks), parameters, &rb, &jb);
  EXPECT_LT((ra - rb).cwiseAbs().maxCoeff(), 1e-14);
  for (Eigen::Index i = 0; i < ja.rows(); ++i) {
    for (Eigen::Index c = 0; c < ja.cols(); ++c) {
      EXPECT_NEAR(ja(i, c), jb(i, c), 1e-12 * (1.0 + std::abs(ja(i, c)))) << i << " " << c;
    }
  }
  EvaluateAll(CompressedResiduals(&work_a, &data, blocks), parameters, &ra, &ja);
  EvaluateAll(CompressedResiduals(&work_b, &data, blocks), parameters, &rb, &jb);
  EXPECT_NEAR(ra.squaredNorm(), rb.squaredNorm(), 1e-12 * ra.squaredNorm());
  const Eigen::VectorXd ga = ja.transpose() * ra, gb = jb.transpose() * rb;
  EXPECT_LT((ga - gb).cwiseAbs().maxCoeff(), 1e-10 * ga.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd ha = ja.transpose() * ja, hb = jb.transpose() * jb;
  EXPECT_LT((ha - hb).cwiseAbs().maxCoeff(), 1e-10 * ha.cwiseAbs().maxCoeff());
}

TEST(TunableModelLearners, GridInitialisersRefuseAModelThatIsNotAGrid) {
  const Dataset data = testing::TargetData(30);
  InterfaceOnlyModel generic(testing::StartSystem());
  const Eigen::VectorXd before = generic.Consequents();
  for (const std::string name : {"cluster", "wang_mendel"}) {
    std::unique_ptr<Learner> learner = CreateLearner(name);
    try {
      learner->Fit(data, &generic);
      ADD_FAILURE() << name << " fitted a model that is not a grid";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("learner '" + name + "' initialises grid models (FuzzySystem) only"),
                std::string::npos)
          << message;
    }
    EXPECT_EQ(generic.Consequents(), before);
  }
  FuzzySystem grid = testing::StartSystem();
  EXPECT_TRUE(CreateLearner("cluster")->Fit(data, &grid).IsSolutionUsable());
}

TEST(TunableModelLearners, LmOnTheInterfaceMatchesLmOnTheModel) {
  const Dataset data = testing::TargetData(120);
  FuzzySystem model = testing::StartSystem();
  InterfaceOnlyModel generic(model);
  const LearnerSummary a = CreateLearner("lm")->Fit(data, &model);
  const LearnerSummary b = CreateLearner("lm")->Fit(data, &generic);
  ASSERT_TRUE(a.IsSolutionUsable()) << a.message;
  ASSERT_TRUE(b.IsSolutionUsable()) << b.message;
  EXPECT_LT(a.final_cost, a.initial_cost);
  EXPECT_EQ(a.iterations, b.iterations);
  for (ParameterBlock block :
       {ParameterBlock::kConsequents, ParameterBlock::kCenters, ParameterBlock::kWidths}) {
    const Eigen::VectorXd pa = model.GetParameterBlock(block), pb = generic.GetParameterBlock(block);
    EXPECT_LT(MaxAbs(pa - pb), 1e-9 * (1.0 + MaxAbs(pa))) << ToString(block);
  }
}

// The control step of eq. (37) through TunableModel's generic default matches FuzzySystem's fused kernel
// (three inputs, product t-norm, uniform Gaussian grids) step after step, the bound included.
TEST(TunableModelLearners, GenericControlStepMatchesTheFusedKernel) {
  FuzzySystem model({Partition::Uniform("a", 0.0, 1.0, 5, MembershipShape::kGaussian),
                     Partition::Uniform("b", -1.0, 1.0, 4, MembershipShape::kGaussian),
                     Partition::Uniform("c", 0.0, 2.0, 3, MembershipShape::kGaussian)},
                    "y");
  InterfaceOnlyModel generic(model);
  std::unique_ptr<OnlineLearner> fused_gd = CreateOnlineLearner("gd"), generic_gd = CreateOnlineLearner("gd");
  std::vector<double> x = {0.1, -0.5, 0.3}, x_next(3);
  int applied = 0, refused = 0;
  for (int k = 0; k < 200; ++k) {
    x_next = {0.5 + 0.45 * std::sin(0.1 * k), 0.9 * std::cos(0.07 * k), 1.0 + 0.9 * std::sin(0.05 * k)};
    OnlineStep step;
    step.x = x;
    step.x_next = x_next;
    step.error = 3.0 * std::sin(0.2 * k);
    step.max_abs_conclusion = 1.5;
    const OnlineStepResult f = fused_gd->UpdateThenPredict(step, &model);
    const OnlineStepResult g = generic_gd->UpdateThenPredict(step, &generic);
    ASSERT_EQ(f.outcome, g.outcome) << "step " << k;
    applied += f.outcome == OnlineStepResult::Outcome::kApplied;
    refused += f.outcome == OnlineStepResult::Outcome::kOutOfBound;
    EXPECT_NEAR(f.prediction, g.prediction, 1e-12 * (1.0 + std::abs(f.prediction))) << "step " << k;
    ASSERT_LT(MaxAbs(model.Consequents() - generic.Consequents()), 1e-12) << "step " << k;
    x = x_next;
  }
  EXPECT_GT(applied, 0);
  EXPECT_GT(refused, 0);  // the bound was reached: both paths refused the same steps
}

}  // namespace
}  // namespace nf
