// Random fuzzy systems for the core tests.
#ifndef NF_TESTS_CORE_RANDOM_MODELS_H_
#define NF_TESTS_CORE_RANDOM_MODELS_H_

#include <random>
#include <string>
#include <vector>

#include "nf/core/fuzzy_system.h"

namespace nf::test {

struct RandomModelOptions {
  int num_inputs = 3;
  int min_sets = 1;
  int max_sets = 6;
  TNorm t_norm = TNorm::kProduct;
  MembershipShape shape = MembershipShape::kGaussian;
  // Uniform grids (the fast recurrence) or jittered centres with individual widths.
  bool uniform = true;
  double width_fraction = 0.6;
  bool random_heights = false;        // heights in [0.5, 0.95] instead of 1
  bool positive_conclusions = false;  // in [1, 2]; otherwise in [-1, 1] scaled by 10^U(-2, 2)
};

inline FuzzySystem RandomModel(const RandomModelOptions& o, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> sets(o.min_sets, o.max_sets);
  std::vector<Partition> inputs;
  for (int j = 0; j < o.num_inputs; ++j) {
    const double lo = -5.0 + 5.0 * unit(*rng);
    const double hi = lo + 0.1 + 10.0 * unit(*rng);
    Partition p = Partition::Uniform("x" + std::to_string(j), lo, hi, sets(*rng), o.shape, o.width_fraction);
    if (!o.uniform && p.size() > 1) {
      const double spacing = (hi - lo) / (p.size() - 1);
      for (int i = 0; i < p.size(); ++i) {
        MembershipFunction& s = p.sets[i];
        s.center += (unit(*rng) - 0.5) * 0.4 * spacing;
        s.width *= 0.6 + 0.8 * unit(*rng);
        s.width_right *= 0.6 + 0.8 * unit(*rng);
      }
    }
    if (o.random_heights) {
      for (MembershipFunction& s : p.sets) s.height = 0.5 + 0.45 * unit(*rng);
    }
    inputs.push_back(std::move(p));
  }
  FuzzySystem model(std::move(inputs), "y", o.t_norm);
  const double scale = std::pow(10.0, 4.0 * unit(*rng) - 2.0);
  model.EditConclusions([&](auto& w) {
    for (int l = 0; l < model.num_rules(); ++l)
      w[l] = o.positive_conclusions ? 1.0 + unit(*rng) : scale * (2.0 * unit(*rng) - 1.0);
  });
  return model;
}

// A grid of `sets[j]` uniform sets of `shape` on [-1, 1] per input, conclusions drawn from N(0, 2^2).
inline FuzzySystem RandomGrid(const std::vector<int>& sets, MembershipShape shape, TNorm t_norm,
                              unsigned seed, double width_fraction = 0.6) {
  std::vector<Partition> inputs;
  for (std::size_t j = 0; j < sets.size(); ++j) {
    inputs.push_back(Partition::Uniform("x" + std::to_string(j), -1.0, 1.0, sets[j], shape, width_fraction));
  }
  FuzzySystem model(inputs, "y", t_norm);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 2.0);
  Eigen::VectorXd omega(model.num_rules());
  for (Eigen::Index l = 0; l < omega.size(); ++l) omega[l] = n(rng);
  model.set_conclusions(omega);
  return model;
}

}  // namespace nf::test

#endif  // NF_TESTS_CORE_RANDOM_MODELS_H_
