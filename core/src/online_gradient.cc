// Eq. (35): OnlineGradientStep and OnlineGradientEpoch.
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
#include "kernels/kronecker.h"
#include "kernels/kronecker_update.h"
#include "kernels/lanes.h"
#include "kernels/membership_lanes.h"
#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"

namespace nf {

using internal::Broadcast;
using internal::kLanes;
using internal::KroneckerModel;
using internal::LoadV;
using internal::NormalizeMemberships;
using internal::Scratch;
using internal::StoreV;
using internal::ThreadScratch;
using internal::VecD;
#if defined(__AVX512F__)
using internal::EpochKernel;
using internal::UpdateKernel;
#endif

double FuzzySystem::OnlineGradientStep(std::span<const double> x, double target, double alpha,
                                       EvaluationStats* stats) {
  NF_DEMAND(static_cast<int>(x.size()) == num_inputs());
  const int m = num_inputs();
  Scratch& s = ThreadScratch(state_->set_offsets.back(), state_->contraction_size);
  EvaluationStats local;
  const double y = EvaluateKernel(x.data(), s.mu.data(), s.work.data(), &local);
  if (stats != nullptr) stats->Merge(local);
  const double step = alpha * (target - y);
  if (!std::isfinite(step)) return y;
  if (t_norm_ != TNorm::kProduct || local.empty_firing > 0) {
    thread_local Eigen::VectorXd phi;
    NormalizedBasis(x, &phi);  // (brings conclusions_ up to date)
    conclusions_.noalias() += step * phi;
    MarkPaddedBehind();
    return y;
  }
  // EvaluateKernel left the (possibly rescaled) memberships of every input in s.mu. phi = d / sum d is the
  // Kronecker product of the normalised memberships nu_j (NormalizeMemberships), each at most 1, so that
  // no factor overflows however small sum d is (step / sum d would). tail = nu_1 (x) ... (x) nu_{m-1}
  // (last fastest), built forward, alternating between the two halves of s.work.
  if (static_cast<int>(s.aux.size()) < state_->set_offsets.back()) s.aux.resize(state_->set_offsets.back());
  double* nu = s.aux.data();
  for (int j = 0; j < m; ++j)
    NormalizeMemberships(
        s.mu.data() + state_->set_offsets[j], inputs_[j].size(), nu + state_->set_offsets[j]);
#if defined(__AVX512F__)
  if (state_->kronecker != nullptr &&
      state_->kronecker->registers) {  // the same products and multiply-adds, P in registers
    DispatchShape<UpdateKernel>(state_->kronecker->group,
                                state_->kronecker->blocks,
                                *state_->kronecker,
                                nu,
                                step,
                                PaddedConclusions());
    state_->copies.set_behind(internal::CopyState::kFirst);  // conclusions() copies the rows back when asked
    return y;
  }
#endif
  double* halves[2] = {s.work.data(), s.work.data() + state_->contraction_size / 2};
  double* tail = halves[0];
  tail[0] = 1.0;
  int size = 1;
  for (int j = 1; j < m; ++j) {
    const double* nu_j = nu + state_->set_offsets[j];
    const int n = inputs_[j].size();
    double* next = tail == halves[0] ? halves[1] : halves[0];
    if (n <= kLanes) {
      // One whole vector per a (the padding lanes of nu_j are 0): each store's lanes past n are
      // overwritten by the next one, the last one's land in the buffer's spare room.
      const VecD nu_v = LoadV(nu_j);
      for (int a = 0; a < size; ++a) StoreV(next + a * n, Broadcast(tail[a]) * nu_v);
    } else {
      for (int a = 0; a < size; ++a) {
        const double pa = tail[a];
        double* out = next + a * n;
        for (int b = 0; b < n; ++b) out[b] = pa * nu_j[b];
      }
    }
    tail = next;
    size *= n;
  }
  double* w = conclusions_.data();
  const int full = size / kLanes * kLanes;
  for (int i = 0; i < inputs_[0].size(); ++i) {
    const double f = step * nu[i];
    const VecD fv = Broadcast(f);
    double* block = w + static_cast<std::ptrdiff_t>(i) * size;
    int t = 0;
    for (; t < full; t += kLanes) StoreV(block + t, LoadV(block + t) + fv * LoadV(tail + t));
    for (; t < size; ++t) block[t] += f * tail[t];
  }
  return y;
}

double FuzzySystem::OnlineGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha,
                                        EvaluationStats* stats) {
  NF_DEMAND(x.cols() == num_inputs());
  NF_DEMAND(targets.size() == x.rows());
  NF_DEMAND(conclusions_.size() == static_cast<Eigen::Index>(state_->strides[0]) * inputs_[0].size());
  EvaluationStats local;
  double sse = 0.0;
#if defined(__AVX512F__)
  if (state_->kronecker != nullptr && state_->kronecker->evaluate != nullptr && t_norm_ == TNorm::kProduct) {
    // The steps run on the padded rows alone (as OnlineGradientStep's); conclusions_ is brought up to
    // date when asked (conclusions()).
    const KroneckerModel& km = *state_->kronecker;
    double* w_padded = PaddedConclusions();
    state_->copies.set_behind(internal::CopyState::kFirst);
    alignas(64) double mu[4 * kLanes], nu[4 * kLanes];
    // A sample the register kernel leaves to the general path: one OnlineGradientStep on the model itself,
    // after which the padded rows are brought up to date (if it changed conclusions_) and lead again.
    auto general_step = [&](std::ptrdiff_t k) {
      const double y = OnlineGradientStep(
          std::span<const double>(x.data() + k * x.outerStride(), 3), targets[k], alpha, &local);
      PaddedConclusions();
      state_->copies.set_behind(internal::CopyState::kFirst);
      return (targets[k] - y) * (targets[k] - y);
    };
    sse = DispatchShape<EpochKernel>(km.group,
                                     km.blocks,
                                     km,
                                     x.data(),
                                     static_cast<std::ptrdiff_t>(x.outerStride()),
                                     targets.data(),
                                     static_cast<std::ptrdiff_t>(x.rows()),
                                     alpha,
                                     w_padded,
                                     mu,
                                     nu,
                                     &local,
                                     general_step);
    if (stats != nullptr) stats->Merge(local);
    return sse;
  }
#endif
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const double y = OnlineGradientStep(
        std::span<const double>(x.data() + k * x.outerStride(), x.cols()), targets[k], alpha, &local);
    sse += (targets[k] - y) * (targets[k] - y);
  }
  if (stats != nullptr) stats->Merge(local);
  return sse;
}

}  // namespace nf
