// Internal helpers shared by the learners (not installed): a stopwatch and the per-input normalised
// memberships of the least-squares learners' separable normal equations.
#ifndef NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_
#define NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/identification/dataset.h"
#include "nf/identification/learner.h"

namespace nf::internal {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// The normalised memberships mu_ji / sum_i mu_ji of every input at every sample, cached for the
// product t-norm's separable basis phi_l = prod_j mu_{j,i_j} / sum_i mu_{j,i} (the Kronecker product of
// the per-input vectors, each from MembershipFunction::Value). Samples where an input's memberships
// (nearly) all underflow, and other t-norms, have none: use FuzzySystem::NormalizedBasis there.
class BasisCache {
 public:
  BasisCache(const FuzzySystem& model, const RowMatrixXd& x);
  // The normalised memberships of every input at sample k, concatenated (input j's sets from
  // offsets()[j], sizes()[j] of them); nullptr if sample k is not separable.
  const double* Memberships(int k) const { return separable_ && !fallback_[k] ? &mu_(k, 0) : nullptr; }
  const std::vector<int>& sizes() const { return sizes_; }
  const std::vector<int>& offsets() const { return offsets_; }

 private:
  bool separable_ = false;
  std::vector<int> sizes_, offsets_;
  RowMatrixXd mu_;              // per sample, normalised memberships of every input, concatenated
  std::vector<char> fallback_;  // per sample: not separable
};

// out = m_from (x) ... (x) m_last (Kronecker product, last fastest) of the vectors m + offsets[j] of
// sizes[j] values, j = from .. sizes.size() - 1 (from < sizes.size()). Returns the size of out.
int KroneckerProduct(const double* m, const std::vector<int>& sizes, const std::vector<int>& offsets,
                     size_t from, double* out);

}  // namespace nf::internal

#endif  // NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_
