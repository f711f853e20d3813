#include "nf/identification/fuzzy_residuals.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <exception>
#include <span>

#include "nf/core/check.h"
#include "nf/identification/least_squares_learners.h"

namespace nf {

namespace {
// The relative shift delta of the Cholesky factor of CompressedResiduals: far below both the rounding
// of a Gauss-Newton matrix of condition 1e12 and Levenberg-Marquardt's own damping (at least 1e-6
// diag(H)); raised tenfold, up to 1e4 x, where rounding leaves H + delta diag(H) not positive definite.
constexpr double kRelativeShift = 1e-13;
}  // namespace

bool WriteParameterBlocks(double const* const* parameters, const std::vector<ParameterBlock>& blocks,
                          TunableModel* model) {
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Eigen::Map<const Eigen::VectorXd> values(parameters[b], model->ParameterBlockSize(blocks[b]));
    if (!values.allFinite()) return false;
    if (blocks[b] == ParameterBlock::kConsequents ? model->Consequents() == values
                                                  : model->GetParameterBlock(blocks[b]) == values) {
      continue;
    }
    try {
      model->SetParameterBlock(blocks[b], values);
    } catch (const std::exception&) {
      return false;  // e.g. centres out of order: Ceres rejects the step
    }
  }
  return true;
}

TunableModelResiduals::TunableModelResiduals(TunableModel* model, const Dataset* data, int begin, int end,
                                             std::vector<ParameterBlock> blocks)
    : model_(model), data_(data), begin_(begin), end_(end), blocks_(std::move(blocks)) {
  set_num_residuals(end - begin);
  for (ParameterBlock b : blocks_) mutable_parameter_block_sizes()->push_back(model_->ParameterBlockSize(b));
}

bool TunableModelResiduals::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  if (!WriteParameterBlocks(parameters, blocks_, model_)) return false;
  const double scale = 1.0 / std::sqrt(static_cast<double>(data_->num_samples()));
  bool need = false;
  for (std::size_t b = 0; jacobians != nullptr && b < blocks_.size(); ++b) need |= jacobians[b] != nullptr;
  std::vector<Eigen::VectorXd> gradients(blocks_.size());
  std::vector<Eigen::VectorXd*> pointers;
  for (Eigen::VectorXd& g : gradients) pointers.push_back(&g);
  for (int k = begin_; k < end_; ++k) {
    const std::span<const double> x(data_->inputs.row(k).data(), data_->inputs.cols());
    const int row = k - begin_;
    if (!need) {
      residuals[row] = scale * (model_->Output(x) - data_->outputs[k]);
      continue;
    }
    residuals[row] = scale * (model_->BlockGradients(x, blocks_, pointers) - data_->outputs[k]);
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      const Eigen::Index size = gradients[b].size();
      Eigen::Map<Eigen::VectorXd>(jacobians[b] + row * size, size) = scale * gradients[b];  // row-major row
    }
  }
  return true;
}

CompressedResiduals::CompressedResiduals(TunableModel* model, const Dataset* data,
                                         std::vector<ParameterBlock> blocks, int threads)
    : model_(model), data_(data), blocks_(std::move(blocks)), threads_(threads) {
  NF_DEMAND(!blocks_.empty() && blocks_[0] == ParameterBlock::kConsequents);
  for (ParameterBlock b : blocks_) {
    mutable_parameter_block_sizes()->push_back(model_->ParameterBlockSize(b));
    num_parameters_ += model_->ParameterBlockSize(b);
  }
  set_num_residuals(num_parameters_ + 1);
}

bool CompressedResiduals::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  if (!WriteParameterBlocks(parameters, blocks_, model_)) return false;
  const int n = data_->num_samples(), p = num_parameters_;
  const double inv_n = 1.0 / n;
  bool need = false;
  for (std::size_t b = 0; jacobians != nullptr && b < blocks_.size(); ++b) need |= jacobians[b] != nullptr;
  std::fill(residuals, residuals + p, 0.0);
  if (!need) {
    Eigen::VectorXd y(n);
    model_->OutputBatch(data_->inputs, y);
    residuals[p] = std::sqrt((y - data_->outputs).squaredNorm() * inv_n);
    return std::isfinite(residuals[p]);
  }
  // Ceres' projected line search (bounds) asks for the gradient at the candidate point and, once the
  // step is accepted, for the Jacobian at the same point again: the second is the first one's copy.
  Eigen::VectorXd point(p);
  for (std::size_t b = 0, column = 0; b < blocks_.size(); column += parameter_block_sizes()[b], ++b) {
    point.segment(column, parameter_block_sizes()[b]) =
        Eigen::Map<const Eigen::VectorXd>(parameters[b], parameter_block_sizes()[b]);
  }
  if (!(cached_point_.size() == p && cached_point_ == point)) {
    cached_point_.resize(0);
    if (!EvaluateSquareRoot(&cached_residuals_, &cached_root_)) return false;
    cached_point_ = point;
  }
  Eigen::Map<Eigen::VectorXd>(residuals, p + 1) = cached_residuals_;
  for (std::size_t b = 0, column = 0; b < blocks_.size(); column += parameter_block_sizes()[b], ++b) {
    if (jacobians[b] == nullptr) continue;
    const int size = parameter_block_sizes()[b];
    Eigen::Map<RowMatrixXd> jacobian(jacobians[b], p + 1, size);
    jacobian.topRows(p) = cached_root_.middleCols(column, size);
    jacobian.row(p).setZero();
  }
  return true;
}

bool CompressedResiduals::EvaluateSquareRoot(Eigen::VectorXd* residuals, Eigen::MatrixXd* root) const {
  const int n = data_->num_samples(), p = num_parameters_;
  const double inv_n = 1.0 / n;
  const int rules = model_->ParameterBlockSize(ParameterBlock::kConsequents), premises = p - rules;
  // H (lower triangle), g and c of the class comment.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
  double c = 0.0;
  {
    Eigen::MatrixXd gram;
    Eigen::VectorXd rhs;
    ConclusionsNormalEquations(*model_, *data_, Eigen::VectorXd(), &gram, &rhs, threads_);
    h.topLeftCorner(rules, rules).triangularView<Eigen::Lower>() = gram.triangularView<Eigen::Lower>();
  }
  // Per block of samples, A = the Jacobian rows side by side (p x samples: the basis over the premise
  // gradients): g += A e and H's premise columns += A D', D = A's premise rows (one GEMM).
  constexpr int kBlock = 256;  // samples per GEMM block
  Eigen::MatrixXd rows(p, kBlock);
  Eigen::VectorXd errors(kBlock);
  Eigen::MatrixXd premise_columns = Eigen::MatrixXd::Zero(p, premises);
  std::vector<Eigen::VectorXd> gradients(blocks_.size());
  std::vector<Eigen::VectorXd*> pointers;
  for (Eigen::VectorXd& v : gradients) pointers.push_back(&v);
  int m = 0;
  auto flush = [&] {
    if (m == 0) return;
    const auto e = errors.head(m);
    const auto a = rows.leftCols(m);
    g.noalias() += a * e;
    c += e.squaredNorm();
    if (premises > 0) premise_columns.noalias() += a * a.bottomRows(premises).transpose();
    m = 0;
  };
  for (int k = 0; k < n; ++k) {
    const std::span<const double> x(data_->inputs.row(k).data(), data_->inputs.cols());
    errors[m] = model_->BlockGradients(x, blocks_, pointers) - data_->outputs[k];
    for (std::size_t b = 0, row = 0; b < blocks_.size(); row += gradients[b].size(), ++b) {
      rows.col(m).segment(row, gradients[b].size()) = gradients[b];
    }
    if (++m == kBlock) flush();
  }
  flush();
  c *= inv_n;
  g *= inv_n;
  if (!std::isfinite(c) || !g.allFinite()) return false;
  h.bottomRows(premises) = inv_n * premise_columns.transpose();  // its lower triangle is H's
  // J~ without its last row (zero) = L', and L^-1 g, from H + delta diag(H) (delta below).
  const Eigen::VectorXd diagonal = h.diagonal();
  for (double delta = kRelativeShift; delta <= 1e4 * kRelativeShift; delta *= 10.0) {
    for (int i = 0; i < p; ++i) h(i, i) = diagonal[i] > 0.0 ? (1.0 + delta) * diagonal[i] : 1.0;
    const Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(h);
    if (llt.info() != Eigen::Success) continue;
    const Eigen::VectorXd projected = llt.matrixL().solve(g);
    if (!projected.allFinite()) continue;
    residuals->resize(p + 1);
    residuals->head(p) = projected;
    (*residuals)[p] = std::sqrt(std::max(0.0, c - projected.squaredNorm()));
    *root = llt.matrixU();
    return true;
  }
  return false;
}

}  // namespace nf
