// RuleBaseModel: eq. (5) on the rule base, its regressor and its gradients.
//
// Every evaluation computes the memberships of all sets once (input by input), the firing strengths
// w_l of eq. (27) from them, rule by rule, and Y = sum_l w_l y_l / sum_l w_l. With every set Gaussian
// and the product t-norm the strengths are exp(sum_j log mu - max) (one exp per rule, in vector lanes);
// otherwise they are the plain products (or minima), recomputed in the log domain where their sum
// underflows. Premise gradients: for the plain product strengths d w_l / d p is the product of the
// other inputs' memberships times d mu / d p of the set that p belongs to; for rescaled strengths it is
// w_l (d mu / d p) / mu (the same, as the scale does not depend on p); for the minimum, d mu / d p of
// the set attaining it (times the scale).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "kernels/gaussian_membership.h"
#include "kernels/lanes.h"
#include "nf/core/check.h"
#include "nf/core/rule_base_model.h"
#include "rule_base_model_state.h"

namespace nf {

namespace {

using Derived = RuleBaseModel::Derived;

// Below this sum of the plain firing strengths they are recomputed in the log domain.
constexpr double kUnderflowSum = 1e-290;

// Scratch of one evaluation, per thread.
struct Work {
  std::vector<double> xc;           // the clamped point
  std::vector<double> mu;           // per flat set: membership, or log membership (log domain)
  std::vector<double> w;            // per rule (padded to whole lanes): firing strength, possibly rescaled
  std::vector<int> argmin;          // minimum t-norm: per rule, the flat set attaining the minimum
  std::vector<double> y;            // per rule: consequent y_l(xc)
  std::vector<double> ratio;        // per flat set x 2 (centre, width): (d mu / d p) / mu
  std::vector<double> shape_ratio;  // per kShapes value: (d mu / d p) / mu
  std::vector<double> sensitivity;  // per flat set: G_k of BlockGradients
  // True if w holds the strengths rescaled (the log domain); false if they are the plain ones.
  bool scaled = false;
};

Work& ThreadWork(const Derived& d) {
  thread_local Work work;
  const size_t padded = static_cast<size_t>(internal::Padded(std::max(1, d.num_rules)));
  if (work.w.size() < padded) work.w.resize(padded);
  if (work.mu.size() < static_cast<size_t>(d.num_sets) + 1) work.mu.resize(d.num_sets + 1);
  if (work.xc.size() < static_cast<size_t>(d.num_inputs)) work.xc.resize(d.num_inputs);
  if (work.y.size() < static_cast<size_t>(d.num_rules)) work.y.resize(d.num_rules);
  if (!d.product && work.argmin.size() < static_cast<size_t>(d.num_rules)) work.argmin.resize(d.num_rules);
  return work;
}

void Clamp(const Derived& d, std::span<const double> x, double* xc) {
  NF_DEMAND(static_cast<int>(x.size()) == d.num_inputs);
  for (int j = 0; j < d.num_inputs; ++j) xc[j] = std::clamp(x[j], d.lo[j], d.hi[j]);
}

// The membership of flat set k at xc, with the bell's integer powers by multiplication.
// |z|^(2 s) of bell k (by multiplication for the integer slopes).
inline double BellPower(const Derived& d, int k, double z) {
  const int s = d.bell_integer_slope[k];
  const double q = z * z;
  if (s == 0) return std::pow(q, d.sets[k].slope);
  double t = q;
  for (int i = 1; i < s; ++i) t *= q;
  return t;
}

inline double SetValue(const Derived& d, int k, double x) {
  if (d.bell_integer_slope[k] > 0) {
    const MembershipFunction& f = d.sets[k];
    return f.height / (1.0 + BellPower(d, k, (x - f.center) * d.inv_width[k]));
  }
  return d.sets[k].Value(x);
}

// The rule whose sets are nearest to xc (policy 3 of rule_base_model.h).
int NearestRule(const Derived& d, const double* xc) {
  const int m = d.num_inputs;
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int l = 0; l < d.num_rules; ++l) {
    double distance = 0.0;
    for (int j = 0; j < m; ++j) {
      const int k = d.rule_flat[static_cast<size_t>(l) * m + j];
      const double dj = k == d.num_sets ? 0.0 : d.sets[k].SupportDistance(xc[j]);  // the unit set: 0
      distance = d.product ? distance + dj : std::max(distance, dj);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = l;
    }
  }
  return best;
}

// The firing strengths at the clamped point xc into work->w[0, R) (a common positive factor aside) and
// their sum. At a point where every strength is 0 returns 0 and sets *fallback to the nearest rule
// (otherwise -1).
double Strengths(const Derived& d, const double* xc, Work* work, int* fallback) {
  const int m = d.num_inputs;
  const int R = d.num_rules;
  double* mu = work->mu.data();
  double* w = work->w.data();
  const int* flat = d.rule_flat.data();
  *fallback = -1;
  work->scaled = true;
  if (d.gaussian_product) {
    for (int k = 0; k < d.num_sets; ++k) {
      mu[k] = internal::GaussianLogMembership(
          xc[d.set_input[k]], d.sets[k].center, d.inv_width[k], d.log_height[k]);
    }
    mu[d.num_sets] = 0.0;  // the unit set
    double top = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < R; ++l) {
      const int* f = flat + static_cast<size_t>(l) * m;
      double s = mu[f[0]];
      for (int j = 1; j < m; ++j) s += mu[f[j]];
      w[l] = s;
      top = std::max(top, s);
    }
    for (int l = 0; l < R; ++l) w[l] -= top;
    const int padded = internal::Padded(R);
    for (int l = R; l < padded; ++l) w[l] = 0.0;
    internal::ExpNonPositive(w, w, padded);
    double sum = 0.0;
    for (int l = 0; l < R; ++l) sum += w[l];
    return sum;
  }
  for (int k = 0; k < d.num_sets; ++k) mu[k] = SetValue(d, k, xc[d.set_input[k]]);
  mu[d.num_sets] = 1.0;  // the unit set
  double sum = 0.0;
  for (int l = 0; l < R; ++l) {
    const int* f = flat + static_cast<size_t>(l) * m;
    double v = mu[f[0]];
    if (d.product) {
      for (int j = 1; j < m; ++j) v *= mu[f[j]];
    } else {
      int at = f[0];
      for (int j = 1; j < m; ++j) {
        // A set attaining the minimum of 1 takes the place of the unit set (a don't care).
        if (mu[f[j]] < v || (at == d.num_sets && mu[f[j]] == v)) {
          v = mu[f[j]];
          at = f[j];
        }
      }
      work->argmin[l] = at;
    }
    w[l] = v;
    sum += v;
  }
  if (sum >= kUnderflowSum) {
    work->scaled = false;
    return sum;
  }
  // Policy 2: the log domain, relative to the largest strength.
  for (int k = 0; k < d.num_sets; ++k) mu[k] = d.sets[k].LogValue(xc[d.set_input[k]]);
  mu[d.num_sets] = 0.0;  // the unit set
  double top = -std::numeric_limits<double>::infinity();
  for (int l = 0; l < R; ++l) {
    const int* f = flat + static_cast<size_t>(l) * m;
    double v = mu[f[0]];
    if (d.product) {
      for (int j = 1; j < m; ++j) v += mu[f[j]];
    } else {
      int at = f[0];
      for (int j = 1; j < m; ++j) {
        // A set attaining the minimum of 1 takes the place of the unit set (a don't care).
        if (mu[f[j]] < v || (at == d.num_sets && mu[f[j]] == v)) {
          v = mu[f[j]];
          at = f[j];
        }
      }
      work->argmin[l] = at;
    }
    w[l] = v;
    top = std::max(top, v);
  }
  if (top == -std::numeric_limits<double>::infinity()) {
    *fallback = NearestRule(d, xc);
    return 0.0;
  }
  sum = 0.0;
  for (int l = 0; l < R; ++l) {
    w[l] = std::exp(w[l] - top);
    sum += w[l];
  }
  return sum;
}

// y_l(xc) for every rule into work->y.
void RuleConsequents(const Derived& d, const Eigen::VectorXd& theta, const double* xc, Work* work) {
  const int m = d.num_inputs;
  if (d.consequents_per_rule == 1) {
    for (int l = 0; l < d.num_rules; ++l) work->y[l] = theta[l];
    return;
  }
  const double* t = theta.data();
  for (int l = 0; l < d.num_rules; ++l, t += m + 1) {
    double y = t[0];
    for (int j = 0; j < m; ++j) y += t[1 + j] * xc[j];
    work->y[l] = y;
  }
}

double RuleConsequent(const Derived& d, const Eigen::VectorXd& theta, const double* xc, int l) {
  const int m = d.num_inputs;
  if (d.consequents_per_rule == 1) return theta[l];
  const double* t = theta.data() + static_cast<size_t>(l) * (m + 1);
  double y = t[0];
  for (int j = 0; j < m; ++j) y += t[1 + j] * xc[j];
  return y;
}

// eq. (5) from the strengths in work->w.
double WeightedAverage(const Derived& d, const Eigen::VectorXd& theta, const double* xc, const Work& work,
                       double sum) {
  const int m = d.num_inputs;
  const int R = d.num_rules;
  const double* w = work.w.data();
  const double* t = theta.data();
  if (d.consequents_per_rule == 1) {
    double num = 0.0;
    for (int l = 0; l < R; ++l) num += w[l] * t[l];
    return num / sum;
  }
  // sum_l w_l (a_l0 + a_l . xc) = (sum_l w_l a_l0) + sum_j xc_j (sum_l w_l a_lj)
  double v[RuleBaseModel::kMaxInputs + 1] = {};
  for (int l = 0; l < R; ++l, t += m + 1) {
    const double wl = w[l];
    for (int j = 0; j <= m; ++j) v[j] += wl * t[j];
  }
  double num = v[0];
  for (int j = 0; j < m; ++j) num += v[1 + j] * xc[j];
  return num / sum;
}

// The derivatives of every set's membership at xc with respect to its centre and width (work->ratio)
// and its kShapes values (work->shape_ratio): divided by the membership where `scaled` (0 where it is
// 0), the plain derivatives otherwise.
void PremiseDerivatives(const Derived& d, const double* xc, bool scaled, bool shapes, Work* work) {
  work->ratio.assign(2 * static_cast<size_t>(d.num_sets), 0.0);
  work->shape_ratio.assign(d.num_shape_parameters, 0.0);
  for (int k = 0; k < d.num_sets; ++k) {
    const MembershipFunction& f = d.sets[k];
    const double x = xc[d.set_input[k]];
    double* r = work->ratio.data() + 2 * k;
    double* rs = work->shape_ratio.data() + d.shape_offset[k];
    if (f.shape == MembershipShape::kGaussian) {
      const double z = (x - f.center) * d.inv_width[k];
      const double mu = scaled ? 1.0 : work->mu[k];
      r[0] = mu * z * d.inv_width[k];
      r[1] = mu * z * z * d.inv_width[k];
    } else if (f.shape == MembershipShape::kGbell) {
      // log mu = log a - log(1 + t), t = |z|^(2 s): d log mu / d t = -1 / (1 + t), q = t / (1 + t);
      // times mu for the plain derivatives.
      const double z = (x - f.center) * d.inv_width[k];
      if (z == 0.0) continue;
      const double t = BellPower(d, k, z);
      const double q = t > 1.0 ? 1.0 / (1.0 + 1.0 / t) : t / (1.0 + t);
      const double mu = scaled ? 1.0 : work->mu[k];
      r[0] = mu * 2.0 * f.slope * q / z * d.inv_width[k];
      r[1] = mu * 2.0 * f.slope * q * d.inv_width[k];
      if (shapes) rs[0] = -mu * q * 2.0 * std::log(std::abs(z));
    } else {
      const MembershipDerivatives md = f.ValueAndDerivatives(x);
      double divide = 1.0;
      if (scaled) {
        if (!(md.value > 0.0)) continue;
        divide = md.value;
      }
      r[0] = md.d_center / divide;
      r[1] = md.d_width / divide;
      if (f.shape == MembershipShape::kTriangular) {
        rs[0] = md.d_width_right / divide;
      } else {
        rs[0] = md.d_plateau / divide;
        rs[1] = md.d_width_right / divide;
      }
    }
  }
}

int ShapeCount(const Derived& d, int k) {
  return (k + 1 < d.num_sets ? d.shape_offset[k + 1] : d.num_shape_parameters) - d.shape_offset[k];
}

}  // namespace

double RuleBaseModel::FiringStrengths(std::span<const double> x, Eigen::VectorXd* strengths) const {
  const Derived& d = *derived_;
  Work& work = ThreadWork(d);
  Clamp(d, x, work.xc.data());
  strengths->resize(d.num_rules);
  const int m = d.num_inputs;
  for (int k = 0; k < d.num_sets; ++k) work.mu[k] = d.sets[k].Value(work.xc[d.set_input[k]]);
  work.mu[d.num_sets] = 1.0;  // the unit set
  double sum = 0.0;
  for (int l = 0; l < d.num_rules; ++l) {
    double v = work.mu[d.rule_flat[static_cast<size_t>(l) * m]];
    for (int j = 1; j < m; ++j)
      v = ApplyTNorm(t_norm_, v, work.mu[d.rule_flat[static_cast<size_t>(l) * m + j]]);
    (*strengths)[l] = v;
    sum += v;
  }
  return sum;
}

double RuleBaseModel::NormalizedFiringStrengths(std::span<const double> x, Eigen::VectorXd* phi) const {
  const Derived& d = *derived_;
  Work& work = ThreadWork(d);
  Clamp(d, x, work.xc.data());
  int fallback = -1;
  const double sum = Strengths(d, work.xc.data(), &work, &fallback);
  phi->resize(d.num_rules);
  if (fallback >= 0) {
    phi->setZero();
    (*phi)[fallback] = 1.0;
    return RuleConsequent(d, consequents_, work.xc.data(), fallback);
  }
  for (int l = 0; l < d.num_rules; ++l) (*phi)[l] = work.w[l] / sum;
  return Output(x);
}

namespace {

// Output's vector path holds its strengths on the stack up to this many rules and sets.
constexpr int kStackRules = 512;

#if defined(__AVX512F__)
// GCC 12 reports the _mm512_undefined_pd() inside _mm512_scalef_pd (Exp2N8) as uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// Every set Gaussian, product t-norm: the strengths 2^(t_l - max), t_l = sum_j of eq. (1)'s base-2
// exponents (MembershipExponent2), 8 rules per vector operation, into w[0, padded_rules) (0 in the
// padding); returns their sum (>= 1). Returns 0 (w unusable) where the largest t_l is below -1000:
// the exponents are clamped at kMinExponent2 per input, which is exact only while the rules that
// matter are far above it (then the scalar log-domain path is taken).
double GaussianProductStrengthsV(const Derived& d, const double* xc, double* w) {
  using internal::VecD;
  using internal::VecU;
  const int P = d.padded_rules;
  VecD top = internal::Broadcast(-std::numeric_limits<double>::infinity());
  for (int b = 0; b < P; b += internal::kLanes) {
    VecD t = internal::MembershipExponent2(internal::Broadcast(xc[0]),
                                           internal::LoadV(&d.rule_center[b]),
                                           internal::LoadV(&d.rule_scale2[b]),
                                           internal::LoadV(&d.rule_log2_height[b]));
    for (int j = 1; j < d.num_inputs; ++j) {
      const size_t at = static_cast<size_t>(j) * P + b;
      t += internal::MembershipExponent2(internal::Broadcast(xc[j]),
                                         internal::LoadV(&d.rule_center[at]),
                                         internal::LoadV(&d.rule_scale2[at]),
                                         internal::LoadV(&d.rule_log2_height[at]));
    }
    internal::StoreV(w + b, t);
    top = internal::Select(t > top, t, top);
  }
  double lanes[internal::kLanes];
  internal::StoreV(lanes, top);
  const double m = *std::max_element(lanes, lanes + internal::kLanes);
  if (!(m > -1000.0)) return 0.0;
  constexpr int kGroup = 4;
  const int blocks = P / internal::kLanes;
  const VecD floor = internal::Broadcast(internal::kMinExponent2);
  VecD sum{};
  for (int start = 0; start < blocks; start += kGroup) {
    const int count = std::min(kGroup, blocks - start);
    VecD e[kGroup];
    for (int c = 0; c < kGroup; ++c) {
      const VecD v =
          internal::LoadV(w + (start + std::min(c, count - 1)) * internal::kLanes) - internal::Broadcast(m);
      e[c] = internal::Select(v < floor, floor, v);  // Exp2N8's range; 2^-2100 = 0
    }
    internal::Exp2N8<VecD, VecU, kGroup>(e);
    for (int c = 0; c < count; ++c) {
      internal::StoreV(w + (start + c) * internal::kLanes, e[c]);
      sum += e[c];
    }
  }
  return internal::HorizontalSum(sum);
}
#if defined(__AVX512F__)
#pragma GCC diagnostic pop
#endif

// eq. (5) from the strengths w[0, padded_rules) (0 in the padding) and their sum, with the consequents
// coefficient by coefficient (padded_consequents): y_l for 8 rules per operation, then sum_l w_l y_l.
double WeightedAverageV(const Derived& d, const double* padded_theta, const double* xc, const double* w,
                        double sum) {
  using internal::VecD;
  const int P = d.padded_rules;
  const int stride = d.consequents_per_rule;
  VecD acc{};
  for (int b = 0; b < P; b += internal::kLanes) {
    VecD y = internal::LoadV(padded_theta + b);
    for (int k = 1; k < stride; ++k) {
      y += internal::LoadV(padded_theta + static_cast<size_t>(k) * P + b) * internal::Broadcast(xc[k - 1]);
    }
    acc += internal::LoadV(w + b) * y;
  }
  return internal::HorizontalSum(acc) / sum;
}

#if defined(__AVX512F__)
// GCC 12 reports the _mm512_undefined_pd() inside _mm512_scalef_pd (Exp2N8) and
// the undefined sources of other masked intrinsics as uninitialized. as uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// The clamped point x (M <= kLanes inputs) broadcast input by input (xv[j] = xc_j in every lane) and,
// on AVX-512, returned in one vector (lanes from M on 0), otherwise stored in xc: one vector clamp (NaN
// stays NaN, as with std::clamp) and a permute per input on AVX-512.
template <int M>
__attribute__((always_inline)) inline internal::VecD ClampBroadcast(const Derived& d, const double* x,
                                                                    internal::VecD* xv, double* xc) {
#if defined(__AVX512F__)
  constexpr __mmask8 kMask = static_cast<__mmask8>((1u << M) - 1);
  const __m512d v = _mm512_maskz_mov_pd(
      kMask,
      _mm512_min_pd(_mm512_loadu_pd(d.hi_lanes),
                    _mm512_max_pd(_mm512_loadu_pd(d.lo_lanes), _mm512_maskz_loadu_pd(kMask, x))));
  for (int j = 0; j < M; ++j) xv[j] = (internal::VecD)_mm512_permutexvar_pd(_mm512_set1_epi64(j), v);
  (void)xc;
  return (internal::VecD)v;
#else
  for (int j = 0; j < M; ++j) {
    xc[j] = std::clamp(x[j], d.lo[j], d.hi[j]);
    xv[j] = internal::Broadcast(xc[j]);
  }
  return internal::VecD{};
#endif
}

// eq. (5) from the lane sums of sum_l w_l y_l (num) and sum_l w_l (den): false where the latter is below
// kUnderflowSum or not a number. Both horizontal sums in one shuffle tree on AVX-512.
__attribute__((always_inline)) inline bool Quotient(internal::VecD num, internal::VecD den, double* y) {
#if defined(__AVX512F__)
  const __m256d n4 =
      _mm256_add_pd(_mm512_castpd512_pd256((__m512d)num), _mm512_extractf64x4_pd((__m512d)num, 1));
  const __m256d d4 =
      _mm256_add_pd(_mm512_castpd512_pd256((__m512d)den), _mm512_extractf64x4_pd((__m512d)den, 1));
  const __m256d pairs = _mm256_hadd_pd(n4, d4);  // n0+n1, d0+d1, n2+n3, d2+d3
  const __m128d both = _mm_add_pd(_mm256_castpd256_pd128(pairs), _mm256_extractf128_pd(pairs, 1));
  const double sum = _mm_cvtsd_f64(_mm_unpackhi_pd(both, both));
  if (!(sum >= kUnderflowSum)) return false;
  *y = _mm_cvtsd_f64(both) / sum;
#else
  const double sum = internal::HorizontalSum(den);
  if (!(sum >= kUnderflowSum)) return false;
  *y = internal::HorizontalSum(num) / sum;
#endif
  return true;
}

// y_l = a_l0 + sum_j a_lj xc_j (first order) or b_l for the 8 rules of the block at b (padded_theta
// coefficient by coefficient).
template <int M, bool kFirstOrder>
__attribute__((always_inline)) inline internal::VecD BlockConsequents(const double* padded_theta, int P,
                                                                      int b, const internal::VecD* xv) {
  internal::VecD y = internal::LoadV(padded_theta + b);
  if (kFirstOrder) {
    for (int j = 0; j < M; ++j)
      y += internal::LoadV(padded_theta + static_cast<size_t>(j + 1) * P + b) * xv[j];
  }
  return y;
}

// Every set Gaussian, product t-norm, M <= kLanes inputs: eq. (5) in one pass over the rules, 8 per
// vector operation, with the strengths 2^(t_l), t_l = offset_l - sum_j (s (xc_j - b))^2 (the product
// of eq. (1)'s memberships as one power of two per rule), without the rescaling by the largest one.
// Returns false (and leaves *y alone) where their sum is below kUnderflowSum or not a number.
template <int M, bool kFirstOrder>
bool GaussianProductOutputV(const Derived& d, const double* padded_theta, const double* x, double* y) {
  using internal::VecD;
  using internal::VecU;
  const int P = d.padded_rules;
  VecD xv[M];
  double xc[internal::kLanes];
  ClampBroadcast<M>(d, x, xv, xc);
  const VecD floor = internal::Broadcast(internal::kMinExponent2);
  const double* center = d.rule_center.data();
  const double* scale = d.rule_scale2.data();
  VecD num{}, den{};
  for (int b = 0; b < P; b += internal::kLanes) {
    VecD t = internal::LoadV(&d.rule_log2_offset[b]);
    for (int j = 0; j < M; ++j) {
      const size_t at = static_cast<size_t>(j) * P + b;
      const VecD z = (xv[j] - internal::LoadV(center + at)) * internal::LoadV(scale + at);
      t -= z * z;
    }
    // max(t, kMinExponent2), Exp2N8's range (2^-2100 = 0); NaN stays NaN.
#if defined(__AVX512F__)
    t = (VecD)_mm512_max_pd((__m512d)floor, (__m512d)t);
#else
    t = internal::Select(t < floor, floor, t);
#endif
    internal::Exp2N8<VecD, VecU, 1>(&t);
    num += t * BlockConsequents<M, kFirstOrder>(padded_theta, P, b, xv);
    den += t;
  }
  return Quotient(num, den, y);
}

// The memberships of the 8 flat sets from k (bell_product) at the points x: h / (1 + (z^2)^s),
// z = (x - b) / c, the power by the same successive products as BellPower (so the same values, bit for
// bit).
__attribute__((always_inline)) inline internal::VecD BellLanes(const Derived& d, internal::VecD x, int k) {
  using internal::VecD;
  const VecD z = (x - internal::LoadV(&d.lane_center[k])) * internal::LoadV(&d.lane_inv_width[k]);
  const VecD q = z * z;
  VecD t = q;
  if (d.uniform_bell_slope) {
    for (int i = 1; i < d.max_bell_slope; ++i) t *= q;
  } else {
    const VecD slope = internal::LoadV(&d.lane_slope[k]);
    for (int i = 1; i < d.max_bell_slope; ++i) t = internal::Select(internal::Broadcast(i) < slope, t * q, t);
  }
  return internal::LoadV(&d.lane_height[k]) / (1.0 + t);
}

// Every set a bell with an integer slope, product t-norm, M <= kLanes inputs: eq. (5) with the
// memberships of 8 sets per vector operation and, for at most 16 sets on AVX-512, each rule's product
// of memberships gathered from the two membership vectors by permutes, 8 rules per operation, in the
// same pass as the weighted sum. Returns false where the sum of the strengths is below kUnderflowSum or
// not a number.
// BellProductOutputV's general form: the memberships into an array, the products rule by rule.
template <int M, bool kFirstOrder>
__attribute__((noinline)) bool BellProductOutputArrays(const Derived& d, const double* padded_theta,
                                                       const double* xc, const internal::VecD* xv,
                                                       double* y) {
  using internal::VecD;
  const int P = d.padded_rules;
  const int R = d.num_rules;
  if (d.bell_lanes > kStackRules || P > kStackRules) return false;
  alignas(64) double xs[kStackRules], mu[kStackRules], w[kStackRules];
  const int sets = d.bell_lanes;
  for (int k = 0; k < sets; ++k) xs[k] = xc[d.lane_input[k]];
  for (int k = 0; k < sets; k += internal::kLanes)
    internal::StoreV(mu + k, BellLanes(d, internal::LoadV(xs + k), k));
  const int* flat = d.rule_flat.data();
  for (int l = 0; l < R; ++l, flat += M) {
    double v = mu[flat[0]];
    for (int j = 1; j < M; ++j) v *= mu[flat[j]];
    w[l] = v;
  }
  for (int l = R; l < P; ++l) w[l] = 0.0;
  VecD num{}, den{};
  for (int b = 0; b < P; b += internal::kLanes) {
    const VecD wb = internal::LoadV(w + b);
    num += wb * BlockConsequents<M, kFirstOrder>(padded_theta, P, b, xv);
    den += wb;
  }
  return Quotient(num, den, y);
}

// Every set a bell with an integer slope, product t-norm, M <= kLanes inputs: eq. (5) with the
// memberships of 8 sets per vector operation and, for at most 16 sets on AVX-512, each rule's product
// of memberships gathered from the two membership vectors by permutes, 8 rules per operation, in the
// same pass as the weighted sum. Returns false where the sum of the strengths is below kUnderflowSum or
// not a number.
template <int M, bool kFirstOrder>
bool BellProductOutputV(const Derived& d, const double* padded_theta, const double* x, double* y) {
  using internal::VecD;
  VecD xv[M];
  double xc[internal::kLanes];
  const VecD point = ClampBroadcast<M>(d, x, xv, xc);
#if defined(__AVX512F__)
  if (!d.rule_lane.empty()) {
    const int P = d.padded_rules;
    const int R = d.num_rules;
    // The input of every set's lane, from the clamped point by a permute.
    auto lane_x = [&](int k) {
      const __m512i input =
          _mm512_cvtepi32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(&d.lane_input[k])));
      return (VecD)_mm512_permutexvar_pd(input, (__m512d)point);
    };
    const __m512d mu_lo = (__m512d)BellLanes(d, lane_x(0), 0);
    const __m512d mu_hi = d.bell_lanes > internal::kLanes
                              ? (__m512d)BellLanes(d, lane_x(internal::kLanes), internal::kLanes)
                              : _mm512_setzero_pd();
    const long long* lanes = d.rule_lane.data();
    VecD num{}, den{};
    for (int b = 0; b < P; b += internal::kLanes) {
      VecD w = (VecD)_mm512_permutex2var_pd(mu_lo, _mm512_loadu_si512(lanes + b), mu_hi);
      for (int j = 1; j < M; ++j) {
        w *= (VecD)_mm512_permutex2var_pd(
            mu_lo, _mm512_loadu_si512(lanes + static_cast<size_t>(j) * P + b), mu_hi);
      }
      if (b + internal::kLanes > R) w = internal::FirstLanes(w, R - b);
      num += w * BlockConsequents<M, kFirstOrder>(padded_theta, P, b, xv);
      den += w;
    }
    return Quotient(num, den, y);
  }
  internal::StoreV(xc, point);
#else
  (void)point;
#endif
  return BellProductOutputArrays<M, kFirstOrder>(d, padded_theta, xc, xv, y);
}

// The kernels by number of inputs (1 .. kLanes) and order.
template <template <int, bool> class Kernel, int... kM>
OutputKernel KernelFor(int m, bool first_order, std::integer_sequence<int, kM...>) {
  OutputKernel result = nullptr;
  ((m == kM + 1 ? (result = first_order ? &Kernel<kM + 1, true>::Run : &Kernel<kM + 1, false>::Run) : result),
   ...);
  return result;
}
template <int M, bool kFirstOrder>
struct GaussianKernel {
  static bool Run(const Derived& d, const double* t, const double* x, double* y) {
    return GaussianProductOutputV<M, kFirstOrder>(d, t, x, y);
  }
};
template <int M, bool kFirstOrder>
struct BellKernel {
  static bool Run(const Derived& d, const double* t, const double* x, double* y) {
    return BellProductOutputV<M, kFirstOrder>(d, t, x, y);
  }
};

#if defined(__AVX512F__)
#pragma GCC diagnostic pop
#endif

}  // namespace

OutputKernel SelectOutputKernel(const Derived& d) {
  if (d.num_inputs < 1 || d.num_inputs > internal::kLanes) return nullptr;
  const bool first_order = d.consequents_per_rule > 1;
  const auto inputs = std::make_integer_sequence<int, internal::kLanes>();
  if (d.gaussian_product) return KernelFor<GaussianKernel>(d.num_inputs, first_order, inputs);
  if (d.bell_product) return KernelFor<BellKernel>(d.num_inputs, first_order, inputs);
  return nullptr;
}

double RuleBaseModel::Output(std::span<const double> x) const {
  const Derived& d = *derived_;
  NF_DEMAND(static_cast<int>(x.size()) == d.num_inputs);
  double y;
  if (d.output_kernel != nullptr && d.output_kernel(d, padded_consequents_.data(), x.data(), &y)) return y;
  return OutputGeneral(x);
}

// Output where no vector kernel applies or its strengths underflow.
double RuleBaseModel::OutputGeneral(std::span<const double> x) const {
  const Derived& d = *derived_;
  double xc[kMaxInputs];
  Clamp(d, x, xc);
  if (d.product && d.padded_rules <= kStackRules && d.num_sets <= kStackRules) {
    alignas(64) double w[kStackRules];
    if (d.gaussian_product) {
      const double sum = GaussianProductStrengthsV(d, xc, w);
      if (sum > 0.0) return WeightedAverageV(d, padded_consequents_.data(), xc, w, sum);
    } else {
      double mu[kStackRules + 1];
      for (int k = 0; k < d.num_sets; ++k) mu[k] = SetValue(d, k, xc[d.set_input[k]]);
      mu[d.num_sets] = 1.0;  // the unit set
      const int m = d.num_inputs;
      const int* flat = d.rule_flat.data();
      double sum = 0.0;
      for (int l = 0; l < d.num_rules; ++l, flat += m) {
        double v = mu[flat[0]];
        for (int j = 1; j < m; ++j) v *= mu[flat[j]];
        w[l] = v;
        sum += v;
      }
      if (sum >= kUnderflowSum) {
        for (int l = d.num_rules; l < d.padded_rules; ++l) w[l] = 0.0;
        return WeightedAverageV(d, padded_consequents_.data(), xc, w, sum);
      }
    }
  }
  Work& work = ThreadWork(d);
  int fallback = -1;
  const double sum = Strengths(d, xc, &work, &fallback);
  if (fallback >= 0) return RuleConsequent(d, consequents_, xc, fallback);
  return WeightedAverage(d, consequents_, xc, work, sum);
}

void RuleBaseModel::OutputBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y) const {
  NF_DEMAND(y.size() == x.rows());
  NF_DEMAND(x.cols() == num_inputs());
  for (Eigen::Index k = 0; k < x.rows(); ++k)
    y[k] = Output(std::span<const double>(x.row(k).data(), x.cols()));
}

double RuleBaseModel::Regressor(std::span<const double> x, Eigen::VectorXd* r) const {
  const ParameterBlock blocks[] = {ParameterBlock::kConsequents};
  Eigen::VectorXd* const gradients[] = {r};
  return BlockGradients(x, blocks, gradients);
}

double RuleBaseModel::BlockGradient(std::span<const double> x, ParameterBlock block,
                                    Eigen::VectorXd* gradient) const {
  const ParameterBlock blocks[] = {block};
  Eigen::VectorXd* const gradients[] = {gradient};
  return BlockGradients(x, blocks, gradients);
}

double RuleBaseModel::BlockGradients(std::span<const double> x, std::span<const ParameterBlock> blocks,
                                     std::span<Eigen::VectorXd* const> gradients) const {
  NF_DEMAND(blocks.size() == gradients.size());
  const Derived& d = *derived_;
  const int m = d.num_inputs;
  const int R = d.num_rules;
  // Output's value, bit for bit (from its own path; before the scratch below is filled).
  const double y_out = Output(x);
  Work& work = ThreadWork(d);
  double* xc = work.xc.data();
  Clamp(d, x, xc);
  int fallback = -1;
  const double sum = Strengths(d, xc, &work, &fallback);
  RuleConsequents(d, consequents_, xc, &work);

  bool premises = false, any_shapes = false;
  for (ParameterBlock block : blocks) {
    premises |= block != ParameterBlock::kConsequents;
    any_shapes |= block == ParameterBlock::kShapes;
  }
  // G_k = sum over the rules l using set k of (dY / d w_l) (d w_l / d mu_k), with d mu_k / d p divided
  // by mu_k where the strengths are rescaled (PremiseDerivatives).
  std::vector<double>& sensitivity = work.sensitivity;
  if (premises && fallback < 0) {
    PremiseDerivatives(d, xc, work.scaled, any_shapes, &work);
    sensitivity.assign(d.num_sets + 1, 0.0);  // the last: the unit set's, unused
    double others[kMaxInputs];
    for (int l = 0; l < R; ++l) {
      const double spread = (work.y[l] - y_out) / sum;  // dY / d w_l
      if (spread == 0.0) continue;
      const int* f = d.rule_flat.data() + static_cast<size_t>(l) * m;
      if (!d.product) {
        // d w_l / d mu = 1 for the set attaining the minimum (times the scale, w_l / mu); 0 where that
        // minimum is 0 (as FuzzySystem).
        if (work.w[l] > 0.0) sensitivity[work.argmin[l]] += work.scaled ? spread * work.w[l] : spread;
      } else if (work.scaled) {
        // d w_l / d p = w_l (d mu / d p) / mu.
        const double factor = spread * work.w[l];
        for (int j = 0; j < m; ++j) sensitivity[f[j]] += factor;
      } else {
        // d w_l / d mu_j = the product of the other inputs' memberships: also where mu_j = 0 (the
        // right-limit derivative at a rising foot).
        double prefix = 1.0;
        for (int j = 0; j < m; ++j) {
          others[j] = prefix;
          prefix *= work.mu[f[j]];
        }
        double suffix = 1.0;
        for (int j = m - 1; j >= 0; --j) {
          others[j] *= suffix;
          suffix *= work.mu[f[j]];
        }
        for (int j = 0; j < m; ++j) sensitivity[f[j]] += spread * others[j];
      }
    }
  }
  for (size_t b = 0; b < blocks.size(); ++b) {
    Eigen::VectorXd& g = *gradients[b];
    g.setZero(ParameterBlockSize(blocks[b]));
    if (blocks[b] == ParameterBlock::kConsequents) {
      const int stride = d.consequents_per_rule;
      for (int l = 0; l < R; ++l) {
        const double phi = fallback >= 0 ? (l == fallback ? 1.0 : 0.0) : work.w[l] / sum;
        g[static_cast<Eigen::Index>(l) * stride] = phi;
        for (int j = 0; j + 1 < stride; ++j) g[static_cast<Eigen::Index>(l) * stride + 1 + j] = phi * xc[j];
      }
      continue;
    }
    if (fallback >= 0) continue;  // premise gradients are 0 at the fallback rule (policy 3)
    // dY / dp = G_k d mu_k / d p for a parameter p of set k.
    if (blocks[b] == ParameterBlock::kShapes) {
      for (int k = 0; k < d.num_sets; ++k) {
        const int offset = d.shape_offset[k];
        for (int i = 0; i < ShapeCount(d, k); ++i)
          g[offset + i] = sensitivity[k] * work.shape_ratio[offset + i];
      }
    } else {
      const int column = blocks[b] == ParameterBlock::kCenters ? 0 : 1;
      for (int k = 0; k < d.num_sets; ++k) g[k] = sensitivity[k] * work.ratio[2 * k + column];
    }
  }
  return y_out;
}

}  // namespace nf
