// Test-only experiment kinds, injected through RunOptions::extra_kinds so that the runner, reproduce
// and compare are tested without the plant or the learners.
//   test_trace: writes trace.csv (the closed-loop columns) from a seeded random walk; keys
//               duration [s] (> 0), noise [m] (>= 0), fail (bool: throw after writing).
//   test_nest:  runs the config named by `from` nested into subfolder `data/` and copies its metric.
#ifndef NF_TESTS_EXPERIMENTS_TEST_KINDS_H_
#define NF_TESTS_EXPERIMENTS_TEST_KINDS_H_

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nf/core/csv_table.h"
#include "nf/core/atomic_file.h"
#include "nf/experiments/experiment_kind.h"
#include "nf/experiments/run.h"

namespace nf::testing {

inline void RunTestTrace(YamlReader* config, RunContext* context) {
  double duration = 1.0, noise = 0.01;
  bool fail = false;
  config->Read("duration", &duration);
  config->Read("noise", &noise);
  config->Read("fail", &fail);
  if (duration <= 0) config->Fail("duration", "expected > 0");
  if (noise < 0) config->Fail("noise", "expected >= 0");
  YamlReader extra = config->Child("extra");
  double scale = 1.0;
  extra.Read("scale", &scale);
  extra.Finish();
  std::mt19937_64 rng(context->seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = static_cast<int>(duration / 0.01) + 1;
  Eigen::MatrixXd values(n, 9);
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i;
    const double y_ref = 0.1 + 0.05 * std::sin(t);
    const double y = y_ref + noise * gauss(rng);
    values.row(i) << t, y_ref, y, 0.01 * std::cos(t), 1000 * scale * std::sin(t), 990 * scale * std::sin(t),
        700.0 * (y_ref - y), 0.0, 20.0;
    sum_sq += (y_ref - y) * (y_ref - y);
  }
  CsvTable({"t", "y_ref", "y", "v", "omega_ref", "omega", "omega_p", "omega_comp", "p_load"}, values)
      .Write(context->Output("trace.csv"));
  context->metrics["rms_error_m"] = std::sqrt(sum_sq / n);
  context->metrics["samples"] = n;
  context->metrics["nested"] = {{"scale", scale}, {"flag", true}};
  context->timing["fake_s"] = 0.5;
  if (fail) throw std::runtime_error("test_trace: failing on purpose");
}

inline void RunTestNest(YamlReader* config, RunContext* context) {
  std::string from;
  config->Require("from", &from);
  const auto folder = RunNestedExperiment(from, "data", context->seed, context);
  const std::string metrics = ReadFile((folder / "metrics.json").string());
  context->metrics["nested_metrics_bytes"] = static_cast<int>(metrics.size());
  context->metrics["nested_has_trace"] = std::filesystem::exists(folder / "trace.csv");
}

inline std::vector<ExperimentKind> TestKinds() {
  return {{"test_nest", "nested run (tests)", RunTestNest}, {"test_trace", "random trace (tests)", RunTestTrace}};
}

}  // namespace nf::testing

#endif  // NF_TESTS_EXPERIMENTS_TEST_KINDS_H_
