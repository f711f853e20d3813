// The control parameter structs through the option archives: every field documented with a unit, the
// defaults valid, and a round trip through YAML.
#include <gtest/gtest.h>

#include "nf/control/closed_loop.h"
#include "nf/control/electro_hydraulic_params.h"
#include "nf/control/proportional_controller.h"
#include "nf/control/sensors.h"
#include "nf/control/simple_plant.h"
#include "nf/core/option_archive.h"

namespace nf {
namespace {

template <typename Params>
class ParamOptions : public ::testing::Test {};

using AllParams = ::testing::Types<ElectroHydraulicParams, SimplePlantParams, SensorConfig,
                                   ProportionalControllerConfig, FrequencyResponseOptions>;
TYPED_TEST_SUITE(ParamOptions, AllParams);

std::string Emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

TYPED_TEST(ParamOptions, EveryFieldHasADocAndAUnitAndTheDefaultsAreValid) {
  const OptionDescriber described = DescribeOptions<TypeParam>();
  ASSERT_GE(described.docs().size(), 2u);
  for (const auto& d : described.docs()) {
    EXPECT_FALSE(d.doc.empty()) << d.name;
    EXPECT_FALSE(d.unit.empty()) << d.name;
  }
  std::string error;
  EXPECT_TRUE(TypeParam{}.IsValid(&error)) << error;
}

TYPED_TEST(ParamOptions, DefaultsRoundTripThroughYaml) {
  const YAML::Node written = WriteOptions(TypeParam{});
  YamlReader reader(YAML::Load(Emit(written)), "params.yaml");
  EXPECT_EQ(Emit(WriteOptions(ReadOptions<TypeParam>(&reader))), Emit(written));
}

TEST(ParamOptions, ListRulesNameTheField) {
  FrequencyResponseOptions o;
  o.frequencies = {0.5, 0.2};
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "frequencies = [0.5, 0.2], expected strictly ascending frequencies > 0 [Hz]");
  o.frequencies = {0.5};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "frequencies = [0.5], expected at least two frequencies [Hz]");
}

}  // namespace
}  // namespace nf
