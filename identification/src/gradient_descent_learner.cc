// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/gradient_descent_learner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "nf/core/basis_truncation.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/options.h"
#include "nf/core/parallel.h"
#include "learner_util.h"
#include "nf/identification/metrics.h"

namespace nf {

LearnerSpecs GradientDescentLearner::specs() const {
  LearnerSpecs s;
  s.tunes_conclusions = true;
  s.iteration_unit = "epochs";
  return s;
}

MemoryEstimate GradientDescentLearner::EstimateMemory(const Dataset& data, const TunableModel& model) const {
  const double n = data.num_samples(), rules = model.ParameterBlockSize(ParameterBlock::kConsequents);
  MemoryEstimate estimate;
  // The start, phi and the gradient; the shuffled mode's copy of the data; the batch mode's regressor
  // and partial sum per worker (at most one worker per core).
  estimate.bytes =
      internal::Doubles(4.0 * rules + 3.0 * n) + 4.0 * n + 2.0 * internal::ModelBytes(model) +
      (options_.mode == GdMode::kShuffled ? internal::Doubles(n * (data.inputs.cols() + 1)) : 0.0) +
      (options_.mode == GdMode::kBatch ? internal::Doubles(2.0 * rules * ResolveJobs(0)) : 0.0) +
      (options_.basis_truncation > 0.0 ? 12.0 * rules : 0.0);  // a truncated row (at most every rule)
  estimate.what =
      "the conclusions, regressor and gradient of " + std::to_string(model.num_rules()) + " rules";
  estimate.advice = "use fewer sets per input or fewer inputs";
  return estimate;
}

void GradientDescentLearner::FitImpl(const Dataset& data, TunableModel* fuzzy, const FitContext& context,
                                     LearnerSummary* summary) {
  TunableModel& model = *fuzzy;
  const int n = data.num_samples(), rules = model.ParameterBlockSize(ParameterBlock::kConsequents);
  summary->num_parameters_tuned = rules;
  const Eigen::VectorXd start = model.Consequents();
  const bool batch = options_.mode == GdMode::kBatch, shuffled = options_.mode == GdMode::kShuffled;
  const double tau = options_.basis_truncation;
  FuzzySystem* grid = tau > 0.0 ? &RequireGridModel(fuzzy, name()) : nullptr;
  // One pass of eq. (35) over the rows of x: exact, or on the truncated basis.
  auto epoch_pass = [&](const RowMatrixXd& x, const Eigen::VectorXd& y) {
    return tau > 0.0 ? grid->TruncatedGradientEpoch(x, y, options_.alpha, tau)
                     : model.ConsequentGradientEpoch(x, y, options_.alpha);  // eq. (35)
  };
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(options_.seed);
  RowMatrixXd epoch_inputs;  // shuffled mode: the samples in this epoch's order
  Eigen::VectorXd epoch_outputs, gradient(rules);
  // Batch mode: the samples in chunks of kBatchGradientChunk; per worker a regressor and a partial sum.
  const int chunks = batch ? (n + kBatchGradientChunk - 1) / kBatchGradientChunk : 0;
  const int workers = WorkerCount(chunks, context.threads());
  std::vector<Eigen::VectorXd> partial(batch ? workers : 0, Eigen::VectorXd(rules)),
      worker_phi(batch ? workers : 0, Eigen::VectorXd(rules));
  std::vector<SparseBasisRow> worker_rows(batch ? workers : 0);
  double previous = summary->initial_cost;
  summary->termination_type = TerminationType::kNoConvergence;
  summary->message = "epoch budget reached";
  for (int epoch = 1; epoch <= options_.max_epochs; ++epoch) {
    double sse = 0.0;  // per-sample mode: the a-priori errors of this epoch
    if (batch) {
      // One step with the mean gradient: omega_l <- omega_l + alpha mean_k (y - Y) phi_l(k), the sum
      // formed chunk by chunk (each from 0, in sample order) and the chunks' sums added in chunk order,
      // so that it is the same for every thread count.
      gradient.setZero();
      ParallelForInOrder(
          chunks, workers,
          [&](int c, int worker) {
            Eigen::VectorXd& sum = partial[worker];
            sum.setZero();
            const int end = std::min(n, (c + 1) * kBatchGradientChunk);
            for (int k = c * kBatchGradientChunk; k < end; ++k) {
              const std::span<const double> x(data.inputs.row(k).data(), data.inputs.cols());
              if (tau > 0.0) {
                SparseBasisRow& truncated = worker_rows[worker];
                const double e = data.outputs[k] - grid->TruncatedBasis(x, tau, &truncated);
                for (std::size_t i = 0; i < truncated.rules.size(); ++i) {
                  sum[truncated.rules[i]] += e * truncated.phi[i];
                }
              } else {
                Eigen::VectorXd& r = worker_phi[worker];
                const double e = data.outputs[k] - model.Regressor(x, &r);
                sum.noalias() += e * r;
              }
            }
          },
          [&](int, int worker) { gradient += partial[worker]; });
      gradient = model.Consequents() + (options_.alpha / n) * gradient;
      if (gradient.allFinite()) {
        model.SetParameterBlock(ParameterBlock::kConsequents, gradient);
      } else {
        sse = std::numeric_limits<double>::quiet_NaN();  // the failure below
      }
    } else if (shuffled) {
      std::shuffle(order.begin(), order.end(), rng);
      epoch_inputs.resize(n, data.inputs.cols());
      epoch_outputs.resize(n);
      for (int i = 0; i < n; ++i) {
        epoch_inputs.row(i) = data.inputs.row(order[i]);
        epoch_outputs[i] = data.outputs[order[i]];
      }
      sse = epoch_pass(epoch_inputs, epoch_outputs);
    } else {
      sse = epoch_pass(data.inputs, data.outputs);
    }
    if (!std::isfinite(sse) || !model.Consequents().allFinite()) {
      summary->termination_type = TerminationType::kFailure;
      summary->message =
          "conclusions became non-finite at epoch " + std::to_string(epoch) + " (alpha too large?)";
      summary->iterations = epoch;
      model.SetParameterBlock(ParameterBlock::kConsequents, start);
      return;  // model unchanged
    }
    // Per-sample mode reports the mean a-priori error of the epoch (no extra pass); batch the exact cost.
    const double cost = batch ? HalfMeanSquaredError(model, data, context.threads()) : 0.5 * sse / n;
    summary->cost_history.push_back(cost);
    summary->iterations = epoch;
    if (context.Notify(IterationInfo{epoch, cost, 0.0, &model})) {
      summary->termination_type = TerminationType::kUserSuccess;
      summary->message = "stopped by a callback";
      break;
    }
    if (options_.tolerance > 0.0 && epoch > 1 && previous - cost <= options_.tolerance * previous) {
      summary->termination_type = TerminationType::kConvergence;
      summary->message = "relative cost decrease below tolerance";
      break;
    }
    previous = cost;
  }
}

bool GradientDescentLearner::Update(std::span<const double> x, double error, TunableModel* model) {
  return OnlineGradientUpdate(options_.alpha, x, error, model);  // eq. (35)
}

OnlineStepResult GradientDescentLearner::UpdateThenPredict(const OnlineStep& step, TunableModel* model) {
  return model->ConsequentControlStep(options_.alpha, step, &control_step_);  // eq. (37)
}

}  // namespace nf
