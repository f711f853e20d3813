// Test problems with their own ground truth: data produced by a known fuzzy system.
#ifndef NF_TESTS_IDENTIFICATION_TEST_PROBLEMS_H_
#define NF_TESTS_IDENTIFICATION_TEST_PROBLEMS_H_

#include <random>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/core/partition.h"
#include "nf/identification/dataset.h"

namespace nf::testing {

// A 2-input system (4 x 3 Gaussian sets, 60% width) with known conclusions.
inline FuzzySystem TargetSystem() {
  FuzzySystem target({Partition::Uniform("a", -1.0, 1.0, 4), Partition::Uniform("b", 0.0, 2.0, 3)}, "y");
  Eigen::VectorXd omega(12);
  omega << 1.0, -2.0, 0.5, 3.0, 2.5, -1.0, 0.0, 1.5, -0.5, 2.0, -3.0, 1.0;
  target.set_conclusions(omega);
  return target;
}

// The same structure with every conclusion 0: the start of every fit.
inline FuzzySystem StartSystem() {
  FuzzySystem start = TargetSystem();
  start.set_conclusions(Eigen::VectorXd::Zero(start.num_rules()));
  return start;
}

// `n` samples uniform in the universes, y = target(x) (+ Gaussian noise of sd `noise`).
inline Dataset TargetData(int n, unsigned seed = 7, double noise = 0.0) {
  const FuzzySystem target = TargetSystem();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ua(-1.0, 1.0), ub(0.0, 2.0);
  std::normal_distribution<double> un(0.0, 1.0);
  Dataset d;
  d.input_names = {"a", "b"};
  d.output_name = "y";
  d.source = "target";
  d.inputs.resize(n, 2);
  d.outputs.resize(n);
  for (int k = 0; k < n; ++k) {
    d.inputs(k, 0) = ua(rng);
    d.inputs(k, 1) = ub(rng);
    d.outputs[k] = target.Evaluate(std::vector<double>{d.inputs(k, 0), d.inputs(k, 1)}) + noise * un(rng);
  }
  return d;
}

}  // namespace nf::testing

#endif  // NF_TESTS_IDENTIFICATION_TEST_PROBLEMS_H_
