// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/nlopt_learner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <span>
#include <utility>

#include "nf/core/options.h"
#include "learner_util.h"
#include "nf/core/check.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/metrics.h"

namespace nf {
nlopt_algorithm ToNloptAlgorithm(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kGnCrs2Lm: return NLOPT_GN_CRS2_LM;
    case NloptAlgorithm::kGnIsres: return NLOPT_GN_ISRES;
    case NloptAlgorithm::kLdLbfgs: return NLOPT_LD_LBFGS;
    case NloptAlgorithm::kLdMma: return NLOPT_LD_MMA;
    case NloptAlgorithm::kLdSlsqp: return NLOPT_LD_SLSQP;
    case NloptAlgorithm::kLnBobyqa: return NLOPT_LN_BOBYQA;
    case NloptAlgorithm::kLnCobyla: return NLOPT_LN_COBYLA;
    case NloptAlgorithm::kLnNelderMead: return NLOPT_LN_NELDERMEAD;
    case NloptAlgorithm::kLnSbplx: return NLOPT_LN_SBPLX;
  }
  NF_DEMAND(false);
  return NLOPT_LN_BOBYQA;
}

LearnerSpecs NloptLearner::specs() const {
  LearnerSpecs s;
  s.tunes_conclusions = true;
  s.tunes_widths = options_.tune_widths;
  s.tunes_centers = options_.tune_centers;
  s.gaussian_sets_only = true;
  s.iteration_unit = "evaluations";
  return s;
}

namespace {
double Spacing(const Partition& p) { return (p.hi - p.lo) / std::max(1, p.size() - 1); }
}  // namespace

void NloptLearner::Bounds(const FuzzySystem& model, std::vector<double>* lower,
                          std::vector<double>* upper) const {
  lower->clear();
  upper->clear();
  for (const auto& p : model.inputs()) {
    if (options_.tune_centers) {
      lower->insert(lower->end(), p.size(), 0.0);
      upper->insert(upper->end(), p.size(), 1.0);
    }
    if (options_.tune_widths) {
      lower->insert(lower->end(), p.size(), options_.min_width_fraction * Spacing(p));
      upper->insert(upper->end(), p.size(), options_.max_width_fraction * Spacing(p));
    }
  }
}

std::vector<double> NloptLearner::Encode(const FuzzySystem& model) const {
  std::vector<double> theta;
  for (const auto& p : model.inputs()) {
    if (options_.tune_centers) {
      double previous = p.lo;
      for (const auto& s : p.sets) {
        const double c = std::clamp(s.center, previous, p.hi);
        theta.push_back(p.hi > previous ? std::clamp((c - previous) / (p.hi - previous), 0.0, 1.0) : 0.0);
        previous = c;
      }
    }
    if (options_.tune_widths) {
      for (const auto& s : p.sets) {
        theta.push_back(std::clamp(
            s.width, options_.min_width_fraction * Spacing(p), options_.max_width_fraction * Spacing(p)));
      }
    }
  }
  return theta;
}

void NloptLearner::Decode(const std::vector<double>& theta, FuzzySystem* model) const {
  size_t index = 0;
  for (int j = 0; j < model->num_inputs(); ++j) {
    Partition p = model->input(j);
    if (options_.tune_centers) {
      double previous = p.lo;
      for (auto& s : p.sets) {
        s.center = previous + (p.hi - previous) * theta[index++];  // stick breaking: ordered, inside
        previous = s.center;
      }
    }
    if (options_.tune_widths) {
      for (auto& s : p.sets) s.width = theta[index++];
    }
    model->SetPartition(j, std::move(p));
  }
}

double NloptLearner::Objective(const std::vector<double>& theta, const Dataset& data,
                               const Eigen::VectorXd& omega_ref, double lambda, FuzzySystem* model,
                               std::vector<double>* gradient) const {
  for (double t : theta) {
    if (!std::isfinite(t)) return std::numeric_limits<double>::infinity();
  }
  try {
    Decode(theta, model);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::infinity();
  }
  Eigen::VectorXd omega;
  if (!SolveConclusionsNormalEquations(*model, data, Eigen::VectorXd(), lambda, omega_ref, &omega)) {
    return std::numeric_limits<double>::infinity();
  }
  model->EditConclusions([&](Eigen::Ref<Eigen::VectorXd> w) { w = omega; });
  const int n = data.num_samples();
  const double reg = 0.5 * lambda * (omega - omega_ref).squaredNorm();
  if (gradient == nullptr) return HalfMeanSquaredError(*model, data) + reg;
  // Envelope theorem: omega is optimal, so dJ/dtheta = mean_k r_k dY_k/dtheta (partials at fixed omega).
  std::vector<Eigen::VectorXd> g_centers, g_widths;
  for (const auto& p : model->inputs()) {
    g_centers.push_back(Eigen::VectorXd::Zero(p.size()));
    g_widths.push_back(Eigen::VectorXd::Zero(p.size()));
  }
  ModelGradient mg;
  double sse = 0.0;
  for (int k = 0; k < n; ++k) {
    const double r = model->EvaluateWithGradient(
                         std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), &mg) -
                     data.outputs[k];
    sse += r * r;
    for (int j = 0; j < model->num_inputs(); ++j) {
      g_centers[j] += (r / n) * mg.d_centers[j];
      g_widths[j] += (r / n) * mg.d_widths[j];
    }
  }
  gradient->assign(theta.size(), 0.0);
  size_t index = 0;
  for (int j = 0; j < model->num_inputs(); ++j) {
    const Partition& p = model->input(j);
    const int m = p.size();
    if (options_.tune_centers) {
      // c_i = c_{i-1} (1 - t_i) + hi t_i with c_0 = lo: reverse accumulation of dJ/dt.
      double accumulated = 0.0;
      for (int i = m - 1; i >= 0; --i) {
        accumulated += g_centers[j][i];
        const double previous = i == 0 ? p.lo : p.sets[i - 1].center;
        (*gradient)[index + i] = accumulated * (p.hi - previous);
        accumulated *= 1.0 - theta[index + i];
      }
      index += m;
    }
    if (options_.tune_widths) {
      for (int i = 0; i < m; ++i) (*gradient)[index++] = g_widths[j][i];
    }
  }
  return 0.5 * sse / n + reg;
}

void NloptLearner::FitImpl(const Dataset& data, FuzzySystem* model, const FitContext& context,
                           LearnerSummary* summary) {
  const Eigen::VectorXd omega_ref = model->conclusions();
  const double lambda = options_.regularization * MeanBasisEnergy(*model, data);
  const auto algorithm = static_cast<nlopt::algorithm>(ToNloptAlgorithm(options_.algorithm));
  std::vector<double> theta = Encode(*model), lower, upper;
  Bounds(*model, &lower, &upper);
  summary->num_parameters_tuned = static_cast<int>(theta.size()) + model->num_rules();
  nlopt::opt opt(algorithm, static_cast<unsigned>(theta.size()));
  nlopt::srand(options_.seed);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_maxeval(options_.max_evaluations);
  opt.set_maxtime(options_.max_seconds);
  if (options_.relative_tolerance > 0.0) opt.set_xtol_rel(options_.relative_tolerance);
  struct State {
    const NloptLearner* self;
    const Dataset* data;
    const Eigen::VectorXd* omega_ref;
    double lambda;
    FuzzySystem work;
    const FitContext* context;
    LearnerSummary* summary;
    nlopt::opt* opt;
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> best_theta;
    bool stopped = false;
  } state{this,
          &data,
          &omega_ref,
          lambda,
          *model,
          &context,
          summary,
          &opt,
          std::numeric_limits<double>::infinity(),
          {},
          false};
  auto function = [](unsigned n, const double* x, double* grad, void* user) -> double {
    auto* s = static_cast<State*>(user);
    std::vector<double> theta(x, x + n), g;
    const double f = s->self->Objective(
        theta, *s->data, *s->omega_ref, s->lambda, &s->work, grad != nullptr ? &g : nullptr);
    if (grad != nullptr) {
      for (unsigned i = 0; i < n; ++i) grad[i] = i < g.size() ? g[i] : 0.0;
    }
    s->summary->cost_history.push_back(f);
    ++s->summary->iterations;
    if (f < s->best) {
      s->best = f;
      s->best_theta = theta;
    }
    if (s->context->Notify(IterationInfo{s->summary->iterations, f, 0.0, &s->work})) {
      s->stopped = true;
      s->opt->force_stop();
    }
    return std::isfinite(f) ? f : std::numeric_limits<double>::max();
  };
  opt.set_min_objective(function, &state);
  double f = 0.0;
  summary->termination_type = TerminationType::kNoConvergence;
  try {
    const nlopt::result result = opt.optimize(theta, f);
    switch (result) {
      case nlopt::MAXEVAL_REACHED:
        summary->message = "evaluation budget reached";
        break;
      case nlopt::MAXTIME_REACHED:
        summary->message = "time budget reached";
        break;
      default:
        summary->termination_type = TerminationType::kConvergence;
        summary->message = "nlopt result " + std::to_string(static_cast<int>(result));
    }
  } catch (const nlopt::forced_stop&) {
    summary->message = "stopped by a callback";
  } catch (const nlopt::roundoff_limited&) {
    summary->message = "roundoff limited: best point kept";
  } catch (const std::exception& e) {
    summary->message = std::string("nlopt: ") + e.what() + "; best point kept";
  }
  if (state.stopped) summary->termination_type = TerminationType::kUserSuccess;
  if (state.best_theta.empty() || !std::isfinite(state.best)) {
    summary->termination_type = TerminationType::kFailure;
    summary->message += "; no finite evaluation";
    return;
  }
  FuzzySystem result = *model;
  Objective(state.best_theta, data, omega_ref, lambda, &result, nullptr);
  *model = std::move(result);
}

}  // namespace nf
