// The truncated normalised basis (nf/core/basis_truncation.h): FuzzySystem::TruncatedBasis and the eq. (35)
// epoch over the kept rules, FuzzySystem::TruncatedGradientEpoch.
#include "nf/core/basis_truncation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "evaluation_policy.h"
#include "fuzzy_system_state.h"
#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"

namespace nf {

using internal::Scratch;
using internal::ThreadScratch;

bool IsValidTruncation(double tau) { return std::isfinite(tau) && tau >= 0.0 && tau < 1.0; }

double TruncationMassBound(const FuzzySystem& model, double tau) {
  if (tau == 0.0) return 0.0;
  if (model.t_norm() != TNorm::kProduct) return std::min(1.0, (model.num_rules() - 1.0) * tau);
  double kept = 1.0;
  for (const Partition& p : model.inputs()) kept *= std::max(0.0, 1.0 - (p.size() - 1) * tau);
  return 1.0 - kept;
}

void FuzzySystem::KeptSets(std::span<const double> x, double tau, FactoredBasisRow* row, double* xc,
                           std::int64_t* clamped, std::int64_t* rescaled) const {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  NF_DEMAND(IsValidTruncation(tau));
  const int m = num_inputs();
  Scratch& s = ThreadScratch(state_->set_offsets.back(), state_->contraction_size);
  const bool product = t_norm_ == TNorm::kProduct;
  row->counts.resize(m);
  row->sets.clear();
  row->values.clear();
  row->fallback_rule = -1;
  row->dropped_fraction = 0.0;
  double kept_fraction = 1.0;  // product: prod_j (kept mass / mass) of input j
  bool empty = false;
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    xc[j] = std::clamp(x[j], p.lo, p.hi);
    *clamped += xc[j] != x[j];
    double* mu_j = s.mu.data() + state_->set_offsets[j];
    *rescaled += InputMemberships(j, xc[j], product, mu_j);
    double largest = 0.0, sum = 0.0;
    for (int i = 0; i < p.size(); ++i) {
      largest = std::max(largest, mu_j[i]);
      sum += mu_j[i];
    }
    // Product: the per-input rule; other t-norms: every nonzero membership (the rule on d_l follows).
    const double floor = product ? tau * largest : 0.0;
    const std::size_t first = row->values.size();
    double kept = 0.0;
    for (int i = 0; i < p.size(); ++i) {
      if (mu_j[i] > 0.0 && mu_j[i] >= floor) {
        row->sets.push_back(i);
        row->values.push_back(mu_j[i]);
        kept += mu_j[i];
      }
    }
    row->counts[j] = static_cast<int>(row->values.size() - first);
    empty = empty || row->counts[j] == 0;
    if (product && kept > 0.0) {
      // Normalised over the kept sets, each factor at most 1 (no product of small sums underflows).
      for (std::size_t t = first; t < row->values.size(); ++t) row->values[t] /= kept;
      kept_fraction *= kept / sum;
    }
  }
  if (empty) {
    row->counts.assign(m, 0);
    row->sets.clear();
    row->values.clear();
    row->fallback_rule = FallbackRule(xc);
  } else if (product) {
    row->dropped_fraction = std::max(0.0, 1.0 - kept_fraction);
  }
}

void FuzzySystem::TruncatedFactors(std::span<const double> x, double tau, FactoredBasisRow* row,
                                   EvaluationStats* stats) const {
  NF_DEMAND(t_norm_ == TNorm::kProduct);
  thread_local std::vector<double> xc;
  xc.resize(num_inputs());
  std::int64_t clamped = 0, rescaled = 0;
  KeptSets(x, tau, row, xc.data(), &clamped, &rescaled);
  if (stats != nullptr) stats->Count(clamped, rescaled, row->fallback_rule >= 0);
}

int FuzzySystem::TruncatedRowSize(std::span<const double> x, double tau) const {
  if (t_norm_ != TNorm::kProduct) {
    thread_local SparseBasisRow full;
    TruncatedRow(x, tau, &full, nullptr);
    return static_cast<int>(full.rules.size());
  }
  thread_local FactoredBasisRow factors;
  TruncatedFactors(x, tau, &factors);
  if (factors.fallback_rule >= 0) return 1;
  int size = 1;
  for (int k : factors.counts) size *= k;
  return size;
}

void FuzzySystem::TruncatedRow(std::span<const double> x, double tau, SparseBasisRow* row,
                               EvaluationStats* stats) const {
  const int m = num_inputs();
  thread_local FactoredBasisRow factors;
  thread_local std::vector<double> xc;
  xc.resize(m);
  std::int64_t clamped = 0, rescaled = 0;
  KeptSets(x, tau, &factors, xc.data(), &clamped, &rescaled);
  const bool product = t_norm_ == TNorm::kProduct;
  bool empty = factors.fallback_rule >= 0;
  row->dropped_fraction = 0.0;
  if (!empty) {
    long long size = 1;
    for (int k : factors.counts) size *= k;
    row->rules.resize(size);
    row->phi.resize(size);
    row->rules[0] = 0;
    row->phi[0] = 1.0;
    int n = 1, o = 0;
    for (int j = 0; j < m; ++j) {
      const int* sets = factors.sets.data() + o;
      const double* values = factors.values.data() + o;
      const auto expand = [&](auto combine) {
        n = ExpandSubGrid(sets,
                          values,
                          factors.counts[j],
                          state_->strides[j],
                          n,
                          row->rules.data(),
                          row->phi.data(),
                          combine);
      };
      if (product) {
        expand(std::multiplies<double>());
      } else {
        const TNorm t_norm = t_norm_;
        expand([t_norm](double a, double b) { return ApplyTNorm(t_norm, a, b); });  // T(1, b) = b
      }
      o += factors.counts[j];
    }
    if (product) {
      row->dropped_fraction = factors.dropped_fraction;
    } else {
      // d_l of the sub-grid of nonzero memberships; keep those >= tau max d.
      double largest = 0.0, total = 0.0;
      for (int e = 0; e < n; ++e) {
        largest = std::max(largest, row->phi[e]);
        total += row->phi[e];
      }
      const double floor = tau * largest;
      int kept = 0;
      double kept_mass = 0.0;
      for (int e = 0; e < n; ++e) {
        const double d = row->phi[e];
        if (d > 0.0 && d >= floor) {
          row->rules[kept] = row->rules[e];
          row->phi[kept++] = d;
          kept_mass += d;
        }
      }
      if (kept == 0) {
        empty = true;
      } else {
        row->rules.resize(kept);
        row->phi.resize(kept);
        for (double& v : row->phi) v /= kept_mass;
        row->dropped_fraction = std::max(0.0, 1.0 - kept_mass / total);
      }
    }
  }
  if (empty) {
    row->rules.assign(1, factors.fallback_rule >= 0 ? factors.fallback_rule : FallbackRule(xc.data()));
    row->phi.assign(1, 1.0);
  }
  if (stats != nullptr) stats->Count(clamped, rescaled, empty);
}

double FuzzySystem::TruncatedBasis(std::span<const double> x, double tau, SparseBasisRow* row,
                                   EvaluationStats* stats) const {
  const Eigen::VectorXd& omega = conclusions();  // up to date
  TruncatedRow(x, tau, row, stats);
  double y = 0.0;
  for (std::size_t e = 0; e < row->rules.size(); ++e) y += row->phi[e] * omega[row->rules[e]];
  return y;
}

double FuzzySystem::TruncatedGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha,
                                           double tau, EvaluationStats* stats) {
  if (tau == 0.0) return OnlineGradientEpoch(x, targets, alpha, stats);
  NF_DEMAND(x.cols() == num_inputs());
  NF_DEMAND(targets.size() == x.rows());
  conclusions();  // up to date
  thread_local SparseBasisRow row;
  EvaluationStats local;
  double* w = conclusions_.data();
  double sse = 0.0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    TruncatedRow(std::span<const double>(x.data() + k * x.outerStride(), x.cols()), tau, &row, &local);
    const int* rules = row.rules.data();
    const double* phi = row.phi.data();
    const int n = static_cast<int>(row.rules.size());
    double y = 0.0;
    for (int e = 0; e < n; ++e) y += phi[e] * w[rules[e]];
    const double error = targets[k] - y;
    sse += error * error;
    const double step = alpha * error;  // eq. (35)
    if (!std::isfinite(step)) continue;
    for (int e = 0; e < n; ++e) w[rules[e]] += step * phi[e];
  }
  MarkPaddedBehind();
  if (stats != nullptr) stats->Merge(local);
  return sse;
}

}  // namespace nf
