// The sparse path of ls_conclusions' normal equations (least_squares_learners.h): the regressor matrix
// Phi of the truncated basis (nf/core/basis_truncation.h) in compressed rows, the sparse Gram matrix
// Phi' W Phi / N, and the Jacobi-preconditioned conjugate gradients that solve the regularised system
// without forming it (two passes over the rows of Phi per iteration).
#ifndef NF_IDENTIFICATION_SRC_SPARSE_NORMAL_EQUATIONS_H_
#define NF_IDENTIFICATION_SRC_SPARSE_NORMAL_EQUATIONS_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/core/tunable_model.h"
#include "nf/identification/dataset.h"

namespace nf::internal {

// Phi (N x R) in compressed rows: row k holds rules[row_start[k] .. row_start[k + 1]) and their phi~.
struct SparseRegressors {
  int num_rules = 0;
  std::vector<std::int64_t> row_start;
  std::vector<int> rules;
  std::vector<double> phi;
  double max_dropped_fraction = 0.0;  // the largest eps of a row
  std::int64_t nonzeros() const { return static_cast<std::int64_t>(rules.size()); }
};

// The rows of the truncated basis at threshold tau for every sample (FuzzySystem::TruncatedBasis).
void BuildSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau, SparseRegressors* out);

// The number of entries BuildSparseRegressors would store (one pass of TruncatedBasis, nothing kept).
std::int64_t CountSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau);

// Phi' W Phi / N (both triangles), `weights` empty: W = I.
Eigen::SparseMatrix<double> SparseGram(const SparseRegressors& phi, const Eigen::VectorXd& weights);

// Phi' W y / N.
Eigen::VectorXd SparseRightHandSide(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                    const Eigen::VectorXd& y);

// mean_l (Phi' Phi / N)_ll: the scale of ls_conclusions' regularization.
double SparseMeanDiagonal(const SparseRegressors& phi);

// The preconditioner of the conjugate gradients for a separable model (TunableModel::RegressorFactors,
// the product t-norm): P = c (G_0 (x) G_1 (x) ... (x) G_last) + lambda I, G_j the (weighted) mean of
// m_j m_j' over the samples, m_j input j's normalised memberships, c the mean weight. For inputs drawn
// independently E[phi phi'] is exactly the Kronecker product of the per-input E[m_j m_j'], so P captures
// the ill-conditioning of overlapping Gaussian sets that a diagonal one leaves to the iterations.
// P^-1 v is applied through the eigenvectors Q_j of each G_j: (x)Q_j diag(1 / (c prod lambda_j + lambda))
// (x)Q_j' v, one product per input along its mode of the rule tensor (R sum_j n_j multiply-adds each way).
class KroneckerPreconditioner {
 public:
  // False (and unusable) if the model gives no factored regressors.
  bool Build(const TunableModel& model, const Dataset& data, const Eigen::VectorXd& weights, double lambda);
  // z = P^-1 r.
  void Apply(const Eigen::VectorXd& r, Eigen::VectorXd* z) const;

 private:
  // v <- (x)_j A_j v (A_j = Q_j or Q_j'), mode by mode.
  void ModeProducts(bool transpose, Eigen::VectorXd* v) const;

  std::vector<Eigen::MatrixXd> eigenvectors_;
  Eigen::VectorXd inverse_eigenvalues_;  // 1 / (c prod_j lambda_{j, i_j} + lambda), rule order
  mutable Eigen::VectorXd work_;
};

struct ConjugateGradientResult {
  int iterations = 0;
  double relative_residual = 0.0;  // |b - M omega| / |b|
  bool converged = false;
};

// Solves (Phi' W Phi / N + lambda I) omega = Phi' W y / N + lambda omega_ref by conjugate gradients
// preconditioned with `kronecker` (or, if null, the diagonal), from omega's value on entry (size R),
// until the residual is at most `tolerance` |b| or after `max_iterations`. Each iteration is one product
// Phi v and one Phi' t.
ConjugateGradientResult SolveByConjugateGradients(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                                  const Eigen::VectorXd& y, double lambda,
                                                  const Eigen::VectorXd& omega_ref, double tolerance,
                                                  int max_iterations, const KroneckerPreconditioner* kronecker,
                                                  Eigen::VectorXd* omega);

}  // namespace nf::internal

#endif  // NF_IDENTIFICATION_SRC_SPARSE_NORMAL_EQUATIONS_H_
