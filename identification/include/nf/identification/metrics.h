// Goodness of fit and coverage diagnostics of an identified model.
#ifndef NF_IDENTIFICATION_METRICS_H_
#define NF_IDENTIFICATION_METRICS_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "nf/core/fuzzy_system.h"
#include "nf/identification/dataset.h"

namespace nf {

struct FitMetrics {
  int samples = 0;
  double rmse = 0.0;            // sqrt(mean (y - Y)^2), output units
  double nrmse_percent = 0.0;   // 100 * rmse / (max y - min y) over the measured data; 0 if the range is 0
  double max_abs_error = 0.0;   // max |y - Y|, output units
  double r2 = 0.0;              // 1 - SSE / SST (1 is perfect; 0 if SST = 0 and SSE = 0, else -inf-ish)
  nlohmann::json ToJson() const;
};

// Requires measured.size() == predicted.size() >= 1.
FitMetrics ComputeMetrics(const Eigen::VectorXd& measured, const Eigen::VectorXd& predicted);
// Evaluates `model` on `data` (ParallelOutputBatch on `threads` threads, <= 0: every core; the same
// values for every thread count) and compares with data.outputs.
FitMetrics EvaluateModel(const TunableModel& model, const Dataset& data, Eigen::VectorXd* predictions = nullptr,
                         int threads = 1);
// 0.5 * mean (Y(x_k) - y_k)^2: the cost every learner reports (the model evaluated as EvaluateModel).
double HalfMeanSquaredError(const TunableModel& model, const Dataset& data, int threads = 1);

// The RMS error measured - predicted over the samples where `inside` is true and over the others, and
// their ratio (section 6: errors by operating region, e.g. inside the dead zone or where the rules had
// few examples). Sizes must agree. RMS values are NaN for an empty set, the ratio NaN then or for an
// outside RMS of 0.
struct SplitErrors {
  double inside_rms = 0.0, outside_rms = 0.0, inside_over_outside = 0.0;
  int inside_samples = 0, outside_samples = 0;
};
SplitErrors SplitRmsErrors(const Eigen::VectorXd& measured, const Eigen::VectorXd& predicted,
                           const std::vector<bool>& inside);

// How well the data cover the rules (the chapter, section 6: rules "where a small number or even no
// examples were acquired" keep poor conclusions).
struct CoverageDiagnostics {
  // A rule has "almost no data" if its total firing strength sum_k d_l(k) is below this: less than
  // one sample sitting exactly on the rule's centre (d_l = 1).
  static constexpr double kSparseThreshold = 1.0;
  Eigen::VectorXd firing_sums;  // sum_k d_l(k) per rule (un-normalised firing strengths, eq. 27)
  int num_sparse_rules = 0;     // rules with firing_sums < kSparseThreshold
  int num_empty_rules = 0;      // rules with firing_sums < 1e-12
  int samples = 0;
  // {"samples", "num_rules", "sparse_threshold", "num_sparse_rules", "num_empty_rules",
  //  "rule_firing_sums": [...]} for the model file's "diagnostics".
  nlohmann::json ToJson() const;
};
// Of a model of any kind (nf/core/io/model_kinds.h); empty firing_sums for a kind without rules.
CoverageDiagnostics ComputeCoverage(const TunableModel& model, const Dataset& data);

}  // namespace nf

#endif  // NF_IDENTIFICATION_METRICS_H_
