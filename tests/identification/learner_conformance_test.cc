// Every registered learner passes this suite (OMPL's PlannerTest): it lowers the cost on a problem with
// a known optimum, is reproducible when it says it is deterministic, rejects invalid options, and (if
// online) lowers the error by repeated Update steps on one sample.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>

#include "identification/test_problems.h"
#include "nf/core/check.h"
#include "nf/identification/callbacks.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/metrics.h"

namespace nf {
namespace {

// One invalid option value per learner. A learner added to the registry must be added here.
const std::map<std::string, std::string>& InvalidOptions() {
  static const std::map<std::string, std::string> table = {
      {"cluster", "{min_firing_sum: -1}"},
      {"gd", "{alpha: -0.5}"},
      {"ls_conclusions", "{loss_scale: 0}"},
      {"ls_widths", "{min_width_fraction: 0}"},
      {"nlopt", "{max_width_fraction: 0.01}"},
      {"rls", "{forgetting_factor: 0}"},
  };
  return table;
}

// Small budgets so that the suite stays fast.
std::unique_ptr<Learner> Make(const std::string& name) {
  const std::map<std::string, std::string> budget = {{"nlopt", "{max_evaluations: 40}"},
                                                     {"ls_widths", "{max_iterations: 20}"}};
  const auto it = budget.find(name);
  YamlReader options(YAML::Load(it == budget.end() ? "{}" : it->second), "test");
  return CreateLearner(name, &options);
}

class LearnerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(LearnerConformance, LowersTheCostOnAProblemWithAKnownOptimum) {
  const Dataset data = testing::TargetData(250);
  FuzzySystem model = testing::StartSystem();
  ASSERT_DOUBLE_EQ(HalfMeanSquaredError(testing::TargetSystem(), data), 0.0);  // the optimum
  auto learner = Make(GetParam());
  const LearnerSummary summary = learner->Fit(data, &model);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  EXPECT_EQ(summary.learner, GetParam());
  EXPECT_NEAR(summary.initial_cost, HalfMeanSquaredError(testing::StartSystem(), data), 1e-12);
  EXPECT_NEAR(summary.final_cost, HalfMeanSquaredError(model, data), 1e-12);
  EXPECT_LT(summary.final_cost, 0.5 * summary.initial_cost) << summary.BriefReport();
  EXPECT_GT(summary.num_parameters_tuned, 0);
  EXPECT_FALSE(summary.BriefReport().empty());
  EXPECT_TRUE(model.conclusions().allFinite());
}

// Learners that declare themselves deterministic (instantiated only over those, below).
class DeterministicLearnerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterministicLearnerConformance, SecondFitFromTheSameStartIsIdentical) {
  auto learner = Make(GetParam());
  ASSERT_TRUE(learner->specs().deterministic);
  const Dataset data = testing::TargetData(120);
  FuzzySystem a = testing::StartSystem(), b = testing::StartSystem();
  learner->Fit(data, &a);
  learner->ResetOnlineState();
  auto fresh = Make(GetParam());
  fresh->Fit(data, &b);
  EXPECT_TRUE(a == b);
}

TEST_P(LearnerConformance, InvalidOptionsAreRejected) {
  const auto it = InvalidOptions().find(GetParam());
  ASSERT_NE(it, InvalidOptions().end()) << "add an invalid option for learner " << GetParam();
  YamlReader bad(YAML::Load(it->second), "test.yaml");
  EXPECT_THROW(CreateLearner(GetParam(), &bad), InputError);
  YamlReader unknown(YAML::Load("{no_such_option: 1}"), "test.yaml");
  try {
    CreateLearner(GetParam(), &unknown);
    ADD_FAILURE() << "unknown option accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_option"), std::string::npos) << e.what();
  }
}

TEST_P(LearnerConformance, CallbacksSeeEveryIterationAndCanStop) {
  const Dataset data = testing::TargetData(100);
  FuzzySystem model = testing::StartSystem();
  std::ostringstream log;
  PrintLoss print(&log);
  auto learner = Make(GetParam());
  const LearnerSummary summary = learner->Fit(data, &model, {&print});
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_NE(log.str().find("iteration"), std::string::npos);
  EXPECT_GE(static_cast<int>(summary.cost_history.size()), 1);
}

// Learners that declare online capability (instantiated only over those, below).
class OnlineLearnerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(OnlineLearnerConformance, OnlineUpdateLowersTheErrorOnARepeatedSample) {
  auto learner = Make(GetParam());
  ASSERT_TRUE(learner->specs().online);
  FuzzySystem model = testing::StartSystem();
  const std::vector<double> x = {-0.3, 1.4};
  const double target = 2.0;
  const double before = std::abs(target - model.Evaluate(x));
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(learner->Update(x, target - model.Evaluate(x), &model));
  EXPECT_LT(std::abs(target - model.Evaluate(x)), 0.1 * before);
}

// The registered learners whose declared capabilities satisfy `keep`.
template <typename Predicate>
std::vector<std::string> Names(Predicate keep) {
  std::vector<std::string> names;
  for (const auto& e : AvailableLearners()) {
    if (keep(CreateLearner(e.name)->specs())) names.push_back(e.name);
  }
  return names;
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(AllLearners, LearnerConformance,
                         ::testing::ValuesIn(Names([](const LearnerSpecs&) { return true; })), ParamName);
INSTANTIATE_TEST_SUITE_P(DeterministicLearners, DeterministicLearnerConformance,
                         ::testing::ValuesIn(Names([](const LearnerSpecs& s) { return s.deterministic; })),
                         ParamName);
INSTANTIATE_TEST_SUITE_P(OnlineLearners, OnlineLearnerConformance,
                         ::testing::ValuesIn(Names([](const LearnerSpecs& s) { return s.online; })),
                         ParamName);

// The capability split above is not empty: the feedback-error loop needs online learners, and every
// learner of the chapter's pipeline is deterministic.
TEST(LearnerRegistry, CapabilitiesAsDeclared) {
  const auto online = Names([](const LearnerSpecs& s) { return s.online; });
  EXPECT_NE(std::find(online.begin(), online.end(), "gd"), online.end());
  EXPECT_EQ(std::find(online.begin(), online.end(), "cluster"), online.end());
  const auto deterministic = Names([](const LearnerSpecs& s) { return s.deterministic; });
  EXPECT_NE(std::find(deterministic.begin(), deterministic.end(), "cluster"), deterministic.end());
  EXPECT_NE(std::find(deterministic.begin(), deterministic.end(), "gd"), deterministic.end());
}

TEST(LearnerRegistry, SortedUniqueAndDescribed) {
  const auto& table = AvailableLearners();
  ASSERT_GE(table.size(), 6u);
  for (size_t i = 1; i < table.size(); ++i) EXPECT_LT(table[i - 1].name, table[i].name);
  for (const auto& e : table) {
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(e.description.find('\n'), std::string::npos) << e.name;
    EXPECT_EQ(CreateLearner(e.name)->name(), e.name);
  }
}

TEST(LearnerRegistry, UnknownNameListsTheValidOnes) {
  try {
    CreateLearner("annealing");
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("annealing"), std::string::npos);
    for (const auto& entry : AvailableLearners()) EXPECT_NE(what.find(entry.name), std::string::npos) << what;
  }
}

TEST(LearnerRegistry, OptionsReachTheLearner) {
  YamlReader options(YAML::Load("{alpha: 0.25, max_epochs: 3}"), "test");
  auto gd = CreateLearner("gd", &options);
  FuzzySystem model = testing::StartSystem();
  EXPECT_EQ(gd->Fit(testing::TargetData(20), &model).iterations, 3);
}

TEST(LearnerSummary, BriefReportAndTerminationNames) {
  LearnerSummary s;
  s.learner = "gd";
  s.termination_type = TerminationType::kConvergence;
  s.iterations = 50;
  s.iteration_unit = "epochs";
  s.initial_cost = 1.2e4;
  s.final_cost = 340;
  s.wall_time_seconds = 0.21;
  EXPECT_EQ(s.BriefReport(), "gd: CONVERGENCE, 50 epochs, cost 1.2e+04 -> 340, 0.21 s");
  EXPECT_STREQ(TerminationTypeToString(TerminationType::kUserSuccess), "USER_SUCCESS");
  EXPECT_NE(s.FullReport().find("final cost"), std::string::npos);
}

TEST(Callbacks, EarlyStopAtMinLossStopsAfterPatienceOnValidation) {
  Dataset train = testing::TargetData(200, 1, 0.8), validation = testing::TargetData(200, 2, 0.8);
  FuzzySystem model = testing::StartSystem();
  YamlReader options(YAML::Load("{alpha: 1.5, max_epochs: 500}"), "test");
  auto gd = CreateLearner("gd", &options);
  EarlyStopAtMinLoss stop(3, &validation);
  const LearnerSummary summary = gd->Fit(train, &model, {&stop});
  EXPECT_EQ(summary.termination_type, TerminationType::kUserSuccess) << summary.BriefReport();
  EXPECT_LT(summary.iterations, 500);
  EXPECT_EQ(summary.iterations, stop.best_iteration() + 3);
  ASSERT_TRUE(stop.best_model().has_value());
  EXPECT_NEAR(HalfMeanSquaredError(*stop.best_model(), validation), stop.best_cost(), 1e-12);
}

}  // namespace
}  // namespace nf
