#include "nf/control/normal_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace nf {
namespace {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(NormalGeneratorTest, MomentsAreThoseOfAStandardNormal) {
  NormalGenerator g(42);
  const int n = 200000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g();
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  // Standard errors for n = 2e5: mean 0.0022, variance 0.0032, skewness 0.0055, kurtosis 0.011; ~4.5 sigma.
  EXPECT_NEAR(m1, 0.0, 0.01);
  EXPECT_NEAR(m2, 1.0, 0.015);
  EXPECT_NEAR(m3, 0.0, 0.025);
  EXPECT_NEAR(m4, 3.0, 0.05);
}

TEST(NormalGeneratorTest, KolmogorovSmirnovAgainstTheNormalCdf) {
  NormalGenerator g(7);
  const int n = 50000;
  std::vector<double> x(n);
  for (double& v : x) v = g();
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f = NormalCdf(x[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  // Critical value at the 0.1% level: 1.95 / sqrt(n) = 0.0087.
  EXPECT_LT(d, 1.95 / std::sqrt(static_cast<double>(n)));
}

TEST(NormalGeneratorTest, TailsAndWedgesHaveTheRightMass) {
  // P(|X| > r = 3.4426) = 5.76e-4 (the ziggurat's tail branch); P(|X| > 2) = 0.0455 (mostly wedges);
  // P(|X| > 1) = 0.3173.
  NormalGenerator g(3);
  const int n = 1000000;
  int beyond_r = 0, beyond_2 = 0, beyond_1 = 0, beyond_5 = 0;
  for (int i = 0; i < n; ++i) {
    const double a = std::abs(g());
    beyond_r += a > 3.442619855899;
    beyond_2 += a > 2.0;
    beyond_1 += a > 1.0;
    beyond_5 += a > 5.0;
  }
  EXPECT_NEAR(beyond_r / static_cast<double>(n), 2.0 * (1.0 - NormalCdf(3.442619855899)), 1.2e-4);
  EXPECT_NEAR(beyond_2 / static_cast<double>(n), 2.0 * (1.0 - NormalCdf(2.0)), 1e-3);
  EXPECT_NEAR(beyond_1 / static_cast<double>(n), 2.0 * (1.0 - NormalCdf(1.0)), 2.5e-3);
  EXPECT_LE(beyond_5, 6);  // expected 0.57
}

TEST(NormalGeneratorTest, SignsAreBalancedAndDrawsAreNotCorrelated) {
  NormalGenerator g(11);
  const int n = 200000;
  int positive = 0;
  double previous = g(), lag1 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = g();
    positive += x > 0.0;
    lag1 += x * previous;
    previous = x;
  }
  EXPECT_NEAR(positive / static_cast<double>(n), 0.5, 0.005);
  EXPECT_NEAR(lag1 / n, 0.0, 0.012);
}

TEST(NormalGeneratorTest, DeterministicPerSeedAndReseedable) {
  NormalGenerator a(5), b(5), c(6);
  std::vector<double> first;
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a();
    first.push_back(x);
    ASSERT_EQ(x, b());
    differs |= x != c();
  }
  EXPECT_TRUE(differs);
  a.Seed(5);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a(), first[i]);
}

TEST(NormalGeneratorTest, XoshiroMatchesTheReferenceImplementation) {
  // xoshiro256++ from the state {1, 2, 3, 4}: the first outputs of the authors' reference C code
  // (prng.di.unimi.it/xoshiro256plusplus.c) compiled and run from that state.
  NormalGenerator g;
  g.SetStateForTesting({1, 2, 3, 4});
  EXPECT_EQ(g.NextBits(), 41943041ULL);
  EXPECT_EQ(g.NextBits(), 58720359ULL);
  EXPECT_EQ(g.NextBits(), 3588806011781223ULL);
}

}  // namespace
}  // namespace nf
