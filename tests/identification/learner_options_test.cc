// Every learner's options through the archives of nf/core/option_archive.h: round trips through YAML,
// strict reading (unknown keys, out-of-range values, both a name and its alias), aliases, validation
// naming the field, and a description of every option with a doc and a unit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "nf/core/check.h"
#include "nf/core/option_archive.h"
#include "nf/identification/cluster_learner.h"
#include "nf/identification/gradient_descent_learner.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/least_squares_learners.h"
#include "nf/identification/nlopt_learner.h"
#include "nf/identification/rls_learner.h"

namespace nf {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

std::string Emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

// Moves every field to another valid value: numbers inside their range, the other end of a bool, the
// last other name of an enum.
class Perturber {
 public:
  template <typename T>
  void Visit(const OptionField<T>& field) {
    T& v = *field.value;
    if constexpr (std::is_same_v<T, bool>) {
      v = !v;
    } else if constexpr (NamedEnum<T>) {
      for (const auto& entry : EnumNames(v)) {
        if (entry.value != v) v = entry.value;
      }
    } else if constexpr (std::is_integral_v<T>) {
      v += 7;
    } else {
      v = field.upper.present ? (field.lower.present ? 0.5 * (field.lower.value + field.upper.value)
                                                     : field.upper.value - 1.0)
                              : v * 1.5 + 0.25;
    }
  }
  void Check(bool, const char*, const std::string&) {}
};

// Sets the field called `name` back to its value in `defaults`.
template <typename Options>
class Restorer {
 public:
  Restorer(std::string name, const Options& defaults) : name_(std::move(name)), defaults_(defaults) {}
  template <typename T>
  void Visit(const OptionField<T>& field) {
    if (name_ != field.name) return;
    Finder<T> finder{field.name};
    defaults_.Serialize(&finder);
    *field.value = *finder.value;
  }
  void Check(bool, const char*, const std::string&) {}

 private:
  template <typename T>
  struct Finder {
    const char* name;
    const T* value = nullptr;
    template <typename U>
    void Visit(const OptionField<U>& field) {
      if constexpr (std::is_same_v<T, U>) {
        if (std::string(name) == field.name) value = field.value;
      }
    }
    void Check(bool, const char*, const std::string&) {}
  };
  std::string name_;
  Options defaults_;
};

template <typename Options>
class OptionsRoundTrip : public ::testing::Test {};

using AllOptions =
    ::testing::Types<ClusterLearner::Options, GradientDescentLearner::Options, LsConclusionsLearner::Options,
                     LsWidthsLearner::Options, NloptLearner::Options, RlsLearner::Options>;
TYPED_TEST_SUITE(OptionsRoundTrip, AllOptions);

TYPED_TEST(OptionsRoundTrip, EveryFieldSurvivesWritingAndReading) {
  TypeParam options;
  Perturber perturber;
  options.Serialize(&perturber);
  // A field that breaks a rule over several fields goes back to its default (e.g. nlopt's tune_widths,
  // which may not be false with tune_centers false).
  std::set<std::string> restored;
  OptionError violated;
  while (!ValidateOptions(options, &violated)) {
    ASSERT_TRUE(restored.insert(violated.field).second) << violated.Message();
    Restorer<TypeParam> restorer(violated.field, TypeParam{});
    options.Serialize(&restorer);
  }
  EXPECT_LE(restored.size(), 1u);
  const YAML::Node written = WriteOptions(options);
  // Every other field moved away from its default, so that the round trip below could fail.
  const YAML::Node defaults = WriteOptions(TypeParam{});
  ASSERT_EQ(written.size(), defaults.size());
  for (auto it = written.begin(); it != written.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (restored.count(key) == 0) {
      EXPECT_NE(it->second.Scalar(), defaults[key].Scalar()) << key;
    }
  }
  YamlReader reader(YAML::Load(Emit(written)), "round_trip.yaml");
  const TypeParam read = ReadOptions<TypeParam>(&reader);
  EXPECT_EQ(Emit(WriteOptions(read)), Emit(written));
}

TYPED_TEST(OptionsRoundTrip, DefaultsAreValidAndAnEmptyMapReadsThem) {
  std::string error;
  EXPECT_TRUE(TypeParam{}.IsValid(&error)) << error;
  YamlReader reader(YAML::Load("{}"), "empty.yaml");
  EXPECT_EQ(Emit(WriteOptions(ReadOptions<TypeParam>(&reader))), Emit(WriteOptions(TypeParam{})));
}

std::string ErrorOf(const std::string& learner, const std::string& yaml) {
  YamlReader reader(YAML::Load(yaml), "o.yaml", "learners[1].options");
  try {
    CreateLearner(learner, &reader);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LearnerOptions, UnknownKeyNamesFileLineKeyAndTheValidKeys) {
  const std::string e = ErrorOf("gd", "alpha: 0.5\nbeta: 2\n");
  EXPECT_THAT(
      e,
      MatchesRegex("o\\.yaml:2:1: key 'learners\\[1\\]\\.options\\.beta': unknown key; valid keys here: "
                   ".*K, alpha, basis_truncation, max_epochs, mode, seed, tolerance.*"))
      << e;
}

TEST(LearnerOptions, OutOfRangeValueNamesFileLineKeyValueAndBound) {
  EXPECT_EQ(ErrorOf("gd", "alpha: -1\n"),
            "o.yaml:1:8: key 'learners[1].options.alpha' = '-1': expected > 0 (learner gd)");
  EXPECT_EQ(ErrorOf("rls", "{forgetting_factor: 1.5}"),
            "o.yaml:1:21: key 'learners[1].options.forgetting_factor' = '1.5': expected <= 1 (learner rls)");
  EXPECT_EQ(
      ErrorOf("nlopt", "{min_width_fraction: 0.5, max_width_fraction: 0.2}"),
      "o.yaml:1:47: key 'learners[1].options.max_width_fraction' = '0.2': expected >= min_width_fraction "
      "= 0.5 (learner nlopt)");
  // A rule over two fields, one of them left at its default: the error points at the map.
  EXPECT_THAT(ErrorOf("nlopt", "{tune_centers: false, tune_widths: false}"),
              HasSubstr("key 'learners[1].options.tune_widths' = 'false': expected true when tune_centers"));
  EXPECT_EQ(ErrorOf("nlopt", "{min_width_fraction: 5}"),
            "o.yaml:1:1: key 'learners[1].options.max_width_fraction' = '3' (its default): expected >= "
            "min_width_fraction = 5 (learner nlopt)");
  EXPECT_EQ(ErrorOf("gd", "{alpha: fast}"),
            "o.yaml:1:9: key 'learners[1].options.alpha' = 'fast': expected a number");
}

TEST(LearnerOptions, TheChaptersSymbolIsAnAlias) {
  YamlReader by_alias(YAML::Load("{K: 7, alpha: 0.25}"), "a.yaml");
  const auto gd = ReadOptions<GradientDescentLearner::Options>(&by_alias);
  EXPECT_EQ(gd.max_epochs, 7);
  EXPECT_EQ(gd.alpha, 0.25);
  EXPECT_EQ(ErrorOf("gd", "{K: 0}"),
            "o.yaml:1:5: key 'learners[1].options.K' = '0': expected >= 1 (learner gd)");
  EXPECT_THAT(
      ErrorOf("gd", "{K: 5, max_epochs: 5}"),
      HasSubstr("key 'learners[1].options.K' = '5': 'K' is the chapter's name of 'max_epochs', which is also "
                "given; expected one of them"));
  EXPECT_EQ(CanonicalLearnerOptionName("gd", "K"), "max_epochs");
  EXPECT_EQ(CanonicalLearnerOptionName("gd", "alpha"), "alpha");
  EXPECT_EQ(CanonicalLearnerOptionName("rls", "K"), "K");
}

TEST(LearnerOptions, IsValidNamesFieldValueAndBound) {
  GradientDescentLearner::Options gd;
  gd.max_epochs = 0;
  std::string error;
  EXPECT_FALSE(gd.IsValid(&error));
  EXPECT_EQ(error, "max_epochs = 0, expected >= 1");
  OptionError structured;
  EXPECT_FALSE(ValidateOptions(gd, &structured));
  EXPECT_EQ(structured.field, "max_epochs");
  EXPECT_EQ(structured.value, "0");
  EXPECT_EQ(structured.expected, ">= 1");
  RlsLearner::Options rls;
  rls.forgetting_factor = 0.0;
  EXPECT_FALSE(rls.IsValid(&error));
  EXPECT_EQ(error, "forgetting_factor = 0, expected > 0");
}

// Every registered learner documents every option, with a unit; aliases are unique and no option's name.
TEST(LearnerOptions, EveryRegisteredOptionHasADocAndAUnit) {
  int options = 0;
  for (const auto& entry : AvailableLearners()) {
    const OptionDescriber described = entry.describe_options();
    std::set<std::string> names, aliases;
    for (const auto& d : described.docs()) names.insert(d.name);
    for (const auto& d : described.docs()) {
      ++options;
      EXPECT_FALSE(d.doc.empty()) << entry.name << "." << d.name;
      EXPECT_FALSE(d.unit.empty()) << entry.name << "." << d.name;
      EXPECT_FALSE(d.range.empty()) << entry.name << "." << d.name;
      EXPECT_FALSE(d.default_value.empty()) << entry.name << "." << d.name;
      EXPECT_EQ(d.doc.find('\n'), std::string::npos) << entry.name << "." << d.name << ": one line";
      if (!d.alias.empty()) {
        EXPECT_TRUE(aliases.insert(d.alias).second) << entry.name << "." << d.alias;
        EXPECT_EQ(names.count(d.alias), 0u) << entry.name << "." << d.alias;
        EXPECT_EQ(entry.canonical_option(d.alias), d.name);
      }
    }
    EXPECT_GE(described.docs().size(), 1u) << entry.name;
  }
  EXPECT_GE(options, 30);
}

TEST(LearnerOptions, DescriptionGivesRangesDefaultsAndChoices) {
  const OptionDescriber gd = DescribeOptions<GradientDescentLearner::Options>();
  ASSERT_EQ(gd.docs().size(), 6u);
  EXPECT_EQ(gd.docs()[0].name, "alpha");
  EXPECT_EQ(gd.docs()[0].range, "(0, inf)");
  EXPECT_EQ(gd.docs()[0].default_value, "0.8");
  EXPECT_EQ(gd.docs()[1].alias, "K");
  EXPECT_EQ(gd.docs()[1].range, "[1, inf)");
  EXPECT_EQ(gd.docs()[1].unit, "epochs");
  EXPECT_EQ(gd.docs()[2].range, "sequential | shuffled | batch");
  const OptionDescriber rls = DescribeOptions<RlsLearner::Options>();
  EXPECT_EQ(rls.docs()[0].range, "(0, 1]");
  const OptionDescriber nlopt = DescribeOptions<NloptLearner::Options>();
  EXPECT_EQ(nlopt.docs()[6].range, "[min_width_fraction, inf)");
  ASSERT_EQ(nlopt.rules().size(), 1u);
}

TEST(LearnerOptions, LearnerStepsAreReadStrictly) {
  YamlReader config(YAML::Load("learners:\n  - {name: cluster}\n  - {name: gd, options: {K: 3}}\n"),
                    "c.yaml");
  const std::vector<LearnerStep> steps = ReadLearnerSteps(&config, "learners");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[1].path, "learners[1].options");
  EXPECT_EQ(steps[1].file, "c.yaml");
  EXPECT_EQ(CreateLearner(steps[1])->name(), "gd");
  YamlReader bad(YAML::Load("learners:\n  - {name: gd, option: {K: 3}}\n"), "c.yaml");
  try {
    ReadLearnerSteps(&bad, "learners");
    FAIL() << "'option' accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml:2:16: key 'learners[0].option': unknown key")) << e.what();
  }
  YamlReader unknown(YAML::Load("learners:\n  - {name: annealing}\n"), "c.yaml");
  try {
    ReadLearnerSteps(&unknown, "learners");
    FAIL() << "annealing accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("c.yaml:2:12: key 'learners[0].name' = 'annealing': expected one of the "
                          "learners: " + LearnerNamesList()))
        << e.what();
  }
}

}  // namespace
}  // namespace nf
