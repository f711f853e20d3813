// fuzzylite Language (FLL) files: export of a FuzzySystem or a RuleBaseModel, and import of the FLL
// subset that is a Takagi-Sugeno model of zero or first order (everything nfdrive exports, and the
// equivalent files other tools write).
//
// Export writes (numbers in the shortest form that reads back to the same double):
//
//   Engine: nfdrive
//   InputVariable: y_ref                      one per input, in rule order
//     enabled: true
//     range: <lo> <hi>
//     lock-range: true                        fuzzylite clamps the input to the range, as nfdrive does
//     term: s0 Gaussian <center> <width> [<height>]           height written only if != 1
//     term: s1 Triangle <center - width> <center> <center + width_right> [<height>]
//   OutputVariable: omega
//     enabled: true
//     range: <min omega> <max omega>
//     lock-range: false
//     aggregation: none
//     defuzzifier: WeightedAverage TakagiSugeno
//     default: nan
//     lock-previous: false
//     term: w0 Constant <omega_0>             one term per rule
//   RuleBlock: rules
//     enabled: true
//     conjunction: AlgebraicProduct           | Minimum | BoundedDifference (the model's t-norm)
//     disjunction: none
//     implication: none
//     activation: General
//     rule: if y_ref is s0 and y is s0 and v is s0 then omega is w0       one per rule, rule order
//
// A triangle whose half-widths are not recovered exactly from its feet (center - (center - width) !=
// width in floating point) gets the comment "# nfdrive: width=<w> width_right=<wr>" after its term; the
// importer uses it when it is consistent with the feet, so export then import gives back the model bit
// for bit (FuzzySystem::operator==). fuzzylite ignores comments.
//
// Import accepts: any number of InputVariables with finite ranges and Gaussian (mean, sd[, height]),
// Triangle (a < b < c[, height]), Bell (center, width, slope[, height]) or Trapezoid (a < b <= c <
// d[, height]) terms in any order; exactly one OutputVariable with Constant <value> or Linear <c_1> ...
// <c_m> <constant> terms (one coefficient per InputVariable, in their order) and defuzzifier
// WeightedAverage (TakagiSugeno or Automatic); one RuleBlock with conjunction AlgebraicProduct, Minimum
// or BoundedDifference (or none for one input) and activation General (or none); rules "if x1 is A and
// ... and xm is B then y is C [with 1.0]" that name each input at most once (an input a rule does not
// name is a don't care, membership 1, as in fuzzylite: RuleBaseModel::kDontCare). Aggregation must be none or
// UnboundedSum unless every output term is used by one rule only (fuzzylite's WeightedAverage
// aggregates the degrees of rules sharing a term). `description` keys are ignored; lock-range is
// ignored (nfdrive always clamps inputs to their range). Anything else is rejected with InputError
// "file:line: found ..., expected ...".
//
// ModelFromFll / ImportFll return a FuzzySystem and accept only a zero-order grid: Gaussian and
// triangular terms (sorted by centre), Constant outputs, one rule per combination of input terms, every
// rule naming every input.
// AnyModelFromFll / ImportAnyFll return the simplest kind that represents the file exactly: that grid
// if the file is one, else a RuleBaseModel (sets in file order, the rules as written, first order if
// any output term is Linear; product or minimum conjunction).
//
// Evaluation in fuzzylite equals FuzzySystem::Evaluate (to rounding) for inputs whose every non-zero
// firing strength exceeds fuzzylite's macheps (1e-6 by default: rules activated less are dropped) and
// where some rule fires (fuzzylite returns nan otherwise; see fuzzy_system.h for nfdrive's policy).
#ifndef NF_CORE_IO_FLL_FORMAT_H_
#define NF_CORE_IO_FLL_FORMAT_H_

#include <memory>
#include <string>
#include <string_view>

#include "nf/core/fuzzy_system.h"
#include "nf/core/rule_base_model.h"
#include "nf/core/tunable_model.h"

namespace nf {

// The FLL text of `model`.
std::string ModelToFll(const FuzzySystem& model);
// The FLL text of a rule base (RuleBaseModel): sets in its order, named s0, s1, ... per input (for a
// scatter model input j's set l is rule l's); a Bell <center> <width> <slope> or Trapezoid <left foot>
// <left shoulder> <right shoulder> <right foot> term for those shapes; one output term per rule,
// Constant <b_l> (order 0) or Linear <a_l1> ... <a_lm> <a_l0> (order 1: fuzzylite's coefficients of the
// input variables in order, then the constant); one rule per rule of the model, without the inputs it
// does not care about.
std::string ModelToFll(const RuleBaseModel& model);
// Writes ModelToFll(model) to `path` atomically.
void ExportFll(const FuzzySystem& model, const std::string& path);

// Parses FLL text; `source` (a file name) prefixes error messages.
FuzzySystem ModelFromFll(std::string_view text, const std::string& source);
// Reads an FLL file. Throws InputError naming the file, the line and what was expected.
FuzzySystem ImportFll(const std::string& path);

// The same for a model of any kind (nf/core/io/model_kinds.h). Export throws InputError for a kind
// without a FLL form; import returns the simplest kind that represents the file exactly.
std::string AnyModelToFll(const TunableModel& model);
void ExportAnyFll(const TunableModel& model, const std::string& path);
std::unique_ptr<TunableModel> AnyModelFromFll(std::string_view text, const std::string& source);
std::unique_ptr<TunableModel> ImportAnyFll(const std::string& path);

}  // namespace nf

#endif  // NF_CORE_IO_FLL_FORMAT_H_
