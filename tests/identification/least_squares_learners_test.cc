#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include "nf/identification/least_squares_learners.h"

#include <ceres/gradient_checker.h>
#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <span>
#include <string>

#include "identification/test_problems.h"
#include "nf/identification/cluster_learner.h"
#include "nf/identification/fuzzy_residuals.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

// An independent solve: the dense basis matrix from FuzzySystem::NormalizedBasis, normal equations
// formed explicitly and solved by a column-pivoting QR.
Eigen::VectorXd ReferenceSolve(const FuzzySystem& model, const Dataset& data, double lambda,
                               const Eigen::VectorXd& reference) {
  const int n = data.num_samples(), r = model.num_rules();
  Eigen::MatrixXd phi(n, r);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd row;
    model.NormalizedBasis(std::vector<double>{data.inputs(k, 0), data.inputs(k, 1)}, &row);
    phi.row(k) = row.transpose();
  }
  Eigen::MatrixXd a = phi.transpose() * phi / n;
  const double absolute = lambda * a.trace() / r;  // the documented relative scale
  a += absolute * Eigen::MatrixXd::Identity(r, r);
  Eigen::VectorXd b = phi.transpose() * data.outputs / n + absolute * reference;
  return a.colPivHouseholderQr().solve(b);
}

TEST(LsConclusions, MatchesIndependentNormalEquationsSolve) {
  const Dataset data = testing::TargetData(400, 3, 0.1);
  for (const double lambda : {0.0, 1e-6, 1e-2}) {
    FuzzySystem model = testing::StartSystem();
    model.EditConclusions([&](auto& w) { w.setConstant(0.5); });
    const Eigen::VectorXd reference = model.conclusions();
    LsConclusionsLearner::Options options;
    options.regularization = lambda;
    const LearnerSummary summary = LsConclusionsLearner(options).Fit(data, &model);
    ASSERT_EQ(summary.termination_type, TerminationType::kConvergence) << summary.message;
    const Eigen::VectorXd expected = ReferenceSolve(model, data, lambda, reference);
    EXPECT_LT((model.conclusions() - expected).cwiseAbs().maxCoeff(), 1e-8) << "lambda " << lambda;
  }
}

TEST(LsConclusions, RecoversTheKnownOptimum) {
  const Dataset data = testing::TargetData(300);
  FuzzySystem model = testing::StartSystem();
  LsConclusionsLearner::Options options;
  options.regularization = 0.0;
  LsConclusionsLearner(options).Fit(data, &model);
  EXPECT_LT((model.conclusions() - testing::TargetSystem().conclusions()).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(LsConclusions, RegularizationHoldsRulesWithoutData) {
  // Data only in a < -0.5: the rules of the sets centred at a = 1/3 and 1 see (almost) nothing. The
  // outputs are the target's at the moved inputs (moving the inputs alone would ask for a function four
  // times steeper than the target, which the weakly-fired rules then chase with large values).
  Dataset data = testing::TargetData(300);
  const FuzzySystem target = testing::TargetSystem();
  for (int k = 0; k < data.num_samples(); ++k) {
    data.inputs(k, 0) = -1.0 + 0.5 * (data.inputs(k, 0) + 1.0) / 2.0;
    data.outputs[k] = target.Evaluate(std::vector<double>{data.inputs(k, 0), data.inputs(k, 1)});
  }
  FuzzySystem model = testing::StartSystem();
  model.EditConclusions([&](auto& w) { w.setConstant(1.0); });
  LsConclusionsLearner(LsConclusionsLearner::Options{}).Fit(data, &model);
  const int far_rule = model.RuleIndex(std::vector<int>{3, 1});
  EXPECT_NEAR(model.conclusions()[far_rule], 1.0, 0.5);
  EXPECT_LT(model.conclusions().cwiseAbs().maxCoeff(), 20.0) << model.conclusions().transpose();
}

TEST(LsConclusions, RobustLossResistsOutliers) {
  Dataset data = testing::TargetData(300);
  for (int k = 0; k < 300; k += 20) data.outputs[k] += 50.0;
  const Dataset clean = testing::TargetData(300);
  FuzzySystem plain = testing::StartSystem(), robust = testing::StartSystem();
  LsConclusionsLearner(LsConclusionsLearner::Options{}).Fit(data, &plain);
  LsConclusionsLearner::Options options;
  options.loss = RobustLoss::kCauchy;
  options.loss_scale = 0.5;
  const LearnerSummary summary = LsConclusionsLearner(options).Fit(data, &robust);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_LT(EvaluateModel(robust, clean).rmse, 0.5 * EvaluateModel(plain, clean).rmse);
}

TEST(LsConclusions, InvalidLossIsRejected) {
  YamlReader options(YAML::Load("{loss: tukey}"), "ls.yaml");
  try {
    CreateLearner("ls_conclusions", &options);
    FAIL() << "loss tukey accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ls.yaml:1:8: key 'loss' = 'tukey': expected one of: none, huber, cauchy"),
              std::string::npos)
        << e.what();
  }
}

TEST(LsConclusions, InvalidOptionsFailTheFit) {
  LsConclusionsLearner::Options options;
  options.loss = RobustLoss::kHuber;
  options.loss_scale = -1.0;
  FuzzySystem model = testing::StartSystem();
  const LearnerSummary summary = LsConclusionsLearner(options).Fit(testing::TargetData(10), &model);
  EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
  EXPECT_NE(summary.message.find("loss_scale = -1, expected > 0"), std::string::npos) << summary.message;
}

// The analytic Jacobians of ls_widths' per-sample residual blocks against Ceres' numeric differentiation.
struct NumericResiduals {
  const TunableModelResiduals* block;
  bool operator()(double const* const* parameters, double* residuals) const {
    return block->Evaluate(parameters, residuals, nullptr);
  }
};

std::vector<double> Values(const TunableModel& model, ParameterBlock block) {
  const Eigen::VectorXd v = model.GetParameterBlock(block);
  return {v.data(), v.data() + v.size()};
}

TEST(TunableModelResiduals, AnalyticJacobiansMatchCeresNumericDiff) {
  const Dataset data = testing::TargetData(30);
  FuzzySystem model = testing::TargetSystem();
  model.EditConclusions([&](auto& w) { w.array() += 0.3; });
  for (const bool centers : {false, true}) {
    std::vector<ParameterBlock> blocks = {ParameterBlock::kConsequents, ParameterBlock::kWidths};
    if (centers) blocks.push_back(ParameterBlock::kCenters);
    FuzzySystem work = model;
    const TunableModelResiduals block(&work, &data, 5, 25, blocks);
    std::vector<double> omega = Values(model, ParameterBlock::kConsequents);
    std::vector<double> widths = Values(model, ParameterBlock::kWidths),
                        c = Values(model, ParameterBlock::kCenters);
    for (double& w : widths) w *= 1.1;
    for (size_t i = 0; i < c.size(); ++i) c[i] += 0.01 * static_cast<double>(i % 3);
    std::vector<const double*> params = {omega.data(), widths.data()};
    if (centers) params.push_back(c.data());
    auto* numeric = new ceres::DynamicNumericDiffCostFunction<NumericResiduals, ceres::CENTRAL>(
        new NumericResiduals{&block});
    for (int size : block.parameter_block_sizes()) numeric->AddParameterBlock(size);
    numeric->SetNumResiduals(block.num_residuals());
    const int rows = block.num_residuals();
    std::vector<std::vector<double>> ja, jn;
    std::vector<double*> pa, pn;
    for (int size : block.parameter_block_sizes()) {
      ja.emplace_back(rows * size);
      jn.emplace_back(rows * size);
    }
    for (size_t b = 0; b < ja.size(); ++b) {
      pa.push_back(ja[b].data());
      pn.push_back(jn[b].data());
    }
    std::vector<double> ra(rows), rn(rows);
    ASSERT_TRUE(block.Evaluate(params.data(), ra.data(), pa.data()));
    ASSERT_TRUE(numeric->Evaluate(params.data(), rn.data(), pn.data()));
    for (size_t b = 0; b < ja.size(); ++b) {
      double worst = 0.0, scale = 1e-12;
      for (size_t i = 0; i < ja[b].size(); ++i) {
        worst = std::max(worst, std::abs(ja[b][i] - jn[b][i]));
        scale = std::max(scale, std::abs(jn[b][i]));
      }
      EXPECT_LT(worst, 1e-6 * scale) << "block " << b << " centers " << centers;
    }
    delete numeric;
  }
}

TEST(TunableModelResiduals, RejectsUnorderedCentresAndNonPositiveWidths) {
  const Dataset data = testing::TargetData(10);
  const FuzzySystem model = testing::TargetSystem();
  FuzzySystem work = model;
  const TunableModelResiduals block(
      &work, &data, 0, 10, {ParameterBlock::kConsequents, ParameterBlock::kWidths, ParameterBlock::kCenters});
  std::vector<double> omega(model.num_rules(), 0.0), w = Values(model, ParameterBlock::kWidths),
                                                     c = Values(model, ParameterBlock::kCenters);
  std::vector<double> r(10);
  const double* params[] = {omega.data(), w.data(), c.data()};
  EXPECT_TRUE(block.Evaluate(params, r.data(), nullptr));
  std::swap(c[0], c[1]);
  EXPECT_FALSE(block.Evaluate(params, r.data(), nullptr));
  std::swap(c[0], c[1]);
  w[2] = -0.1;
  EXPECT_FALSE(block.Evaluate(params, r.data(), nullptr));
}

TEST(LsWidths, TunesWidthsTowardsTheTarget) {
  const Dataset data = testing::TargetData(300);
  FuzzySystem model = testing::TargetSystem();
  for (int j = 0; j < 2; ++j) {
    Partition p = model.input(j);
    for (auto& s : p.sets) s.width *= 1.6;
    model.SetPartition(j, p);
  }
  const double start = HalfMeanSquaredError(model, data);
  LsWidthsLearner::Options options;
  options.regularization = 0.0;
  options.tune_centers = true;
  const LearnerSummary summary = LsWidthsLearner(options).Fit(data, &model);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_LT(summary.final_cost, 1e-3 * start) << summary.FullReport();
  for (const auto& p : model.inputs()) {
    for (const auto& s : p.sets) EXPECT_GT(s.width, 0.0);
  }
}

TEST(LsWidths, WidthsStayAboveTheirBound) {
  // The data come from sets a fifth as wide: the fit pushes every width down onto its lower bound.
  FuzzySystem narrow = testing::TargetSystem();
  for (int j = 0; j < 2; ++j) {
    Partition p = narrow.input(j);
    for (auto& s : p.sets) s.width *= 0.2;
    narrow.SetPartition(j, p);
  }
  Dataset data = testing::TargetData(300);
  for (int k = 0; k < data.num_samples(); ++k) {
    data.outputs[k] = narrow.Evaluate(std::vector<double>{data.inputs(k, 0), data.inputs(k, 1)});
  }
  FuzzySystem model = testing::TargetSystem();
  LsWidthsLearner::Options options;
  options.min_width_fraction = 0.4;  // of the spacing; the start is at 0.6, the data want 0.12
  const LearnerSummary summary = LsWidthsLearner(options).Fit(data, &model);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  int at_bound = 0;
  for (const auto& p : model.inputs()) {
    const double spacing = (p.hi - p.lo) / (p.size() - 1);
    for (const auto& s : p.sets) {
      EXPECT_GE(s.width, 0.4 * spacing * (1.0 - 1e-12));
      if (s.width < 0.4 * spacing * 1.001) ++at_bound;
    }
  }
  EXPECT_GT(at_bound, 0);
}

TEST(LsWidths, RobustLossResistsOutliers) {
  Dataset data = testing::TargetData(300);
  for (int k = 0; k < 300; k += 15) data.outputs[k] += 40.0;
  const Dataset clean = testing::TargetData(300);
  // Both start from the (outlier-biased) linear least-squares conclusions: robust refinement of a
  // contaminated start, where every residual is not yet in Huber's linear regime.
  FuzzySystem plain = testing::StartSystem();
  LsConclusionsLearner(LsConclusionsLearner::Options{}).Fit(data, &plain);
  FuzzySystem robust = plain;
  LsWidthsLearner::Options options;
  options.max_iterations = 50;
  ASSERT_TRUE(LsWidthsLearner(options).Fit(data, &plain).IsSolutionUsable());
  options.loss = RobustLoss::kHuber;
  options.loss_scale = 0.5;
  const LearnerSummary summary = LsWidthsLearner(options).Fit(data, &robust);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_LT(EvaluateModel(robust, clean).rmse, 0.5 * EvaluateModel(plain, clean).rmse);
}

// The two residual forms of ls_widths reach the same fit: the square-root form of the plain loss, and
// one block per sample (the robust path) with a Huber loss whose scale no residual reaches (exactly
// the squared loss there).
TEST(LsWidths, SquareRootFormMatchesTheSampleRows) {
  const Dataset data = testing::TargetData(300, 5, 0.05);
  for (const bool centers : {false, true}) {
    FuzzySystem start = testing::TargetSystem();
    for (int j = 0; j < 2; ++j) {
      Partition p = start.input(j);
      for (auto& s : p.sets) s.width *= 1.4;
      start.SetPartition(j, p);
    }
    LsWidthsLearner::Options options;
    options.tune_centers = centers;
    options.max_iterations = 20;
    FuzzySystem compressed = start, rows = start;
    const LearnerSummary a = LsWidthsLearner(options).Fit(data, &compressed);
    options.loss = RobustLoss::kHuber;
    options.loss_scale = 1e6;
    const LearnerSummary b = LsWidthsLearner(options).Fit(data, &rows);
    ASSERT_TRUE(a.IsSolutionUsable()) << a.message;
    ASSERT_TRUE(b.IsSolutionUsable()) << b.message;
    EXPECT_LT(a.final_cost, 0.5 * a.initial_cost);
    EXPECT_NEAR(a.final_cost, b.final_cost, 1e-6 * b.final_cost) << "centres " << centers;
    ASSERT_EQ(a.cost_history.size(), b.cost_history.size());
    for (std::size_t i = 0; i < a.cost_history.size(); ++i) {
      EXPECT_NEAR(a.cost_history[i], b.cost_history[i], 1e-6 * b.cost_history[i]) << i;
    }
  }
}

TEST(LsConclusions, DefaultRegularizationIsDocumentedAndRelative) {
  // The header documents regularization = 1e-3 of the mean basis energy, towards the initial model.
  const LsConclusionsLearner::Options options;
  EXPECT_EQ(options.regularization, 1e-3);
  EXPECT_EQ(options.regularize_to, RegularizationTarget::kInitial);
  // Relative: scaling the outputs (and the start) by 1000 scales the solution by 1000.
  Dataset data = testing::TargetData(80);
  FuzzySystem a = testing::StartSystem(), b = testing::StartSystem();
  a.EditConclusions([&](auto& w) { w.setConstant(1.0); });
  b.EditConclusions([&](auto& w) { w.setConstant(1000.0); });
  LsConclusionsLearner(options).Fit(data, &a);
  data.outputs *= 1000.0;
  LsConclusionsLearner(options).Fit(data, &b);
  EXPECT_LT((b.conclusions() - 1000.0 * a.conclusions()).cwiseAbs().maxCoeff(),
            1e-8 * 1000.0 * a.conclusions().cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace nf

namespace nf {
namespace {

// Phi' W Phi / N + lambda I and Phi' W y / N + lambda ref from the dense basis, solved by LDLT.
Eigen::VectorXd DenseSolve(const FuzzySystem& model, const Dataset& data, const Eigen::VectorXd& weights,
                           double lambda, const Eigen::VectorXd& ref) {
  const int r = model.num_rules(), n = data.num_samples();
  Eigen::MatrixXd phi(n, r);
  Eigen::VectorXd row(r);
  for (int k = 0; k < n; ++k) {
    model.NormalizedBasis(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), &row);
    phi.row(k) = row.transpose();
  }
  const Eigen::MatrixXd a =
      phi.transpose() * weights.asDiagonal() * phi / n + lambda * Eigen::MatrixXd::Identity(r, r);
  const Eigen::VectorXd b = phi.transpose() * weights.asDiagonal() * data.outputs / n + lambda * ref;
  return a.ldlt().solve(b);
}

TEST(LsConclusions, PackedNormalEquationsMatchTheDenseSolveOnThreeInputs) {
  // The separable (packed second-moment) assembly against the dense Phi, for product and (through the
  // dense fallback) minimum t-norms, with sample weights as in IRLS.
  FuzzySystem model({Partition::Uniform("a", -1.0, 1.0, 4),
                     Partition::Uniform("b", 0.0, 2.0, 3),
                     Partition::Uniform("c", 0.0, 1.0, 5)},
                    "y");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Dataset data;
  data.input_names = {"a", "b", "c"};
  data.output_name = "y";
  data.inputs.resize(700, 3);
  data.outputs.resize(700);
  Eigen::VectorXd weights(700);
  for (int k = 0; k < 700; ++k) {
    data.inputs(k, 0) = -1.0 + 2.0 * u(rng);
    data.inputs(k, 1) = 2.0 * u(rng);
    data.inputs(k, 2) = u(rng);
    data.outputs[k] =
        std::sin(3.0 * data.inputs(k, 0)) + data.inputs(k, 1) * data.inputs(k, 2) + 0.1 * u(rng);
    weights[k] = 0.2 + u(rng);
  }
  Eigen::VectorXd ref(model.num_rules());
  for (int l = 0; l < ref.size(); ++l) ref[l] = u(rng);
  for (TNorm t : {TNorm::kProduct, TNorm::kMinimum}) {
    model.set_t_norm(t);
    for (const Eigen::VectorXd& w : {Eigen::VectorXd(Eigen::VectorXd::Ones(700)), weights}) {
      Eigen::VectorXd omega;
      ASSERT_TRUE(SolveConclusionsNormalEquations(model, data, w, 1e-6, ref, &omega));
      const Eigen::VectorXd dense = DenseSolve(model, data, w, 1e-6, ref);
      EXPECT_LE((omega - dense).norm(), 1e-10 * dense.norm()) << "t-norm " << static_cast<int>(t);
    }
  }
}

TEST(LsConclusions, PoorlyCoveredRulesStayInTheOutputRangeAfterCluster) {
  // The chapter's chain cluster -> ls_conclusions with the defaults (regularize_to = initial: the prior
  // is the eq. (13) weighted mean, a convex combination of the outputs). Data only in a < -0.2 and
  // outputs 10 + target (all in [7, 13.5]), so that a zero prior would lie outside the output range.
  Dataset data = testing::TargetData(600, 3, 0.05);
  const FuzzySystem target = testing::TargetSystem();
  for (int k = 0; k < data.num_samples(); ++k) {
    data.inputs(k, 0) = -1.0 + 0.8 * (data.inputs(k, 0) + 1.0) / 2.0;
    data.outputs[k] = 10.0 + target.Evaluate(std::vector<double>{data.inputs(k, 0), data.inputs(k, 1)});
  }
  const double lo = data.outputs.minCoeff(), hi = data.outputs.maxCoeff();
  auto fit = [&](double regularization, RegularizationTarget to) {
    FuzzySystem model = testing::StartSystem();
    ClusterLearner().Fit(data, &model);
    LsConclusionsLearner::Options o;
    o.regularization = regularization;
    o.regularize_to = to;
    EXPECT_TRUE(LsConclusionsLearner(o).Fit(data, &model).IsSolutionUsable());
    return model;
  };
  const FuzzySystem fitted = fit(LsConclusionsLearner::Options{}.regularization, RegularizationTarget::kInitial);
  const CoverageDiagnostics coverage = ComputeCoverage(fitted, data);
  ASSERT_GE(coverage.num_sparse_rules, 1);
  for (int l = 0; l < fitted.num_rules(); ++l) {
    if (coverage.firing_sums[l] >= CoverageDiagnostics::kSparseThreshold) continue;
    EXPECT_GE(fitted.conclusions()[l], lo) << "rule " << l;
    EXPECT_LE(fitted.conclusions()[l], hi) << "rule " << l;
  }
  // The well-covered fit is unchanged: RMSE within 1% of the output range of the (almost) unregularised
  // one.
  const double rmse = EvaluateModel(fitted, data).rmse;
  const double rmse_free = EvaluateModel(fit(1e-9, RegularizationTarget::kInitial), data).rmse;
  EXPECT_NEAR(rmse, rmse_free, 0.01 * (hi - lo));
  // Towards zero instead, the poorly covered rules leave the output range.
  const FuzzySystem to_zero = fit(LsConclusionsLearner::Options{}.regularization, RegularizationTarget::kZero);
  double below = 0;
  for (int l = 0; l < to_zero.num_rules(); ++l) {
    if (coverage.firing_sums[l] < CoverageDiagnostics::kSparseThreshold)
      below = std::min(below, to_zero.conclusions()[l] - lo);
  }
  EXPECT_LT(below, -1.0);
}

}  // namespace
}  // namespace nf
