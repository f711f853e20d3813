// `fcm`: structure identification by fuzzy c-means (Bezdek; fcm.h) in the joint input-output space of
// the training data, as MATLAB's genfis3: every cluster is a rule with one Gaussian set per input
// (centre: the cluster centre's input coordinates; sigma: the square root of the cluster's fuzzy
// covariance along that input), a scatter RuleBaseModel (nf/core/rule_base_model.h) on the data's
// universes, and the consequents (order 0 or 1) by least squares (SolveConclusionsNormalEquations, with
// a small relative Tikhonov weight towards 0). Create() builds the model; Fit() on a given model is
// refused. Deterministic for a seed (the seed draws the initial memberships).
#ifndef NF_IDENTIFICATION_FCM_LEARNER_H_
#define NF_IDENTIFICATION_FCM_LEARNER_H_

#include <memory>
#include <string>
#include <utility>

#include "nf/core/option_archive.h"
#include "nf/identification/fcm.h"
#include "nf/identification/learner.h"

namespace nf {

class FcmLearner : public Learner {
 public:
  struct Options : FuzzyCMeansOptions {
    double regularization = 1e-9;

    template <class Archive>
    void Serialize(Archive* a) {
      FuzzyCMeansOptions::Serialize(a);
      a->Visit(Field("regularization", &regularization)
                   .Unit("1")
                   .AtLeast(0)
                   .Doc("relative Tikhonov weight of the consequents' least squares, towards 0 (as "
                        "ls_conclusions)"));
    }
    bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
  };
  FcmLearner() = default;
  explicit FcmLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "fcm"; }
  LearnerSpecs specs() const override;
  // Create(): the joint data and its normalised copy, the membership, distance and powered-membership
  // matrices (clusters x samples) and the consequents' normal equations of the rule base (one rule per
  // cluster).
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

#endif  // NF_IDENTIFICATION_FCM_LEARNER_H_
