// The one interface behind which every learner sits (OMPL's Planner + PlannerSpecs, Ceres' Summary).
//
// A learner tunes some parameters of a FuzzySystem by Fit() on a Dataset, starting from the model it is
// given (so learners chain: `cluster` then `gd`). Online learners also implement OnlineLearner
// (online_learner.h), one sample at a time (the feedback-error-learning controller drives them inside
// the loop); online() returns that interface.
// Outcomes are values: Fit() returns a LearnerSummary, never throws for non-convergence.
//
// Fit() is the same for every learner: it validates the options and the data, computes the cost before
// and after, times the fit and passes the callbacks on, and calls the learner's FitImpl() in between.
// A new learner is one header and one source file (its Options, name(), specs(), OptionsAreValid() and
// FitImpl(); for an online learner also OnlineLearner's Update() and online() returning this) plus one
// row of the registry's table (learner_registry.cc).
//
// Fit() and FitImpl() take the model through its interface, TunableModel (nf/core/tunable_model.h:
// parameter blocks, Regressor / RegressorFactors, BlockGradients, PremiseScales, ConsequentGradientStep /
// Epoch, ConsequentControlStep, Clone), so that other model types (first-order consequents, scatter rule
// bases) need no change in the learners; callers pass a FuzzySystem*, which converts. Initialisers that
// build the grid's structure (cluster, wang_mendel) reach the grid through RequireGridModel() below,
// the one place that asks for the concrete type, and say so in their headers.
//
// Memory before allocation: every learner states what its fit will allocate (EstimateMemory(): the size
// and what to change if it is too much), and Fit() checks it against the memory budget
// (nf/core/memory_budget.h: what the system has available and the `--max-memory` limit) before FitImpl()
// allocates anything, so a fit too large stops at once with an InputError naming the size. A new learner
// overrides EstimateMemory() when it allocates more than the default's allowance (copies of the model
// and a few vectors per sample): matrices of the parameters' or the rules' size, Jacobians, covariances.
//
// Learners that build the model's structure from the data themselves (subtractive clustering, fuzzy
// c-means, the linear ARX model) say so by LearnerSpecs::creates_model and implement CreateImpl();
// Create() is then what Fit() is for the others, returning a new model. Such a learner starts a chain
// (the pipeline calls Create() for it and passes the model on: `subclust` then `lm`).
#ifndef NF_IDENTIFICATION_LEARNER_H_
#define NF_IDENTIFICATION_LEARNER_H_

#include <memory>
#include <string>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/identification/dataset.h"

namespace nf {

class OnlineLearner;

// What a fit will allocate at its peak besides the data and the model it is given (Learner::EstimateMemory).
struct MemoryEstimate {
  double bytes = 0.0;
  std::string what;    // the largest item, "the normal equations of 78125 conclusions"
  std::string advice;  // what to change: "use fewer sets per input, or a learner that ..."
};

// What a learner can do. Tests and harnesses read these instead of matching names.
struct LearnerSpecs {
  bool tunes_conclusions = false;   // omega_l
  bool tunes_widths = false;        // membership widths
  bool tunes_centers = false;       // membership centres
  bool deterministic = true;        // same data, start and seed -> identical result
  bool gaussian_sets_only = false;  // Fit() refuses models with other than Gaussian sets
  // What LearnerSummary::iterations counts, plural ("epochs", "passes", "solver iterations").
  const char* iteration_unit = "iterations";
  // Create() builds a new model from the data (structure and parameters); Fit() on a given model is
  // refused (kFailure, saying so) unless the learner documents otherwise.
  bool creates_model = false;
};

enum class TerminationType {
  kConvergence,    // a convergence criterion was met
  kNoConvergence,  // the budget (epochs, evaluations, seconds) ran out; the model is the best found
  kUserSuccess,    // a callback stopped it (e.g. early stopping); the model is valid
  kUserFailure,    // a callback aborted it
  kFailure,        // numerical failure or invalid options; `message` says why; the model is unchanged
};
const char* TerminationTypeToString(TerminationType type);

struct LearnerSummary {
  std::string learner;  // registry name
  TerminationType termination_type = TerminationType::kFailure;
  std::string message;
  int iterations = 0;         // epochs, solver iterations or evaluations (the learner says which)
  double initial_cost = 0.0;  // 0.5 * mean squared error on the training data before / after
  double final_cost = 0.0;
  std::vector<double> cost_history;  // one entry per iteration
  // 0.5 * MSE on the learner's own checking (validation) data per iteration, where it has such data
  // (anfis with checking data); empty otherwise.
  std::vector<double> validation_cost_history;
  double wall_time_seconds = 0.0;
  int num_parameters_tuned = 0;
  // What `iterations` counts, plural (LearnerSpecs::iteration_unit).
  std::string iteration_unit = "iterations";
  // One line: "gd: CONVERGENCE, 50 epochs, cost 1.2e+04 -> 3.4e+02, 0.21 s".
  std::string BriefReport() const;
  std::string FullReport() const;
  bool IsSolutionUsable() const {
    return termination_type != TerminationType::kFailure && termination_type != TerminationType::kUserFailure;
  }
};

// What a callback sees after each iteration (epoch / solver iteration / evaluation).
struct IterationInfo {
  int iteration = 0;
  double cost = 0.0;  // 0.5 * MSE on the training data
  double elapsed_seconds = 0.0;
  const TunableModel* model = nullptr;  // the current model (may be null for learners that cannot show it)
};

// Shared optional callbacks (ensmallen's callbacks, Ceres' IterationCallback), written once in
// callbacks.h: PrintLoss, EarlyStopAtMinLoss, ... Return true to stop the learner.
class LearnerCallback {
 public:
  virtual ~LearnerCallback() = default;
  virtual bool OnIteration(const IterationInfo& info) = 0;
};

class Learner {
 public:
  Learner() = default;
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;
  virtual ~Learner() = default;

  virtual std::string name() const = 0;
  virtual LearnerSpecs specs() const = 0;
  // This learner's online step, or null if it has none (batch learners).
  virtual OnlineLearner* online() { return nullptr; }

  // Fits `model` to `data` starting from its current parameters. Returns kFailure with the model
  // unchanged if the options are invalid, the data do not fit the model (data.input_names must equal
  // model->input_names(); inputs and outputs of matching sizes, at least one sample, all finite) or the
  // model has sets the learner cannot tune (LearnerSpecs::gaussian_sets_only);
  // otherwise what FitImpl() reports. Throws InputError, before allocating, if EstimateMemory() exceeds the
  // memory budget (RequireMemory). `learner`, `iteration_unit`, `wall_time_seconds`, `initial_cost` and
  // `final_cost` (HalfMeanSquaredError of the model before and after; on kFailure the initial one) are
  // set here. `threads` (<= 0: every core) is how many threads the fit may use where its result does
  // not depend on it (FitContext::threads); the costs before and after are evaluated on them too.
  LearnerSummary Fit(const Dataset& data, TunableModel* model,
                     const std::vector<LearnerCallback*>& callbacks = {}, int threads = 1);
  // For learners with specs().creates_model: builds a new model from `data` into *model, its
  // consequents of `order` (0: constants, 1: linear in the inputs; a learner whose model has one form
  // ignores it). Checks the options and the data as Fit() does (sizes, at least one sample, all finite;
  // the model's inputs are data.input_names) and `order`; `initial_cost` is that of the zero model
  // (0.5 mean y^2), `final_cost` that of the model built. On kFailure (also from a learner that does not
  // create models) *model is left as it was.
  LearnerSummary Create(const Dataset& data, int order, std::unique_ptr<TunableModel>* model,
                        const std::vector<LearnerCallback*>& callbacks = {});

  // What Fit() on `data` from `model` would allocate, computed from their sizes without allocating.
  // The default: two copies of the model and four vectors per sample. Fit() throws InputError (via
  // RequireMemory) if it exceeds the memory budget, before FitImpl() runs.
  virtual MemoryEstimate EstimateMemory(const Dataset& data, const TunableModel& model) const;

  // What FitImpl() gets besides the data: the fit's clock, its callbacks and its thread count.
  class FitContext {
   public:
    virtual ~FitContext() = default;
    // Seconds since Fit() started.
    virtual double Seconds() const = 0;
    // The threads the fit may use (Fit's `threads`; <= 0: every core, nf/core/parallel.h), for work
    // split into fixed blocks whose result is the same, bit for bit, on any number of them (batch
    // evaluation, sums over samples formed block by block in block order).
    virtual int threads() const { return 1; }
    // Calls every callback with `info` (elapsed_seconds set to Seconds()); true if one asks to stop.
    virtual bool Notify(IterationInfo info) const = 0;
  };

 protected:
  // True if the learner's options are valid; else false with a message naming the field, value and
  // bound in *error.
  virtual bool OptionsAreValid(std::string* error) const = 0;
  // The fit proper, called by Fit() once the options and data are checked. `summary` arrives with
  // termination kFailure, no message and initial_cost set; FitImpl fills in the rest but the costs
  // before and after (Fit() computes final_cost). On kFailure the model must be left as it was.
  virtual void FitImpl(const Dataset& data, TunableModel* model, const FitContext& context,
                       LearnerSummary* summary) = 0;
  // The model Create() returns, called once the options, data and order are checked; `summary` arrives
  // as in FitImpl. Returns null on kFailure. The default fails: "<name> does not create models".
  virtual std::unique_ptr<TunableModel> CreateImpl(const Dataset& data, int order, const FitContext& context,
                                                   LearnerSummary* summary);
};

// The grid model behind `model`, for learners that build the grid's structure (`learner` is the
// learner's registry name). Throws InputError if model is not a FuzzySystem.
FuzzySystem& RequireGridModel(TunableModel* model, const std::string& learner);

}  // namespace nf

#endif  // NF_IDENTIFICATION_LEARNER_H_
