// `gd`: the chapter's tuner, eq. (35): gradient descent on the conclusions of E = 0.5 (Y(x) - y)^2,
//   omega_l <- omega_l - alpha (Y(x(k)) - y(k)) d_l(k) / sum_l d_l(k).
// Per-sample mode (the chapter's): one update per sample, `max_epochs` passes over the data (K), in
// data order or shuffled each epoch by a std::mt19937_64 seeded with `seed`. Batch mode: one update per
// epoch with the mean gradient, omega_l <- omega_l - alpha mean_k (Y - y) phi_l(k).
// Online (Update, used inside the feedback-error-learning loop, eq. 37): one eq. (35) step with the
// given error e = desired - predicted:  omega_l <- omega_l + alpha e d_l / sum d.
// Stops early (kConvergence) when an epoch lowers the cost by less than `tolerance` (relative).
#ifndef NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_
#define NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_

#include <cstdint>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "nf/identification/learner.h"

namespace nf {

class GradientDescentLearner : public Learner {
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
  GradientDescentLearner() = default;
  explicit GradientDescentLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "gd"; }
  LearnerSpecs specs() const override;
  LearnerSummary Fit(const Dataset& data, FuzzySystem* model,
                     const std::vector<LearnerCallback*>& callbacks = {}) override;
  bool Update(std::span<const double> x, double error, FuzzySystem* model) override;
  const Options& options() const { return options_; }

 private:
  Options options_;
  Eigen::VectorXd phi_;  // scratch for Update
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_
