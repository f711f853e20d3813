#include "nf/identification/learner_registry.h"

#include <algorithm>

#include "nf/core/check.h"
#include "nf/identification/cluster_learner.h"
#include "nf/identification/gradient_descent_learner.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/nlopt_learner.h"
#include "nf/identification/rls_learner.h"

namespace nf {
namespace {

void ReadLossOptions(YamlReader* r, RegularizedLossOptions* o) {
  r->Read("regularization", &o->regularization);
  r->Read("regularize_to", &o->regularize_to);
  r->Read("loss", &o->loss);
  r->Read("loss_scale", &o->loss_scale);
}

// Reads the options, checks for unknown keys and validity, and builds the learner.
template <typename LearnerT, typename ReadFn>
std::unique_ptr<Learner> Make(const std::string& name, YamlReader* r, ReadFn read) {
  typename LearnerT::Options options;
  if (r != nullptr) {
    read(r, &options);
    r->Finish();
  }
  std::string error;
  NF_THROW_UNLESS(options.IsValid(&error), (r != nullptr ? r->Where("") + ": " : std::string()) << "learner '" << name
                                                                                                << "': " << error);
  return std::make_unique<LearnerT>(options);
}

// Keep this list sorted alphabetically.
const std::vector<LearnerEntry>& Table() {
  static const std::vector<LearnerEntry> table = {
      {"cluster", "cluster-based initialisation of the conclusions, eqs. (8)-(13) (one pass, section 4.2)",
       [](YamlReader* r) {
         return Make<ClusterLearner>("cluster", r, [](YamlReader* y, ClusterLearner::Options* o) {
           y->Read("min_firing_sum", &o->min_firing_sum);
         });
       }},
      {"gd", "the chapter's gradient descent on the conclusions, eq. (35); online (K = 50, alpha = 0.8)",
       [](YamlReader* r) {
         return Make<GradientDescentLearner>("gd", r, [](YamlReader* y, GradientDescentLearner::Options* o) {
           y->Read("alpha", &o->alpha);
           y->Read("max_epochs", &o->max_epochs);
           y->ReadChoice("mode", {"sequential", "shuffled", "batch"}, &o->mode);
           y->Read("seed", &o->seed);
           y->Read("tolerance", &o->tolerance);
         });
       }},
      {"ls_conclusions", "regularised linear least squares on the conclusions (normal equations; robust by IRLS)",
       [](YamlReader* r) {
         return Make<LsConclusionsLearner>("ls_conclusions", r, [](YamlReader* y, LsConclusionsLearner::Options* o) {
           ReadLossOptions(y, o);
           y->Read("max_iterations", &o->max_iterations);
         });
       }},
      {"ls_widths", "Ceres nonlinear least squares on conclusions and widths (optionally centres)",
       [](YamlReader* r) {
         return Make<LsWidthsLearner>("ls_widths", r, [](YamlReader* y, LsWidthsLearner::Options* o) {
           ReadLossOptions(y, o);
           y->Read("tune_centers", &o->tune_centers);
           y->Read("max_iterations", &o->max_iterations);
           y->Read("max_seconds", &o->max_seconds);
           y->Read("min_width_fraction", &o->min_width_fraction);
           y->Read("function_tolerance", &o->function_tolerance);
         });
       }},
      {"nlopt", "NLopt partition tuning (centres, widths) with conclusions re-solved by least squares",
       [](YamlReader* r) {
         return Make<NloptLearner>("nlopt", r, [](YamlReader* y, NloptLearner::Options* o) {
           y->ReadChoice("algorithm", NloptLearner::ValidAlgorithms(), &o->algorithm);
           y->Read("max_evaluations", &o->max_evaluations);
           y->Read("max_seconds", &o->max_seconds);
           y->Read("relative_tolerance", &o->relative_tolerance);
           y->Read("regularization", &o->regularization);
           y->Read("min_width_fraction", &o->min_width_fraction);
           y->Read("max_width_fraction", &o->max_width_fraction);
           y->Read("tune_centers", &o->tune_centers);
           y->Read("tune_widths", &o->tune_widths);
           y->Read("seed", &o->seed);
         });
       }},
      {"rls", "recursive least squares on the conclusions with forgetting; online",
       [](YamlReader* r) {
         return Make<RlsLearner>("rls", r, [](YamlReader* y, RlsLearner::Options* o) {
           y->Read("forgetting_factor", &o->forgetting_factor);
           y->Read("initial_covariance", &o->initial_covariance);
           y->Read("passes", &o->passes);
           y->Read("max_mean_covariance", &o->max_mean_covariance);
         });
       }},
  };
  return table;
}

}  // namespace

const std::vector<LearnerEntry>& AvailableLearners() { return Table(); }

std::string LearnerNamesList() {
  std::string list;
  for (const auto& e : Table()) list += (list.empty() ? "" : ", ") + e.name;
  return list;
}

std::unique_ptr<Learner> CreateLearner(const std::string& name, YamlReader* options) {
  const auto& table = Table();
  const auto it = std::find_if(table.begin(), table.end(), [&](const LearnerEntry& e) { return e.name == name; });
  NF_THROW_UNLESS(it != table.end(), "unknown learner '" << name << "'; valid learners: " << LearnerNamesList());
  return it->factory(options);
}

}  // namespace nf
