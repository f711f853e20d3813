// Internal helpers shared by the learners (not installed).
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

// The normalised basis phi_l(x_k) of every sample, computed fast for the product t-norm by the
// separability phi_l = prod_j mu_{j,i_j} / sum_i mu_{j,i} (per-input memberships cached, in the log
// domain for Gaussian sets so that nothing underflows); other t-norms (and samples where an input
// fires no set) use FuzzySystem::NormalizedBasis.
class BasisCache {
 public:
  BasisCache(const FuzzySystem& model, const RowMatrixXd& x);
  int num_rules() const { return num_rules_; }
  // phi of sample k; phi->size() must be num_rules().
  void Basis(int k, double* phi) const;
  // The factored basis of sample k: phi = first (x) tail (Kronecker product, tail fastest), where
  // `first` (first_size() values, a pointer into the cache) holds the normalised memberships of input 0
  // and `tail` (num_rules() / first_size() values, written) the Kronecker product of the others. Returns
  // false (nothing written) if sample k is not separable: use Basis() then.
  bool Factored(int k, const double** first, double* tail) const;
  int first_size() const { return sizes_.empty() ? num_rules_ : sizes_[0]; }
  // The normalised memberships of every input at sample k, concatenated (input j's sets from
  // offsets()[j], sizes()[j] of them); nullptr if sample k is not separable (use Basis() then).
  const double* Memberships(int k) const { return separable_ && !fallback_[k] ? &mu_(k, 0) : nullptr; }
  const std::vector<int>& sizes() const { return sizes_; }
  const std::vector<int>& offsets() const { return offsets_; }

 private:
  const FuzzySystem* model_;
  const RowMatrixXd* x_;
  int num_rules_ = 0;
  bool separable_ = false;
  std::vector<int> sizes_, offsets_;
  RowMatrixXd mu_;              // per sample, normalised memberships of every input, concatenated
  std::vector<char> fallback_;  // per sample: use model->NormalizedBasis
};

// out = m_from (x) ... (x) m_last (Kronecker product, last fastest) of the vectors m + offsets[j] of
// sizes[j] values, j = from .. sizes.size() - 1 (from < sizes.size()). Returns the size of out.
int KroneckerProduct(const double* m, const std::vector<int>& sizes, const std::vector<int>& offsets,
                     size_t from, double* out);

// Normalised memberships of input j at x (clamped), sum 1 unless every set is 0 (returns false).
bool NormalizedMemberships(const Partition& partition, double x, double* mu);

}  // namespace nf::internal

#endif  // NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_
