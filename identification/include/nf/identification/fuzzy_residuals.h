// The residuals of a tunable model (nf/core/tunable_model.h) as Ceres cost functions, used by `ls_widths`
// and `lm`: per block of samples (TunableModelResiduals) and for all samples in square-root information
// form (CompressedResiduals). Both write the parameters Ceres passes into one working model.
#ifndef NF_IDENTIFICATION_FUZZY_RESIDUALS_H_
#define NF_IDENTIFICATION_FUZZY_RESIDUALS_H_

#include <ceres/cost_function.h>

#include <vector>

#include "nf/core/tunable_model.h"
#include "nf/identification/dataset.h"

namespace nf {

// The residuals r_k = (Y(x_k) - y_k) / sqrt(N) of a TunableModel on samples [begin, end) of `data`
// (N = data.num_samples(), so that Ceres' 0.5 sum r^2 is the learners' cost 0.5 * MSE), as a Ceres cost
// function whose parameter blocks are `blocks` in order (e.g. consequents, centres, widths).
// Evaluate() writes the parameters into `model` (only if they differ from what it holds, so that the
// blocks of one evaluation share the work), then evaluates it; it returns false (Ceres rejects the
// step) if the model refuses them (not finite, an invalid partition). The Jacobian of block b is
// dY/d(block b) / sqrt(N), every block from one TunableModel::BlockGradients per sample. `model` and
// `data` must outlive the cost function and the model is changed by Evaluate: one solver thread only.
class TunableModelResiduals : public ceres::CostFunction {
 public:
  TunableModelResiduals(TunableModel* model, const Dataset* data, int begin, int end,
                        std::vector<ParameterBlock> blocks);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  TunableModel* model_;
  const Dataset* data_;
  int begin_, end_;
  std::vector<ParameterBlock> blocks_;
};

// Writes parameters[b] into block blocks[b] of `model` where they differ from what it holds. Returns
// false (the model then holds some of them) if a value is not finite or the model refuses them.
bool WriteParameterBlocks(double const* const* parameters, const std::vector<ParameterBlock>& blocks,
                          TunableModel* model);

// The residuals of a TunableModel on every sample of `data` in square-root information form: P + 1
// residuals for the P parameters of `blocks` (blocks[0] must be kConsequents), with the same cost, cost
// gradient and Gauss-Newton matrix (up to 1e-13 of its diagonal) as TunableModelResiduals on all N
// samples, so that Ceres takes the
// same Levenberg-Marquardt steps while its linear solver sees P + 1 rows instead of N.
//
// With the N x P Jacobian J of r (r as in TunableModelResiduals), H = J'J, g = J'r and c = |r|^2:
//   H + delta diag(H) = L L' (Cholesky), J~ = [L'; 0], r~ = [L^-1 g; sqrt(c - |L^-1 g|^2)],
// so that J~'r~ = g, |r~|^2 = c and J~'J~ = H + delta diag(H) (g' (H + delta diag(H))^-1 g <= c: the
// root is real). delta = 1e-13 keeps the factor defined where H is singular or rounding makes it
// indefinite (raised tenfold up to 1e-9 where the factor still fails); a zero diagonal entry (a
// parameter no sample reaches) becomes 1 (its step is then 0, as g's entry is). H is assembled from
// its blocks:
//  - consequents x consequents: Phi'Phi / N by ConclusionsNormalEquations (the normal equations of
//    ls_conclusions, from the model's RegressorFactors where it has them);
//  - premises x (consequents, premises) and g: one BlockGradients per sample, multiplied out by GEMMs
//    over blocks of samples.
// A cost-only evaluation (jacobians null) is one OutputBatch: r~ = [0; sqrt(c)]. Evaluate() writes the
// parameters into `model` as TunableModelResiduals does (same ownership and threading). A Jacobian
// evaluation at the parameters of the previous one returns that one's result. The normal equations'
// assembly runs on `threads` threads (ConclusionsNormalEquations; the same bits for every count).
class CompressedResiduals : public ceres::CostFunction {
 public:
  CompressedResiduals(TunableModel* model, const Dataset* data, std::vector<ParameterBlock> blocks,
                      int threads = 1);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  TunableModel* model_;
  const Dataset* data_;
  // r~ and J~ without its last row at the current parameters of `model_`; false if not finite or the
  // factor fails.
  bool EvaluateSquareRoot(Eigen::VectorXd* residuals, Eigen::MatrixXd* root) const;

  std::vector<ParameterBlock> blocks_;
  int threads_ = 1;
  int num_parameters_ = 0;
  // The last Jacobian evaluation: its parameters (all blocks in order; empty: none), r~ and J~.
  mutable Eigen::VectorXd cached_point_, cached_residuals_;
  mutable Eigen::MatrixXd cached_root_;
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_FUZZY_RESIDUALS_H_
