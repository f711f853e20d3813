#include "nf/core/defuzzifier.h"

#include <vector>

#include <gtest/gtest.h>

#include "nf/core/check.h"

namespace nf {
namespace {

// Worked example on the universe w = 0, 1, 2, 3, 4 with mu = 0.1, 0.6, 0.6, 0.3, 0:
//  max criterion: the maximum 0.6 is first reached at w = 1;
//  mean of maximum: the maximum is reached at w = 1 and 2, z0 = (1 + 2) / 2 = 1.5;
//  centre of area: (0 * 0.1 + 1 * 0.6 + 2 * 0.6 + 3 * 0.3 + 4 * 0) / (0.1 + 0.6 + 0.6 + 0.3) = 2.7 / 1.6.
const std::vector<double> kW = {0, 1, 2, 3, 4};
const std::vector<double> kMu = {0.1, 0.6, 0.6, 0.3, 0.0};

TEST(DefuzzifierTest, MaxCriterionWorkedExample) { EXPECT_EQ(MaxCriterion(kW, kMu), 1.0); }

TEST(DefuzzifierTest, MeanOfMaximumWorkedExample) {
  EXPECT_EQ(MeanOfMaximum(kW, kMu), 1.5);
  // With a 50% tolerance w = 1, 2, 3 (0.3 >= 0.6 - 0.3) count: (1 + 2 + 3) / 3 = 2.
  EXPECT_DOUBLE_EQ(MeanOfMaximum(kW, kMu, 0.5), 2.0);
}

TEST(DefuzzifierTest, CenterOfAreaWorkedExample) {
  EXPECT_DOUBLE_EQ(CenterOfArea(kW, kMu), 2.7 / 1.6);
  EXPECT_DOUBLE_EQ(Defuzzify(Defuzzifier::kCenterOfArea, kW, kMu), 1.6875);
  EXPECT_EQ(Defuzzify(Defuzzifier::kMaxCriterion, kW, kMu), 1.0);
  EXPECT_EQ(Defuzzify(Defuzzifier::kMeanOfMaximum, kW, kMu), 1.5);
}

TEST(DefuzzifierTest, RejectsBadSets) {
  const std::vector<double> zeros = {0, 0, 0, 0, 0};
  EXPECT_THROW(CenterOfArea(kW, zeros), InputError);
  EXPECT_THROW(MaxCriterion(kW, std::vector<double>{1.0}), InputError);
  EXPECT_THROW(MeanOfMaximum(std::vector<double>{}, std::vector<double>{}), InputError);
  EXPECT_THROW(CenterOfArea(kW, std::vector<double>{0.1, -0.2, 0, 0, 0}), InputError);
}

TEST(DefuzzifierTest, NamesRoundTrip) {
  for (Defuzzifier d : {Defuzzifier::kMaxCriterion, Defuzzifier::kMeanOfMaximum, Defuzzifier::kCenterOfArea}) {
    Defuzzifier back = Defuzzifier::kMaxCriterion;
    ASSERT_TRUE(StringToDefuzzifier(DefuzzifierToString(d), &back));
    EXPECT_EQ(back, d);
  }
  Defuzzifier d = Defuzzifier::kMaxCriterion;
  EXPECT_FALSE(StringToDefuzzifier("centroid", &d));
}

// One input x in [0, 1] with triangles A0 (peak 0) and A1 (peak 1); output [0, 2] with triangles B0, B1,
// B2 of half-width 1 at 0, 1, 2; rules A0 -> B0, A1 -> B2; 5 levels w = 0, 0.5, 1, 1.5, 2. At x = 0.25
// the strengths are d = (0.75, 0.25); B0(w) = (1, 0.5, 0, 0, 0), B2(w) = (0, 0, 0, 0.5, 1).
MamdaniSystem Example(MamdaniImplication implication, Defuzzifier defuzzifier) {
  MamdaniOptions o;
  o.num_levels = 5;
  o.implication = implication;
  o.defuzzifier = defuzzifier;
  return MamdaniSystem({Partition::Uniform("x", 0, 1, 2, MembershipShape::kTriangular)},
                       Partition::Uniform("y", 0, 2, 3, MembershipShape::kTriangular), {0, 2}, TNorm::kMinimum,
                       o);
}

TEST(MamdaniTest, ClipAggregatesByMax) {
  const MamdaniSystem s = Example(MamdaniImplication::kClip, Defuzzifier::kCenterOfArea);
  EXPECT_EQ(s.universe(), (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  const double x[] = {0.25};
  std::vector<double> mu;
  s.InferOutputSet(x, &mu);
  // max(min(0.75, B0), min(0.25, B2)) = (0.75, 0.5, 0, 0.25, 0.25).
  const std::vector<double> expected = {0.75, 0.5, 0, 0.25, 0.25};
  ASSERT_EQ(mu.size(), 5u);
  for (int j = 0; j < 5; ++j) EXPECT_DOUBLE_EQ(mu[j], expected[j]) << j;
  // (0.5 * 0.5 + 1.5 * 0.25 + 2 * 0.25) / 1.75 = 1.125 / 1.75.
  EXPECT_DOUBLE_EQ(s.Evaluate(x), 1.125 / 1.75);
  EXPECT_EQ(Example(MamdaniImplication::kClip, Defuzzifier::kMaxCriterion).Evaluate(x), 0.0);
  EXPECT_EQ(Example(MamdaniImplication::kClip, Defuzzifier::kMeanOfMaximum).Evaluate(x), 0.0);
  // At x = 0.5 both rules fire at 0.5: (0.5, 0.5, 0, 0.5, 0.5): mean of maximum (0 + 0.5 + 1.5 + 2) / 4.
  const double mid[] = {0.5};
  EXPECT_DOUBLE_EQ(Example(MamdaniImplication::kClip, Defuzzifier::kMeanOfMaximum).Evaluate(mid), 1.0);
}

TEST(MamdaniTest, ScaleIsLarsenProduct) {
  const MamdaniSystem s = Example(MamdaniImplication::kScale, Defuzzifier::kCenterOfArea);
  const double x[] = {0.25};
  std::vector<double> mu;
  s.InferOutputSet(x, &mu);
  // max(0.75 B0, 0.25 B2) = (0.75, 0.375, 0, 0.125, 0.25); COA = (0.1875 + 0.1875 + 0.5) / 1.5.
  const std::vector<double> expected = {0.75, 0.375, 0, 0.125, 0.25};
  for (int j = 0; j < 5; ++j) EXPECT_DOUBLE_EQ(mu[j], expected[j]) << j;
  EXPECT_DOUBLE_EQ(s.Evaluate(x), 0.875 / 1.5);
}

TEST(MamdaniTest, ValidatesConstruction) {
  const auto in = Partition::Uniform("x", 0, 1, 2, MembershipShape::kTriangular);
  const auto out = Partition::Uniform("y", 0, 2, 3, MembershipShape::kTriangular);
  EXPECT_THROW(MamdaniSystem({in}, out, {0}), InputError);
  EXPECT_THROW(MamdaniSystem({in}, out, {0, 3}), InputError);
  MamdaniOptions o;
  o.num_levels = 1;
  EXPECT_THROW(MamdaniSystem({in}, out, {0, 1}, TNorm::kMinimum, o), InputError);
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("num_levels = 1"), std::string::npos) << error;
}

}  // namespace
}  // namespace nf
