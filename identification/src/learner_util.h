// Internal helpers shared by the learners (not installed): a stopwatch, the Kronecker product of the
// factors of a factored regressor (TunableModel::RegressorFactors) and the bridge from Ceres' iterations
// to a learner's callbacks.
#ifndef NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_
#define NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_

#include <ceres/iteration_callback.h>

#include <Eigen/Core>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nf/identification/learner.h"

namespace nf::internal {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// out = m_from (x) ... (x) m_last (Kronecker product, last fastest) of the vectors m + offsets[j] of
// sizes[j] values, j = from .. sizes.size() - 1 (from < sizes.size()). Returns the size of out.
int KroneckerProduct(const double* m, const std::vector<int>& sizes, const std::vector<int>& offsets,
                     size_t from, double* out);

// What one copy of `model` takes [bytes] (Clone(): the conclusions, their padded copy, the premises).
double ModelBytes(const TunableModel& model);
// The same from the sizes of a model not yet built: its rules and its premise parameters (centres and
// widths).
double ModelBytes(double rules, double premises);

// What a Ceres solve with DENSE_NORMAL_CHOLESKY takes [bytes] for `residuals` residuals in blocks of
// `chunk`, over `parameters` parameters: the dense Jacobian (residuals x parameters), the normal matrix
// and its factor (2 parameters^2) and the per-block Jacobian scratch (chunk x parameters, twice).
double CeresDenseNormalBytes(double residuals, double parameters, double chunk);

// "N x P doubles" style sizes: a count as a double, so that products of sizes do not overflow.
inline double Doubles(double count) { return 8.0 * count; }

// Passes Ceres' iterations (after the initial one) to a learner's callbacks: appends cost x `scale` to
// *history, asks `current_model` (if given) for the model the callbacks see at this iteration, and ends
// the solve (*stopped = true) when a callback asks to stop.
class CeresIterationBridge : public ceres::IterationCallback {
 public:
  CeresIterationBridge(const Learner::FitContext* context, double scale, std::vector<double>* history,
                       bool* stopped, std::function<const TunableModel*()> current_model = nullptr)
      : context_(context),
        scale_(scale),
        history_(history),
        stopped_(stopped),
        current_model_(std::move(current_model)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override;

 private:
  const Learner::FitContext* context_;
  double scale_;
  std::vector<double>* history_;
  bool* stopped_;
  std::function<const TunableModel*()> current_model_;
};

}  // namespace nf::internal

#endif  // NF_IDENTIFICATION_SRC_LEARNER_UTIL_H_
