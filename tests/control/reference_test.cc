#include "nf/control/reference.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "nf/core/check.h"

namespace nf {
namespace {
using ::testing::HasSubstr;

ReferenceConfig Read(const std::string& yaml, const std::string& file = "ref.yaml") {
  YamlReader reader(YAML::Load(yaml), file);
  ReferenceConfig c = ReadReferenceConfig(&reader);
  reader.Finish();
  return c;
}

TEST(ReferenceTest, PeriodicShapes) {
  const Reference sine(Read("{type: sine, offset: 0.1, amplitude: 0.05, frequency: 0.5}"), 0);
  EXPECT_NEAR(sine.Value(0.0), 0.1, 1e-12);
  EXPECT_NEAR(sine.Value(0.5), 0.15, 1e-12);
  EXPECT_NEAR(sine.Value(1.5), 0.05, 1e-12);
  const Reference square(Read("{type: square, offset: 0.1, amplitude: 0.05, frequency: 0.5}"), 0);
  EXPECT_DOUBLE_EQ(square.Value(0.3), 0.15);
  EXPECT_DOUBLE_EQ(square.Value(1.3), 0.05);
  const Reference tri(Read("{type: triangle, offset: 0, amplitude: 3000, frequency: 0.25}"), 0);
  EXPECT_NEAR(tri.Value(0.5), 1500.0, 1e-6);
  EXPECT_NEAR(tri.Value(1.0), 3000.0, 1e-6);
  EXPECT_NEAR(tri.Value(2.0), 0.0, 1e-6);
  EXPECT_NEAR(tri.Value(3.5), -1500.0, 1e-6);
  const Reference constant(Read("{type: constant, value: 0.07}"), 0);
  EXPECT_DOUBLE_EQ(constant.Value(12.0), 0.07);
}

TEST(ReferenceTest, MultiSineDrawsInTheRangesAndIsSeeded) {
  const ReferenceConfig c = Read(
      "{type: multi_sine, offset: 0.1, components: 4, amplitude_range: [0.01, 0.02], frequency_range: [0.1, "
      "1.0]}");
  const Reference a(c, 1), b(c, 1), other(c, 2);
  ASSERT_EQ(a.amplitudes().size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_GE(a.amplitudes()[k], 0.01);
    EXPECT_LE(a.amplitudes()[k], 0.02);
    EXPECT_GE(a.frequencies()[k], 0.1);
    EXPECT_LE(a.frequencies()[k], 1.0);
  }
  EXPECT_EQ(a.Value(3.3), b.Value(3.3));
  EXPECT_NE(a.Value(3.3), other.Value(3.3));
  // An explicit seed wins over the run's seed.
  const ReferenceConfig seeded = Read(
      "{type: multi_sine, seed: 9, offset: 0.1, components: 2, amplitude_range: [0.01, 0.02], "
      "frequency_range: [0.1, 1.0]}");
  EXPECT_EQ(Reference(seeded, 1).Value(2.0), Reference(seeded, 5).Value(2.0));
}

TEST(ReferenceTest, MultiSineCapScalesTheSum) {
  const Reference r(Read("{type: multi_sine, offset: 0.1, components: 5, amplitude_range: [0.05, 0.08], "
                         "frequency_range: [0.1, 1.0], max_total_amplitude: 0.09}"),
                    3);
  double sum = 0;
  for (double a : r.amplitudes()) sum += a;
  EXPECT_NEAR(sum, 0.09, 1e-12);
  const Reference::Range range = r.RangeOver(60.0, 1e-3);
  EXPECT_GE(range.min, 0.01 - 1e-12);
  EXPECT_LE(range.max, 0.19 + 1e-12);
}

TEST(ReferenceTest, StepsAndPrbs) {
  const Reference steps(Read("{type: steps, times: [0, 2, 5], values: [0.05, 0.15, 0.1]}"), 0);
  EXPECT_DOUBLE_EQ(steps.Value(1.0), 0.05);
  EXPECT_DOUBLE_EQ(steps.Value(2.0), 0.15);
  EXPECT_DOUBLE_EQ(steps.Value(7.0), 0.1);
  const Reference prbs(Read("{type: prbs, offset: 0.1, amplitude: 0.04, bit_period: 0.5}"), 11);
  std::set<double> levels;
  int switches = 0;
  for (int k = 0; k < 400; ++k) {
    levels.insert(prbs.Value(k * 0.05));
    if (k > 0 && prbs.Value(k * 0.05) != prbs.Value((k - 1) * 0.05)) ++switches;
  }
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_NEAR(*levels.begin(), 0.06, 1e-12);
  EXPECT_NEAR(*levels.rbegin(), 0.14, 1e-12);
  EXPECT_GT(switches, 5);
  // Constant inside a bit.
  EXPECT_EQ(prbs.Value(1.01), prbs.Value(1.49));
}

TEST(ReferenceTest, CsvInterpolatesRelativeToTheConfigFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "nf_reference_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ref.csv") << "t,y_ref\n0,0.05\n1,0.15\n2,0.10\n";
  const Reference r(Read("{type: csv, file: ref.csv}", (dir / "config.yaml").string()), 0);
  EXPECT_NEAR(r.Value(0.5), 0.10, 1e-12);
  EXPECT_NEAR(r.Value(1.5), 0.125, 1e-12);
  EXPECT_DOUBLE_EQ(r.Value(-1.0), 0.05);
  EXPECT_DOUBLE_EQ(r.Value(9.0), 0.10);
  try {
    Read("{type: csv, file: missing.csv}", (dir / "config.yaml").string());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("file"));
    EXPECT_THAT(e.what(), HasSubstr("missing.csv"));
  }
}

TEST(ReferenceTest, BadKeysAndValuesAreErrorsNamingTheKey) {
  try {
    Read("{type: sine, amplitude: 0.05, freq: 1.0}");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("freq"));
    EXPECT_THAT(e.what(), HasSubstr("ref.yaml"));
  }
  try {
    Read("{type: sine, amplitude: -0.05}");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("amplitude"));
    EXPECT_THAT(e.what(), HasSubstr("-0.05"));
  }
  EXPECT_THROW(Read("{type: wobble}"), InputError);
  EXPECT_THROW(Read("{type: steps, times: [0, 1], values: [0.1]}"), InputError);
}

TEST(ReferenceTest, LeavingTheStrokeIsAnErrorNamingKeyAndValue) {
  YamlReader reader(
      YAML::Load("type: sine\noffset: 0.1\namplitude: 0.15\nfrequency: 0.5\n"), "cfg.yaml", "reference");
  const Reference r(ReadReferenceConfig(&reader), 0);
  try {
    CheckReferenceInside(r, 0.0, 0.2, 4.0, 1e-3, "the stroke [m]", &reader);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cfg.yaml:3"));
    EXPECT_THAT(e.what(), HasSubstr("reference.amplitude"));
    EXPECT_THAT(e.what(), HasSubstr("0.15"));
    EXPECT_THAT(e.what(), HasSubstr("stroke"));
  }
  YamlReader ok(YAML::Load("{type: sine, offset: 0.1, amplitude: 0.09, frequency: 0.5}"), "cfg.yaml");
  const Reference inside(ReadReferenceConfig(&ok), 0);
  EXPECT_NO_THROW(CheckReferenceInside(inside, 0.0, 0.2, 4.0, 1e-3, "the stroke [m]", &ok));
}

// Every generator is checked against the stroke before a run: inside passes, outside is an error naming the
// key that puts it there.
TEST(ReferenceTest, EveryTypeIsKeptInsideTheStroke) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "nf_reference_stroke_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "in.csv") << "t,y_ref\n0,0.05\n1,0.15\n";
  std::ofstream(dir / "out.csv") << "t,y_ref\n0,0.05\n1,0.25\n";
  const std::string config = (dir / "config.yaml").string();
  struct Case {
    std::string inside, outside, key;
  };
  const std::vector<Case> cases = {
      {"{type: constant, value: 0.2}", "{type: constant, value: -0.001}", "value"},
      {"{type: sine, offset: 0.1, amplitude: 0.1, frequency: 0.5}",
       "{type: sine, offset: 0.1, amplitude: 0.11, frequency: 0.5}",
       "amplitude"},
      {"{type: square, offset: 0.1, amplitude: 0.09, frequency: 1}",
       "{type: square, offset: 0.12, amplitude: 0.09, frequency: 1}",
       "amplitude"},
      {"{type: triangle, offset: 0.1, amplitude: 0.09, frequency: 1}",
       "{type: triangle, offset: 0.25, amplitude: 0.01, frequency: 1}",
       "offset"},
      {"{type: multi_sine, offset: 0.1, components: 4, amplitude_range: [0.02, 0.05], frequency_range: [0, "
       "1], "
       "max_total_amplitude: 0.095}",
       "{type: multi_sine, offset: 0.1, components: 4, amplitude_range: [0.04, 0.05], frequency_range: [0, "
       "1]}",
       "amplitude_range"},
      {"{type: steps, times: [0, 1, 2], values: [0.0, 0.2, 0.1]}",
       "{type: steps, times: [0, 1], values: [0.1, 0.21]}",
       "values"},
      {"{type: prbs, offset: 0.1, amplitude: 0.1, bit_period: 0.2}",
       "{type: prbs, offset: 0.1, amplitude: 0.101, bit_period: 0.2}",
       "amplitude"},
      {"{type: csv, file: in.csv}", "{type: csv, file: out.csv}", "file"},
  };
  for (const Case& c : cases) {
    YamlReader in_reader(YAML::Load(c.inside), config, "reference");
    const Reference inside(ReadReferenceConfig(&in_reader), 3);
    EXPECT_NO_THROW(CheckReferenceInside(inside, 0.0, 0.2, 10.0, 1e-3, "the stroke [m]", &in_reader))
        << c.inside;
    YamlReader out_reader(YAML::Load(c.outside), config, "reference");
    const Reference outside(ReadReferenceConfig(&out_reader), 3);
    try {
      CheckReferenceInside(outside, 0.0, 0.2, 10.0, 1e-3, "the stroke [m]", &out_reader);
      ADD_FAILURE() << "expected an error for " << c.outside;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("key 'reference." + c.key + "'")) << c.outside;
      EXPECT_THAT(e.what(), HasSubstr("expected the reference to stay inside the stroke [m] [0, 0.2]"))
          << c.outside;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(ReferenceTest, SampleGivesValueAtEverySampleBitForBit) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "nf_reference_sample_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "in.csv") << "t,y_ref\n0,0.05\n1,0.15\n2.5,0.1\n";
  const std::vector<std::string> configs = {
      "{type: constant, value: 0.07}",
      "{type: sine, offset: 0.1, amplitude: 0.08, frequency: 0.25, phase: 0.3}",
      "{type: square, offset: 0.1, amplitude: 0.05, frequency: 0.5}",
      "{type: triangle, offset: 0.1, amplitude: 0.05, frequency: 0.7}",
      "{type: multi_sine, offset: 0.1, components: 5, amplitude_range: [0.005, 0.015], frequency_range: [0, 1]}",
      "{type: steps, times: [0, 1, 2], values: [0.0, 0.2, 0.1]}",
      "{type: prbs, offset: 0.1, amplitude: 0.05, bit_period: 0.2}",
      "{type: csv, file: in.csv}",
  };
  for (const std::string& yaml : configs) {
    YamlReader reader(YAML::Load(yaml), (dir / "config.yaml").string(), "reference");
    const Reference r(ReadReferenceConfig(&reader), 11);
    // 1003 samples: not a multiple of the vector width, and more than one multi-sine chunk.
    const long n = 1003;
    const double dt = 3e-3;
    std::vector<double> y(n, -1.0);
    r.Sample(dt, n, y.data());
    int differing = 0;
    for (long k = 0; k < n; ++k) differing += y[k] != r.Value(k * dt);
    EXPECT_EQ(differing, 0) << yaml;
    EXPECT_TRUE(std::all_of(y.begin(), y.end(), [](double v) { return v >= 0.0 && v <= 0.2; })) << yaml;
  }
  std::filesystem::remove_all(dir);
}

TEST(ReferenceTest, RandomGeneratorsAreSeeded) {
  const ReferenceConfig prbs = Read("{type: prbs, offset: 0.1, amplitude: 0.04, bit_period: 0.1}");
  const ReferenceConfig multi = Read("{type: multi_sine, offset: 0.1, components: 3}");
  for (const ReferenceConfig& c : {prbs, multi}) {
    const Reference a(c, 21), b(c, 21), other(c, 22);
    int differs = 0;
    for (int k = 0; k < 200; ++k) {
      ASSERT_EQ(a.Value(k * 0.05), b.Value(k * 0.05)) << c.type;
      differs += a.Value(k * 0.05) != other.Value(k * 0.05);
    }
    EXPECT_GT(differs, 20) << c.type;
  }
  // PRBS: a fair coin per bit (about half the bits high over 2000 bits).
  const Reference r(prbs, 5);
  int high = 0;
  for (int k = 0; k < 2000; ++k) high += r.Value((k + 0.5) * 0.1) > 0.1;
  EXPECT_NEAR(high, 1000, 100);
}

}  // namespace
}  // namespace nf
