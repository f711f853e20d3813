// Eq. (35) in the Kronecker register kernels (AVX-512 targets): the rank-1 update of the padded rows of
// conclusions, and the epoch that alternates evaluation and update on them.
#ifndef NF_CORE_SRC_KERNELS_KRONECKER_UPDATE_H_
#define NF_CORE_SRC_KERNELS_KRONECKER_UPDATE_H_

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "kernels/kronecker.h"
#include "kernels/lanes.h"
#include "kernels/membership_lanes.h"
#include "nf/core/fuzzy_system.h"

namespace nf::internal {

#if defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
// eq. (35)'s rank-1 update w[i, q] += (step nu_a[i]) P_q of every rule, P_{b n_c + c} = nu_b[b] nu_c[c],
// from the normalised memberships nu (NormalizeMemberships, flat at km.offset: 0 in the padding lanes; b's
// two vectors may reach into c's), w in padded rows (P is 0 in the lanes that hold no rule, so the
// padding stays 0).
template <int kBlocks, int kGroup>
inline void KroneckerUpdateRegisters(const KroneckerModel& km, const double* mu, double step, double* w) {
  const double* mu_a = mu + km.offset[0];
  const double* mu_b = mu + km.offset[1];
  const VecD c = LoadV(mu + km.offset[2]);
  VecD p[kBlocks];
  if constexpr (kGroup == 1) {
#pragma GCC unroll 16
    for (int k = 0; k < kBlocks; ++k) p[k] = Broadcast(mu_b[k]) * c;
  } else {
    const VecD b0 = LoadV(mu_b), b1 = LoadV(mu_b + kLanes), lanes_of_c = LanesOfC(km, c);
#pragma GCC unroll 16
    for (int k = 0; k < kBlocks; ++k) {
      p[k] = (VecD)_mm512_maskz_mov_pd(km.rule_lanes[k], (__m512d)(BlockOfB(km, k, b0, b1) * lanes_of_c));
    }
  }
  for (int i = 0; i < km.n_a; ++i) {
    const VecD f = Broadcast(step * mu_a[i]);
    double* row = w + i * kBlocks * kLanes;
#pragma GCC unroll 16
    for (int k = 0; k < kBlocks; ++k) StoreV(row + k * kLanes, LoadV(row + k * kLanes) + f * p[k]);
  }
}

// OnlineGradientEpoch where km.evaluate is set, on the model's padded rows of conclusions alone (whole
// vectors, so that every load of an evaluation finds the update's store of the same vector): per
// sample KroneckerEvaluateRegisters and KroneckerUpdateRegisters, the same arithmetic as
// OnlineGradientStep. The evaluation is called through km.evaluate rather than inlined, so that the loop
// body does not hold both kernels' registers at once. A sample that needs the general path goes
// through `general_step(k)`.
// Returns the sum of squared errors before the steps.
template <int kBlocks, int kGroup, typename GeneralStep>
double KroneckerEpoch(const KroneckerModel& km, const double* x, std::ptrdiff_t x_stride,
                      const double* targets, std::ptrdiff_t count, double alpha, double* w_padded, double* mu,
                      double* nu, EvaluationStats* stats, GeneralStep general_step) {
  double sse = 0.0;
  std::int64_t clamped_total = 0, evaluations = 0;
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    double den = 0.0;
    std::int64_t clamped = 0;
    bool general = false;
    const double y = km.evaluate(km, x + k * x_stride, w_padded, mu, &den, &clamped, &general);
    if (general) {
      sse += general_step(k);
      continue;
    }
    ++evaluations;
    clamped_total += clamped;
    const double error = targets[k] - y;
    sse += error * error;
    const double step = alpha * error;
    if (!std::isfinite(step)) continue;
    NormalizeMemberships(mu + km.offset[0], km.n_a, nu + km.offset[0]);
    NormalizeMemberships(mu + km.offset[1], km.n_b, nu + km.offset[1]);
    NormalizeMemberships(mu + km.offset[2], km.n_c, nu + km.offset[2]);
    KroneckerUpdateRegisters<kBlocks, kGroup>(km, nu, step, w_padded);
  }
  stats->evaluations += evaluations;
  stats->clamped_inputs += clamped_total;
  return sse;
}

template <int kBlocks, int kGroup>
struct UpdateKernel {
  static void Run(const KroneckerModel& km, const double* mu, double scale, double* w_padded) {
    KroneckerUpdateRegisters<kBlocks, kGroup>(km, mu, scale, w_padded);
  }
};
template <int kBlocks, int kGroup>
struct EpochKernel {
  template <typename... Args>
  static double Run(Args&&... args) {
    return KroneckerEpoch<kBlocks, kGroup>(args...);
  }
};
#pragma GCC diagnostic pop
#endif

}  // namespace nf::internal

#endif  // NF_CORE_SRC_KERNELS_KRONECKER_UPDATE_H_
