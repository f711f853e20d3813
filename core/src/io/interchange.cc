#include "interchange.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>

#include "nf/core/check.h"

namespace nf::internal {

std::string FormatDouble(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

bool ParseDouble(std::string_view text, double* v) {
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), *v);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

std::vector<std::string> SplitWords(std::string_view text, std::string_view extra_separators) {
  std::vector<std::string> words;
  std::string word;
  for (char ch : text) {
    if (std::isspace(static_cast<unsigned char>(ch)) || extra_separators.find(ch) != std::string_view::npos) {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
    } else {
      word += ch;
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

bool TriangleNeedsNote(const MembershipFunction& f) {
  if (f.shape != MembershipShape::kTriangular) return false;
  const double left = f.center - f.width;
  const double right = f.center + f.width_right;
  return f.center - left != f.width || right - f.center != f.width_right;
}

std::string TriangleNote(const MembershipFunction& f) {
  return "nfdrive: width=" + FormatDouble(f.width) + " width_right=" + FormatDouble(f.width_right);
}

void ApplyTriangleNote(std::string_view note, MembershipFunction* f) {
  if (f->shape != MembershipShape::kTriangular || note.find("nfdrive:") == std::string_view::npos) return;
  double width = 0.0, width_right = 0.0;
  bool have_width = false, have_right = false;
  for (const std::string& word : SplitWords(note)) {
    if (word.rfind("width=", 0) == 0) have_width = ParseDouble(std::string_view(word).substr(6), &width);
    if (word.rfind("width_right=", 0) == 0) {
      have_right = ParseDouble(std::string_view(word).substr(12), &width_right);
    }
  }
  if (!have_width || !have_right || !(width > 0.0) || !(width_right > 0.0)) return;
  // The feet as read: center - width and center + width_right of the note must reproduce them exactly.
  const double left = f->center - f->width;
  const double right = f->center + f->width_right;
  if (f->center - width == left && f->center + width_right == right) {
    f->width = width;
    f->width_right = width_right;
  }
}

namespace {

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(
      s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

}  // namespace

FuzzySystem BuildGridModel(const ImportedModel& imported) {
  const std::string& src = imported.source;
  NF_THROW_UNLESS(!imported.inputs.empty(), src << ": no input variables, expected at least one");
  NF_THROW_UNLESS(!imported.output_name.empty(), src << ": no output variable, expected exactly one");
  NF_THROW_UNLESS(IsIdentifier(imported.output_name),
                  src << ":" << imported.output_line << ": output name '" << imported.output_name
                      << "', expected an identifier ([A-Za-z_][A-Za-z0-9_]*)");
  std::vector<Partition> partitions;
  // position[j][k]: the place of file term k of input j once sorted by centre.
  std::vector<std::vector<int>> position(imported.inputs.size());
  std::set<std::string> names;
  std::int64_t num_rules = 1;
  for (std::size_t j = 0; j < imported.inputs.size(); ++j) {
    const ImportedInput& in = imported.inputs[j];
    NF_THROW_UNLESS(
        names.insert(in.name).second,
        src << ":" << in.line << ": input variable '" << in.name << "' repeats, expected unique names");
    NF_THROW_UNLESS(std::isfinite(in.lo) && std::isfinite(in.hi) && in.lo < in.hi,
                    src << ":" << in.line << ": input '" << in.name << "': range " << FormatDouble(in.lo)
                        << " " << FormatDouble(in.hi)
                        << ", expected a finite range lo < hi (nfdrive clamps inputs to it)");
    NF_THROW_UNLESS(
        !in.terms.empty(),
        src << ":" << in.line << ": input '" << in.name << "' has no terms, expected at least one");
    std::set<std::string> term_names;
    for (const ImportedTerm& t : in.terms) {
      NF_THROW_UNLESS(term_names.insert(t.name).second,
                      src << ":" << t.line << ": term '" << t.name << "' of input '" << in.name
                          << "' repeats, expected unique term names");
      std::string error;
      NF_THROW_UNLESS(
          t.function.IsValid(&error),
          src << ":" << t.line << ": term '" << t.name << "' of input '" << in.name << "': " << error);
    }
    std::vector<int> order(in.terms.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return in.terms[a].function.center < in.terms[b].function.center;
    });
    position[j].assign(in.terms.size(), 0);
    Partition p;
    p.name = in.name;
    p.lo = in.lo;
    p.hi = in.hi;
    for (std::size_t i = 0; i < order.size(); ++i) {
      position[j][order[i]] = static_cast<int>(i);
      p.sets.push_back(in.terms[order[i]].function);
    }
    std::string error;
    NF_THROW_UNLESS(p.IsValid(&error), src << ":" << in.line << ": " << error);
    num_rules *= p.size();
    NF_THROW_UNLESS(num_rules <= (1 << 26),
                    src << ":" << in.line << ": more than 2^26 combinations of terms");
    partitions.push_back(std::move(p));
  }
  std::vector<int> strides(partitions.size(), 1);
  for (int j = static_cast<int>(partitions.size()) - 2; j >= 0; --j) {
    strides[j] = strides[j + 1] * partitions[j + 1].size();
  }
  std::vector<int> rule_line(num_rules, 0);
  Eigen::VectorXd conclusions = Eigen::VectorXd::Zero(num_rules);
  for (const ImportedRule& rule : imported.rules) {
    NF_DEMAND(rule.terms.size() == imported.inputs.size());
    int l = 0;
    for (std::size_t j = 0; j < rule.terms.size(); ++j) l += position[j][rule.terms[j]] * strides[j];
    NF_THROW_UNLESS(rule_line[l] == 0,
                    src << ":" << rule.line << ": this rule has the same antecedent as the rule at line "
                        << rule_line[l] << ", expected one rule per combination of input terms");
    rule_line[l] = rule.line;
    const double w = imported.output_values[rule.output_term];
    NF_THROW_UNLESS(std::isfinite(w),
                    src << ":" << rule.line << ": the rule's output term '"
                        << imported.output_terms[rule.output_term] << "' = " << FormatDouble(w)
                        << ", expected a finite constant");
    conclusions[l] = w;
  }
  for (std::int64_t l = 0; l < num_rules; ++l) {
    if (rule_line[l] != 0) continue;
    std::ostringstream missing;
    for (std::size_t j = 0; j < partitions.size(); ++j) {
      const int i = static_cast<int>((l / strides[j]) % partitions[j].size());
      // The file term at sorted place i.
      int k = 0;
      while (position[j][k] != i) ++k;
      missing << (j == 0 ? "if " : " and ") << partitions[j].name << " is "
              << imported.inputs[j].terms[k].name;
    }
    throw InputError(src + ": the rules cover " + std::to_string(imported.rules.size()) + " of the " +
                     std::to_string(num_rules) + " combinations of input terms; missing for example '" +
                     missing.str() +
                     "'; expected one rule per combination (nfdrive models are complete grids)");
  }
  FuzzySystem model(std::move(partitions), imported.output_name, imported.t_norm);
  model.set_conclusions(conclusions);
  return model;
}

}  // namespace nf::internal
