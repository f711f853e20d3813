// EvaluateWithGradient: Y(x) and dY/d(every parameter) (eqs. 32-34).
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (avx512fintrin.h).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "evaluation_policy.h"
#include "fuzzy_system_state.h"
#include "kernels/contraction.h"
#include "kernels/lanes.h"
#include "kernels/membership_lanes.h"
#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"
#include "separable_basis.h"

namespace nf {

using internal::Dot;
using internal::ExpandGrid;
using internal::kMinNormal;
using internal::KroneckerModel;

double FuzzySystem::EvaluateWithGradient(std::span<const double> x, ModelGradient* gradient,
                                         EvaluationStats* stats) const {
  conclusions();  // up to date
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  const int num_sets = state_->set_offsets.back();
  const bool product = t_norm_ == TNorm::kProduct;
  std::vector<double> xc(m);
  std::vector<MembershipDerivatives> md(num_sets);
  std::vector<double> mu(num_sets);
  std::int64_t clamped = 0;
  std::int64_t rescaled = 0;
  double sums = 1.0;  // product of the inputs' membership sums (product t-norm)
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    xc[j] = std::clamp(x[j], p.lo, p.hi);
    clamped += xc[j] != x[j];
    double* mu_j = mu.data() + state_->set_offsets[j];
    rescaled += InputMemberships(j, xc[j], product, mu_j);
    double sum = 0.0;
    for (int i = 0; i < p.size(); ++i) sum += mu_j[i];
    sums *= sum;
  }
  // Where that product would be subnormal, every input is rescaled (as in Evaluate).
  if (product && sums < kMinNormal) {
    rescaled = 0;
    RescaleEveryInput(xc.data(), mu.data(), &rescaled);
  }
  for (int j = 0; j < m; ++j) {
    const Partition& p = inputs_[j];
    const double* mu_j = mu.data() + state_->set_offsets[j];
    for (int i = 0; i < p.size(); ++i) {
      const MembershipFunction& f = p.sets[i];
      MembershipDerivatives& d = md[state_->set_offsets[j] + i];
      if (f.shape == MembershipShape::kGaussian) {
        // Every derivative is proportional to the (possibly rescaled) value.
        const double u = xc[j] - f.center;
        const double c2 = f.width * f.width;
        d.value = mu_j[i];
        d.d_height = mu_j[i] / f.height;
        d.d_center = mu_j[i] * u / c2;
        d.d_width = mu_j[i] * u * u / (c2 * f.width);
      } else {
        d = f.ValueAndDerivatives(xc[j]);
        if (d.value > 0.0 && mu_j[i] != d.value) {  // rescaled triangle memberships (tiny support values)
          const double scale = mu_j[i] / d.value;
          d.d_height *= scale;
          d.d_center *= scale;
          d.d_width *= scale;
          d.d_width_right *= scale;
        }
        d.value = mu_j[i];
      }
    }
  }
  const int num_rules_local = static_cast<int>(conclusions_.size());
  gradient->d_conclusions.resize(num_rules_local);
  Eigen::VectorXd& phi = gradient->d_conclusions;
  std::vector<int> sizes(m);
  for (int j = 0; j < m; ++j) sizes[j] = inputs_[j].size();
  ExpandGrid(t_norm_, mu.data(), state_->set_offsets.data(), sizes.data(), m, phi.data());
  const double den = phi.sum();
  gradient->d_centers.resize(m);
  gradient->d_widths.resize(m);
  gradient->d_widths_right.resize(m);
  gradient->d_heights.resize(m);
  for (int j = 0; j < m; ++j) {
    gradient->d_centers[j] = Eigen::VectorXd::Zero(sizes[j]);
    gradient->d_widths[j] = Eigen::VectorXd::Zero(sizes[j]);
    gradient->d_widths_right[j] = Eigen::VectorXd::Zero(sizes[j]);
    gradient->d_heights[j] = Eigen::VectorXd::Zero(sizes[j]);
  }
  const bool empty = !(den > 0.0 && std::isfinite(den));
  double y;
  if (empty) {
    const int l = FallbackRule(xc.data());
    phi.setZero();
    phi[l] = 1.0;
    y = conclusions_[l];
  } else {
    y = phi.dot(conclusions_) / den;
    // G[j][i] = sum over rules using set i of input j of (d d_l / d mu_ji) (omega_l - Y).
    std::vector<double> g(num_sets, 0.0);
    std::vector<int> idx(m, 0);
    if (product) {
      // Separable: with E = omega - Y as an n_0 x ... x n_{m-1} tensor, F_0 = E and F_{j+1} = sum_i
      // mu_j[i] F_j[i, :], G_j[i] = F_j[i, :] . T_{j+1}, where T_{j+1} is the Kronecker product of the
      // memberships of inputs j+1 .. m-1 (T_m = [1]). About 2 x num_rules multiply-adds in all.
      std::vector<std::vector<double>> tails(m + 1);
      tails[m] = {1.0};
      for (int j = m - 1; j >= 1; --j) {
        const double* mu_j = mu.data() + state_->set_offsets[j];
        const std::vector<double>& next = tails[j + 1];
        tails[j].resize(static_cast<std::size_t>(sizes[j]) * next.size());
        for (int i = 0; i < sizes[j]; ++i) {
          for (std::size_t t = 0; t < next.size(); ++t) tails[j][i * next.size() + t] = mu_j[i] * next[t];
        }
      }
      std::vector<double> f(conclusions_.data(), conclusions_.data() + num_rules_local), f_next;
      for (double& v : f) v -= y;
      for (int j = 0; j < m; ++j) {
        const int r = state_->strides[j];
        const double* mu_j = mu.data() + state_->set_offsets[j];
        for (int i = 0; i < sizes[j]; ++i)
          g[state_->set_offsets[j] + i] = Dot(f.data() + i * r, tails[j + 1].data(), r);
        if (j == m - 1) break;
        f_next.assign(r, 0.0);
        for (int i = 0; i < sizes[j]; ++i) {
          const double* row = f.data() + static_cast<std::ptrdiff_t>(i) * r;
          for (int t = 0; t < r; ++t) f_next[t] += mu_j[i] * row[t];
        }
        f.swap(f_next);
      }
    }
    for (int l = 0; l < num_rules_local && !product; ++l) {  // min / bounded difference: rule by rule
      const double e = conclusions_[l] - y;
      if (t_norm_ == TNorm::kMinimum) {
        int arg = 0;
        for (int j = 1; j < m; ++j) {
          if (mu[state_->set_offsets[j] + idx[j]] < mu[state_->set_offsets[arg] + idx[arg]]) arg = j;
        }
        if (mu[state_->set_offsets[arg] + idx[arg]] > 0.0) g[state_->set_offsets[arg] + idx[arg]] += e;
      } else {
        double sum = 0.0;
        for (int j = 0; j < m; ++j) sum += mu[state_->set_offsets[j] + idx[j]];
        if (sum - (m - 1) > 0.0) {
          for (int j = 0; j < m; ++j) g[state_->set_offsets[j] + idx[j]] += e;
        }
      }
      for (int j = m - 1; j >= 0; --j) {  // odometer, last input fastest
        if (++idx[j] < sizes[j]) break;
        idx[j] = 0;
      }
    }
    const double inv_den = 1.0 / den;
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < sizes[j]; ++i) {
        const double gi = g[state_->set_offsets[j] + i] * inv_den;
        const MembershipDerivatives& d = md[state_->set_offsets[j] + i];
        gradient->d_centers[j][i] = gi * d.d_center;
        gradient->d_widths[j][i] = gi * d.d_width;
        gradient->d_widths_right[j][i] = gi * d.d_width_right;
        gradient->d_heights[j][i] = gi * d.d_height;
      }
    }
    phi *= inv_den;
  }
  if (stats != nullptr) stats->Count(clamped, rescaled, empty);
  return y;
}

}  // namespace nf
