// `subclust`: structure identification by subtractive clustering (Chiu 1994; subclust.h) in the joint
// input-output space of the training data, as MATLAB's genfis2: every cluster centre is a rule with one
// Gaussian set per input (centre: the centre's input coordinates; sigma: r_a (max - min) / sqrt(8) of
// that input), a scatter RuleBaseModel (nf/core/rule_base_model.h) on the data's universes, and the
// consequents (order 0: constants; order 1: linear in the inputs, genfis2's) by least squares
// (SolveConclusionsNormalEquations, with a small relative Tikhonov weight towards 0 so that rules that
// nearly coincide do not make the solve singular). `radii` has one value per input and then one for the
// output. Create() builds the model; Fit() on a given model is refused. Deterministic; one pass.
#ifndef NF_IDENTIFICATION_SUBCLUST_LEARNER_H_
#define NF_IDENTIFICATION_SUBCLUST_LEARNER_H_

#include <memory>
#include <string>
#include <utility>

#include "nf/core/option_archive.h"
#include "nf/identification/learner.h"
#include "nf/identification/subclust.h"

namespace nf {

class SubclustLearner : public Learner {
 public:
  struct Options : SubtractiveClusteringOptions {
    double regularization = 1e-9;

    template <class Archive>
    void Serialize(Archive* a) {
      SubtractiveClusteringOptions::Serialize(a);
      a->Visit(Field("regularization", &regularization)
                   .Unit("1")
                   .AtLeast(0)
                   .Doc("relative Tikhonov weight of the consequents' least squares, towards 0 (as "
                        "ls_conclusions)"));
    }
    bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
  };
  SubclustLearner() = default;
  explicit SubclustLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "subclust"; }
  LearnerSpecs specs() const override;
  // Create(): the joint data and its three scaled copies, the potentials and a row of differences
  // (subtractive clustering needs O(samples) memory per dimension); the consequents' normal equations
  // are checked once the clustering has found the rules (their number depends on the data).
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

#endif  // NF_IDENTIFICATION_SUBCLUST_LEARNER_H_
