// Defuzzification on a discrete output universe (section 2.3 of the chapter) and a small Mamdani
// inference whose output is a fuzzy set, for comparison with the zero-order Takagi-Sugeno system of
// fuzzy_system.h (whose singleton conclusions are "pre-defuzzified", section 2.2).
//
// A discrete fuzzy set is given by support values w_1 < ... < w_n (the quantization levels of the
// output universe) and memberships mu_z(w_j) >= 0.
#ifndef NF_CORE_DEFUZZIFIER_H_
#define NF_CORE_DEFUZZIFIER_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nf/core/partition.h"
#include "nf/core/t_norm.h"

namespace nf {

enum class Defuzzifier {
  kMaxCriterion,   // 1) the point where mu_z reaches its maximum (the smallest such w_j)
  kMeanOfMaximum,  // 2) z0 = sum_{j in maxima} w_j / l over the l support values reaching the maximum
  kCenterOfArea,   // 3) z0 = sum_j mu_z(w_j) w_j / sum_j mu_z(w_j)
};

// "max_criterion" / "mean_of_maximum" / "center_of_area".
const char* DefuzzifierToString(Defuzzifier defuzzifier);
bool StringToDefuzzifier(std::string_view name, Defuzzifier* defuzzifier);

// The three methods. Throw InputError if the sizes differ, the set is empty, a membership is negative
// or not finite, or (centre of area) every membership is 0. Memberships equal to the maximum within
// `relative_tolerance` x max count as maxima (0: exact equality).
double MaxCriterion(std::span<const double> support, std::span<const double> membership);
double MeanOfMaximum(std::span<const double> support, std::span<const double> membership,
                     double relative_tolerance = 0.0);
double CenterOfArea(std::span<const double> support, std::span<const double> membership);
double Defuzzify(Defuzzifier defuzzifier, std::span<const double> support, std::span<const double> membership);

// How a rule's output set is shaped by its firing strength d_l.
enum class MamdaniImplication {
  kClip,   // min(d_l, mu_B(w)) (Mamdani)
  kScale,  // d_l mu_B(w) (Larsen; the product of eq. (2))
};

struct MamdaniOptions {
  // Number of quantization levels n of the output universe [lo, hi] (w_j evenly spaced, both ends
  // included). >= 2.
  int num_levels = 101;
  MamdaniImplication implication = MamdaniImplication::kClip;
  Defuzzifier defuzzifier = Defuzzifier::kCenterOfArea;
  bool IsValid(std::string* error) const;
};

// Mamdani inference on the grid of input partitions (rules numbered as in FuzzySystem: row-major, the
// last input fastest). Rule l: IF x_1 is A_1 and ... THEN y is B_{k(l)}, with B the sets of the output
// partition. Firing strengths d_l use the t-norm on memberships of the clamped inputs; the output set is
// mu_z(w) = max_l implication(d_l, mu_{B_k(l)}(w)) (aggregation by max), then defuzzified.
// If no rule fires (mu_z = 0 everywhere) the output is the midpoint of the output universe.
class MamdaniSystem {
 public:
  // Throws InputError for invalid partitions or options, repeated names, rule_outputs of the wrong size
  // (must be prod_j n_j) or with an index outside [0, output.size()).
  MamdaniSystem(std::vector<Partition> inputs, Partition output, std::vector<int> rule_outputs,
                TNorm t_norm = TNorm::kMinimum, MamdaniOptions options = {});

  int num_inputs() const { return static_cast<int>(inputs_.size()); }
  int num_rules() const { return static_cast<int>(rule_outputs_.size()); }
  const Partition& output() const { return output_; }
  // The quantization levels w_j.
  const std::vector<double>& universe() const { return universe_; }

  // The aggregated output set mu_z(w_j), size universe().size(). x has num_inputs() values.
  void InferOutputSet(std::span<const double> x, std::vector<double>* membership) const;
  // The crisp output: InferOutputSet then the configured defuzzifier.
  double Evaluate(std::span<const double> x) const;

 private:
  std::vector<Partition> inputs_;
  Partition output_;
  std::vector<int> rule_outputs_;
  TNorm t_norm_;
  MamdaniOptions options_;
  std::vector<double> universe_;
  std::vector<std::vector<double>> output_memberships_;  // per output set, at each w_j
};

}  // namespace nf

#endif  // NF_CORE_DEFUZZIFIER_H_
