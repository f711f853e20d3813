// The residuals of a fuzzy model on a block of samples as a Ceres cost function (used by `ls_widths`,
// and by the tests that check its analytic Jacobian against ceres::NumericDiffCostFunction).
//
// Residual k (k in [begin, end)):  r_k = (Y(x_k) - y_k) / sqrt(N),  N = data.num_samples(), so that
// Ceres' 0.5 sum r^2 is the learners' cost 0.5 * MSE. Parameter blocks, in order:
//   0: the conclusions (num_rules);
//   1: the widths of every Gaussian set, input by input, set by set (if `widths`);
//   2: the centres, in the same order (if `centers`).
// Evaluate() returns false (Ceres rejects the step) if a width is not positive or centres are unordered.
#ifndef NF_IDENTIFICATION_FUZZY_RESIDUALS_H_
#define NF_IDENTIFICATION_FUZZY_RESIDUALS_H_

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/identification/dataset.h"

namespace nf {

class FuzzyResidualBlock : public ceres::CostFunction {
 public:
  // `data` must outlive the block. `structure` supplies shapes, heights and the parameters not tuned.
  FuzzyResidualBlock(const FuzzySystem& structure, const Dataset* data, int begin, int end, bool widths,
                     bool centers);
  // The same, sharing one copy of the structure between many blocks (e.g. one block per sample, as a
  // robust loss needs: Ceres applies a loss to the squared norm of a whole block).
  FuzzyResidualBlock(std::shared_ptr<const FuzzySystem> structure, const Dataset* data, int begin, int end,
                     bool widths, bool centers);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // Flattened widths / centres of every set of `model`.
  static std::vector<double> Widths(const FuzzySystem& model);
  static std::vector<double> Centers(const FuzzySystem& model);
  // Writes flattened widths / centres (null: unchanged) and conclusions into `model`. Returns false
  // (model partially updated) if a partition would be invalid.
  static bool Apply(const double* conclusions, const double* widths, const double* centers,
                    FuzzySystem* model);

 private:
  std::shared_ptr<const FuzzySystem> structure_;
  const Dataset* data_;
  int begin_, end_;
  bool widths_, centers_;
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_FUZZY_RESIDUALS_H_
