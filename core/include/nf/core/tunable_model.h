// What a learner sees of a fuzzy model: its output, the basis its output is linear in, and its
// parameters in named blocks with the gradient of the output with respect to each block.
//
// A Takagi-Sugeno model is Y(x) = sum_l phi_l(x) y_l(x), with phi_l the normalised firing strengths
// (eq. 5) and y_l the consequent of rule l. Learners tune two kinds of parameters:
//  - consequents (ParameterBlock::kConsequents), in which Y is linear: Y(x) = r(x) . theta with the
//    regressor r(x) = dY/d theta. For zero-order consequents (FuzzySystem) theta = omega and r = phi;
//    for first-order consequents y_l = a_l0 + sum_j a_lj x_j, theta = (a_l0, a_l1, ..., a_lm) rule by
//    rule and r = phi (x) (1, x_1, ..., x_m).
//  - premises: the centres and widths of the membership functions (kCenters, kWidths), in which Y is
//    not linear; BlockGradient gives dY/d(block).
// Least squares, recursive least squares and the online gradient step (eq. 35) need Regressor and the
// consequent block alone; premise tuning needs Get/SetParameterBlock, BlockGradients and PremiseScales.
// None of them depends on how the rules are laid out (a grid of partitions, or one set per input for
// each rule). The batch members (OutputBatch, RegressorFactors, ConsequentGradientEpoch) have generic
// defaults written with the point-wise ones; a model overrides them with its own kernels.
//
// Thread safety: const member functions may be called concurrently.
#ifndef NF_CORE_TUNABLE_MODEL_H_
#define NF_CORE_TUNABLE_MODEL_H_

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nf/core/online_step.h"

namespace nf {

class OnlineGradientControlStep;

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The parameter blocks of a model. Values are ordered as the implementation documents.
enum class ParameterBlock {
  kConsequents,  // the parameters Y is linear in (see Regressor)
  kCenters,      // the centre of every membership function of the premises
  kWidths,       // the width of every membership function of the premises
  kShapes,       // the other shape parameters of the premises (a bell's slope, a trapezoid's plateau and
                 // right ramp, a triangle's right half-width), as the implementation documents; empty
                 // for models that tune none (FuzzySystem)
};

// "consequents", "centers", "widths", "shapes".
std::string ToString(ParameterBlock block);
// The block named `name`; false (and *block unchanged) for an unknown name.
bool FromString(const std::string& name, ParameterBlock* block);

// Where a premise parameter lives, for bounds and scales (one per value of kCenters and kWidths, in
// their order).
struct PremiseScale {
  int input = 0;              // the input whose membership function it belongs to
  double lo = 0.0, hi = 1.0;  // that input's universe
  double spacing = 1.0;       // (hi - lo) / max(1, n - 1) for the n sets of that input's premises
};

// The regressors of many points as Kronecker products of short factors (last factor fastest):
//   r(x_k) = f_0(x_k) (x) f_1(x_k) (x) ... (x) f_{F-1}(x_k).
// For the zero-order grid the factors are the normalised memberships of each input; a first-order grid
// adds the factor (1, x_1, ..., x_m). Least squares exploits the product to build its normal equations.
struct FactoredRegressors {
  std::vector<int> sizes;    // length of factor f
  std::vector<int> offsets;  // first column of factor f in `factors`
  RowMatrixXd factors;       // row k: the factors of point k, concatenated
  // Per point: 1 if row k holds its factors; 0 where r(x_k) is not such a product (take Regressor).
  std::vector<char> factored;
};

class TunableModel {
 public:
  virtual ~TunableModel() = default;

  virtual int num_inputs() const = 0;
  virtual int num_rules() const = 0;
  // The names of the inputs, in the order of x (learners check them against the data's).
  virtual std::vector<std::string> input_names() const = 0;
  // The first input with a premise set that is not Gaussian, or -1 if every set is Gaussian (learners
  // whose width block assumes one Gaussian width per set refuse the others).
  virtual int FirstNonGaussianInput() const = 0;

  // Y(x). Requires x.size() == num_inputs().
  virtual double Output(std::span<const double> x) const = 0;
  // Y(x) and r(x) = dY/d(consequents) into *r (size ParameterBlockSize(kConsequents)), so that
  // Y(x) = r(x) . GetParameterBlock(kConsequents).
  virtual double Regressor(std::span<const double> x, Eigen::VectorXd* r) const = 0;
  // Y(x) and dY/d(block) into *gradient (size ParameterBlockSize(block)).
  virtual double BlockGradient(std::span<const double> x, ParameterBlock block,
                               Eigen::VectorXd* gradient) const = 0;
  // BlockGradient of several blocks at one point (gradients[i] for blocks[i]; same sizes), in one pass
  // where the model can. The default calls BlockGradient per block.
  virtual double BlockGradients(std::span<const double> x, std::span<const ParameterBlock> blocks,
                                std::span<Eigen::VectorXd* const> gradients) const;

  // BlockGradients of premise blocks (kCenters, kWidths, kShapes) at many points, from the factors
  // `factors` = RegressorFactors(x) of this model: at every row k of x with factors.factored[k], Y(x_k)
  // into y[k] and the gradients of `blocks` side by side (in their order) into row k of *gradients
  // (x.rows() x the sum of their sizes); the other rows are left as they are. Returns false (nothing
  // written) where the model has no such form (the default): then take BlockGradients point by point.
  virtual bool PremiseGradientsFromFactors(const Eigen::Ref<const RowMatrixXd>& x,
                                           const FactoredRegressors& factors,
                                           std::span<const ParameterBlock> blocks,
                                           Eigen::Ref<Eigen::VectorXd> y,
                                           Eigen::Ref<RowMatrixXd> gradients) const;

  // Y at every row of x (num_inputs() columns) into y (size x.rows()). The default calls Output.
  virtual void OutputBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;
  // The regressors of every row of x as Kronecker products (FactoredRegressors); false if the model has
  // no such form (the default), then take Regressor point by point.
  virtual bool RegressorFactors(const Eigen::Ref<const RowMatrixXd>& x, FactoredRegressors* out) const;

  // One step of eq. (35) on the consequents, for E = 0.5 (target - Y(x))^2:
  //   theta <- theta + alpha (target - Y(x)) r(x).
  // Returns Y(x) before the step; leaves theta unchanged if alpha (target - Y) is not finite. The
  // default forms r by Regressor.
  virtual double ConsequentGradientStep(std::span<const double> x, double target, double alpha);
  // ConsequentGradientStep for every row of x in turn (targets[k] that of row k). Returns the sum of
  // the squared errors (target - Y(x))^2 before each step.
  virtual double ConsequentGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha);
  // The control step of the feedback-error loop (OnlineStep, eq. 37) with the learning rate alpha: if
  // step.update, eq. (35) at step.x with the error step.error, kept only within step.max_abs_conclusion;
  // then Y(step.x_next). `cache` is what a fused kernel keeps between the steps of one learner (the
  // memberships of the last x_next, a bound on the consequents); its owner Reset()s it when anything
  // else changes the model. The default ignores it and takes the generic path, OnlineGradientUpdate
  // (ConsequentGradientStep) bounded by BoundedConclusionUpdate, then Output (nf/core/online_gradient.h);
  // FuzzySystem's override is OnlineGradientControlStep::Step, the same up to rounding.
  virtual OnlineStepResult ConsequentControlStep(double alpha, const OnlineStep& step,
                                                 OnlineGradientControlStep* cache);

  virtual int ParameterBlockSize(ParameterBlock block) const = 0;
  virtual Eigen::VectorXd GetParameterBlock(ParameterBlock block) const = 0;
  // The consequent block without a copy (valid until the model next changes).
  virtual const Eigen::VectorXd& Consequents() const = 0;
  // One PremiseScale per value of the premise blocks (kCenters, kWidths), in their order.
  virtual std::vector<PremiseScale> PremiseScales() const = 0;
  // Throws InputError if values has the wrong size or makes the model invalid (a value not finite, a
  // partition no longer valid: Partition::IsValid); the model is then unchanged.
  virtual void SetParameterBlock(ParameterBlock block, const Eigen::Ref<const Eigen::VectorXd>& values) = 0;

  // A copy of the model (same parameters and structure).
  virtual std::unique_ptr<TunableModel> Clone() const = 0;

 protected:
  TunableModel() = default;
  TunableModel(const TunableModel&) = default;
  TunableModel(TunableModel&&) = default;
  TunableModel& operator=(const TunableModel&) = default;
  TunableModel& operator=(TunableModel&&) = default;
};

// Rows per block of ParallelOutputBatch (a multiple of the grid's 16-point SIMD blocks).
inline constexpr int kOutputBatchBlockRows = 512;

// model.OutputBatch(x, y) on `threads` threads (<= 0: every core; nf/core/parallel.h): the rows in
// fixed blocks of kOutputBatchBlockRows (also on one thread), each block one OutputBatch call, so y is
// the same, bit for bit, for every thread count. Models whose rows are evaluated each on its own
// (FuzzySystem, RuleBaseModel) give the values of one OutputBatch call.
void ParallelOutputBatch(const TunableModel& model, const Eigen::Ref<const RowMatrixXd>& x,
                         Eigen::Ref<Eigen::VectorXd> y, int threads);

}  // namespace nf

#endif  // NF_CORE_TUNABLE_MODEL_H_
