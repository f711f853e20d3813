// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "sparse_normal_equations.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <span>

#include "nf/core/basis_truncation.h"

namespace nf::internal {

void BuildSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau, SparseRegressors* out) {
  const int n = data.num_samples();
  out->num_rules = model.num_rules();
  out->row_start.assign(1, 0);
  out->row_start.reserve(n + 1);
  out->rules.clear();
  out->phi.clear();
  out->max_dropped_fraction = 0.0;
  SparseBasisRow row;
  for (int k = 0; k < n; ++k) {
    model.TruncatedBasis(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), tau, &row);
    out->rules.insert(out->rules.end(), row.rules.begin(), row.rules.end());
    out->phi.insert(out->phi.end(), row.phi.begin(), row.phi.end());
    out->row_start.push_back(static_cast<std::int64_t>(out->rules.size()));
    out->max_dropped_fraction = std::max(out->max_dropped_fraction, row.dropped_fraction);
  }
}

std::int64_t CountSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau) {
  SparseBasisRow row;
  std::int64_t count = 0;
  for (int k = 0; k < data.num_samples(); ++k) {
    model.TruncatedBasis(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), tau, &row);
    count += static_cast<std::int64_t>(row.rules.size());
  }
  return count;
}

Eigen::SparseMatrix<double> SparseGram(const SparseRegressors& phi, const Eigen::VectorXd& weights) {
  const int n = static_cast<int>(phi.row_start.size()) - 1;
  // sqrt(w_k / N) Phi in compressed rows, then its Gram matrix by Eigen's sparse product.
  Eigen::SparseMatrix<double, Eigen::RowMajor> a(n, phi.num_rules);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(phi.rules.size());
  for (int k = 0; k < n; ++k) {
    const double root = std::sqrt((weights.size() ? weights[k] : 1.0) / n);
    for (std::int64_t e = phi.row_start[k]; e < phi.row_start[k + 1]; ++e) {
      entries.emplace_back(k, phi.rules[e], root * phi.phi[e]);
    }
  }
  a.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseMatrix<double> gram = Eigen::SparseMatrix<double>(a.transpose()) * a;
  return gram;
}

Eigen::VectorXd SparseRightHandSide(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                    const Eigen::VectorXd& y) {
  const int n = static_cast<int>(phi.row_start.size()) - 1;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(phi.num_rules);
  for (int k = 0; k < n; ++k) {
    const double t = (weights.size() ? weights[k] : 1.0) * y[k] / n;
    for (std::int64_t e = phi.row_start[k]; e < phi.row_start[k + 1]; ++e) rhs[phi.rules[e]] += t * phi.phi[e];
  }
  return rhs;
}

double SparseMeanDiagonal(const SparseRegressors& phi) {
  double sum = 0.0;
  for (double v : phi.phi) sum += v * v;
  const double n = static_cast<double>(phi.row_start.size()) - 1.0;
  return sum / (n * phi.num_rules);
}

namespace {
// out = (Phi' W Phi / N + lambda I) v.
void ApplyNormalMatrix(const SparseRegressors& phi, const Eigen::VectorXd& weights, double lambda,
                       const Eigen::VectorXd& v, Eigen::VectorXd* out) {
  const int n = static_cast<int>(phi.row_start.size()) - 1;
  const int* rules = phi.rules.data();
  const double* values = phi.phi.data();
  *out = lambda * v;
  double* o = out->data();
  const double* pv = v.data();
  for (int k = 0; k < n; ++k) {
    const std::int64_t begin = phi.row_start[k], end = phi.row_start[k + 1];
    double t = 0.0;
    for (std::int64_t e = begin; e < end; ++e) t += values[e] * pv[rules[e]];
    t *= (weights.size() ? weights[k] : 1.0) / n;
    for (std::int64_t e = begin; e < end; ++e) o[rules[e]] += t * values[e];
  }
}
}  // namespace

bool KroneckerPreconditioner::Build(const TunableModel& model, const Dataset& data,
                                    const Eigen::VectorXd& weights, double lambda) {
  FactoredRegressors f;
  if (!model.RegressorFactors(data.inputs, &f)) return false;
  const int inputs = static_cast<int>(f.sizes.size());
  std::vector<Eigen::MatrixXd> grams(inputs);
  for (int j = 0; j < inputs; ++j) grams[j].setZero(f.sizes[j], f.sizes[j]);
  double weight_sum = 0.0;
  for (int k = 0; k < data.num_samples(); ++k) {
    if (!f.factored[k]) continue;
    const double w = weights.size() ? weights[k] : 1.0;
    weight_sum += w;
    for (int j = 0; j < inputs; ++j) {
      const auto m = f.factors.row(k).segment(f.offsets[j], f.sizes[j]);
      grams[j].noalias() += w * m.transpose() * m;
    }
  }
  if (!(weight_sum > 0.0)) return false;
  eigenvectors_.resize(inputs);
  Eigen::VectorXd scaled = Eigen::VectorXd::Constant(1, weight_sum / data.num_samples());  // c
  for (int j = 0; j < inputs; ++j) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(grams[j] / weight_sum);
    eigenvectors_[j] = eigen.eigenvectors();
    const Eigen::VectorXd values = eigen.eigenvalues().cwiseMax(0.0);
    Eigen::VectorXd next(scaled.size() * values.size());  // Kronecker product, last input fastest
    for (Eigen::Index a = 0; a < scaled.size(); ++a) next.segment(a * values.size(), values.size()) = scaled[a] * values;
    scaled = std::move(next);
  }
  inverse_eigenvalues_ = (scaled.array() + lambda).inverse().matrix();
  return inverse_eigenvalues_.allFinite();
}

void KroneckerPreconditioner::ModeProducts(bool transpose, Eigen::VectorXd* v) const {
  const Eigen::Index total = v->size();
  work_.resize(total);
  Eigen::Index before = 1;
  for (std::size_t j = 0; j < eigenvectors_.size(); ++j) {
    const Eigen::Index n = eigenvectors_[j].rows(), after = total / (before * n);
    for (Eigen::Index b = 0; b < before; ++b) {
      // The block of one index of the inputs before j: n rows (input j's sets) of `after` rules.
      using Block = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
      Block in(v->data() + b * n * after, n, after), out(work_.data() + b * n * after, n, after);
      if (transpose) {
        out.noalias() = eigenvectors_[j].transpose() * in;
      } else {
        out.noalias() = eigenvectors_[j] * in;
      }
    }
    v->swap(work_);
    before *= n;
  }
}

void KroneckerPreconditioner::Apply(const Eigen::VectorXd& r, Eigen::VectorXd* z) const {
  *z = r;
  ModeProducts(true, z);
  z->array() *= inverse_eigenvalues_.array();
  ModeProducts(false, z);
}

ConjugateGradientResult SolveByConjugateGradients(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                                  const Eigen::VectorXd& y, double lambda,
                                                  const Eigen::VectorXd& omega_ref, double tolerance,
                                                  int max_iterations, const KroneckerPreconditioner* kronecker,
                                                  Eigen::VectorXd* omega) {
  const int n = static_cast<int>(phi.row_start.size()) - 1;
  const Eigen::VectorXd b = SparseRightHandSide(phi, weights, y) + lambda * omega_ref;
  // The Jacobi preconditioner: the diagonal of the normal matrix.
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(phi.num_rules, lambda);
  for (int k = 0; k < n; ++k) {
    const double w = (weights.size() ? weights[k] : 1.0) / n;
    for (std::int64_t e = phi.row_start[k]; e < phi.row_start[k + 1]; ++e) {
      diagonal[phi.rules[e]] += w * phi.phi[e] * phi.phi[e];
    }
  }
  ConjugateGradientResult result;
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    omega->setZero(phi.num_rules);
    result.converged = true;
    return result;
  }
  const Eigen::VectorXd inverse_diagonal =
      (diagonal.array() > 0.0).select(diagonal.cwiseInverse(), Eigen::VectorXd::Ones(phi.num_rules));
  Eigen::VectorXd q(phi.num_rules);
  ApplyNormalMatrix(phi, weights, lambda, *omega, &q);
  Eigen::VectorXd r = b - q;
  Eigen::VectorXd z;
  auto precondition = [&] {
    if (kronecker != nullptr) {
      kronecker->Apply(r, &z);
    } else {
      z = r.cwiseProduct(inverse_diagonal);
    }
  };
  precondition();
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  const double goal = tolerance * b_norm;
  double r_norm = r.norm();
  while (r_norm > goal && result.iterations < max_iterations) {
    ApplyNormalMatrix(phi, weights, lambda, p, &q);
    const double pq = p.dot(q);
    if (!(pq > 0.0)) break;  // not positive definite (lambda = 0 and rules without data)
    const double step = rz / pq;
    *omega += step * p;
    r -= step * q;
    r_norm = r.norm();
    ++result.iterations;
    precondition();
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  result.relative_residual = r_norm / b_norm;
  result.converged = r_norm <= goal;
  return result;
}

}  // namespace nf::internal
