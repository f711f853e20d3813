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
// consequent block alone; premise tuning needs Get/SetParameterBlock and BlockGradient. None of them
// depends on how the rules are laid out (a grid of partitions, or one set per input for each rule).
//
// Thread safety: const member functions may be called concurrently.
#ifndef NF_CORE_TUNABLE_MODEL_H_
#define NF_CORE_TUNABLE_MODEL_H_

#include <Eigen/Core>
#include <span>
#include <string>

namespace nf {

// The parameter blocks of a model. Values are ordered as the implementation documents.
enum class ParameterBlock {
  kConsequents,  // the parameters Y is linear in (see Regressor)
  kCenters,      // the centre of every membership function of the premises
  kWidths,       // the width of every membership function of the premises
};

// "consequents", "centers", "widths".
std::string ToString(ParameterBlock block);
// The block named `name`; false (and *block unchanged) for an unknown name.
bool FromString(const std::string& name, ParameterBlock* block);

class TunableModel {
 public:
  virtual ~TunableModel() = default;

  virtual int num_inputs() const = 0;
  virtual int num_rules() const = 0;

  // Y(x). Requires x.size() == num_inputs().
  virtual double Output(std::span<const double> x) const = 0;
  // Y(x) and r(x) = dY/d(consequents) into *r (size ParameterBlockSize(kConsequents)), so that
  // Y(x) = r(x) . GetParameterBlock(kConsequents).
  virtual double Regressor(std::span<const double> x, Eigen::VectorXd* r) const = 0;
  // Y(x) and dY/d(block) into *gradient (size ParameterBlockSize(block)).
  virtual double BlockGradient(std::span<const double> x, ParameterBlock block,
                               Eigen::VectorXd* gradient) const = 0;

  virtual int ParameterBlockSize(ParameterBlock block) const = 0;
  virtual Eigen::VectorXd GetParameterBlock(ParameterBlock block) const = 0;
  // Throws InputError if values has the wrong size or makes the model invalid (a value not finite, a
  // partition no longer valid: Partition::IsValid); the model is then unchanged.
  virtual void SetParameterBlock(ParameterBlock block, const Eigen::Ref<const Eigen::VectorXd>& values) = 0;

 protected:
  TunableModel() = default;
  TunableModel(const TunableModel&) = default;
  TunableModel(TunableModel&&) = default;
  TunableModel& operator=(const TunableModel&) = default;
  TunableModel& operator=(TunableModel&&) = default;
};

}  // namespace nf

#endif  // NF_CORE_TUNABLE_MODEL_H_
