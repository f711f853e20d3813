#include "nf/core/defuzzifier.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "nf/core/check.h"
#include "nf/core/options.h"

namespace nf {
namespace {

void CheckSet(const char* method, std::span<const double> w, std::span<const double> mu) {
  NF_THROW_UNLESS(w.size() == mu.size(), method << "(): " << w.size() << " support values but " << mu.size()
                                                << " memberships, expected the same number");
  NF_THROW_UNLESS(!w.empty(), method << "(): empty fuzzy set, expected at least one support value");
  for (std::size_t j = 0; j < mu.size(); ++j) {
    NF_THROW_UNLESS(std::isfinite(mu[j]) && mu[j] >= 0.0,
                    method << "(): membership[" << j << "] = " << mu[j] << ", expected a finite value >= 0");
    NF_THROW_UNLESS(std::isfinite(w[j]), method << "(): support[" << j << "] = " << w[j] << ", expected finite");
  }
}

}  // namespace

const char* DefuzzifierToString(Defuzzifier defuzzifier) {
  switch (defuzzifier) {
    case Defuzzifier::kMaxCriterion: return "max_criterion";
    case Defuzzifier::kMeanOfMaximum: return "mean_of_maximum";
    case Defuzzifier::kCenterOfArea: return "center_of_area";
  }
  return "unknown";
}

bool StringToDefuzzifier(std::string_view name, Defuzzifier* defuzzifier) {
  for (Defuzzifier d : {Defuzzifier::kMaxCriterion, Defuzzifier::kMeanOfMaximum, Defuzzifier::kCenterOfArea}) {
    if (name == DefuzzifierToString(d)) {
      *defuzzifier = d;
      return true;
    }
  }
  return false;
}

double MaxCriterion(std::span<const double> w, std::span<const double> mu) {
  CheckSet("MaxCriterion", w, mu);
  return w[std::max_element(mu.begin(), mu.end()) - mu.begin()];  // the first maximum
}

double MeanOfMaximum(std::span<const double> w, std::span<const double> mu, double relative_tolerance) {
  CheckSet("MeanOfMaximum", w, mu);
  const double top = *std::max_element(mu.begin(), mu.end());
  const double threshold = top - relative_tolerance * top;
  double sum = 0.0;
  int count = 0;
  for (std::size_t j = 0; j < mu.size(); ++j) {
    if (mu[j] >= threshold) {
      sum += w[j];
      ++count;
    }
  }
  return sum / count;
}

double CenterOfArea(std::span<const double> w, std::span<const double> mu) {
  CheckSet("CenterOfArea", w, mu);
  double num = 0.0, den = 0.0;
  for (std::size_t j = 0; j < mu.size(); ++j) {
    num += mu[j] * w[j];
    den += mu[j];
  }
  NF_THROW_UNLESS(den > 0.0, "CenterOfArea(): every membership is 0, the centre of area is undefined");
  return num / den;
}

double Defuzzify(Defuzzifier defuzzifier, std::span<const double> w, std::span<const double> mu) {
  switch (defuzzifier) {
    case Defuzzifier::kMaxCriterion: return MaxCriterion(w, mu);
    case Defuzzifier::kMeanOfMaximum: return MeanOfMaximum(w, mu);
    case Defuzzifier::kCenterOfArea: return CenterOfArea(w, mu);
  }
  NF_DEMAND(false);
  return 0.0;
}

bool MamdaniOptions::IsValid(std::string* error) const {
  NF_OPTION_GE(num_levels, 2);
  return true;
}

MamdaniSystem::MamdaniSystem(std::vector<Partition> inputs, Partition output, std::vector<int> rule_outputs,
                             TNorm t_norm, MamdaniOptions options)
    : inputs_(std::move(inputs)),
      output_(std::move(output)),
      rule_outputs_(std::move(rule_outputs)),
      t_norm_(t_norm),
      options_(options) {
  std::string error;
  NF_THROW_UNLESS(options_.IsValid(&error), "MamdaniSystem::MamdaniSystem(): options: " << error);
  NF_THROW_UNLESS(!inputs_.empty(), "MamdaniSystem::MamdaniSystem(): no inputs, expected at least one");
  NF_THROW_UNLESS(output_.IsValid(&error), "MamdaniSystem::MamdaniSystem(): output: " << error);
  std::set<std::string> names = {output_.name};
  std::int64_t rules = 1;
  for (const Partition& p : inputs_) {
    NF_THROW_UNLESS(p.IsValid(&error), "MamdaniSystem::MamdaniSystem(): " << error);
    NF_THROW_UNLESS(names.insert(p.name).second, "MamdaniSystem::MamdaniSystem(): name '" << p.name << "' repeats");
    rules *= p.size();
    NF_THROW_UNLESS(rules <= (1 << 26), "MamdaniSystem::MamdaniSystem(): more than 2^26 rules");
  }
  NF_THROW_UNLESS(static_cast<std::int64_t>(rule_outputs_.size()) == rules,
                  "MamdaniSystem::MamdaniSystem(): " << rule_outputs_.size() << " rule outputs, expected " << rules);
  for (std::size_t l = 0; l < rule_outputs_.size(); ++l) {
    NF_THROW_UNLESS(rule_outputs_[l] >= 0 && rule_outputs_[l] < output_.size(),
                    "MamdaniSystem::MamdaniSystem(): rule " << l << " output set " << rule_outputs_[l]
                                                            << ", expected 0.." << output_.size() - 1);
  }
  const int n = options_.num_levels;
  universe_.resize(n);
  for (int j = 0; j < n; ++j) {
    universe_[j] = j == n - 1 ? output_.hi : output_.lo + (output_.hi - output_.lo) * j / (n - 1);
  }
  output_memberships_.assign(output_.size(), std::vector<double>(n));
  for (int k = 0; k < output_.size(); ++k) {
    for (int j = 0; j < n; ++j) output_memberships_[k][j] = output_.sets[k].Value(universe_[j]);
  }
}

void MamdaniSystem::InferOutputSet(std::span<const double> x, std::vector<double>* membership) const {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  std::vector<std::vector<double>> mu(m);
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    const double v = std::clamp(x[j], p.lo, p.hi);
    for (const MembershipFunction& s : p.sets) mu[j].push_back(s.Value(v));
  }
  // Both implications commute with the max over rules sharing an output set: aggregate the strengths
  // per output set first, max_l min(d_l, B(w)) = min(max_l d_l, B(w)) and likewise for the product.
  std::vector<double> strength(output_.size(), 0.0);
  std::vector<int> idx(m, 0);
  for (int l = 0; l < num_rules(); ++l) {
    double d = mu[0][idx[0]];
    for (int j = 1; j < m; ++j) d = ApplyTNorm(t_norm_, d, mu[j][idx[j]]);
    double& s = strength[rule_outputs_[l]];
    s = std::max(s, d);
    for (int j = m - 1; j >= 0; --j) {
      if (++idx[j] < inputs_[j].size()) break;
      idx[j] = 0;
    }
  }
  membership->assign(universe_.size(), 0.0);
  for (int k = 0; k < output_.size(); ++k) {
    if (!(strength[k] > 0.0)) continue;
    for (std::size_t j = 0; j < universe_.size(); ++j) {
      const double b = output_memberships_[k][j];
      const double v = options_.implication == MamdaniImplication::kClip ? std::min(strength[k], b) : strength[k] * b;
      (*membership)[j] = std::max((*membership)[j], v);
    }
  }
}

double MamdaniSystem::Evaluate(std::span<const double> x) const {
  std::vector<double> membership;
  InferOutputSet(x, &membership);
  if (*std::max_element(membership.begin(), membership.end()) <= 0.0) return 0.5 * (output_.lo + output_.hi);
  return Defuzzify(options_.defuzzifier, universe_, membership);
}

}  // namespace nf
