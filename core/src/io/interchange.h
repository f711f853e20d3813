// Private to core: what the FLL and FIS readers and writers share. A reader parses its file into an
// ImportedModel (terms as written, rules as term indices, line numbers kept for messages); BuildGridModel
// then checks that the rules form a complete grid and makes the FuzzySystem.
#ifndef NF_CORE_SRC_IO_INTERCHANGE_H_
#define NF_CORE_SRC_IO_INTERCHANGE_H_

#include <string>
#include <string_view>
#include <vector>

#include "nf/core/fuzzy_system.h"

namespace nf::internal {

// The shortest decimal text that reads back to the same double (std::to_chars), e.g. "0.1", "1e-05".
std::string FormatDouble(double v);
// Parses the whole of `text` (an optional leading '+' is allowed) as a double. False if anything is left
// over or nothing parses. "inf" and "nan" parse.
bool ParseDouble(std::string_view text, double* v);
std::string_view Trim(std::string_view text);
// Splits at runs of whitespace and of any character in `extra_separators`.
std::vector<std::string> SplitWords(std::string_view text, std::string_view extra_separators = "");

// The exactness note written next to a triangle whose half-widths do not survive the round trip through
// its feet (center - width, center + width_right): "nfdrive: width=<w> width_right=<wr>".
std::string TriangleNote(const MembershipFunction& f);
bool TriangleNeedsNote(const MembershipFunction& f);
// If `note` (the text of a comment) is a triangle note consistent with the feet of `f` (fl(center - w)
// is the left foot and fl(center + wr) the right foot), replaces f's half-widths by the exact ones.
void ApplyTriangleNote(std::string_view note, MembershipFunction* f);

struct ImportedTerm {
  std::string name;
  MembershipFunction function;
  int line = 0;
};

struct ImportedInput {
  std::string name;
  double lo = 0.0;
  double hi = 1.0;
  std::vector<ImportedTerm> terms;  // in file order
  int line = 0;
};

struct ImportedRule {
  std::vector<int> terms;  // per input (in input order): index into ImportedInput::terms
  int output_term = 0;     // index into ImportedModel::output_values
  int line = 0;
};

struct ImportedModel {
  std::string source;  // file name, prefixes every message
  std::vector<ImportedInput> inputs;
  std::string output_name;
  int output_line = 0;
  std::vector<double> output_values;      // constant of each output term
  std::vector<std::string> output_terms;  // names, for messages
  TNorm t_norm = TNorm::kProduct;
  std::vector<ImportedRule> rules;
};

// Sorts each input's terms by centre (stable), checks every term, name and the universe, and requires
// exactly one rule per combination of input terms. Throws InputError "source:line: ..." otherwise.
FuzzySystem BuildGridModel(const ImportedModel& imported);

}  // namespace nf::internal

#endif  // NF_CORE_SRC_IO_INTERCHANGE_H_
