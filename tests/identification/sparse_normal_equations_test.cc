// Sparse normal equations (least_squares_learners.h): the sparse Cholesky and the conjugate gradients
// give the dense solve's conclusions (to 1e-8) on the exact basis and on the same truncated basis, with
// IRLS weights and the Tikhonov term; ls_conclusions' and gd's basis_truncation reach them, and the
// memory estimate admits a 7 x 5 grid with truncation and refuses it, naming the remedy, without.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "nf/core/basis_truncation.h"
#include "nf/core/check.h"
#include "nf/core/linear_model.h"
#include "nf/core/memory_budget.h"
#include "nf/identification/gradient_descent_learner.h"
#include "nf/identification/least_squares_learners.h"

namespace nf {
namespace {

struct Problem {
  FuzzySystem model;
  Dataset data;
};

// `sets` Gaussian sets per input on [-1, 1] and n samples of a smooth function (plus a few outliers).
Problem GridProblem(const std::vector<int>& sets, int n, unsigned seed = 3) {
  std::vector<Partition> partitions;
  Dataset data;
  const int inputs = static_cast<int>(sets.size());
  for (int j = 0; j < inputs; ++j) {
    partitions.push_back(Partition::Uniform("x" + std::to_string(j), -1.0, 1.0, sets[j]));
    data.input_names.push_back("x" + std::to_string(j));
  }
  data.output_name = "y";
  data.inputs.resize(n, inputs);
  data.outputs.resize(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < n; ++k) {
    double y = 0.0;
    for (int j = 0; j < inputs; ++j) {
      data.inputs(k, j) = u(rng);
      y += std::sin(2.0 * data.inputs(k, j) + j);
    }
    data.outputs[k] = y + (k % 97 == 0 ? 5.0 : 0.0);
  }
  FuzzySystem model(partitions, "y");
  Eigen::VectorXd start(model.num_rules());
  for (int l = 0; l < model.num_rules(); ++l) start[l] = 0.1 * std::cos(l);
  model.set_conclusions(start);
  return {model, data};
}

NormalEquationsOptions Solver(NormalEquationsSolver solver, double tau) {
  NormalEquationsOptions o;
  o.solver = solver;
  o.basis_truncation = tau;
  o.cg_tolerance = 1e-14;
  o.cg_max_iterations = 100000;
  return o;
}

// The dense, sparse Cholesky and cg solutions of the same system, with and without weights.
void ExpectSameSolutions(const Problem& p, double tau, double lambda) {
  Eigen::VectorXd weights(p.data.num_samples());
  for (int k = 0; k < weights.size(); ++k) weights[k] = 0.2 + std::abs(std::sin(0.3 * k));
  const Eigen::VectorXd reference = p.model.conclusions() * 2.0;
  for (const Eigen::VectorXd& w : {Eigen::VectorXd(), weights}) {
    Eigen::VectorXd dense, cholesky, cg;
    NormalEquationsSummary summary;
    // Each solver in turn, the summary naming the one used; cg's summary stays for the checks below.
    for (const auto& [solver, omega] : {std::pair{NormalEquationsSolver::kDense, &dense},
                                        std::pair{NormalEquationsSolver::kSparseCholesky, &cholesky},
                                        std::pair{NormalEquationsSolver::kConjugateGradient, &cg}}) {
      ASSERT_TRUE(SolveConclusionsNormalEquations(
          p.model, p.data, w, lambda, reference, Solver(solver, tau), omega, &summary));
      EXPECT_EQ(summary.solver, solver);
    }
    EXPECT_TRUE(summary.cg_converged);
    EXPECT_GT(summary.cg_iterations, 0);
    const double scale = 1.0 + dense.lpNorm<Eigen::Infinity>();
    EXPECT_LE((cholesky - dense).lpNorm<Eigen::Infinity>(), 1e-8 * scale) << "tau " << tau;
    EXPECT_LE((cg - dense).lpNorm<Eigen::Infinity>(), 1e-8 * scale) << "tau " << tau;
    if (tau == 0.0) {
      // The exact dense path (the Kronecker assembly) is the same system.
      Eigen::VectorXd kronecker;
      ASSERT_TRUE(SolveConclusionsNormalEquations(p.model, p.data, w, lambda, reference, &kronecker));
      EXPECT_LE((kronecker - dense).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
    }
  }
}

TEST(SparseNormalEquations, ExactBasisSolversAgreeWithTheDenseSolve) {
  const Problem p = GridProblem({4, 3, 5}, 400);
  ExpectSameSolutions(p, 0.0, 1e-4);
}

TEST(SparseNormalEquations, TruncatedBasisSolversAgreeWithTheDenseSolveOfTheSameSystem) {
  const Problem p = GridProblem({5, 5, 5, 5}, 800);
  for (double tau : {1e-3, 3e-2}) ExpectSameSolutions(p, tau, 1e-5);
  // Without regularization too (every rule is reached at this width).
  ExpectSameSolutions(GridProblem({4, 4, 4}, 2000), 1e-2, 0.0);
}

TEST(SparseNormalEquations, TruncationIsSparseAndItsErrorBounded) {
  const Problem p = GridProblem({5, 5, 5, 5}, 800);
  Eigen::VectorXd exact, truncated;
  NormalEquationsSummary exact_summary, summary;
  ASSERT_TRUE(SolveConclusionsNormalEquations(p.model,
                                              p.data,
                                              Eigen::VectorXd(),
                                              1e-5,
                                              p.model.conclusions(),
                                              Solver(NormalEquationsSolver::kSparseCholesky, 0.0),
                                              &exact,
                                              &exact_summary));
  ASSERT_TRUE(SolveConclusionsNormalEquations(p.model,
                                              p.data,
                                              Eigen::VectorXd(),
                                              1e-5,
                                              p.model.conclusions(),
                                              Solver(NormalEquationsSolver::kSparseCholesky, 3e-2),
                                              &truncated,
                                              &summary));
  EXPECT_EQ(exact_summary.nonzeros, 625LL * 800);  // no Gaussian membership is exactly 0 here
  EXPECT_LT(summary.nonzeros, exact_summary.nonzeros / 2);
  EXPECT_GT(summary.max_dropped_fraction, 0.0);
  EXPECT_LE(summary.max_dropped_fraction, TruncationMassBound(p.model, 3e-2));
  // The truncated fit, evaluated exactly, is within eps (max omega - min omega) of its truncated model.
  FuzzySystem fitted = p.model;
  fitted.set_conclusions(truncated);
  SparseBasisRow row;
  const double range = truncated.maxCoeff() - truncated.minCoeff();
  for (int k = 0; k < p.data.num_samples(); ++k) {
    const std::span<const double> x(p.data.inputs.row(k).data(), 4);
    const double y_trunc = fitted.TruncatedBasis(x, 3e-2, &row);
    ASSERT_LE(std::abs(y_trunc - fitted.Evaluate(x)), row.dropped_fraction * range + 1e-12);
  }
}

LsConclusionsLearner::Options LsOptions(double tau, NormalEquationsSolver solver, RobustLoss loss) {
  LsConclusionsLearner::Options o;
  o.basis_truncation = tau;
  o.solver = solver;
  o.loss = loss;
  o.cg_tolerance = 1e-13;
  o.cg_max_iterations = 100000;
  o.max_iterations = 200;
  return o;
}

TEST(LsConclusionsSparse, RobustLossAndTikhonovOnEverySolver) {
  const Problem p = GridProblem({6, 5, 5}, 500);
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber}) {
    std::vector<Eigen::VectorXd> results;
    for (NormalEquationsSolver solver : {NormalEquationsSolver::kDense,
                                         NormalEquationsSolver::kSparseCholesky,
                                         NormalEquationsSolver::kConjugateGradient}) {
      FuzzySystem model = p.model;
      LsConclusionsLearner learner(LsOptions(1e-2, solver, loss));
      const LearnerSummary s = learner.Fit(p.data, &model);
      ASSERT_NE(s.termination_type, TerminationType::kFailure) << s.message;
      EXPECT_NE(s.message.find(ToString(solver)), std::string::npos) << s.message;
      if (loss == RobustLoss::kHuber) {
        EXPECT_GT(s.iterations, 1);
      }
      results.push_back(model.conclusions());
    }
    const double scale = 1.0 + results[0].lpNorm<Eigen::Infinity>();
    EXPECT_LE((results[1] - results[0]).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
    EXPECT_LE((results[2] - results[0]).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
  }
}

// cg's products run over fixed chunks of rows on the threads (the Kronecker blocks of the product
// t-norm, the compressed rows of the minimum): 1, 2 and 3 threads give the same conclusions, bit for bit,
// and the same as the dense solve to 1e-8.
TEST(LsConclusionsSparse, ConjugateGradientsGiveTheSameBitsOnAnyThreadCount) {
  for (TNorm t_norm : {TNorm::kProduct, TNorm::kMinimum}) {
    Problem p = GridProblem({6, 5, 7}, 1700);
    p.model.set_t_norm(t_norm);
    std::vector<Eigen::VectorXd> results;
    for (int threads : {1, 2, 3}) {
      FuzzySystem model = p.model;
      LsConclusionsLearner learner(
          LsOptions(1e-2, NormalEquationsSolver::kConjugateGradient, RobustLoss::kNone));
      const LearnerSummary s = learner.Fit(p.data, &model, {}, threads);
      ASSERT_NE(s.termination_type, TerminationType::kFailure) << s.message;
      results.push_back(model.conclusions());
    }
    ASSERT_EQ(results[0].size(), p.model.num_rules());
    EXPECT_EQ(std::memcmp(results[0].data(), results[1].data(), sizeof(double) * results[0].size()), 0);
    EXPECT_EQ(std::memcmp(results[0].data(), results[2].data(), sizeof(double) * results[0].size()), 0);
    FuzzySystem dense = p.model;
    LsConclusionsLearner(LsOptions(1e-2, NormalEquationsSolver::kDense, RobustLoss::kNone))
        .Fit(p.data, &dense);
    EXPECT_LE((results[0] - dense.conclusions()).lpNorm<Eigen::Infinity>(),
              1e-8 * (1.0 + dense.conclusions().lpNorm<Eigen::Infinity>()));
  }
}

TEST(LsConclusionsSparse, TinyTruncationFitsLikeTheExactFit) {
  const Problem p = GridProblem({5, 5, 5}, 1500);
  FuzzySystem exact = p.model, truncated = p.model;
  LsConclusionsLearner().Fit(p.data, &exact);
  LsConclusionsLearner(LsOptions(1e-9, NormalEquationsSolver::kAuto, RobustLoss::kNone))
      .Fit(p.data, &truncated);
  EXPECT_LE((truncated.conclusions() - exact.conclusions()).lpNorm<Eigen::Infinity>(),
            1e-5 * (1.0 + exact.conclusions().lpNorm<Eigen::Infinity>()));
}

TEST(LsConclusionsSparse, OptionsAreChecked) {
  std::string error;
  LsConclusionsLearner::Options o;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.basis_truncation = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("basis_truncation"), std::string::npos) << error;
  o.basis_truncation = -1e-3;
  EXPECT_FALSE(o.IsValid(&error));
  GradientDescentLearner::Options g;
  g.basis_truncation = 1.5;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("basis_truncation"), std::string::npos) << error;
}

TEST(LsConclusionsSparse, MemoryEstimateAdmitsTheTruncated7x5GridAndRefusesTheDenseOne) {
  const Problem p = GridProblem({5, 5, 5, 5, 5, 5, 5}, 2000);
  const MemoryEstimate dense = LsConclusionsLearner().EstimateMemory(p.data, p.model);
  EXPECT_GT(dense.bytes, 2.0 * 8.0 * 78125.0 * 78125.0);  // the Gram matrix and its factor
  EXPECT_NE(dense.advice.find("basis_truncation"), std::string::npos) << dense.advice;
  const MemoryEstimate sparse =
      LsConclusionsLearner(LsOptions(1e-2, NormalEquationsSolver::kAuto, RobustLoss::kNone))
          .EstimateMemory(p.data, p.model);
  EXPECT_LT(sparse.bytes, 1e9);
  EXPECT_NE(sparse.what.find("cg"), std::string::npos) << sparse.what;
  const ScopedMemoryLimit limit(4e9);
  FuzzySystem model = p.model;
  try {
    LsConclusionsLearner().Fit(p.data, &model);
    ADD_FAILURE() << "the dense 7 x 5 fit was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("basis_truncation"), std::string::npos) << e.what();
  }
  EXPECT_EQ(model.conclusions(), p.model.conclusions());  // unchanged
}

TEST(LsConclusionsSparse, OtherModelsAreRefusedByTheSparsePaths) {
  const Problem p = GridProblem({3, 3}, 50);
  LinearModel linear(p.data.input_names, "y");
  EXPECT_THROW(LsConclusionsLearner(LsOptions(1e-2, NormalEquationsSolver::kAuto, RobustLoss::kNone))
                   .Fit(p.data, &linear),
               InputError);
  GradientDescentLearner::Options o;
  o.basis_truncation = 1e-2;
  EXPECT_THROW(GradientDescentLearner(o).Fit(p.data, &linear), InputError);
  // Without truncation both fit it.
  EXPECT_NE(LsConclusionsLearner().Fit(p.data, &linear).termination_type, TerminationType::kFailure);
}

TEST(GdSparse, TruncatedEpochsLearnAndZeroIsExact) {
  const Problem p = GridProblem({5, 5, 5, 5}, 600);
  GradientDescentLearner::Options o;
  o.max_epochs = 3;
  FuzzySystem exact = p.model, zero = p.model, truncated = p.model;
  GradientDescentLearner(o).Fit(p.data, &exact);
  o.basis_truncation = 0.0;
  GradientDescentLearner(o).Fit(p.data, &zero);
  EXPECT_EQ(zero.conclusions(), exact.conclusions());
  o.basis_truncation = 1e-2;
  const LearnerSummary s = GradientDescentLearner(o).Fit(p.data, &truncated);
  ASSERT_EQ(s.cost_history.size(), 3u);
  EXPECT_LT(s.cost_history.back(), s.cost_history.front());
  EXPECT_NE(truncated.conclusions(), exact.conclusions());
  for (GdMode mode : {GdMode::kShuffled, GdMode::kBatch}) {
    o.mode = mode;
    FuzzySystem model = p.model;
    const LearnerSummary sm = GradientDescentLearner(o).Fit(p.data, &model);
    EXPECT_NE(sm.termination_type, TerminationType::kFailure) << sm.message;
  }
}

}  // namespace
}  // namespace nf
