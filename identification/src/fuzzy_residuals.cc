#include "nf/identification/fuzzy_residuals.h"

#include <cmath>
#include <span>

namespace nf {

FuzzyResidualBlock::FuzzyResidualBlock(const FuzzySystem& structure, const Dataset* data, int begin, int end,
                                       bool widths, bool centers)
    : FuzzyResidualBlock(std::make_shared<const FuzzySystem>(structure), data, begin, end, widths, centers) {}

FuzzyResidualBlock::FuzzyResidualBlock(std::shared_ptr<const FuzzySystem> structure, const Dataset* data,
                                       int begin, int end, bool widths, bool centers)
    : structure_(std::move(structure)),
      data_(data),
      begin_(begin),
      end_(end),
      widths_(widths),
      centers_(centers) {
  set_num_residuals(end - begin);
  const int num_sets = static_cast<int>(Widths(*structure_).size());
  mutable_parameter_block_sizes()->push_back(structure_->num_rules());
  if (widths) mutable_parameter_block_sizes()->push_back(num_sets);
  if (centers) mutable_parameter_block_sizes()->push_back(num_sets);
}

std::vector<double> FuzzyResidualBlock::Widths(const FuzzySystem& model) {
  std::vector<double> w;
  for (const auto& p : model.inputs()) {
    for (const auto& s : p.sets) w.push_back(s.width);
  }
  return w;
}

std::vector<double> FuzzyResidualBlock::Centers(const FuzzySystem& model) {
  std::vector<double> c;
  for (const auto& p : model.inputs()) {
    for (const auto& s : p.sets) c.push_back(s.center);
  }
  return c;
}

bool FuzzyResidualBlock::Apply(const double* conclusions, const double* widths, const double* centers,
                               FuzzySystem* model) {
  const bool finite = model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> omega) {
    for (Eigen::Index l = 0; l < omega.size(); ++l) {
      if (!std::isfinite(conclusions[l])) return false;
      omega[l] = conclusions[l];
    }
    return true;
  });
  if (!finite) return false;
  int index = 0;
  for (int j = 0; j < model->num_inputs(); ++j) {
    Partition p = model->input(j);
    for (auto& s : p.sets) {
      if (widths != nullptr) s.width = widths[index];
      if (centers != nullptr) s.center = centers[index];
      ++index;
    }
    if (widths == nullptr && centers == nullptr) continue;
    std::string error;
    if (!p.IsValid(&error)) return false;
    model->SetPartition(j, std::move(p));
  }
  return true;
}

bool FuzzyResidualBlock::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  FuzzySystem model = *structure_;
  if (!Apply(parameters[0],
             widths_ ? parameters[1] : nullptr,
             centers_ ? parameters[widths_ ? 2 : 1] : nullptr,
             &model)) {
    return false;
  }
  const double scale = 1.0 / std::sqrt(static_cast<double>(data_->num_samples()));
  const int rules = model.num_rules();
  const int num_sets = static_cast<int>(parameter_block_sizes().size() > 1 ? parameter_block_sizes()[1] : 0);
  const bool need = jacobians != nullptr;
  ModelGradient gradient;
  for (int k = begin_; k < end_; ++k) {
    std::span<const double> x(data_->inputs.row(k).data(), data_->inputs.cols());
    const int row = k - begin_;
    if (!need) {
      residuals[row] = scale * (model.Evaluate(x) - data_->outputs[k]);
      continue;
    }
    residuals[row] = scale * (model.EvaluateWithGradient(x, &gradient) - data_->outputs[k]);
    if (jacobians[0] != nullptr) {
      for (int l = 0; l < rules; ++l) jacobians[0][row * rules + l] = scale * gradient.d_conclusions[l];
    }
    auto fill = [&](double* jac, const std::vector<Eigen::VectorXd>& g) {
      if (jac == nullptr) return;
      int index = 0;
      for (const auto& gj : g) {
        for (Eigen::Index i = 0; i < gj.size(); ++i, ++index) jac[row * num_sets + index] = scale * gj[i];
      }
    };
    if (widths_) fill(jacobians[1], gradient.d_widths);
    if (centers_) fill(jacobians[widths_ ? 2 : 1], gradient.d_centers);
  }
  return true;
}

}  // namespace nf
