// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/gradient_descent_learner.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "learner_util.h"
#include "nf/identification/metrics.h"

namespace nf {

LearnerSpecs GradientDescentLearner::specs() const {
  LearnerSpecs s;
  s.online = true;
  s.tunes_conclusions = true;
  return s;
}

LearnerSummary GradientDescentLearner::Fit(const Dataset& data, FuzzySystem* model,
                                           const std::vector<LearnerCallback*>& callbacks) {
  internal::Stopwatch watch;
  LearnerSummary summary;
  summary.iteration_unit = "epochs";
  std::string error;
  const bool valid = options_.IsValid(&error);
  if (!internal::BeginFit(name(), valid, error, data, *model, &summary)) return summary;
  const int n = data.num_samples(), rules = model->num_rules();
  summary.num_parameters_tuned = rules;
  const internal::BasisCache basis(*model, data.inputs);  // memberships do not change: cache them once
  const Eigen::VectorXd start = model->conclusions();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(options_.seed);
  const bool batch = options_.mode == GdMode::kBatch;
  // Separable samples use the factored basis phi = m_1 (x) tail: with the conclusions as an n_1 x B
  // matrix W (B = num_rules / n_1; row i = the rules of set i of input 0),
  //   Y = sum_b tail[b] sum_i m_1[i] W(i, b)   and the update   W(i, :) += (alpha e m_1[i]) tail.
  // W is kept with its rows padded to a multiple of 8 (zeros, with zeros in the padded tail), so the
  // inner loops are whole vector lengths; the prediction accumulates 8 columns at a time in registers.
  // No dense phi is formed. Samples that are not separable use the dense phi (scattered into the
  // padded layout).
  const int n1 = basis.first_size(), block = rules / n1, padded = (block + 7) / 8 * 8;
  auto pad = [&](const Eigen::VectorXd& w) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n1) * padded);
    for (int i = 0; i < n1; ++i) out.segment(i * padded, block) = w.segment(i * block, block);
    return out;
  };
  auto unpad = [&](const Eigen::VectorXd& wp) {
    Eigen::VectorXd out(rules);
    for (int i = 0; i < n1; ++i) out.segment(i * block, block) = wp.segment(i * padded, block);
    return out;
  };
  Eigen::VectorXd omega = pad(start), gradient(omega.size());
  Eigen::VectorXd phi(rules), phi_padded = Eigen::VectorXd::Zero(omega.size());
  Eigen::VectorXd tail = Eigen::VectorXd::Zero(padded);
  const double* first = nullptr;
  auto predict = [&](int k, const Eigen::VectorXd& w, bool* factored) {
    *factored = basis.Factored(k, &first, tail.data());
    if (!*factored) {
      basis.Basis(k, phi.data());
      for (int i = 0; i < n1; ++i) phi_padded.segment(i * padded, block) = phi.segment(i * block, block);
      return phi_padded.dot(w);
    }
    using Vector8 = Eigen::Matrix<double, 8, 1>;
    Vector8 total = Vector8::Zero();
    for (int b0 = 0; b0 < padded; b0 += 8) {
      Vector8 acc = Vector8::Zero();
      for (int i = 0; i < n1; ++i) {
        acc.noalias() +=
            first[i] * Eigen::Map<const Vector8>(w.data() + static_cast<std::ptrdiff_t>(i) * padded + b0);
      }
      total.noalias() += acc.cwiseProduct(Eigen::Map<const Vector8>(tail.data() + b0));
    }
    return total.sum();
  };
  // target += scale * phi(k), with phi as left by predict().
  auto add_basis = [&](bool factored, double scale, Eigen::VectorXd* target) {
    if (!factored) {
      target->noalias() += scale * phi_padded;
      return;
    }
    using Vector8 = Eigen::Matrix<double, 8, 1>;
    for (int i = 0; i < n1; ++i) {
      const double c = scale * first[i];
      double* row = target->data() + static_cast<std::ptrdiff_t>(i) * padded;
      for (int b0 = 0; b0 < padded; b0 += 8) {
        Eigen::Map<Vector8>(row + b0).noalias() += c * Eigen::Map<const Vector8>(tail.data() + b0);
      }
    }
  };
  auto epoch_cost = [&](const Eigen::VectorXd& w) {
    double sse = 0.0;
    bool factored = false;
    for (int k = 0; k < n; ++k) {
      const double e = predict(k, w, &factored) - data.outputs[k];
      sse += e * e;
    }
    return 0.5 * sse / n;
  };
  summary.initial_cost = epoch_cost(omega);
  double previous = summary.initial_cost;
  summary.termination_type = TerminationType::kNoConvergence;
  summary.message = "epoch budget reached";
  for (int epoch = 1; epoch <= options_.max_epochs; ++epoch) {
    if (options_.mode == GdMode::kShuffled) std::shuffle(order.begin(), order.end(), rng);
    double sse = 0.0;  // per-sample mode: the a-priori errors of this epoch
    if (batch) gradient.setZero();
    for (int i = 0; i < n; ++i) {
      const int k = order[i];
      bool factored = false;
      const double e = data.outputs[k] - predict(k, omega, &factored);  // y - Y
      sse += e * e;
      if (batch) {
        add_basis(factored, e, &gradient);
      } else {
        add_basis(factored, options_.alpha * e, &omega);  // eq. (35): phi = d / sum d
      }
    }
    if (batch) omega.noalias() += (options_.alpha / n) * gradient;
    if (!omega.allFinite()) {
      summary.termination_type = TerminationType::kFailure;
      summary.message =
          "conclusions became non-finite at epoch " + std::to_string(epoch) + " (alpha too large?)";
      summary.iterations = epoch;
      summary.final_cost = summary.initial_cost;
      summary.wall_time_seconds = watch.Seconds();
      model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) { w = start; });
      return summary;  // model unchanged
    }
    // Per-sample mode reports the mean a-priori error of the epoch (no extra pass); batch the exact cost.
    const double cost = batch ? epoch_cost(omega) : 0.5 * sse / n;
    summary.cost_history.push_back(cost);
    summary.iterations = epoch;
    model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) { w = unpad(omega); });
    IterationInfo info{epoch, cost, watch.Seconds(), model};
    if (internal::NotifyCallbacks(callbacks, info)) {
      summary.termination_type = TerminationType::kUserSuccess;
      summary.message = "stopped by a callback";
      break;
    }
    if (options_.tolerance > 0.0 && epoch > 1 && previous - cost <= options_.tolerance * previous) {
      summary.termination_type = TerminationType::kConvergence;
      summary.message = "relative cost decrease below tolerance";
      break;
    }
    previous = cost;
  }
  model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) { w = unpad(omega); });
  summary.final_cost = HalfMeanSquaredError(*model, data);
  summary.wall_time_seconds = watch.Seconds();
  return summary;
}

bool GradientDescentLearner::Update(std::span<const double> x, double error, FuzzySystem* model) {
  phi_.resize(model->num_rules());
  model->NormalizedBasis(x, &phi_);
  const double step = options_.alpha * error;
  if (!std::isfinite(step)) return false;
  const Eigen::VectorXd& omega = model->conclusions();
  for (Eigen::Index l = 0; l < phi_.size(); ++l) {
    if (!std::isfinite(omega[l] + step * phi_[l])) return false;
  }
  // eq. (35) / (37) with error = desired - predicted
  model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) { w.noalias() += step * phi_; });
  return true;
}

}  // namespace nf
