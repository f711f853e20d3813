// A zero-order Takagi-Sugeno fuzzy system on a grid of partitions (section 2 of the chapter).
//
// Rule l combines one set of each input: IF x_1 is A_1^(l) and ... and x_m is A_m^(l) THEN y = omega_l.
// Every combination of sets is a rule, so there are prod_j n_j rules. Rules are numbered row-major with
// the LAST input varying fastest: for inputs with n = (7, 11, 7) sets, rule l = (i1 * 11 + i2) * 7 + i3.
// The conclusion vector is indexed the same way.
//
// Inference, eq. (5):   Y(x) = sum_l d_l(x) omega_l / sum_l d_l(x),
// with the firing strength (eq. 27)   d_l(x) = T_j mu_{A_j^(l)}(x_j)   for the chosen t-norm T.
//
// Out-of-universe and underflow policy (never NaN or Inf for finite input):
//  1. Every input is clamped to its partition's universe [lo, hi] before fuzzification. Each clamped
//     coordinate is counted in EvaluationStats::clamped_inputs.
//  2. Product t-norm: Y is invariant to scaling the memberships of any one input by a positive factor,
//     so memberships of an input are computed relative to that input's largest one (in the log domain
//     for Gaussians) whenever the plain values underflow, and those of every input where the product of
//     their sums (sum_l d_l) would be subnormal. The result is exact, and counted in
//     EvaluationStats::rescaled_inputs.
//  3. Minimum / bounded-difference t-norms (and triangular sets, whose memberships are exactly 0 outside
//     their support): if every firing strength is 0, Y is the conclusion of the rule whose product of
//     memberships is largest (compared in the log domain), counted in EvaluationStats::empty_firing.
//
// With the product t-norm evaluation is separable: memberships are computed once per input (a
// vectorised exp2 per 8 sets), the numerator is a tensor contraction of the conclusion array with the
// per-input membership vectors, and sum_l d_l = prod_j sum_i mu_ji. EvaluateBatch evaluates one point
// per vector lane with Evaluate's operations in Evaluate's order, so it gives the same results, bit for
// bit, on every target. The kernels are in core/src/kernels/; core/README.md describes them.
//
// Thread safety: const member functions may be called concurrently.
#ifndef NF_CORE_FUZZY_SYSTEM_H_
#define NF_CORE_FUZZY_SYSTEM_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nf/core/partition.h"
#include "nf/core/t_norm.h"
#include "nf/core/tunable_model.h"

namespace nf {

struct SparseBasisRow;    // basis_truncation.h
struct FactoredBasisRow;  // basis_truncation.h

namespace internal {
struct FuzzySystemState;  // fuzzy_system_state.h (the model's derived data)
}  // namespace internal

// Counters of the special cases of the out-of-universe policy. Add-only; pass one to collect them.
struct EvaluationStats {
  std::int64_t evaluations = 0;
  std::int64_t clamped_inputs = 0;   // input coordinates outside [lo, hi]
  std::int64_t rescaled_inputs = 0;  // inputs whose memberships all underflowed (rescaled exactly)
  std::int64_t empty_firing = 0;     // points where every firing strength was 0 (fallback rule used)
  void Merge(const EvaluationStats& other);
  // Counts one evaluation with its clamped and rescaled inputs and whether its firing was empty.
  void Count(std::int64_t clamped, std::int64_t rescaled, bool empty) {
    ++evaluations;
    clamped_inputs += clamped;
    rescaled_inputs += rescaled;
    empty_firing += empty;
  }
};

// dY/d(parameter) at one input point.
struct ModelGradient {
  Eigen::VectorXd d_conclusions;  // dY/d omega_l = d_l / sum d (eq. 33 over eq. 32); size num_rules()
  // Per input j, per set i: dY/d center, dY/d width, dY/d width_right (triangular), dY/d height.
  std::vector<Eigen::VectorXd> d_centers;
  std::vector<Eigen::VectorXd> d_widths;
  std::vector<Eigen::VectorXd> d_widths_right;
  std::vector<Eigen::VectorXd> d_heights;
};

// The zero-order grid model as a TunableModel (tunable_model.h): consequents are the conclusions omega
// (regressor phi), premises the centres and widths of every set, input by input and set by set.
class FuzzySystem final : public TunableModel {
 public:
  // The most rules (the product of the set counts) and inputs a model may have.
  static constexpr long long kMaxRules = 1LL << 26;
  static constexpr int kMaxInputs = 64;

  FuzzySystem();
  ~FuzzySystem();
  // Brings both copies of the conclusions (see EditConclusions) up to date first, so that a copy may be
  // taken while const calls run on other threads.
  FuzzySystem(const FuzzySystem& other);
  // A moved-from model is empty (no inputs) but usable.
  FuzzySystem(FuzzySystem&& other) noexcept;
  // A copy, then a move: `this` is unchanged if the copy throws.
  FuzzySystem& operator=(const FuzzySystem& other);
  FuzzySystem& operator=(FuzzySystem&& other) noexcept;
  // All conclusions start at 0. Throws InputError if a partition is invalid, names repeat, there are
  // no inputs, there are more than 64 inputs, or the number of rules exceeds 2^26.
  FuzzySystem(std::vector<Partition> inputs, std::string output_name, TNorm t_norm = TNorm::kProduct);

  int num_inputs() const override { return static_cast<int>(inputs_.size()); }
  int num_rules() const override { return static_cast<int>(conclusions_.size()); }
  const std::vector<Partition>& inputs() const { return inputs_; }
  const Partition& input(int j) const { return inputs_[j]; }
  const std::string& output_name() const { return output_name_; }
  void set_output_name(std::string name) { output_name_ = std::move(name); }
  TNorm t_norm() const { return t_norm_; }
  void set_t_norm(TNorm t_norm) { t_norm_ = t_norm; }
  // Input names in order.
  std::vector<std::string> input_names() const override;

  // Replaces input j's partition (same number of sets). Throws InputError if it is invalid.
  void SetPartition(int j, Partition partition);

  // omega, eq. (5); size num_rules(), indexed as documented above. Where the padded copy described at
  // EditConclusions exists, OnlineGradientStep's rank-1 update and OnlineGradientEpoch's register path
  // change only it, and the next call of conclusions() copies it back (safe among const calls on several
  // threads). So a reference obtained earlier shows such changes once conclusions() has been called
  // again, and reading it after them races with const calls on other threads (which may copy back).
  const Eigen::VectorXd& conclusions() const;
  // Throws InputError if the size is wrong or a value is not finite.
  void set_conclusions(const Eigen::VectorXd& conclusions);
  // Changes the conclusions in place: calls edit(w), w an Eigen::Ref<Eigen::VectorXd> to them (fixed
  // size; values are not checked). On AVX-512 targets the three-input models of ProductNumerator's
  // register kernels also keep the conclusions in rows padded to whole, aligned vectors; once edit has
  // returned (or thrown) they are marked behind and brought up to date by the next evaluation. So w must
  // not be used after edit returns. Returns what edit returns, by value.
  template <typename Edit>
  auto EditConclusions(Edit&& edit) {
    conclusions();  // up to date
    struct MarkOnExit {
      FuzzySystem* model;
      ~MarkOnExit() { model->MarkPaddedBehind(); }
    } mark{this};
    Eigen::Ref<Eigen::VectorXd> w(conclusions_);
    return edit(w);
  }

  // The set index of input j used by rule l, and the inverse mapping.
  int RuleSetIndex(int rule, int j) const;
  int RuleIndex(std::span<const int> set_indices) const;

  // Y(x), eq. (5). x has num_inputs() values in input order. Requires x.size() == num_inputs().
  double Evaluate(std::span<const double> x, EvaluationStats* stats = nullptr) const;
  // Many points at once: one row of `x` per point (num_inputs() columns); writes y (size x.rows()).
  void EvaluateBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                     EvaluationStats* stats = nullptr) const;

  // Firing strengths d_l(x), eq. (27), after clamping; size num_rules(). Without the rescaling of the
  // policy above (so they may all be 0 far from every centre). Returns sum_l d_l.
  double FiringStrengths(std::span<const double> x, Eigen::VectorXd* d) const;
  // sums[l] += d_l(x) and, if weighted_sums is not null, weighted_sums[l] += weight * d_l(x) (arrays of
  // num_rules()), d_l the values of FiringStrengths, visiting only the sub-grid of the sets whose
  // membership is not 0 (rules outside it have d_l = 0): the sums of eqs. (11)-(13) at a cost that
  // grows with the sets that fire, not with the rules.
  void AccumulateFiringStrengths(std::span<const double> x, double weight, double* weighted_sums,
                                 double* sums) const;
  // Normalised basis functions phi_l = d_l / sum d (the policy applies: they always sum to 1).
  // Returns Y(x) = phi . omega.
  double NormalizedBasis(std::span<const double> x, Eigen::VectorXd* phi,
                         EvaluationStats* stats = nullptr) const;

  // The truncated normalised basis of nf/core/basis_truncation.h at threshold tau (0 <= tau < 1): the
  // kept rules and phi~ into *row (and its eps); returns Y~(x) = phi~ . omega. Inputs are clamped and
  // memberships rescaled as in NormalizedBasis; where every firing strength is 0 (minimum / bounded
  // difference, triangles) the row is the fallback rule with phi~ = 1 and eps = 0.
  double TruncatedBasis(std::span<const double> x, double tau, SparseBasisRow* row,
                        EvaluationStats* stats = nullptr) const;
  // The same row in factored form (product t-norm only): per input the kept sets and their normalised
  // memberships, whose Kronecker product is TruncatedBasis' phi~ (the same products in the same order,
  // so the same bits), or the fallback rule.
  void TruncatedFactors(std::span<const double> x, double tau, FactoredBasisRow* row,
                        EvaluationStats* stats = nullptr) const;
  // The number of rules TruncatedBasis(x, tau) keeps, without forming the row where the t-norm is the
  // product (the product of the inputs' kept sets).
  int TruncatedRowSize(std::span<const double> x, double tau) const;
  // OnlineGradientEpoch on the truncated basis: for every row of x in turn (eq. 35)
  //   omega_l <- omega_l + alpha (target - Y~(x)) phi~_l(x)   for the kept rules l only,
  // so a step costs the kept rules, not all of them. tau = 0 is OnlineGradientEpoch (bit for bit).
  // Returns the sum of squared a-priori errors (target - Y~(x))^2. A step whose alpha (target - Y~) is
  // not finite leaves the conclusions unchanged.
  double TruncatedGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha, double tau,
                                EvaluationStats* stats = nullptr);

  // Y(x) and its derivatives with respect to every parameter. For the product t-norm derivatives are
  // exact; for min and bounded difference they are the (almost everywhere valid) subgradients.
  double EvaluateWithGradient(std::span<const double> x, ModelGradient* gradient,
                              EvaluationStats* stats = nullptr) const;

  // One online gradient step on the conclusions, eq. (35), for E = 0.5 (target - Y(x))^2:
  //   omega_l <- omega_l + alpha (target - Y(x)) phi_l(x),   phi_l = d_l / sum d  (= dY/d omega_l).
  // Returns Y(x) before the step. With the product t-norm phi is the Kronecker product of the per-input
  // normalised memberships mu_j / sum_i mu_ji (each at most 1, so nothing overflows however small sum d
  // is), and the update is one rank-1 pass (no dense phi is formed). Leaves the conclusions unchanged
  // (and returns Y) if alpha (target - Y) is not finite.
  double OnlineGradientStep(std::span<const double> x, double target, double alpha,
                            EvaluationStats* stats = nullptr);

  // OnlineGradientStep for every row of x in turn (targets[k] the target of row k): the same conclusions,
  // bit for bit, as calling it row by row. Where the register kernel applies (AVX-512, three inputs,
  // every set Gaussian, product t-norm) the steps run on the padded copy of EditConclusions.
  // Returns the sum of squared errors (target - Y(x))^2 before each step. Requires targets.size() ==
  // x.rows() and x.cols() == num_inputs().
  double OnlineGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha,
                             EvaluationStats* stats = nullptr);

  // The reference implementation: loops over rules one by one with no separability tricks. For tests.
  double EvaluateNaive(std::span<const double> x) const;

  // TunableModel. Output is Evaluate, OutputBatch EvaluateBatch, Regressor NormalizedBasis;
  // RegressorFactors (product t-norm) the normalised memberships of each input (their Kronecker product
  // is phi), not factored at points where an input's memberships are all 0. BlockGradient of the
  // consequents is NormalizedBasis, of the premises EvaluateWithGradient's d_centers or d_widths, input
  // after input; BlockGradients of several blocks takes all of them from one EvaluateWithGradient.
  // ConsequentGradientStep / Epoch are OnlineGradientStep / Epoch (eq. 35). SetParameterBlock of the
  // consequents is set_conclusions, of the premises SetPartition of every input. PremiseScales gives
  // each set its input's universe and (hi - lo) / max(1, n_j - 1).
  double Output(std::span<const double> x) const override { return Evaluate(x); }
  void OutputBatch(const Eigen::Ref<const RowMatrixXd>& x, Eigen::Ref<Eigen::VectorXd> y) const override {
    EvaluateBatch(x, y);
  }
  double Regressor(std::span<const double> x, Eigen::VectorXd* r) const override {
    return NormalizedBasis(x, r);
  }
  bool RegressorFactors(const Eigen::Ref<const RowMatrixXd>& x, FactoredRegressors* out) const override;
  double BlockGradient(std::span<const double> x, ParameterBlock block,
                       Eigen::VectorXd* gradient) const override;
  double BlockGradients(std::span<const double> x, std::span<const ParameterBlock> blocks,
                        std::span<Eigen::VectorXd* const> gradients) const override;
  // For the product t-norm with every set Gaussian: with C_j[i] the conclusions contracted with the
  // normalised memberships of every input but j, at set i of input j (so that Y = sum_i m_ji C_j[i]),
  //   dY/dc_ji = m_ji (C_j[i] - Y) u / w^2,   dY/dw_ji = m_ji (C_j[i] - Y) u^2 / w^3   (eqs. 32-34),
  // u = x_j - c_ji (x_j clamped to the universe), w = w_ji; BlockGradients' values up to rounding.
  // False for the other t-norms and shapes.
  bool PremiseGradientsFromFactors(const Eigen::Ref<const RowMatrixXd>& x, const FactoredRegressors& factors,
                                   std::span<const ParameterBlock> blocks, Eigen::Ref<Eigen::VectorXd> y,
                                   Eigen::Ref<RowMatrixXd> gradients) const override;
  double ConsequentGradientStep(std::span<const double> x, double target, double alpha) override {
    return OnlineGradientStep(x, target, alpha);
  }
  double ConsequentGradientEpoch(const Eigen::Ref<const RowMatrixXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& targets, double alpha) override {
    return OnlineGradientEpoch(x, targets, alpha);
  }
  int ParameterBlockSize(ParameterBlock block) const override;
  Eigen::VectorXd GetParameterBlock(ParameterBlock block) const override;
  const Eigen::VectorXd& Consequents() const override { return conclusions(); }
  std::vector<PremiseScale> PremiseScales() const override;
  void SetParameterBlock(ParameterBlock block, const Eigen::Ref<const Eigen::VectorXd>& values) override;
  std::unique_ptr<TunableModel> Clone() const override { return std::make_unique<FuzzySystem>(*this); }
  int FirstNonGaussianInput() const override;
  // OnlineGradientControlStep::Step (nf/core/online_gradient.h) with `cache` as its state.
  OnlineStepResult ConsequentControlStep(double alpha, const OnlineStep& step,
                                         OnlineGradientControlStep* cache) override;

  // Exact equality of every parameter (bit for bit; width_right of Gaussian sets, which is unused, is
  // ignored), of names and of the t-norm.
  bool operator==(const FuzzySystem& other) const;

 private:
  void RebuildCache();
  // conclusions_ from the padded copy where they are behind (thread-safe; conclusions()).
  void RefreshConclusions() const;
  // The padded copy (fuzzy_system_state.h), brought up to date from conclusions_ where it is behind
  // (thread-safe).
  double* PaddedConclusions() const;
  void RefreshPaddedConclusions() const;
  // After a change of conclusions_: the padded rows (if any) are behind.
  void MarkPaddedBehind();

  std::vector<Partition> inputs_;
  std::string output_name_ = "y";
  TNorm t_norm_ = TNorm::kProduct;
  // Read through conclusions(): behind the padded copy where the state says so.
  mutable Eigen::VectorXd conclusions_;
  // Everything derived from the partitions for evaluation, and the padded copy of the conclusions
  // (fuzzy_system_state.h); never null but in a moved-from model.
  std::unique_ptr<internal::FuzzySystemState> state_;

  // Memberships of input j at the clamped value x into mu[0, n_j). If `scalable` (product t-norm) they
  // may be multiplied by a common positive factor so that the largest is about its height; returns true
  // if the plain values would have underflowed (largest < 1e-300), or if `force_rescale` made it rescale
  // values that would not have (used where the product of the inputs' sums would be subnormal).
  bool InputMemberships(int j, double x, bool scalable, double* mu, bool force_rescale = false) const;
  // Product t-norm, every set Gaussian: the memberships of every input at the clamped point xc into mu
  // (rescaled per input where they underflow, counted in *rescaled); returns prod_j sum_i mu_ji.
  double GaussianProductMemberships(const double* xc, double* mu, std::int64_t* rescaled) const;
  // Product t-norm, where the product of the inputs' membership sums would be subnormal: every input's
  // memberships rescaled (InputMemberships with force_rescale; exact for the product t-norm), counted
  // in *rescaled; returns the new product of the sums.
  double RescaleEveryInput(const double* xc, double* mu, std::int64_t* rescaled) const;
  // Product t-norm: sum_l d_l omega_l from the memberships, by contraction (`work`: contraction_size_).
  double ProductNumerator(const double* mu, double* work) const;
  // Y at one point; `mu` has set_offsets_.back() doubles, `work` contraction_size_ doubles. Leaves the
  // (possibly rescaled) memberships in mu.
  double EvaluateKernel(const double* x, double* mu, double* work, EvaluationStats* stats) const;
  // EvaluateKernel without the register kernel (where it has already declined the point).
  double EvaluateGeneral(const double* x, double* mu, double* work, EvaluationStats* stats) const;
  // TruncatedBasis without bringing the conclusions up to date (they are not read).
  void TruncatedRow(std::span<const double> x, double tau, SparseBasisRow* row, EvaluationStats* stats) const;
  // The kept sets of every input (the rule of nf/core/basis_truncation.h) into row->counts, sets and
  // values, normalised over each input's kept sets for the product t-norm (and row->dropped_fraction),
  // the plain nonzero memberships for the others; row->fallback_rule set where some input keeps none.
  // The clamped point into xc (num_inputs() doubles); clamped and rescaled inputs counted.
  void KeptSets(std::span<const double> x, double tau, FactoredBasisRow* row, double* xc, std::int64_t* clamped,
                std::int64_t* rescaled) const;
  // The rule used when every firing strength is 0: per input the set with the largest membership
  // (log domain; for triangles outside their support the nearest one, in half-widths).
  int FallbackRule(const double* x_clamped) const;
};

}  // namespace nf

#endif  // NF_CORE_FUZZY_SYSTEM_H_
