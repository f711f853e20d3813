#include "learner_util.h"

#include <algorithm>

namespace nf::internal {

// Built from the last factor backwards so that every write is a forward, vectorisable loop:
// out <- m_j[a] * out for each entry a of factor j (blocks a >= 1 first, then block 0 in place).
int KroneckerProduct(const double* m, const std::vector<int>& sizes, const std::vector<int>& offsets,
                     size_t from, double* out) {
  const size_t last = sizes.size() - 1;
  int size = sizes[last];
  std::copy(m + offsets[last], m + offsets[last] + size, out);
  for (size_t j = last; j-- > from;) {
    const double* mj = m + offsets[j];
    for (int a = sizes[j] - 1; a >= 1; --a) {
      const double pa = mj[a];
      double* dst = out + a * size;
      for (int b = 0; b < size; ++b) dst[b] = pa * out[b];
    }
    const double p0 = mj[0];
    for (int b = 0; b < size; ++b) out[b] *= p0;
    size *= sizes[j];
  }
  return size;
}

double ModelBytes(const TunableModel& model) {
  return ModelBytes(model.num_rules(),
                    static_cast<double>(model.ParameterBlockSize(ParameterBlock::kCenters)) +
                        model.ParameterBlockSize(ParameterBlock::kWidths));
}

double ModelBytes(double rules, double premises) { return Doubles(2.0 * rules + 8.0 * premises) + 4096.0; }

double CeresDenseNormalBytes(double residuals, double parameters, double chunk) {
  return Doubles(residuals * parameters + 2.0 * parameters * parameters +
                 2.0 * std::min(chunk, residuals) * parameters);
}

ceres::CallbackReturnType CeresIterationBridge::operator()(const ceres::IterationSummary& s) {
  if (s.iteration == 0) return ceres::SOLVER_CONTINUE;
  history_->push_back(s.cost * scale_);
  const TunableModel* model = current_model_ ? current_model_() : nullptr;
  if (context_->Notify(IterationInfo{s.iteration, s.cost * scale_, 0.0, model})) {
    *stopped_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  return ceres::SOLVER_CONTINUE;
}

}  // namespace nf::internal
