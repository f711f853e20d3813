#include "learner_util.h"

#include <algorithm>
#include <cmath>

namespace nf::internal {
namespace {

// Normalised memberships of one input at x (clamped), by MembershipFunction::Value (eq. 1); false where
// their sum is not above 1e-300 (the caller then takes FuzzySystem::NormalizedBasis, which rescales).
bool NormalizedMemberships(const Partition& partition, double x, double* mu) {
  x = std::clamp(x, partition.lo, partition.hi);
  const int n = partition.size();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += (mu[i] = partition.sets[i].Value(x));
  if (!(sum > 1e-300) || !std::isfinite(sum)) return false;
  const double inv = 1.0 / sum;
  for (int i = 0; i < n; ++i) mu[i] *= inv;
  return true;
}

}  // namespace

BasisCache::BasisCache(const FuzzySystem& model, const RowMatrixXd& x) {
  separable_ = model.t_norm() == TNorm::kProduct;
  if (!separable_) return;
  int total = 0;
  for (const auto& p : model.inputs()) {
    offsets_.push_back(total);
    sizes_.push_back(p.size());
    total += p.size();
  }
  mu_.resize(x.rows(), total);
  fallback_.assign(x.rows(), 0);
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    for (int j = 0; j < model.num_inputs(); ++j) {
      if (!NormalizedMemberships(model.input(j), x(k, j), &mu_(k, offsets_[j]))) fallback_[k] = 1;
    }
  }
}

// Built from the last input backwards so that every write is a forward, vectorisable loop:
// out <- m_j[a] * out for each set a of input j (blocks a >= 1 first, then block 0 in place).
int KroneckerProduct(const double* m, const std::vector<int>& sizes, const std::vector<int>& offsets,
                     size_t from, double* out) {
  const size_t last = sizes.size() - 1;
  int size = sizes[last];
  std::copy(m + offsets[last], m + offsets[last] + size, out);
  for (size_t j = last; j-- > from;) {
    const double* mj = m + offsets[j];
    for (int a = sizes[j] - 1; a >= 1; --a) {
      const double pa = mj[a];
      double* dst = out + a * size;
      for (int b = 0; b < size; ++b) dst[b] = pa * out[b];
    }
    const double p0 = mj[0];
    for (int b = 0; b < size; ++b) out[b] *= p0;
    size *= sizes[j];
  }
  return size;
}

}  // namespace nf::internal
