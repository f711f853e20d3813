// `arx`: the linear ARX baseline on the same lagged regressors as the fuzzy models. Create() builds a
// LinearModel (nf/core/linear_model.h), Y(x) = b + a . x, with theta = (b, a) the least-squares solution
// of the ridge-regularised normal equations
//   (R' R / N + ridge I) theta = R' y / N,   R the rows r(x_k) = (1, x_k),
// solved by SolveConclusionsNormalEquations (least_squares_learners.h), the one home of the normal
// equations. ridge = 0 (the default) is ordinary least squares: with lagged outputs and inputs as
// regressors, the equation-error (ARX) estimate. Fit() on a LinearModel re-estimates it the same way;
// other models are refused. Deterministic; one solve; `order` is ignored (the model is linear).
#ifndef NF_IDENTIFICATION_ARX_LEARNER_H_
#define NF_IDENTIFICATION_ARX_LEARNER_H_

#include <memory>
#include <string>
#include <utility>

#include "nf/core/option_archive.h"
#include "nf/identification/learner.h"

namespace nf {

class ArxLearner : public Learner {
 public:
  struct Options {
    double ridge = 0.0;

    template <class Archive>
    void Serialize(Archive* a) {
      a->Visit(Field("ridge", &ridge)
                   .Unit("1")
                   .AtLeast(0)
                   .Doc("ridge weight added to the diagonal of R'R / N (0: ordinary least squares)"));
    }
    bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
  };
  ArxLearner() = default;
  explicit ArxLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "arx"; }
  LearnerSpecs specs() const override;
  // Fit() (re-estimating a linear model) and Create(): the normal equations of the m + 1 coefficients
  // and vectors per sample.
  MemoryEstimate EstimateMemory(const Dataset& data, const TunableModel& model) const override;
  MemoryEstimate EstimateCreateMemory(const Dataset& data, int order) const override;

 protected:
  bool OptionsAreValid(std::string* error) const override { return options_.IsValid(error); }
  void FitImpl(const Dataset& data, TunableModel* model, const FitContext& context,
               LearnerSummary* summary) override;
  std::unique_ptr<TunableModel> CreateImpl(const Dataset& data, int order, const FitContext& context,
                                           LearnerSummary* summary) override;

 private:
  Options options_;
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_ARX_LEARNER_H_
