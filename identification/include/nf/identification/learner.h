// The one interface behind which every learner sits (OMPL's Planner + PlannerSpecs, Ceres' Summary).
//
// A learner tunes some parameters of a FuzzySystem: batch learners by Fit() on a Dataset, starting from
// the model they are given (so learners chain: `cluster` then `gd`); online learners also by Update(),
// one sample at a time (the feedback-error-learning controller drives them inside the loop).
// Outcomes are values: Fit() returns a LearnerSummary, never throws for non-convergence.
#ifndef NF_IDENTIFICATION_LEARNER_H_
#define NF_IDENTIFICATION_LEARNER_H_

#include <span>
#include <string>
#include <vector>

#include "nf/core/fuzzy_system.h"
#include "nf/identification/dataset.h"

namespace nf {

// What a learner can do. Tests and harnesses read these instead of matching names.
struct LearnerSpecs {
  bool online = false;             // implements Update()
  bool tunes_conclusions = false;  // omega_l
  bool tunes_widths = false;       // membership widths
  bool tunes_centers = false;      // membership centres
  bool deterministic = true;       // same data, start and seed -> identical result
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
  int iterations = 0;              // epochs, solver iterations or evaluations (the learner says which)
  double initial_cost = 0.0;       // 0.5 * mean squared error on the training data before / after
  double final_cost = 0.0;
  std::vector<double> cost_history;  // one entry per iteration
  double wall_time_seconds = 0.0;
  int num_parameters_tuned = 0;
  // What `iterations` counts, plural ("epochs", "evaluations", "solver iterations"). Added by the
  // identification engineer for BriefReport().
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
  const FuzzySystem* model = nullptr;  // the current model (may be null for learners that cannot show it)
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

  // Fits `model` to `data` starting from its current parameters. data.input_names must equal
  // model->input_names() and data.output_name the model's output. On kFailure the model is unchanged.
  virtual LearnerSummary Fit(const Dataset& data, FuzzySystem* model,
                             const std::vector<LearnerCallback*>& callbacks = {}) = 0;

  // Online learners only (specs().online): one adaptation step at input x with the error signal
  // `error` = desired - predicted (for supervised learning, y - Y(x); inside the feedback-error loop,
  // the proportional command omega_p, eq. 37). Returns false (and leaves the model alone) if the step
  // would make a parameter non-finite. Non-online learners abort (NF_DEMAND).
  virtual bool Update(std::span<const double> x, double error, FuzzySystem* model);
  // Forgets any online state (e.g. the RLS covariance) so that the next Update starts afresh.
  virtual void ResetOnlineState() {}
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_LEARNER_H_
