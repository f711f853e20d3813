// `gd`: the chapter's tuner, eq. (35): gradient descent on the conclusions of E = 0.5 (Y(x) - y)^2,
//   omega_l <- omega_l - alpha (Y(x(k)) - y(k)) d_l(k) / sum_l d_l(k).
// Per-sample mode (the chapter's): one update per sample, `max_epochs` passes over the data (K), in
// data order or shuffled each epoch by a std::mt19937_64 seeded with `seed`; each pass is core's
// FuzzySystem::OnlineGradientEpoch. Batch mode: one update per
// epoch with the mean gradient, omega_l <- omega_l - alpha mean_k (Y - y) phi_l(k).
// Online (OnlineLearner::Update, used inside the feedback-error-learning loop, eq. 37): one eq. (35) step
// with the given error e = desired - predicted:  omega_l <- omega_l + alpha e d_l / sum d.
// Stops early (kConvergence) when an epoch lowers the cost by less than `tolerance` (relative).
//
// The control step (UpdateThenPredict) is fused for three-input models with the product t-norm: the
// normalised basis is separable, phi_l = a_i0 b_i1 c_i2 with the per-input normalised memberships a, b,
// c (rule l = (i0 n1 + i1) n2 + i2), so the conclusions are read as n0 contiguous blocks of n1 n2 and
//     eq. (37):    omega[i0, m] += (alpha e a'_i0) B'_m      (a rank-1 update, B' = b' (x) c')
//     prediction:  Y(x_next)     = sum_i0 a_i0 sum_m B_m omega[i0, m]
// where ' marks the update point (its a', B' are kept from the previous step's prediction when it was
// that step's x_next) and B = b (x) c belongs to x_next. Each block is loaded once, updated, stored and
// contracted in the same vectorised loop; no dense basis is formed. The memberships of uniform Gaussian
// grids come from UniformGridMemberships (nf/core/uniform_gaussian_grid.h). The bound on the conclusions
// is checked without scanning them on every step: a step moves each conclusion by at most |alpha e|
// (phi_l <= 1), so a running bound on max |omega_l| grows by that much; only when it would pass
// OnlineStep::max_abs_conclusion are the candidate conclusions (computed by the very update, into a
// copy) checked one by one before they are applied. The running bound and the cached memberships
// assume that only this learner changes the model between steps (else call ResetOnlineState()).
// The model and prediction equal the generic path (Update, then FuzzySystem::Evaluate) up to rounding;
// other models, and points where an input's memberships all underflow, take the generic path.
#ifndef NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_
#define NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "nf/identification/learner.h"
#include "nf/identification/online_learner.h"

namespace nf {

class GradientDescentLearner final : public Learner, public OnlineLearner {
 public:
  struct Options {
    // alpha, the learning rate of eq. (35). Section 6 uses 0.8. > 0, dimensionless. Per-sample
    // updates are stable for alpha < 2 (each step moves Y(x) by alpha * sum phi^2 * e <= alpha * e).
    double alpha = 0.8;
    // K, the number of epochs (passes over the data). Section 6 uses 50. >= 1.
    int max_epochs = 50;
    // "sequential" (data order, the chapter's), "shuffled" (seeded permutation per epoch) or "batch".
    std::string mode = "sequential";
    // Seed of the shuffling. Any value.
    std::uint64_t seed = 1;
    // Relative decrease of the epoch cost below which the fit stops with kConvergence; 0 = never.
    // >= 0.
    double tolerance = 0.0;
    bool IsValid(std::string* error) const;
  };
  GradientDescentLearner();
  explicit GradientDescentLearner(Options options);
  ~GradientDescentLearner() override;
  std::string name() const override { return "gd"; }
  LearnerSpecs specs() const override;
  OnlineLearner* online() override { return this; }
  const Options& options() const { return options_; }

  bool Update(std::span<const double> x, double error, FuzzySystem* model) override;
  OnlineStepResult UpdateThenPredict(const OnlineStep& step, FuzzySystem* model) override;
  void ResetOnlineState() override;

 protected:
  bool OptionsAreValid(std::string* error) const override { return options_.IsValid(error); }
  void FitImpl(const Dataset& data, FuzzySystem* model, const FitContext& context,
               LearnerSummary* summary) override;

 private:
  // The fused step's cached memberships and bound (gradient_descent_fused_step.cc).
  struct OnlineState;
  Options options_;
  std::unique_ptr<OnlineState> online_;
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_
