// The sparse path of ls_conclusions' normal equations (least_squares_learners.h): the regressor matrix
// Phi of the truncated basis (nf/core/basis_truncation.h) in compressed rows or Kronecker blocks, the
// sparse Gram matrix Phi' W Phi / N, and the preconditioned conjugate gradients that solve the
// regularised system without forming it (one pass over the rows of Phi per iteration).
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

// Phi (N x R), the rows of the truncated basis, in one of two layouts:
//  - compressed rows: row k holds rules[row_start[k] .. row_start[k + 1]) and their phi~;
//  - blocks (block_size S > 0; the product t-norm, whose rows are Kronecker products): the inputs split
//    into leading and trailing ones, S the trailing inputs' set count product, so that the rules with the
//    same leading sets are S consecutive ones. Row k is groups g = row_start[k] .. row_start[k + 1], one
//    per kept combination of leading sets, and phi~ over the rules base[g] .. base[g] + S - 1 is
//    weight[g] * suffix[k S .. k S + S - 1] (weight: the leading inputs' factors, suffix: the trailing
//    inputs' Kronecker product, 0 off their kept sets). The products with Phi then run over contiguous
//    runs of S rules from a few numbers per row instead of an index and a value per entry.
// Both give the same products up to the rounding of phi~'s factors.
struct SparseRegressors {
  int num_rules = 0;
  std::vector<std::int64_t> row_start;
  std::vector<int> rules;  // compressed rows
  std::vector<double> phi;
  int block_size = 0;  // blocks
  std::vector<int> base;
  std::vector<double> weight, suffix;
  std::int64_t entries = 0;           // the kept rules of all rows
  double max_dropped_fraction = 0.0;  // the largest eps of a row
  bool blocked() const { return block_size > 0; }
  std::int64_t nonzeros() const { return entries; }
};

// Rows per chunk of the threaded loops below: fixed, so that their results do not depend on the thread
// count (chunks' sums are added in chunk order, nf/core/parallel.h).
inline constexpr int kSparseRowChunk = 512;

// The largest block of the block layout.
inline constexpr int kMaxRegressorBlock = 64;

// The rows of the truncated basis at threshold tau for every sample (FuzzySystem::TruncatedBasis or
// TruncatedFactors), built on `threads` threads (<= 0: every core) chunk by chunk and stored in sample
// order. `blocks`: the block layout where the t-norm is the product (else compressed rows), with the
// split of the inputs that makes the fewest vector operations per product (at most kMaxRegressorBlock
// rules per block).
void BuildSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau, SparseRegressors* out,
                           int threads = 1, bool blocks = false);

// What BuildSparseRegressors(model, data, tau, ., threads, blocks) keeps and allocates, found from the
// kept set counts alone (product t-norm) or the rows' sizes (TruncatedRowSize).
struct SparseRegressorsSize {
  std::int64_t entries = 0;   // the kept rules of all rows (Phi's entries)
  double pairs = 0.0;         // at least the Gram matrix's nonzeros: the sum over the rows of entries^2
                              // and (product t-norm) the Kronecker product of each input's co-kept sets
  double bytes = 0.0;         // the layout's arrays, as kept
  double build_bytes = 0.0;   // what the build allocates besides, at most (kept counts, chunk buffers)
};
SparseRegressorsSize MeasureSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau,
                                             bool blocks, int threads = 1);

// Phi' W Phi / N + lambda I (both triangles), `weights` empty: W = I. Compressed rows only. Besides the
// result it allocates 20 bytes per entry of Phi and two more copies of the result while it runs.
Eigen::SparseMatrix<double> SparseGram(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                       double lambda);

// Phi' W y / N.
Eigen::VectorXd SparseRightHandSide(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                    const Eigen::VectorXd& y);

// mean_l (Phi' Phi / N)_ll: the scale of ls_conclusions' regularization.
double SparseMeanDiagonal(const SparseRegressors& phi);

// diag(Phi' W Phi / N) + lambda: the diagonal of the regularised normal matrix.
Eigen::VectorXd NormalDiagonal(const SparseRegressors& phi, const Eigen::VectorXd& weights, double lambda);

// The preconditioner of the conjugate gradients for a separable model (TunableModel::RegressorFactors,
// the product t-norm): P = S (K + mu I) S, with
//  - K = c (G_0 (x) G_1 (x) ... (x) G_last), G_j the (weighted) mean of m_j m_j' over the samples, m_j
//    input j's normalised memberships, c the mean weight. For inputs drawn independently E[phi phi'] is
//    exactly K, so P captures the ill-conditioning of overlapping Gaussian sets that a diagonal one
//    leaves to the iterations;
//  - S diagonal, S_ll^2 = D_ll / (K + mu I)_ll with D the diagonal of the normal matrix (NormalDiagonal),
//    so that P has the true diagonal: it corrects K where the data are denser or sparser than the
//    product of their marginals assumes (with fewer samples than rules, almost everywhere);
//  - the shift mu = max(lambda, kKroneckerShift * mean_l (D_ll - lambda)), far above the usual lambda:
//    with lambda alone, K + lambda I is nearly singular along the products of the G_j's small
//    eigenvalues, where the empirical normal matrix is not, and P^-1 overshoots there.
// P^-1 v = S^-1 (K + mu I)^-1 S^-1 v, the middle factor through the eigenvectors Q_j of each G_j:
// (x)Q_j diag(1 / (c prod lambda_j + mu)) (x)Q_j' v, one product per input along its mode of the rule
// tensor (R sum_j n_j multiply-adds each way).
inline constexpr double kKroneckerShift = 0.1;

class KroneckerPreconditioner {
 public:
  // False (and unusable) if the model gives no factored regressors. `diagonal` is NormalDiagonal(...,
  // lambda) of the same rows and weights.
  bool Build(const TunableModel& model, const Dataset& data, const Eigen::VectorXd& weights, double lambda,
             const Eigen::VectorXd& diagonal);
  // z = P^-1 r.
  void Apply(const Eigen::VectorXd& r, Eigen::VectorXd* z) const;

 private:
  // v <- (x)_j A_j v (A_j = Q_j or Q_j'), mode by mode.
  void ModeProducts(bool transpose, Eigen::VectorXd* v) const;

  std::vector<Eigen::MatrixXd> eigenvectors_;
  Eigen::VectorXd inverse_eigenvalues_;  // 1 / (c prod_j lambda_{j, i_j} + mu), rule order
  Eigen::VectorXd inverse_scale_;        // 1 / S_ll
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
// Phi v and one Phi' t, on `threads` threads over chunks of kSparseRowChunk rows whose sums are added in
// chunk order: omega is the same, bit for bit, for every thread count.
ConjugateGradientResult SolveByConjugateGradients(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                                  const Eigen::VectorXd& y, double lambda,
                                                  const Eigen::VectorXd& omega_ref, double tolerance,
                                                  int max_iterations,
                                                  const KroneckerPreconditioner* kronecker,
                                                  Eigen::VectorXd* omega, int threads = 1);

}  // namespace nf::internal

#endif  // NF_IDENTIFICATION_SRC_SPARSE_NORMAL_EQUATIONS_H_
