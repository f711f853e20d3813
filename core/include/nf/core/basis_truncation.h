// Truncation of the zero-order grid model's basis: the firing strengths (eq. 27) of a Gaussian grid are
// negligible far from a point, so a row of the normalised basis phi (eq. 5) may keep only the rules
// that fire noticeably. That makes the regressor matrix Phi, the normal equations Phi' W Phi and the
// eq. (35) update sparse.
//
// The rule. Threshold tau in [0, 1), relative to the row's largest firing strength max_l d_l(x).
//  - Product t-norm (per input): input j keeps the sets whose membership is >= tau * that input's
//    largest membership M_j; a rule is kept if all its sets are. A dropped rule has one factor below
//    tau M_j, so d_l < tau prod_j M_j = tau max_l d_l: only firing strengths below tau * the row's
//    largest are dropped (some kept ones may be smaller, which only makes the row more exact).
//  - Other t-norms: the rules with d_l >= tau max_l d_l are kept (every rule with d_l = 0 is dropped).
// The kept rules are renormalised: phi~_l = d_l / sum_{kept} d, so that they sum to 1 and
// Y~(x) = sum_kept phi~_l omega_l is again a weighted mean of conclusions. tau = 0 keeps every rule
// whose firing strength is not exactly 0, so Y~ = Y up to rounding (the exact, default behaviour).
//
// The error bound. Let eps = (dropped firing mass) / (total firing mass) of a row,
// eps = sum_dropped d / sum_l d. With Y_D the weighted mean of the dropped conclusions,
//   Y = (1 - eps) Y~ + eps Y_D,   so   |Y~(x) - Y(x)| = eps |Y~ - Y_D| <= eps (max_l omega_l - min_l
//   omega_l).
// A priori, for the product t-norm input j drops at most n_j - 1 sets, each below tau M_j <= tau sum_i
// mu_ji, so it keeps a fraction > 1 - (n_j - 1) tau of its membership mass, and
//   eps <= 1 - prod_j max(0, 1 - (n_j - 1) tau) <= tau sum_j (n_j - 1)        (TruncationMassBound);
// for other t-norms every dropped d_l < tau max d <= tau sum d, so eps <= (R - 1) tau, R rules.
// A row also reports its own eps (SparseBasisRow::dropped_fraction), usually far below the a priori
// bound (Gaussian memberships fall off faster than the bound assumes).
//
// Where it is used: the learners' `basis_truncation` option (ls_conclusions: sparse normal equations,
// least_squares_learners.h; gd: FuzzySystem::TruncatedGradientEpoch). The paper configs keep it 0.
#ifndef NF_CORE_BASIS_TRUNCATION_H_
#define NF_CORE_BASIS_TRUNCATION_H_

#include <vector>

namespace nf {

class FuzzySystem;

// One row of the truncated normalised basis: the kept rules in ascending order and phi~ of each.
struct SparseBasisRow {
  std::vector<int> rules;
  std::vector<double> phi;
  // eps of the row: dropped firing mass / total firing mass (0 where nothing was dropped).
  double dropped_fraction = 0.0;
};

// One row of the truncated basis in factored form (product t-norm, FuzzySystem::TruncatedFactors):
// phi~ is the Kronecker product, input after input (the last one fastest, as the rules are numbered),
// of each input's kept memberships divided by their sum, over the sub-grid of the kept sets.
struct FactoredBasisRow {
  std::vector<int> counts;        // counts[j]: the kept sets of input j
  std::vector<int> sets;          // input 0's kept sets (ascending), then input 1's, ...
  std::vector<double> values;     // their memberships / the sum of input j's kept memberships
  double dropped_fraction = 0.0;  // eps of the row
  // >= 0 where some input has no set that fires: the row is this rule alone with phi~ = 1 (counts,
  // sets and values are then empty).
  int fallback_rule = -1;
};

// In place, last input fastest: the sub-grid of the `count` sets `sets` (ascending) of an input with
// rule stride `stride` and values `values` (one per set) appended to the `size` entries of index/value
// (rule index, value), each value combined with the set's by combine(value, set value). Returns the new
// size, size * count; index and value must hold it. The Kronecker product of a row's factors input after
// input (FactoredBasisRow; combine = multiplication).
template <typename Combine>
int ExpandSubGrid(const int* sets, const double* values, int count, int stride, int size, int* index,
                  double* value, Combine combine) {
  for (int a = size - 1; a >= 0; --a) {
    const int ia = index[a];
    const double va = value[a];
    for (int t = count - 1; t >= 0; --t) {
      index[a * count + t] = ia + sets[t] * stride;
      value[a * count + t] = combine(va, values[t]);
    }
  }
  return size * count;
}

// The a priori bound on a row's eps for threshold tau (see above): 1 - prod_j max(0, 1 - (n_j - 1) tau)
// for the product t-norm, min(1, (R - 1) tau) otherwise. 0 for tau = 0.
double TruncationMassBound(const FuzzySystem& model, double tau);

// Whether tau is a valid threshold: finite, 0 <= tau < 1.
bool IsValidTruncation(double tau);

}  // namespace nf

#endif  // NF_CORE_BASIS_TRUNCATION_H_
