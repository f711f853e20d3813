// A Takagi-Sugeno model on an explicit rule base: every input has a universe and a list of sets of any
// shape (membership_function.h), and each rule names one set per input.
//
// Rule l: IF x_1 is A_1^(s_l1) and ... and x_m is A_m^(s_lm) THEN y = y_l(x), with the consequent
//   order 0:  y_l = b_l                          (theta_l = (b_l))
//   order 1:  y_l = a_l0 + a_l1 x_1 + ... + a_lm x_m   (theta_l = (a_l0, a_l1, ..., a_lm))
// and the output, eq. (5) with the firing strengths of eq. (27),
//   Y(x) = sum_l d_l(x) y_l(x) / sum_l d_l(x),   d_l(x) = T_j mu_{A_j^(s_lj)}(x_j),
// T the product (default) or the minimum. The consequent block theta is (theta_0, theta_1, ...), rule by
// rule, so Y = r . theta with r = phi (x) (1, x_1, ..., x_m) for order 1 (tunable_model.h).
//
// Two layouts are this one structure:
//  - Grid(): every combination of one set per input is a rule (rules row-major, the last input fastest,
//    as FuzzySystem numbers them); the sets, and so the premise parameters, are shared between rules
//    (Jang's ANFIS grid partition).
//  - Scatter(): every input has exactly one set per rule and rule l uses set l of every input (what
//    clustering produces: MATLAB's genfis2 / genfis3).
// Any other list of rules (a subset of the grid, sets shared by some rules) is accepted by the
// constructor, also rules that do not care about some inputs (set kDontCare: that input's membership is
// 1 in the rule, as fuzzylite's rules that do not mention an input and FIS rules with index 0).
//
// Out-of-universe and underflow policy (as FuzzySystem's; never NaN or Inf for finite input):
//  1. Every input is clamped to its universe [lo, hi] before fuzzification, in the memberships and in
//     the first-order consequents alike, so the model is constant beyond its universe along each axis.
//  2. Where the firing strengths underflow (sum_l d_l < 1e-290, e.g. narrow Gaussians far from every
//     centre) they are recomputed in the log domain relative to the largest one:
//     d_l / d_max = exp(log d_l - log d_max). The result is exact, not an approximation.
//  3. If every firing strength is exactly 0 (triangles or trapezoids outside their supports), Y is the
//     consequent of the rule whose sets are nearest: the least sum over its inputs of
//     MembershipFunction::SupportDistance (for the minimum t-norm, the least largest distance); the
//     first such rule on ties. Its regressor is that rule's (phi = 1 there) and premise gradients are 0.
// Wherever a piecewise-linear set has a kink, derivatives are one-sided as membership_function.h
// documents (the limit from the right, also at a rising foot where the membership is 0); for the
// minimum t-norm they are the subgradients of the set that attains the minimum (the first input on
// ties), 0 for a rule whose minimum is 0 (as FuzzySystem's).
//
// Parameter blocks (TunableModel), over the sets input by input, set by set (for Scatter: input j's
// sets are those of rules 0 .. R-1):
//  - kConsequents: theta as above, num_rules() x (order == 1 ? m + 1 : 1) values.
//  - kCenters / kWidths: the centre and width of every set (MembershipFunction::center / width);
//    PremiseScales has one entry per set.
//  - kShapes: for every set, in the same order, the parameters its shape has beyond centre, width and
//    height: none for a Gaussian, width_right for a triangle, slope for a bell, (plateau, width_right)
//    for a trapezoid. ShapeParameters() says which set and which parameter each value is.
// Heights are not tuned.
//
// Thread safety: const member functions may be called concurrently.
#ifndef NF_CORE_RULE_BASE_MODEL_H_
#define NF_CORE_RULE_BASE_MODEL_H_

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nf/core/membership_function.h"
#include "nf/core/partition.h"
#include "nf/core/t_norm.h"
#include "nf/core/tunable_model.h"

namespace nf {

class FuzzySystem;

// One input of a rule base: its name, its universe and its sets (in any order, of any shapes).
struct RuleBaseInput {
  // Variable name; a valid identifier ([A-Za-z_][A-Za-z0-9_]*), unique among the inputs.
  std::string name;
  // Universe of discourse; finite lo < hi. Inputs are clamped to [lo, hi].
  double lo = 0.0;
  double hi = 1.0;
  // At least one set, each valid (MembershipFunction::IsValid).
  std::vector<MembershipFunction> sets;

  // The name, universe and sets of a grid partition.
  static RuleBaseInput FromPartition(const Partition& partition);

  // Checks the above (not the uniqueness of the name); fills *error naming the field, value and bound.
  bool IsValid(std::string* error) const;
  bool operator==(const RuleBaseInput&) const = default;
};

// What one value of the kShapes block is.
struct ShapeParameter {
  enum class Kind { kWidthRight, kSlope, kPlateau };
  int input = 0;  // the input of the set
  int set = 0;    // the set's index in that input's list
  Kind kind = Kind::kSlope;
};

class RuleBaseModel final : public TunableModel {
 public:
  static constexpr int kMaxInputs = 64;
  static constexpr int kMaxRules = 1 << 20;
  // The set index of an input a rule does not care about (membership 1).
  static constexpr int kDontCare = -1;

  // An empty model (no inputs, no rules); usable only as a target of assignment.
  RuleBaseModel();
  // rules[l][j] is the set of input j used by rule l, or kDontCare. Consequents start at 0. Throws
  // InputError if an input is invalid, names repeat, there are no inputs or more than kMaxInputs, no
  // rules or more than kMaxRules, a rule does not name one valid set index (or kDontCare) per input or
  // is kDontCare for every input, order is not 0 or 1, the output name is empty, or the t-norm is not
  // product or minimum.
  RuleBaseModel(std::vector<RuleBaseInput> inputs, const std::vector<std::vector<int>>& rules, int order,
                std::string output_name, TNorm t_norm = TNorm::kProduct);

  // Every combination of one set per input, the last input fastest (Jang's grid partition).
  static RuleBaseModel Grid(std::vector<RuleBaseInput> inputs, int order, std::string output_name,
                            TNorm t_norm = TNorm::kProduct);
  // Rule l uses set l of every input; every input must have the same number of sets (the rules).
  static RuleBaseModel Scatter(std::vector<RuleBaseInput> inputs, int order, std::string output_name,
                               TNorm t_norm = TNorm::kProduct);
  // The zero-order grid `model` as a rule base: same inputs, sets, rule numbering, conclusions and
  // t-norm, so the same outputs (to rounding). Throws InputError for the bounded-difference t-norm.
  static RuleBaseModel FromFuzzySystem(const FuzzySystem& model);

  // Structure.
  int num_inputs() const override { return static_cast<int>(inputs_.size()); }
  int num_rules() const override { return num_rules_; }
  int order() const { return order_; }
  // Consequent parameters per rule: 1 (order 0) or m + 1 (order 1).
  int consequents_per_rule() const { return order_ == 1 ? num_inputs() + 1 : 1; }
  const std::vector<RuleBaseInput>& inputs() const { return inputs_; }
  const RuleBaseInput& input(int j) const { return inputs_[j]; }
  // The set of input j used by rule l, or kDontCare.
  int RuleSet(int rule, int j) const { return rule_sets_[static_cast<size_t>(rule) * num_inputs() + j]; }
  // rules[l][j], as the constructor takes them.
  std::vector<std::vector<int>> rules() const;
  const std::string& output_name() const { return output_name_; }
  void set_output_name(std::string name);
  TNorm t_norm() const { return t_norm_; }
  // Throws InputError for the bounded-difference t-norm.
  void set_t_norm(TNorm t_norm);
  std::vector<std::string> input_names() const override;
  int FirstNonGaussianInput() const override;
  // True if the rules are every combination of sets, in Grid()'s order.
  bool IsGrid() const;

  // Replaces input j's sets and universe (same number of sets). Throws InputError if it is invalid or
  // its name repeats another input's; the model is then unchanged.
  void SetInput(int j, RuleBaseInput input);

  // theta (kConsequents). Throws InputError if the size is wrong or a value is not finite.
  const Eigen::VectorXd& consequents() const { return consequents_; }
  void set_consequents(const Eigen::Ref<const Eigen::VectorXd>& theta);

  // Firing strengths d_l(x), eq. (27), after clamping, without the rescaling of the policy (so they may
  // all be 0). Returns sum_l d_l.
  double FiringStrengths(std::span<const double> x, Eigen::VectorXd* d) const;
  // Normalised firing strengths phi_l (the policy applies: they sum to 1). Returns Y(x).
  double NormalizedFiringStrengths(std::span<const double> x, Eigen::VectorXd* phi) const;

  // TunableModel. Output is eq. (5) as above (product t-norm: 8 rules per vector operation, in base 2
  // for Gaussian models; with at most 8 inputs, every set Gaussian or every set a bell with an integer
  // slope, in one pass over the rules by a kernel chosen at construction); OutputBatch is Output row
  // by row (the same values, bit for bit); Regressor phi (order 0) or phi (x) (1, xc) (order 1, xc the
  // clamped point); RegressorFactors keeps the default (false); BlockGradient(s) and Regressor return
  // Output's value. ConsequentGradientStep/Epoch and ConsequentControlStep keep TunableModel's generic
  // defaults.
  double Output(std::span<const double> x) const override;
  void OutputBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y) const override;
  double Regressor(std::span<const double> x, Eigen::VectorXd* r) const override;
  double BlockGradient(std::span<const double> x, ParameterBlock block,
                       Eigen::VectorXd* gradient) const override;
  // Every requested block from one pass over the rules.
  double BlockGradients(std::span<const double> x, std::span<const ParameterBlock> blocks,
                        std::span<Eigen::VectorXd* const> gradients) const override;
  int ParameterBlockSize(ParameterBlock block) const override;
  Eigen::VectorXd GetParameterBlock(ParameterBlock block) const override;
  const Eigen::VectorXd& Consequents() const override { return consequents_; }
  // One per set (kCenters, kWidths): its input, that input's universe, (hi - lo) / max(1, n_j - 1).
  std::vector<PremiseScale> PremiseScales() const override;
  // Throws InputError if values has the wrong size, a value is not finite, or a set becomes invalid
  // (naming the input, the set and the field); the model is then unchanged.
  void SetParameterBlock(ParameterBlock block, const Eigen::Ref<const Eigen::VectorXd>& values) override;
  std::unique_ptr<TunableModel> Clone() const override { return std::make_unique<RuleBaseModel>(*this); }

  // Which set and parameter every value of kShapes is, in its order.
  std::vector<ShapeParameter> ShapeParameters() const;

  // Exact equality (bit for bit) of every parameter used by each set's shape, the rules, the order, the
  // names and the t-norm.
  bool operator==(const RuleBaseModel& other) const;

  // Internal: the derived data of evaluation (rebuilt whenever the sets change).
  struct Derived;

 private:
  void Rebuild();
  void RebuildPaddedConsequents();
  double OutputGeneral(std::span<const double> x) const;

  std::vector<RuleBaseInput> inputs_;
  std::vector<int> rule_sets_;  // rule-major: rule l's set of input j at l * m + j
  int num_rules_ = 0;
  int order_ = 0;
  std::string output_name_ = "y";
  TNorm t_norm_ = TNorm::kProduct;
  Eigen::VectorXd consequents_;
  // theta coefficient by coefficient: coefficient k of rule l at k * Padded(R) + l, 0 in the padding
  // (Output's vector lanes run over rules).
  std::vector<double> padded_consequents_;
  std::shared_ptr<const Derived> derived_;
};

}  // namespace nf

#endif  // NF_CORE_RULE_BASE_MODEL_H_
