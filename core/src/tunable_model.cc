// The generic members of TunableModel, written with its point-wise members alone.
#include "nf/core/tunable_model.h"

#include <algorithm>
#include <cmath>

#include "nf/core/check.h"
#include "nf/core/online_gradient.h"
#include "nf/core/parallel.h"

namespace nf {

std::string ToString(ParameterBlock block) {
  switch (block) {
    case ParameterBlock::kConsequents:
      return "consequents";
    case ParameterBlock::kCenters:
      return "centers";
    case ParameterBlock::kWidths:
      return "widths";
    case ParameterBlock::kShapes:
      return "shapes";
  }
  return "unknown";
}

bool FromString(const std::string& name, ParameterBlock* block) {
  for (ParameterBlock b : {ParameterBlock::kConsequents, ParameterBlock::kCenters, ParameterBlock::kWidths,
                           ParameterBlock::kShapes}) {
    if (name == ToString(b)) {
      *block = b;
      return true;
    }
  }
  return false;
}

double TunableModel::BlockGradients(std::span<const double> x, std::span<const ParameterBlock> blocks,
                                    std::span<Eigen::VectorXd* const> gradients) const {
  NF_DEMAND(blocks.size() == gradients.size());
  double y = 0.0;
  for (size_t i = 0; i < blocks.size(); ++i) y = BlockGradient(x, blocks[i], gradients[i]);
  return blocks.empty() ? Output(x) : y;
}

void TunableModel::OutputBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y) const {
  NF_DEMAND(y.size() == x.rows());
  for (Eigen::Index k = 0; k < x.rows(); ++k)
    y[k] = Output(std::span<const double>(x.row(k).data(), x.cols()));
}

bool TunableModel::RegressorFactors(const Eigen::Ref<const RowMatrixXd>&, FactoredRegressors*) const {
  return false;
}

bool TunableModel::PremiseGradientsFromFactors(const Eigen::Ref<const RowMatrixXd>&,
                                               const FactoredRegressors&, std::span<const ParameterBlock>,
                                               Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<RowMatrixXd>) const {
  return false;
}

double TunableModel::ConsequentGradientStep(std::span<const double> x, double target, double alpha) {
  Eigen::VectorXd r;
  const double y = Regressor(x, &r);
  const double step = alpha * (target - y);  // eq. (35)
  if (std::isfinite(step)) SetParameterBlock(ParameterBlock::kConsequents, Consequents() + step * r);
  return y;
}

double TunableModel::ConsequentGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                             const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha) {
  NF_DEMAND(targets.size() == x.rows());
  double sse = 0.0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y =
        ConsequentGradientStep(std::span<const double>(x.row(k).data(), x.cols()), targets[k], alpha);
    sse += (targets[k] - y) * (targets[k] - y);
  }
  return sse;
}

OnlineStepResult TunableModel::ConsequentControlStep(double alpha, const OnlineStep& step,
                                                     OnlineGradientControlStep*) {
  OnlineStepResult result;
  if (step.update) {
    result = BoundedConclusionUpdate(
        step.max_abs_conclusion, this, [&] { return OnlineGradientUpdate(alpha, step.x, step.error, this); });
  }
  result.prediction = Output(step.x_next);  // eq. (37)
  return result;
}

void ParallelOutputBatch(const TunableModel& model, const Eigen::Ref<const RowMatrixXd>& x,
                         Eigen::Ref<Eigen::VectorXd> y, int threads) {
  NF_DEMAND(y.size() == x.rows());
  const Eigen::Index rows = x.rows();
  const int blocks = static_cast<int>((rows + kOutputBatchBlockRows - 1) / kOutputBatchBlockRows);
  ParallelFor(blocks, threads, [&](int b) {
    const Eigen::Index first = static_cast<Eigen::Index>(b) * kOutputBatchBlockRows;
    const Eigen::Index count = std::min<Eigen::Index>(kOutputBatchBlockRows, rows - first);
    model.OutputBatch(x.middleRows(first, count), y.segment(first, count));
  });
}

}  // namespace nf
