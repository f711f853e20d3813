// `gd`: the chapter's tuner, eq. (35): gradient descent on the conclusions of E = 0.5 (Y(x) - y)^2,
//   omega_l <- omega_l - alpha (Y(x(k)) - y(k)) d_l(k) / sum_l d_l(k).
// Per-sample mode (the chapter's): one update per sample, `max_epochs` passes over the data (K), in
// data order or shuffled each epoch by a std::mt19937_64 seeded with `seed`; each pass is core's
// FuzzySystem::OnlineGradientEpoch. Batch mode: one update per
// epoch with the mean gradient, omega_l <- omega_l - alpha mean_k (Y - y) phi_l(k).
// Threads (Fit's `threads`): the batch mode's gradient and cost run on them, over fixed chunks of
// kBatchGradientChunk samples whose sums are added in chunk order (the same conclusions, bit for bit,
// for every thread count). The per-sample modes are sequential by nature (each step starts from the
// conclusions the previous one left, and the epoch's cost is the a-priori errors of those steps); only
// the costs Fit() measures before and after run on the threads.
// Online (OnlineLearner::Update, used inside the feedback-error-learning loop, eq. 37): one eq. (35) step
// with the given error e = desired - predicted:  omega_l <- omega_l + alpha e d_l / sum d.
// Stops early (kConvergence) when an epoch lowers the cost by less than `tolerance` (relative).
// basis_truncation = tau > 0 (the zero-order grid model, FuzzySystem, only): the epochs run on the
// truncated basis of nf/core/basis_truncation.h, each step touching only the rules whose firing strength
// is not below tau times the sample's largest (FuzzySystem::TruncatedGradientEpoch; batch mode: the mean
// gradient of the truncated basis); other models are refused (InputError, RequireGridModel). 0 (the
// default, the paper configs): exact.
//
// The control step (UpdateThenPredict) is the model's TunableModel::ConsequentControlStep with this
// learner's OnlineGradientControlStep as its cache: for FuzzySystem core's fused kernel
// (nf/core/online_gradient.h), eq. (37) fused with the prediction for three-input models with the
// product t-norm, the generic path elsewhere and for other models. Its cached memberships and running
// bound assume that only this learner changes the model between steps (else call ResetOnlineState()).
#ifndef NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_
#define NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "nf/core/online_gradient.h"
#include "nf/core/option_archive.h"
#include "nf/identification/learner.h"
#include "nf/identification/online_learner.h"

namespace nf {

// Samples per chunk of the batch mode's gradient.
inline constexpr int kBatchGradientChunk = 1024;

// How gd goes through the data.
enum class GdMode { kSequential, kShuffled, kBatch };
inline constexpr EnumName<GdMode> kGdModeNames[] = {
    {GdMode::kSequential, "sequential"}, {GdMode::kShuffled, "shuffled"}, {GdMode::kBatch, "batch"}};
inline std::span<const EnumName<GdMode>> EnumNames(GdMode) { return kGdModeNames; }

class GradientDescentLearner final : public Learner, public OnlineLearner {
 public:
  struct Options {
    double alpha = 0.8;
    int max_epochs = 50;
    GdMode mode = GdMode::kSequential;
    std::uint64_t seed = 1;
    double tolerance = 0.0;
    double basis_truncation = 0.0;

    // Per-sample updates are stable for alpha < 2: each step moves Y(x) by alpha sum_l phi_l^2 e <= alpha e.
    template <class Archive>
    void Serialize(Archive* a) {
      a->Visit(Field("alpha", &alpha).Unit("1").Greater(0).Doc(
          "learning rate alpha of eq. (35); section 6 uses 0.8"));
      a->Visit(Field("max_epochs", &max_epochs).Alias("K").Unit("epochs").AtLeast(1).Doc(
          "K, passes over the data; section 6 uses 50"));
      a->Visit(Field("mode", &mode).Unit("-").Doc(
          "sequential: data order (the chapter's); shuffled: a seeded permutation per epoch; batch: mean gradient"));
      a->Visit(Field("seed", &seed).Unit("-").Doc("seed of the shuffled mode's permutations"));
      a->Visit(Field("tolerance", &tolerance).Unit("1").AtLeast(0).Doc(
          "stop (convergence) when an epoch lowers the cost by less than this, relative; 0: never"));
      a->Visit(Field("basis_truncation", &basis_truncation).Unit("1").AtLeast(0).Less(1).Doc(
          "tau: epochs on the truncated basis (nf/core/basis_truncation.h), grid models only; 0: exact"));
    }
    bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
  };
  GradientDescentLearner() = default;
  explicit GradientDescentLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "gd"; }
  LearnerSpecs specs() const override;
  MemoryEstimate EstimateMemory(const Dataset& data, const TunableModel& model) const override;
  OnlineLearner* online() override { return this; }
  const Options& options() const { return options_; }

  bool Update(std::span<const double> x, double error, TunableModel* model) override;
  OnlineStepResult UpdateThenPredict(const OnlineStep& step, TunableModel* model) override;
  void ResetOnlineState() override { control_step_.Reset(); }

 protected:
  bool OptionsAreValid(std::string* error) const override { return options_.IsValid(error); }
  void FitImpl(const Dataset& data, TunableModel* model, const FitContext& context,
               LearnerSummary* summary) override;

 private:
  Options options_;
  OnlineGradientControlStep control_step_;
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_GRADIENT_DESCENT_LEARNER_H_
