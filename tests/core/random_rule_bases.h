// Random rule bases (RuleBaseModel) for the interchange tests: every set of one shape, wide enough that
// fuzzylite's rule-activation threshold (1e-6) drops no rule inside the universe for Gaussian and bell
// sets, first-order coefficients drawn so that no slope is 0.
#ifndef NF_TESTS_CORE_RANDOM_RULE_BASES_H_
#define NF_TESTS_CORE_RANDOM_RULE_BASES_H_

#include <random>
#include <string>
#include <vector>

#include "nf/core/rule_base_model.h"

namespace nf::test {

inline MembershipFunction InterchangeSet(MembershipShape shape, double center, double span,
                                         std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  MembershipFunction f;
  switch (shape) {
    case MembershipShape::kGaussian:
      f = MembershipFunction::Gaussian(center, span * (0.45 + 0.3 * unit(*rng)));
      break;
    case MembershipShape::kGbell:
      f = MembershipFunction::Gbell(center, span * (0.45 + 0.3 * unit(*rng)), 0.6 + 1.5 * unit(*rng));
      break;
    case MembershipShape::kTriangular:
      f.shape = MembershipShape::kTriangular;
      f.center = center;
      f.width = span * (0.3 + 0.7 * unit(*rng));
      f.width_right = span * (0.3 + 0.7 * unit(*rng));
      break;
    case MembershipShape::kTrapezoid:
      f.shape = MembershipShape::kTrapezoid;
      f.center = center;
      f.width = span * (0.3 + 0.7 * unit(*rng));
      f.plateau = span * 0.3 * unit(*rng);
      f.width_right = span * (0.3 + 0.7 * unit(*rng));
      break;
  }
  f.height = unit(*rng) < 0.5 ? 1.0 : 0.7 + 0.3 * unit(*rng);
  return f;
}

// `num_inputs` inputs; a grid of 1 to 3 sets per input, or a scatter of 3 to 6 rules.
inline RuleBaseModel InterchangeRuleBase(int num_inputs, bool scatter, int order, TNorm t_norm,
                                         MembershipShape shape, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int rules = 3 + static_cast<int>(4 * unit(*rng)) % 4;
  std::vector<RuleBaseInput> inputs;
  for (int j = 0; j < num_inputs; ++j) {
    RuleBaseInput in;
    in.name = "x" + std::to_string(j);
    in.lo = -3.0 + 3.0 * unit(*rng);
    in.hi = in.lo + 0.5 + 4.0 * unit(*rng);
    const int n = scatter ? rules : 1 + static_cast<int>(3 * unit(*rng)) % 3;
    for (int i = 0; i < n; ++i) {
      const double center = scatter
                                ? in.lo + (in.hi - in.lo) * unit(*rng)
                                : (n == 1 ? 0.5 * (in.lo + in.hi) : in.lo + i * (in.hi - in.lo) / (n - 1));
      in.sets.push_back(InterchangeSet(shape, center, in.hi - in.lo, rng));
    }
    inputs.push_back(std::move(in));
  }
  RuleBaseModel model = scatter ? RuleBaseModel::Scatter(std::move(inputs), order, "y", t_norm)
                                : RuleBaseModel::Grid(std::move(inputs), order, "y", t_norm);
  Eigen::VectorXd theta(model.ParameterBlockSize(ParameterBlock::kConsequents));
  for (Eigen::Index i = 0; i < theta.size(); ++i)
    theta[i] = (unit(*rng) < 0.5 ? -1.0 : 1.0) * (0.1 + unit(*rng));
  model.set_consequents(theta);
  return model;
}

// `model` with each of its rules' sets replaced by RuleBaseModel::kDontCare with `probability` (every
// rule keeps at least one set), the same consequents.
inline RuleBaseModel WithDontCares(const RuleBaseModel& model, double probability, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<int>> rules = model.rules();
  for (std::vector<int>& rule : rules) {
    const int keep =
        static_cast<int>(unit(*rng) * static_cast<double>(rule.size())) % static_cast<int>(rule.size());
    for (int j = 0; j < static_cast<int>(rule.size()); ++j) {
      if (j != keep && unit(*rng) < probability) rule[j] = RuleBaseModel::kDontCare;
    }
  }
  RuleBaseModel result(model.inputs(), rules, model.order(), model.output_name(), model.t_norm());
  result.set_consequents(model.consequents());
  return result;
}

}  // namespace nf::test

#endif  // NF_TESTS_CORE_RANDOM_RULE_BASES_H_
