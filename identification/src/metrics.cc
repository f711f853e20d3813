// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "nf/core/check.h"
#include "nf/core/io/model_kinds.h"

namespace nf {

nlohmann::json FitMetrics::ToJson() const {
  return {{"samples", samples}, {"rmse", rmse}, {"nrmse_percent", nrmse_percent}, {"max_abs_error", max_abs_error},
          {"r2", r2}};
}

FitMetrics ComputeMetrics(const Eigen::VectorXd& measured, const Eigen::VectorXd& predicted) {
  NF_DEMAND(measured.size() == predicted.size() && measured.size() >= 1);
  FitMetrics m;
  m.samples = static_cast<int>(measured.size());
  const Eigen::VectorXd e = measured - predicted;
  const double sse = e.squaredNorm();
  m.rmse = std::sqrt(sse / m.samples);
  const double range = measured.maxCoeff() - measured.minCoeff();
  m.nrmse_percent = range > 0.0 ? 100.0 * m.rmse / range : 0.0;
  m.max_abs_error = e.cwiseAbs().maxCoeff();
  const double sst = (measured.array() - measured.mean()).square().sum();
  m.r2 = sst > 0.0 ? 1.0 - sse / sst : (sse == 0.0 ? 1.0 : 0.0);
  return m;
}

FitMetrics EvaluateModel(const TunableModel& model, const Dataset& data, Eigen::VectorXd* predictions,
                         int threads) {
  Eigen::VectorXd y(data.num_samples());
  ParallelOutputBatch(model, data.inputs, y, threads);
  FitMetrics m = ComputeMetrics(data.outputs, y);
  if (predictions != nullptr) *predictions = std::move(y);
  return m;
}

double HalfMeanSquaredError(const TunableModel& model, const Dataset& data, int threads) {
  if (data.num_samples() == 0) return 0.0;
  Eigen::VectorXd y(data.num_samples());
  ParallelOutputBatch(model, data.inputs, y, threads);
  return 0.5 * (y - data.outputs).squaredNorm() / data.num_samples();
}

SplitErrors SplitRmsErrors(const Eigen::VectorXd& measured, const Eigen::VectorXd& predicted,
                           const std::vector<bool>& inside) {
  NF_DEMAND(measured.size() == predicted.size() &&
            static_cast<std::size_t>(measured.size()) == inside.size());
  SplitErrors out;
  double sum_in = 0.0, sum_out = 0.0;
  for (Eigen::Index k = 0; k < measured.size(); ++k) {
    const double e = measured[k] - predicted[k];
    if (inside[k]) {
      sum_in += e * e;
      ++out.inside_samples;
    } else {
      sum_out += e * e;
      ++out.outside_samples;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.inside_rms = out.inside_samples > 0 ? std::sqrt(sum_in / out.inside_samples) : nan;
  out.outside_rms = out.outside_samples > 0 ? std::sqrt(sum_out / out.outside_samples) : nan;
  out.inside_over_outside = out.outside_rms > 0.0 ? out.inside_rms / out.outside_rms : nan;
  return out;
}

nlohmann::json CoverageDiagnostics::ToJson() const {
  std::vector<double> sums(firing_sums.data(), firing_sums.data() + firing_sums.size());
  return {{"samples", samples},
          {"num_rules", firing_sums.size()},
          {"sparse_threshold", kSparseThreshold},
          {"num_sparse_rules", num_sparse_rules},
          {"num_empty_rules", num_empty_rules},
          {"rule_firing_sums", sums}};
}

CoverageDiagnostics ComputeCoverage(const TunableModel& model, const Dataset& data) {
  CoverageDiagnostics c;
  c.samples = data.num_samples();
  if (const auto* grid = dynamic_cast<const FuzzySystem*>(&model)) {
    // The grid adds each sample only to the rules it fires (the same sums as the dense firing strengths).
    c.firing_sums = Eigen::VectorXd::Zero(grid->num_rules());
    for (int k = 0; k < data.num_samples(); ++k)
      grid->AccumulateFiringStrengths(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()),
                                      0.0,
                                      nullptr,
                                      c.firing_sums.data());
  } else {
    const ModelKind& kind = KindOf(model);
    c.firing_sums = Eigen::VectorXd::Zero(kind.firing_strengths != nullptr ? model.num_rules() : 0);
    if (kind.firing_strengths == nullptr) return c;
    Eigen::VectorXd d(model.num_rules());
    for (int k = 0; k < data.num_samples(); ++k) {
      kind.firing_strengths(model, std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), &d);
      c.firing_sums += d;
    }
  }
  for (Eigen::Index l = 0; l < c.firing_sums.size(); ++l) {
    if (c.firing_sums[l] < CoverageDiagnostics::kSparseThreshold) ++c.num_sparse_rules;
    if (c.firing_sums[l] < 1e-12) ++c.num_empty_rules;
  }
  return c;
}

}  // namespace nf
