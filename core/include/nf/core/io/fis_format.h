// MATLAB Fuzzy Logic Toolbox FIS files: export of a FuzzySystem or a RuleBaseModel as a Sugeno system
// with constant or linear outputs and weighted-average defuzzification ('wtaver'), and import of the FIS
// subset that is such a model.
//
// Export writes (numbers in the shortest form that reads back to the same double):
//
//   [System]
//   Name='omega'  Type='sugeno'  Version=2.0  NumInputs=m  NumOutputs=1  NumRules=prod n_j
//   AndMethod='prod'            | 'min' | 'bounded_difference' (fuzzylite's name; not a MATLAB built-in)
//   OrMethod='probor'  ImpMethod='prod'  AggMethod='sum'  DefuzzMethod='wtaver'
//   [Input1]                    one per input, in rule order
//   Name='y_ref'  Range=[lo hi]  NumMFs=n
//   MF1='s0':'gaussmf',[width center]                  (MATLAB's parameter order: sigma, c)
//   MF2='s1':'trimf',[center-width center center+width_right]
//   [Output1]
//   Name='omega'  Range=[min max]  NumMFs=number of rules
//   MF1='w0':'constant',[omega_0]                      one constant per rule
//   [Rules]
//   1 1 1, 1 (1) : 1            set index (1-based) of each input, output MF, weight, 1 = AND
//
// (one key per line in the file). A height other than 1 is written as an extra, last MF parameter, which
// fuzzylite reads and MATLAB does not (MATLAB has no heights for gaussmf and trimf). A triangle whose
// half-widths are not recovered exactly from its feet is followed by the comment line
// "% nfdrive: MF<k> width=<w> width_right=<wr>", used by the importer when consistent with the feet, so
// that export then import gives back the model bit for bit. Lines starting with '%' or '#' are comments
// for MATLAB, fuzzylite and this reader.
//
// Import accepts Type='sugeno', one output with 'constant' MFs or 'linear' ones [c_1 ... c_m constant]
// (one coefficient per input), DefuzzMethod='wtaver', AndMethod 'prod', 'min' or 'bounded_difference'
// (any for one input), any OrMethod / ImpMethod / AggMethod (they do not change a wtaver Sugeno output),
// inputs with finite ranges and 'gaussmf' [sigma c (height)], 'trimf' [a b c (height)], 'gbellmf'
// [a b c (height)] (width, slope, centre) or 'trapmf' [a b c d (height)] MFs, rules with an MF index per
// input (0: the rule does not use the input, a don't care, RuleBaseModel::kDontCare; no negative
// indices), weight 1 and connection 1 (AND; 2 = OR only with
// one input). Counts (NumInputs, NumMFs, NumRules) must match the file. Anything else is rejected with
// InputError "file:line: found ..., expected ...". nfdrive clamps inputs to Range; fuzzylite does not
// when it reads FIS files.
//
// ModelFromFis / ImportFis return a FuzzySystem and accept only a zero-order grid (Gaussian and
// triangular MFs, sorted by centre on import; constant outputs, or linear ones whose input coefficients
// are all 0; one rule per combination of input MFs, none with index 0). AnyModelFromFis / ImportAnyFis return the simplest
// kind that represents the file exactly: that grid if the file is one, else a RuleBaseModel (MFs in file
// order, the rules as written, first order if an output MF has a non-zero input coefficient; 'prod' or
// 'min').
#ifndef NF_CORE_IO_FIS_FORMAT_H_
#define NF_CORE_IO_FIS_FORMAT_H_

#include <memory>
#include <string>
#include <string_view>

#include "nf/core/fuzzy_system.h"
#include "nf/core/rule_base_model.h"
#include "nf/core/tunable_model.h"

namespace nf {

// The FIS text of `model`.
std::string ModelToFis(const FuzzySystem& model);
// The FIS text of a rule base (RuleBaseModel): sets in its order per input (for a scatter model input
// j's MF l is rule l's), 'gbellmf' [width slope centre] and 'trapmf' [left foot, left shoulder, right
// shoulder, right foot] for those shapes; one output MF per rule, 'constant' [b_l] (order 0) or
// 'linear' [a_l1 ... a_lm a_l0] (order 1: the coefficients of the inputs, then the constant); [Rules]
// with the set index of each input of each rule (0 where the rule does not care about the input).
std::string ModelToFis(const RuleBaseModel& model);
// Writes ModelToFis(model) to `path` atomically.
void ExportFis(const FuzzySystem& model, const std::string& path);

// Parses FIS text; `source` (a file name) prefixes error messages.
FuzzySystem ModelFromFis(std::string_view text, const std::string& source);
// Reads a FIS file. Throws InputError naming the file, the line and what was expected.
FuzzySystem ImportFis(const std::string& path);

// The same for a model of any kind (nf/core/io/model_kinds.h). Export throws InputError for a kind
// without a FIS form; import returns the simplest kind that represents the file exactly.
std::string AnyModelToFis(const TunableModel& model);
void ExportAnyFis(const TunableModel& model, const std::string& path);
std::unique_ptr<TunableModel> AnyModelFromFis(std::string_view text, const std::string& source);
std::unique_ptr<TunableModel> ImportAnyFis(const std::string& path);

}  // namespace nf

#endif  // NF_CORE_IO_FIS_FORMAT_H_
